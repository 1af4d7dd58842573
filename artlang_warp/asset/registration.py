"""Correspondence-free rigid registration of two observations of one rigid part.

The seed recovers each joint of a mesh-input asset "by a correspondence-free registration of the two
states" (Sec. "Semantic-Kinematic Asset Representation"). This module is that registration: surface
sampling with normals, a batched trimmed point-to-plane ICP run from many starts at once (the
symmetry-aware initialisation), and a symmetric trimmed nearest-neighbour fit used to rank the
results. ``artlang_warp.asset.recover`` turns the ranked motions into joints.

All maths is float64 NumPy; nearest neighbours come from ``scipy.spatial.cKDTree``. Every start of
one part is advanced by the same vectorised iteration, so the cost is one KD-tree query and one
batched 6×6 solve per iteration, whatever the number of starts.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from ..config import DEFAULT_RECOVERY, RecoveryConfig
from ..errors import AssetError

__all__ = [
    "Samples",
    "Candidate",
    "sample_geometry",
    "estimate_normals",
    "rotation_angle",
    "exp_so3_batch",
    "icp",
    "symmetric_fit",
    "sampling_floor",
    "motion_distance",
    "start_rotations",
    "PairRegistration",
    "self_symmetries",
]


@dataclass
class Samples:
    """Surface samples of one part in one state."""

    points: np.ndarray
    """(N, 3) float64 sample positions, metres."""
    normals: np.ndarray
    """(N, 3) float64 unit normals (sign arbitrary for point clouds: point-to-plane ignores it)."""

    def __len__(self) -> int:
        return len(self.points)

    def transformed(self, rotation: np.ndarray, translation: np.ndarray) -> "Samples":
        return Samples(self.points @ rotation.T + translation, self.normals @ rotation.T)


@dataclass
class Candidate:
    """One registered rigid motion x ↦ R x + t of a part from state 0 to state 1."""

    rotation: np.ndarray
    """(3, 3) float64 rotation R."""
    translation: np.ndarray
    """(3,) float64 translation t, metres."""
    fit: float
    """Symmetric trimmed mean nearest-neighbour distance after the motion, metres (lower is better)."""
    inlier_fraction: float = 1.0
    """Fraction of samples (both directions) within the inlier distance after the motion."""
    rmse: float = 0.0
    """Trimmed RMS point-to-plane residual of the last ICP iteration, metres."""

    @property
    def angle(self) -> float:
        return rotation_angle(self.rotation)

    def matrix(self) -> np.ndarray:
        out = np.eye(4)
        out[:3, :3] = self.rotation
        out[:3, 3] = self.translation
        return out


# --------------------------------------------------------------------------------------- sampling
def estimate_normals(points: np.ndarray, k: int = 10) -> np.ndarray:
    """Unoriented unit normals of a point cloud: smallest principal direction of each k-neighbourhood."""
    pts = np.asarray(points, dtype=np.float64)
    n = len(pts)
    if n < 3:
        return np.tile([0.0, 0.0, 1.0], (n, 1))
    k = int(min(k, n))
    _, idx = cKDTree(pts).query(pts, k=k, workers=1)
    nb = pts[idx]
    nb -= nb.mean(axis=1, keepdims=True)
    cov = np.matmul(np.transpose(nb, (0, 2, 1)), nb)
    _, vecs = np.linalg.eigh(cov)
    return vecs[:, :, 0]


def sample_geometry(geometry, count: int, rng: np.random.Generator) -> Samples:
    """``count`` area-uniform surface samples (with face normals) of a mesh, or a subset of a point cloud.

    ``geometry`` is a ``trimesh.Trimesh``, a ``(vertices, faces)`` pair, or an (N, 3) point array.
    A point cloud with more than ``count`` points is subsampled without replacement; its normals are
    estimated from 10 nearest neighbours.
    """
    verts, faces = _as_arrays(geometry)
    if faces is None or len(faces) == 0:
        # Shuffled even when all points are kept: callers probe "the first k samples".
        verts = verts[rng.permutation(len(verts))[:count]]
        return Samples(verts, estimate_normals(verts))
    tri = verts[faces]
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    area2 = np.linalg.norm(cross, axis=1)
    total = float(area2.sum())
    if not np.isfinite(total) or total <= 0.0:
        raise AssetError("mesh has zero surface area; cannot sample it")
    fid = rng.choice(len(faces), size=count, p=area2 / total)
    r1, r2 = rng.random(count), rng.random(count)
    s1 = np.sqrt(r1)
    a, b, c = 1.0 - s1, s1 * (1.0 - r2), s1 * r2
    t = tri[fid]
    pts = a[:, None] * t[:, 0] + b[:, None] * t[:, 1] + c[:, None] * t[:, 2]
    nrm = cross[fid] / area2[fid, None]
    return Samples(pts, nrm)


def _as_arrays(geometry) -> tuple[np.ndarray, np.ndarray | None]:
    if hasattr(geometry, "vertices") and hasattr(geometry, "faces"):
        return np.asarray(geometry.vertices, np.float64), np.asarray(geometry.faces, np.int64)
    if hasattr(geometry, "vertices"):  # trimesh.PointCloud
        return np.asarray(geometry.vertices, np.float64), None
    if isinstance(geometry, tuple) and len(geometry) == 2:
        return np.asarray(geometry[0], np.float64).reshape(-1, 3), np.asarray(geometry[1], np.int64).reshape(-1, 3)
    arr = np.asarray(geometry, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise AssetError(f"point cloud must be an (N, 3) array, got shape {arr.shape}")
    return arr, None


# --------------------------------------------------------------------------------------- rotations
def rotation_angle(rotation: np.ndarray) -> float:
    """Geodesic angle of a rotation matrix in [0, π] (radians)."""
    return float(np.arccos(np.clip((np.trace(rotation) - 1.0) * 0.5, -1.0, 1.0)))


def exp_so3_batch(w: np.ndarray) -> np.ndarray:
    """(S, 3) rotation vectors to (S, 3, 3) rotation matrices (Rodrigues, series near 0)."""
    w = np.asarray(w, dtype=np.float64)
    th = np.linalg.norm(w, axis=1)
    small = th < 1e-4
    t2 = th * th
    safe = np.where(small, 1.0, th)
    a = np.where(small, 1.0 - t2 / 6.0, np.sin(safe) / safe)
    b = np.where(small, 0.5 - t2 / 24.0, (1.0 - np.cos(safe)) / (safe * safe))
    k = np.zeros((len(w), 3, 3))
    k[:, 0, 1], k[:, 0, 2], k[:, 1, 2] = -w[:, 2], w[:, 1], -w[:, 0]
    k[:, 1, 0], k[:, 2, 0], k[:, 2, 1] = w[:, 2], -w[:, 1], w[:, 0]
    return np.eye(3) + a[:, None, None] * k + b[:, None, None] * (k @ k)


def _axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    return exp_so3_batch((np.asarray(axis, float) * angle)[None])[0]


def _principal_axes(points: np.ndarray) -> np.ndarray:
    """Columns: principal directions, largest spread first, forming a right-handed frame."""
    c = points - points.mean(axis=0)
    _, vecs = np.linalg.eigh(c.T @ c)
    e = vecs[:, ::-1].copy()
    if np.linalg.det(e) < 0:
        e[:, 2] = -e[:, 2]
    return e


def start_rotations(src: np.ndarray, tgt: np.ndarray, *, axes: np.ndarray | None = None,
                    config: RecoveryConfig = DEFAULT_RECOVERY) -> np.ndarray:
    """The symmetry-aware starting rotations (S, 3, 3).

    Identity; the four proper principal-axis alignments of source onto target (the sign flips of a
    symmetric part); and rotations by ``config.start_angles_deg`` about each distinct candidate axis
    (the frame's axes ``axes`` and the source's principal axes). A box door is symmetric under 180°
    about its three principal axes; these starts put one ICP run in the basin of each reading, and
    the ranking plus the plausibility prior of ``recover`` decide between them.
    """
    out = [np.eye(3)]
    e0, e1 = _principal_axes(src), _principal_axes(tgt)
    for d in ((1, 1, 1), (1, -1, -1), (-1, 1, -1), (-1, -1, 1)):
        out.append(e1 @ np.diag(d) @ e0.T)
    cand = [] if axes is None else [np.asarray(a, float) for a in axes]
    cand += [e0[:, i] for i in range(3)]
    uniq: list[np.ndarray] = []
    for a in cand:
        a = a / np.linalg.norm(a)
        if all(abs(float(a @ b)) < 0.97 for b in uniq):
            uniq.append(a)
    for a in uniq:
        for deg in config.start_angles_deg:
            out.append(_axis_rotation(a, np.deg2rad(deg)))
    return np.stack(out)


# --------------------------------------------------------------------------------------------- ICP
def icp(src: np.ndarray, tgt: Samples, tree: cKDTree, rotations: np.ndarray, translations: np.ndarray, *,
        iterations: int, trim: float, mode: str = "rigid", tol: float = 2e-4) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Batched trimmed point-to-plane ICP from S starts; returns (R (S,3,3), t (S,3), rmse (S,)).

    ``mode`` constrains the motion: "rigid" (6 DoF), "translation" (R stays the start's rotation)
    or "zero_pitch" (after each step the translation's component along the rotation axis is
    removed, so the result is a pure rotation about some line: the revolute model).

    Each iteration linearises r_i = n_i·(R x_i + t − q_i) in (ω, δt) and solves the damped normal
    equations of the trimmed residuals (the ``trim`` fraction with the closest matches), plus a small
    point-to-point term that pins the directions a flat part leaves free to slide.
    """
    r = np.array(rotations, dtype=np.float64, copy=True)
    t = np.array(translations, dtype=np.float64, copy=True)
    s, m = len(r), len(src)
    rmse = np.full(s, np.inf)
    active = np.ones(s, dtype=bool)
    keep = max(3, int(round(trim * m)))
    pp = 0.05  # weight of the point-to-point term, relative to point-to-plane
    eye3, eye6 = np.eye(3), np.eye(6)
    for _ in range(iterations):
        ids = np.flatnonzero(active)
        if len(ids) == 0:
            break
        k_s = len(ids)
        x = np.matmul(src, np.transpose(r[ids], (0, 2, 1))) + t[ids, None, :]
        d, nn = _query(tree, x.reshape(-1, 3))
        d, nn = d.reshape(k_s, m), nn.reshape(k_s, m)
        if keep < m:
            sel = np.argpartition(d, keep - 1, axis=1)[:, :keep]
            rows = np.arange(k_s)[:, None]
            xs, nn = x[rows, sel], nn[rows, sel]
        else:
            xs = x
        q = tgt.points[nn]
        n = tgt.normals[nn]
        e = xs - q
        res = np.sum(e * n, axis=2)
        rmse[ids] = np.sqrt(np.mean(res * res, axis=1))
        if mode == "translation":
            h = np.matmul(np.transpose(n, (0, 2, 1)), n) + (pp + 1e-9) * keep * eye3
            g = np.sum(n * res[..., None], axis=1) + pp * e.sum(axis=1)
            dt = -np.linalg.solve(h, g[..., None])[..., 0]
            t[ids] += dt
            step = np.linalg.norm(dt, axis=1)
        else:
            x0, x1, x2 = xs[..., 0], xs[..., 1], xs[..., 2]
            n0, n1, n2 = n[..., 0], n[..., 1], n[..., 2]
            a = np.stack([x1 * n2 - x2 * n1, x2 * n0 - x0 * n2, x0 * n1 - x1 * n0, n0, n1, n2], axis=2)
            h = np.matmul(np.transpose(a, (0, 2, 1)), a)
            g = np.sum(a * res[..., None], axis=1)
            # Point-to-point rows: e + (−[x]× ω + δt); J = [−[x]×, I].
            xx = np.matmul(np.transpose(xs, (0, 2, 1)), xs)
            sq = np.trace(xx, axis1=1, axis2=2)
            sx = xs.sum(axis=1)
            hx = np.zeros((k_s, 3, 3))
            hx[:, 0, 1], hx[:, 0, 2], hx[:, 1, 2] = -sx[:, 2], sx[:, 1], -sx[:, 0]
            hx[:, 1, 0], hx[:, 2, 0], hx[:, 2, 1] = sx[:, 2], -sx[:, 1], sx[:, 0]
            h[:, :3, :3] += pp * (sq[:, None, None] * eye3 - xx)
            h[:, :3, 3:] += pp * hx
            h[:, 3:, :3] -= pp * hx
            h[:, 3:, 3:] += pp * keep * eye3
            e0, e1, e2 = e[..., 0], e[..., 1], e[..., 2]
            g[:, :3] += pp * np.stack([(x1 * e2 - x2 * e1).sum(1), (x2 * e0 - x0 * e2).sum(1),
                                       (x0 * e1 - x1 * e0).sum(1)], axis=1)
            g[:, 3:] += pp * e.sum(axis=1)
            delta = -np.linalg.solve(h + 1e-9 * keep * eye6, g[..., None])[..., 0]
            dr = exp_so3_batch(delta[:, :3])
            r[ids] = dr @ r[ids]
            t[ids] = np.matmul(dr, t[ids][..., None])[..., 0] + delta[:, 3:]
            if mode == "zero_pitch":
                t[ids] = _remove_pitch(r[ids], t[ids])
            step = np.linalg.norm(delta, axis=1)
        active[ids[step < tol]] = False
    return r, t, rmse


