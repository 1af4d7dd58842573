"""The main job: the whole pipeline on an embedded default, end to end, with pictures and a summary.

observed states (procedural cabinet, independent tessellations) → recover joints → bind part names
from simulated proposals → distill the semantic field → ground a scripted set of commands → simulate
in Newton → export language-annotated URDF and USD (with the motion clip) → pictures → summary.
"""

from __future__ import annotations

import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .actuation.targets import format_value
from .asset.model import Asset
from .io import atomic_write_json, atomic_write_text

__all__ = ["DEMO_COMMANDS", "DEMO_ASSET", "run_demo", "DemoReport"]

DEMO_ASSET = ("cabinet", 4)
"""The embedded default: a procedural cabinet with a column of three drawers beside two doors."""

DEMO_COMMANDS: list[tuple[str, str, dict | None]] = [
    ("left/right instance, endpoint", "open the left door", None),
    ("top/bottom instance, endpoint", "pull out the top drawer", None),
    ("ordinal, absolute fraction", "open the second drawer from the top halfway", None),
    ("relation with a reference-only landmark", "open the drawer above the bottom drawer", None),
    ("absolute metric", "open the right door to 30 degrees", None),
    ("two stages, endpoint then relative metric", "open the right door fully, then close it by 20 degrees", None),
    ("two stages, absolute then relative fraction", "open the bottom drawer halfway, then pull it out 25% more", None),
    ("plural", "open both doors", None),
    ("ambiguous: abstains with a question", "open the door", None),
    ("out of range: rejected with its reason", "open the left door by 200 degrees", None),
]
"""(capability shown, command, starting state) of the scripted commands."""


@dataclass
class DemoReport:
    """What the demo did and where it wrote it."""

    out: Path
    rows: list[dict] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    files: dict[str, str] = field(default_factory=dict)
    recovery: dict = field(default_factory=dict)
    binding: dict = field(default_factory=dict)


class _Steps:
    """Progress through the named steps of the pipeline (a tqdm bar when wanted)."""

    def __init__(self, names, progress: bool):
        self.timings: dict[str, float] = {}
        self.bar = None
        if progress:
            from tqdm import tqdm

            self.bar = tqdm(total=len(names), desc="demo", unit="step", leave=True)

    @contextmanager
    def step(self, name: str):
        if self.bar is not None:
            self.bar.set_postfix_str(name)
        t = time.perf_counter()
        yield
        self.timings[name] = time.perf_counter() - t
        if self.bar is not None:
            self.bar.update(1)

    def close(self):
        if self.bar is not None:
            self.bar.close()


_STEPS = ["observe", "recover", "bind + distill", "ground", "simulate", "export", "pictures"]


def observed_states(seed_tess: int = 1):
    """The two observed states of the demo asset, with neutral part names (part_00, ...) and the
    ground truth kept aside for the simulated VLM and the summary."""
    from .data.procedural import generate

    cat, seed = DEMO_ASSET
    pa = generate(cat, seed)
    s0, s1 = pa.states(independent=True, seed=seed_tess)
    rng = np.random.default_rng(seed_tess)
    order = list(s0)
    perm = rng.permutation(len(order))
    rename = {n: f"part_{int(i):02d}" for n, i in zip(order, perm)}
    s0 = {rename[n]: m for n, m in s0.items()}
    s1 = {rename[n]: m for n, m in s1.items()}
    truth = {rename[n]: {"label": pa.labels.get(n), "fine_label": pa.fine_labels.get(n), "noun": pa.nouns.get(n)}
             for n in order}
    return s0, s1, truth, pa


