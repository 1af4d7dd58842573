"""The semantic-kinematic articulation graph (Eq. asset_graph): parts, joints, frames, FK.

Everything is float64 NumPy: this is the reference the Warp skinning kernel is tested against.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum
from typing import Iterable, Mapping

import numpy as np

from ..errors import AssetError
from .se3 import exp_se3, twist_axis_point

__all__ = ["JointType", "Part", "Joint", "Frame", "ArticulationGraph", "parse_axis", "axis_name"]


class JointType(str, Enum):
    """Kinds of joint; values are the URDF type names."""

    REVOLUTE = "revolute"
    PRISMATIC = "prismatic"
    CONTINUOUS = "continuous"
    FIXED = "fixed"

    @property
    def is_rotational(self) -> bool:
        return self in (JointType.REVOLUTE, JointType.CONTINUOUS)

    @property
    def unit(self) -> str | None:
        """SI unit of the joint coordinate: "rad", "m", or None for fixed joints."""
        if self is JointType.FIXED:
            return None
        return "rad" if self.is_rotational else "m"


_AXES = {"+x": (1, 0, 0), "-x": (-1, 0, 0), "+y": (0, 1, 0), "-y": (0, -1, 0), "+z": (0, 0, 1), "-z": (0, 0, -1)}


def parse_axis(text: str | Iterable[float]) -> np.ndarray:
    """A signed axis name ("+z", "-x", "z", "−y") or a 3-vector to a unit float64 vector."""
    if isinstance(text, str):
        key = text.strip().lower().replace("\u2212", "-")
        if key in ("x", "y", "z"):
            key = "+" + key
        if key not in _AXES:
            raise AssetError(f"axis must be one of +x -x +y -y +z -z, got {text!r}")
        return np.array(_AXES[key], dtype=np.float64)
    v = np.asarray(list(text), dtype=np.float64)
    n = float(np.linalg.norm(v)) if v.shape == (3,) else 0.0
    if not np.isfinite(n) or n < 1e-9:
        raise AssetError(f"axis must be a non-zero finite 3-vector, got {text!r}")
    return v / n


def axis_name(v: np.ndarray) -> str:
    """The signed axis name of a unit vector that is (close to) a coordinate axis, else "x,y,z"."""
    v = np.asarray(v, dtype=np.float64)
    i = int(np.argmax(np.abs(v)))
    if abs(abs(v[i]) - 1.0) < 1e-6:
        return ("+" if v[i] > 0 else "-") + "xyz"[i]
    return ",".join(f"{c:.6g}" for c in v)


def _cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a × b for two 3-vectors (``np.cross`` costs tens of microseconds; grounding calls this often)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


@dataclass
class Frame:
    """The canonical frame of an asset, in its base frame: which way is up and which way the front faces.

    The default viewer stands in front of the object looking at it, i.e. looking along −front, so
    the viewer's right is (−front) × up = up × front, and the object's own right (the mirror image:
    "its right") is front × up. With REP-103 (up +Z, front +X) the viewer's right is +Y.
    """

    up: np.ndarray
    """(3,) float64 unit vector, the object's up direction in the base frame."""
    front: np.ndarray
    """(3,) float64 unit vector, the direction the object's front faces, in the base frame."""

    def __post_init__(self) -> None:
        self.up = parse_axis(self.up) if isinstance(self.up, str) else np.asarray(self.up, np.float64)
        self.front = parse_axis(self.front) if isinstance(self.front, str) else np.asarray(self.front, np.float64)
        if abs(float(np.dot(self.up, self.front))) > 1e-6:
            raise AssetError(f"frame up {axis_name(self.up)} and front {axis_name(self.front)} must be perpendicular")

    @property
    def viewer_right(self) -> np.ndarray:
        """(3,) the viewer's right, standing in front of the object and looking at it: up × front."""
        return _cross3(self.up, self.front)

    @property
    def object_right(self) -> np.ndarray:
        """(3,) the object's own right ("its right"), the mirror of the viewer's: front × up."""
        return _cross3(self.front, self.up)

    def to_json(self) -> dict:
        return {"up": axis_name(self.up), "front": axis_name(self.front)}


