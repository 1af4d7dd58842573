"""Closed, outward-wound triangle-mesh primitives for the procedural assets (float64, metres).

Every primitive is a closed 2-manifold with counter-clockwise faces seen from outside: axis-aligned
boxes (optionally with rectangular pockets recessed into one face: the cavities of cabinets, the
insides of trays, bins and bowls), elliptical cylinders, rings and cups. A ``Tessellation`` says how
finely they are cut; ``retessellate`` splits random edges and shuffles every index so that two
tessellations of one surface share no vertex correspondence (the mesh-input recovery tests need
that).

A part's geometry is a tuple of ``Prim`` specs; ``build_mesh`` turns it into one (V, F) mesh whose
components are each closed (touching components are not welded together, so every edge keeps
exactly two faces).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["Tessellation", "Prim", "box", "cylinder", "ring", "cup", "build_mesh", "retessellate"]

_AXIS_INDEX = {"x": 0, "y": 1, "z": 2}

# Rotations (columns: images of the canonical axes) that carry canonical +x onto each face normal.
_FACE_ROTATION = {
    "+x": np.eye(3),
    "-x": np.diag([-1.0, -1.0, 1.0]),
    "+y": np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
    "-y": np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
    "+z": np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]),
    "-z": np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]),
}
# Rotations carrying the canonical +z (cylinder axis) onto +x, +y, +z; cyclic, so det = +1.
_AXIS_ROTATION = {
    "x": np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
    "y": np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]),
    "z": np.eye(3),
}


@dataclass(frozen=True)
class Tessellation:
    """How finely primitives are cut."""

    segments: int = 24
    """Segments around a full turn of a round primitive (≥ 8)."""
    cuts: int = 0
    """Extra interior cuts per interval along each box axis and along cylinder heights."""
    seed: int | None = None
    """When set, the extra cuts fall at random positions drawn from this seed instead of evenly."""

    def rng(self) -> np.random.Generator | None:
        return None if self.seed is None else np.random.default_rng(self.seed)


@dataclass(frozen=True)
class Prim:
    """One closed primitive of a part, in some frame; ``points`` are positions, ``params`` are sizes."""

    kind: str
    """"box", "cylinder", "ring" or "cup"."""
    points: dict = field(default_factory=dict)
    """Position-valued arrays (metres): box ``lo``/``hi`` (3,) and ``pockets`` (k, 2, 3); ``center`` (3,)."""
    params: dict = field(default_factory=dict)
    """Translation-invariant parameters (half extents, axis, wall thickness...)."""

    def shifted(self, offset) -> "Prim":
        """The same primitive with every position moved by ``offset`` (3,) metres."""
        d = np.asarray(offset, dtype=np.float64)
        return Prim(self.kind, {k: np.asarray(v) + d for k, v in self.points.items()}, dict(self.params))


def box(lo, hi, *, pockets=()) -> Prim:
    """Axis-aligned box between corners ``lo`` and ``hi`` (3,), metres.

    ``pockets`` are axis-aligned regions (lo, hi) removed from the box; each must touch the same one
    face of the box and lie strictly inside it, without overlapping the others.
    """
    lo, hi = np.asarray(lo, np.float64), np.asarray(hi, np.float64)
    pk = np.asarray([[np.asarray(a, np.float64), np.asarray(b, np.float64)] for a, b in pockets]).reshape(-1, 2, 3)
    return Prim("box", {"lo": np.minimum(lo, hi), "hi": np.maximum(lo, hi), "pockets": np.sort(pk, axis=1)})


def cylinder(center, half, *, axis: str = "z") -> Prim:
    """Elliptical cylinder: centre (3,), half extents (3,) along x, y, z; ``axis`` names its height axis."""
    return Prim("cylinder", {"center": np.asarray(center, np.float64)}, {"half": tuple(map(float, half)), "axis": axis})


def ring(center, half, inner, *, axis: str = "z") -> Prim:
    """Elliptical ring (genus 1): outer half extents ``half`` (3,), ``inner`` (2,) hole semi-axes, metres."""
    return Prim(
        "ring",
        {"center": np.asarray(center, np.float64)},
        {"half": tuple(map(float, half)), "inner": tuple(map(float, inner)), "axis": axis},
    )


def cup(center, half, *, wall: float, floor: float, axis: str = "z") -> Prim:
    """Elliptical cup open toward +axis: outer half extents (3,), side ``wall`` and ``floor`` thickness, m."""
    return Prim(
        "cup",
        {"center": np.asarray(center, np.float64)},
        {"half": tuple(map(float, half)), "wall": float(wall), "floor": float(floor), "axis": axis},
    )


# ----------------------------------------------------------------------------- building blocks
def _breaks(required, cuts: int, rng: np.random.Generator | None) -> np.ndarray:
    req = np.unique(np.asarray(required, dtype=np.float64))
    if cuts <= 0 or len(req) < 2:
        return req
    a, b = req[:-1, None], req[1:, None]
    if rng is None:
        t = np.broadcast_to(np.arange(1, cuts + 1) / (cuts + 1), (len(req) - 1, cuts))
    else:
        t = np.sort(rng.uniform(0.2, 0.8, size=(len(req) - 1, cuts)), axis=1)
    return np.unique(np.concatenate([req, (a + (b - a) * t).ravel()]))


def _grid(axis: int, value: float, c1, c2, sign: int, keep=None):
    """Quads on the plane ``coord[axis] = value`` over the grid c1 × c2 (along the next two axes in
    cyclic order), wound so that their normal points along ``sign`` · e_axis."""
    a1, a2 = (axis + 1) % 3, (axis + 2) % 3
    n1, n2 = len(c1), len(c2)
    v = np.empty((n1 * n2, 3))
    v[:, axis] = value
    v[:, a1] = np.repeat(c1, n2)
    v[:, a2] = np.tile(c2, n1)
    idx = np.arange(n1 * n2).reshape(n1, n2)
    i00 = idx[:-1, :-1]
    if keep is not None:
        i00 = i00[keep]
    i00 = i00.reshape(-1, 1)
    # Corner offsets of a cell (i, j), (i+1, j), (i+1, j+1), (i, j+1) in the flattened grid.
    tri = np.array([[0, n2, n2 + 1], [0, n2 + 1, 1]] if sign > 0 else [[n2 + 1, n2, 0], [1, n2 + 1, 0]])
    f = (i00[:, None, :] + tri[None]).reshape(-1, 3)
    return v, f


def _weld(vs, fs):
    """Concatenate pieces, merge coincident vertices, drop unreferenced ones."""
    offs = np.cumsum([0] + [len(v) for v in vs[:-1]])
    v = np.concatenate(vs)
    f = np.concatenate([fi + o for fi, o in zip(fs, offs)])
    uniq, inv = np.unique(v, axis=0, return_inverse=True)
    f = inv.reshape(-1)[f]
    used = np.zeros(len(uniq), dtype=bool)
    used[f] = True
    remap = np.cumsum(used) - 1
    return uniq[used], remap[f].astype(np.int64)


def _box_canonical(lo, hi, pockets, cuts, rng):
    """Box with pockets recessed into its +x face (canonical orientation)."""
    xs = _breaks([lo[0], hi[0]], cuts, rng)
    ys = _breaks(np.concatenate([[lo[1], hi[1]], pockets[:, :, 1].ravel()]), cuts, rng)
    zs = _breaks(np.concatenate([[lo[2], hi[2]], pockets[:, :, 2].ravel()]), cuts, rng)
    ym, zm = 0.5 * (ys[:-1] + ys[1:]), 0.5 * (zs[:-1] + zs[1:])
    keep = np.ones((len(ym), len(zm)), dtype=bool)
    for p in pockets:
        keep &= ~(((ym > p[0, 1]) & (ym < p[1, 1]))[:, None] & ((zm > p[0, 2]) & (zm < p[1, 2]))[None, :])
    pieces = [
        _grid(0, lo[0], ys, zs, -1),
        _grid(0, hi[0], ys, zs, +1, keep),
        _grid(1, lo[1], zs, xs, -1),
        _grid(1, hi[1], zs, xs, +1),
        _grid(2, lo[2], xs, ys, -1),
        _grid(2, hi[2], xs, ys, +1),
    ]
    for p in pockets:
        (x0, y0, z0), (_, y1, z1) = p
        py = ys[(ys >= y0) & (ys <= y1)]
        pz = zs[(zs >= z0) & (zs <= z1)]
        px = _breaks([x0, hi[0]], cuts, rng)
        pieces += [
            _grid(0, x0, py, pz, +1),
            _grid(1, y0, pz, px, +1),
            _grid(1, y1, pz, px, -1),
            _grid(2, z0, px, py, +1),
            _grid(2, z1, px, py, -1),
        ]
    return _weld([p[0] for p in pieces], [p[1] for p in pieces])


def _pocket_face(lo, hi, pockets) -> str:
    if len(pockets) == 0:
        return "+x"
    lo, hi = lo.tolist(), hi.tolist()
    face = None
    for plo, phi in pockets.tolist():
        touching = [
            ("+-"[side] + "xyz"[k])
            for k in range(3)
            for side, hit in ((0, abs(phi[k] - hi[k]) < 1e-9), (1, abs(plo[k] - lo[k]) < 1e-9))
            if hit
        ]
        if len(touching) != 1 or (face is not None and touching[0] != face):
            raise ValueError("every pocket must open onto the same single face of its box")
        face = touching[0]
    return face


_CORNERS = np.array([[i >> 2 & 1, i >> 1 & 1, i & 1] for i in range(8)], dtype=np.float64)
_CUBE_FACES = np.array(
    [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
     [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]],
    dtype=np.int64,
)


def _box_mesh(prim: Prim, tess: Tessellation, rng):
    lo, hi, pockets = prim.points["lo"], prim.points["hi"], prim.points["pockets"]
    if len(pockets) == 0 and tess.cuts <= 0:
        return lo + (hi - lo) * _CORNERS, _CUBE_FACES.copy()
    face = _pocket_face(lo, hi, pockets)
    rot = _FACE_ROTATION[face]
    # Canonical coordinates c = Rᵀ b; re-sort the corners since Rᵀ flips signs.
    clo, chi = np.minimum(rot.T @ lo, rot.T @ hi), np.maximum(rot.T @ lo, rot.T @ hi)
    cp = np.array([[np.minimum(rot.T @ a, rot.T @ b), np.maximum(rot.T @ a, rot.T @ b)] for a, b in pockets])
    cp = cp.reshape(-1, 2, 3)
    # Snap the opening onto the face exactly so the rim vertices weld.
    cp[:, 1, 0] = chi[0]
    for a in (1, 2):
        if np.any(cp[:, 0, a] <= clo[a]) or np.any(cp[:, 1, a] >= chi[a]) or np.any(cp[:, 0, 0] <= clo[0]):
            raise ValueError("pockets must lie strictly inside their box")
    v, f = _box_canonical(clo, chi, cp, tess.cuts, rng)
    return v @ rot.T, f


def _round_frame(prim: Prim):
    axis = prim.params["axis"]
    rot = _AXIS_ROTATION[axis]
    h = np.asarray(prim.params["half"])
    k = _AXIS_INDEX[axis]
    a1, a2 = (k + 1) % 3, (k + 2) % 3
    return rot, h[a1], h[a2], h[k]


def _circle(n: int) -> tuple[np.ndarray, np.ndarray]:
    t = 2.0 * np.pi * np.arange(n) / n
    return np.cos(t), np.sin(t)


def _ring_strip(ia, ib):
    """Quads between two closed loops of equal length, (ia[k], ib[k], ib[k+1], ia[k+1])."""
    ja, jb = np.roll(ia, -1), np.roll(ib, -1)
    return np.concatenate([np.stack([ia, ib, jb], 1), np.stack([ia, jb, ja], 1)])


def _tube(ra, rb, zs, n, outward: bool):
    """Side wall of an elliptical tube over heights ``zs``; returns vertices and faces."""
    c, s = _circle(n)
    v = np.concatenate([np.stack([ra * c, rb * s, np.full(n, z)], 1) for z in zs])
    loops = np.arange(len(zs) * n).reshape(len(zs), n)
    f = np.concatenate([_ring_strip(loops[j], loops[j + 1]) for j in range(len(zs) - 1)])
    # _ring_strip(lower, upper) winds with the normal pointing inward for a CCW loop; flip for outward.
    return v, (f[:, ::-1] if outward else f)


def _disk(ra, rb, z, n, up: bool, ra_in=None, rb_in=None):
    """A flat elliptical disk (fan) or annulus at height z with normal ±z."""
    c, s = _circle(n)
    outer = np.stack([ra * c, rb * s, np.full(n, z)], 1)
    if ra_in is None:
        v = np.concatenate([outer, [[0.0, 0.0, z]]])
        k = np.arange(n)
        f = np.stack([np.full(n, n), k, np.roll(k, -1)], 1)
    else:
        inner = np.stack([ra_in * c, rb_in * s, np.full(n, z)], 1)
        v = np.concatenate([outer, inner])
        f = _ring_strip(np.arange(n, 2 * n), np.arange(n))
    return v, (f if up else f[:, ::-1])


def _round_mesh(prim: Prim, tess: Tessellation, rng):
    n = max(8, int(tess.segments))
    rot, ra, rb, hh = _round_frame(prim)
    zs = _breaks([-hh, hh], tess.cuts, rng)
    kind = prim.kind
    if kind == "cylinder":
        pieces = [_tube(ra, rb, zs, n, True), _disk(ra, rb, hh, n, True), _disk(ra, rb, -hh, n, False)]
    elif kind == "ring":
        ia, ib = prim.params["inner"]
        pieces = [
            _tube(ra, rb, zs, n, True),
            _tube(ia, ib, zs, n, False),
            _disk(ra, rb, hh, n, True, ia, ib),
            _disk(ra, rb, -hh, n, False, ia, ib),
        ]
    elif kind == "cup":
        w, fl = prim.params["wall"], prim.params["floor"]
        ia, ib = ra - w, rb - w
        zi = _breaks([-hh + fl, hh], tess.cuts, rng)
        pieces = [
            _tube(ra, rb, zs, n, True),
            _disk(ra, rb, -hh, n, False),
            _disk(ra, rb, hh, n, True, ia, ib),
            _tube(ia, ib, zi, n, False),
            _disk(ia, ib, -hh + fl, n, True),
        ]
    else:
        raise ValueError(f"unknown primitive kind {kind!r}")
    v, f = _weld([p[0] for p in pieces], [p[1] for p in pieces])
    return v @ rot.T + prim.points["center"], f


def build_mesh(prims, tess: Tessellation | None = None) -> tuple[np.ndarray, np.ndarray]:
    """One mesh (V (N, 3) float64 metres, F (M, 3) int64) from primitives; each stays its own component."""
    tess = tess or Tessellation()
    rng = tess.rng()
    vs, fs = [], []
    for p in prims:
        v, f = _box_mesh(p, tess, rng) if p.kind == "box" else _round_mesh(p, tess, rng)
        vs.append(v)
        fs.append(f)
    if not vs:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
    offs = np.cumsum([0] + [len(v) for v in vs[:-1]])
    return np.concatenate(vs), np.concatenate([f + o for f, o in zip(fs, offs)]).astype(np.int64)


# ----------------------------------------------------------------------------- re-tessellation
def _split_edges(v: np.ndarray, f: np.ndarray, rng: np.random.Generator, fraction: float):
    """Split a random set of edges, no two on one face, at random points; keeps the mesh closed."""
    he = f[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    key = np.sort(he, axis=1)
    uniq, inv = np.unique(key, axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    if np.any(np.bincount(inv, minlength=len(uniq)) != 2):
        return v, f  # not a closed 2-manifold: leave it alone rather than tear it
    pairs = np.argsort(inv, kind="stable").reshape(-1, 2)
    prio = rng.random(len(uniq))
    he_prio = prio[inv].reshape(-1, 3)
    top = (he_prio == he_prio.max(axis=1, keepdims=True)).reshape(-1)
    chosen = top[pairs[:, 0]] & top[pairs[:, 1]] & (rng.random(len(uniq)) < fraction)
    edges = np.flatnonzero(chosen)
    if len(edges) == 0:
        return v, f
    a, b = uniq[edges, 0], uniq[edges, 1]
    t = rng.uniform(0.3, 0.7, size=(len(edges), 1))
    v = np.concatenate([v, v[a] + t * (v[b] - v[a])])
    mids = len(v) - len(edges) + np.repeat(np.arange(len(edges)), 2)
    hs = pairs[edges].reshape(-1)
    fi, k = hs // 3, hs % 3
    p, q, r = f[fi, k], f[fi, (k + 1) % 3], f[fi, (k + 2) % 3]
    f = f.copy()
    f[fi] = np.stack([p, mids, r], 1)
    return v, np.concatenate([f, np.stack([mids, q, r], 1)])


def retessellate(v, f, rng: np.random.Generator, *, rounds: int = 2, fraction: float = 0.6):
    """The same closed surface with random edges split and every vertex, face and corner index shuffled.

    Returns (V, F) with more vertices than the input and no index correspondence to it.
    """
    v, f = np.asarray(v, np.float64), np.asarray(f, np.int64)
    for _ in range(max(1, rounds)):
        v, f = _split_edges(v, f, rng, fraction)
    perm = rng.permutation(len(v))
    new_index = np.empty_like(perm)
    new_index[perm] = np.arange(len(v))
    f = new_index[f][rng.permutation(len(f))]
    roll = rng.integers(0, 3, size=len(f))
    f = np.take_along_axis(f, (np.arange(3)[None, :] + roll[:, None]) % 3, axis=1)
    return v[perm], f
