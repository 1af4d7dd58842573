"""Pictures of assets, rendered with the project's own Warp rasterizer (``kernels.render_rgb``)."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from ..asset.model import Asset
from ..io import atomic_path

__all__ = ["PALETTE", "viewer_camera", "render_asset", "project_points", "save_png", "hstack", "vstack",
           "draw_text_block", "font"]

PALETTE = np.array([
    [0.78, 0.74, 0.68], [0.36, 0.56, 0.80], [0.90, 0.62, 0.30], [0.42, 0.72, 0.48], [0.74, 0.45, 0.72],
    [0.85, 0.80, 0.40], [0.45, 0.75, 0.78], [0.80, 0.50, 0.50], [0.55, 0.55, 0.85], [0.60, 0.70, 0.40],
])
"""Part colours (the static base gets the first, neutral one)."""


def viewer_camera(asset: Asset, state: Mapping[str, float] | None = None, *, width: int = 480, height: int = 400,
                  azimuth_deg: float = 25.0, elevation_deg: float = 20.0, fov_deg: float = 35.0,
                  margin: float = 1.25):
    """A camera where the default viewer stands: in front of the asset, a little to its side and above."""
    from ..kernels import Camera

    g = asset.graph
    bounds = asset.bounds(state)
    center = bounds.mean(0)
    radius = max(float(np.linalg.norm(bounds[1] - bounds[0])) * 0.5, 1e-3)
    dist = radius * margin / np.tan(np.radians(fov_deg) / 2)
    az, el = np.radians(azimuth_deg), np.radians(elevation_deg)
    right = g.frame.viewer_right
    direction = np.cos(el) * (np.cos(az) * g.frame.front + np.sin(az) * -right) + np.sin(el) * g.frame.up
    return Camera.look_at(center + dist * direction, center, g.frame.up, fov_deg=fov_deg, width=width, height=height)


def render_asset(asset: Asset, state: Mapping[str, float] | None = None, camera=None, *,
                 highlight: Sequence[str] = (), device: str = "cpu", raster=None,
                 **camera_options) -> tuple[np.ndarray, object]:
    """RGB (H, W, 3) uint8 of the asset at a configuration, highlighted parts tinted and outlined;
    ``raster``: the posed mesh's rasterization by ``camera``, when the caller has it already."""
    from ..kernels import render_rgb

    camera = camera or viewer_camera(asset, state, **camera_options)
    v, f, ids = asset.graph.posed_mesh(state)
    names = asset.graph.part_names
    static = {n for n in names if asset.graph.driving_joint(n) is None}
    colors = np.array([PALETTE[0] if n in static else PALETTE[1 + i % (len(PALETTE) - 1)] for i, n in enumerate(names)])
    hl = np.isin(ids, [names.index(h) for h in highlight if h in names]) if highlight else None
    img = render_rgb(v, f.astype(np.int32), camera, face_part_ids=ids.astype(np.int32), part_colors=colors,
                     highlight_mask=hl, device=device, raster=raster)
    return img, camera


def project_points(camera, points: np.ndarray) -> np.ndarray:
    """(N, 2) pixel coordinates of world points (OpenCV pinhole); NaN behind the camera."""
    p = np.asarray(points, dtype=np.float64)
    cam = p @ camera.world_to_camera[:3, :3].T + camera.world_to_camera[:3, 3]
    z = cam[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = camera.fx * cam[:, 0] / z + camera.cx
        v = camera.fy * cam[:, 1] / z + camera.cy
    out = np.stack([u, v], axis=1)
    out[z <= 1e-9] = np.nan
    return out


def font(size: int = 14):
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1
        return ImageFont.load_default()


def draw_text_block(img, lines: Sequence[str], *, xy=(8, 8), size: int = 14, fill=(20, 20, 20), bg=(255, 255, 255, 200)):
    """Text lines on a translucent box (PIL image in, PIL image out)."""
    from PIL import Image, ImageDraw

    img = img.convert("RGBA")
    overlay = Image.new("RGBA", img.size, (0, 0, 0, 0))
    d = ImageDraw.Draw(overlay)
    f = font(size)
    x, y = xy
    width = max((d.textlength(t, font=f) for t in lines), default=0)
    if lines:
        d.rectangle([x - 4, y - 3, x + width + 4, y + len(lines) * (size + 4) + 1], fill=bg)
    for i, t in enumerate(lines):
        d.text((x, y + i * (size + 4)), t, fill=fill, font=f)
    return Image.alpha_composite(img, overlay).convert("RGB")


def hstack(images: Sequence[np.ndarray], *, gap: int = 6, bg: int = 255) -> np.ndarray:
    h = max(i.shape[0] for i in images)
    parts = []
    for k, im in enumerate(images):
        pad = np.full((h, im.shape[1], 3), bg, np.uint8)
        pad[: im.shape[0]] = im
        parts.append(pad)
        if k < len(images) - 1:
            parts.append(np.full((h, gap, 3), bg, np.uint8))
    return np.concatenate(parts, axis=1)


def vstack(images: Sequence[np.ndarray], *, gap: int = 6, bg: int = 255) -> np.ndarray:
    w = max(i.shape[1] for i in images)
    parts = []
    for k, im in enumerate(images):
        pad = np.full((im.shape[0], w, 3), bg, np.uint8)
        pad[:, : im.shape[1]] = im
        parts.append(pad)
        if k < len(images) - 1:
            parts.append(np.full((gap, w, 3), bg, np.uint8))
    return np.concatenate(parts, axis=0)


def save_png(image, path) -> Path:
    """Atomically write a uint8 array or PIL image as PNG."""
    from PIL import Image

    im = image if hasattr(image, "save") else Image.fromarray(np.asarray(image, dtype=np.uint8))
    path = Path(path)
    with atomic_path(path) as tmp:
        im.save(tmp, format="PNG")
    return path
