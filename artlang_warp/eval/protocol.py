"""The evaluation protocol of the seed's grounding tables, on the procedural command dataset.

``evaluate_record`` grounds one dataset command (parsed by the typed parser, or with the oracle
parse: the record's ground-truth graph) and scores every ground-truth directive:

- a directive is *grounded correctly* when its status matches (executed / abstained / rejected) and,
  for an executed action, the part is the ground-truth part; a landmark when its part is right;
- its *target* is correct when the joint target lies within ``TARGET_TOL`` of an acceptable one;
- a command is *complete* when the parse has as many directives as the ground truth, every
  directive is grounded correctly, every executed target is correct, and actions, magnitude types
  and stages match.

Parsed directives are matched to ground-truth ones by id when the counts agree, else by the overlap
of their text spans. Grounding accuracy (Table supp_grounding_ablations) is the fraction of
actionable ground-truth directives grounded correctly.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Callable, Sequence

import numpy as np

from ..config import DEFAULT_ALIGNMENT, DEFAULT_GROUNDING, SEED_GROUNDING, GroundingConfig

__all__ = [
    "TARGET_TOL",
    "DirectiveEval",
    "RecordEval",
    "evaluate_record",
    "evaluate_records",
    "AssetCache",
    "accuracy",
    "subsets",
    "breakdown",
    "dispersion",
    "risk_coverage",
    "abstention_rates",
    "calibrate_gamma",
]

TARGET_TOL = 1e-3
"""Largest |q* − q_true| (rad or m) of a correct joint target."""


@dataclass
class DirectiveEval:
    """One ground-truth directive, scored."""

    gt_status: str
    pred_status: str | None
    gt_part: str | None
    pred_part: str | None
    actionable: bool
    correct: bool
    """Grounded correctly (status, and part for executed actions and landmarks)."""
    part_ok: bool
    target_ok: bool
    verb_ok: bool
    magnitude_ok: bool
    margin: float | None
    matched: bool
    """A parsed directive was matched to it."""
    reason: str | None = None
    action: str | None = None
    """Ground-truth action."""


@dataclass
class RecordEval:
    """One command, scored."""

    id: str
    object: str
    kind: str
    tags: list[str]
    hard: bool
    count_ok: bool
    complete: bool
    directives: list[DirectiveEval]
    parse_ms: float
    ground_ms: float
    multi: bool = False
    relational: bool = False
    extras: dict = field(default_factory=dict)


class AssetCache:
    """Loaded assets by dataset spec (procedural specs or "partnet:<id>")."""

    def __init__(self):
        self._assets = {}

    def __call__(self, spec: str):
        a = self._assets.get(spec)
        if a is None:
            from ..asset import load_asset

            if spec.startswith("partnet:"):
                from ..data.commands import partnet_path

                a = load_asset(partnet_path(spec))
            else:
                a = load_asset(spec)
            self._assets[spec] = a
        return a


def _tokens(text: str) -> set[str]:
    return {w for w in text.lower().replace(",", " ").split() if w not in ("the", "a", "an")}


def _match(parsed, gt_dirs: list[dict]) -> list[int | None]:
    """For each ground-truth directive the index of its parsed directive (or None)."""
    if len(parsed) == len(gt_dirs):
        return list(range(len(gt_dirs)))
    out: list[int | None] = []
    used = set()
    for g in gt_dirs:
        tg = _tokens(g["text"])
        best, best_s = None, 0.0
        for j, d in enumerate(parsed):
            if j in used:
                continue
            td = _tokens(d.text)
            s = len(tg & td) / max(len(tg | td), 1)
            if s > best_s:
                best, best_s = j, s
        if best is not None and best_s >= 0.5:
            used.add(best)
            out.append(best)
        else:
            out.append(None)
    return out


ENUMERATE_UP_TO = 5_000_000
"""Joint-assignment count up to which the protocol asks for the enumeration solver (exact, like the
MILP that ``solver="auto"`` would take above 400,000, and far faster than spawning CBC per max-marginal)."""


def _solver_for(asset, graph) -> str:
    k = sum(1 for p in asset.graph.parts.values() if p.has_geometry) + 1
    n = sum(1 for d in graph.directives if d.refers_to is None)
    return "enumerate" if k ** n <= ENUMERATE_UP_TO else "auto"


def evaluate_record(asset, rec: dict, *, encoder, config: GroundingConfig = DEFAULT_GROUNDING,
                    mode: str = "global", oracle: bool = False, semantic_mode: str = "combined",
                    solver: str | None = None) -> RecordEval:
    """Ground one dataset record and score it (see the module docstring). ``solver`` None picks
    enumeration for problems up to ``ENUMERATE_UP_TO`` assignments, else "auto"."""
    from ..data.commands import graph_from_json
    from ..grounding import ground
    from ..language import parse

    t0 = time.perf_counter()
    graph = graph_from_json(rec["graph"]) if oracle else parse(rec["command"])
    t1 = time.perf_counter()
    res = ground(asset, graph, state=rec["state"], encoder=encoder, config=config, mode=mode,
                 semantic_mode=semantic_mode, solver=solver or _solver_for(asset, graph))
    t2 = time.perf_counter()
    gt_dirs = rec["graph"]["directives"]
    parsed = graph.directives
    match = _match(parsed, gt_dirs)
    by_id: dict[int, list] = {}
    for r in res.directives:
        by_id.setdefault(r.id, []).append(r)
    evals = []
    for g, o, j in zip(gt_dirs, rec["outcomes"], match):
        if j is None or j not in by_id:
            evals.append(DirectiveEval(o["status"], None, o["part"], None, g["actionable"], False, False, False,
                                       False, False, None, False, o.get("reason"), g["action"]))
            continue
        r = by_id[j][0]
        d = parsed[j]
        status = r.status.value
        part_ok = r.part is not None and r.part == o["part"]
        if not g["actionable"]:
            correct = part_ok
        elif o["status"] == "executed":
            correct = status == "executed" and part_ok
        else:
            correct = status == o["status"]
        target_ok = True
        if g["actionable"] and o["status"] == "executed":
            target_ok = r.target is not None and any(abs(r.target.value - t) <= TARGET_TOL for t in o["targets"])
        verb_ok = (d.action.value if d.action is not None else None) == g["action"]
        mag_ok = d.magnitude.type.value == g["magnitude"]["type"] and d.stage == g["stage"]
        m = r.margin
        evals.append(DirectiveEval(o["status"], status, o["part"], r.part, g["actionable"], correct, part_ok,
                                   target_ok, verb_ok, mag_ok, None if m is None else float(m), True,
                                   o.get("reason"), g["action"]))
    count_ok = len(parsed) == len(gt_dirs)
    complete = count_ok and all(e.correct and e.target_ok and (e.verb_ok and e.magnitude_ok or not e.actionable)
                                for e in evals)
    acts = sum(1 for g in gt_dirs if g["actionable"])
    return RecordEval(rec["id"], rec["object"], rec["kind"], list(rec["tags"]), bool(rec["hard"]), count_ok,
                      complete, evals, (t1 - t0) * 1e3, (t2 - t1) * 1e3, multi=acts > 1,
                      relational=bool(rec["graph"]["relations"]))


def evaluate_records(records: Sequence[dict], *, encoder, assets: AssetCache | None = None,
                     progress: Callable | None = None, **options) -> list[RecordEval]:
    """``evaluate_record`` over many records; ``progress`` wraps the iterable (e.g. tqdm)."""
    assets = assets or AssetCache()
    it = progress(records) if progress is not None else records
    return [evaluate_record(assets(r["object"]), r, encoder=encoder, **options) for r in it]


# ----------------------------------------------------------------------------- metrics
def subsets(evals: Sequence[RecordEval]) -> dict[str, list[RecordEval]]:
    """The columns of Table supp_grounding_ablations."""
    return {"All": list(evals), "Multi-directive": [e for e in evals if e.multi],
            "Relational": [e for e in evals if e.relational], "Hard": [e for e in evals if e.hard]}


def accuracy(evals: Sequence[RecordEval]) -> float:
    """Fraction of actionable ground-truth directives grounded correctly."""
    ds = [d for e in evals for d in e.directives if d.actionable]
    return float(np.mean([d.correct for d in ds])) if ds else float("nan")


def abstention_rates(evals: Sequence[RecordEval]) -> dict[str, float]:
    """Correct abstention (should-abstain directives that abstained, ambiguous names only) and false
    abstention (resolvable directives that abstained)."""
    amb = [d for e in evals for d in e.directives if d.actionable and d.reason == "ambiguous"]
    absent = [d for e in evals for d in e.directives if d.actionable and d.reason == "absent"]
    res = [d for e in evals for d in e.directives if d.actionable and d.gt_status == "executed"]
    return {
        "correct_abstention": float(np.mean([d.pred_status == "abstained" for d in amb])) if amb else float("nan"),
        "null_abstention": float(np.mean([d.pred_status == "abstained" for d in absent])) if absent else float("nan"),
        "false_abstention": float(np.mean([d.pred_status == "abstained" for d in res])) if res else float("nan"),
        "should_abstain": len(amb), "resolvable": len(res),
    }


def breakdown(evals: Sequence[RecordEval]) -> dict[str, float]:
    """Table supp_command_breakdown: parse count agreement, entity-to-part, verb, magnitude type,
    complete command, correct abstention."""
    ds = [d for e in evals for d in e.directives]
    with_part = [d for d in ds if d.gt_part is not None and (d.gt_status == "executed" or not d.actionable)]
    acts = [d for d in ds if d.actionable and d.matched]
    return {
        "parse_count_agreement": float(np.mean([e.count_ok for e in evals])),
        "entity_to_part": float(np.mean([d.part_ok for d in with_part])) if with_part else float("nan"),
        "verb": float(np.mean([d.verb_ok for d in acts])) if acts else float("nan"),
        "magnitude_type": float(np.mean([d.magnitude_ok for d in acts])) if acts else float("nan"),
        "complete_command": float(np.mean([e.complete for e in evals])),
        "correct_abstention": abstention_rates(evals)["correct_abstention"],
    }


def dispersion(evals: Sequence[RecordEval], metric: str = "accuracy") -> dict[str, float]:
    """Per-object mean, std and 95% Student-t interval (Table supp_command_dispersion)."""
    from scipy import stats

    objs: dict[str, list[RecordEval]] = {}
    for e in evals:
        objs.setdefault(e.object, []).append(e)
    vals = np.array([accuracy(v) if metric == "accuracy" else float(np.mean([x.complete for x in v]))
                     for v in objs.values()])
    vals = vals[np.isfinite(vals)]
    n = len(vals)
    mean = float(vals.mean()) if n else float("nan")
    std = float(vals.std(ddof=1)) if n > 1 else 0.0
    half = float(stats.t.ppf(0.975, n - 1) * std / math.sqrt(n)) if n > 1 else float("nan")
    return {"objects": n, "mean": mean, "std": std, "ci95_low": mean - half, "ci95_high": mean + half,
            "min": float(vals.min()) if n else float("nan"), "max": float(vals.max()) if n else float("nan")}


def risk_coverage(evals: Sequence[RecordEval]) -> dict:
    """Risk-coverage of the structured margin on actionable directives that should act or abstain
    for ambiguity: directives sorted by margin (largest first); at coverage c the risk is the error
    rate of the executed top-c fraction (an ambiguous directive executed is an error). Evaluate on
    a run with γ = −∞ so that every non-null directive executes. AURC is the mean risk."""
    pts = []
    for e in evals:
        for d in e.directives:
            if not d.actionable or d.gt_status == "rejected" or d.reason == "absent" or d.pred_status != "executed":
                continue
            ok = d.gt_status == "executed" and d.part_ok
            m = d.margin if d.margin is not None and math.isfinite(d.margin) else 1e9
            pts.append((m, ok))
    if not pts:
        return {"coverage": [], "risk": [], "aurc": float("nan"), "n": 0}
    pts.sort(key=lambda x: -x[0])
    ok = np.array([p[1] for p in pts], dtype=float)
    n = len(ok)
    risk = np.cumsum(1.0 - ok) / np.arange(1, n + 1)
    cov = np.arange(1, n + 1) / n
    step = max(1, n // 200)
    return {"coverage": cov[::step].tolist() + [1.0], "risk": risk[::step].tolist() + [float(risk[-1])],
            "aurc": float(risk.mean()), "n": n, "full_coverage_risk": float(risk[-1])}


def calibrate_gamma(records: Sequence[dict], *, encoder, config: GroundingConfig, assets: AssetCache,
                    grid: Sequence[float] | None = None, max_false_abstention: float = 0.05) -> tuple[float, list[dict]]:
    """γ of Eq. structured_margin chosen on validation records: the value of ``grid`` with the best
    grounding accuracy among those whose false abstention stays within ``max_false_abstention``."""
    if grid is None:
        grid = [0.0, 1e-6, 0.001, 0.003, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5]
    rows = []
    for g in grid:
        ev = evaluate_records(records, encoder=encoder, assets=assets, config=replace(config, gamma=float(g)))
        ab = abstention_rates(ev)
        rows.append({"gamma": float(g), "accuracy": accuracy(ev), **ab})
    ok = [r for r in rows if not (r["false_abstention"] > max_false_abstention)] or rows
    best = max(ok, key=lambda r: (round(r["accuracy"], 6), -r["gamma"]))
    return best["gamma"], rows


# ----------------------------------------------------------------------------- the tables
SEED_NUMBERS = {
    "grounding_global_all": 0.842,
    "grounding_global_hard": 0.790,
    "complete_command": 0.673,
    "correct_abstention": 0.200,
    "l_sem_mesh": 0.86,
    "l_spat_mesh": 0.71,
    "ground_ms": 3.979,
    "weights": {"lambda_sem": 1.63, "lambda_sp": 0.23, "lambda_act": 0.53,
                "g_r": [0.08, 0.52, 0.0, 0.0, 0.0, 0.0], "b_null": 0.43},
}
"""The seed's numbers this protocol is compared with (only those the issue quotes; other cells of the
seed's tables are reported as unknown rather than guessed)."""

