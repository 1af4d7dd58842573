"""Mesh-input joint recovery: an articulation graph from two observed states of a part-segmented object.

The seed: "with mesh input, where both states are provided as meshes, each joint is recovered by a
correspondence-free registration of the two states" (Sec. "Semantic-Kinematic Asset Representation").
Each part's rigid motion relative to the base comes from ``artlang_warp.asset.registration``
(multi-start trimmed point-to-plane ICP, symmetry-aware starts); this module chooses between the
readings a symmetric part allows, fits the simplest joint model that explains the motion, decomposes
it into the twist of Eq. joint_transform, scores a confidence and builds the ``ArticulationGraph``.

Every threshold below is a field of ``artlang_warp.config.RecoveryConfig``. "Floor" is the fit that
two independent samplings of the same surface reach (``registration.sampling_floor``): it grows with
noise and sparse sampling, so one set of thresholds serves clean meshes and 5 mm noisy scans.

1. Base: the largest part that the identity explains (fit ≤ ``fit_ratio_good`` × floor), unless
   named. If it moved anyway (the whole object was carried), its own motion is registered and every
   other motion is taken relative to it.
2. Readings: registered motions whose fit is within ``(1 + tie_rel) × best + tie_abs × floor`` are
   geometrically tied. Parts go largest first; a part that moves like a touching, larger moving part
   (``share_*``) is attached to it by a fixed joint (a handle on a door). Among tied readings the most
   plausible wins (the motion plausibility prior, lower is better): angle/π + ``pivot_weight`` ×
   axis offset from the part + ``centre_weight`` × (a large turn about the part's own middle) +
   ``translation_weight`` × slide length + ``alignment_weight`` × misalignment of the axis with the
   frame's and the base's axes, + 1 for a screw that is neither a turn nor a slide.
3. Joint type: fixed (identity), prismatic (translation-only ICP) and revolute (zero-pitch ICP) are
   tried in that order; the first whose fit is within ``(1 + model_rel) × rigid fit + model_abs ×
   floor`` is the joint type. An axis within ``snap_deg`` of a frame or base axis is re-read about
   that axis when the snapped motion fits as well (``snap_axis``: a symmetric part's free reading
   carries an invisible spin that tilts its axis). Revolute: unit axis from log R, pivot from
   (I − R) p = t⊥ by least squares (well posed although I − R is singular along the axis).
   Magnitude: the angle or length.
   A round part also gets the readings about each frame or base axis that take its round axis and
   centroid where the observation puts them (``_aligned_readings``): its free reading may carry an
   invisible spin that tilts the axis far from the hinge.
   The revolute model finally reported is polished (``polish_turn``): a compass search over its
   hinge line and angle, by the fit that keeps the slab edges trimmed ICP drops (a door slid in its
   own plane), kept when it lowers the fit by more than ``polish_gain`` × floor.
   A turn within ``half_turn_deg`` of 180° reads the same both ways round: its sense is the one
   whose half-way pose sweeps less of the part into the base's box (``_half_turn_sense``).
4. Ambiguity: the chosen motion composed with each self-symmetry of the part
   (``registration.self_symmetries``) and the other tied registrations are alternative readings. One
   that is a joint and turns the part by less than ``flip_angle_deg`` relative to the chosen one, or
   scores within ``ambiguity_margin`` (``type_margin`` for slide versus turn), makes the joint
   ambiguous, unless touching smaller parts (a door's handle) fit one reading and not the other. A
   round part that is fixed or turns about its own axis is always ambiguous (a knob's turn is invisible).
5. Confidence is the minimum of: fit ÷ floor (``fit_ratio_good`` → 1, ``fit_ratio_bad`` → 0), inlier
   fraction (``inlier_good``/``inlier_bad``), observed motion ÷ floor (``motion_snr_good``), for a fixed
   part its extent ÷ floor (``resolution_good``/``resolution_bad``), the fixed model's margin, 0.3
   when no 1-DoF joint explains the motion, 0.25 when ambiguous, and the parent's confidence for an
   attached part. Joints below ``low_confidence`` are flagged and list their reasons.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np
from scipy.spatial import cKDTree

from ..config import DEFAULT_RECOVERY, LIMITS, RecoveryConfig
from ..errors import AssetError
from .graph import ArticulationGraph, Frame, Joint, JointType, Part, axis_name
from .registration import (
    Candidate,
    PairRegistration,
    Samples,
    motion_distance,
    rotation_angle,
    self_symmetries,
    sample_geometry,
    sampling_floor,
)
from .recover_io import MESH_SUFFIXES, load_state, split_labelled_mesh, split_point_cloud  # noqa: F401 (public here too)
from .se3 import exp_se3, exp_so3, log_so3, prismatic_twist, revolute_twist

__all__ = [
    "RecoveredJoint",
    "RecoveryResult",
    "recover_articulation",
    "decompose_motion",
    "load_state",
    "split_labelled_mesh",
    "split_point_cloud",
    "MESH_SUFFIXES",
]

"""File suffixes ``load_state`` reads as meshes (``.npy`` files are point clouds)."""
_AMBIGUOUS_CONFIDENCE = 0.25
_NOT_A_JOINT_CONFIDENCE = 0.3


@dataclass
class RecoveredJoint:
    """One recovered joint: the base → child motion between the two states and its screw reading."""

    child: str
    """Child part name."""
    type: JointType
    """Recovered joint type: revolute, prismatic or fixed (fixed also for a part attached to another)."""
    axis: np.ndarray
    """(3,) float64 unit axis in the base frame (zeros for a fixed joint); its sign makes the largest
    component positive, and ``magnitude`` carries the direction of motion."""
    pivot: np.ndarray | None
    """(3,) float64 point of a revolute axis in the base frame, the one nearest the child's state-0
    centroid, metres; None for prismatic and fixed joints."""
    magnitude: float
    """Signed motion from state 0 to state 1 along ``axis`` (rad or m): q(1) of the built joint."""
    rotation: np.ndarray
    """(3, 3) float64 registered rotation of the child relative to the base, state 0 → state 1."""
    translation: np.ndarray
    """(3,) float64 registered translation (metres) of the same rigid motion x ↦ R x + t."""
    rmse: float
    """Trimmed RMS point-to-plane residual of the joint model's ICP, metres."""
    inlier_fraction: float
    """Fraction of samples (both directions) matched within ``inlier_factor`` × floor."""
    confidence: float
    """Confidence in [0, 1] (see the module docstring)."""
    low_confidence: bool
    """True when ``confidence`` is below ``RecoveryConfig.low_confidence``: do not trust this joint."""
    reasons: list[str] = field(default_factory=list)
    """Why the confidence is below 1, one phrase each."""
    name: str = ""
    """Name of the joint in the built graph."""
    fit: float = 0.0
    """Symmetric trimmed mean nearest-neighbour distance of the joint model, metres."""
    floor: float = 0.0
    """Sampling floor of this part, metres: the fit a perfect alignment reaches."""
    alternatives: list[dict] = field(default_factory=list)
    """Other readings that fit as well (symmetric parts): type, axis, pivot, magnitude, fit."""
    parent: str = ""
    """Parent part: the base, or the moving part this one is rigidly attached to (a door's handle)."""

    def to_json(self) -> dict:
        return {
            "name": self.name, "child": self.child, "parent": self.parent, "type": self.type.value,
            "axis": [float(x) for x in self.axis],
            "pivot": None if self.pivot is None else [float(x) for x in self.pivot],
            "magnitude": float(self.magnitude), "unit": self.type.unit,
            "confidence": float(self.confidence), "low_confidence": bool(self.low_confidence),
            "reasons": list(self.reasons), "rmse": float(self.rmse), "fit": float(self.fit),
            "floor": float(self.floor), "inlier_fraction": float(self.inlier_fraction),
            "rotation": np.asarray(self.rotation).tolist(), "translation": np.asarray(self.translation).tolist(),
            "alternatives": self.alternatives,
        }