def _remove_pitch(r: np.ndarray, t: np.ndarray) -> np.ndarray:
    w = np.stack([r[:, 2, 1] - r[:, 1, 2], r[:, 0, 2] - r[:, 2, 0], r[:, 1, 0] - r[:, 0, 1]], axis=1)
    nw = np.linalg.norm(w, axis=1)
    out = t.copy()
    # Near 0 and π the antisymmetric part vanishes; use the symmetric part's dominant column there.
    for i in range(len(r)):
        if nw[i] > 1e-6:
            u = w[i] / nw[i]
        else:
            ang = rotation_angle(r[i])
            if ang < 1e-3:
                continue
            s = (r[i] + np.eye(3)) * 0.5
            j = int(np.argmax(np.diag(s)))
            u = s[:, j] / np.linalg.norm(s[:, j])
        out[i] = t[i] - (t[i] @ u) * u
    return out


# ------------------------------------------------------------------------------------------- fits
def _query(tree: cKDTree, x: np.ndarray):
    # Worker threads only pay off for large batches on a small CPU.
    return tree.query(x, workers=-1 if len(x) > 3000 else 1)


def _trimmed_mean(d: np.ndarray, trim: float) -> float:
    k = max(1, int(round(trim * len(d))))
    if k >= len(d):
        return float(d.mean())
    return float(np.partition(d, k - 1)[:k].mean())


