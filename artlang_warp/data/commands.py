"""Procedural command dataset: commands over procedural assets with their ground truth.

``generate(seed)`` draws 100 procedural objects (every category, seeds from ``seed``), splits them
70/15/15 by object, and writes about 9,000 commands whose composition follows the seed's Table
supp_dataset_stats: single and multi-directive commands, relational chains with reference-only
landmarks, sibling collisions, paraphrases, ambiguous bare nouns and partial names (must abstain),
absent referents (null), incompatible actions, units and ranges (reject), all five magnitude types
of Eq. typed_target, and the camera, object and user frames. A second, composition split holds out
whole compositions (kind × relation × magnitude types × frames × directive and stage counts), so
its train and test compositions are disjoint. Everything is a pure function of the seed.

JSONL schema (one record per line, ``SCHEMA_VERSION`` = 1)::

    schema             int    1
    id                 str    "cmd-000123" (unique)
    object             str    asset spec for ``load_asset`` ("procedural:cabinet:4217") or
                              "partnet:<id>" for PartNet-Mobility objects
    category           str    procedural category / PartNet category word
    split              str    object split: "train" | "val" | "test"
    composition        str    "kind|d<directives>|s<stages>|<relations>|<magnitude types>|<frames>"
    composition_split  str    "train" | "val" | "test" (compositions are disjoint across them)
    kind               str    one of KINDS
    tags               [str]  finer properties: paraphrase, ordinal, ordinal_long, object_frame,
                              user_frame, adjacent (other candidates lie in the relation's direction),
                              chain, between, partial_name, polite, verb_paraphrase, anaphora, ...
    hard               bool   the "Hard" subset of Table supp_grounding_ablations (see HARD_TAGS)
    repeated_parts     bool   a referent has a sibling with the same noun
    command            str    the command text
    state              {joint: float}  initial joint values (rad or m); omitted joints at rest
    graph              the ground-truth directive graph, in ``DirectiveGraph.to_json()`` form
                       (``graph_from_json`` rebuilds it): directives in textual order, landmarks
                       after the expression they constrain, relations (source, target, relation)
    outcomes           one entry per graph directive, same order:
        id             int    directive id
        status         str    "executed" | "abstained" | "rejected" (landmarks: "executed")
        part           str|None  the part it denotes (None when ambiguous or absent)
        joint          str|None  that part's driving joint (None for landmarks)
        candidates     [str]  parts the expression fits (several when it must abstain)
        targets        [float] acceptable joint targets of an executed action (two for a "turn by"
                              without a direction: either sense)
        unit           str|None "rad" | "m"
        reason         str|None "ambiguous" | "absent" | "incompatible" | "fixed" | "unit" |
                              "out_of_range" | None

``write_jsonl``/``read_jsonl`` store and load records; ``dataset_stats`` summarises them.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from ..asset.graph import JointType
from ..language.graph import (
    Action,
    Direction,
    Directive,
    DirectiveGraph,
    Frame,
    Magnitude,
    MagnitudeType,
    Ordinal,
    Relation,
    RelationType,
    Side,
)
from .commands_builder import (
    CommandBuilder,
    CommandSpec,
    DirectiveSpec,
    fraction_of_the_way,
    percent,
)
from .commands_templates import (
    POLITE,
    ObjectView,
    RefExpr,
    label_expr,
    paraphrase_expr,
    view_from_asset,
)

__all__ = [
    "HARD_TAGS",
    "KINDS",
    "SCHEMA_VERSION",
    "dataset_objects",
    "dataset_stats",
    "generate",
    "generate_for_view",
    "graph_from_json",
    "object_view",
    "paraphrase_set",
    "read_jsonl",
    "split_records",
    "stress_subset",
    "write_jsonl",
]

SCHEMA_VERSION = 1
KINDS = ("single", "magnitude", "paraphrase", "ordinal", "frame", "relational", "chain", "multi", "anaphora",
         "ambiguous", "null", "reject")
"""Command kinds, with the weights ``_KIND_WEIGHTS`` they are drawn with (renormalised over the kinds
an object supports)."""
_KIND_WEIGHTS = {"single": 0.10, "magnitude": 0.17, "paraphrase": 0.10, "ordinal": 0.05, "frame": 0.07,
                 "relational": 0.12, "chain": 0.04, "multi": 0.13, "anaphora": 0.05, "ambiguous": 0.08,
                 "null": 0.03, "reject": 0.06}
HARD_TAGS = frozenset({"chain", "adjacent", "object_frame", "ordinal_long", "partial_name", "three_directives",
                       "between", "superlative"})
"""A command is hard when it carries one of these tags."""

_SPLITS = ("train", "val", "test")


# ----------------------------------------------------------------------------- records
def _directives_json(cmd: CommandSpec, view: ObjectView) -> tuple[dict, list[dict]]:
    """Flatten the command's expressions (landmarks after what they constrain) into graph JSON and
    per-directive outcomes."""
    directives: list[dict] = []
    outcomes: list[dict] = []
    relations: list[dict] = []

    def add(re: RefExpr, d: DirectiveSpec | None, stage: int) -> int:
        idx = len(directives)
        actionable = d is not None
        mag = d.mag if d is not None else ("endpoint", None, None, False)
        directives.append({
            "id": idx, "text": re.text, "head": re.head, "modifiers": list(re.modifiers),
            "ordinal": None if re.ordinal is None else {"index": re.ordinal[0], "from": re.ordinal[1],
                                                        "explicit": re.ordinal[2]},
            "action": d.action if d is not None else None,
            "direction": d.direction if d is not None else None,
            "magnitude": {"type": mag[0], "value": mag[1], "unit": mag[2], "vague": mag[3]},
            "frame": re.frame, "stage": stage, "actionable": actionable, "plural": False, "confidence": 1.0,
            "superlative": re.superlative, "attributes": list(re.attributes), "refers_to": d.refers_to if d is not None else None,
            "exclude": [], "owner": re.owner, "count": None, "negated": False,
            "verb": d.verb if d is not None else None,
        })
        part = view.parts.get(re.part) if re.part else None
        if d is not None:
            status, reason, targets = d.status, d.reason, [float(t) for t in d.targets]
            joint = part.joint if part is not None else None
            unit = part.unit if part is not None else None
            if status != "executed":
                targets = []
        else:
            status, reason, targets, joint, unit = "executed", None, [], None, None
        outcomes.append({"id": idx, "status": status, "part": re.part, "joint": joint,
                         "candidates": list(re.candidates), "targets": targets, "unit": unit, "reason": reason})
        for rel, lm in re.relations:
            j = add(lm, None, stage)
            relations.append({"source": idx, "target": j, "relation": rel.value, "frame": "camera"})
        return idx

    for d in cmd.dirs:
        add(d.re, d, d.stage)
    return {"command": cmd.text, "directives": directives, "relations": relations}, outcomes


def _composition(cmd: CommandSpec, graph: dict) -> str:
    ds = graph["directives"]
    acts = [d for d in ds if d["actionable"]]
    rels = sorted({r["relation"] for r in graph["relations"]})
    mags = sorted({d["magnitude"]["type"] for d in acts})
    frames = sorted({d["frame"] for d in ds})
    stages = len({d["stage"] for d in ds})
    return f"{cmd.kind}|d{len(acts)}|s{stages}|{'+'.join(rels) or '-'}|{'+'.join(mags)}|{'+'.join(frames)}"


def _record(cmd: CommandSpec, view: ObjectView, category: str) -> dict:
    graph, outcomes = _directives_json(cmd, view)
    tags = set(cmd.tags)
    for d in cmd.dirs:
        tags |= d.re.tags
        for _, lm in d.re.relations:
            tags |= lm.tags
    repeated = False
    for o in outcomes:
        names = o["candidates"] or ([o["part"]] if o["part"] else [])
        for n in names:
            if n in view.parts and len(view.by_noun(view.parts[n].noun)) >= 2:
                repeated = True
    return {
        "schema": SCHEMA_VERSION, "id": "", "object": view.spec, "category": category, "split": "",
        "composition": _composition(cmd, graph), "composition_split": "", "kind": cmd.kind,
        "tags": sorted(tags), "hard": bool(tags & HARD_TAGS), "repeated_parts": repeated,
        "command": cmd.text, "state": dict(sorted(cmd.state.items())), "graph": graph, "outcomes": outcomes,
    }


def generate_for_view(view: ObjectView, n: int, seed: int, *, category: str | None = None,
                      allow_press: bool = True) -> list[dict]:
    """``n`` distinct commands on one object (fewer when the object cannot support that many)."""
    rng = np.random.default_rng(seed)
    gen = CommandBuilder(view, rng, allow_press=allow_press)
    if not gen.referents:
        return []
    kinds = gen.feasible()
    w = np.array([_KIND_WEIGHTS[k] for k in kinds])
    w = w / w.sum()
    out, seen = [], set()
    tries = 0
    while len(out) < n and tries < 12 * n:
        tries += 1
        kind = kinds[int(rng.choice(len(kinds), p=w))]
        cmd = gen.make(kind)
        if cmd is None or cmd.text in seen:
            continue
        seen.add(cmd.text)
        out.append(_record(cmd, view, category or view.category))
    return out


# ----------------------------------------------------------------------------- dataset
def dataset_objects(seed: int = 0, n_objects: int = 100) -> list[tuple[str, str, str]]:
    """(asset spec, category, object split) for ``n_objects`` procedural objects.

    Categories go round-robin (in an order shuffled by ``seed``), each object with its own seed; the
    object split deals positions 0–13 of every 20 to train, 14–16 to val and 17–19 to test (70/15/15),
    so every split mixes categories.
    """
    from .procedural import CATEGORIES

    rng = np.random.default_rng(seed)
    cats = [CATEGORIES[i] for i in rng.permutation(len(CATEGORIES))]
    objs = []
    used = set()
    for i in range(n_objects):
        cat = cats[i % len(cats)]
        s = int(rng.integers(0, 100_000))
        while (cat, s) in used:
            s += 1
        used.add((cat, s))
        r = i % 20
        split = "train" if r < 14 else ("val" if r < 17 else "test")
        objs.append((f"procedural:{cat}:{s}", cat, split))
    return objs


def object_view(spec: str) -> ObjectView:
    """The ground-truth view of ``spec`` ("procedural:CAT:SEED" or "partnet:<id>")."""
    from ..asset import load_asset

    if spec.startswith("partnet:"):
        from ..asset.load import load_asset as _load

        return view_from_asset(_load(partnet_path(spec)), spec)
    return view_from_asset(load_asset(spec), spec)


def _default_partnet() -> str:
    return str(Path(__file__).resolve().parents[2].parent / "shared" / "data" / "partnet_mobility")


def partnet_root() -> Path:
    """The PartNet-Mobility folder: ``$ARTLANG_PARTNET_DIR``, else ../shared/data/partnet_mobility."""
    return Path(os.environ.get("ARTLANG_PARTNET_DIR", _default_partnet()))


def partnet_ids(root: str | os.PathLike | None = None) -> list[str]:
    """The object ids (folders with a ``mobility.urdf``) under ``root`` (default :func:`partnet_root`)."""
    root = Path(root) if root is not None else partnet_root()
    return sorted(p.name for p in root.iterdir() if (p / "mobility.urdf").is_file()) if root.is_dir() else []


def partnet_path(spec: str, root: str | os.PathLike | None = None) -> Path:
    """The folder of ``partnet:ID`` under ``root`` (default :func:`partnet_root`)."""
    return (Path(root) if root is not None else partnet_root()) / spec.split(":", 1)[1]


def generate(seed: int = 0, *, n_objects: int = 100, n_commands: int = 9000, progress: bool = False) -> list[dict]:
    """The procedural command dataset (see the module docstring), a pure function of its arguments."""
    objs = dataset_objects(seed, n_objects)
    views = []
    it = objs
    if progress:
        from tqdm import tqdm

        it = tqdm(objs, desc="objects", unit="obj")
    for spec, cat, split in it:
        views.append((object_view(spec), cat, split))
    weights = np.array([8.0 + 12.0 * len(CommandBuilder(v, np.random.default_rng(0)).referents) for v, _, _ in views])
    counts = np.maximum(10, np.round(weights / weights.sum() * n_commands)).astype(int)
    records = []
    for k, ((view, cat, split), n) in enumerate(zip(views, counts)):
        obj_seed = int(np.random.default_rng([seed, k]).integers(2**31))
        recs = generate_for_view(view, int(n), obj_seed, category=cat)
        for r in recs:
            r["split"] = split
        records += recs
    for i, r in enumerate(records):
        r["id"] = f"cmd-{i:06d}"
    assign_composition_splits(records, seed)
    return records


def assign_composition_splits(records: list[dict], seed: int, fractions=(0.7, 0.15, 0.15)) -> None:
    """Give every composition one split, greedily towards ``fractions`` of the commands (in an order
    shuffled by ``seed``), so that no composition appears in two splits."""
    counts: dict[str, int] = {}
    for r in records:
        counts[r["composition"]] = counts.get(r["composition"], 0) + 1
    comps = sorted(counts)
    rng = np.random.default_rng([seed, 1])
    order = [comps[i] for i in rng.permutation(len(comps))]
    total = sum(counts.values())
    have = np.zeros(3)
    target = np.asarray(fractions) * total
    where = {}
    for c in order:
        k = int(np.argmax(target - have))
        where[c] = _SPLITS[k]
        have[k] += counts[c]
    for r in records:
        r["composition_split"] = where[r["composition"]]


def split_records(records: Sequence[dict], split: str, *, by: str = "object") -> list[dict]:
    """Records of one split; ``by`` "object" (the ``split`` field) or "composition"."""
    key = "split" if by == "object" else "composition_split"
    return [r for r in records if r[key] == split]


def write_jsonl(records: Iterable[dict], path) -> Path:
    """Write records one JSON object per line (UTF-8); returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", encoding="utf-8") as f:
        for r in records:
            f.write(json.dumps(r, sort_keys=True, separators=(",", ":")) + "\n")
    return path


