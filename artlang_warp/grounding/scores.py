"""The unary and pairwise scores of the structured grounding energy.

Each function cites the seed equation it implements. Scores are (K,) or (K, K) arrays over the
candidate parts of a ``Scene``; −inf marks an impossible choice.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from ..asset.graph import JointType
from ..config import GroundingConfig
from ..encoders.vlm import GENERIC_LABEL
from ..language.amounts import TEMPERATURE_UNITS
from ..language.graph import Action, Direction, Directive, Frame, MagnitudeType, RelationType, Side
from .poses import takes_distance
from .scene import Scene, moves_with
from .whole import lifted_by_move, switches_object

__all__ = [
    "frame_axes",
    "semantic_scores",
    "semantic_center",
    "spatial_scores",
    "SIZE_WORDS",
    "placed",
    "size_score",
    "relation_features",
    "relation_scores",
    "action_scores",
    "ordinal_beyond",
    "null_score",
    "softmax",
    "entropy",
    "MODIFIER_AXES",
]

NEG = -math.inf

MODIFIER_AXES = {
    "left": ("right", -1.0), "right": ("right", 1.0), "top": ("up", 1.0), "bottom": ("up", -1.0),
    "front": ("front", 1.0), "back": ("front", -1.0),
}
"""Spatial modifier → (frame axis, sign)."""


def frame_axes(scene_frame, frame: Frame) -> dict[str, np.ndarray]:
    """Unit "right", "up", "front" vectors of a directive frame in the base frame.

    camera/user: the viewer's right (up × front); object: the object's own right (front × up).
    """
    right = scene_frame.object_right if frame is Frame.OBJECT else scene_frame.viewer_right
    return {"right": right, "up": scene_frame.up, "front": scene_frame.front}


def softmax(x: np.ndarray, tau: float) -> np.ndarray:
    x = np.asarray(x, dtype=np.float64) / tau
    finite = np.isfinite(x)
    if not finite.any():
        return np.full(x.shape, 1.0 / max(x.size, 1))
    z = np.where(finite, x - x[finite].max(), -np.inf)
    e = np.exp(z)
    return e / e.sum()


def entropy(p: np.ndarray) -> float:
    p = p[p > 0]
    return float(-(p * np.log(p)).sum())


def semantic_scores(queries: np.ndarray, scene: Scene, cfg: GroundingConfig, *, mode: str = "combined",
                    texts: Sequence[str] | None = None) -> np.ndarray:
    """s_sem(i, k) = β⟨t_i, a_k⟩ + (1 − β) τ_f LSE_{x∈k}⟨t_i, f(x)⟩/τ_f (Eq. semantic_score).

    The LSE is the area-weighted dense pooling of the pooling kernel over the part's field samples;
    a part without a distilled field uses its anchor broadcast over its surface (LSE = ⟨t, a⟩).
    ``mode`` "anchor" or "field" keeps one term (the ablation of Table supp_anchor_field).
    A part the binding left unnamed (anchor phrase "part") has no anchor evidence: where a field exists
    its score is the field term alone. ``texts`` are the query phrases: a query that is exactly the anchor phrase of same-anchor siblings
    ("door" among three doors) carries no word the field could tell them apart by, so their field
    scores are averaged whatever their spread (the field decides "the glass door", not "the door").
    """
    anchor = (queries @ scene.anchors.T).astype(np.float64)  # (Q, K); energies are float64 from here on
    dense = anchor
    if scene.field_pool is not None and mode != "anchor":
        from ..kernels import pool_logsumexp

        feats, weights, ids = scene.field_pool
        pooled = np.asarray(pool_logsumexp(queries.astype(np.float32), feats, weights, ids, len(scene.names),
                                           tau=cfg.tau_f, device="cpu"), dtype=np.float64)
        dense = np.where(np.isfinite(pooled), pooled, anchor)
        dense = _tie_siblings(dense, scene.anchor_texts, cfg.field_tie, texts)
    if mode == "anchor":
        return _with_components(queries, anchor.astype(np.float64), scene, cfg)
    if mode == "field":
        return np.asarray(dense, dtype=np.float64)
    mixed = cfg.beta * anchor + (1.0 - cfg.beta) * dense
    if scene.field_pool is not None:  # an unbound part's anchor ψ("part") says nothing: its field speaks alone
        generic = np.array([t == GENERIC_LABEL for t in scene.anchor_texts], dtype=bool)
        mixed[:, generic] = dense[:, generic]
    return _with_components(queries, mixed, scene, cfg)


def _with_components(queries: np.ndarray, sem: np.ndarray, scene: Scene, cfg: GroundingConfig) -> np.ndarray:
    """A part whose own mesh carries a component (a PartNet door with its handle) also answers to
    the component's name: s_sem(i, k) ← max(s_sem(i, k), max_c ⟨t_i, c⟩ − δ_c) over its component
    phrases ("handle", "door handle"), δ_c = ``cfg.component_offset`` so that a handle with a link of
    its own is still "the handle" first. Not in the paper: its parts are whole links."""
    if scene.components is None:
        return sem
    emb, owner = scene.components
    sims = (queries @ emb.T).astype(np.float64) - cfg.component_offset  # (Q, M)
    best = np.full(sem.shape, -np.inf)
    for m, k in enumerate(owner):
        best[:, k] = np.maximum(best[:, k], sims[:, m])
    return np.maximum(sem, best)


def _tie_siblings(dense: np.ndarray, anchor_texts: list[str], tol: float,
                  texts: Sequence[str] | None = None) -> np.ndarray:
    """Average the field scores of parts with the same anchor phrase when they differ by less than
    ``tol``, or for any spread when the query phrase is that anchor phrase."""
    out = dense.copy()
    groups: dict[str, list[int]] = {}
    for i, t in enumerate(anchor_texts):
        groups.setdefault(t, []).append(i)
    named = [" ".join(str(t).lower().split()) for t in texts] if texts is not None else None
    for anchor, idx in groups.items():
        if len(idx) < 2:
            continue
        block = out[:, idx]
        close = (block.max(axis=1) - block.min(axis=1)) < tol
        if named is not None:
            close |= np.array([q == anchor for q in named], dtype=bool)
        out[np.ix_(close, idx)] = block[close].mean(axis=1, keepdims=True)
    return out


def semantic_center(sem: np.ndarray, scene: Scene, cfg: GroundingConfig) -> tuple[np.ndarray, np.ndarray]:
    """Soft candidate weights w = softmax(s_sem / τ_s) and centre c = Σ w_k x_k (Eq. semantic_center)."""
    w = softmax(sem, cfg.tau_s)
    return w, w @ scene.centroids


def _members(sem: np.ndarray, allowed: np.ndarray, tol: float = 0.05) -> np.ndarray:
    """The parts the referring expression plausibly names: near-ties of the best semantic score."""
    s = np.where(allowed, sem, -np.inf)
    if not np.isfinite(s).any():
        return np.zeros_like(allowed)
    return s >= s[np.isfinite(s)].max() - tol


SIDE_TIE = 0.05
"""Members whose positions along a side direction differ by less than this fraction of the set's
spread (or of their mean extent along it, when larger) stand side by side: a handle merged into
one drawer's mesh moves its surface centroid by a centimetre, which must not make it "the top
drawer" of a row of two."""


