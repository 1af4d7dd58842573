"""What both exporters share: export link names, export link frames, mass properties.

URDF and USD rotate a joint about the origin of its joint frame, which URDF makes the child link's
frame. Our link frames need not sit on the joint axis, so each part gets an export frame E_k: its
link frame at the all-zero configuration, moved (for rotational joints) to the point of the axis
nearest the link origin. Meshes are re-expressed in E_k; joint origins are E_parent⁻¹ E_k.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..asset.graph import ArticulationGraph
from ..asset.labels import sanitize_name
from ..asset.se3 import transform_inverse

__all__ = ["ExportLayout", "export_layout", "mass_properties", "DEFAULT_DENSITY"]

DEFAULT_DENSITY = 500.0
"""kg/m³ used for parts without authored mass: between wood (~600) and hollow furniture panels."""


@dataclass
class ExportLayout:
    """Names and frames of an asset prepared for export."""

    link_names: dict[str, str]
    """part name → exported link name (sanitised label, unique)."""
    joint_names: dict[str, str]
    """joint name → exported joint name."""
    frames: dict[str, np.ndarray]
    """part name → E_k (4×4) in the base frame at the all-zero configuration."""
    local_vertices: dict[str, np.ndarray]
    """part name → (V, 3) vertices in E_k."""
    origins: dict[str, np.ndarray]
    """joint name → E_parent⁻¹ E_child (4×4)."""
    axes: dict[str, np.ndarray]
    """joint name → unit axis in E_child (zeros for fixed joints)."""


def _unique(base: str, used: set[str]) -> str:
    name, i = base, 2
    while name in used:
        name = f"{base}_{i}"
        i += 1
    used.add(name)
    return name


def export_layout(graph: ArticulationGraph, *, rename: bool = True) -> ExportLayout:
    """Export names and frames; with ``rename`` links are named from their labels ("left door" → left_door)."""
    used: set[str] = set()
    link_names = {}
    for p in graph.parts.values():
        base = sanitize_name(p.label) if (rename and p.label) else sanitize_name(p.name)
        link_names[p.name] = _unique(base, used)
    used_j: set[str] = set(link_names.values())
    joint_names = {}
    for j in graph.joints:
        base = f"{link_names[j.child]}_joint" if rename else sanitize_name(j.name)
        joint_names[j.name] = _unique(base, used_j)
    zero = {j.name: 0.0 for j in graph.movable_joints}
    world = graph.fk(zero)
    frames = {graph.root: world[graph.root]}
    axes: dict[str, np.ndarray] = {}
    for j in graph.joints:
        c = world[j.child].copy()
        axis_p, point_p = j.axis_in_parent()
        rp = world[j.parent]
        axis_w = rp[:3, :3] @ axis_p if j.movable else np.zeros(3)
        if j.movable and j.type.is_rotational and point_p is not None:
            point_w = rp[:3, :3] @ point_p + rp[:3, 3]
            d = c[:3, 3] - point_w
            c[:3, 3] = point_w + axis_w * float(np.dot(d, axis_w))
        frames[j.child] = c
        axes[j.name] = c[:3, :3].T @ axis_w if j.movable else np.zeros(3)
    local = {}
    for n, p in graph.parts.items():
        m = transform_inverse(frames[n]) @ world[n]
        local[n] = p.vertices @ m[:3, :3].T + m[:3, 3]
    origins = {j.name: transform_inverse(frames[j.parent]) @ frames[j.child] for j in graph.joints}
    return ExportLayout(link_names, joint_names, frames, local, origins, axes)


def mass_properties(vertices: np.ndarray, faces: np.ndarray, *, density: float = DEFAULT_DENSITY):
    """(mass kg, centre of mass (3,), inertia 3×3 about the COM) of a part's mesh.

    Closed meshes use their volume; open or degenerate ones (scanned shells) fall back to the solid
    box of their bounds, so every exported link has a positive mass and a valid inertia.
    """
    import trimesh

    if len(faces) == 0:
        return 0.01, np.zeros(3), np.eye(3) * 1e-6
    mesh = trimesh.Trimesh(vertices, faces, process=False)
    if mesh.is_volume and mesh.volume > 1e-9:
        mesh.density = density
        return float(mesh.mass), np.asarray(mesh.center_mass, float), np.asarray(mesh.moment_inertia, float)
    lo, hi = vertices.min(0), vertices.max(0)
    ext = np.maximum(hi - lo, 1e-3)
    mass = max(float(np.prod(ext)) * density * 0.1, 0.01)  # hollow-ish: 10 % fill of the bounding box
    inertia = np.diag([ext[1] ** 2 + ext[2] ** 2, ext[0] ** 2 + ext[2] ** 2, ext[0] ** 2 + ext[1] ** 2]) * mass / 12.0
    return mass, (lo + hi) * 0.5, inertia

