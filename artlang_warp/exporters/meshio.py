"""Deterministic mesh writing (byte-identical for identical input)."""

from __future__ import annotations

import io

import numpy as np

__all__ = ["obj_bytes"]


def obj_bytes(vertices: np.ndarray, faces: np.ndarray, *, name: str | None = None) -> bytes:
    """A Wavefront OBJ with full float64 precision (``%.17g``) and 1-based faces."""
    buf = io.StringIO()
    if name:
        buf.write(f"o {name}\n")
    if len(vertices):
        np.savetxt(buf, np.asarray(vertices, np.float64), fmt="v %.17g %.17g %.17g")
    if len(faces):
        np.savetxt(buf, np.asarray(faces, np.int64) + 1, fmt="f %d %d %d")
    return buf.getvalue().encode("ascii")
