"""URDF → ArticulationGraph through yourdfpy, with safe XML parsing and confined mesh paths.

Conventions (DESIGN.md): the two observed states of a URDF joint are its lower and upper limits, the
rest configuration is 0 clamped into them, the base frame is the root link's frame (default frame
up +Z, front +X, REP-103). Visual geometry is used for parts (collision geometry where a link has no
visual). Fixed-joint children stay as fixed parts.
"""

from __future__ import annotations

import io
import math
import os
import re
import warnings
from pathlib import Path
from typing import Mapping

import numpy as np

from ..config import LIMITS
from ..errors import AssetError
from .graph import ArticulationGraph, Frame, Joint, JointType, Part
from .se3 import exp_se3

__all__ = ["load_urdf", "read_urdf_safely", "MeshResolver"]

_JOINT_TYPES = {
    "revolute": JointType.REVOLUTE,
    "continuous": JointType.CONTINUOUS,
    "prismatic": JointType.PRISMATIC,
    "fixed": JointType.FIXED,
}


def read_urdf_safely(path: Path) -> bytes:
    """The URDF bytes after checking that the XML declares no entities and references nothing external.

    Billion-laughs and XXE payloads fail here with an AssetError, before any XML library expands them.
    """
    import defusedxml.ElementTree as dET
    from defusedxml import DefusedXmlException

    try:
        size = path.stat().st_size
    except FileNotFoundError:
        raise AssetError(f"URDF file not found: {path}") from None
    if size > LIMITS.max_urdf_bytes:
        raise AssetError(f"URDF {path} is {size} bytes, above the limit of {LIMITS.max_urdf_bytes}")
    data = path.read_bytes()
    try:
        dET.fromstring(data, forbid_dtd=False, forbid_entities=True, forbid_external=True)
    except DefusedXmlException as exc:
        raise AssetError(f"URDF {path} uses XML entities or external references, which are refused: {exc!r}") from None
    except Exception as exc:  # xml.etree.ElementTree.ParseError and friends
        raise AssetError(f"URDF {path} is not well-formed XML: {exc}") from None
    return data


class MeshResolver:
    """Resolves URDF mesh filenames to files inside the asset's folder.

    Relative paths resolve against the URDF's folder; ``package://NAME/...`` through ``package_map``;
    absolute paths and paths escaping the folder (``../``, symlinks) are refused unless
    ``allow_outside=True``.
    """

    def __init__(self, root: Path, *, package_map: Mapping[str, str | os.PathLike] | None = None,
                 allow_outside: bool = False):
        self.root = root.resolve()
        self.package_map = {k: Path(v).resolve() for k, v in (package_map or {}).items()}
        self.allow_outside = allow_outside

    def __call__(self, filename: str) -> Path:
        if filename.startswith("package://"):
            rest = filename[len("package://"):]
            pkg, _, sub = rest.partition("/")
            if pkg not in self.package_map:
                raise AssetError(
                    f"mesh {filename!r} uses package {pkg!r}; pass a package map (--package {pkg}=DIR)"
                )
            base = self.package_map[pkg]
            path = (base / sub).resolve()
            confine = base
        else:
            if filename.startswith("file://"):
                filename = filename[len("file://"):]
            p = Path(filename)
            if p.is_absolute() and not self.allow_outside:
                raise AssetError(f"mesh path {filename!r} is absolute; refused (allow_outside=True to permit)")
            path = (self.root / p).resolve()
            confine = self.root
        if not self.allow_outside and confine not in path.parents and path != confine:
            raise AssetError(f"mesh path {filename!r} escapes the asset folder; refused (allow_outside=True to permit)")
        if not path.is_file():
            raise AssetError(f"mesh file not found: {filename!r} (looked for {path})")
        return path


