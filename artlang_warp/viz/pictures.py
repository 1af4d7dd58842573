"""The pictures a person looks at: before/after renders, actuation sweeps, abstentions, a contact sheet."""

from __future__ import annotations

import html
from pathlib import Path
from typing import Sequence

import numpy as np

from ..actuation.targets import format_value
from ..asset.model import Asset
from ..io import atomic_write_text
from .render import draw_text_block, font, hstack, project_points, render_asset, save_png, viewer_camera, vstack

__all__ = ["before_after_picture", "sweep_picture", "abstention_picture", "command_picture", "write_index",
           "contact_sheet"]


def _named(asset: Asset, part: str | None) -> str:
    """A part's name with its label where the two differ: "link_0 (drawer)"."""
    if part is None:
        return "-"
    p = asset.graph.parts.get(part)
    label = getattr(p, "label", None)
    return part if not label or label == part or label == part.replace("_", " ") else f"{part} ({label})"


def _caption(img: np.ndarray, lines: Sequence[str]) -> np.ndarray:
    from PIL import Image

    return np.asarray(draw_text_block(Image.fromarray(img), lines))


def before_after_picture(asset: Asset, result, path, *, device: str = "cpu", size=(420, 360)) -> Path:
    """Before and after renders of a grounded command, the acted-on parts highlighted."""
    return save_png(_before_after(asset, result, device, size), path)


def _before_after(asset: Asset, result, device: str, size) -> np.ndarray:
    strip = _steps_strip(asset, result, device, size)
    lines = []
    for d in result.directives:
        if not d.actionable:
            lines.append(f"#{d.id} landmark: {_named(asset, d.part)}")
            continue
        tgt = "" if d.target is None else f" -> {format_value(d.target.value, d.target.unit)}"
        what = _named(asset, d.part) if d.part else f'"{d.text}"'
        lines.append(f"#{d.id} {d.status.value}: {what}{tgt}")
    title = np.full((28, strip.shape[1], 3), 255, np.uint8)
    title = _caption(title, [f'"{result.command}"'])
    if len(lines) > _MAX_LINES:  # the whole list is in the JSON
        lines = lines[: _MAX_LINES - 1] + [f"... and {len(lines) - _MAX_LINES + 1} more"]
    notes = _caption(np.full((18 * len(lines) + 14, strip.shape[1], 3), 255, np.uint8), lines) if lines else None
    return vstack([title, strip] + ([notes] if notes is not None else []), gap=0)


_MAX_LINES = 12
"""Directive lines under a before/after picture, below the renders so they never cover the asset."""

_MAX_STEPS = 6
"""Motion steps drawn one frame each ("open the left door, then the right one, then close them": before,
after 1, after 2, after 3); a command with more is drawn before and after only."""


