"""Articulation metrics of the seed's protocol (Sec. "Protocol", Table mesh).

* Axis Ang: angle between predicted and true joint axes in degrees, sign-invariant (an axis and its
  negation are the same line direction), in [0°, 90°].
* Axis Pos: distance between the predicted and true axis lines of a revolute joint (line-to-line:
  the common perpendicular of skew lines, point-to-line for parallel ones), metres.
* Part Motion: end-state error of the part, geodesic degrees between the predicted and true rotations
  for a revolute joint, metres between the predicted and true end positions for a prismatic one.
* CD-s, CD-m, CD-w: Chamfer distance of the static part(s), of each movable part (averaged) and of the
  whole object at the second state: the mean of the two directed mean Euclidean nearest-neighbour
  distances between 10,000 surface samples of each, reported in millimetres.

``evaluate_recovery`` applies all of them to an ``artlang_warp.asset.recover.RecoveryResult``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np
from scipy.spatial import cKDTree

from ..asset.graph import JointType
from ..asset.se3 import exp_se3, prismatic_twist, revolute_twist
from ..errors import ArtLangError

__all__ = [
    "CHAMFER_SAMPLES",
    "chamfer_points",
    "GroundTruthJoint",
    "axis_angle_error",
    "axis_position_error",
    "part_motion_error",
    "joint_motion",
    "surface_samples",
    "chamfer_distance",
    "evaluate_recovery",
]

CHAMFER_SAMPLES = 10_000
"""Surface samples per shape in the Chamfer distances (Sec. "Protocol")."""


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64).reshape(3)
    n = float(np.linalg.norm(v))
    if not np.isfinite(n) or n < 1e-12:
        raise ArtLangError(f"axis must be a non-zero finite 3-vector, got {v.tolist()}")
    return v / n


def axis_angle_error(pred_axis, true_axis) -> float:
    """Axis Ang: angle between two axis directions in degrees, sign-invariant, in [0, 90]."""
    c = abs(float(_unit(pred_axis) @ _unit(true_axis)))
    return float(np.degrees(np.arccos(min(1.0, c))))


def axis_position_error(pred_axis, pred_point, true_axis, true_point) -> float:
    """Axis Pos: distance between the lines (pred_point + s·pred_axis) and (true_point + s·true_axis), metres."""
    u, v = _unit(pred_axis), _unit(true_axis)
    p, q = np.asarray(pred_point, np.float64).reshape(3), np.asarray(true_point, np.float64).reshape(3)
    w = q - p
    n = np.cross(u, v)
    nn = float(np.linalg.norm(n))
    if nn < 1e-6:  # parallel: distance of a point of one line to the other
        return float(np.linalg.norm(w - (w @ v) * v))
    return float(abs(w @ n) / nn)


def joint_motion(joint_type: JointType | str, axis, pivot, magnitude: float) -> np.ndarray:
    """(4, 4) end-state motion exp(magnitude · ξ) of a joint (Eq. joint_transform), base frame."""
    jt = JointType(joint_type)
    if jt is JointType.FIXED:
        return np.eye(4)
    if jt.is_rotational:
        return exp_se3(revolute_twist(axis, pivot), float(magnitude))
    return exp_se3(prismatic_twist(axis), float(magnitude))


def part_motion_error(pred_motion: np.ndarray, true_motion: np.ndarray, true_type: JointType | str, *,
                      center=None) -> float:
    """Part Motion: end-state error between two (4, 4) motions of a part from state 0 to state 1.

    Revolute (and continuous): geodesic angle between the rotations, degrees. Prismatic: distance
    between the end positions of ``center`` (default the origin; pass the part's centroid when the
    predicted motion may rotate), metres. Fixed: the geodesic angle, like revolute, so a still
    part reported as turning counts against the method.
    """
    a, b = np.asarray(pred_motion, np.float64), np.asarray(true_motion, np.float64)
    jt = JointType(true_type)
    if jt.is_rotational or jt is JointType.FIXED:
        r = a[:3, :3].T @ b[:3, :3]
        return float(np.degrees(np.arccos(np.clip((np.trace(r) - 1.0) * 0.5, -1.0, 1.0))))
    c = np.zeros(3) if center is None else np.asarray(center, np.float64).reshape(3)
    return float(np.linalg.norm((a[:3, :3] @ c + a[:3, 3]) - (b[:3, :3] @ c + b[:3, 3])))


# ------------------------------------------------------------------------------------ Chamfer
def surface_samples(geometry, count: int = CHAMFER_SAMPLES, *, seed: int = 0) -> np.ndarray:
    """(count, 3) area-uniform surface samples of a mesh, or ``count`` points of a point cloud.

    ``geometry``: a trimesh, a (vertices, faces) pair, or (N, 3) points. A point cloud with fewer
    than ``count`` points is used whole.
    """
    from ..asset.registration import sample_geometry

    rng = np.random.default_rng(seed)
    if isinstance(geometry, np.ndarray) or (hasattr(geometry, "vertices") and not hasattr(geometry, "faces")):
        pts = np.asarray(getattr(geometry, "vertices", geometry), np.float64).reshape(-1, 3)
        return pts if len(pts) <= count else pts[rng.choice(len(pts), size=count, replace=False)]
    if isinstance(geometry, tuple) and len(geometry[1]) == 0:
        return surface_samples(np.asarray(geometry[0]), count, seed=seed)
    return sample_geometry(geometry, count, rng).points


def chamfer_distance(a, b, *, count: int = CHAMFER_SAMPLES, seed: int = 0) -> float:
    """Symmetric Chamfer distance in millimetres: ½ (mean NN distance a→b + mean NN distance b→a)
    between ``count`` surface samples of each shape (metres in, millimetres out)."""
    pa = surface_samples(a, count, seed=seed)
    pb = surface_samples(b, count, seed=seed + 1)
    if len(pa) == 0 or len(pb) == 0:
        raise ArtLangError("Chamfer distance needs two non-empty shapes")
    return chamfer_points(pa, pb)


def chamfer_points(pa: np.ndarray, pb: np.ndarray) -> float:
    """Symmetric Chamfer distance in millimetres between two point sets in metres (see ``chamfer_distance``)."""
    d_ab, _ = cKDTree(pb).query(pa, workers=-1)
    d_ba, _ = cKDTree(pa).query(pb, workers=-1)
    return float(500.0 * (d_ab.mean() + d_ba.mean()))


# ------------------------------------------------------------------------------ whole result
@dataclass
class GroundTruthJoint:
    """The true motion of one part relative to the base between the two states."""

    type: JointType
    """True joint type (revolute, continuous, prismatic or fixed)."""
    axis: np.ndarray
    """(3,) unit axis in the base frame at state 0 (ignored for fixed)."""
    pivot: np.ndarray | None
    """(3,) point on a rotational axis, base frame, metres; None otherwise."""
    motion: np.ndarray
    """(4, 4) true motion of the part from state 0 to state 1 in the base frame."""


def _concat(shapes: list) -> tuple[np.ndarray, np.ndarray]:
    vs, fs, off = [], [], 0
    for v, f in shapes:
        vs.append(v)
        fs.append(f + off)
        off += len(v)
    return np.concatenate(vs), np.concatenate(fs)


def _as_vf(geom) -> tuple[np.ndarray, np.ndarray]:
    if hasattr(geom, "faces"):
        return np.asarray(geom.vertices, np.float64), np.asarray(geom.faces, np.int64)
    return np.asarray(getattr(geom, "vertices", geom), np.float64).reshape(-1, 3), np.zeros((0, 3), np.int64)


def _cd(a: tuple, b: tuple, count: int, seed: int) -> float:
    return chamfer_distance(a if len(a[1]) else a[0], b if len(b[1]) else b[0], count=count, seed=seed)


def evaluate_recovery(result, truth: Mapping[str, GroundTruthJoint], state1: Mapping | None = None, *,
                      count: int = CHAMFER_SAMPLES, seed: int = 0) -> dict:
    """Per-joint and object metrics of a ``RecoveryResult`` against the true motions.

    A part the recovery attached to a moving part is scored with that part's joint (its motion
    relative to the base). ``truth`` maps child part names to ``GroundTruthJoint``; ``state1`` maps every part to its true
    geometry at state 1 (for the Chamfer distances; omitted → no CDs). Axis Ang is computed for every
    truly movable joint the recovery reports as movable, Axis Pos for revolute ones, Part Motion for
    every truly movable joint. Returns ``{"joints": [...], "cd_s", "cd_m", "cd_w"}`` (mm or None).
    """
    rows = []
    posed = result.graph.posed_vertices({j.name: j.q1 for j in result.graph.movable_joints})
    for rj in result.joints:
        gt = truth.get(rj.child)
        if gt is None:
            continue
        gt_type = JointType(gt.type)
        drv = result.driving(rj.child) if hasattr(result, "driving") else rj
        pred = joint_motion(drv.type, drv.axis, drv.pivot if drv.pivot is not None else np.zeros(3), drv.magnitude)
        centroid = result.graph.parts[rj.child].vertices.mean(axis=0)
        row = {"child": rj.child, "true_type": gt_type.value, "type": drv.type.value,
               "attached_to": None if drv is rj else drv.child,
               "type_ok": (drv.type is gt_type) or (drv.type.is_rotational and gt_type.is_rotational),
               "confidence": rj.confidence, "low_confidence": rj.low_confidence,
               "axis_ang": None, "axis_pos": None,
               "part_motion": part_motion_error(pred, gt.motion, gt_type, center=centroid),
               "motion_unit": "deg" if (gt_type.is_rotational or gt_type is JointType.FIXED) else "m"}
        if gt_type is not JointType.FIXED and drv.type is not JointType.FIXED:
            row["axis_ang"] = axis_angle_error(drv.axis, gt.axis)
            if gt_type.is_rotational and drv.type.is_rotational and gt.pivot is not None:
                row["axis_pos"] = axis_position_error(drv.axis, drv.pivot, gt.axis, gt.pivot)
        rows.append(row)
    out = {"joints": rows, "cd_s": None, "cd_m": None, "cd_w": None}
    if state1 is None:
        return out
    g = result.graph
    pred = {n: (posed[n], g.parts[n].faces) for n in g.parts}
    true = {n: _as_vf(state1[n]) for n in g.parts}
    static = [n for n in g.parts if n not in truth or JointType(truth[n].type) is JointType.FIXED]
    moving = [n for n in g.parts if n in truth and JointType(truth[n].type) is not JointType.FIXED]
    if static:
        out["cd_s"] = _cd(_concat([pred[n] for n in static]), _concat([true[n] for n in static]), count, seed)
    if moving:
        out["cd_m"] = float(np.mean([_cd(pred[n], true[n], count, seed) for n in moving]))
    out["cd_w"] = _cd(_concat(list(pred.values())), _concat(list(true.values())), count, seed)
    return out