def _load_mesh_file(path: Path, scale) -> tuple[np.ndarray, np.ndarray]:
    import trimesh

    try:
        loaded = trimesh.load(str(path), force="mesh", process=False)
    except Exception as exc:
        raise AssetError(f"cannot read mesh {path.name}: {exc}") from None
    if isinstance(loaded, trimesh.Scene):  # an empty scene comes back as a Scene even with force="mesh"
        if not loaded.geometry:
            return np.zeros((0, 3)), np.zeros((0, 3), np.int64)
        loaded = loaded.to_mesh()
    v = np.asarray(loaded.vertices, dtype=np.float64)
    f = np.asarray(loaded.faces, dtype=np.int64)
    if len(v) > LIMITS.max_mesh_vertices or len(f) > LIMITS.max_mesh_faces:
        raise AssetError(f"mesh {path.name} has {len(v)} vertices / {len(f)} faces, above the limits")
    if not np.all(np.isfinite(v)):
        raise AssetError(f"mesh {path.name} has non-finite vertex coordinates")
    if scale is not None:
        sc = np.asarray(scale, dtype=np.float64).reshape(-1)
        if sc.size not in (1, 3) or not np.all(np.isfinite(sc)) or np.any(sc == 0):
            raise AssetError(f"mesh {path.name}: scale must be one or three finite non-zero numbers, got {sc.tolist()}")
        v = v * (sc if sc.size == 3 else sc[0])
    return v, f


