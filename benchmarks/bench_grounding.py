"""Benchmark of the command path: per-stage median latency (parse, ground, actuate) and the exact
enumeration solver against the PuLP/CBC MILP on the same problems.

    python benchmarks/bench_grounding.py [--quick] [--out benchmarks/out/grounding_cpu.json] [--md FILE]

Commands come from the procedural command dataset (``artlang_warp.data.commands``) on one object of
each of eight categories; every stage is timed with warm caches (the scene, the text embeddings and
the parser tables are built by an untimed first call). "ground" takes the parsed graph; "actuate" is
the forward kinematics of the configuration the grounding produced. The goal row counts commands on
assets with at most 16 parts and at most 3 directives. The solver comparison builds each command's
assignment problem (``train.energy.build_problem`` with the default weights, the same problem
``ground`` solves) and times ``solve_enumerate`` and ``solve_milp`` (full max-marginals) on it; the two
must reach the same optimum energy and margins (tied optima may differ in the assignment).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("WARP_CACHE_PATH", str(ROOT / ".cache" / "warp"))
os.environ.setdefault("ARTLANG_CACHE_DIR", str(ROOT / ".cache" / "artlang"))
os.environ.setdefault("HF_HUB_OFFLINE", "1")

import numpy as np  # noqa: E402

CATEGORIES = ("cabinet", "dresser", "wardrobe", "nightstand", "fridge", "microwave", "oven", "washing_machine")


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true", help="fewer commands and repeats (smoke test)")
    p.add_argument("--out", default=str(ROOT / "benchmarks" / "out" / "grounding_cpu.json"))
    p.add_argument("--md", default=None, help="also write the Markdown table to this file")
    p.add_argument("--repeats", type=int, default=None)
    return p.parse_args(argv)


def _median_ms(fn, repeats: int) -> float:
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(ts)


def run(quick: bool = False, repeats: int | None = None) -> dict:
    from artlang_warp.asset import load_asset
    from artlang_warp.config import DEFAULT_GROUNDING
    from artlang_warp.data.commands import generate_for_view
    from artlang_warp.data.commands_templates import view_from_asset
    from artlang_warp.encoders import default_text_encoder
    from artlang_warp.grounding import ground
    from artlang_warp.grounding.solver import solve_enumerate, solve_milp
    from artlang_warp.language import parse
    from artlang_warp.train.energy import build_problem, energy_terms, weights_of

    repeats = repeats or (3 if quick else 7)
    per_object = 8 if quick else 40
    enc = default_text_encoder()
    rows = []
    problems = []
    w = weights_of(DEFAULT_GROUNDING)
    for k, cat in enumerate(CATEGORIES):
        spec = f"procedural:{cat}:{k}"
        asset = load_asset(spec)
        recs = generate_for_view(view_from_asset(asset, spec), per_object, seed=100 + k)
        for r in recs:
            cmd, state = r["command"], r["state"]
            g = parse(cmd)
            res = ground(asset, g, state=state, encoder=enc)  # warm
            asset.graph.fk(res.configuration)
            t_parse = _median_ms(lambda: parse(cmd), repeats)
            t_ground = _median_ms(lambda: ground(asset, g, state=state, encoder=enc), repeats)
            cfg = res.configuration
            t_act = _median_ms(lambda: asset.graph.fk(cfg), repeats)
            n_parts = sum(1 for p in asset.graph.parts.values() if p.has_geometry)
            rows.append({"object": spec, "command": cmd, "parts": n_parts, "directives": len(g.directives),
                         "parse_ms": t_parse, "ground_ms": t_ground, "actuate_ms": t_act})
            if len(problems) < (12 if quick else 60) and len(g.directives) >= 1 and r["kind"] != "null":
                terms = energy_terms(asset, g, state, encoder=enc)
                if terms.n:
                    problems.append(build_problem(terms, w))
    small = [r for r in rows if r["parts"] <= 16 and r["directives"] <= 3]
    solver_rows = []
    for p in problems:
        t_enum = _median_ms(lambda: solve_enumerate(p), repeats)
        t0 = time.perf_counter()
        a = solve_milp(p)
        t_milp = (time.perf_counter() - t0) * 1e3
        b = solve_enumerate(p)
        # ties (an ambiguous directive) may pick different optima: compare the optimum and the margins
        margins_a = [a.margin(i) for i in range(len(p.unary))]
        margins_b = [b.margin(i) for i in range(len(p.unary))]
        agree = abs(a.energy - b.energy) < 1e-6 and np.allclose(margins_a, margins_b, atol=1e-6)
        solver_rows.append({"variables": len(p.unary), "options": int(np.prod(p.sizes)), "enumerate_ms": t_enum,
                            "milp_ms": t_milp, "agree": bool(agree),
                            "same_assignment": a.assignment == b.assignment})
    med = lambda xs: float(statistics.median(xs)) if xs else float("nan")  # noqa: E731
    out = {
        "machine": {"platform": platform.platform(), "processor": platform.processor() or platform.machine(),
                    "cpus": os.cpu_count(), "python": platform.python_version(),
                    "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None},
        "commands": len(rows), "repeats": repeats,
        "stages": {"parse_ms": med([r["parse_ms"] for r in rows]), "ground_ms": med([r["ground_ms"] for r in rows]),
                   "actuate_ms": med([r["actuate_ms"] for r in rows])},
        "goal_subset": {"commands": len(small), "ground_ms": med([r["ground_ms"] for r in small]),
                        "ground_ms_p90": float(np.percentile([r["ground_ms"] for r in small], 90)) if small else None},
        "by_directives": {str(n): med([r["ground_ms"] for r in rows if r["directives"] == n])
                          for n in sorted({r["directives"] for r in rows})},
        "solver": {"problems": len(solver_rows), "enumerate_ms": med([r["enumerate_ms"] for r in solver_rows]),
                   "milp_ms": med([r["milp_ms"] for r in solver_rows]),
                   "speedup_median": med([r["milp_ms"] / r["enumerate_ms"] for r in solver_rows]),
                   "agree": all(r["agree"] for r in solver_rows)},
        "rows": rows, "solver_rows": solver_rows,
    }
    return out


def markdown(res: dict) -> str:
    st, gs, so = res["stages"], res["goal_subset"], res["solver"]
    lines = [
        "| stage | median ms | seed |", "|---|---|---|",
        f"| parse | {st['parse_ms']:.3f} | — |",
        f"| ground (all {res['commands']} commands) | {st['ground_ms']:.3f} | 3.979 |",
        f"| ground (≤ 16 parts, ≤ 3 directives: {gs['commands']} commands; goal ≤ 1 ms) | {gs['ground_ms']:.3f} | 3.979 |",
        f"| actuate (FK of the result) | {st['actuate_ms']:.3f} | — |",
        "",
        "| directives | median ground ms |", "|---|---|",
    ]
    lines += [f"| {k} | {v:.3f} |" for k, v in res["by_directives"].items()]
    lines += ["", "| solver | median ms per problem |", "|---|---|",
              f"| exact enumeration | {so['enumerate_ms']:.3f} |",
              f"| MILP (PuLP/CBC, all max-marginals) | {so['milp_ms']:.1f} |",
              f"| speed-up (median of per-problem ratios) | {so['speedup_median']:.0f}× |",
              f"| same optimum and margins on all {so['problems']} problems | {so['agree']} |"]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    args = parse_args(argv)
    res = run(args.quick, args.repeats)
    md = markdown(res)
    print(md)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(res, indent=1) + "\n")
    if args.md:
        Path(args.md).write_text(md)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