GOALS = {
    "grounding_global_all": 0.95, "grounding_global_hard": 0.90, "complete_command": 0.90,
    "correct_abstention": 0.80, "false_abstention_max": 0.05, "l_sem_mesh": 0.90, "l_spat_mesh": 0.85,
    "ground_ms_max": 1.0,
}


def _ms(xs: Sequence[float]) -> float:
    return float(np.median(xs)) if len(xs) else float("nan")


def runtime_table(records: Sequence[dict], *, encoder, assets: AssetCache, config: GroundingConfig,
                  repeats: int = 3, limit: int = 300) -> dict:
    """Median per-stage latency with warm caches: parse, ground (parsed graph in), actuate (the pose of
    the final configuration by forward kinematics), on up to ``limit`` records."""
    from ..grounding import ground
    from ..language import parse

    parse_t, ground_t, act_t, small = [], [], [], []
    for r in list(records)[:limit]:
        a = assets(r["object"])
        g = parse(r["command"])
        res = ground(a, g, state=r["state"], encoder=encoder, config=config)  # warm the scene cache
        for _ in range(repeats):
            t0 = time.perf_counter()
            g = parse(r["command"])
            t1 = time.perf_counter()
            res = ground(a, g, state=r["state"], encoder=encoder, config=config)
            t2 = time.perf_counter()
            a.graph.fk(res.configuration)
            t3 = time.perf_counter()
            parse_t.append((t1 - t0) * 1e3)
            ground_t.append((t2 - t1) * 1e3)
            act_t.append((t3 - t2) * 1e3)
            if len(a.graph.parts) <= 16 and len(g.directives) <= 3:
                small.append((t2 - t1) * 1e3)
    return {"parse_ms": _ms(parse_t), "ground_ms": _ms(ground_t), "actuate_ms": _ms(act_t),
            "ground_ms_small": _ms(small), "samples": len(ground_t)}


