"""``artlang recover STATE0 STATE1 --out ASSET_DIR``: joints from two observed states.

Each state is a folder of per-part meshes (the file stem is the part name; the same names in both
folders), a labelled mesh file or a labelled point cloud (see ``artlang_warp.asset.recover.load_state``).
The recovered asset is written as a persistent asset folder; ``artlang info ASSET_DIR --json`` then
lists each joint with its child, type, axis, pivot and confidence.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from ..errors import AssetError

__all__ = ["add_arguments", "run"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("state0", metavar="STATE0", help="first observed state: folder of part meshes or labelled mesh")
    p.add_argument("state1", metavar="STATE1", help="second observed state, same parts as STATE0")
    p.add_argument("--out", metavar="ASSET_DIR", required=True, help="persistent asset folder to write")
    p.add_argument("--labels", metavar="FILE", help="JSON {part_name: phrase} naming the parts")
    p.add_argument("--base", metavar="PART", help="the static part (default: the largest part that stayed still)")
    p.add_argument("--up", metavar="AXIS", default="+z", help="the object's up axis (default +z)")
    p.add_argument("--front", metavar="AXIS", default="+x", help="the direction the object's front faces (default +x)")
    p.add_argument("--samples", metavar="N", type=int, default=4000, help="surface samples per part and state")
    p.add_argument("--seed", metavar="N", type=int, default=0, help="seed of the surface sampling")
    p.add_argument("--name", metavar="NAME", help="asset name (default: the output folder's name)")
    p.add_argument("--star", action="store_true",
                   help="joint every part to the base (default: a part moving with a larger touching part, "
                        "such as a door's handle, is fixed to it)")
    p.add_argument("--json", action="store_true", help="print the recovery report as JSON")


def _magnitude(j) -> str:
    if j.type.value == "fixed":
        return "-"
    return f"{math.degrees(j.magnitude):+.1f}°" if j.type.value == "revolute" else f"{j.magnitude:+.4f} m"


def run(args) -> int:
    from ..asset.graph import Frame
    from ..asset.labels import load_labels
    from ..asset.model import Asset
    from ..asset.recover import load_state, recover_articulation
    from ..asset.store import save_asset
    from ..io import dumps_json

    if args.samples < 50:
        raise AssetError(f"--samples must be at least 50, got {args.samples}")
    state0, state1 = load_state(args.state0), load_state(args.state1)
    labels = load_labels(args.labels) or None
    frame = Frame(up=args.up, front=args.front)
    result = recover_articulation(state0, state1, base=args.base, labels=labels, frame=frame, seed=args.seed,
                                  samples=args.samples, attach=not args.star)
    out = Path(args.out)
    report = result.to_json()
    asset = Asset(graph=result.graph, name=args.name or out.name, source=f"recover:{args.state0}|{args.state1}",
                  meta={"recovery": {k: v for k, v in report.items() if k != "joints"},
                        "recovered_joints": [{k: v for k, v in j.items() if k not in ("rotation", "translation")}
                                             for j in report["joints"]]})
    save_asset(asset, out)
    if args.json:
        sys.stdout.write(dumps_json(report))
        return 0
    print(f"base {result.base}; {len(result.joints)} joint(s) in {result.runtime_s:.2f} s -> {out}")
    for w in result.warnings:
        print(f"warning: {w}")
    for j in result.joints:
        axis = "(" + ", ".join(f"{c:+.3f}" for c in j.axis) + ")"
        pivot = "-" if j.pivot is None else "(" + ", ".join(f"{c:+.3f}" for c in j.pivot) + ")"
        flag = "  LOW CONFIDENCE: " + "; ".join(j.reasons) if j.low_confidence else ""
        print(f"  {j.child:<24} {j.type.value:<9} {_magnitude(j):>11}  axis {axis}  pivot {pivot}  "
              f"confidence {j.confidence:.2f}{flag}")
    return 0