@dataclass
class RecoveryResult:
    """The recovered articulation: the graph plus one ``RecoveredJoint`` per non-base part."""

    graph: ArticulationGraph
    """Star-shaped graph rooted at the base; link frames = base frame at state 0 (J(0) = I)."""
    joints: list[RecoveredJoint]
    """Recovered joints, in the order of the input parts."""
    base: str
    """Name of the base part (the root)."""
    base_motion: np.ndarray = field(default_factory=lambda: np.eye(4))
    """(4, 4) float64 motion of the base itself between the observations (identity when it stayed still)."""
    warnings: list[str] = field(default_factory=list)
    """Object-level warnings (no part stayed still, ...)."""
    runtime_s: float = 0.0
    """Wall-clock seconds of the recovery."""

    def joint(self, child: str) -> RecoveredJoint:
        for j in self.joints:
            if j.child == child:
                return j
        raise AssetError(f"no recovered joint for part {child!r}; parts: {[j.child for j in self.joints]}")

    def driving(self, child: str) -> RecoveredJoint:
        """The joint that moves ``child`` relative to the base: its own, or for a part attached to a
        moving part (type fixed, parent not the base) the joint of the part it is attached to."""
        j = self.joint(child)
        seen = {child}
        while j.parent != self.base and j.parent not in seen:
            seen.add(j.parent)
            j = self.joint(j.parent)
        return j

    @property
    def low_confidence(self) -> list[str]:
        """Child names of the flagged joints."""
        return [j.child for j in self.joints if j.low_confidence]

    def to_json(self) -> dict:
        return {"base": self.base, "base_motion": self.base_motion.tolist(), "warnings": list(self.warnings),
                "runtime_s": float(self.runtime_s), "joints": [j.to_json() for j in self.joints]}


# ------------------------------------------------------------------------------ screw reading
def _canonical_sign(u: np.ndarray) -> float:
    i = int(np.argmax(np.abs(u)))
    return 1.0 if u[i] >= 0 else -1.0


def decompose_motion(rotation: np.ndarray, translation: np.ndarray, joint_type: JointType | str, *,
                     near: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray | None, float]:
    """(axis, pivot, signed magnitude) of a rigid motion read as a joint of ``joint_type``.

    Revolute: angle and axis from log_so3(R); the pivot solves (I − R) p = t⊥ in the least-squares
    sense. I − R is singular along the axis, so ``lstsq`` returns the minimum-norm point of the axis
    line and the pivot is then slid along the axis to the point nearest ``near`` (default: origin).
    Prismatic: axis t/|t|, magnitude |t|. Fixed: zero axis, no pivot, magnitude 0. The axis sign is
    canonical (largest component positive); the magnitude's sign carries the direction.
    """
    jt = JointType(joint_type)
    r = np.asarray(rotation, np.float64)
    t = np.asarray(translation, np.float64)
    if jt is JointType.FIXED:
        return np.zeros(3), None, 0.0
    if jt is JointType.PRISMATIC:
        n = float(np.linalg.norm(t))
        if n < 1e-15:
            return np.array([1.0, 0.0, 0.0]), None, 0.0
        u = t / n
        s = _canonical_sign(u)
        return s * u, None, s * n
    w = log_so3(r)
    theta = float(np.linalg.norm(w))
    if theta < 1e-12:
        return np.array([0.0, 0.0, 1.0]), (np.zeros(3) if near is None else np.asarray(near, float)), 0.0
    u = w / theta
    t_perp = t - (t @ u) * u
    p, *_ = np.linalg.lstsq(np.eye(3) - r, t_perp, rcond=1e-8)
    if near is not None:
        p = p + ((np.asarray(near, float) - p) @ u) * u
    s = _canonical_sign(u)
    return s * u, p, s * theta


def _axis_of(rotation: np.ndarray) -> np.ndarray:
    w = log_so3(rotation)
    n = float(np.linalg.norm(w))
    return w / n if n > 1e-12 else np.array([0.0, 0.0, 1.0])


@dataclass
class _Shared:
    """The motion of an already recovered moving part, offered to the parts recovered after it."""

    part: "_PartGeometry"
    joint: RecoveredJoint
    rotation: np.ndarray
    translation: np.ndarray
    score: float


@dataclass
class _Reading:
    cand: Candidate
    type: JointType | None  # None: a screw, no 1-DoF joint
    axis: np.ndarray
    pivot: np.ndarray | None
    magnitude: float
    score: float
    shared: _Shared | None = None


class _PartGeometry:
    """Per-part quantities the readings need: samples, centroid, radius, floor."""

    def __init__(self, name: str, s0: Samples, s1: Samples, floor: float):
        self.name, self.s0, self.s1, self.floor = name, s0, s1, max(floor, 1e-12)
        self.centroid = s0.points.mean(axis=0)
        self.radius = float(np.sqrt(np.mean(np.sum((s0.points - self.centroid) ** 2, axis=1)))) or 1e-9
        self.probe = s0.points[: min(512, len(s0))]
        self._tree: cKDTree | None = None
        self.lo, self.hi = s0.points.min(axis=0), s0.points.max(axis=0)
        self.extent = float(np.linalg.norm(self.hi - self.lo))

    def touches(self, other: "_PartGeometry", *, reach: float = 0.03) -> bool:
        """Whether the two parts are in contact at state 0: within three sampling floors or ``reach``
        × the larger extent (PartNet handles float a couple of centimetres off their doors)."""
        gap = max(3.0 * max(self.floor, other.floor), reach * max(self.extent, other.extent))
        if np.any(self.lo - gap > other.hi) or np.any(other.lo - gap > self.hi):
            return False
        if self._tree is None:
            self._tree = cKDTree(self.s0.points)
        d, _ = self._tree.query(other.s0.points, k=1, distance_upper_bound=gap, workers=1)
        return bool(np.isfinite(d).any())

    def displacement(self, r: np.ndarray, t: np.ndarray) -> float:
        d = self.probe @ (r - np.eye(3)).T + t
        return float(np.sqrt(np.mean(np.sum(d * d, axis=1))))