SPANNING_SET = 0.6
"""A candidate set whose boxes span at least this fraction of the object's extent along an axis is
centred on the object there, not on itself: the centre drawer of a desk with one pedestal is the one
over the knee-hole, while the middle knob of a row on one side of a panel is the row's middle one."""


def _middle_of(idx: np.ndarray, scene: Scene, u: np.ndarray) -> float:
    """Where "middle" is along unit axis u for the candidate parts ``idx`` (see ``SPANNING_SET``)."""
    mp = scene.centroids[idx] @ u
    lo, hi = np.minimum(scene.lo @ u, scene.hi @ u), np.maximum(scene.lo @ u, scene.hi @ u)
    whole = float(hi.max() - lo.min())
    own = 0.5 * (float(mp.max()) + float(mp.min()))
    if whole <= 0.0 or float(hi[idx].max() - lo[idx].min()) < SPANNING_SET * whole:
        return own
    centre = 0.5 * (float(hi.max()) + float(lo.min()))
    return centre if float(mp.min()) <= centre <= float(mp.max()) else own


def _snap(proj: np.ndarray, members: np.ndarray, tol: float) -> np.ndarray:
    """Members' projections with runs closer than ``tol`` (gap to the previous one) replaced by the
    run's mean, so that parts side by side tie exactly."""
    out = proj.copy()
    idx = np.flatnonzero(members)
    if idx.size < 2:
        return out
    order = idx[np.argsort(proj[idx], kind="stable")]
    run = [order[0]]
    for i in order[1:]:
        if proj[i] - proj[run[-1]] > tol:
            out[run] = proj[run].mean()
            run = []
        run.append(i)
    out[run] = proj[run].mean()
    return out


def _ranks(proj: np.ndarray, members: np.ndarray, tol: float) -> np.ndarray:
    """1-based rank of each member along a projection (largest first); equal positions share a rank."""
    ranks = np.zeros(len(proj), dtype=np.int64)
    idx = np.flatnonzero(members)
    if idx.size == 0:
        return ranks
    order = idx[np.argsort(-proj[idx], kind="stable")]
    rank, last = 0, None
    for i in order:
        if last is None or last - proj[i] > tol:
            rank += 1
            last = proj[i]
        ranks[i] = rank
    return ranks