def nl_normalize_table(paras: Sequence[dict], *, encoder, assets: AssetCache, config: GroundingConfig) -> dict:
    """Table supp_nl_normalize: how often a paraphrase parses to the canonical meaning (action, query,
    spatial words, magnitude type and value, frame) and grounds to the same outcome."""
    from ..language import parse

    rows = {"canonical": [], "paraphrase": []}
    for r in paras:
        g = parse(r["command"])
        gt = r["graph"]["directives"]
        same = len(g.directives) == len(gt)
        if same:
            for d, t in zip(g.directives, gt):
                qt = " ".join(t["attributes"] + ([t["owner"]] if t["owner"] else []) + [t["head"]])
                mv, tv = d.magnitude.value, t["magnitude"]["value"]
                same &= (d.action is not None and d.action.value == t["action"] and d.query_text == qt
                         and sorted(d.modifiers) == sorted(t["modifiers"]) and d.frame.value == t["frame"]
                         and d.magnitude.type.value == t["magnitude"]["type"]
                         and (tv is None or (mv is not None and abs(mv - tv) < 1e-6)))
        ev = evaluate_record(assets(r["object"]), r, encoder=encoder, config=config)
        rows["canonical" if r["canonical"] else "paraphrase"].append((same, ev.complete, accuracy([ev])))
    out = {}
    for k, v in rows.items():
        if v:
            out[k] = {"commands": len(v), "normalised": float(np.mean([x[0] for x in v])),
                      "complete_command": float(np.mean([x[1] for x in v])),
                      "grounding_accuracy": float(np.mean([x[2] for x in v]))}
    return out


