"""Ground commands on a PartNet-Mobility object and export the language-annotated URDF and USD.

    python examples/ground_and_export.py [--asset DIR] [--out DIR] [--test]

Without --asset it uses ../shared/data/partnet_mobility/44781 when present, else a procedural cabinet.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import artlang_warp as aw

DEFAULT = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "partnet_mobility" / "44781"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--asset", default=str(DEFAULT) if DEFAULT.is_dir() else "procedural:cabinet:4")
    p.add_argument("--out", default="out/examples/ground_and_export")
    p.add_argument("--test", action="store_true", help="quick headless run (used by the test suite)")
    args = p.parse_args(argv)

    print("=== artlang_warp: ground and export ===")
    asset = aw.load_asset(args.asset)
    print(asset)
    commands = ["open the left door halfway", "pull the drawer out by 10 cm", "open the door",
                "open the right door by 200 degrees"]
    for cmd in commands:
        res = asset.ground(cmd)
        for d in res.directives:
            tgt = "" if d.target is None else f" -> {d.target.value:.3f} {d.target.unit}"
            print(f"  {cmd!r}: {d.status.value} {d.part or ''}{tgt} {d.question or d.reason or ''}")
    final = asset.ground("open the left door halfway, then pull the drawer out by 10 cm")
    out = Path(args.out)
    urdf = aw.export_urdf(asset, out / "asset.urdf", state=final.configuration)
    usd = aw.export_usd(asset, out / "asset.usda", state=final.configuration, clip=final.clip(fps=10 if args.test else 30))
    print(f"wrote {urdf} and {usd} (both loaded back before success)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
