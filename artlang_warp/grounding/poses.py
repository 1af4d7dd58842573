"""Amounts a hinged part's geometry turns into angles, for Eq. typed_target: a pose the command names
("open the lid until it is upright", "set the screen upright"), the joint value at which the part
stands that way, as an absolute target; and a distance ("open the door 3 inches"), the travel of the
part's farthest point along its arc."""

from __future__ import annotations

import math
import weakref

import numpy as np

from ..actuation.targets import format_value
from ..asset.graph import ArticulationGraph, Joint, JointType

__all__ = ["upright_angle", "swing_radius", "takes_distance", "distance_as_angle", "LEVEL_HINGE", "UPRIGHT_SLACK",
           "MIN_SWING"]

LEVEL_HINGE = 0.5
"""A hinge tips its part up only when the up axis, taken across the hinge, keeps at least this much
of its length (hinge within 60° of level); about an upright hinge a door stands the same at every angle."""

UPRIGHT_SLACK = math.radians(10.0)
"""A part whose range stops at most this short of upright ("put the seat upright" on a seat that
leans back at 88°) goes to that end of its range, and the result says how far short it stays."""

MIN_SWING = 0.05
"""A hinged part whose farthest point lies at least this far (m) from its hinge (a door, a lid, a
screen; not a knob) takes a distance as that point's travel ("open the door an inch")."""

_FLAT = 0.8
"""Smaller over larger spread of the part across its hinge above which it has no long direction (a
block), and its offset from the hinge stands for it."""


