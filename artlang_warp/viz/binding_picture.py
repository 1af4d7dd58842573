"""A picture of a binding: the reference view with the proposal boxes and the names they bound."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from PIL import Image

    from ..asset.model import Asset
    from ..field.binding import BindingResult

__all__ = ["binding_picture"]

_PALETTE = [
    (230, 97, 1), (31, 119, 180), (44, 160, 44), (214, 39, 40), (148, 103, 189), (140, 86, 75),
    (227, 119, 194), (23, 190, 207), (188, 189, 34), (127, 127, 127),
]


def binding_picture(asset: "Asset", result: "BindingResult", path: str | Path | None = None, *,
                    state=None, device=None, min_side: int = 512) -> "Image.Image":
    """Render the reference view with every proposal box and the bound names; save a PNG at ``path``.

    Matched proposals are drawn in a colour per part with "part: noun" above the box, and a line from
    the part's projected centroid to the box centre; unused proposals are thin grey boxes with their
    phrase's noun; a strip under the picture lists the unmatched parts. The render is upscaled to at
    least ``min_side`` pixels so the default font stays readable.
    """
    from PIL import Image, ImageDraw, ImageFont

    from ..field.binding import _centroids, _project
    from ..kernels import render_rgb

    cam = result.camera
    v, f, ids = asset.graph.posed_mesh(state)
    rgb = render_rgb(v, np.asarray(f, np.int32), cam, face_part_ids=ids.astype(np.int32), device=device)
    s = max(1, int(np.ceil(min_side / max(cam.width, cam.height))))
    img = Image.fromarray(rgb).resize((cam.width * s, cam.height * s), Image.NEAREST)
    font = ImageFont.load_default()
    unmatched = [n for n, b in result.parts.items() if not b.matched]
    legend_h = 14 * (1 + (len(unmatched) > 0)) + 6
    canvas = Image.new("RGB", (img.width, img.height + legend_h), (255, 255, 255))
    canvas.paste(img, (0, 0))
    draw = ImageDraw.Draw(canvas)

    def sc(x: float, y: float) -> tuple[float, float]:
        return ((x + 0.5) * s, (y + 0.5) * s)  # pixel-centre coordinates → upscaled picture coordinates

    used = {b.proposal: (n, b) for n, b in result.parts.items() if b.matched}
    for j, p in enumerate(result.proposals):
        if j in used:
            continue
        x0, y0, x1, y1 = p.box_xyxy
        draw.rectangle([sc(x0, y0), sc(x1, y1)], outline=(150, 150, 150), width=1)
        draw.text(sc(x0, y1), p.noun or p.phrase, fill=(120, 120, 120), font=font)
    names = list(result.parts)
    matched = [n for n in names if result.parts[n].matched]
    cents, ok = _project(cam, _centroids(asset, matched, state)) if matched else (np.zeros((0, 2)), [])
    for i, n in enumerate(matched):
        b = result.parts[n]
        p = result.proposals[b.proposal]
        color = _PALETTE[names.index(n) % len(_PALETTE)]
        x0, y0, x1, y1 = p.box_xyxy
        draw.rectangle([sc(x0, y0), sc(x1, y1)], outline=color, width=2)
        if ok[i]:
            c = sc(*cents[i])
            bc = sc(*p.center)
            draw.line([c, bc], fill=color, width=1)
            draw.ellipse([c[0] - 3, c[1] - 3, c[0] + 3, c[1] + 3], fill=color)
        text = f"{n}: {b.noun}"
        tx, ty = sc(x0, y0)
        ty = max(0.0, ty - 12)
        box = draw.textbbox((tx, ty), text, font=font)
        draw.rectangle(box, fill=(255, 255, 255))
        draw.text((tx, ty), text, fill=color, font=font)
    y = img.height + 3
    draw.text((4, y), f"reference view {result.reference_view if result.reference_view is not None else '-'}, "
                      f"{len(result.proposals)} proposals, {len(matched)}/{len(names)} parts named, cost "
                      f"{result.cost}", fill=(0, 0, 0), font=font)
    if unmatched:
        draw.text((4, y + 14), "unmatched (generic 'part'): " + ", ".join(unmatched), fill=(90, 90, 90), font=font)
    if path is not None:
        from ..io import atomic_path

        with atomic_path(path) as tmp:
            canvas.save(tmp, format="PNG")
    return canvas
