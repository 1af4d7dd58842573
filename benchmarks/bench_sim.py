"""Batched simulation throughput: many variants of "open the left door by X°" as Newton worlds.

    python benchmarks/bench_sim.py --device cpu    [--worlds 1,16,64,256] [--out benchmarks/out/sim_cpu.json]
    python benchmarks/bench_sim.py --device cuda:0 [--worlds 1,64,256,1024,4096] [--out benchmarks/out/sim_cuda0.json]

For every world count W: one model of W copies of the asset (``artlang_warp.sim.simulate_batch``),
world w commanded to open the door by X_w degrees, X spread over the hinge's supported interval;
the smoothstep clip lasts ``--stage-seconds`` and the drives then hold for the rest of ``--seconds``.
Reported: worlds × physics steps per wall-clock second over every frame after the first (the first
frame loads kernels and, on CUDA, launches the captured graph for the first time), the build time
(model, solver, graph capture) and the largest |reached − commanded| over the worlds. Default
solver: MuJoCo C on the CPU (the worlds share one MuJoCo model there), MuJoCo-Warp on CUDA with the
step loop in a CUDA graph. With ``--ground`` every variant's targets come from grounding the command
text with the hashing encoder instead of from the angle directly.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("WARP_CACHE_PATH", str(ROOT / ".cache" / "warp"))

import numpy as np  # noqa: E402


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cpu", help="cpu or cuda:0")
    p.add_argument("--worlds", default=None, help="comma-separated world counts (default: 1,16,64,256 on CPU, "
                                                  "1,64,256,1024,4096 on CUDA)")
    p.add_argument("--asset", default="procedural:cabinet:0", help="asset spec (load_asset)")
    p.add_argument("--joint", default=None, help="joint to drive (default: the one of the part labelled 'left door')")
    p.add_argument("--solver", default=None, choices=["mujoco_cpu", "mujoco_warp", "featherstone", "xpbd"])
    p.add_argument("--seconds", type=float, default=2.0, help="simulated seconds per world count")
    p.add_argument("--stage-seconds", type=float, default=1.0, help="duration of the opening clip")
    p.add_argument("--substeps", type=int, default=10, help="physics steps per 1/60 s frame")
    p.add_argument("--no-graph", action="store_true", help="do not capture the CUDA step loop in a graph")
    p.add_argument("--ground", action="store_true", help="targets from grounding 'open the left door by X degrees'")
    p.add_argument("--out", default=None, help="JSON path (default benchmarks/out/sim_<device>.json)")
    return p.parse_args(argv)


def door_joint(asset, name: str | None) -> str:
    if name is not None:
        return asset.graph.joint(name).name
    for part in asset.graph.parts.values():
        if part.label and part.label.lower() == "left door":
            j = asset.graph.driving_joint(part.name)
            if j is not None:
                return j.name
    for j in asset.graph.movable_joints:
        if j.type.is_rotational and j.lower is not None:
            return j.name
    raise SystemExit(f"{asset.name}: no revolute joint to drive; pass --joint")


def variants_for(asset, joint: str, count: int, ground: bool):
    j = asset.graph.joint(joint)
    lo, hi = sorted((j.lower, j.upper))
    angles = np.linspace(lo + 0.05 * (hi - lo), hi - 0.05 * (hi - lo), count)
    if not ground:
        return [{joint: float(a)} for a in angles], angles
    from artlang_warp.encoders import HashingTextEncoder
    from artlang_warp.grounding import ground as ground_fn

    enc = HashingTextEncoder()
    out = []
    for a in angles:
        res = ground_fn(asset, f"open the left door by {abs(math.degrees(a)):.1f} degrees", encoder=enc)
        out.append(res)
    return out, np.array([r.configuration[joint] for r in out])


def main(argv=None) -> int:
    args = parse_args(argv)
    import warp as wp

    from artlang_warp.asset import load_asset
    from artlang_warp.kernels._warp import resolve_device
    from artlang_warp.sim import SimConfig, default_solver, simulate_batch

    dev = resolve_device(args.device)
    cuda = str(dev).startswith("cuda")
    worlds = [int(w) for w in (args.worlds or ("1,64,256,1024,4096" if cuda else "1,16,64,256")).split(",")]
    asset = load_asset(args.asset)
    joint = door_joint(asset, args.joint)
    config = SimConfig(solver=args.solver, substeps=args.substeps)
    solver = default_solver(config, dev)
    print(f"asset {asset.name}, joint {joint}, device {dev} ({dev.name}), solver {solver}, "
          f"dt {config.dt:.6f} s, {args.seconds:g} s simulated per run", flush=True)
    print(f"{'worlds':>7} {'steps':>6} {'build s':>8} {'loop s':>8} {'worlds×steps/s':>15} {'max |err| °':>12}",
          flush=True)
    rows = []
    for w in worlds:
        variants, commanded = variants_for(asset, joint, w, args.ground)
        res = simulate_batch(asset, variants, seconds_per_stage=args.stage_seconds, config=config, device=dev,
                             seconds=args.seconds, use_graph=False if args.no_graph else None)
        col = res.joints.index(joint)
        err = float(np.nanmax(np.abs(res.reached[:, col] - commanded)))
        row = {"worlds": w, "steps": res.steps, "timed_steps": res.timed_steps, "build_seconds": res.build_seconds,
               "loop_seconds": res.wall_seconds, "world_steps_per_second": res.world_steps_per_second,
               "max_abs_error_rad": err, "all_finite": bool(res.finite.all()),
               "max_limit_violation": float(res.max_limit_violation.max())}
        rows.append(row)
        print(f"{w:>7} {res.steps:>6} {res.build_seconds:>8.2f} {res.wall_seconds:>8.3f} "
              f"{res.world_steps_per_second:>15,.0f} {math.degrees(err):>12.4f}", flush=True)
    import newton

    doc = {"benchmark": "sim_batch", "asset": asset.name, "joint": joint, "device": str(dev),
           "device_name": dev.name, "solver": solver, "dt": config.dt, "substeps": config.substeps,
           "seconds": args.seconds, "stage_seconds": args.stage_seconds, "grounded": args.ground,
           "cuda_graph": bool(cuda and not args.no_graph and config.substeps % 2 == 0),
           "versions": {"warp": wp.__version__, "newton": newton.__version__, "python": platform.python_version()},
           "host": {"machine": platform.machine(), "processor": platform.processor(), "cpus": os.cpu_count(),
                    "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None},
           "time": time.strftime("%Y-%m-%dT%H:%M:%S"), "rows": rows}
    out = Path(args.out) if args.out else ROOT / "benchmarks" / "out" / f"sim_{str(dev).replace(':', '')}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(doc, indent=2) + "\n", encoding="utf-8")
    print(f"wrote {out}")
    return 0 if all(r["all_finite"] for r in rows) else 1


if __name__ == "__main__":
    raise SystemExit(main())