def run_protocol(*, seed: int = 0, quick: bool = False, trained: GroundingConfig | None = None,
                 partnet_ids: Sequence[str] | None = None, encoder=None, progress: bool = False) -> dict:
    """Every table of the report as one JSON-ready dict (see ``eval.report`` for the layout).

    ``trained`` is the learned config ("Ours", by default the package's weights file when present);
    the seed's defaults are evaluated beside it. ``quick`` shrinks the dataset (20 objects, 400
    commands), the paraphrase set and the runtime sample so that the whole run takes seconds.
    """
    from ..data.commands import (
        dataset_stats,
        generate,
        object_view,
        paraphrase_set,
        split_records,
        stress_subset,
    )
    from ..encoders.text import default_text_encoder

    t_start = time.perf_counter()
    encoder = encoder or default_text_encoder()
    assets = AssetCache()
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=10, desc="artlang eval", unit="step")

    def step(name):
        if bar is not None:
            bar.set_postfix_str(name)
            bar.update(1)

    if trained is None:
        try:
            from ..train.svm import load_trained_config

            trained = load_trained_config()
        except (OSError, ValueError):
            trained = None
    seed_cfg = SEED_GROUNDING
    ours = trained or seed_cfg
    ours_name = "Ours (trained)" if trained is not None else "Ours (seed defaults)"
    records = generate(seed, n_objects=20 if quick else 100, n_commands=400 if quick else 9000)
    test = split_records(records, "test")
    step("dataset")
    out: dict = {"seed": seed, "quick": quick, "ours": ours_name,
                 "configs": {"ours": _cfg_json(ours), "seed": _cfg_json(seed_cfg)},
                 "dataset": dataset_stats(records), "seed_numbers": SEED_NUMBERS, "goals": GOALS}

    def run(recs, cfg, **kw):
        return evaluate_records(recs, encoder=encoder, assets=assets, config=cfg, **kw)

    ev = {("ours", m): run(test, ours, mode=m) for m in ("global", "independent", "norelation")}
    ev[("seed", "global")] = run(test, seed_cfg)
    step("grounding")
    abl = {}
    for (who, m), e in ev.items():
        name = {"global": "Global", "independent": "Independent argmax", "norelation": "NoRelation"}[m]
        abl[f"{name} [{'ours' if who == 'ours' else 'seed weights'}]"] = {
            k: {"accuracy": accuracy(v), "directives": sum(d.actionable for x in v for d in x.directives)}
            for k, v in subsets(e).items()}
    out["grounding_ablations"] = abl
    oracle = {"ours": run(test, ours, oracle=True), "seed": run(test, seed_cfg, oracle=True)}
    out["oracle_parser"] = {
        f"{p} [{w}]": {"accuracy_all": accuracy(e), "accuracy_hard": accuracy(subsets(e)["Hard"]),
                       "complete_command": float(np.mean([x.complete for x in e]))}
        for w, (p, e) in [("ours", ("Typed parser", ev[("ours", "global")])), ("ours", ("Oracle parse", oracle["ours"])),
                          ("seed weights", ("Typed parser", ev[("seed", "global")])),
                          ("seed weights", ("Oracle parse", oracle["seed"]))]}
    step("oracle")
    out["command_breakdown"] = {
        "ours": breakdown(ev[("ours", "global")]) | {"false_abstention": abstention_rates(ev[("ours", "global")])["false_abstention"]},
        "seed weights": breakdown(ev[("seed", "global")]) | {"false_abstention": abstention_rates(ev[("seed", "global")])["false_abstention"]},
    }
    press = [d for e in ev[("ours", "global")] for d in e.directives
             if d.action == "press" and d.gt_status == "executed" and d.correct]
    if press:
        ok = float(np.mean([d.target_ok for d in press]))
        out["press_target_accuracy"] = ok
        if ok < 0.5:
            out["press_targets"] = (f"Press targets: only {ok:.0%} of correctly grounded presses reach the pressed "
                                    "state; grounding.ground sends a press to the endpoint the classifier calls "
                                    "open (sense +1 when open_state is 0) instead of the housed end, so every "
                                    "command with a press fails the complete-command check.")
    by_kind = {}
    for e in ev[("ours", "global")]:
        by_kind.setdefault(e.kind, []).append(e)
    out["by_kind"] = {k: {"commands": len(v), "accuracy": accuracy(v), "complete_command": float(np.mean([x.complete for x in v]))}
                      for k, v in sorted(by_kind.items())}
    out["command_dispersion"] = {"ours": {"accuracy": dispersion(ev[("ours", "global")]),
                                          "complete_command": dispersion(ev[("ours", "global")], "complete")},
                                 "seed weights": {"accuracy": dispersion(ev[("seed", "global")]),
                                                  "complete_command": dispersion(ev[("seed", "global")], "complete")}}
    step("breakdown")
    stress = stress_subset(test, abstain_fraction=0.3, seed=seed)
    amb = {}
    for name, cfg in [("no abstention (γ = −∞)", replace(ours, gamma=-math.inf)), ("margin abstention (ours)", ours),
                      ("seed weights, γ = 0.005", seed_cfg)]:
        e = run(stress, cfg)
        ab = abstention_rates(e)
        amb[name] = {"accuracy": accuracy(e), "correct_abstention": ab["correct_abstention"],
                     "false_abstention": ab["false_abstention"], "directives": ab["should_abstain"] + ab["resolvable"],
                     "should_abstain_fraction": ab["should_abstain"] / max(ab["should_abstain"] + ab["resolvable"], 1)}
    base = amb["no abstention (γ = −∞)"]["accuracy"]
    for v in amb.values():
        v["abstention_gain"] = v["accuracy"] - base
    out["ambiguity"] = amb
    open_run = run(test, replace(ours, gamma=-math.inf))
    out["risk_coverage"] = {"ours": risk_coverage(open_run),
                            "seed weights": risk_coverage(run(test, replace(seed_cfg, gamma=-math.inf)))}
    step("abstention")
    specs = sorted({r["object"] for r in test})
    pn_specs = _partnet_specs(partnet_ids, quick)
    from .alignment import ablation_table, quick_config
    from .field_tables import anchor_field_probes, naming_variants

    out["anchor_field"] = anchor_field_probes(encoder, size=48 if quick else 96, quick=quick)
    out["binding_variants"] = naming_variants(
        encoder, {"procedural test objects": [(s, k) for k, s in enumerate(specs[:2] if quick else specs)],
                  "PartNet-Mobility": [(s, k) for k, s in enumerate(pn_specs)]})
    a_cfg = quick_config() if quick else DEFAULT_ALIGNMENT
    out["ablation"] = {"procedural test objects": ablation_table(specs[:1] if quick else specs, encoder=encoder,
                                                                seed=seed, cfg=a_cfg, steps=10 if quick else None)}
    if pn_specs:
        out["ablation"]["PartNet-Mobility"] = ablation_table(pn_specs[:1] if quick else pn_specs, encoder=encoder,
                                                             seed=seed, cfg=a_cfg, steps=10 if quick else None)
    step("variants")
    views = [object_view(s) for s in specs]
    paras = paraphrase_set(views, seed=seed, per_object=2 if quick else 12, variants=3 if quick else 4)
    out["nl_normalize"] = nl_normalize_table(paras, encoder=encoder, assets=assets, config=ours)
    step("paraphrases")
    comp = split_records(records, "test", by="composition")
    ce = run(comp, ours)
    out["composition_split"] = {"commands": len(comp), "compositions": len({r["composition"] for r in comp}),
                                "accuracy": accuracy(ce), "complete_command": float(np.mean([x.complete for x in ce])) if ce else float("nan")}
    out["runtime"] = runtime_table(test, encoder=encoder, assets=assets, config=ours, repeats=1 if quick else 3,
                                   limit=40 if quick else 400)
    step("runtime")
    out["partnet"] = _partnet_tables(pn_specs, seed=seed, quick=quick, encoder=encoder, assets=assets,
                                     ours=ours, seed_cfg=seed_cfg)
    out["endpoint"] = _endpoint_table(specs, out["partnet"].get("specs", []), assets)
    step("partnet")
    out["seconds"] = time.perf_counter() - t_start
    if bar is not None:
        bar.close()
    return out


