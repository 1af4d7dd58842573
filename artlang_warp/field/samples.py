"""Area-weighted surface samples of an asset's parts: the support of the dense field.

The field f_θ lives on samples x with a part id k(x) and an area weight a_x (Eqs.
point_kinematic_map, factorized_field). The samples are the vertices of a uniformly refined copy of
every part's mesh, so the refined mesh renders them directly through the rasterizer (Eq.
field_distillation): each triangle whose longest edge exceeds the spacing h is split into n² equal
triangles (n = ⌈longest edge / h⌉), coincident vertices of a part are merged, and each sample's
weight is one third of the area of its incident refined triangles (so Σ_x a_x is the part's area).
Samples are stored in their part's link frame, so x(q) = T_k(q) x (Eq. point_kinematic_map).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

from ..asset.model import Asset
from ..errors import AssetError

__all__ = ["FieldSamples", "field_samples", "view_cameras"]


@dataclass
class FieldSamples:
    """Surface samples of an asset and the refined mesh whose vertices they are."""

    points: np.ndarray
    """(N, 3) float64 sample positions in their part's link frame, metres."""
    part_ids: np.ndarray
    """(N,) int32 part of each sample, an index into ``part_names``."""
    part_names: list[str]
    """(P,) the asset's part names, in graph order."""
    areas: np.ndarray
    """(N,) float64 area weight a_x of each sample, m²."""
    faces: np.ndarray
    """(F, 3) int32 refined triangles over the samples."""
    face_part_ids: np.ndarray
    """(F,) int32 part of each refined triangle."""
    spacing: float
    """The spacing h the meshes were refined to, metres."""

    @property
    def count(self) -> int:
        return int(len(self.points))

    def posed(self, asset: Asset, state: Mapping[str, float] | None = None) -> np.ndarray:
        """(N, 3) sample positions in the base frame at a configuration (Eq. point_kinematic_map)."""
        tf = asset.graph.fk(state)
        out = np.empty_like(self.points)
        for k, name in enumerate(self.part_names):
            m = self.part_ids == k
            if m.any():
                T = tf[name]
                out[m] = self.points[m] @ T[:3, :3].T + T[:3, 3]
        return out


def _longest_edges(v: np.ndarray, f: np.ndarray) -> np.ndarray:
    t = v[f]
    e = np.stack([t[:, 1] - t[:, 0], t[:, 2] - t[:, 1], t[:, 0] - t[:, 2]], axis=1)
    return np.linalg.norm(e, axis=2).max(axis=1)


def _grid(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Barycentric grid (M, 3) and triangles (n², 3) of one triangle split n times along each edge."""
    idx = {}
    bary = []
    for i in range(n + 1):
        for j in range(n + 1 - i):
            idx[(i, j)] = len(bary)
            bary.append((n - i - j, i, j))
    tris = []
    for i in range(n):
        for j in range(n - i):
            tris.append((idx[(i, j)], idx[(i + 1, j)], idx[(i, j + 1)]))
            if i + j < n - 1:
                tris.append((idx[(i + 1, j)], idx[(i + 1, j + 1)], idx[(i, j + 1)]))
    return np.array(bary, np.float64) / n, np.array(tris, np.int64)


def _refine(v: np.ndarray, f: np.ndarray, h: float, quantum: float) -> tuple[np.ndarray, np.ndarray]:
    """One part's mesh refined to spacing h, coincident vertices merged, degenerate triangles dropped."""
    ns = np.maximum(1, np.ceil(_longest_edges(v, f) / h - 1e-9)).astype(np.int64)
    pts, tris, off = [], [], 0
    for n in np.unique(ns):
        sel = f[ns == n]
        bary, sub = _grid(int(n))
        corners = v[sel]  # (m, 3, 3)
        p = np.einsum("gc,mcd->mgd", bary, corners).reshape(-1, 3)
        m, g = len(sel), len(bary)
        t = (sub[None, :, :] + (np.arange(m) * g)[:, None, None]).reshape(-1, 3) + off
        pts.append(p)
        tris.append(t)
        off += m * g
    p = np.concatenate(pts)
    t = np.concatenate(tris)
    key = np.round(p / quantum).astype(np.int64)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    t = inverse[t]
    keep = (t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 2] != t[:, 0])
    return p[first], t[keep]