@dataclass
class Part:
    """A rigid part: a mesh in its own link frame plus its language label."""

    name: str
    """Unique part (URDF link) name."""
    vertices: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    """(V, 3) float64 vertex positions in the part's link frame, metres."""
    faces: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), dtype=np.int64))
    """(F, 3) int64 triangle vertex indices, counter-clockwise seen from outside."""
    label: str | None = None
    """Language label normalised for grounding ("door", "left door"), or None when unnamed."""
    raw_label: str | None = None
    """The label as the source gave it ("rotation_door"), kept for provenance."""
    attributes: dict = field(default_factory=dict)
    """Free-form extra language data (fine-grained phrase, colour, material...)."""

    def __post_init__(self) -> None:
        self.vertices = np.ascontiguousarray(np.asarray(self.vertices, dtype=np.float64).reshape(-1, 3))
        self.faces = np.ascontiguousarray(np.asarray(self.faces, dtype=np.int64).reshape(-1, 3))

    @property
    def surface_area(self) -> float:
        """Total triangle area in m²."""
        if len(self.faces) == 0:
            return 0.0
        v = self.vertices[self.faces]
        return float(0.5 * np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1).sum())

    @property
    def has_geometry(self) -> bool:
        return len(self.faces) > 0


@dataclass
class Joint:
    """A joint e = (parent, child) with its unit twist and observed states (Eqs. asset_graph, joint_transform).

    The child's link frame in the parent's link frame is J_e(q) = exp((q − q0) ξ̂) J_e(0).
    """

    name: str
    """Unique joint name."""
    type: JointType
    """Joint kind."""
    parent: str
    """Parent part name."""
    child: str
    """Child part name."""
    twist: np.ndarray
    """(6,) float64 unit twist ξ = (v, ω) in the parent link frame: (−u×p, u) revolute, (u, 0) prismatic,
    zeros for a fixed joint."""
    J0: np.ndarray
    """(4, 4) float64 parent-to-child transform at the first observed coordinate q0."""
    q0: float = 0.0
    """Joint coordinate at the first observed state (rad or m)."""
    q1: float = 0.0
    """Joint coordinate at the second observed state (rad or m)."""
    lower: float | None = None
    """Lower end of the supported interval (rad or m); None when unlimited (continuous)."""
    upper: float | None = None
    """Upper end of the supported interval (rad or m); None when unlimited (continuous)."""
    rest: float = 0.0
    """Rest configuration: the URDF's 0 clamped into [lower, upper]."""
    effort: float | None = None
    """Effort limit from the source (N or N·m), when given."""
    velocity: float | None = None
    """Velocity limit from the source (m/s or rad/s), when given."""
    confidence: float | None = None
    """Confidence of a recovered joint in [0, 1]; None for authored joints."""
    attributes: dict = field(default_factory=dict)
    """Free-form extra data (open_state, recovery diagnostics...)."""

    def __post_init__(self) -> None:
        self.type = JointType(self.type)
        self.twist = np.asarray(self.twist, dtype=np.float64).reshape(6)
        self.J0 = np.asarray(self.J0, dtype=np.float64).reshape(4, 4)
        for name in ("q0", "q1", "rest"):
            setattr(self, name, float(getattr(self, name)))
        if self.type is JointType.FIXED:
            self.twist = np.zeros(6)

    @property
    def movable(self) -> bool:
        return self.type is not JointType.FIXED

    @property
    def unit(self) -> str | None:
        return self.type.unit

    def transform(self, q: float) -> np.ndarray:
        """J_e(q) = exp((q − q0) ξ̂) J_e(0) (Eq. joint_transform); q is ignored for fixed joints."""
        if self.type is JointType.FIXED:
            return self.J0.copy()
        return exp_se3(self.twist, float(q) - self.q0) @ self.J0

    def normalized(self, q: float) -> float:
        """The paper's normalized coordinate: 0 at the first observed state, 1 at the second."""
        span = self.q1 - self.q0
        return (float(q) - self.q0) / span if abs(span) > 1e-12 else 0.0

    def from_normalized(self, s: float) -> float:
        """q(s) = q(0) + s (q(1) − q(0)) (Eq. linear_fraction)."""
        return self.q0 + float(s) * (self.q1 - self.q0)

    @property
    def magnitude(self) -> float:
        """Physical magnitude |q(1) − q(0)| of the observed motion (rad or m)."""
        return abs(self.q1 - self.q0)

    def contains(self, q: float, *, tol: float = 1e-9) -> bool:
        """Whether q lies inside the supported interval (always true for an unlimited joint)."""
        lo = -math.inf if self.lower is None else self.lower
        hi = math.inf if self.upper is None else self.upper
        return lo - tol <= q <= hi + tol

    def axis_in_parent(self) -> tuple[np.ndarray, np.ndarray | None]:
        """Unit axis direction and a point on the axis (revolute; None for prismatic) in the parent frame."""
        return twist_axis_point(self.twist)


