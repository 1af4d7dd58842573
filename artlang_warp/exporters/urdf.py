"""Language-annotated URDF export.

One link per part, named from its label; joint limits always written (the supported interval;
continuous joints get effort/velocity only); meshes as OBJ beside the file with relative paths;
language data in ``artlang:``-namespaced child elements plus a JSON sidecar ``NAME.artlang.json``.
The export is loaded back (our loader, yourdfpy, and Newton when installed) before it is moved into
place; a failure leaves no file behind.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Mapping

import numpy as np

from ..asset.model import Asset
from ..asset.se3 import matrix_to_rpy
from ..errors import ArtLangError, ExportError
from ..io import atomic_dir, dumps_json
from .layout import export_layout, mass_properties
from .meshio import obj_bytes

__all__ = ["export_urdf", "ARTLANG_NS", "sidecar_path"]

ARTLANG_NS = "https://github.com/artlang-warp/artlang_warp/ns/1"
ET.register_namespace("artlang", ARTLANG_NS)


def _q(tag: str) -> str:
    return f"{{{ARTLANG_NS}}}{tag}"


def _f(x: float) -> str:
    return repr(float(x)) if x != 0 else "0"


def _vec(v) -> str:
    return " ".join(_f(x) for x in v)


def sidecar_path(urdf_path: Path) -> Path:
    return urdf_path.with_name(urdf_path.stem + ".artlang.json")


def _origin_el(parent: ET.Element, t: np.ndarray) -> None:
    ET.SubElement(parent, "origin", xyz=_vec(t[:3, 3]), rpy=_vec(matrix_to_rpy(t[:3, :3])))


def _attrs(d: dict) -> dict[str, str]:
    """Scalar attributes as XML strings; anything else goes to the sidecar only."""
    out = {}
    for k, v in d.items():
        if isinstance(v, bool):
            out[k] = "true" if v else "false"
        elif isinstance(v, (int, float, np.integer, np.floating)):
            out[k] = _f(v) if isinstance(v, (float, np.floating)) else str(int(v))
        elif isinstance(v, str):
            out[k] = v
    return out


def build_urdf(asset: Asset, *, mesh_dir: str, state: Mapping[str, float] | None = None, rename: bool = True,
               density: float = 500.0):
    """The URDF tree, the mesh files to write (relative path → bytes) and the sidecar document."""
    g = asset.graph
    lay = export_layout(g, rename=rename)
    robot = ET.Element("robot", name=asset.name)
    meshes: dict[str, bytes] = {}
    parts_doc, joints_doc = [], []
    for p in g.parts.values():
        ln = lay.link_names[p.name]
        link = ET.SubElement(robot, "link", name=ln)
        v = lay.local_vertices[p.name]
        if p.has_geometry:
            rel = f"{mesh_dir}/{ln}.obj"
            meshes[rel] = obj_bytes(v, p.faces, name=ln)
            for kind in ("visual", "collision"):
                el = ET.SubElement(link, kind)
                _origin_el(el, np.eye(4))
                geo = ET.SubElement(el, "geometry")
                ET.SubElement(geo, "mesh", filename=rel)
        mass, com, inertia = mass_properties(v, p.faces, density=density)
        inert = ET.SubElement(link, "inertial")
        ET.SubElement(inert, "origin", xyz=_vec(com), rpy="0 0 0")
        ET.SubElement(inert, "mass", value=_f(mass))
        ET.SubElement(inert, "inertia", ixx=_f(inertia[0, 0]), ixy=_f(inertia[0, 1]), ixz=_f(inertia[0, 2]),
                      iyy=_f(inertia[1, 1]), iyz=_f(inertia[1, 2]), izz=_f(inertia[2, 2]))
        info = {"source_name": p.name}
        if p.label:
            info["label"] = p.label
        if p.raw_label:
            info["raw_label"] = p.raw_label
        info.update(_attrs(p.attributes))
        ET.SubElement(link, _q("part"), **info)
        parts_doc.append({"link": ln, "source_name": p.name, "label": p.label, "raw_label": p.raw_label,
                          "movable": g.is_movable(p.name), "attributes": json.loads(dumps_json(p.attributes))})
    for j in g.joints:
        jn = lay.joint_names[j.name]
        el = ET.SubElement(robot, "joint", name=jn, type=j.type.value)
        _origin_el(el, lay.origins[j.name])
        ET.SubElement(el, "parent", link=lay.link_names[j.parent])
        ET.SubElement(el, "child", link=lay.link_names[j.child])
        if j.movable:
            ET.SubElement(el, "axis", xyz=_vec(lay.axes[j.name]))
            lim = {"effort": _f(j.effort if j.effort is not None else 100.0),
                   "velocity": _f(j.velocity if j.velocity is not None else 2.0)}
            if j.lower is not None and j.upper is not None:
                lim = {"lower": _f(j.lower), "upper": _f(j.upper), **lim}
            ET.SubElement(el, "limit", **lim)
        info = {"source_name": j.name}
        if j.movable:
            info.update(q0=_f(j.q0), q1=_f(j.q1), rest=_f(j.rest))
        if j.confidence is not None:
            info["confidence"] = _f(j.confidence)
        info.update(_attrs(j.attributes))
        ET.SubElement(el, _q("joint"), **info)
        joints_doc.append({"joint": jn, "source_name": j.name, "type": j.type.value, "parent": lay.link_names[j.parent],
                           "child": lay.link_names[j.child], "lower": j.lower, "upper": j.upper,
                           "q0": j.q0, "q1": j.q1, "rest": j.rest, "unit": j.unit,
                           "attributes": json.loads(dumps_json(j.attributes))})
    frame = g.frame.to_json()
    ET.SubElement(robot, _q("frame"), up=frame["up"], front=frame["front"])
    state_doc = None
    if state:
        cfg = g.configuration(state)
        st = ET.SubElement(robot, _q("state"))
        for name, value in cfg.items():
            ET.SubElement(st, _q("q"), joint=lay.joint_names[name], value=_f(value))
        state_doc = {lay.joint_names[k]: v for k, v in cfg.items()}
    ET.indent(robot, space="  ")
    xml = b'<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="utf-8") + b"\n"
    sidecar = {"format": "artlang-urdf-sidecar", "version": 1, "robot": asset.name, "frame": frame,
               "links": parts_doc, "joints": joints_doc, "state": state_doc,
               "meta": json.loads(dumps_json(asset.meta))}
    return xml, meshes, sidecar


def _verify(urdf_file: Path, asset: Asset, *, newton: bool) -> None:
    import warnings

    import yourdfpy

    from ..asset.urdf_loader import load_urdf

    graph, _ = load_urdf(urdf_file)
    def key(j):
        return (j.type.value, round(j.lower or 0.0, 9) + 0.0, round(j.upper or 0.0, 9) + 0.0)

    want = sorted(map(key, asset.graph.joints))
    got = sorted(map(key, graph.joints))
    if want != got:
        raise ExportError(f"exported URDF does not load back with the same joints: {got} != {want}")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        y = yourdfpy.URDF.load(str(urdf_file), build_scene_graph=True, load_meshes=False)
    if len(y.robot.joints) != len(asset.graph.joints):
        raise ExportError("yourdfpy reads a different joint count from the exported URDF")
    if newton:
        from ..sim.loadback import newton_joint_summary

        summary = newton_joint_summary(urdf_file)
        movable = sorted(j.type.value.replace("continuous", "revolute") for j in asset.graph.movable_joints)
        if sorted(t for t, _, _ in summary) != movable:
            raise ExportError(f"Newton reads different joints from the exported URDF: {summary}")


def export_urdf(asset: Asset, path, *, state: Mapping[str, float] | None = None, rename: bool = True,
                verify: bool = True, verify_newton: bool = False, density: float = 500.0) -> Path:
    """Write a language-annotated URDF (plus meshes and sidecar) and load it back before success.

    ``state`` records a configuration (``<artlang:state>`` and the sidecar's "state"). Meshes go to
    ``STEM_meshes/`` beside the file. With ``verify`` the export is reloaded by our loader and yourdfpy
    (and Newton with ``verify_newton``) in a temporary folder first.
    """
    path = Path(path)
    if path.suffix.lower() != ".urdf":
        raise ExportError(f"URDF output must end in .urdf, got {path.name}")
    mesh_dir = f"{path.stem}_meshes"
    try:
        xml, meshes, sidecar = build_urdf(asset, mesh_dir=mesh_dir, state=state, rename=rename, density=density)
    except ArtLangError:
        raise
    except Exception as exc:  # a numerical or I/O problem in building: report, leave nothing behind
        raise ExportError(f"URDF export failed: {exc}") from exc
    path.parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f".{path.stem}.", suffix=".export", dir=path.parent))
    try:
        (stage / mesh_dir).mkdir()
        for rel, data in meshes.items():
            (stage / rel).write_bytes(data)
        (stage / path.name).write_bytes(xml)
        sc = sidecar_path(stage / path.name)
        sc.write_text(dumps_json(sidecar), encoding="utf-8")
        if verify:
            try:
                _verify(stage / path.name, asset, newton=verify_newton)
            except ArtLangError as exc:
                raise ExportError(f"URDF export did not load back: {exc}") from None
        # What this export creates (rather than replaces) is removed again if moving into place fails.
        fresh = [p for p in (path.parent / mesh_dir, sidecar_path(path), path) if not p.exists()]
        try:
            with atomic_dir(path.parent / mesh_dir) as tmp_meshes:
                for f in (stage / mesh_dir).iterdir():
                    os.replace(f, tmp_meshes / f.name)
            os.replace(sc, sidecar_path(path))
            os.replace(stage / path.name, path)
        except BaseException:
            for p in fresh:
                if p.is_dir():
                    shutil.rmtree(p, ignore_errors=True)
                elif p.exists():
                    p.unlink()
            raise
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    return path