def _alignment(u: np.ndarray, axes: np.ndarray) -> float:
    return float(np.max(np.abs(axes @ u)))


def _read(c: Candidate, part: _PartGeometry, axes: np.ndarray, cfg: RecoveryConfig) -> _Reading:
    """Classify a rigid motion as a joint reading and score its plausibility (module docstring)."""
    theta = c.angle
    disp = part.displacement(c.rotation, c.translation)
    if theta < np.deg2rad(2.0):
        if disp < 2.0 * part.floor:
            return _Reading(c, JointType.FIXED, np.zeros(3), None, 0.0, 0.0)
        u, _, mag = decompose_motion(c.rotation, c.translation, JointType.PRISMATIC)
        score = theta / np.pi + cfg.translation_weight * abs(mag) / part.radius + cfg.alignment_weight * (1.0 - _alignment(u, axes))
        return _Reading(c, JointType.PRISMATIC, u, None, mag, score)
    u0 = _axis_of(c.rotation)
    pitch = abs(float(c.translation @ u0))
    u, p, mag = decompose_motion(c.rotation, c.translation, JointType.REVOLUTE, near=part.centroid)
    rel = part.probe - p
    dist = np.linalg.norm(rel - np.outer(rel @ u, u), axis=1)
    cen = part.probe - part.centroid
    r_perp = float(np.sqrt(np.mean(np.sum((cen - np.outer(cen @ u, u)) ** 2, axis=1)))) or part.radius
    # A hinge has its part on one side; a turn about the part's own middle (the reading a flipped
    # slab allows) surrounds the axis. Mean resultant length of the directions around the axis:
    radial = (rel - np.outer(rel @ u, u)) / np.maximum(dist, 1e-12)[:, None]
    one_sided = float(np.linalg.norm(radial.mean(axis=0)))
    score = (theta / np.pi + cfg.pivot_weight * float(dist.min()) / r_perp
             + cfg.centre_weight * (1.0 - one_sided) * min(1.0, theta / (np.pi / 2))
             + cfg.alignment_weight * (1.0 - _alignment(u, axes)))
    jt: JointType | None = JointType.REVOLUTE
    if pitch > 0.05 * part.radius + 2.0 * part.floor:
        jt, score = None, score + 1.0
    return _Reading(c, jt, u, p, mag, score)


def _ramp(x: float, bad: float, good: float) -> float:
    """0 at ``bad``, 1 at ``good``, linear between (either order)."""
    if good == bad:
        return 1.0 if x >= good else 0.0
    return float(np.clip((x - bad) / (good - bad), 0.0, 1.0))


def _tied(pool: list[Candidate], floor: float, cfg: RecoveryConfig) -> list[Candidate]:
    best = min(c.fit for c in pool)
    return [c for c in pool if c.fit <= best * (1.0 + cfg.tie_rel) + cfg.tie_abs * floor]


def _describe(rd: _Reading) -> str:
    if rd.type is JointType.REVOLUTE:
        return f"revolute {np.rad2deg(rd.magnitude):.0f}°"
    if rd.type is JointType.PRISMATIC:
        return f"prismatic {rd.magnitude:.3f} m"
    return "fixed" if rd.type is JointType.FIXED else "screw"


def _relative_angle(a: Candidate, b: Candidate) -> float:
    return rotation_angle(a.rotation @ b.rotation.T)


