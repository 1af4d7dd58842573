"""Reading observed states for joint recovery: folders of per-part meshes, labelled meshes, point clouds.

See ``load_state`` for the accepted layouts.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Mapping

import numpy as np

from ..errors import AssetError

__all__ = ["MESH_SUFFIXES", "load_state", "split_labelled_mesh", "split_point_cloud"]

MESH_SUFFIXES = (".obj", ".ply", ".stl", ".off", ".glb", ".gltf", ".dae")


def split_labelled_mesh(mesh, face_labels) -> dict:
    """Per-part meshes from one mesh and its face labels.

    ``face_labels`` is either a (F,) sequence with one label per face (ints or strings; integer
    labels name parts ``part_<k>``) or a mapping ``{part: [face indices]}``. A face listed under two
    parts is an error; faces a mapping leaves out belong to no part.
    """
    import trimesh

    faces = np.asarray(mesh.faces, np.int64)
    verts = np.asarray(mesh.vertices, np.float64)
    groups: dict[str, np.ndarray] = {}
    if isinstance(face_labels, Mapping):
        owner = np.full(len(faces), -1)
        for k, (name, idx) in enumerate(face_labels.items()):
            idx = np.asarray(idx, dtype=np.int64).reshape(-1)
            if len(idx) and (idx.min() < 0 or idx.max() >= len(faces)):
                raise AssetError(f"part {name!r}: face index out of range (mesh has {len(faces)} faces)")
            if np.any(owner[idx] >= 0):
                raise AssetError(f"part {name!r} shares faces with another part")
            owner[idx] = k
            groups[str(name)] = idx
    else:
        lab = np.asarray(face_labels).reshape(-1)
        if len(lab) != len(faces):
            raise AssetError(f"{len(lab)} face labels for {len(faces)} faces")
        for value in dict.fromkeys(lab.tolist()):
            name = f"part_{value}" if isinstance(value, (int, np.integer)) else str(value)
            groups[name] = np.flatnonzero(lab == value)
    out = {}
    for name, idx in groups.items():
        if len(idx) == 0:
            raise AssetError(f"part {name!r} has no faces")
        f = faces[idx]
        used, inv = np.unique(f.reshape(-1), return_inverse=True)
        out[name] = trimesh.Trimesh(verts[used], inv.reshape(-1, 3), process=False)
    return out


def split_point_cloud(points, part_ids, names=None) -> dict[str, np.ndarray]:
    """Per-part point clouds from (N, 3) points and (N,) integer part ids; ``names[k]`` names id k
    (default ``part_<k>``)."""
    pts = np.asarray(points, np.float64)
    ids = np.asarray(part_ids).reshape(-1)
    if pts.ndim != 2 or pts.shape[1] != 3 or len(ids) != len(pts):
        raise AssetError(f"points must be (N, 3) with N part ids, got {pts.shape} and {ids.shape}")
    out = {}
    for k in dict.fromkeys(ids.tolist()):
        name = str(names[int(k)]) if names is not None else f"part_{k}"
        out[name] = pts[ids == k]
    return out


_PLY_LABEL_FIELDS = ("part", "part_id", "label", "segment")


def _load_mesh(path: Path):
    import trimesh

    try:
        geom = trimesh.load(str(path), force="mesh", process=False)
    except Exception as exc:
        raise AssetError(f"cannot read mesh {path}: {exc}") from None
    if not hasattr(geom, "faces") or len(geom.faces) == 0:
        raise AssetError(f"{path} holds no triangles")
    return geom


def load_state(path) -> dict:
    """One observed state: ``{part name: trimesh.Trimesh or (N, 3) points}``.

    Accepted layouts, tried in this order:

    * a folder: every mesh file (``MESH_SUFFIXES``) is one part named by its file stem; ``.npy``
      files hold (N, 3) point clouds. Both states must use the same file stems.
    * ``NAME.npz``: a labelled point cloud with arrays ``points`` (N, 3), ``part_ids`` (N,) and
      optionally ``part_names`` (K,) naming id k.
    * a mesh file with a sidecar ``NAME.parts.json`` beside it: ``{part: [face indices]}`` (0-based,
      in file order; the mesh is read without merging or reordering faces).
    * a ``.ply`` whose face element has an integer property ``part`` (or ``part_id``, ``label``,
      ``segment``): parts ``part_<k>``.
    * a scene file with one named object per part: ``.obj`` with ``o``/``g`` names, ``.glb``/``.gltf``
      with named meshes (node transforms applied).
    """
    import trimesh

    p = Path(path)
    if p.is_dir():
        out = {}
        for f in sorted(p.iterdir()):
            if f.name.startswith(".") or not f.is_file():
                continue
            suffix = f.suffix.lower()
            if suffix not in MESH_SUFFIXES and suffix != ".npy":
                continue
            if f.stem in out:
                raise AssetError(f"{p}: two files name part {f.stem!r}")
            out[f.stem] = _load_points(f) if suffix == ".npy" else _load_mesh(f)
        if not out:
            raise AssetError(f"{p} holds no part meshes ({', '.join(MESH_SUFFIXES)}) or .npy point clouds")
        return out
    if not p.is_file():
        raise AssetError(f"state not found: {p}")
    if p.suffix.lower() == ".npz":
        try:
            with np.load(p, allow_pickle=False) as z:
                names = [str(x) for x in z["part_names"]] if "part_names" in z.files else None
                return split_point_cloud(z["points"], z["part_ids"], names)
        except KeyError as exc:
            raise AssetError(f"{p} must hold arrays 'points' and 'part_ids' ({exc})") from None
        except (OSError, ValueError) as exc:
            raise AssetError(f"cannot read {p}: {exc}") from None
    if p.suffix.lower() not in MESH_SUFFIXES:
        raise AssetError(f"{p}: unsupported state file (a folder, .npz, or one of {', '.join(MESH_SUFFIXES)})")
    sidecar = p.with_suffix(".parts.json")
    if sidecar.is_file():
        try:
            labels = json.loads(sidecar.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise AssetError(f"{sidecar} is not valid JSON: {exc}") from None
        if not isinstance(labels, dict):
            raise AssetError(f"{sidecar} must hold {{part: [face indices]}}")
        return split_labelled_mesh(_load_mesh(p), labels)
    if p.suffix.lower() == ".ply":
        mesh = _load_mesh(p)
        raw = mesh.metadata.get("_ply_raw", {}).get("face", {}).get("data")
        if raw is not None and raw.dtype.names:
            for key in _PLY_LABEL_FIELDS:
                if key in raw.dtype.names:
                    return split_labelled_mesh(mesh, np.asarray(raw[key]).reshape(-1).astype(np.int64))
    try:
        scene = trimesh.load(str(p), process=False, split_objects=True, split_groups=True, group_material=False)
    except Exception as exc:
        raise AssetError(f"cannot read {p}: {exc}") from None
    if isinstance(scene, trimesh.Scene) and len(scene.geometry) >= 2:
        out = {}
        for node in scene.graph.nodes_geometry:
            tf, gname = scene.graph[node]
            mesh = scene.geometry[gname].copy()
            mesh.apply_transform(tf)
            name = str(node if node not in out else gname)
            if name in out:
                raise AssetError(f"{p}: two objects are named {name!r}")
            out[name] = mesh
        return out
    raise AssetError(f"{p} carries no part labels: add {sidecar.name} ({{part: [face indices]}}), a PLY face "
                     "property 'part', or one named object per part")


def _load_points(path: Path) -> np.ndarray:
    try:
        pts = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as exc:
        raise AssetError(f"cannot read point cloud {path}: {exc}") from None
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise AssetError(f"{path}: point cloud must be (N, 3), got {pts.shape}")
    return np.asarray(pts, np.float64)
