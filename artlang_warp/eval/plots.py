"""Small PNG line and bar plots for the evaluation report, with PIL (no plotting library needed)."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

__all__ = ["line_plot", "bar_plot"]

_COLORS = [(31, 119, 180), (214, 39, 40), (44, 160, 44), (148, 103, 189), (255, 127, 14)]


def _canvas(width: int, height: int):
    from PIL import Image, ImageDraw

    img = Image.new("RGB", (width, height), "white")
    return img, ImageDraw.Draw(img)


def _axes(draw, box, xlim, ylim, xlabel, ylabel, title, ticks=5, xticks=True):
    x0, y0, x1, y1 = box
    draw.rectangle(box, outline=(0, 0, 0))
    for i in range(ticks + 1):
        fx = i / ticks
        xv = xlim[0] + fx * (xlim[1] - xlim[0])
        px = x0 + fx * (x1 - x0)
        if xticks:
            draw.line([(px, y1), (px, y1 + 4)], fill=(0, 0, 0))
            draw.text((px - 10, y1 + 6), f"{xv:.2g}", fill=(0, 0, 0))
        yv = ylim[0] + fx * (ylim[1] - ylim[0])
        py = y1 - fx * (y1 - y0)
        draw.line([(x0 - 4, py), (x0, py)], fill=(0, 0, 0))
        draw.line([(x0, py), (x1, py)], fill=(235, 235, 235))
        draw.text((x0 - 38, py - 6), f"{yv:.3g}", fill=(0, 0, 0))
    draw.text(((x0 + x1) / 2 - 3 * len(xlabel), y1 + 22), xlabel, fill=(0, 0, 0))
    draw.text((4, y0 - 16), ylabel, fill=(0, 0, 0))
    draw.text(((x0 + x1) / 2 - 3 * len(title), 6), title, fill=(0, 0, 0))


def line_plot(path, series: dict[str, tuple[Sequence[float], Sequence[float]]], *, title: str, xlabel: str,
              ylabel: str, xlim=None, ylim=None, size=(640, 420)) -> Path:
    """One PNG with a line per series ({name: (x, y)}) and a legend."""
    img, draw = _canvas(*size)
    box = (60, 40, size[0] - 20, size[1] - 50)
    xs = [np.asarray(x, float) for x, _ in series.values()]
    ys = [np.asarray(y, float) for _, y in series.values()]
    if xlim is None:
        xlim = (min(float(x.min()) for x in xs), max(float(x.max()) for x in xs))
    if ylim is None:
        lo = min(float(np.nanmin(y)) for y in ys)
        hi = max(float(np.nanmax(y)) for y in ys)
        ylim = (lo, hi if hi > lo else lo + 1.0)
    _axes(draw, box, xlim, ylim, xlabel, ylabel, title)

    def to_px(x, y):
        fx = (x - xlim[0]) / max(xlim[1] - xlim[0], 1e-12)
        fy = (y - ylim[0]) / max(ylim[1] - ylim[0], 1e-12)
        return box[0] + fx * (box[2] - box[0]), box[3] - fy * (box[3] - box[1])

    for k, (name, (x, y)) in enumerate(series.items()):
        color = _COLORS[k % len(_COLORS)]
        pts = [to_px(a, b) for a, b in zip(x, y) if np.isfinite(a) and np.isfinite(b)]
        if len(pts) > 1:
            draw.line(pts, fill=color, width=2)
        elif pts:
            draw.ellipse([pts[0][0] - 3, pts[0][1] - 3, pts[0][0] + 3, pts[0][1] + 3], fill=color)
        draw.line([(box[2] - 200, box[1] + 12 + 14 * k), (box[2] - 180, box[1] + 12 + 14 * k)], fill=color, width=2)
        draw.text((box[2] - 175, box[1] + 6 + 14 * k), name, fill=(0, 0, 0))
    path = Path(path)
    img.save(path)
    return path


def bar_plot(path, labels: Sequence[str], values: Sequence[float], *, title: str, ylabel: str,
             errors: Sequence[float] | None = None, ylim=(0.0, 1.0), size=(720, 420)) -> Path:
    """One PNG bar chart (optional symmetric error bars)."""
    img, draw = _canvas(*size)
    box = (60, 40, size[0] - 20, size[1] - 80)
    _axes(draw, box, (0, len(labels)), ylim, "", ylabel, title, xticks=False)
    n = max(len(labels), 1)
    width = (box[2] - box[0]) / n
    for i, (lab, v) in enumerate(zip(labels, values)):
        fy = (v - ylim[0]) / (ylim[1] - ylim[0])
        top = box[3] - max(min(fy, 1.0), 0.0) * (box[3] - box[1])
        xa, xb = box[0] + i * width + 0.15 * width, box[0] + (i + 0.85) * width
        draw.rectangle([xa, top, xb, box[3]], fill=_COLORS[0])
        if errors is not None:
            e = errors[i] / (ylim[1] - ylim[0]) * (box[3] - box[1])
            xm = (xa + xb) / 2
            draw.line([(xm, top - e), (xm, top + e)], fill=(0, 0, 0), width=1)
        draw.text((xa, box[3] + 6 + 12 * (i % 2)), str(lab)[:18], fill=(0, 0, 0))
        draw.text((xa + 2, top - 14), f"{v:.3f}", fill=(0, 0, 0))
    path = Path(path)
    img.save(path)
    return path