def _recover_part(part: _PartGeometry, reg: PairRegistration, axes: np.ndarray, frame_axes: np.ndarray,
                  shared: list[_Shared], neighbours: list[tuple[_PartGeometry, PairRegistration]],
                  cfg: RecoveryConfig) -> tuple[RecoveredJoint, _Reading]:
    floor = part.floor
    sep = cfg.distinct_separation * part.radius
    ident = reg.evaluate(np.eye(3), np.zeros(3))
    touching = [sh for sh in shared
                if part.touches(sh.part, reach=cfg.contact_reach) and part.extent <= cfg.share_size * sh.part.extent]
    own = reg.register(axes=frame_axes, about=[(sh.rotation, sh.translation) for sh in touching]) + [ident]
    tied = _tied(own, floor, cfg)
    best = min(c.fit for c in tied)
    # A part that moves like a touching, larger moving part is attached to it: its own reading of
    # that motion (a handle turning about a hinge half a metre away) gives way to the parent's. The
    # parent's motion is only known to the parent's floor, hence the looser fit tolerance; ICP
    # started from it must stay within that precision (a neighbouring drawer pulled 2 cm further
    # drifts those 2 cm away); touching matters (two buttons pressed alike stay apart).
    readings = []
    for sh in touching:
        polished = reg.refine(sh.rotation, sh.translation, quick=True)
        c = reg.evaluate(sh.rotation, sh.translation)
        near = motion_distance(polished, c, part.probe) <= cfg.share_distance * max(floor, sh.part.floor)
        if near and min(c.fit, polished.fit) <= best * (1.0 + cfg.share_rel) + cfg.share_abs * max(floor, sh.part.floor):
            readings.append(_Reading(c, sh.joint.type, sh.joint.axis, sh.joint.pivot, sh.joint.magnitude, sh.score, sh))
    tie = best * (1.0 + cfg.tie_rel) + cfg.tie_abs * floor
    own = sorted((_read(c, part, axes, cfg) for c in tied), key=lambda rd: rd.score)
    valid = [rd.score for rd in own if rd.type is not None] + [rd.score for rd in readings]
    bar = (min(valid) if valid else np.inf) + cfg.ambiguity_margin
    for rd in own:
        c = rd.cand
        if rd.type is None and rd.score - 1.0 < bar:
            # A hinge read a few degrees off (noise, few samples) has pitch; see whether a pure
            # rotation nearby fits as well before calling it a screw.
            u = _axis_of(c.rotation)
            rev = reg.refine(c.rotation, c.translation - (c.translation @ u) * u, mode="zero_pitch", quick=True)
            if rev.fit <= tie:
                rd = _read(rev, part, axes, cfg)
        if all(motion_distance(rd.cand, o.cand, part.probe) >= sep for o in readings):
            readings.append(rd)
    readings.sort(key=lambda rd: rd.score)
    ops, round_axes = self_symmetries(part.s0, floor, axes=frame_axes, rng=reg.rng, config=cfg)
    if round_axes and readings:
        for rd in _aligned_readings(part, reg, min(readings, key=lambda r: r.cand.fit), round_axes, axes, tie, cfg):
            if all(motion_distance(rd.cand, o.cand, part.probe) >= sep for o in readings):
                readings.append(rd)
        readings.sort(key=lambda rd: rd.score)

    chosen, settled = readings[0], False
    while True:
        reasons: list[str] = []
        out = _settle(part, reg, chosen, readings, ident, ops, axes, reasons, cfg)
        ambiguous = [rd for rd, amb in out["alternatives"] if amb]
        rivals = [rd for rd, _ in out["alternatives"] if rd.type is not None]
        support: dict[int, int] = {}
        mine = 0
        if rivals and neighbours:
            # Touching smaller parts (a door's handle) often break a symmetry the part alone has:
            # a reading that carries them along beats one that leaves them behind, plausible or not.
            support = {id(rd): _support(rd.cand, part, neighbours, cfg) for rd in rivals}
            mine = _support(out["rigid"], part, neighbours, cfg)
            top = max(rivals, key=lambda rd: support[id(rd)])
            if support[id(top)] > mine and not settled:
                chosen, settled = top, True
                continue
            if all(support[id(rd)] < mine for rd in ambiguous):
                ambiguous = []
        # A symmetric reading the registration did not return may be the more plausible one (a
        # pressed square button found flipped 180° also reads as the plain press).
        better = [rd for rd in rivals if chosen.shared is None and rd.score < chosen.score - 0.05
                  and support.get(id(rd), 0) >= mine]
        if better and not settled:
            chosen, settled = min(better, key=lambda rd: rd.score), True
            continue
        break
    jt, model, rigid = out["type"], out["model"], out["rigid"]
    amb_conf = 1.0
    if ambiguous:
        amb_conf = _AMBIGUOUS_CONFIDENCE
        reasons.append(f"symmetric part: {len(ambiguous)} other reading(s) fit as well "
                       f"(e.g. {_describe(ambiguous[0])})")
    parent = "" if chosen.shared is None else chosen.shared.joint.child
    if len(round_axes) >= 2 and jt is not JointType.FIXED:
        amb_conf = _AMBIGUOUS_CONFIDENCE
        reasons.append("round about two axes (a ball at this resolution): its turn cannot be read, "
                       "so neither can the joint")
    for a in round_axes:
        if jt is JointType.FIXED or (jt is JointType.REVOLUTE and abs(float(out["axis"] @ a)) > np.cos(np.deg2rad(10))):
            amb_conf = _AMBIGUOUS_CONFIDENCE
            reasons.append(f"round part (symmetric about {axis_name(a)}): a turn about that axis cannot be seen")
            break
    fit_conf = _ramp(model.fit / floor, cfg.fit_ratio_bad, cfg.fit_ratio_good)
    if fit_conf < 1.0:
        reasons.append(f"poor fit: {model.fit / floor:.2f}× the sampling floor")
    inl_conf = _ramp(model.inlier_fraction, cfg.inlier_bad, cfg.inlier_good)
    if inl_conf < 1.0:
        reasons.append(f"only {100 * model.inlier_fraction:.0f}% of samples match")
    motion_conf = 1.0
    if jt is not JointType.FIXED:
        disp = part.displacement(model.rotation, model.translation)
        motion_conf = _ramp(disp / floor, 0.0, cfg.motion_snr_good)
        if motion_conf < 1.0:
            reasons.append(f"small motion: {disp / floor:.1f}× the sampling floor, axis poorly determined")
    if jt is JointType.FIXED and chosen.shared is None:
        # "Did not move" is only as good as the smallest motion that would have shown: about a floor.
        res_conf = _ramp(part.extent / floor, cfg.resolution_bad, cfg.resolution_good)
        motion_conf = min(motion_conf, res_conf)
        if res_conf < 1.0:
            reasons.append(f"coarse for its size: a motion under {1000 * floor:.1f} mm of this "
                           f"{100 * part.extent:.1f} cm part would not show")
    parent_conf = 1.0 if chosen.shared is None else chosen.shared.joint.confidence
    if parent_conf < 1.0:
        reasons.append(f"moves with {parent!r}, whose joint has confidence {parent_conf:.2f}")
    confidence = float(min(fit_conf, inl_conf, motion_conf, out["model_conf"], amb_conf, parent_conf))
    rj = RecoveredJoint(
        child=part.name, type=jt, axis=out["axis"], pivot=out["pivot"], magnitude=float(out["magnitude"]),
        rotation=rigid.rotation.copy(), translation=rigid.translation.copy(), rmse=float(model.rmse),
        inlier_fraction=float(model.inlier_fraction), confidence=confidence,
        low_confidence=confidence < cfg.low_confidence, reasons=reasons, fit=float(model.fit), floor=float(floor),
        alternatives=[_alt_json(rd) for rd, _ in out["alternatives"]], parent=parent)
    return rj, chosen


def _aligned_readings(part: _PartGeometry, reg: PairRegistration, free: _Reading, round_axes: list[np.ndarray],
                      axes: np.ndarray, tie: float, cfg: RecoveryConfig) -> list[_Reading]:
    """Readings of a round part about the object's axes (step 2b).

    A part round about n (a disk lid, a porthole door) shows only where n and its centroid go: its
    free reading carries an invisible spin about n and may turn about any tilted axis. For each of
    ``axes`` a, the turn about a that takes n₀ where the free motion takes it (±, when a makes the
    same angle with both, within ``snap_deg``) and the centroid where it goes is another reading of
    the same observation; those that fit within ``tie`` join the readings for the prior to weigh.
    """
    out: list[_Reading] = []
    r0, t0 = free.cand.rotation, free.cand.translation
    c0 = part.centroid
    c1 = r0 @ c0 + t0
    tol = float(np.sin(np.deg2rad(cfg.snap_deg)))
    for n0 in round_axes:
        for a in axes:
            for n1 in (r0 @ n0, -(r0 @ n0)):
                if abs(float(a @ n0) - float(a @ n1)) > tol:
                    continue
                p0, p1 = n0 - (a @ n0) * a, n1 - (a @ n1) * a
                if min(np.linalg.norm(p0), np.linalg.norm(p1)) < 0.2:
                    continue  # n lies almost along a: the turn is the invisible spin itself
                theta = float(np.arctan2(a @ np.cross(p0, p1), p0 @ p1))
                if abs(theta) < np.deg2rad(2.0):
                    continue
                cand = _turn_about(reg, a, theta, c0, c1)
                if cand.fit <= tie:
                    out.append(_read(cand, part, axes, cfg))
    return out