def _estimate(base: int, longest: np.ndarray, h: float) -> float:
    """Sample count at spacing h: the merged vertices plus about (n² − 1)/2 new ones per split triangle."""
    n = np.maximum(1.0, np.ceil(longest / h))
    return base + float((0.5 * (n * n - 1.0)).sum())


def field_samples(asset: Asset, *, count: int = 4096, max_points: int = 200_000) -> FieldSamples:
    """About ``count`` area-weighted samples over every part with geometry (see the module docstring).

    A mesh already finer than the target spacing is not refined: its (merged) vertices are the samples,
    so very dense meshes give more than ``count``; more than ``max_points`` is refused (``AssetError``).
    Deterministic: the same asset always gives the same samples.
    """
    if count < 1:
        raise AssetError(f"field_samples needs count >= 1, got {count}")
    g = asset.graph
    names = g.part_names
    meshes = [(k, p.vertices, p.faces) for k, p in enumerate(g.parts.values()) if p.has_geometry]
    if not meshes:
        raise AssetError("the asset has no part with geometry to sample")
    longest = np.concatenate([_longest_edges(v, f) for _, v, f in meshes])
    scale = max(float(np.ptp(np.concatenate([v for _, v, _ in meshes]), axis=0).max()), 1e-6)
    quantum = 1e-7 * scale
    base = sum(len(np.unique(np.round(v[np.unique(f)] / quantum).astype(np.int64), axis=0)) for _, v, f in meshes)
    lo, hi = 1e-6 * scale, max(float(longest.max()), 1e-6) * 1.0001
    if _estimate(base, longest, hi) < count:
        for _ in range(40):  # bisect h so that the estimated sample count is about ``count``
            mid = math.sqrt(lo * hi)
            if _estimate(base, longest, mid) > count:
                lo = mid
            else:
                hi = mid
    h = hi
    pts, pids, areas, faces, fpids, off = [], [], [], [], [], 0
    for k, v, f in meshes:
        p, t = _refine(v, f, h, quantum)
        tri = p[t]
        a = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
        w = np.zeros(len(p))
        np.add.at(w, t.reshape(-1), np.repeat(a / 3.0, 3))
        pts.append(p)
        pids.append(np.full(len(p), k, np.int32))
        areas.append(w)
        faces.append(t + off)
        fpids.append(np.full(len(t), k, np.int32))
        off += len(p)
        if off > max_points:
            raise AssetError(f"the asset's meshes give more than {max_points} field samples; decimate them first")
    return FieldSamples(points=np.concatenate(pts), part_ids=np.concatenate(pids), part_names=list(names),
                        areas=np.concatenate(areas), faces=np.concatenate(faces).astype(np.int32),
                        face_part_ids=np.concatenate(fpids), spacing=float(h))


def view_cameras(asset: Asset, count: int, *, size: int = 128, elevation_deg: float = 25.0, fov_deg: float = 40.0,
                 state: Mapping[str, float] | None = None, azimuths_deg: Sequence[float] | None = None) -> list:
    """``count`` orbit cameras around the asset at ``state`` (rest by default), the first in front of it.

    They circle the asset's up axis ``elevation_deg`` above its horizon, all looking at the centre of
    its bounding box, far enough that its bounding sphere fills the square ``size`` × ``size`` image;
    ``azimuths_deg`` places them at those azimuths from the front instead of evenly.
    """
    from ..kernels import orbit_cameras

    if count < 1:
        raise AssetError(f"view_cameras needs count >= 1, got {count}")
    v, _, _ = asset.graph.posed_mesh(state)
    if len(v) == 0:
        raise AssetError("the asset has no geometry to look at")
    center = 0.5 * (v.min(0) + v.max(0))
    radius = max(float(np.linalg.norm(v - center, axis=1).max()), 1e-6)
    distance = 1.05 * radius / math.sin(math.radians(fov_deg) / 2)
    frame = asset.graph.frame
    return orbit_cameras(center, distance, count, elevation_deg=elevation_deg, up=frame.up, front=frame.front,
                         fov_deg=fov_deg, width=size, height=size, near=max(1e-4, 0.01 * distance),
                         azimuths_deg=azimuths_deg)
