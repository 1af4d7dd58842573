"""Benchmark of part binding and the semantic field.

Sections (``--sections``, default all):

* ``naming``: naming accuracy of the binding (Eqs. proposal_cost, partial_matching) on 50 procedural
  assets (category ``CATEGORIES[i % 16]``, seed i) and on the PartNet-Mobility objects in
  ../shared (three noise seeds each) at the noise levels none / default / heavy of the simulated
  VLM, for the method's cost and the ablation costs of Table supp_binding_variants. Movable parts
  with a ground-truth noun are scored named-correct, named-wrong or unnamed (generic label).
* ``timing``: distillation time per asset (Eq. field_distillation; 8 views, 128² renders, Adam until
  the loss plateaus) on ``--device``. The text space is a 384-d hashing encoder so that the workload
  equals MiniLM's without needing its weights on the machine that runs it.
* ``probes``: grounding accuracy of the semantic score with the field only, the anchor only and
  both (Eq. semantic_score, Table supp_anchor_field) on constructed probes over distilled fields:
  "anchor-decisive" same-noun siblings (identical bound anchors; only the field tells the queried
  sibling), "field-decisive" probes where a distractor's field matches the query (only the anchor
  is right), and "consistent" probes where both are right.

Prints tables, writes ``benchmarks/out/bench_binding[_DEVICE].json`` and, on the CPU, rewrites
``benchmarks/RESULTS_field.md``.

    python benchmarks/bench_binding.py                       # everything on the CPU
    python benchmarks/bench_binding.py --sections timing --device cuda:0
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("WARP_CACHE_PATH", str(ROOT / ".cache" / "warp"))
os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from artlang_warp.data import CATEGORIES  # noqa: E402
from artlang_warp.encoders import HashingTextEncoder, default_text_encoder  # noqa: E402
from artlang_warp.encoders.vlm import SimulatedVLM  # noqa: E402
from artlang_warp.eval.alignment import load_quietly as _load  # noqa: E402
from artlang_warp.eval.field_tables import (  # noqa: E402
    LEVELS,
    SEED_TABLE,
    VARIANTS,
    anchor_field_probes,
    naming_variants,
)
from artlang_warp.field import distill_field  # noqa: E402

PARTNET = ROOT.parent / "shared" / "data" / "partnet_mobility"
OUT = ROOT / "benchmarks" / "out"


def _procedural(count: int) -> list[str]:
    return [f"procedural:{CATEGORIES[i % len(CATEGORIES)]}:{i}" for i in range(count)]


def _partnet() -> list[str]:
    if not PARTNET.is_dir():
        return []
    return [str(p) for p in sorted(PARTNET.iterdir()) if (p / "mobility.urdf").is_file()]


# ------------------------------------------------------------------------------------ timing
TIMING_ASSETS = ["procedural:cabinet:3", "procedural:dresser:1", "procedural:fridge:2", "procedural:microwave:4",
                 "procedural:oven:5", "procedural:laptop:6"]
TIMING_PARTNET = ["44781", "7167", "12036"]


def bench_timing(device: str, renderers: list[str], assets: list[str]) -> dict:
    enc = HashingTextEncoder(384)
    rows = []
    for src in assets:
        asset = _load(src)
        vlm = SimulatedVLM(asset, encoder=enc, noise="default", seed=0)
        for renderer in renderers:
            t0 = time.perf_counter()
            res = distill_field(asset, vlm, views=8, device=device, renderer=renderer, seed=0)
            total = time.perf_counter() - t0
            s = res.summary()
            s.update(asset=Path(src).name if os.sep in src else src, total_seconds=round(total, 3),
                     seconds_per_step=round(res.seconds / max(res.steps, 1), 5), dim=384)
            rows.append(s)
            print(f"  {s['asset']:<28} {renderer:<7} {s['samples']:>6} samples {s['steps']:>5} steps "
                  f"{s['seconds']:>8.2f} s ({s['seconds_per_step'] * 1e3:.1f} ms/step), setup {s['setup_seconds']:.2f} s")
    return {"device": device, "rows": rows}


def warp_cpu_step(asset_src: str = "procedural:cabinet:3", steps: int = 2) -> dict:
    """Seconds per step of the Warp-kernel renderer on the CPU (8 views, 128², 384-d)."""
    asset = _load(asset_src)
    vlm = SimulatedVLM(asset, encoder=HashingTextEncoder(384), noise="default", seed=0)
    res = distill_field(asset, vlm, views=8, steps=steps, renderer="warp", device="cpu")
    return {"asset": asset_src, "steps": steps, "seconds_per_step": res.seconds / steps}


# ------------------------------------------------------------------------------------ report
def _fmt(x: float) -> str:
    return "—" if x != x else f"{x:.3f}"


def naming_table(naming: dict) -> list[str]:
    lines = []
    for dname, d in naming.items():
        v = d["variants"][next(iter(VARIANTS))]
        lines += [f"**{dname}** ({d['runs']} runs; movable parts with a ground-truth noun)", "",
                  "| noise | parts | named correct | named wrong | unnamed | naming accuracy |",
                  "|---|---:|---:|---:|---:|---:|"]
        for lvl in LEVELS:
            s = v[lvl]
            lines.append(f"| {lvl} | {s['total']} | {s['named_correct']} | {s['named_wrong']} | {s['unnamed']} | "
                         f"{_fmt(s['accuracy'])} |")
        lines += ["", f"Binding-cost variants (Table supp_binding_variants), naming accuracy, {dname}:", "",
                  "| cost | " + " | ".join(LEVELS) + " |", "|---|" + "---:|" * len(LEVELS)]
        for vname, vd in d["variants"].items():
            lines.append(f"| {vname} | " + " | ".join(
                f"{_fmt(vd[lvl]['accuracy'])} ({vd[lvl]['named_wrong']} wrong)" for lvl in LEVELS) + " |")
        lines.append("")
    return lines


def timing_table(timing: dict) -> list[str]:
    lines = ["| asset | renderer | samples | steps | optimisation s | ms/step | setup s |",
             "|---|---|---:|---:|---:|---:|---:|"]
    for r in timing["rows"]:
        name = f"partnet:{r['asset']}" if str(r["asset"]).isdigit() else r["asset"]
        lines.append(f"| {name} | {r['renderer']} | {r['samples']} | {r['steps']} | {r['seconds']:.2f} | "
                     f"{r['seconds_per_step'] * 1e3:.1f} | {r['setup_seconds']:.2f} |")
    secs = [r["seconds"] + r["setup_seconds"] for r in timing["rows"]]
    lines += ["", f"Mean per asset (optimisation + setup): {np.mean(secs):.1f} s, median {np.median(secs):.1f} s."]
    return lines


def probe_table(probes: dict) -> list[str]:
    acc = probes["accuracy"]
    lines = ["| probe set | n | field-only | anchor-only | combined | seed: field / anchor / combined |",
             "|---|---:|---:|---:|---:|---|"]
    for k in ("anchor-decisive", "field-decisive", "consistent"):
        seed = " / ".join(f"{x:.3f}" for x in SEED_TABLE[k])
        lines.append(f"| {k} | {acc[k]['count']} | {_fmt(acc[k]['field'])} | {_fmt(acc[k]['anchor'])} | "
                     f"{_fmt(acc[k]['combined'])} | {seed} |")
    return lines


def write_results(doc: dict, path: Path) -> None:
    lines = ["# Binding and semantic field: measured numbers", "",
             f"Machine: {doc['machine']}. Produced by `python benchmarks/bench_binding.py`; raw numbers in "
             "`benchmarks/out/bench_binding.json`.", "",
             "The vision-language model is the simulated VLM (`artlang_warp.encoders.vlm.SimulatedVLM`): it answers "
             "from the assets' ground-truth labels, degraded by its seeded noise model, and stands in for the seed's "
             "FG-CLIP2 features and proposal VLM. These numbers measure the binding and distillation machinery "
             "under that noise model, not a real VLM's perception.", ""]
    if "naming" in doc:
        lines += ["## Naming accuracy of the binding", ""] + naming_table(doc["naming"])
    if "timing" in doc:
        lines += ["## Distillation time per asset", "",
                  "8 orbit views, 128×128 renders, 384-d features (hashing text space: same workload as MiniLM), "
                  "Adam lr 1e-3 until the 25-step mean loss improves by less than 0.1 %.", "",
                  f"CPU ({doc['machine']}):", ""] + timing_table(doc["timing"])
        if "warp_cpu_step" in doc:
            w = doc["warp_cpu_step"]
            lines += ["", f"The Warp-kernel renderer on this CPU: {w['seconds_per_step']:.1f} s per step "
                          f"({w['asset']}), which is why the CPU default is the sparse renderer."]
        gpu = OUT / "bench_binding_cuda.json"
        if gpu.is_file():
            g = json.loads(gpu.read_text())
            lines += ["", f"GPU ({g['machine']}):", ""] + timing_table(g["timing"])
        else:
            lines += ["", "GPU: not measured yet. On a CUDA machine with the package installed, "
                          "`python benchmarks/bench_binding.py --sections timing --device cuda:0 --encoder hashing` "
                          "writes `benchmarks/out/bench_binding_cuda.json` (Warp-kernel and sparse renderers); "
                          "`python benchmarks/bench_binding.py --report-only` then adds it here."]
        lines.append("")
    if "probes" in doc:
        p = doc["probes"]
        lines += ["## Anchor, field and combined semantic scores (Table supp_anchor_field)", "",
                  "Accuracy of the argmax of the semantic score over all parts (ties broken at random, seeded), on "
                  f"fields distilled from the simulated VLM's dense maps ({p['image_size']}² renders, 8 views, "
                  "feature noise σ = 0.5, blur 1 px); anchors from an oracle binding. MiniLM text space.", ""]
        lines += probe_table(p)
        lines += ["", "anchor-decisive: same-noun siblings with identical bound anchors, each sibling's dense "
                      "features carrying a distinct attribute (\"open the glass door\"), so only the field tells "
                      "them apart (anchor-only is at chance, 1/siblings). field-decisive: the target's dense features "
                      "are confused with another noun while a distractor's field matches the query; the anchors are "
                      "right. consistent: both cues right. The seed's numbers are read as (field-only, anchor-only, "
                      "combined) per probe set, in the order the issue lists them."]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sections", default="naming,timing,probes")
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--quick", action="store_true", help="small counts, for a smoke run")
    ap.add_argument("--encoder", choices=["minilm", "hashing"], default="minilm")
    ap.add_argument("--no-results", action="store_true", help="do not rewrite RESULTS_field.md")
    ap.add_argument("--merge", action="store_true", help="keep the other sections of the existing JSON")
    ap.add_argument("--report-only", action="store_true", help="rewrite RESULTS_field.md from the saved JSON")
    args = ap.parse_args(argv)
    if args.report_only:
        write_results(json.loads((OUT / "bench_binding.json").read_text(encoding="utf-8")),
                      ROOT / "benchmarks" / "RESULTS_field.md")
        return 0
    sections = set(args.sections.split(","))
    encoder = HashingTextEncoder(384) if args.encoder == "hashing" else default_text_encoder()
    import torch

    machine = f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores"
    if args.device.startswith("cuda"):
        machine = torch.cuda.get_device_name(0)
    elif hasattr(os, "getloadavg"):
        machine += f", load average {os.getloadavg()[0]:.1f} at the start"
    suffix = "" if args.device == "cpu" else "_cuda"
    json_path = OUT / f"bench_binding{suffix}.json"
    doc: dict = {}
    if args.merge and json_path.is_file():  # keep the sections this run does not redo
        doc = json.loads(json_path.read_text(encoding="utf-8"))
    doc.update({"machine": machine, "device": args.device, "encoder": encoder.name})
    OUT.mkdir(parents=True, exist_ok=True)
    if "naming" in sections:
        print("naming accuracy ...")
        doc["naming"] = naming_variants(encoder, {"procedural": [(s, i) for i, s in enumerate(_procedural(6 if args.quick else 50))],
                                                "partnet": [(s, k) for s in _partnet() for k in range(1 if args.quick else 3)]})
        print("\n".join(naming_table(doc["naming"])))
    if "timing" in sections:
        print("distillation time ...")
        assets = TIMING_ASSETS[:2] if args.quick else TIMING_ASSETS + [str(PARTNET / i) for i in TIMING_PARTNET
                                                                       if (PARTNET / i).is_dir()]
        renderers = ["warp", "sparse"] if args.device.startswith("cuda") else ["sparse"]
        doc["timing"] = bench_timing(args.device, renderers, assets)
        if args.device == "cpu" and not args.quick:
            doc["warp_cpu_step"] = warp_cpu_step()
        print("\n".join(timing_table(doc["timing"])))
    if "probes" in sections:
        print("anchor / field / combined probes ...")
        doc["probes"] = anchor_field_probes(encoder, size=64 if args.quick else 96, device=args.device, quick=args.quick)
        print("\n".join(probe_table(doc["probes"])))
    json_path.write_text(json.dumps(doc, indent=1, default=float), encoding="utf-8")
    if args.device == "cpu" and not args.no_results and not args.quick:
        write_results(doc, ROOT / "benchmarks" / "RESULTS_field.md")
        print(f"wrote {json_path} and benchmarks/RESULTS_field.md")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
