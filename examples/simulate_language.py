"""Drive a Newton simulation by language: ground a command, follow its motion clip with PD targets,
report reached against target, write the animated USD.

    python examples/simulate_language.py ["COMMAND"] [--asset A] [--out DIR] [--test]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import artlang_warp as aw
from artlang_warp.sim import export_outcome, simulate


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("command", nargs="?", default="open the left door by 60 degrees, then pull the top drawer out halfway")
    p.add_argument("--asset", default="procedural:cabinet:4")
    p.add_argument("--out", default="out/examples/simulate_language")
    p.add_argument("--test", action="store_true", help="quick headless run")
    args = p.parse_args(argv)

    print("=== artlang_warp: language-driven Newton simulation ===")
    asset = aw.load_asset(args.asset)
    res = asset.ground(args.command)
    sim = simulate(asset, res, seconds_per_stage=0.5 if args.test else 1.0)
    for d in sim.directives:
        print(f"  directive {d['id']} {d['joint']}: target {d['target']:+.4f}, reached {d['reached']:+.4f}, "
              f"error {d['error']:+.2e} ({d.get('unit', '')})")
    out = Path(args.out)
    written = export_outcome(asset, sim, configuration=res.configuration, urdf=out / "asset.urdf",
                             usd=out / "asset_motion.usda")
    print(f"{sim.steps} physics steps in {sim.wall_seconds:.2f} s ({sim.solver}); wrote {written}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
