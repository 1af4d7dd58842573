"""``artlang demo``: the whole pipeline on the embedded default asset."""

from __future__ import annotations

import argparse
import time

__all__ = ["add_arguments", "run"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", default="out/demo", metavar="DIR", help="output folder (default out/demo)")
    p.add_argument("--device", default="cpu", help="cpu or cuda (Warp kernels, Newton)")
    p.add_argument("--quick", action="store_true", help="fewer views and distillation steps, shorter clips")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args) -> int:
    from ..demo import run_demo, summary_table

    device = "cuda:0" if args.device == "cuda" else args.device
    t = time.perf_counter()
    rep = run_demo(args.out, device=device, quick=args.quick, progress=not args.no_progress)
    print(summary_table(rep.rows), end="")
    steps = ", ".join(f"{k} {v:.1f}s" for k, v in rep.timings.items())
    print(f"\n{len(rep.rows)} directives; {time.perf_counter() - t:.1f} s in all ({steps})")
    print(f"pictures and exports in {args.out}/ (open {args.out}/index.html or {args.out}/contact_sheet.png)")
    return 0