def _endpoint_table(test_specs: Sequence[str], partnet_specs: Sequence[str], assets: AssetCache) -> dict:
    """Open/closed endpoint accuracy (Eq. endpoint_classifier) of the seed's and the learned weights on
    the test objects and the PartNet objects (ground truth: ``train.svm.endpoint_dataset``)."""
    from ..config import SEED_ACTUATION
    from ..train.svm import endpoint_dataset, endpoint_report, load_trained_actuation

    try:
        learned = load_trained_actuation().endpoint_weights
    except (OSError, ValueError):
        learned = None
    out = {}
    for name, specs in (("procedural test objects", test_specs), ("PartNet-Mobility", partnet_specs)):
        if not specs:
            continue
        X, y = endpoint_dataset([assets(s) for s in specs])
        out[name] = {"seed weights": endpoint_report(X, y, SEED_ACTUATION.endpoint_weights)}
        if learned is not None:
            out[name]["learned"] = endpoint_report(X, y, learned)
    return out


def _cfg_json(c: GroundingConfig) -> dict:
    return {"lambda_sem": c.lambda_sem, "lambda_sp": c.lambda_sp, "lambda_act": c.lambda_act,
            "lambda_rel": c.lambda_rel, "g_r": list(c.g_r), "b_null": c.b_null, "w_ent": c.w_ent,
            "w_conf": c.w_conf, "gamma": c.gamma}


