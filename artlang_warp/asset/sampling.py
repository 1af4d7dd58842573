"""Area-weighted surface samples of parts (seeded), used by endpoint features, fields and metrics."""

from __future__ import annotations

import numpy as np

__all__ = ["sample_surface", "triangle_areas"]


def triangle_areas(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    v = vertices[faces]
    return 0.5 * np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1)


def sample_surface(vertices: np.ndarray, faces: np.ndarray, count: int, *, seed: int = 0,
                   return_faces: bool = False):
    """``count`` points uniformly distributed over the surface area (seeded); (count, 3) float64.

    An empty or zero-area mesh gives its vertices (or nothing), never an error.
    """
    rng = np.random.default_rng(seed)
    if len(faces) == 0:
        pts = np.asarray(vertices, np.float64)[:count]
        return (pts, np.zeros(len(pts), np.int64)) if return_faces else pts
    areas = triangle_areas(vertices, faces)
    total = float(areas.sum())
    if total <= 0 or not np.isfinite(total):
        idx = rng.integers(0, len(faces), count)
    else:
        idx = rng.choice(len(faces), size=count, p=areas / total)
    r1, r2 = rng.random(count), rng.random(count)
    s = np.sqrt(r1)
    a, b, c = 1 - s, s * (1 - r2), s * r2
    tri = vertices[faces[idx]]
    pts = a[:, None] * tri[:, 0] + b[:, None] * tri[:, 1] + c[:, None] * tri[:, 2]
    return (pts, idx) if return_faces else pts