def spatial_scores(d: Directive, sem: np.ndarray, scene: Scene, frame_obj, cfg: GroundingConfig,
                   allowed: np.ndarray) -> np.ndarray:
    """s_sp(i, k) in the directive's frame (Eqs. semantic_center, spatial_score).

    For a side modifier with direction u the score is the offset ⟨x_k − c, u⟩ normalised by the
    spread of the soft candidate set along u (so siblings span about [−1, 1]); superlatives double it.
    "middle" scores nearness to the centre of the set's box along the axes the other modifiers leave
    free. Ordinals rank the candidate set's members along the counted-from direction and score
    −|rank − index|. Size words ("big", "narrow", "tallest") add ``size_score``. A part outside the
    candidate set scores at most what its best member scores.
    """
    k = len(scene.names)
    out = np.zeros(k)
    if k == 0:
        return out
    axes = frame_axes(frame_obj, d.frame)
    w, c = semantic_center(np.where(allowed, sem, -np.inf), scene, cfg)
    x = scene.centroids
    members = _members(sem, allowed)
    floor = 0.02 * scene.size
    for mod in d.modifiers:
        if mod in MODIFIER_AXES:
            name, sign = MODIFIER_AXES[mod]
            u = axes[name] * sign
            proj = (x - c) @ u
            spread = max(float(np.max(np.abs(proj[members]))) if members.any() else 0.0, floor)
            # Side by side within SIDE_TIE of the spread, or of the members' own extent along u: two
            # drawers in one row whose centroids differ by 6 mm (one has a handle) are both "bottom".
            extent = float(((scene.hi - scene.lo)[members] @ np.abs(u)).mean()) if members.any() else 0.0
            proj = _snap(proj, members, SIDE_TIE * max(spread, extent))
            out += np.clip(proj / spread, -2.0, 2.0) * (2.0 if d.superlative else 1.0)
        elif mod in ("middle", "inner", "outer"):
            # Nearness to the centre of the candidate set's box, over the axes the other modifiers
            # leave free ("the middle left drawer": left picks the column, middle the row).
            used = {MODIFIER_AXES[m][0] for m in d.modifiers if m in MODIFIER_AXES}
            free = [n for n in ("right", "up") if n not in used] or ["front"]
            idx = np.flatnonzero(members) if members.any() else np.arange(k)
            pts = x[idx]
            # One scale for all free axes (the set's largest half-extent), so "the centre drawer" of a
            # desk is the horizontally central one even though it sits higher than the pedestals' middle.
            half = max([0.5 * float(np.ptp(pts @ axes[n])) for n in free] + [floor])
            dist2 = np.zeros(k)
            for name in free:
                dist2 += ((x @ axes[name] - _middle_of(idx, scene, axes[name])) / half) ** 2
            dist = np.clip(np.sqrt(dist2), 0.0, 2.0)
            out += dist if mod == "outer" else -dist
    if d.ordinal is not None:
        ranks = _ordinal_ranks(d, scene, axes, members, floor)
        n = max(int(ranks.max()), 1)
        score = np.where(members, -np.abs(ranks - d.ordinal.index) / n * 2.0, -2.0)
        score = np.where(members & (ranks == d.ordinal.index), 1.0, score)
        out += score
    for word in d.attributes:
        if word in SIZE_WORDS:
            out += size_score(word, members, scene, axes)
    if members.any() and not members.all():
        # Space ranks the candidate set; a part outside it (a door beside a grid of buttons) may not
        # outscore the best member on space alone.
        out = np.where(members, out, np.minimum(out, out[members].max()))
    return out


_ACROSS = {"left": "top", "right": "bottom", "top": "left", "bottom": "right"}
"""The end an unsaid ordinal counts from when its parts line up the other way (see ``counting_side``)."""
LINE_RATIO = 0.25
"""Members spread along the default counting axis by less than this fraction of their spread across it
form a line the other way ("the second button" of a column of buttons counts from the top)."""


def counting_side(d: Directive, scene: Scene, axes: dict, members: np.ndarray) -> str:
    """The end the directive's ordinal counts from: the one it names, else the default of its head
    (``Ordinal``: top for stacked parts, left otherwise) unless the members line up across that
    (buttons in a column, drawers side by side), then the reading-order end of their line."""
    side = d.ordinal.from_
    side = side.value if isinstance(side, Side) else str(side)
    if d.ordinal.explicit or side not in _ACROSS or members.sum() < 2:
        return side
    along = MODIFIER_AXES[side][0]
    across = MODIFIER_AXES[_ACROSS[side]][0]
    spread = {a: float(np.ptp(scene.centroids[members] @ axes[a])) for a in (along, across)}
    return _ACROSS[side] if spread[along] < LINE_RATIO * spread[across] else side


def _ordinal_ranks(d: Directive, scene: Scene, axes: dict, members: np.ndarray, floor: float) -> np.ndarray:
    """1-based rank of each member along the direction its ordinal counts from (0 elsewhere)."""
    name, sign = MODIFIER_AXES[counting_side(d, scene, axes, members)]
    proj = scene.centroids @ (axes[name] * sign)
    return _ranks(proj, members, tol=0.05 * max(float(np.ptp(proj[members])) if members.any() else 0.0, floor))


def ordinal_beyond(d: Directive, sem: np.ndarray, scene: Scene, frame_obj, allowed: np.ndarray) -> list[int] | None:
    """The members of the directive's kind (the parts its words name whose name ends in its head noun)
    when its ordinal counts past the last of them ("the third drawer" of two: there is none), else
    None."""
    if d.ordinal is None or d.ordinal.index <= 1:
        return None
    kind = d.head.split()[-1:]
    members = _members(sem, allowed) & np.array([t.split()[-1:] == kind for t in scene.anchor_texts], bool)
    if not members.any():
        return None  # no part of that kind: "the third drawer" of a laptop matches nothing
    return [int(m) for m in np.flatnonzero(members)] if d.ordinal.index > ordinal_span(d, members, scene, frame_obj) \
        else None


def ordinal_span(d: Directive, members: np.ndarray, scene: Scene, frame_obj) -> int:
    """How many places the directive's ordinal can count among the (K,) bool members: 2 across a grid
    of four doors counted from the left."""
    return int(_ordinal_ranks(d, scene, frame_axes(frame_obj, d.frame), members, 0.02 * scene.size).max())


SIZE_WORDS: dict[str, tuple[str, float, bool]] = {
    **{w: ("face", 1.0, w.endswith(("er", "est"))) for w in
       "big bigger biggest large larger largest huge giant enormous".split()},
    **{w: ("face", -1.0, w.endswith(("er", "est"))) for w in
       "small smaller smallest little tiny mini miniature".split()},
    **{w: ("right", 1.0, w.endswith(("er", "est"))) for w in "wide wider widest long longer longest".split()},
    **{w: ("right", -1.0, w.endswith(("er", "est"))) for w in "narrow narrower narrowest".split()},
    **{w: ("up", 1.0, w.endswith(("er", "est"))) for w in "tall taller tallest".split()},
    **{w: ("up", -1.0, w.endswith(("er", "est"))) for w in "short shorter shortest".split()},
}
"""Size words → (what is measured: the face the viewer sees, or the extent along the viewer's right
or up; sign; comparative or superlative). "the big drawer", "the narrow door", "the tallest door"."""