class ArticulationGraph:
    """A tree of parts joined by joints, rooted at the static base (Eq. asset_graph)."""

    def __init__(self, parts: Iterable[Part], joints: Iterable[Joint], *, frame: Frame, root: str | None = None):
        self.parts: dict[str, Part] = {}
        for p in parts:
            if p.name in self.parts:
                raise AssetError(f"duplicate part name {p.name!r}")
            self.parts[p.name] = p
        joints = list(joints)
        names = [j.name for j in joints]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise AssetError(f"duplicate joint name {sorted(dup)[0]!r}")
        self.frame = frame
        self.joints = self._topological(joints, root)
        self.root = root if root is not None else self._find_root(joints)
        self._child_joint = {j.child: j for j in self.joints}

    def _find_root(self, joints: list[Joint]) -> str:
        children = {j.child for j in joints}
        roots = [n for n in self.parts if n not in children]
        if len(roots) != 1:
            raise AssetError(f"articulation must have exactly one root part, found {len(roots)}: {roots[:5]}")
        return roots[0]

    def _topological(self, joints: list[Joint], root: str | None) -> list[Joint]:
        for j in joints:
            for end in (j.parent, j.child):
                if end not in self.parts:
                    raise AssetError(f"joint {j.name!r} refers to unknown part {end!r}")
            if not np.all(np.isfinite(j.twist)) or not np.all(np.isfinite(j.J0)):
                raise AssetError(f"joint {j.name!r} has a non-finite axis or origin")
        by_child: dict[str, Joint] = {}
        for j in joints:
            if j.child in by_child:
                raise AssetError(f"part {j.child!r} has two parent joints ({by_child[j.child].name!r}, {j.name!r})")
            by_child[j.child] = j
        root = root if root is not None else self._find_root(joints)
        order, seen, frontier = [], {root}, [root]
        kids: dict[str, list[Joint]] = {}
        for j in joints:
            kids.setdefault(j.parent, []).append(j)
        while frontier:
            nxt = []
            for p in frontier:
                for j in kids.get(p, []):
                    if j.child in seen:
                        raise AssetError(f"joint cycle through part {j.child!r}")
                    seen.add(j.child)
                    order.append(j)
                    nxt.append(j.child)
            frontier = nxt
        if len(order) != len(joints):
            stuck = sorted({j.name for j in joints} - {j.name for j in order})
            raise AssetError(f"joint cycle or disconnected joints: {stuck[:5]}")
        unreached = [n for n in self.parts if n not in seen]
        if unreached:
            raise AssetError(f"parts not connected to the root {root!r}: {unreached[:5]}")
        return order

    # ----------------------------------------------------------------- queries
    @property
    def part_names(self) -> list[str]:
        return list(self.parts)

    @property
    def part_count(self) -> int:
        return len(self.parts)

    def joint(self, name: str) -> Joint:
        for j in self.joints:
            if j.name == name:
                return j
        raise AssetError(f"no joint named {name!r}; joints: {[j.name for j in self.joints]}")

    def parent_joint(self, part: str) -> Joint | None:
        """The joint whose child is ``part`` (None for the root)."""
        return self._child_joint.get(part)

    @property
    def movable_joints(self) -> list[Joint]:
        return [j for j in self.joints if j.movable]

    def driving_joint(self, part: str) -> Joint | None:
        """The nearest movable joint on the path from ``part`` to the root (a handle on a door → the hinge)."""
        j = self._child_joint.get(part)
        while j is not None:
            if j.movable:
                return j
            j = self._child_joint.get(j.parent)
        return None

    def is_movable(self, part: str) -> bool:
        return self.driving_joint(part) is not None

    def path_to_root(self, part: str) -> list[str]:
        out = [part]
        j = self._child_joint.get(part)
        while j is not None:
            out.append(j.parent)
            j = self._child_joint.get(j.parent)
        return out

    def graph_distance(self, a: str, b: str) -> int:
        """Number of joints on the tree path between two parts."""
        pa, pb = self.path_to_root(a), self.path_to_root(b)
        common = set(pa) & set(pb)
        da = next(i for i, n in enumerate(pa) if n in common)
        lca = pa[da]
        return da + pb.index(lca)

    def rest_configuration(self) -> dict[str, float]:
        return {j.name: j.rest for j in self.movable_joints}

    def configuration(self, values: Mapping[str, float] | None = None) -> dict[str, float]:
        """A full configuration: the rest values overridden by ``values`` (validated names, finite)."""
        q = self.rest_configuration()
        for name, v in (values or {}).items():
            j = self.joint(name)
            if not j.movable:
                raise AssetError(f"joint {name!r} is fixed and has no coordinate")
            v = float(v)
            if not math.isfinite(v):
                raise AssetError(f"joint {name!r}: value must be finite, got {v}")
            q[name] = v
        return q

    # ------------------------------------------------------------------- FK
    def fk(self, values: Mapping[str, float] | None = None) -> dict[str, np.ndarray]:
        """World (base-frame) transform T_k of every part's link frame (Eq. forward_kinematics)."""
        q = self.configuration(values)
        out = {self.root: np.eye(4)}
        for j in self.joints:
            out[j.child] = out[j.parent] @ j.transform(q.get(j.name, 0.0))
        return out

    def posed_vertices(self, values: Mapping[str, float] | None = None) -> dict[str, np.ndarray]:
        """Every part's vertices in the base frame at a configuration (Eq. point_kinematic_map)."""
        tf = self.fk(values)
        return {n: p.vertices @ tf[n][:3, :3].T + tf[n][:3, 3] for n, p in self.parts.items()}

    def posed_mesh(self, values: Mapping[str, float] | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The whole asset as one mesh in the base frame: (vertices, faces, per-face part index)."""
        posed = self.posed_vertices(values)
        vs, fs, ids, off = [], [], [], 0
        for k, (n, p) in enumerate(self.parts.items()):
            vs.append(posed[n])
            fs.append(p.faces + off)
            ids.append(np.full(len(p.faces), k, dtype=np.int32))
            off += len(p.vertices)
        if not vs:
            return np.zeros((0, 3)), np.zeros((0, 3), np.int64), np.zeros(0, np.int32)
        return np.concatenate(vs), np.concatenate(fs), np.concatenate(ids)

    def joint_world(self, joint: Joint | str, values: Mapping[str, float] | None = None,
                    tf: Mapping[str, np.ndarray] | None = None):
        """Axis direction and pivot (None for prismatic) of a joint in the base frame at a configuration;
        ``tf`` is ``fk(values)`` where the caller has it already."""
        j = self.joint(joint) if isinstance(joint, str) else joint
        tf = (self.fk(values) if tf is None else tf)[j.parent]
        axis, point = j.axis_in_parent()
        axis_w = tf[:3, :3] @ axis
        point_w = None if point is None or not j.type.is_rotational else tf[:3, :3] @ point + tf[:3, 3]
        return axis_w, point_w

    def kinematic_arrays(self) -> dict[str, np.ndarray]:
        """Per-part arrays for the skinning kernel, parts in topological order (root first).

        Returns parents (K,) int32 (−1 for the root), twists (K, 6), J0 (K, 4, 4), q0 (K,), the part
        names in that order and, per part, the name of its joint ("" for the root).
        """
        order = [self.root] + [j.child for j in self.joints]
        index = {n: i for i, n in enumerate(order)}
        k = len(order)
        parents = np.full(k, -1, dtype=np.int32)
        twists = np.zeros((k, 6))
        j0 = np.tile(np.eye(4), (k, 1, 1))
        q0 = np.zeros(k)
        joint_names = [""] * k
        for j in self.joints:
            i = index[j.child]
            parents[i] = index[j.parent]
            twists[i] = j.twist
            j0[i] = j.J0
            q0[i] = j.q0
            joint_names[i] = j.name
        return {"parents": parents, "twists": twists, "J0": j0, "q0": q0, "order": order, "joints": joint_names}