def run_demo(out: str | Path = "out/demo", *, device: str = "cpu", quick: bool = False, progress: bool = True,
             encoder=None, noise: str = "none") -> DemoReport:
    """Run the whole pipeline; write pictures, exports, ``summary.json`` and ``index.html`` under ``out``.

    ``noise`` is the simulated VLM's noise level ("none", "default", "heavy"); the demo shows the
    pipeline with clean proposals by default, and ``benchmarks/bench_binding.py`` measures how naming
    degrades with noise.
    """
    from .asset.recover import recover_articulation
    from .encoders import default_text_encoder
    from .field import label_asset
    from .sim import SimConfig, build_model, export_outcome, simulate
    from .viz import contact_sheet, write_index

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    encoder = encoder or default_text_encoder()
    steps = _Steps(_STEPS, progress)
    report = DemoReport(out=out)
    try:
        with steps.step("observe"):
            s0, s1, truth, pa = observed_states()
        with steps.step("recover"):
            rec = recover_articulation(s0, s1, seed=0)
            asset = Asset(graph=rec.graph, name="demo_cabinet",
                          source=f"procedural:{DEMO_ASSET[0]}:{DEMO_ASSET[1]} observed in two states")
            report.recovery = {"joints": len(rec.graph.movable_joints), "low_confidence": rec.low_confidence,
                               "runtime_s": rec.runtime_s}
        with steps.step("bind + distill"):
            # The simulated VLM reads the ground truth from the parts (it stands in for a real VLM);
            # binding then replaces every label with what the proposals support.
            for name, t in truth.items():
                part = asset.graph.parts[name]
                part.label, part.attributes["fine_label"], part.attributes["noun"] = t["label"], t["fine_label"], t["noun"]
            lab = label_asset(asset, views=4 if quick else 8, noise=noise, seed=0, distill=True,
                              steps=60 if quick else None, device=device, encoder=encoder, progress=False)
            report.binding = lab.to_json()
            asset.save(out / "asset")
        with steps.step("ground"):
            results = []
            for cap, cmd, state in DEMO_COMMANDS:
                results.append((cap, cmd, asset.ground(cmd, state=state, encoder=encoder)))
        with steps.step("simulate"):
            cfg = SimConfig()
            model = build_model(asset, config=cfg, device=device)
            sims = []
            for cap, cmd, res in results:
                sims.append(simulate(asset, res, model=model, seconds_per_stage=0.5 if quick else 1.0))
        with steps.step("export"):
            show = next(i for i, (_, c, _) in enumerate(results) if c.startswith("open the right door fully"))
            report.files.update(export_outcome(asset, sims[show], configuration=results[show][2].configuration,
                                               urdf=out / "demo_cabinet.urdf", usd=out / "demo_cabinet.usda"))
        with steps.step("pictures"):
            pics = _pictures(asset, results, rec, lab, out, device, quick)
            report.files.update({cap: str(p) for cap, p in pics})
            sheet = contact_sheet([p for _, p in pics], out / "contact_sheet.png")
            write_index(pics, out / "index.html", title="artlang_warp demo")
            report.files["contact_sheet"] = str(sheet)
            report.files["index"] = str(out / "index.html")
    finally:
        steps.close()
    report.timings = steps.timings
    for (cap, cmd, res), sim in zip(results, sims):
        for d in res.directives:
            if not d.actionable:
                continue
            r = next((x for x in sim.directives if x.get("joint") == d.joint and x.get("id") == d.id), None)
            report.rows.append({
                "capability": cap, "command": cmd, "id": d.id, "stage": d.stage, "status": d.status.value,
                "part": d.part, "label": d.label, "truth": truth.get(d.part, {}).get("label") if d.part else None,
                "joint": d.joint, "target": None if d.target is None else d.target.value,
                "unit": None if d.target is None else d.target.unit,
                "reached": None if r is None else r.get("reached"), "question": d.question, "reason": d.reason})
    atomic_write_json(out / "summary.json", {"rows": report.rows, "timings": report.timings, "files": report.files,
                                              "recovery": report.recovery, "binding": report.binding})
    atomic_write_text(out / "summary.txt", summary_table(report.rows))
    return report


def _pictures(asset, results, rec, lab, out: Path, device: str, quick: bool):
    from .viz import abstention_picture, before_after_picture, sweep_picture
    from .viz.binding_picture import binding_picture

    pics = []
    ref = out / "00_reference_view.png"
    binding_picture(asset, lab.binding, ref, device=device)
    pics.append(("reference view: proposals and bound names", ref))
    for i, (cap, cmd, res) in enumerate(results, 1):
        pics.append((f"{cap}: \"{cmd}\"", before_after_picture(asset, res, out / f"{i:02d}_command.png", device=device)))
        if res.abstained:
            pics.append((f"abstention: \"{cmd}\"", abstention_picture(asset, res, out / f"{i:02d}_abstention.png",
                                                                     device=device)))
    door = next((d.joint for _, _, r in results for d in r.executed if d.label and "door" in d.label), None)
    if door is not None:
        pics.append(("actuation sweep s ∈ [−1, 1] (Eq. linear_fraction)", sweep_picture(asset, door, out / "90_sweep.png",
                                                                                      device=device)))
    return pics


def summary_table(rows: list[dict]) -> str:
    """The summary a person reads: command, part, target, reached, status."""
    head = f"{'command':<58} {'part (bound label)':<30} {'target':>9} {'reached':>9}  status"
    lines = [head, "-" * len(head)]
    for r in rows:
        part = "-" if r["part"] is None else f"{r['part']} ({r['label'] or '?'})"
        tgt = "-" if r["target"] is None else format_value(r["target"], r["unit"])
        got = "-" if r["reached"] is None else format_value(r["reached"], r["unit"])
        note = r["status"]
        if r["status"] == "abstained" and r["question"]:
            note += f": {r['question']}"
        elif r["status"] == "rejected" and r["reason"]:
            note += f": {r['reason']}"
        cmd = r["command"] if len(r["command"]) <= 58 else r["command"][:55] + "..."
        lines.append(f"{cmd:<58} {part:<30} {tgt:>9} {got:>9}  {note}")
    return "\n".join(lines) + "\n"