SIZE_TIE = math.log(1.1)
"""Members whose sizes differ by less than 10 % are the same size: the word does not tell them apart."""


PLACED_BAND = 0.3
"""The parts a plural's side words pick ("the top drawers", "the middle ones") are those placed within
this fraction of half the spatial scores' range of the best: the top row of a column of up to six
rows (siblings span [−1, 1], so rows lie 2 / (rows − 1) apart), and as much of the narrower range that
"middle" scores span over a grid. Parts side by side tie exactly (``SIDE_TIE``)."""


def placed_band(sp: np.ndarray) -> float:
    """The spatial-score band around the best of ``sp`` (the members' scores), see ``PLACED_BAND``."""
    return PLACED_BAND * min(1.0, 0.5 * float(np.ptp(sp))) if sp.size else 0.0


def placed(d: Directive) -> bool:
    """Whether the phrase places its part among its kind: a side word, an ordinal or a size word."""
    return bool(d.modifiers) or d.ordinal is not None or any(a in SIZE_WORDS for a in d.attributes)


def size_score(word: str, members: np.ndarray, scene: Scene, axes: dict) -> np.ndarray:
    """A size word's share of s_sp: the log size of each part (its box's face towards the viewer, or
    its extent along the viewer's right or up) against the candidate set's mean, normalised by the
    set's spread (siblings span about [−1, 1], as for side words; doubled for "-er"/"-est"). Sizes
    within ``SIZE_TIE`` tie."""
    what, sign, sup = SIZE_WORDS[word]
    ext = scene.hi - scene.lo
    width, height = ext @ np.abs(axes["right"]), ext @ np.abs(axes["up"])
    size = {"face": width * height, "right": width, "up": height}[what]
    m = np.log(np.maximum(size, 1e-9))
    if not members.any():
        return np.zeros(len(m))
    m = _snap(m, members, SIZE_TIE) - float(np.mean(m[members]))
    spread = max(float(np.max(np.abs(m[members]))), SIZE_TIE)
    return sign * np.clip(m / spread, -2.0, 2.0) * (2.0 if sup else 1.0)


_REL_AXIS = {
    RelationType.ABOVE: ("up", 1.0), RelationType.BELOW: ("up", -1.0),
    RelationType.LEFT_OF: ("right", -1.0), RelationType.RIGHT_OF: ("right", 1.0),
    RelationType.IN_FRONT_OF: ("front", 1.0), RelationType.BEHIND: ("front", -1.0),
}


BESIDE_WEIGHT = 0.5
"""How much less a part stacked on the landmark is next to it than one beside it, in φ₂ units: "the door
next to the bottom left one" of a 2 × 2 grid is the bottom right door, whose height it shares. Only
where something stands beside the landmark (``_stacked``): in a column of drawers nothing is, and the
drawer above or below is next to it as before."""

NEAR_GAP = 0.05
"""Box gap, as a fraction of the asset's size, within which a moving part is the landmark's neighbour."""


def _stacked(scene: Scene, lo: np.ndarray, hi: np.ndarray, up: np.ndarray, gap: np.ndarray) -> np.ndarray:
    """(K, K): how much more source k is stacked on landmark l (1 − shared height) than the landmark's
    most side-by-side moving neighbour (not moving with it, box gap within ``NEAR_GAP``), clipped at
    0: zero for every part where no neighbour stands beside the landmark."""
    pen = 1.0 - _height_overlap(lo, hi, up)
    near = scene.movable[:, None] & ~(scene.lineal | moves_with(scene)) & (gap <= NEAR_GAP * scene.size)
    beside = np.where(near, pen, np.inf).min(axis=0)  # per landmark: its most side-by-side neighbour
    return np.where(np.isfinite(beside)[None, :], np.clip(pen - beside[None, :], 0.0, None), 0.0)


def _height_overlap(lo: np.ndarray, hi: np.ndarray, up: np.ndarray) -> np.ndarray:
    """(K, K): the overlap of two parts' extents along ``up``, over the shorter extent (1: side by side,
    0: one above the other); along the right axis, their shared width."""
    a = lo @ np.where(up > 0, up, 0) + hi @ np.where(up < 0, up, 0)
    b = hi @ np.where(up > 0, up, 0) + lo @ np.where(up < 0, up, 0)
    shared = np.minimum(b[:, None], b[None, :]) - np.maximum(a[:, None], a[None, :])
    shorter = np.maximum(np.minimum((b - a)[:, None], (b - a)[None, :]), 1e-9)
    return np.clip(shared / shorter, 0.0, 1.0)