def _long_direction(points: np.ndarray, a: np.ndarray, pivot: np.ndarray) -> tuple[np.ndarray | None, bool]:
    """The part's long direction across hinge axis ``a``: the principal direction of its vertices in
    the plane normal to ``a`` (either way along it: True), or, for a part with no long direction, the
    offset from the hinge to its centroid (False). (None, False) when neither exists."""
    centre = points.mean(0)
    e1 = np.cross(a, [1.0, 0.0, 0.0])
    if np.linalg.norm(e1) < 0.1:
        e1 = np.cross(a, [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(a, e1)
    if len(points) >= 3:
        flat = np.stack([(points - centre) @ e1, (points - centre) @ e2], axis=1)
        vals, vecs = np.linalg.eigh(np.cov(flat.T))
        if vals[1] > 1e-12 and vals[0] / vals[1] < _FLAT:
            return vecs[0, 1] * e1 + vecs[1, 1] * e2, True
    offset = centre - pivot
    offset = offset - (offset @ a) * a
    return (offset / np.linalg.norm(offset), False) if np.linalg.norm(offset) > 1e-9 else (None, False)


def upright_angle(graph: ArticulationGraph, joint: Joint, state: dict[str, float],
                  up: np.ndarray) -> tuple[float | None, str | None]:
    """The value of revolute ``joint`` at which its part stands upright: its long direction across
    the hinge (``_long_direction``) v⊥ lies along ``up``. From the configuration ``state``, turning
    the part by θ about the hinge axis a (right-handed, as the joint turns) takes v⊥ to up⊥,
    θ = atan2(a · (v⊥ × up⊥), v⊥ · up⊥), so q* = q + θ (or q + θ + π: a long direction has two
    ends) modulo a full turn, the one in the joint's range nearest q; a range that stops within
    ``UPRIGHT_SLACK`` of it ends the motion.

    Returns (q*, note) with a note when the part stops short, or (None, why it has no upright angle).
    """
    if joint.type is not JointType.REVOLUTE:
        return None, ("it slides, so it has no upright angle" if joint.type is JointType.PRISMATIC
                      else "it turns without end, so it has no upright angle")
    tf = graph.fk(state)
    axis, pivot = graph.joint_world(joint, state, tf)
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    up = np.asarray(up, float)
    up_x = up - (up @ a) * a
    if np.linalg.norm(up_x) < LEVEL_HINGE:
        return None, "it swings on an upright hinge, so it stands the same way at every angle"
    here = tf[joint.child]
    points = graph.parts[joint.child].vertices @ here[:3, :3].T + here[:3, 3]
    if len(points) == 0:
        return None, "it has no geometry to stand upright"
    v_x, either_way = _long_direction(points, a, np.asarray(pivot, float))
    if v_x is None:
        return None, "its centroid lies on its hinge, so it has no upright angle"
    theta = math.atan2(float(a @ np.cross(v_x, up_x)), float(v_x @ up_x))
    q_now = float(state.get(joint.name, joint.rest))
    lo = -math.inf if joint.lower is None else joint.lower
    hi = math.inf if joint.upper is None else joint.upper
    turns = (theta, theta + math.pi) if either_way else (theta,)
    options = [q_now + t + k * 2.0 * math.pi for t in turns for k in (-1, 0, 1)]
    inside = [o for o in options if lo - 1e-9 <= o <= hi + 1e-9]
    if inside:
        return min(inside, key=lambda o: abs(o - q_now)), None
    best = min(options, key=lambda o: min(abs(o - lo), abs(o - hi)))
    end = lo if abs(best - lo) < abs(best - hi) else hi
    if abs(best - end) <= UPRIGHT_SLACK:
        short = math.degrees(abs(best - end))
        return end, (f"it stops {short:.0f}° short of upright" if short >= 0.5 else None)
    return best, None


_RADII: "weakref.WeakKeyDictionary[ArticulationGraph, dict[str, float]]" = weakref.WeakKeyDictionary()


def swing_radius(graph: ArticulationGraph, joint: Joint) -> float:
    """Distance (m) from the axis of revolute ``joint`` to the farthest vertex of its child part and
    the parts fixed to it (a door's free edge or its handle). The same at every configuration: the
    subtree turns about that axis, so it is measured in the parent's frame at q0 (once per graph and
    joint)."""
    known = _RADII.setdefault(graph, {})
    if joint.name not in known:
        known[joint.name] = _farthest(graph, joint)
    return known[joint.name]


def _farthest(graph: ArticulationGraph, joint: Joint) -> float:
    a, point = joint.axis_in_parent()
    if point is None:
        return 0.0
    a = np.asarray(a, float) / np.linalg.norm(a)
    far = 0.0
    stack = [(joint.child, joint.transform(joint.q0))]
    while stack:
        name, tf = stack.pop()
        v = graph.parts[name].vertices
        if len(v):
            off = v @ tf[:3, :3].T + tf[:3, 3] - point
            off = off - np.outer(off @ a, a)
            far = max(far, float(np.sqrt(np.max(np.einsum("ij,ij->i", off, off)))))
        stack.extend((c.child, tf @ c.J0) for c in graph.joints if c.parent == name and c.type is JointType.FIXED)
    return far


def takes_distance(graph: ArticulationGraph, joint: Joint) -> bool:
    """Whether a distance said for ``joint``'s part can be the travel of its edge: a revolute joint
    whose part swings at least ``MIN_SWING`` from the hinge (a door, not a knob)."""
    return joint.type is JointType.REVOLUTE and swing_radius(graph, joint) >= MIN_SWING


def distance_as_angle(graph: ArticulationGraph, joint: Joint, distance: float) -> tuple[float | None, str]:
    """A distance said for a hinged part ("open the door 3 inches") as the angle θ = s / r through
    which its farthest point, r = ``swing_radius`` from the hinge, travels s along its arc (for the
    small openings people measure this way, the gap at its edge). Returns (θ, a note saying so), or
    (None, why not): a part that slides, turns without end, or is too small to swing (a knob)."""
    if joint.type is not JointType.REVOLUTE:
        return None, ("it slides, so an angle does not apply" if joint.type is JointType.PRISMATIC
                      else "it turns without end, so a distance does not apply")
    if not takes_distance(graph, joint):
        return None, "it rotates, so a distance does not apply"
    r = swing_radius(graph, joint)
    theta = distance / r
    return theta, (f"{format_value(distance, 'm')} at its edge, {format_value(r, 'm')} from the hinge, "
                   f"is {format_value(theta, 'rad')}")