def symmetric_fit(src: np.ndarray, rotation: np.ndarray, translation: np.ndarray, tgt_points: np.ndarray,
                  tgt_tree: cKDTree, *, trim: float, inlier_distance: float | None = None,
                  src_probe: np.ndarray | None = None, tgt_probe: np.ndarray | None = None,
                  src_tree: cKDTree | None = None) -> tuple[float, float]:
    """(fit, inlier fraction) of the moved source against the target.

    fit = ½ (trimmed mean NN distance source→target + trimmed mean target→source), metres. Both
    directions are needed: a small part can sit inside a large one's samples with a perfect one-way
    distance. The inlier fraction counts samples of both directions within ``inlier_distance``.
    ``src_probe``/``tgt_probe`` (index arrays) restrict the queried points of each direction; the
    matched side is always complete. With ``src_tree`` (a KD-tree of the unmoved ``src``) the
    target→source direction queries the target moved back by the inverse motion: the same distances,
    no tree to build.
    """
    qa = src if src_probe is None else src[src_probe]
    qb = tgt_points if tgt_probe is None else tgt_points[tgt_probe]
    d1, _ = _query(tgt_tree, qa @ rotation.T + translation)
    if src_tree is None:
        d2, _ = _query(cKDTree(src @ rotation.T + translation), qb)
    else:
        d2, _ = _query(src_tree, (qb - translation) @ rotation)
    fit = 0.5 * (_trimmed_mean(d1, trim) + _trimmed_mean(d2, trim))
    if inlier_distance is None:
        return fit, 1.0
    inl = 0.5 * (float(np.mean(d1 <= inlier_distance)) + float(np.mean(d2 <= inlier_distance)))
    return fit, inl