def relation_features(scene: Scene, rel: RelationType, frame_obj, frame: Frame) -> np.ndarray:
    """The oriented 6-D feature φ(k, l) for source part k and landmark l (Eq. relation_score).

    For directional relations with direction u (above: up, left_of: −right, ...):
      φ₁ normalised centroid offset along u: ⟨x_k − x_l, u⟩ / |x_k − x_l| (1 = straight along u),
      φ₂ box order along u: with s = 2 (min_k⟨·,u⟩ − max_l⟨·,u⟩) / (extent_k + extent_l), φ₂ = 1 − ½·min(s, 1)
         when the source lies beyond the landmark (s ≥ −0.1: adjacent scores highest), else max(s, −1),
    for far_from ("the door farthest from the drawers") the proximity φ₁, φ₂ and φ₄ negated and the
    rest 0 (farther scores higher), and
    for proximity relations (next_to, diagonal_to, between, attached_to):
      φ₁ = 1 − |x_k − x_l| / s, φ₂ = 1 − 4·gap(k, l) / s, with s the asset's size (next_to subtracts
      ``BESIDE_WEIGHT`` · how much more k is stacked on l than l's most side-by-side neighbour, beside
      before stacked, ``_stacked``;
      diagonal_to subtracts the shared height and the shared width, each over the smaller part's: in
      another row and another column, the nearest first; attached_to adds 1 to φ₂ for parts adjacent
      in the articulation graph, and scores two parts on one kinematic chain
      by the ideal φ₁ = 1, φ₂ = 1 (+1), φ₄ = 1 and φ₃ averaged over the pairs of one kind),
    and for all: φ₃ log size ratio log(diag_k / diag_l), φ₄ box IoU, φ₅ −min(graph distance, 4) / 4,
    φ₆ −|perpendicular centroid offset| / s. Oriented so that "satisfied" is positive. ``matches`` ("as
    far as the left door") places nothing: φ = 0.
    """
    x, lo, hi = scene.centroids, scene.lo, scene.hi
    k = len(x)
    phi = np.zeros((k, k, 6))
    if k == 0 or rel is RelationType.MATCHES:  # "as far as the left door" says where to, not which part
        return phi
    delta = x[:, None, :] - x[None, :, :]
    dist = np.linalg.norm(delta, axis=-1)
    s = scene.size
    diag = np.maximum(np.linalg.norm(hi - lo, axis=1), 1e-6)
    gap_vec = np.maximum(0.0, np.maximum(lo[:, None, :] - hi[None, :, :], lo[None, :, :] - hi[:, None, :]))
    gap = np.linalg.norm(gap_vec, axis=-1)
    inter = np.prod(np.clip(np.minimum(hi[:, None], hi[None]) - np.maximum(lo[:, None], lo[None]), 0, None), axis=-1)
    vol = np.prod(np.maximum(hi - lo, 1e-9), axis=1)
    iou = inter / np.maximum(vol[:, None] + vol[None] - inter, 1e-12)
    if rel in _REL_AXIS:
        name, sign = _REL_AXIS[rel]
        u = frame_axes(frame_obj, frame)[name] * sign
        along = delta @ u
        phi[..., 0] = along / np.maximum(dist, 1e-9)
        corners_lo = lo @ np.where(u > 0, u, 0) + hi @ np.where(u < 0, u, 0)  # box min along u
        corners_hi = hi @ np.where(u > 0, u, 0) + lo @ np.where(u < 0, u, 0)  # box max along u
        ext = corners_hi - corners_lo
        sep = (corners_lo[:, None] - corners_hi[None, :]) / np.maximum(ext[:, None] + ext[None, :], 1e-9) * 2.0
        # Satisfied (beyond the landmark, touching within 10 %) scores 1 for an adjacent part and falls
        # to 0.5 with the gap: "the drawer above the bottom drawer" is the next one up, not the top one.
        phi[..., 1] = np.where(sep >= -0.1, 1.0 - 0.5 * np.clip(sep, 0.0, 1.0), np.clip(sep, -1.0, 0.0))
        perp = delta - along[..., None] * u
        phi[..., 5] = -np.linalg.norm(perp, axis=-1) / s
    else:
        phi[..., 0] = 1.0 - dist / s
        phi[..., 1] = 1.0 - 4.0 * gap / s
        if rel is RelationType.NEXT_TO:
            phi[..., 1] -= BESIDE_WEIGHT * _stacked(scene, lo, hi, frame_axes(frame_obj, frame)["up"], gap)
        if rel is RelationType.DIAGONAL_TO:  # in neither the landmark's row nor its column
            axes = frame_axes(frame_obj, frame)
            phi[..., 1] -= _height_overlap(lo, hi, axes["up"]) + _height_overlap(lo, hi, axes["right"])
        if rel is RelationType.ATTACHED_TO:
            phi[..., 1] += (scene.graph_distance == 1).astype(np.float64)
        phi[..., 5] = 0.0
    phi[..., 2] = np.log(diag[:, None] / diag[None, :])
    phi[..., 3] = iou
    phi[..., 4] = -np.minimum(scene.graph_distance, 4.0) / 4.0
    if rel is RelationType.FAR_FROM:
        phi[..., (0, 1, 3)] *= -1.0
        phi[..., (2, 4, 5)] = 0.0
    if rel is RelationType.ATTACHED_TO:
        # Parts on one kinematic chain are attached as a fact of the tree: they take the ideal
        # geometry (no distance, no gap, one box) and differ only by tree distance and by kind, so the
        # size or placement of one drawer's handle cannot pick it out of three ("the drawer handle"
        # then asks).
        chain = scene.lineal & ~np.eye(k, dtype=bool)
        adjacent = (scene.graph_distance == 1).astype(np.float64)
        phi[..., 0] = np.where(chain, 1.0, phi[..., 0])
        phi[..., 1] = np.where(chain, 1.0 + adjacent, phi[..., 1])
        phi[..., 3] = np.where(chain, 1.0, phi[..., 3])
        # the size ratio, averaged over the chain pairs of one kind ("drawer handle" on "drawer")
        kinds: dict[tuple[str, str], list[tuple[int, int]]] = {}
        for a, b in zip(*np.nonzero(chain)):
            kinds.setdefault((scene.anchor_texts[a], scene.anchor_texts[b]), []).append((int(a), int(b)))
        for pairs in kinds.values():
            rows, cols = np.array(pairs).T
            phi[rows, cols, 2] = phi[rows, cols, 2].mean()
    return phi