def _steps_strip(asset: Asset, result, device: str, size) -> np.ndarray:
    """The renders of a grounded command side by side: before and after, or, for a command of several
    motion steps (up to ``_MAX_STEPS``), before and after each step, the parts each step moves
    highlighted. One camera for every frame, framed on the most open of the states, so the motion reads."""
    w, h = size
    start = result.initial_configuration
    steps = list(result.stage_configurations) or [result.configuration]
    acted = [d for d in result.directives if d.part and d.status.value == "executed" and d.actionable]
    if not 1 < len(steps) <= _MAX_STEPS:
        steps = [result.configuration]
    states = [start] + steps
    frame_w = w if len(states) <= 2 else max(240, min(w, 1300 // len(states)))
    frame_h = int(round(frame_w * h / w))
    widest = max(states, key=lambda st: float(np.linalg.norm(np.subtract(*asset.bounds(st)[::-1]))))
    cam = viewer_camera(asset, widest, width=frame_w, height=frame_h)
    frames = []
    for k, st in enumerate(states):
        if len(states) == 2:
            parts, label = [d.part for d in acted], "before" if k == 0 else "after"
        else:
            parts = [d.part for d in acted if d.stage == max(k, 1)]  # before: what the first step moves
            label = "before" if k == 0 else f"after step {k}"
        img, _ = render_asset(asset, st, cam, highlight=parts, device=device)
        frames.append(_caption(img, [label]))
    return hstack(frames)


def sweep_picture(asset: Asset, joint: str, path, *, values: Sequence[float] = (-1.0, -0.5, 0.0, 0.5, 1.0),
                  device: str = "cpu", size=(260, 230)) -> Path:
    """The extrapolation sweep q(s) = q(0) + s (q(1) − q(0)) of one joint (Eq. linear_fraction), one
    frame per s, the moving part highlighted."""
    j = asset.graph.joint(joint)
    w, h = size
    states = [asset.graph.configuration({joint: j.from_normalized(s)}) for s in values]
    lo = np.min([asset.bounds(s)[0] for s in states], axis=0)
    hi = np.max([asset.bounds(s)[1] for s in states], axis=0)
    from ..kernels import Camera

    center = 0.5 * (lo + hi)
    radius = float(np.linalg.norm(hi - lo)) * 0.5
    g = asset.graph
    direction = np.cos(np.radians(20)) * (np.cos(np.radians(25)) * g.frame.front
                                          - np.sin(np.radians(25)) * g.frame.viewer_right) + np.sin(np.radians(20)) * g.frame.up
    cam = Camera.look_at(center + direction * radius * 1.2 / np.tan(np.radians(17.5)), center, g.frame.up,
                         fov_deg=35, width=w, height=h)
    frames = []
    for s, st in zip(values, states):
        img, _ = render_asset(asset, st, cam, highlight=[j.child], device=device)
        note = "extrapolated" if s < 0 or s > 1 else "observed" if s in (0.0, 1.0) else "interpolated"
        frames.append(_caption(img, [f"s = {s:+.1f}", format_value(st[joint], j.unit), note]))
    strip = hstack(frames)
    title = _caption(np.full((28, strip.shape[1], 3), 255, np.uint8),
                     [f"sweep of {joint} ({asset.graph.parts[j.child].label or j.child}): q(s) = q(0) + s (q(1) - q(0))"])
    return save_png(vstack([title, strip], gap=0), path)


def abstention_picture(asset: Asset, result, path, *, device: str = "cpu", size=(480, 400)) -> Path:
    """The competing candidates of each abstained directive marked and numbered, with the question."""
    return save_png(_abstention(asset, result, device, size), path)


def command_picture(asset: Asset, result, path, *, device: str = "cpu", size=(420, 360)) -> Path:
    """One PNG of a grounded command: before and after, the acted-on parts highlighted; below it, when
    some directive abstained, its numbered candidates and the question (``artlang ground --picture``)."""
    rows = [_before_after(asset, result, device, size)]
    if any(d.status.value == "abstained" and d.candidates for d in result.directives):
        rows.append(np.asarray(_abstention(asset, result, device, (rows[0].shape[1], int(1.5 * size[1])),
                                           title=False)))
    return save_png(vstack(rows), path)


def _abstention(asset: Asset, result, device: str, size, title: bool = True):
    from PIL import Image, ImageDraw

    w, h = size
    abst = [d for d in result.directives if d.status.value == "abstained" and d.candidates]
    parts = sorted({c for d in abst for c in d.candidates})
    from ..kernels import rasterize

    state = result.initial_configuration
    cam = viewer_camera(asset, state, width=w, height=h)
    v, faces, ids = asset.graph.posed_mesh(state)
    raster = rasterize(v, faces.astype(np.int32), cam, face_part_ids=ids.astype(np.int32), device=device)
    img, _ = render_asset(asset, state, cam, highlight=parts, device=device, raster=raster)  # one rasterization
    pil = Image.fromarray(img)
    draw = ImageDraw.Draw(pil)
    f = font(16)
    posed = asset.graph.posed_vertices(state)
    seen = _visible_centres(asset, raster.part_id, parts)
    lines = [f'"{result.command}"'] if title else []
    for d in abst:
        for rank, name in enumerate(d.candidates, 1):
            uv = seen.get(name)
            if uv is None:  # hidden: where its centroid projects
                uv = project_points(cam, posed[name].mean(0)[None])[0]
            if np.all(np.isfinite(uv)):
                x, y = float(uv[0]), float(uv[1])
                draw.ellipse([x - 13, y - 13, x + 13, y + 13], fill=(255, 255, 255), outline=(200, 30, 20), width=3)
                draw.text((x - 5, y - 9), str(rank), fill=(200, 30, 20), font=f)
        lines.append(f"abstained: {d.text}")
        lines.append(f"  {d.question}")
        lines.append("  candidates: " + ", ".join(f"{i}={_named(asset, n)}" for i, n in enumerate(d.candidates, 1)))
    return draw_text_block(pil, lines, size=13)


def _visible_centres(asset: Asset, buf: np.ndarray, parts: Sequence[str]) -> dict[str, np.ndarray]:
    """The pixel centre of each part's visible area (x, y) in the part-id buffer ``buf``, for its number
    in an abstention picture: on the drawer's front, not where its centroid, inside the cabinet, projects."""
    names = asset.graph.part_names
    out = {}
    for name in parts:
        ys, xs = np.nonzero(buf == names.index(name))
        if len(xs):
            out[name] = np.array([xs.mean(), ys.mean()])
    return out


def contact_sheet(paths: Sequence[Path], out, *, thumb_width: int = 420) -> Path:
    """All pictures scaled into one PNG, two per row."""
    from PIL import Image

    thumbs = []
    for p in paths:
        im = Image.open(p).convert("RGB")
        scale = thumb_width / im.width
        thumbs.append(np.asarray(im.resize((thumb_width, max(1, int(im.height * scale))))))
    rows = [hstack(thumbs[i:i + 2]) for i in range(0, len(thumbs), 2)]
    return save_png(vstack(rows), out)


def write_index(entries: Sequence[tuple[str, Path]], out, *, title: str = "artlang demo") -> Path:
    """An index.html linking every picture with its caption."""
    out = Path(out)
    items = "\n".join(
        f'<figure><a href="{html.escape(p.name)}"><img src="{html.escape(p.name)}" width="480"></a>'
        f"<figcaption>{html.escape(cap)}</figcaption></figure>" for cap, p in entries)
    doc = (f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
           "<style>body{font-family:sans-serif;margin:2em}figure{display:inline-block;margin:1em;vertical-align:top}"
           "figcaption{max-width:480px}</style></head>"
           f"<body><h1>{html.escape(title)}</h1>\n{items}\n</body></html>\n")
    return atomic_write_text(out, doc)
