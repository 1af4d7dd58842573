"""Benchmark of mesh-input joint recovery (artlang_warp.asset.recover) against the seed's Table mesh.

Data:
* procedural assets (``artlang_warp.data.procedural``), category i mod 16 with seed i. Condition
  "clean": both states as meshes, state 1 tessellated afresh (``states(independent=True)``).
  Conditions "noise 1 mm" / "noise 5 mm": both states as point clouds of ``--points`` samples per
  part drawn independently from those meshes, plus isotropic Gaussian noise of σ per coordinate.
* the PartNet-Mobility objects in ../shared, posed at their two limits (lower, upper; a continuous
  joint at 0 and π/2), same meshes in both states (surface samples differ).

Metrics (``artlang_warp.eval.metrics``): per truly movable joint Axis Ang (°), Axis Pos (m, revolute),
Part Motion (° revolute, m prismatic); per object CD-s, CD-m, CD-w (mm, 10,000 samples) of the
recovered asset posed at state 1 against the true state-1 meshes. A joint is "bad" when its type is
wrong (rotational / prismatic / fixed) or Axis Ang > 5° or Axis Pos > 2 cm or Part Motion > 5° or
2 cm; the goal is that every bad joint is flagged ``low_confidence``.

Run: ``python benchmarks/bench_recover.py [--quick]``; writes benchmarks/out/recover.json.
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from artlang_warp.asset.graph import JointType  # noqa: E402
from artlang_warp.asset.recover import recover_articulation  # noqa: E402
from artlang_warp.asset.se3 import log_so3, transform_inverse  # noqa: E402
from artlang_warp.eval.metrics import GroundTruthJoint, evaluate_recovery, surface_samples  # noqa: E402

PARTNET = ROOT.parent / "shared" / "data" / "partnet_mobility"
SEED_TABLE = {"axis_ang": 6.98, "axis_pos": 0.08, "part_motion": 4.25, "cd_m": 10.26}
BAD = {"axis_ang": 5.0, "axis_pos": 0.02, "motion_deg": 5.0, "motion_m": 0.02}


def truth_of(graph, q0: dict, q1: dict) -> dict[str, GroundTruthJoint]:
    """True base-frame motion of every non-root part between two configurations.

    A part whose path to the root crosses one movable joint gets that joint's axis and pivot; a
    part behind two (a stapler's lid on its hinged body) gets the screw of its composite motion.
    """
    f0, f1 = graph.fk(q0), graph.fk(q1)
    out = {}
    for name in graph.parts:
        if name == graph.root:
            continue
        motion = f1[name] @ transform_inverse(f0[name])
        path, j = [], graph.parent_joint(name)
        while j is not None:
            if j.movable and abs(q1.get(j.name, 0.0) - q0.get(j.name, 0.0)) > 1e-9:
                path.append(j)
            j = graph.parent_joint(j.parent)
        if not path:
            out[name] = GroundTruthJoint(JointType.FIXED, np.zeros(3), None, motion)
        elif len(path) == 1:
            axis, pivot = graph.joint_world(path[0], q0)
            out[name] = GroundTruthJoint(path[0].type, axis, pivot, motion)
        else:
            w = log_so3(motion[:3, :3])
            th = float(np.linalg.norm(w))
            if th > 1e-6:
                u = w / th
                pivot, *_ = np.linalg.lstsq(np.eye(3) - motion[:3, :3], motion[:3, 3] - (motion[:3, 3] @ u) * u,
                                            rcond=1e-8)
                out[name] = GroundTruthJoint(JointType.REVOLUTE, u, pivot, motion)
            else:
                t = motion[:3, 3]
                out[name] = GroundTruthJoint(JointType.PRISMATIC, t / np.linalg.norm(t), None, motion)
    return out


def noisy_clouds(state: dict, points: int, sigma: float, rng: np.random.Generator) -> dict[str, np.ndarray]:
    out = {}
    for name, mesh in state.items():
        p = surface_samples(mesh, points, seed=int(rng.integers(1 << 31)))
        out[name] = p + rng.normal(0.0, sigma, p.shape)
    return out


def is_bad(row: dict) -> bool:
    if not row["type_ok"]:
        return True
    if row["axis_ang"] is not None and row["axis_ang"] > BAD["axis_ang"]:
        return True
    if row["axis_pos"] is not None and row["axis_pos"] > BAD["axis_pos"]:
        return True
    limit = BAD["motion_deg"] if row["motion_unit"] == "deg" else BAD["motion_m"]
    return row["part_motion"] > limit


def run_case(name: str, s0: dict, s1: dict, truth: dict, clean1: dict, frame, seed: int) -> dict:
    t = time.perf_counter()
    res = recover_articulation(s0, s1, frame=frame, seed=seed)
    runtime = time.perf_counter() - t
    ev = evaluate_recovery(res, truth, clean1, seed=seed)
    rows = [r for r in ev["joints"] if r["true_type"] != "fixed"]
    for r in ev["joints"]:
        r["bad"] = is_bad(r)
    return {"name": name, "runtime_s": runtime, "parts": len(s0), "base": res.base, "cd_s": ev["cd_s"],
            "cd_m": ev["cd_m"], "cd_w": ev["cd_w"], "movable": rows, "joints": ev["joints"]}


def procedural_cases(count: int):
    from artlang_warp.data.procedural import CATEGORIES, generate

    for i in range(count):
        cat = CATEGORIES[i % len(CATEGORIES)]
        pa = generate(cat, i)
        s0, s1 = pa.states(independent=True)
        c0, c1 = pa.state_configurations
        yield f"{cat}:{i}", s0, s1, truth_of(pa.graph, c0, c1), pa.graph.frame


def partnet_cases(limit: int | None):
    from artlang_warp.eval.alignment import partnet_case

    if not PARTNET.is_dir():
        return
    ids = sorted(p.name for p in PARTNET.iterdir() if (p / "mobility.urdf").is_file())[:limit]
    for oid in ids:
        case = partnet_case(PARTNET / oid)
        truth = {n: t for n, t in truth_of(case.graph, case.q0, case.q1).items() if n in case.state0}
        yield case.name, case.state0, case.state1, truth, case.graph.frame


def summarize(cases: list[dict]) -> dict:
    rows = [r for c in cases for r in c["movable"]]
    flagged_all = [r for c in cases for r in c["joints"] if r["low_confidence"]]
    bad_all = [r for c in cases for r in c["joints"] if r["bad"]]

    def mean(key, sel=lambda r: True):
        vals = [r[key] for r in rows if r[key] is not None and sel(r)]
        return (float(np.mean(vals)), len(vals)) if vals else (None, 0)

    def pm(unit, sel=lambda r: True):
        vals = [r["part_motion"] for r in rows if r["motion_unit"] == unit and sel(r)]
        return (float(np.mean(vals)), len(vals)) if vals else (None, 0)

    conf = lambda r: not r["low_confidence"]  # noqa: E731
    runtimes = [c["runtime_s"] for c in cases]
    cds = {k: [c[k] for c in cases if c[k] is not None] for k in ("cd_s", "cd_m", "cd_w")}
    return {
        "objects": len(cases), "movable_joints": len(rows), "joints": sum(len(c["joints"]) for c in cases),
        "axis_ang": mean("axis_ang"), "axis_pos": mean("axis_pos"),
        "motion_deg": pm("deg"), "motion_m": pm("m"),
        "confident": {"axis_ang": mean("axis_ang", conf), "axis_pos": mean("axis_pos", conf),
                      "motion_deg": pm("deg", conf), "motion_m": pm("m", conf),
                      "movable_joints": sum(1 for r in rows if conf(r))},
        "median": {"axis_ang": float(np.median([r["axis_ang"] for r in rows if r["axis_ang"] is not None]))
                   if any(r["axis_ang"] is not None for r in rows) else None},
        "type_accuracy": float(np.mean([r["type_ok"] for r in rows])) if rows else None,
        "cd_s": float(np.mean(cds["cd_s"])) if cds["cd_s"] else None,
        "cd_m": float(np.mean(cds["cd_m"])) if cds["cd_m"] else None,
        "cd_w": float(np.mean(cds["cd_w"])) if cds["cd_w"] else None,
        "bad": len(bad_all), "bad_flagged": sum(1 for r in bad_all if r["low_confidence"]),
        "flagged": len(flagged_all), "bad_unflagged": [(c["name"], r["child"]) for c in cases for r in c["joints"]
                                                       if r["bad"] and not r["low_confidence"]],
        "runtime_mean_s": float(np.mean(runtimes)), "runtime_median_s": float(np.median(runtimes)),
        "runtime_max_s": float(np.max(runtimes)),
        "parts_mean": float(np.mean([c["parts"] for c in cases])),
    }


def _f(v, fmt):
    return "-" if v is None else format(v, fmt)


def table(summaries: dict[str, dict]) -> str:
    head = ("| input | objects / movable joints | Axis Ang ° | Axis Pos m | Part Motion ° (rev) | Part Motion m (pris) "
            "| CD-s mm | CD-m mm | CD-w mm | type acc. | bad / flagged of bad / flagged | s per object (mean / median / max) |")
    lines = [head, "|" + "---|" * 12,
             f"| seed, Table mesh (Ours-Mesh) | - | {SEED_TABLE['axis_ang']} | {SEED_TABLE['axis_pos']} | "
             f"{SEED_TABLE['part_motion']} | - | - | {SEED_TABLE['cd_m']} | - | - | - | - |"]
    for name, s in summaries.items():
        lines.append(
            f"| {name} | {s['objects']} / {s['movable_joints']} | {_f(s['axis_ang'][0], '.3f')} | "
            f"{_f(s['axis_pos'][0], '.4f')} | {_f(s['motion_deg'][0], '.3f')} | {_f(s['motion_m'][0], '.4f')} | "
            f"{_f(s['cd_s'], '.2f')} | {_f(s['cd_m'], '.2f')} | {_f(s['cd_w'], '.2f')} | "
            f"{_f(s['type_accuracy'], '.3f')} | {s['bad']} / {s['bad_flagged']} / {s['flagged']} | "
            f"{s['runtime_mean_s']:.2f} / {s['runtime_median_s']:.2f} / {s['runtime_max_s']:.2f} |")
    lines.append("")
    lines.append("| input | unflagged movable joints | Axis Ang ° | Axis Pos m | Part Motion ° (rev) | Part Motion m (pris) |")
    lines.append("|" + "---|" * 6)
    for name, s in summaries.items():
        c = s["confident"]
        lines.append(f"| {name} | {c['movable_joints']} | {_f(c['axis_ang'][0], '.3f')} | {_f(c['axis_pos'][0], '.4f')} | "
                     f"{_f(c['motion_deg'][0], '.3f')} | {_f(c['motion_m'][0], '.4f')} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="16 procedural assets, 4 PartNet objects")
    ap.add_argument("--assets", type=int, default=None, help="procedural assets (default 100; 16 with --quick)")
    ap.add_argument("--points", type=int, default=4000, help="samples per part of the noisy point clouds")
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "out" / "recover.json"))
    args = ap.parse_args(argv)
    count = args.assets or (16 if args.quick else 100)
    rng = np.random.default_rng(0)
    results: dict[str, list[dict]] = {"procedural, clean meshes": [], "procedural, noise 1 mm": [],
                                      "procedural, noise 5 mm": [], "PartNet-Mobility, clean meshes": []}
    t_all = time.perf_counter()
    for k, (name, s0, s1, truth, frame) in enumerate(procedural_cases(count)):
        results["procedural, clean meshes"].append(run_case(name, s0, s1, truth, s1, frame, k))
        for sigma, key in ((0.001, "procedural, noise 1 mm"), (0.005, "procedural, noise 5 mm")):
            n0, n1 = noisy_clouds(s0, args.points, sigma, rng), noisy_clouds(s1, args.points, sigma, rng)
            results[key].append(run_case(name, n0, n1, truth, s1, frame, k))
        print(f"  {name}: {results['procedural, clean meshes'][-1]['runtime_s']:.2f} s", file=sys.stderr)
    for k, (name, s0, s1, truth, frame) in enumerate(partnet_cases(4 if args.quick else None)):
        results["PartNet-Mobility, clean meshes"].append(run_case(name, s0, s1, truth, s1, frame, k))
        print(f"  {name}: {results['PartNet-Mobility, clean meshes'][-1]['runtime_s']:.2f} s", file=sys.stderr)
    results = {k: v for k, v in results.items() if v}
    summaries = {k: summarize(v) for k, v in results.items()}
    text = table(summaries)
    print(text)
    for name, s in summaries.items():
        if s["bad_unflagged"]:
            print(f"{name}: bad and not flagged: {s['bad_unflagged']}")
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    doc = {"machine": {"platform": platform.platform(), "python": platform.python_version(),
                       "processor": platform.processor()},
           "total_s": time.perf_counter() - t_all, "bad_thresholds": BAD, "seed_table_mesh": SEED_TABLE,
           "summaries": summaries, "cases": results, "table": text}
    out.write_text(json.dumps(doc, indent=1, default=float), encoding="utf-8")
    print(f"wrote {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