def read_jsonl(path) -> list[dict]:
    """Records written by ``write_jsonl``; raises ValueError on a record of another schema version."""
    out = []
    with Path(path).open(encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            if not line.strip():
                continue
            r = json.loads(line)
            if r.get("schema") != SCHEMA_VERSION:
                raise ValueError(f"{path}:{n}: schema {r.get('schema')!r}, expected {SCHEMA_VERSION}")
            out.append(r)
    return out


def graph_from_json(g: dict) -> DirectiveGraph:
    """The ``DirectiveGraph`` of a record's ``graph`` field (the oracle parse)."""
    ds = []
    for d in g["directives"]:
        m = d["magnitude"]
        o = d.get("ordinal")
        ds.append(Directive(
            id=d["id"], text=d["text"], head=d["head"], modifiers=list(d["modifiers"]),
            superlative=bool(d.get("superlative", False)), attributes=list(d.get("attributes", [])),
            ordinal=None if o is None else Ordinal(o["index"], Side(o["from"]), o.get("explicit", True)),
            action=None if d["action"] is None else Action(d["action"]),
            direction=None if d.get("direction") is None else Direction(d["direction"]),
            magnitude=Magnitude(MagnitudeType(m["type"]), m.get("value"), m.get("unit"), bool(m.get("vague", False))),
            frame=Frame(d["frame"]), stage=int(d["stage"]), actionable=bool(d["actionable"]),
            plural=bool(d.get("plural", False)), confidence=float(d.get("confidence", 1.0)),
            refers_to=d.get("refers_to"), exclude=list(d.get("exclude", [])), owner=d.get("owner"),
            count=d.get("count"), negated=bool(d.get("negated", False)), verb=d.get("verb")))
    rels = [Relation(r["source"], r["target"], RelationType(r["relation"]), Frame(r.get("frame", "camera")))
            for r in g["relations"]]
    return DirectiveGraph(g["command"], ds, rels)


def dataset_stats(records: Sequence[dict]) -> dict:
    """Counts in the shape of the seed's Table supp_dataset_stats."""
    n = len(records)
    objs = {r["object"] for r in records}
    by_split = {s: sum(1 for r in records if r["split"] == s) for s in _SPLITS}
    obj_split = {s: len({r["object"] for r in records if r["split"] == s}) for s in _SPLITS}
    kinds = {k: sum(1 for r in records if r["kind"] == k) for k in KINDS}
    mags = {}
    frames = {}
    for r in records:
        for d in r["graph"]["directives"]:
            if d["actionable"]:
                mags[d["magnitude"]["type"]] = mags.get(d["magnitude"]["type"], 0) + 1
            frames[d["frame"]] = frames.get(d["frame"], 0) + 1
    multi = sum(1 for r in records if sum(d["actionable"] for d in r["graph"]["directives"]) > 1)
    return {
        "objects": len(objs), "object_split": obj_split, "commands": n, "commands_by_split": by_split,
        "null_fraction": sum(1 for r in records if r["kind"] == "null") / max(n, 1),
        "repeated_parts_fraction": sum(1 for r in records if r["repeated_parts"]) / max(n, 1),
        "multi_directive_fraction": multi / max(n, 1),
        "relational_fraction": sum(1 for r in records if r["graph"]["relations"]) / max(n, 1),
        "hard_fraction": sum(1 for r in records if r["hard"]) / max(n, 1),
        "kinds": kinds, "magnitude_types": dict(sorted(mags.items())), "frames": dict(sorted(frames.items())),
        "compositions": len({r["composition"] for r in records}),
        "compositions_by_split": {s: len({r["composition"] for r in records if r["composition_split"] == s})
                                  for s in _SPLITS},
    }


def stress_subset(records: Sequence[dict], *, abstain_fraction: float = 0.3, seed: int = 0) -> list[dict]:
    """Single-directive commands of which ``abstain_fraction`` must abstain (ambiguous names) and the
    rest are resolvable spatial names of parts with siblings (Table supp_ambiguity)."""
    amb = [r for r in records if r["kind"] == "ambiguous"]
    res = [r for r in records if r["kind"] in ("single", "paraphrase", "ordinal", "frame", "magnitude")
           and r["repeated_parts"] and len(r["outcomes"]) == 1]
    rng = np.random.default_rng([seed, 2])
    n_res = len(res)
    n_amb = min(len(amb), int(round(n_res * abstain_fraction / (1 - abstain_fraction))))
    if n_amb < len(amb):
        amb = [amb[i] for i in sorted(rng.choice(len(amb), n_amb, replace=False))]
    else:
        n_res = min(n_res, int(round(len(amb) * (1 - abstain_fraction) / abstain_fraction)))
        res = [res[i] for i in sorted(rng.choice(len(res), n_res, replace=False))]
    return amb + res


def paraphrase_set(views: Sequence[ObjectView], *, seed: int = 0, per_object: int = 6, variants: int = 4) -> list[dict]:
    """Groups of commands with one meaning (Table supp_nl_normalize): a canonical command and
    ``variants`` paraphrases (verb, name, politeness and amount wording) per group; each record has
    the fields of the dataset plus ``group`` and ``canonical`` (bool)."""
    rng = np.random.default_rng([seed, 3])
    out = []
    g_id = 0
    for view in views:
        gen = CommandBuilder(view, rng)
        parts = [p for p in gen.referents if p.openable]
        for _ in range(per_object):
            if not parts:
                break
            p = gen.choice(parts)
            act = gen.choice(["open", "close"])
            mt = gen.choice(["endpoint", "absolute_fraction"])
            base = CommandSpec("", [], "paraphrase")
            first = gen.clause(base, label_expr(p), p, act, mt)
            if first is None:
                continue
            text, d = first
            v0 = d.mag[1]
            group = [(text, d, base.state, True)]
            for _ in range(variants * 3):
                if len(group) > variants:
                    break
                c = CommandSpec("", [], "paraphrase")
                re = paraphrase_expr(view, p, rng) or label_expr(p)
                dd = DirectiveSpec(re=re, action=act, stage=1)
                c.state = dict(base.state)
                dd.mag, dd.targets = d.mag, list(d.targets)
                verb, direction, pattern = gen.verb(act, p, True)
                if direction is not None and (p.jtype is JointType.PRISMATIC or direction in ("up", "down")):
                    dd.direction = direction
                dd.verb = verb
                t = pattern.format(v=verb, re=re.text)
                if mt == "absolute_fraction":
                    w = v0 if act == "open" else 1.0 - v0
                    t += " " + gen.choice([f"to {percent(v0)}%", fraction_of_the_way(w), f"{percent(w)}% of the way",
                                           f"{percent(v0)} percent open" if act == "open" else fraction_of_the_way(w)])
                elif act == "open" and rng.random() < 0.4:
                    t += " " + gen.choice(["fully", "all the way", "completely"])
                if rng.random() < 0.5:
                    t = gen.choice(POLITE).format(c=t)
                if t not in [x[0] for x in group]:
                    group.append((t, dd, c.state, False))
            for t, dd, st, canonical in group:
                c = CommandSpec(t, [dd], "paraphrase", dict(st))
                r = _record(c, view, view.category)
                r["group"] = g_id
                r["canonical"] = canonical
                r["id"] = f"para-{len(out):05d}"
                out.append(r)
            g_id += 1
    return out


def _digest(records: Sequence[dict]) -> str:
    """SHA-256 of the records' canonical JSON (used to check determinism)."""
    h = hashlib.sha256()
    for r in records:
        h.update(json.dumps(r, sort_keys=True).encode())
    return h.hexdigest()