def _settle(part: _PartGeometry, reg: PairRegistration, chosen: _Reading, readings: list[_Reading],
            ident: Candidate, ops: list[np.ndarray], axes: np.ndarray, reasons: list[str],
            cfg: RecoveryConfig) -> dict:
    """Joint model of the chosen reading and the alternatives that compete with it."""
    if chosen.shared is not None:
        rigid = model = chosen.cand
        jt, axis, pivot, magnitude, model_conf = JointType.FIXED, np.zeros(3), None, 0.0, 1.0
    else:
        rigid = chosen.cand
        if chosen.type is not JointType.FIXED:
            polished = reg.refine(rigid.rotation, rigid.translation)
            rigid = polished if polished.fit <= rigid.fit else rigid
        turning = chosen.type is JointType.REVOLUTE and rigid.angle * part.radius > 5.0 * part.floor
        jt, model, model_conf = _joint_model(part, reg, rigid, ident, reasons, cfg, turning=turning)
        model = snap_axis(part.centroid, part.floor, reg, model, jt, axes, cfg)
        axis, pivot, magnitude = decompose_motion(model.rotation, model.translation, jt, near=part.centroid)
    alternatives = _alternatives(part, reg, readings, chosen, rigid, model, jt, ops, axes, cfg)
    if chosen.shared is None and jt is JointType.REVOLUTE:
        # The readings are weighed as registered; the hinge line reported is the polished one.
        polished = polish_turn(reg, model, part.probe, part.floor, cfg)
        if polished.fit < model.fit - cfg.polish_gain * part.floor:
            model = polished
            axis, pivot, magnitude = decompose_motion(model.rotation, model.translation, jt, near=part.centroid)
    return {"type": jt, "model": model, "rigid": rigid, "axis": axis, "pivot": pivot, "magnitude": magnitude,
            "model_conf": model_conf, "alternatives": alternatives}


def _support(motion: Candidate, part: _PartGeometry, neighbours: list[tuple[_PartGeometry, PairRegistration]],
             cfg: RecoveryConfig) -> int:
    """How many touching smaller parts this motion also explains (a handle on the door it reads)."""
    count = 0
    for geom, reg in neighbours:
        # The sample order is random, so the first samples are a fair probe of the neighbour.
        if reg.distance(motion.rotation, motion.translation) <= (
                geom.floor * cfg.fit_ratio_good * (1.0 + cfg.share_rel) + cfg.share_abs * part.floor):
            count += 1
    return count


def _alt_json(rd: _Reading) -> dict:
    return {"type": None if rd.type is None else rd.type.value, "axis": rd.axis.tolist(),
            "pivot": None if rd.pivot is None else rd.pivot.tolist(), "magnitude": float(rd.magnitude),
            "fit": float(rd.cand.fit), "plausibility": float(rd.score)}


def _joint_model(part: _PartGeometry, reg: PairRegistration, rigid: Candidate, ident: Candidate,
                 reasons: list[str], cfg: RecoveryConfig, *, turning: bool = False) -> tuple[JointType, Candidate, float]:
    """The simplest of fixed / prismatic / revolute whose fit explains the rigid motion (revolute
    before prismatic when ``turning``: the chosen reading is a clear turn); returns (type, the model's
    fitted motion, a confidence factor for the choice)."""
    floor = part.floor
    accept = rigid.fit * (1.0 + cfg.model_rel) + cfg.model_abs * floor
    if ident.fit <= accept:
        span = accept - rigid.fit
        excess = (ident.fit - rigid.fit) / span if span > 0 else 0.0
        conf = _ramp(excess, 1.0, 0.5)
        if conf < 1.0:
            reasons.append(f"barely distinguishable from a small motion ({ident.fit / floor:.2f}× floor "
                           f"fixed vs {rigid.fit / floor:.2f}× moved)")
        return JointType.FIXED, ident, conf
    shift = rigid.rotation @ part.centroid + rigid.translation - part.centroid
    u = _axis_of(rigid.rotation)
    fits = {}

    def prismatic() -> Candidate:
        fits[JointType.PRISMATIC] = reg.refine(np.eye(3), shift, mode="translation")
        return fits[JointType.PRISMATIC]

    def revolute() -> Candidate:
        t0 = rigid.translation - (rigid.translation @ u) * u
        fits[JointType.REVOLUTE] = reg.refine(rigid.rotation, t0, mode="zero_pitch")
        return fits[JointType.REVOLUTE]

    # A clear turn is read as a turn first: a slide that fits as loosely is another reading (a
    # slab turned 180° about its edge), not a simplification of this one.
    order = [(JointType.PRISMATIC, prismatic), (JointType.REVOLUTE, revolute)]
    if turning:
        order.reverse()
    for jt, fit in order:
        if fit().fit <= accept:
            return jt, fits[jt], 1.0
    pris, rev = fits[JointType.PRISMATIC], fits[JointType.REVOLUTE]
    jt, model = (JointType.REVOLUTE, rev) if rev.fit <= pris.fit else (JointType.PRISMATIC, pris)
    reasons.append(f"no single revolute or prismatic joint explains the motion "
                   f"(best joint fit {model.fit / floor:.2f}× floor vs rigid {rigid.fit / floor:.2f}×)")
    return jt, model, _NOT_A_JOINT_CONFIDENCE


def _turn_about(reg: PairRegistration, a: np.ndarray, theta: float, c0: np.ndarray, c1: np.ndarray) -> Candidate:
    """The turn by θ about a line along ``a`` that takes the point c0 nearest c1 (pivot from
    (I − R_a(θ)) p = (c1 − R_a(θ) c0)⊥ in the least-squares sense), scored by ``reg``."""
    ra = exp_so3(a * theta)
    rhs = c1 - ra @ c0
    rhs = rhs - (rhs @ a) * a
    pivot, *_ = np.linalg.lstsq(np.eye(3) - ra, rhs, rcond=1e-8)
    return reg.evaluate(ra, (np.eye(3) - ra) @ pivot)


def snap_axis(centroid: np.ndarray, floor: float, reg: PairRegistration, model: Candidate, jt: JointType,
              axes: np.ndarray, cfg: RecoveryConfig) -> Candidate:
    """Step 3b, axis snapping: the joint model re-read about the nearest of ``axes`` (the frame's and
    the base's principal axes) when that axis is within ``snap_deg`` and the snapped motion fits as
    well (``snap_rel``, ``snap_abs``); otherwise ``model`` unchanged.

    Revolute: the angle θ about the snapped axis a nearest R (θ = argmax tr(R_a(θ)ᵀ R)), pivot p from (I − R_a(θ)) p = (R − R_a) c + t
    in the least-squares sense (c: the part's centroid), i.e. the line about which R_a moves the part
    closest to the free motion. Prismatic: the translation projected on a.
    """
    if jt not in (JointType.REVOLUTE, JointType.PRISMATIC) or cfg.snap_deg <= 0 or len(axes) == 0:
        return model
    r, t = model.rotation, model.translation
    if jt is JointType.REVOLUTE:
        w = log_so3(r)
        if float(np.linalg.norm(w)) < 1e-9:
            return model
        u = w / np.linalg.norm(w)
    else:
        if float(np.linalg.norm(t)) < 1e-12:
            return model
        u = t / np.linalg.norm(t)
    cos = axes @ u
    k = int(np.argmax(np.abs(cos)))
    a = axes[k] * np.sign(cos[k])
    off = float(np.degrees(np.arccos(np.clip(abs(cos[k]), -1.0, 1.0))))
    if off > cfg.snap_deg or off < 1e-9:
        return model
    if jt is JointType.REVOLUTE:
        vee = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
        theta = float(np.arctan2(vee @ a, np.trace(r) - a @ r @ a))  # argmax_θ tr(R_a(θ)ᵀ R)
        snapped = _turn_about(reg, a, theta, centroid, r @ centroid + t)
    else:
        snapped = reg.evaluate(np.eye(3), (t @ a) * a)
    return snapped if snapped.fit <= model.fit * (1.0 + cfg.snap_rel) + cfg.snap_abs * floor else model


