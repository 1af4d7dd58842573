"""``artlang label ASSET``: bind part names from proposals and distill the semantic field.

Writes a labelled persistent asset folder (``--out``) holding the bound labels, the distilled field
and the part prototypes, plus ``binding.png`` in it: the reference view with the proposal boxes and
the names they bound. Without ``--proposals`` the simulated VLM proposes from the asset's
ground-truth labels (procedural assets, PartNet-Mobility), degraded at ``--noise``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .common import add_asset_arguments, asset_from_args, print_json

__all__ = ["add_arguments", "run"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_asset_arguments(p)
    p.add_argument("--proposals", metavar="FILE",
                   help="proposals JSON {camera, image_size, proposals: [{phrase, box_xyxy, score}]} from any "
                        "detector or VLM (default: the simulated VLM's, on the best orbit view)")
    p.add_argument("--views", type=int, default=8, metavar="N", help="orbit views for binding and distillation (8)")
    p.add_argument("--noise", choices=["none", "default", "heavy"], default="default",
                   help="noise level of the simulated VLM (default: default)")
    p.add_argument("--seed", type=int, default=0, help="seed of the simulated VLM and of the field's initialisation")
    p.add_argument("--out", metavar="ASSET_DIR", help="output asset folder (default: ./<asset name>_labelled)")
    p.add_argument("--cost", choices=["centroid", "mask_iou", "feature"], default="centroid",
                   help="binding cost (centroid: Eq. proposal_cost; the others are ablations)")
    p.add_argument("--steps", type=int, metavar="N", help="exact distillation steps (default: until the loss plateaus)")
    p.add_argument("--image-size", type=int, metavar="PX", help="side of the distillation renders (default 128)")
    p.add_argument("--no-distill", action="store_true", help="bind names only; write no field")
    p.add_argument("--device", default="cpu", help="cpu or cuda[:N] (default cpu)")
    p.add_argument("--encoder", choices=["minilm", "hashing"], default="minilm",
                   help="text encoder of the simulated VLM and the anchors (default: offline all-MiniLM-L6-v2)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print the label report as JSON")


def run(args) -> int:
    from ..encoders import HashingTextEncoder, default_text_encoder
    from ..encoders.vlm import read_proposals
    from ..errors import ArtLangError
    from ..field import label_asset
    from ..viz.binding_picture import binding_picture

    if args.views < 1:
        raise ArtLangError(f"--views must be at least 1, got {args.views}")
    if args.steps is not None and args.steps < 1:
        raise ArtLangError(f"--steps must be at least 1, got {args.steps}")
    if args.image_size is not None and not 8 <= args.image_size <= 2048:
        raise ArtLangError(f"--image-size must lie in [8, 2048], got {args.image_size}")
    proposals = read_proposals(args.proposals) if args.proposals else None  # bad files fail before any work
    asset = asset_from_args(args)
    encoder = HashingTextEncoder() if args.encoder == "hashing" else default_text_encoder()
    report = label_asset(asset, proposals=proposals, views=args.views, noise=args.noise, seed=args.seed,
                         distill=not args.no_distill, steps=args.steps, device=args.device, encoder=encoder,
                         progress=not args.quiet and sys.stderr.isatty(), cost=args.cost,
                         image_size=args.image_size)
    out = Path(args.out) if args.out else Path(f"{asset.name}_labelled")
    asset.save(out)
    picture = out / "binding.png"
    binding_picture(asset, report.binding, picture, device=args.device)
    if args.json:
        doc = report.to_json()
        doc["out"] = str(out)
        doc["picture"] = str(picture)
        print_json(doc)
        return 0
    b = report.binding
    print(f"reference view: {b.reference_view if b.reference_view is not None else 'from --proposals'}; "
          f"{len(b.proposals)} proposals; base {b.base} -> "
          f"{'proposal ' + str(b.base_candidate) if b.base_candidate is not None else 'unmatched'}")
    w = max([4] + [len(n) for n in b.parts])
    print(f"{'part':<{w}} {'label':<10} {'cost':>6}  phrase")
    for name, pb in b.parts.items():
        cost = "-" if pb.cost is None else f"{pb.cost:.3f}"
        print(f"{name:<{w}} {pb.label:<10} {cost:>6}  {pb.phrase or '-'}")
    if report.naming is not None:
        n = report.naming
        print(f"naming (movable parts vs ground truth): {n.named_correct}/{n.total} correct, "
              f"{n.named_wrong} wrong, {n.unnamed} unnamed")
    if report.distill is not None:
        d = report.distill
        print(f"field: {d.samples.count} samples, {d.views} views, {d.steps} steps "
              f"({'plateau' if d.converged else 'step budget'}), loss {d.losses[0]:.3f} -> {d.losses[-1]:.3f}, "
              f"{d.seconds:.1f} s on {d.device} ({d.renderer})" if d.losses else
              f"field: {d.samples.count} samples; no view carried a VLM feature, nothing distilled")
    print(f"wrote {out} and {picture}")
    return 0