def relation_scores(scene: Scene, rel: RelationType, frame_obj, frame: Frame, cfg: GroundingConfig, *,
                    allow_self: bool = False) -> np.ndarray:
    """P(k, l) = g_r · φ(k, l) (Eq. relation_score); −inf on the diagonal (a part is not its own
    landmark) unless ``allow_self``: a component ("the handle of the left door") may be modelled inside
    its host's mesh, and then the host is its own component, scored by φ(k, k) like any attachment."""
    p = relation_features(scene, rel, frame_obj, frame) @ np.asarray(cfg.g_r, dtype=np.float64)
    if not allow_self:
        np.fill_diagonal(p, NEG)
    return p


def _direction_vector(direction: Direction, axes: dict[str, np.ndarray]) -> np.ndarray | None:
    return {
        Direction.LEFT: -axes["right"], Direction.RIGHT: axes["right"], Direction.UP: axes["up"],
        Direction.DOWN: -axes["up"], Direction.OUT: axes["front"], Direction.IN: -axes["front"],
    }.get(direction)


def end_cosines(d0: np.ndarray, d1: np.ndarray, u: np.ndarray) -> list[float]:
    """Cosine of each end's displacement with direction u; −1 for an end the part already stands at
    (a displacement under ``AT_END`` of the joint's whole travel: rounding, not motion)."""
    travel = float(np.linalg.norm(d1 - d0))
    out = []
    for disp in (d0, d1):
        n = float(np.linalg.norm(disp))
        out.append(float(disp @ u) / n if n > max(AT_END * travel, 1e-12) else -1.0)
    return out


AT_END = 1e-4
"""A part whose displacement to an end is under this fraction of its joint's travel stands at that end."""


def _local_centroid(scene: Scene, graph, name: str) -> np.ndarray:
    """A part's vertex centroid in its own link frame (cached on the scene: fixed per part)."""
    centroids = scene.extras.setdefault("local_centroids", {})
    if name not in centroids:
        centroids[name] = graph.parts[name].vertices.mean(0)
    return centroids[name]


def opening_goes(asset, scene: Scene, part_index: int, q_closed: float, q_open: float, u: np.ndarray,
                 samples: int = 9) -> int | None:
    """+1 when opening moves the part steadily along u all the way (its centroid's height, for u up,
    rises at every step from closed to open), −1 when steadily against u, None when its path turns
    back (a lid swung past upright rises, then falls) or does not move along u. A dishwasher's door,
    hinged at its bottom, opens steadily down; a laptop lid does not, so "lift" and "lower" keep
    their plain open and close there."""
    g = asset.graph
    name = scene.names[part_index]
    j = g.joint(scene.joints[part_index])
    c = _local_centroid(scene, g, name)
    heights = []
    for q in np.linspace(q_closed, q_open, samples):
        tf = g.fk({j.name: float(q)})[name]
        heights.append(float((tf[:3, :3] @ c + tf[:3, 3]) @ u))
    steps = np.diff(heights)
    rise = float(np.abs(steps).sum())
    if rise <= 1e-9:
        return None
    if (steps >= -1e-9 * rise).all():
        return 1
    if (steps <= 1e-9 * rise).all():
        return -1
    return None