def polish_turn(reg: PairRegistration, model: Candidate, points: np.ndarray, floor: float,
                cfg: RecoveryConfig) -> Candidate:
    """Step 3c, hinge polish: a compass search over the hinge line and angle of a revolute model,
    its axis held; the model itself unless a move lowers the fit.

    Trimmed point-to-plane ICP barely feels a thin slab (a door) sliding in its own plane: the edge
    samples that would resist are the ones its trimming drops, so it can stop with the hinge line
    centimetres off. The fit that ranks readings keeps far more of the distances (``fit_trim``) and
    still sees the edges. The search moves the part's state-1 pose, not the pivot, along the
    principal directions of the moved part ⊥ u (a door's width and its normal, which the fit weighs
    very differently) and turns it about the hinge; a state-1 offset Δ ⊥ u is the pivot change
    δ = (I − R)⁺ Δ of the motion of Eq. joint_transform about the line (u, p): x ↦ R x + (I − R) p.
    ``points``: the part's state-0 samples.
    """
    w = log_so3(model.rotation)
    theta = float(np.linalg.norm(w))
    if theta < np.deg2rad(2.0) or cfg.polish_step <= 0:
        return model
    u = w / theta
    centroid = points.mean(axis=0)
    _, pivot, _ = decompose_motion(model.rotation, model.translation, JointType.REVOLUTE, near=centroid)
    moved = points @ model.rotation.T + model.translation
    rel = moved - moved.mean(axis=0)
    rel -= np.outer(rel @ u, u)
    _, vecs = np.linalg.eigh(rel.T @ rel)
    dirs = [v - (v @ u) * u for v in vecs.T[1:]]  # the two largest: they span the plane ⊥ u
    reach = float(np.sqrt(np.mean(np.sum(rel * rel, axis=1)))) or 1.0

    def at(p: np.ndarray, th: float) -> Candidate:
        r = exp_so3(u * th)
        return reg.evaluate(r, (np.eye(3) - r) @ p)

    best = model
    step = cfg.polish_step * floor
    for _ in range(64):  # each round either moves (the fit drops) or halves the step
        if step < cfg.polish_min_step * floor:
            break
        improved = False
        r = exp_so3(u * theta)
        lift = np.linalg.pinv(np.eye(3) - r, rcond=1e-8)  # state-1 offset ⊥ u → pivot change
        moves = [(lift @ (sgn * step * d), 0.0) for d in dirs for sgn in (1.0, -1.0)]
        moves += [(np.zeros(3), sgn * step / reach) for sgn in (1.0, -1.0)]
        for dp, dth in moves:
            c = at(pivot + dp, theta + dth)
            if c.fit < best.fit:
                best, pivot, theta, improved = c, pivot + dp, theta + dth, True
                break
        if not improved:
            step *= 0.5
    return best


def _alternatives(part: _PartGeometry, reg: PairRegistration, readings: list[_Reading], chosen: _Reading,
                  rigid: Candidate, model: Candidate, jt: JointType, ops: list[np.ndarray], axes: np.ndarray,
                  cfg: RecoveryConfig) -> list[tuple[_Reading, bool]]:
    """Readings that fit as well but move the part elsewhere, each with whether it makes the joint
    ambiguous.

    Two sources: the tied registrations (polished first: a half-converged copy of the chosen optimum
    is not a second reading) and the chosen motion composed with each self-symmetry of the part
    (``self_symmetries``: a slab door hinged on its left also reads as hinged on its right). An
    alternative is ambiguous when it is a joint (not a screw) and either turns the part by less than
    ``flip_angle_deg`` relative to the chosen reading (a symmetry of order ≥ 3: the turn cannot be
    seen) or is within ``ambiguity_margin`` of its plausibility (``type_margin`` for a slide versus
    a rotation). For a part attached to a moving part, readings are taken relative to that part.
    """
    floor = part.floor
    sep = cfg.ambiguity_separation * part.radius
    tie_fit = min(rigid.fit, model.fit)
    kind = jt if chosen.shared is None else JointType.FIXED
    base_score = chosen.score if chosen.shared is None else 0.0
    cands: list[Candidate] = []
    # The most plausible few: a round part ties with dozens of turns, and a handful tells as much.
    rivals = [rd for rd in readings if rd is not chosen and rd.shared is None
              and motion_distance(rd.cand, rigid, part.probe) >= sep][: cfg.keep_candidates]
    for rd in rivals:
        tie = tie_fit * (1.0 + cfg.tie_rel) + cfg.tie_abs * floor
        polished = reg.refine(rd.cand.rotation, rd.cand.translation, quick=True)
        if _read(polished, part, axes, cfg).type is None:  # a hinge read a little off, as in _recover_part
            u = _axis_of(polished.rotation)
            rev = reg.refine(polished.rotation, polished.translation - (polished.translation @ u) * u,
                             mode="zero_pitch", quick=True)
            polished = rev if rev.fit <= tie else polished
        if polished.fit <= tie:
            cands.append(polished)
    m = rigid.matrix()
    for op in ops:
        c = m @ op
        cands.append(Candidate(c[:3, :3], c[:3, 3], rigid.fit))
    if chosen.shared is None and jt is not JointType.REVOLUTE:
        # The free registration itself, when the simpler model explains the data as well but moves
        # the part elsewhere: a bar handle turned about its own length reads as a slide in noise.
        cands.append(rigid)
    anchor = model if chosen.shared is None else rigid
    out: list[tuple[_Reading, bool]] = []
    for c in cands:
        if motion_distance(c, anchor, part.probe) < sep or any(
                motion_distance(c, o.cand if chosen.shared is None else _compose(chosen.cand, o.cand), part.probe) < sep
                for o, _ in out):
            continue
        if chosen.shared is not None:  # relative to the parent: M_rel = M_parent⁻¹ M
            r_p, t_p = chosen.cand.rotation, chosen.cand.translation
            rel = Candidate(r_p.T @ c.rotation, r_p.T @ (c.translation - t_p), c.fit, c.inlier_fraction, c.rmse)
            rd = _read(rel, part, axes, cfg)
            turn = np.rad2deg(rel.angle)
        else:
            rd = _read(c, part, axes, cfg)
            turn = np.rad2deg(_relative_angle(c, anchor))
        margin = cfg.type_margin if {rd.type, kind} == {JointType.PRISMATIC, JointType.REVOLUTE} else cfg.ambiguity_margin
        amb = rd.type is not None and (turn < cfg.flip_angle_deg or rd.score - base_score < margin)
        out.append((rd, amb))
    return out