def _partnet_specs(ids, quick: bool) -> list[str]:
    """``partnet:ID`` specs of the PartNet-Mobility objects (``ids``, else all under the data folder)."""
    from ..data.commands import partnet_ids

    ids = partnet_ids() if ids is None else list(ids)
    return [f"partnet:{i}" for i in (ids[:2] if quick else ids)]


def _partnet_tables(specs: Sequence[str], *, seed, quick, encoder, assets, ours, seed_cfg) -> dict:
    """The grounding metrics on commands generated over the PartNet-Mobility objects ``specs``."""
    from ..data.commands import generate_for_view, partnet_root
    from ..data.commands_templates import view_from_asset

    if not specs:
        return {"not_run": f"no PartNet-Mobility objects under {partnet_root()}"}
    recs = []
    for k, spec in enumerate(specs):
        view = view_from_asset(assets(spec), spec)
        rs = generate_for_view(view, 12 if quick else 40, int(np.random.default_rng([seed, 7, k]).integers(2**31)),
                               allow_press=False)
        recs += rs
    for n, r in enumerate(recs):
        r["id"] = f"partnet-{n:05d}"
    if not recs:
        return {"not_run": "no PartNet object has a nameable movable part"}
    e_ours = evaluate_records(recs, encoder=encoder, assets=assets, config=ours)
    e_seed = evaluate_records(recs, encoder=encoder, assets=assets, config=seed_cfg)
    per_obj = {}
    for e in e_ours:
        per_obj.setdefault(e.object, []).append(e)
    return {
        "objects": len({r["object"] for r in recs}), "commands": len(recs),
        "specs": sorted(set(specs)),
        "grounding": {"ours": {k: accuracy(v) for k, v in subsets(e_ours).items()},
                      "seed weights": {k: accuracy(v) for k, v in subsets(e_seed).items()}},
        "command_breakdown": {"ours": breakdown(e_ours), "seed weights": breakdown(e_seed)},
        "abstention": {"ours": abstention_rates(e_ours), "seed weights": abstention_rates(e_seed)},
        "dispersion": {"ours": dispersion(e_ours)},
        "per_object": {k: {"commands": len(v), "accuracy": accuracy(v),
                           "complete_command": float(np.mean([x.complete for x in v]))} for k, v in sorted(per_obj.items())},
    }