def endpoint_displacements(asset, scene: Scene, part_index: int, state: dict[str, float],
                           tf: dict[str, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Centroid displacement of a part when its joint goes from the current state to q(0) and to q(1).

    ``tf`` is ``asset.graph.fk(state)`` when the caller has it. Moving joint j from q to q' moves its
    subtree by the world motion T_p J_j(q') J_j(q)⁻¹ T_p⁻¹ (T_p: j's parent link, Eq. forward_kinematics),
    so one forward kinematics serves every part and both ends.
    """
    g = asset.graph
    name = scene.names[part_index]
    j = g.joint(scene.joints[part_index])
    tf = g.fk(state) if tf is None else tf
    local_c = _local_centroid(scene, g, name)
    here = tf[name]
    p_here = here[:3, :3] @ local_c + here[:3, 3]
    parent = tf[j.parent]
    ends = scene.extras.setdefault("joint_ends", {})  # J_j(q(0)), J_j(q(1)), J_j(q)⁻¹ per joint
    key = (j.name, j.q0, j.q1, j.twist.tobytes(), j.J0.tobytes())
    if key not in ends:
        ends[key] = (j.transform(j.q0), j.transform(j.q1), {})
    q = float(state.get(j.name, j.rest))
    inverses = ends[key][2]
    if q not in inverses:
        if len(inverses) >= 64:  # a batch over many states: keep the memory bounded
            inverses.clear()
        inverses[q] = np.linalg.inv(j.transform(q))
    undo = inverses[q] @ np.linalg.inv(parent)
    out = []
    for jq in ends[key][:2]:
        t = parent @ jq @ undo @ here
        out.append(t[:3, :3] @ local_c + t[:3, 3] - p_here)
    return out[0], out[1]


TIME_REASON = "its positions are not marked in time; say how far to turn it (e.g. 'by 90 degrees')"
"""Why a time said as a setting ("set the timer to 2 minutes") moves no joint."""

TEMPERATURE_REASON = "no angle of it is marked as a temperature; say how far to turn it (e.g. 'by 90 degrees')"
"""Why a temperature ("set the oven to 180 °C", "preheat it to 350") moves no joint."""


def setting_reason(name: str) -> str:
    """Why a setting said by its name ("turn the dial to cotton") moves no joint."""
    return f"its positions carry no names, so where '{name}' is is not known; say how far to turn it " \
           "(e.g. 'by 90 degrees')"


OFF_AT_REST = -1.0
"""Action score of a part that turns without end for "turn it off" (its rest angle): below a part
with a closed end, so "turn off the oven" keeps to the controls that have one."""


def turns_back_to_rest(d: Directive) -> bool:
    """Whether a close order reads, for a part that turns without end, as "back to its rest angle":
    "turn the knob off", "turn the knobs back (to zero)". Such a part has no closed stop; its rest
    angle (the URDF's 0) is where a modelled knob points when off."""
    m = d.magnitude
    return d.action is Action.CLOSE and d.complement in ("off", "back") and (
        m.type is MagnitudeType.ENDPOINT or m.type is MagnitudeType.ABSOLUTE_FRACTION and m.value == 0.0)


def action_scores(d: Directive, asset, scene: Scene, state: dict[str, float]) -> tuple[np.ndarray, list[str | None], np.ndarray]:
    """s_act(i, k) (Eq. action_score), a reason per −inf entry, and the motion sense σ per part.

    Fixed parts, verb/joint mismatches (open a knob, turn a drawer) and unit/joint mismatches (degrees on
    a prismatic joint, centimetres on a knob) are −inf. Beyond the paper's rule, a hinged part large
    enough to swing takes a distance to open, close or move as the travel of its edge
    (``poses.distance_as_angle``) at ``ARC_PENALTY``, so a sliding part still fits it better. A
    direction-of-motion request scores the alignment (cosine) of the better endpoint's displacement
    with the requested direction; σ = +1 when that endpoint is q(1).
    """
    k = len(scene.names)
    score = np.zeros(k)
    reasons: list[str | None] = [None] * k
    sense = np.ones(k)
    g = asset.graph
    m = d.magnitude
    axes = frame_axes(g.frame, d.frame)
    tf = g.fk(state) if d.direction is not None else None
    for i in range(k):
        jn = scene.joints[i]
        if jn is None:
            score[i], reasons[i] = NEG, "it is fixed, and no part of it is marked as a temperature" \
                if m.unit in TEMPERATURE_UNITS else f"it is fixed, and no part of it has a setting named " \
                f"'{m.setting}'" if m.setting is not None else "it is fixed and cannot move"
            continue
        if m.setting is not None:  # "turn the dial to cotton": no position of a joint carries a name
            score[i], reasons[i] = NEG, setting_reason(m.setting)
            continue
        j = g.joint(jn)
        a = d.action
        if m.type in (MagnitudeType.ABSOLUTE_METRIC, MagnitudeType.RELATIVE_METRIC) and m.unit is not None \
                and m.unit != j.unit:
            if m.unit == "m" and a in _SWUNG and takes_distance(g, j):
                score[i] = ARC_PENALTY  # "open the door 3 inches": its edge travels that far
            else:
                score[i] = NEG
                reasons[i] = TIME_REASON if m.unit == "s" else TEMPERATURE_REASON if m.unit in TEMPERATURE_UNITS \
                    else "it slides, so an angle does not apply" if j.unit == "m" \
                    else "it rotates, so a distance does not apply"
                continue
        if j.type is JointType.CONTINUOUS and m.type is MagnitudeType.ABSOLUTE_FRACTION and m.pose is None \
                and m.value is not None and m.value != 0.0:  # "set the power to high" of an endless knob
            score[i], reasons[i] = NEG, f"it turns without end and has no range to take {m.value:.0%} of; say by how " \
                                        "much (e.g. 'by 90 degrees') or to which angle"
            continue
        if j.type is JointType.CONTINUOUS and m.type is MagnitudeType.ENDPOINT and a in (Action.TURN, Action.MOVE):
            score[i], reasons[i] = NEG, "it turns without end; say by how much (e.g. 'by 90 degrees')"
            continue  # "set the power to high", "turn the knob": no end to turn it to
        if a in (Action.OPEN, Action.CLOSE):
            if j.type is JointType.CONTINUOUS and turns_back_to_rest(d):
                score[i] = OFF_AT_REST  # "turn the knob off": its rest angle
            elif j.type is JointType.CONTINUOUS and a is Action.OPEN and switches_object(d):  # "turn the knob on"
                score[i], reasons[i] = NEG, "it turns without end, so no angle of it is known to be on; say by " \
                                            "how much to turn it (e.g. 'by 90 degrees')"
            elif j.type is JointType.CONTINUOUS:
                score[i], reasons[i] = NEG, "it turns without end and has no open or closed position"
        elif a is Action.TURN:
            if j.type is JointType.PRISMATIC:
                score[i], reasons[i] = NEG, "it slides and cannot be turned"
        elif a is Action.PRESS:
            if j.type is JointType.CONTINUOUS:
                score[i], reasons[i] = NEG, "it turns and cannot be pressed"
            elif j.type is JointType.REVOLUTE:
                score[i] = -0.5
        if d.direction is not None and np.isfinite(score[i]):
            u = _direction_vector(d.direction, axes)
            if u is not None:
                spin = spin_cosines(asset, scene, i, state, tf, d.direction, axes)
                if spin is not None:  # a knob turned right: clockwise as seen, whatever its centroid does
                    cos = spin
                else:
                    d0, d1 = endpoint_displacements(asset, scene, i, state, tf)
                    cos = end_cosines(d0, d1, u)
                best = int(np.argmax(cos))
                sense[i] = 1.0 if best == 1 else -1.0
                if max(cos) <= 1e-6 and (a in (None, Action.MOVE) or spin is not None):  # not that way
                    held, score[i] = score[i], NEG
                    if spin is not None:
                        way = "clockwise" if d.direction is Direction.RIGHT else "counterclockwise"
                        reasons[i] = f"it is already turned as far {way} as it goes"
                        continue
                    travel = d1 - d0  # its whole motion, from q(0) to q(1)
                    n = float(np.linalg.norm(travel))
                    at_end = n > 1e-9 and abs(float(travel @ u)) / n > 0.5  # it moves that way, but is at the end
                    if not at_end and lifted_by_move(d, scene.anchor_texts[i]):
                        score[i] = held  # "put the lid up" where its edge goes down both ways: it opens
                        continue
                    way = _way_word(d.direction, j.type, g.joint_world(j, state, tf)[0], axes["up"])
                    reasons[i] = f"it is already as far {way} as it goes" if at_end else f"it cannot move {way}"
                else:
                    score[i] += max(cos)
    return score, reasons, sense


_SWUNG = frozenset({Action.OPEN, Action.CLOSE, Action.MOVE})
"""Actions whose distance a hinged part takes as the travel of its edge (``poses.takes_distance``)."""

ARC_PENALTY = -0.5
"""s_act of a hinged part given a distance: it can take one, but a part that slides fits it better
("open it 10 cm" on a cabinet with a door and a drawer pulls the drawer)."""

SPIN_OFFSET = 0.25
"""A part spins in place (a knob, a dial) when its centroid lies within this fraction of its largest
extent from its joint's axis."""
FACING = 0.7
"""A spinning part is seen along its axis when the axis is within about 45° of the view direction
(the object's front for the viewer, up for a knob on a cooktop)."""


def spin_cosines(asset, scene: Scene, part_index: int, state: dict[str, float], tf, direction: Direction,
                 axes: dict[str, np.ndarray]) -> list[float] | None:
    """Cosines for "turn the knob right / left" on a part that spins in place, in place of its
    centroid's displacement (a knob's centroid barely moves, so that cosine is noise): right is
    clockwise as seen along the axis from the viewer's side (the front, or above for an upward axis).
    Turning the joint by +q is counterclockwise about its axis a, so it looks clockwise from a view
    vector v with a · v < 0. Returns [towards q(0), towards q(1)] as ±1 (−1 for an end the part
    stands at), or None where the part does not spin in place facing the viewer or the request is not
    left/right."""
    if direction not in (Direction.LEFT, Direction.RIGHT):
        return None
    g = asset.graph
    j = g.joint(scene.joints[part_index])
    if not j.type.is_rotational:
        return None
    tf = g.fk(state) if tf is None else tf
    axis, pivot = g.joint_world(j, state, tf)
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    view = next((v for v in (axes["front"], axes["up"]) if abs(float(a @ v)) >= FACING), None)
    if view is None or pivot is None:
        return None
    here = tf[scene.names[part_index]]
    c = here[:3, :3] @ _local_centroid(scene, g, scene.names[part_index]) + here[:3, 3]
    off = c - pivot
    off = off - (off @ a) * a
    if np.linalg.norm(off) > SPIN_OFFSET * float(np.max(scene.hi[part_index] - scene.lo[part_index])):
        return None
    up_is_cw = float(a @ view) < 0  # increasing q looks clockwise
    want_up = up_is_cw == (direction is Direction.RIGHT)
    q = float(state.get(j.name, j.rest))
    span = abs(j.q1 - j.q0)
    toward1_up = j.q1 > j.q0
    out = []
    for end, ups in ((j.q0, not toward1_up), (j.q1, toward1_up)):
        at = j.type is not JointType.CONTINUOUS and abs(q - end) <= max(AT_END * span, 1e-12)
        out.append(-1.0 if at or ups != want_up else 1.0)
    return out


def _way_word(direction: Direction, kind: JointType, axis: np.ndarray, up: np.ndarray) -> str:
    """How a direction reads in a reason: "in"/"out" of a part tipped on a level hinge (a lid, a screen;
    ``axis`` in the base frame) is "back"/"forward" ("it is already as far back as it goes")."""
    level = kind is not JointType.PRISMATIC and abs(float(np.asarray(axis, float) @ up)) < 0.5
    if level and direction in (Direction.IN, Direction.OUT):
        return "back" if direction is Direction.IN else "forward"
    return direction.value


def null_score(sem: np.ndarray, confidence: float, cfg: GroundingConfig) -> float:
    """ν_i = b_null + w_ent · H(softmax(s_sem_i / τ_s)) + w_conf · (1 − c_i) (Eq. null_score)."""
    finite = sem[np.isfinite(sem)]
    h = entropy(softmax(finite, cfg.tau_s)) if finite.size else 0.0
    return cfg.b_null + cfg.w_ent * h + cfg.w_conf * (1.0 - float(confidence))
