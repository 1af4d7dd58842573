"""Label an asset from an external proposals JSON (what any detector or VLM can produce).

    python examples/label_from_proposals.py [--proposals FILE] [--out DIR] [--test]

Without --proposals it writes a proposals file for the reference view of a procedural fridge, as a
detector would, then binds the names from that file and grounds a command with them.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

import artlang_warp as aw


def example_proposals(asset, path: Path) -> Path:
    """A proposals JSON for the asset's front view: one box per movable part, from its projected bounds."""
    from artlang_warp.encoders.vlm import camera_to_json
    from artlang_warp.viz.render import project_points, viewer_camera

    cam = viewer_camera(asset, width=256, height=256)
    posed = asset.graph.posed_vertices()
    props = []
    for name, part in asset.graph.parts.items():
        if not part.has_geometry or part.label is None:
            continue
        uv = project_points(cam, posed[name])
        uv = uv[np.all(np.isfinite(uv), axis=1)]
        x0, y0 = np.clip(uv.min(0), 0, 255)
        x1, y1 = np.clip(uv.max(0), 0, 255)
        props.append({"phrase": part.attributes.get("noun") or part.label, "box_xyxy": [float(x0), float(y0), float(x1), float(y1)],
                      "score": 0.9})
    doc = {"camera": camera_to_json(cam), "image_size": [cam.width, cam.height], "proposals": props}
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc, indent=1))
    return path


def main(argv=None) -> int:
    from artlang_warp.field import label_asset

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--asset", default="procedural:fridge:1")
    p.add_argument("--proposals")
    p.add_argument("--out", default="out/examples/label_from_proposals")
    p.add_argument("--test", action="store_true", help="quick headless run (binding only, no distillation)")
    args = p.parse_args(argv)

    print("=== artlang_warp: label from an external proposals JSON ===")
    asset = aw.load_asset(args.asset)
    out = Path(args.out)
    props = Path(args.proposals) if args.proposals else example_proposals(asset, out / "proposals.json")
    report = label_asset(asset, proposals=props, distill=not args.test, progress=not args.test)
    for name, phrase in sorted(report.matches.items()):
        print(f"  {name}: {phrase}")
    asset.save(out / "labelled_asset")
    res = asset.ground("open the left door")
    print("  'open the left door' ->", [(d.status.value, d.part) for d in res.directives])
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