def _positive(values, what: str) -> np.ndarray:
    try:
        arr = np.asarray(values, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise AssetError(f"{what} must be numbers, got {values!r}") from None
    if arr.size == 0 or not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise AssetError(f"{what} must be finite and positive, got {arr.tolist()}")
    return arr


def _primitive(geometry) -> tuple[np.ndarray, np.ndarray] | None:
    import trimesh

    if geometry.box is not None:
        size = _positive(geometry.box.size, "box size")
        if size.shape != (3,):
            raise AssetError(f"box size needs three values, got {size.tolist()}")
        m = trimesh.creation.box(extents=size)
    elif geometry.cylinder is not None:
        r = _positive(geometry.cylinder.radius, "cylinder radius")[0]
        h = _positive(geometry.cylinder.length, "cylinder length")[0]
        m = trimesh.creation.cylinder(radius=float(r), height=float(h), sections=32)
    elif geometry.sphere is not None:
        r = _positive(geometry.sphere.radius, "sphere radius")[0]
        m = trimesh.creation.icosphere(subdivisions=2, radius=float(r))
    else:
        return None
    return np.asarray(m.vertices, np.float64), np.asarray(m.faces, np.int64)


def _link_mesh(link, resolver: MeshResolver) -> tuple[np.ndarray, np.ndarray]:
    elements = list(link.visuals) or list(link.collisions)
    vs, fs, off = [], [], 0
    for el in elements:
        g = el.geometry
        if g is None:
            continue
        if g.mesh is not None:
            v, f = _load_mesh_file(resolver(g.mesh.filename), g.mesh.scale)
        else:
            prim = _primitive(g)
            if prim is None:
                continue
            v, f = prim
        origin = np.eye(4) if el.origin is None else np.asarray(el.origin, dtype=np.float64)
        if not np.all(np.isfinite(origin)):
            raise AssetError(f"link {link.name!r} has a non-finite visual origin")
        vs.append(v @ origin[:3, :3].T + origin[:3, 3])
        fs.append(f + off)
        off += len(v)
    if not vs:
        return np.zeros((0, 3)), np.zeros((0, 3), np.int64)
    return np.concatenate(vs), np.concatenate(fs)


def _joint_from_urdf(j) -> Joint:
    jtype = _JOINT_TYPES.get(j.type)
    if jtype is None:
        raise AssetError(f"joint {j.name!r}: type {j.type!r} is not supported (revolute, continuous, prismatic, fixed)")
    origin = np.eye(4) if j.origin is None else np.asarray(j.origin, dtype=np.float64)
    if not np.all(np.isfinite(origin)):
        raise AssetError(f"joint {j.name!r}: origin has non-finite values")
    axis = np.array([1.0, 0.0, 0.0]) if j.axis is None else np.asarray(j.axis, dtype=np.float64)
    if axis.shape != (3,):
        raise AssetError(f"joint {j.name!r}: axis must have three components, got {axis.tolist()}")
    n = float(np.linalg.norm(axis))
    if jtype is not JointType.FIXED and (not math.isfinite(n) or n < 1e-9):
        raise AssetError(f"joint {j.name!r}: axis {axis.tolist()} is zero-length or non-finite")
    if jtype is not JointType.FIXED and abs(n - 1.0) > 1e-6:
        # The URDF spec asks for a unit axis; Newton and MuJoCo normalise it, so do we.
        warnings.warn(f"joint {j.name!r}: axis {axis.tolist()} is not unit length; normalised", stacklevel=3)
    axis = axis / n if n > 0 else axis
    lim = j.limit
    lower = None if lim is None or lim.lower is None else float(lim.lower)
    upper = None if lim is None or lim.upper is None else float(lim.upper)
    for name, value in (("lower", lower), ("upper", upper)):
        if value is not None and not math.isfinite(value):
            raise AssetError(f"joint {j.name!r}: limit {name} is not finite")
    if jtype is JointType.REVOLUTE and (lower is None or upper is None):
        warnings.warn(f"joint {j.name!r} is revolute without limits; treated as continuous", stacklevel=3)
        jtype = JointType.CONTINUOUS
    if jtype is JointType.PRISMATIC and (lower is None or upper is None):
        raise AssetError(f"joint {j.name!r}: prismatic joint needs <limit lower upper>")
    if jtype is JointType.CONTINUOUS and (lower is None or upper is None):
        lower = upper = None
    if lower is not None and upper is not None and lower > upper:
        raise AssetError(f"joint {j.name!r}: limit lower {lower} is above upper {upper}")
    if jtype in (JointType.REVOLUTE, JointType.PRISMATIC) and abs(upper - lower) < 1e-12:
        warnings.warn(f"joint {j.name!r} has a zero-length range [{lower}, {upper}]; treated as fixed", stacklevel=3)
        origin = origin @ (exp_se3(np.r_[np.zeros(3), axis], lower) if jtype is JointType.REVOLUTE
                           else exp_se3(np.r_[axis, np.zeros(3)], lower))
        jtype = JointType.FIXED
    r, p = origin[:3, :3], origin[:3, 3]
    u = r @ axis
    if jtype.is_rotational:
        twist = np.concatenate([np.cross(p, u), u])  # (−u × p, u)
    elif jtype is JointType.PRISMATIC:
        twist = np.concatenate([u, np.zeros(3)])
    else:
        twist = np.zeros(6)
    if jtype is JointType.CONTINUOUS:
        q0, q1 = (0.0, 2.0 * math.pi) if lower is None else (lower, upper)
    elif jtype is JointType.FIXED:
        q0 = q1 = 0.0
    else:
        q0, q1 = lower, upper
    rest = 0.0 if lower is None else min(max(0.0, lower), upper)
    j0 = exp_se3(twist, q0) @ origin if jtype is not JointType.FIXED else origin
    effort = None if lim is None or lim.effort is None else float(lim.effort)
    velocity = None if lim is None or lim.velocity is None else float(lim.velocity)
    return Joint(name=j.name, type=jtype, parent=j.parent, child=j.child, twist=twist, J0=j0, q0=q0, q1=q1,
                 lower=lower, upper=upper, rest=rest, effort=effort, velocity=velocity)


def load_urdf(path: str | os.PathLike, *, up=None, front=None, package_map=None,
              allow_outside: bool = False) -> tuple[ArticulationGraph, str]:
    """Load a URDF file into an ArticulationGraph; returns the graph and the robot name."""
    import yourdfpy

    path = Path(path)
    data = read_urdf_safely(path)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            urdf = yourdfpy.URDF.load(io.BytesIO(data), build_scene_graph=False, load_meshes=False,
                                      build_collision_scene_graph=False, load_collision_meshes=False)
    except AssetError:
        raise
    except Exception as exc:
        raise AssetError(f"URDF {path} could not be parsed: {exc}") from None
    robot = urdf.robot
    names = [lk.name for lk in robot.links]
    seen = set()
    for n in names:
        if n in seen:
            raise AssetError(f"URDF {path}: duplicate link name {n!r}")
        seen.add(n)
    if len(names) > LIMITS.max_parts:
        raise AssetError(f"URDF {path} has {len(names)} links, above the limit of {LIMITS.max_parts}")
    if not names:
        raise AssetError(f"URDF {path} has no links")
    resolver = MeshResolver(path.parent, package_map=package_map, allow_outside=allow_outside)
    parts = []
    for lk in robot.links:
        v, f = _link_mesh(lk, resolver)
        parts.append(Part(name=lk.name, vertices=v, faces=f))
    joints = []
    for j in robot.joints:
        for end, kind in ((j.parent, "parent"), (j.child, "child")):
            if end not in seen:
                raise AssetError(f"URDF {path}: joint {j.name!r} has missing {kind} link {end!r}")
        joints.append(_joint_from_urdf(j))
    annotations = _read_annotations(data)
    file_frame = annotations.get("frame", {})
    frame = Frame(up=up if up is not None else file_frame.get("up", "+z"),
                  front=front if front is not None else file_frame.get("front", "+x"))
    graph = ArticulationGraph(parts, joints, frame=frame)
    _apply_annotations(graph, annotations)
    return graph, robot.name


_NS = "{https://github.com/artlang-warp/artlang_warp/ns/1}"


def _read_annotations(data: bytes) -> dict:
    """The ``artlang:`` elements of a URDF this package exported (labels, observed states, frame, state)."""
    import defusedxml.ElementTree as dET

    root = dET.fromstring(data, forbid_dtd=False, forbid_entities=True, forbid_external=True)
    out: dict = {"links": {}, "joints": {}}
    for link in root.findall("link"):
        el = link.find(f"{_NS}part")
        if el is not None:
            out["links"][link.get("name")] = dict(el.attrib)
    for joint in root.findall("joint"):
        el = joint.find(f"{_NS}joint")
        if el is not None:
            out["joints"][joint.get("name")] = dict(el.attrib)
    fr = root.find(f"{_NS}frame")
    if fr is not None:
        out["frame"] = {k: v for k, v in fr.attrib.items() if k in ("up", "front")}
    st = root.find(f"{_NS}state")
    if st is not None:
        out["state"] = {q.get("joint"): float(q.get("value")) for q in st.findall(f"{_NS}q")}
    return out


_INT = re.compile(r"[-+]?[0-9]+")
_REAL = re.compile(r"[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?")


def _attribute_value(text: str):
    """Undo the exporter's scalar encoding of attributes: "true"/"false" → bool, numbers → int/float."""
    if text in ("true", "false"):
        return text == "true"
    if _INT.fullmatch(text):
        return int(text)
    if _REAL.fullmatch(text):
        return float(text)
    return text


def _apply_annotations(graph: ArticulationGraph, ann: dict) -> None:
    reserved = {"label", "raw_label", "source_name"}
    for name, attrs in ann["links"].items():
        part = graph.parts.get(name)
        if part is None:
            continue
        part.label = attrs.get("label", part.label)
        part.raw_label = attrs.get("raw_label", part.raw_label)
        part.attributes.update({k: _attribute_value(v) for k, v in attrs.items() if k not in reserved})
    for j in graph.joints:
        attrs = ann["joints"].get(j.name)
        if not attrs or not j.movable:
            continue
        try:
            q0, q1 = float(attrs.get("q0", j.q0)), float(attrs.get("q1", j.q1))
            rest = float(attrs.get("rest", j.rest))
        except ValueError:
            raise AssetError(f"joint {j.name!r}: artlang:joint q0/q1/rest must be numbers") from None
        if all(map(math.isfinite, (q0, q1, rest))) and j.contains(q0) and j.contains(q1) and j.contains(rest):
            # Keep J(q) unchanged while moving the reference coordinate from the lower limit to q0.
            j.J0 = exp_se3(j.twist, q0 - j.q0) @ j.J0
            j.q0, j.q1, j.rest = q0, q1, rest
        if "confidence" in attrs:
            j.confidence = float(attrs["confidence"])
        j.attributes.update({k: _attribute_value(v) for k, v in attrs.items()
                             if k not in {"q0", "q1", "rest", "confidence", "source_name"}})
        j.attributes["source_name"] = attrs.get("source_name", j.name)
    if "state" in ann:
        graph.recorded_state = ann["state"]