def sampling_floor(samples: Samples, rng: np.random.Generator, *, trim: float, probe_points: int = 1000) -> float:
    """The fit a perfect alignment reaches at this sampling density and noise, metres.

    Two random halves of one state's samples are two independent samplings of the same surface; their
    symmetric fit, scaled by 1/√2 for the doubled density of a full state, is the floor every correct
    registration of two states lands near. Noise raises it the same way it raises the real fit.
    """
    n = len(samples)
    if n < 8:
        return 0.0
    perm = rng.permutation(n)
    a, b = samples.points[perm[: n // 2]], samples.points[perm[n // 2:]]
    probe = None if n // 2 <= probe_points else np.arange(probe_points)  # the halves are already shuffled
    fit, _ = symmetric_fit(a, np.eye(3), np.zeros(3), b, cKDTree(b), trim=trim, src_probe=probe, tgt_probe=probe,
                           src_tree=cKDTree(a))
    return fit / np.sqrt(2.0)


def self_symmetries(samples: Samples, floor: float, *, axes: np.ndarray | None = None,
                    rng: np.random.Generator,
                    config: RecoveryConfig = DEFAULT_RECOVERY) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Rigid motions that map the part onto itself: ((4, 4) transforms, axes of round symmetry).

    Tested: 180° about each principal axis and each of ``axes`` through the centroid (a box, a slab:
    the flips), and 90° or 120° about each principal axis (order 3, 4, 6 or round: a knob, a porthole
    door). A round axis contributes every 30° turn about it. Each turn gets a translation-only ICP
    first, since the sample centroid is off the true centre by ~radius/√N, which a flip doubles. A turn
    is a symmetry when it then moves the samples onto themselves within ``symmetry_ratio`` × floor.
    """
    pts = samples.points
    c = pts.mean(axis=0)
    x = pts - c
    count = max(200, config.fit_points // 2)
    probe = None if len(x) <= count else np.sort(rng.choice(len(x), size=count, replace=False))
    tree = cKDTree(x)
    target = Samples(x, samples.normals)
    xp = x if probe is None else x[probe]

    def symmetric(axis: np.ndarray, deg: float) -> np.ndarray | None:
        r = _axis_rotation(axis, np.deg2rad(deg))
        d, _ = _query(tree, xp @ r.T)
        if _trimmed_mean(d, config.fit_trim) > 4.0 * floor:  # clearly not: spare the ICP
            return None
        _, t, _ = icp(xp, target, tree, r[None], np.zeros((1, 3)), iterations=4, trim=config.trim, mode="translation")
        fit, _ = symmetric_fit(x, r, t[0], x, tree, trim=config.fit_trim, src_probe=probe, tgt_probe=probe,
                               src_tree=tree)
        if fit > config.symmetry_ratio * floor:
            return None
        out = np.eye(4)
        out[:3, :3], out[:3, 3] = r, c + t[0] - r @ c
        return out

    e = _principal_axes(pts)
    spread = np.sqrt(np.maximum(np.linalg.eigvalsh(x.T @ x / len(x))[::-1], 0.0))
    cand: list[np.ndarray] = []
    # The object's axes first: a near-square slab's in-plane principal axes are arbitrary.
    for a in ([] if axes is None else [np.asarray(v, float) for v in axes]) + [e[:, k] for k in range(3)]:
        a = a / np.linalg.norm(a)
        if all(abs(float(a @ b)) < 0.999 for b in cand):
            cand.append(a)
    ops = [m for m in (symmetric(a, 180.0) for a in cand) if m is not None]
    round_axes = []
    for k in range(3):
        a = e[:, k]
        # Order ≥ 3 about an axis makes the spread across it the same in every direction.
        i, j = [m for m in range(3) if m != k]
        if abs(spread[i] - spread[j]) > 0.35 * max(spread[i], spread[j]):
            continue
        if symmetric(a, 90.0) is not None or symmetric(a, 120.0) is not None:
            round_axes.append(a)
            for d in range(30, 360, 30):
                if d != 180:
                    m = np.eye(4)
                    m[:3, :3] = _axis_rotation(a, np.deg2rad(d))
                    m[:3, 3] = c - m[:3, :3] @ c
                    ops.append(m)
    return ops, round_axes


# -------------------------------------------------------------------------------------- register
def motion_distance(a: Candidate, b: Candidate, points: np.ndarray) -> float:
    """RMS distance between where two motions put the same points (metres)."""
    d = points @ (a.rotation - b.rotation).T + (a.translation - b.translation)
    return float(np.sqrt(np.mean(np.sum(d * d, axis=1))))


def _distinct(cands: list[Candidate], points: np.ndarray, sep: float) -> list[Candidate]:
    """Drop candidates that move ``points`` to within ``sep`` (RMS) of a better one."""
    out: list[Candidate] = []
    for c in cands:
        if all(motion_distance(c, o, points) >= sep for o in out):
            out.append(c)
    return out


class PairRegistration:
    """Registration of one part's state-0 samples onto its state-1 samples.

    Geometry is centred on the source centroid and scaled by its RMS radius once, so ICP's damping
    and the rotation linearisation behave the same for a 2 cm knob and a 2 m wardrobe; motions going
    in and out are in input units (x ↦ R x + t, metres).
    """

    def __init__(self, src: Samples, tgt: Samples, *, rng: np.random.Generator, floor: float | None = None,
                 config: RecoveryConfig = DEFAULT_RECOVERY):
        self.src, self.tgt, self.rng, self.config = src, tgt, rng, config
        self.floor = floor
        self.c = src.points.mean(axis=0)
        scale = float(np.sqrt(np.mean(np.sum((src.points - self.c) ** 2, axis=1))))
        self.scale = scale if scale > 1e-12 else 1.0
        self.x = (src.points - self.c) / self.scale
        self.y = Samples((tgt.points - self.c) / self.scale, tgt.normals)
        self.tree = cKDTree(self.y.points)
        self.src_tree = cKDTree(self.x)
        # Fixed probe subsets: every candidate is scored on the same points, so fits compare paired.
        self._src_probe = self._probe(len(self.x), config.fit_points)
        self._tgt_probe = self._probe(len(self.y.points), config.fit_points)

    def _probe(self, n: int, count: int) -> np.ndarray | None:
        return None if n <= count else np.sort(self.rng.choice(n, size=count, replace=False))

    # normalised ↔ input units: (x1 − c)/s = R (x0 − c)/s + t  ⇔  x1 = R x0 + (c − R c + s t)
    def _to_input(self, r: np.ndarray, t: np.ndarray) -> np.ndarray:
        return self.c - r @ self.c + self.scale * t

    def _to_normalised(self, r: np.ndarray, t: np.ndarray) -> np.ndarray:
        return (r @ self.c + t - self.c) / self.scale

    def _score(self, r: np.ndarray, t: np.ndarray, rmse: float) -> Candidate:
        cfg = self.config
        inlier_d = None if self.floor is None else cfg.inlier_factor * self.floor / self.scale
        fit, inl = symmetric_fit(self.x, r, t, self.y.points, self.tree, trim=cfg.fit_trim, inlier_distance=inlier_d,
                                 src_probe=self._src_probe, tgt_probe=self._tgt_probe, src_tree=self.src_tree)
        return Candidate(r.copy(), self._to_input(r, t), fit * self.scale, inl, rmse * self.scale)

    def _subset(self, count: int) -> np.ndarray:
        m = min(count, len(self.x))
        return self.x[self.rng.choice(len(self.x), size=m, replace=False)]

    def evaluate(self, rotation: np.ndarray, translation: np.ndarray) -> Candidate:
        """Score a given motion without moving it."""
        r = np.asarray(rotation, np.float64)
        return self._score(r, self._to_normalised(r, np.asarray(translation, np.float64)), 0.0)

    def distance(self, rotation: np.ndarray, translation: np.ndarray, *, points: int = 300) -> float:
        """One-way trimmed mean NN distance (metres) of ``points`` source samples moved by x ↦ R x + t:
        a cheap check of whether a motion explains this part at all."""
        r = np.asarray(rotation, np.float64)
        t = self._to_normalised(r, np.asarray(translation, np.float64))
        d, _ = _query(self.tree, self.x[: min(points, len(self.x))] @ r.T + t)
        return _trimmed_mean(d, self.config.fit_trim) * self.scale

    def refine(self, rotation: np.ndarray, translation: np.ndarray, *, mode: str = "rigid",
               quick: bool = False) -> Candidate:
        """One ICP run (``mode`` as in ``icp``) from x ↦ R x + t on ``polish_points`` samples
        (``quick``: the refinement stage's ``fine_points`` and ``fine_iterations``)."""
        cfg = self.config
        r0 = np.asarray(rotation, np.float64)
        t0 = self._to_normalised(r0, np.asarray(translation, np.float64))
        points, iterations = (cfg.fine_points, cfg.fine_iterations) if quick else (cfg.polish_points,
                                                                                  cfg.polish_iterations)
        r, t, rmse = icp(self._subset(points), self.y, self.tree, r0[None], t0[None],
                         iterations=iterations, trim=cfg.trim, mode=mode)
        return self._score(r[0], t[0], float(rmse[0]))

    def _ranked(self, pts: np.ndarray, rots: np.ndarray, trans: np.ndarray, keep: int) -> list[Candidate]:
        """The ``keep`` best distinct motions by trimmed one-way NN distance of ``pts`` (normalised)."""
        moved = np.einsum("sij,mj->smi", rots, pts) + trans[:, None, :]
        d, _ = _query(self.tree, moved.reshape(-1, 3))
        score = np.array([_trimmed_mean(row, self.config.trim) for row in d.reshape(len(rots), len(pts))])
        order = np.argsort(score, kind="stable")
        probe = pts[: min(64, len(pts))]
        out: list[Candidate] = []
        for i in order:
            c = Candidate(rots[i], trans[i], float(score[i]))
            if all(motion_distance(c, o, probe) >= self.config.distinct_separation for o in out):
                out.append(c)
                if len(out) == keep:
                    break
        return out

    def register(self, *, axes: np.ndarray | None = None,
                 about: list[tuple[np.ndarray, np.ndarray]] | None = None) -> list[Candidate]:
        """Multi-start trimmed ICP; distinct local optima, best fit first.

        Every start rotation (``start_rotations``) with the centroids aligned, plus the untouched
        identity, plus (``about``) turns of the part about its own principal axes composed with each
        given motion, is screened by one nearest-neighbour pass on ``screen_points`` samples; the
        ``screen_keep`` best distinct starts run ``coarse_iterations`` of ICP on ``coarse_points``
        samples; the ``keep_candidates`` best distinct results are refined on ``fine_points`` samples
        and ranked by ``symmetric_fit``.
        """
        cfg = self.config
        x, y = self.x, self.y
        rots = start_rotations(x, y.points, axes=axes, config=cfg)
        trans = y.points.mean(axis=0)[None, :] - np.einsum("sij,j->si", rots, x.mean(axis=0))
        rots = np.concatenate([rots, np.eye(3)[None]])
        trans = np.concatenate([trans, np.zeros((1, 3))])
        if about:
            # Starts relative to given motions (a touching part's): M ∘ turn about our own axes, so
            # a dial turned on a door that turned is found without covering all of SO(3).
            e0 = _principal_axes(x)
            spins = [_axis_rotation(e0[:, k], np.deg2rad(d)) for k in range(3) for d in cfg.start_angles_deg]
            for r_m, t_m in about:
                t_n = self._to_normalised(r_m, t_m)
                extra = np.stack([r_m @ sp for sp in spins])
                rots = np.concatenate([rots, extra])
                trans = np.concatenate([trans, np.repeat(t_n[None], len(extra), axis=0)])

        # Screen every start with one nearest-neighbour pass, then run ICP from the best few.
        xs = self._subset(cfg.screen_points)
        pool = self._ranked(xs, rots, trans, cfg.screen_keep)
        xc = self._subset(cfg.coarse_points)
        r, t, _ = icp(xc, y, self.tree, np.stack([p.rotation for p in pool]), np.stack([p.translation for p in pool]),
                      iterations=cfg.coarse_iterations, trim=cfg.trim)
        pool = self._ranked(xc, r, t, cfg.keep_candidates)
        pool = [p for p in pool if p.fit <= cfg.keep_ratio * pool[0].fit + 1e-12]

        r, t, rmse = icp(self._subset(cfg.fine_points), y, self.tree, np.stack([p.rotation for p in pool]),
                         np.stack([p.translation for p in pool]), iterations=cfg.fine_iterations, trim=cfg.trim)
        out = sorted((self._score(r[i], t[i], float(rmse[i])) for i in range(len(r))), key=lambda cand: cand.fit)
        return _distinct(out, self.src.points[: min(256, len(self.src))], cfg.distinct_separation * self.scale)