def _compose(parent: Candidate, rel: Candidate) -> Candidate:
    return Candidate(parent.rotation @ rel.rotation, parent.rotation @ rel.translation + parent.translation, rel.fit)


# --------------------------------------------------------------------------------- entry point
def _geometry_size(name: str, geom) -> int:
    if hasattr(geom, "vertices"):
        size = len(geom.vertices)
        if hasattr(geom, "faces") and size and len(geom.faces) == 0:
            return 0
        return size
    try:
        arr = np.asarray(geom, dtype=np.float64)
    except (TypeError, ValueError):
        raise AssetError(f"part {name!r}: expected a mesh or an (N, 3) point array, got {type(geom).__name__}") from None
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise AssetError(f"part {name!r}: point cloud must be an (N, 3) array, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise AssetError(f"part {name!r}: point cloud has non-finite values")
    return len(arr)


def _check_states(state0: Mapping, state1: Mapping) -> list[str]:
    if not isinstance(state0, Mapping) or not isinstance(state1, Mapping):
        raise AssetError("each state must be a mapping {part name: mesh or (N, 3) points}")
    names = list(state0)
    missing, extra = [n for n in names if n not in state1], [n for n in state1 if n not in state0]
    if missing or extra:
        raise AssetError(f"the two states must have the same parts; only in state 0: {missing[:5]}, "
                         f"only in state 1: {extra[:5]}")
    if len(names) < 2:
        raise AssetError(f"recovery needs at least two parts (a base and a moving part), got {names}")
    if len(names) > LIMITS.max_parts:
        raise AssetError(f"{len(names)} parts is above the limit of {LIMITS.max_parts}")
    for n in names:
        for k, st in ((0, state0), (1, state1)):
            size = _geometry_size(n, st[n])
            if size > LIMITS.max_mesh_vertices:
                raise AssetError(f"part {n!r} in state {k} has {size} vertices, above {LIMITS.max_mesh_vertices}")
            if size < 3:
                raise AssetError(f"part {n!r} has no geometry in state {k}")
    return names


def _base_motion(reg: PairRegistration, floor: float, frame_axes: np.ndarray,
                 cfg: RecoveryConfig) -> tuple[Candidate | None, str | None]:
    """The base's own motion between the observations: among the tied readings the one with the
    least rotation (then translation). A second tied reading turned by a similar angle makes every
    relative motion uncertain; the note says so. None when the identity fits best."""
    ident = reg.evaluate(np.eye(3), np.zeros(3))
    tied = _tied(reg.register(axes=frame_axes) + [ident], floor, cfg)
    radius = reg.scale

    def cost(c: Candidate) -> float:
        return c.angle / np.pi + cfg.translation_weight * float(np.linalg.norm(c.translation)) / radius

    tied.sort(key=cost)
    chosen = tied[0]
    if chosen is ident:
        return None, None
    chosen = reg.refine(chosen.rotation, chosen.translation)
    probe = reg.src.points[: min(512, len(reg.src))]
    for c in tied[1:]:
        if motion_distance(c, chosen, probe) >= cfg.distinct_separation * radius and \
                cost(c) - cost(chosen) < cfg.ambiguity_margin:
            return chosen, (f"the base is symmetric: its motion between the states is ambiguous "
                            f"({np.rad2deg(chosen.angle):.0f}° or {np.rad2deg(c.angle):.0f}°)")
    return chosen, None


def _extent(s: Samples) -> float:
    return float(np.linalg.norm(s.points.max(axis=0) - s.points.min(axis=0)))


def recover_articulation(state0: Mapping, state1: Mapping, *, base: str | None = None,
                         labels: Mapping[str, str] | None = None, frame: Frame | None = None, seed: int = 0,
                         samples: int = 4000, attach: bool = True,
                         config: RecoveryConfig = DEFAULT_RECOVERY) -> RecoveryResult:
    """Recover a star-shaped articulation graph from two observed states (Sec. "Semantic-Kinematic
    Asset Representation", mesh input).

    ``state0``/``state1`` map the same part names to ``trimesh.Trimesh`` meshes or (N, 3) point
    arrays, in one common observation frame; tessellations and samplings may differ, no vertex
    correspondence is assumed. ``base`` names the root; by default it is the largest part that stayed
    still. Each other part gets one joint to the base with J(0) = I (link frame = base frame at state
    0), q0 = 0, q1 = signed magnitude, limits [min(q0, q1), max(q0, q1)], rest 0 and the unit twist
    of Eq. joint_transform; ``Joint.confidence`` and ``attributes["low_confidence"]`` carry the
    confidence. ``labels`` ({part: phrase}) names parts. ``samples`` surface samples per part and state.

    A part that moves exactly like a larger moving part (a handle on a door) is attached to it by a
    fixed joint, so posing the door carries the handle; ``attach=False`` keeps the pure star and gives
    such a part its own copy of the door's joint.
    """
    t_start = time.perf_counter()
    names = _check_states(state0, state1)
    if base is not None and base not in names:
        raise AssetError(f"base {base!r} is not a part; parts: {names[:20]}")
    if samples < 50:
        raise AssetError(f"samples must be at least 50, got {samples}")
    frame = frame if frame is not None else Frame(up="+z", front="+x")
    rng = np.random.default_rng(seed)
    s0 = {n: sample_geometry(state0[n], samples, rng) for n in names}
    s1 = {n: sample_geometry(state1[n], samples, rng) for n in names}
    floors = {n: 0.5 * (sampling_floor(s0[n], rng, trim=config.fit_trim)
                     + sampling_floor(s1[n], rng, trim=config.fit_trim))
              for n in names}
    frame_axes = np.stack([frame.up, frame.front, frame.viewer_right])
    warnings: list[str] = []

    # The base: the largest part that the identity explains (no registration needed to see that).
    pairs = {n: PairRegistration(s0[n], s1[n], rng=rng, floor=floors[n], config=config) for n in names}
    ident_fit = {n: pairs[n].evaluate(np.eye(3), np.zeros(3)).fit for n in names}

    def still(n: str) -> bool:
        return ident_fit[n] <= floors[n] * config.fit_ratio_good

    if base is None:
        quiet = [n for n in names if still(n)]
        base = max(quiet or names, key=lambda n: _extent(s0[n]))
        if not quiet:
            warnings.append(f"no part stayed still; the largest part {base!r} is the base and every motion "
                            "is relative to it")
    base_motion = np.eye(4)
    base_note: str | None = None
    if not still(base):
        b, base_note = _base_motion(pairs[base], floors[base], frame_axes, config)
        if b is not None:
            base_motion = b.matrix()
            inv_r, inv_t = b.rotation.T, -b.rotation.T @ b.translation
            s1 = {n: s.transformed(inv_r, inv_t) for n, s in s1.items()}
            pairs = {n: PairRegistration(s0[n], s1[n], rng=rng, floor=floors[n], config=config) for n in names}
            warnings.append(f"the base {base!r} moved between the states "
                            f"({np.rad2deg(b.angle):.1f}°, {np.linalg.norm(b.translation):.3f} m); "
                            "motions are relative to it")
        if base_note:
            warnings.append(base_note)
    c0 = s0[base].points - s0[base].points.mean(axis=0)
    _, vecs = np.linalg.eigh(c0.T @ c0)
    axes = np.concatenate([frame_axes, vecs.T])

    # Largest parts first, so a handle finds its door's motion already recovered.
    recovered: dict[str, RecoveredJoint] = {}
    shared: list[_Shared] = []
    order = sorted((n for n in names if n != base), key=lambda n: -_extent(s0[n]))
    geoms = {n: _PartGeometry(n, s0[n], s1[n], floors[n]) for n in order}
    for i, n in enumerate(order):
        part = geoms[n]
        neighbours = [(geoms[m], pairs[m]) for m in order[i + 1:] if part.touches(geoms[m], reach=config.contact_reach)]
        rj, chosen = _recover_part(part, pairs[n], axes, frame_axes, shared, neighbours, config)
        rj.name = f"joint_{n}"
        rj.parent = rj.parent or base
        if base_note:
            rj.reasons.append(base_note)
            rj.confidence = min(rj.confidence, _AMBIGUOUS_CONFIDENCE)
            rj.low_confidence = rj.confidence < config.low_confidence
        if chosen.shared is None and rj.type is JointType.REVOLUTE and \
                abs(rj.magnitude) > np.pi - np.deg2rad(config.half_turn_deg):
            _half_turn_sense(rj, part, s0[base], config)
        if chosen.shared is None and rj.type is not JointType.FIXED:
            m = exp_se3(_twist(rj), rj.magnitude)
            shared.append(_Shared(part, rj, m[:3, :3], m[:3, 3], chosen.score))
        recovered[n] = rj
    joints = [recovered[n] for n in names if n != base]
    if not attach:
        for rj in joints:
            if rj.parent != base:
                _detach(rj, recovered[rj.parent], base)

    graph = _build_graph(state0, names, base, joints, frame, labels)
    return RecoveryResult(graph=graph, joints=joints, base=base, base_motion=base_motion, warnings=warnings,
                          runtime_s=time.perf_counter() - t_start)


def _half_turn_sense(rj: RecoveredJoint, part: _PartGeometry, base: Samples, cfg: RecoveryConfig) -> None:
    """Step 3c: the sense of a turn of about 180°, which the two end states cannot tell (a fridge door
    turned ±180° ends in the same place). Each sense is posed half-way; the one that sweeps the
    smaller fraction of the part's samples into the base's bounding box wins (a door opens away from
    its body). When both sweep alike (within 0.1) the joint is flagged."""
    lo, hi = base.points.min(axis=0) + part.floor, base.points.max(axis=0) - part.floor
    u, p = rj.axis, rj.pivot
    other = rj.magnitude - np.sign(rj.magnitude) * 2.0 * np.pi

    def swept(mag: float) -> float:
        r = exp_so3(u * (0.5 * mag))
        x = (part.probe - p) @ r.T + p
        return float(np.mean(np.all((x > lo) & (x < hi), axis=1)))

    now, alt = swept(rj.magnitude), swept(other)
    if alt < now - 0.1:
        rj.magnitude = float(other)
    elif abs(alt - now) <= 0.1:
        rj.reasons.append("a half turn: which way round it turned cannot be read from the two states")
        rj.confidence = min(rj.confidence, _AMBIGUOUS_CONFIDENCE)
        rj.low_confidence = rj.confidence < cfg.low_confidence


def _twist(rj: RecoveredJoint) -> np.ndarray:
    if rj.type is JointType.REVOLUTE:
        return revolute_twist(rj.axis, rj.pivot)
    if rj.type is JointType.PRISMATIC:
        return prismatic_twist(rj.axis)
    return np.zeros(6)


def _detach(rj: RecoveredJoint, parent: RecoveredJoint, base: str) -> None:
    """Star mode: an attached part gets a copy of its parent's joint to the base."""
    rj.type, rj.axis, rj.pivot, rj.magnitude = parent.type, parent.axis.copy(), \
        None if parent.pivot is None else parent.pivot.copy(), parent.magnitude
    rj.reasons.append(f"moves with {parent.child!r}")
    rj.parent = base


def _part_from(name: str, geom, labels: Mapping[str, str] | None) -> Part:
    if hasattr(geom, "faces") and hasattr(geom, "vertices"):
        part = Part(name=name, vertices=np.asarray(geom.vertices, np.float64), faces=np.asarray(geom.faces, np.int64))
    else:
        verts = np.asarray(geom.vertices if hasattr(geom, "vertices") else geom, np.float64).reshape(-1, 3)
        part = Part(name=name, vertices=verts)
    if labels and name in labels:
        part.label = part.raw_label = str(labels[name])
    return part


def _build_graph(state0: Mapping, names: list[str], base: str, joints: list[RecoveredJoint], frame: Frame,
                 labels: Mapping[str, str] | None) -> ArticulationGraph:
    if labels:
        unknown = [k for k in labels if k not in names]
        if unknown:
            raise AssetError(f"labels name unknown parts {unknown[:5]}; parts: {names[:20]}")
    parts = [_part_from(n, state0[n], labels) for n in names]
    out = []
    for rj in joints:
        twist = _twist(rj)
        q1 = rj.magnitude if rj.type is not JointType.FIXED else 0.0
        attrs = {"low_confidence": bool(rj.low_confidence), "recovery": {
            "reasons": list(rj.reasons), "fit": rj.fit, "floor": rj.floor, "rmse": rj.rmse,
            "inlier_fraction": rj.inlier_fraction}}
        lower, upper = (min(0.0, q1), max(0.0, q1)) if rj.type is not JointType.FIXED else (None, None)
        if rj.parent != base:
            attrs["moves_with"] = rj.parent
        out.append(Joint(name=rj.name, type=rj.type, parent=rj.parent, child=rj.child, twist=twist, J0=np.eye(4),
                         q0=0.0, q1=q1, lower=lower, upper=upper, rest=0.0, confidence=rj.confidence,
                         attributes=attrs))
    return ArticulationGraph(parts, out, frame=frame, root=base)


