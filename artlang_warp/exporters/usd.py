"""Language-annotated USD export (UsdPhysics articulation), optionally with a motion clip.

Stage: Z-up (a non-Z-up asset frame is rotated into Z-up by the root prim's transform),
metersPerUnit 1, the default prim ``/<asset>`` carries ArticulationRootAPI. Each part is an Xform with
RigidBodyAPI and MassAPI (mass and inertia from the mesh) and a Mesh child; each joint a
Revolute/Prismatic/FixedJoint with body0/body1 and localPos/localRot, limits in degrees or metres, and
a DriveAPI with non-zero stiffness whose target is the recorded state. USD joint axes are X, Y or Z,
so each joint frame is rotated to put the joint axis on X. Collisions between parts are not authored
(no CollisionAPI): the articulation is kinematic-first and parts do not collide with each other.
Labels: ``SemanticsLabelsAPI:class`` (``semantics:labels:class``) plus ``artlang:*`` attributes.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from ..asset.graph import JointType
from ..asset.model import Asset
from ..asset.se3 import rotation_between, transform_inverse
from ..errors import ArtLangError, ExportError
from ..io import atomic_path
from .layout import export_layout, mass_properties

__all__ = ["export_usd", "DRIVE_STIFFNESS", "DRIVE_DAMPING"]

DRIVE_STIFFNESS = {"rad": 200.0, "m": 2000.0}
"""Drive stiffness per joint unit: N·m/rad for rotational joints, N/m for prismatic ones."""
DRIVE_DAMPING = {"rad": 20.0, "m": 200.0}
"""Drive damping per joint unit: N·m·s/rad and N·s/m."""


def _quatf(r: np.ndarray):
    from pxr import Gf

    # Gf matrices are row-vector: transpose our column-vector rotation.
    m = Gf.Matrix4d(1.0)
    m.SetRotateOnly(Gf.Matrix3d(*[float(x) for x in r.T.reshape(-1)]))
    q = m.ExtractRotationQuat()
    return Gf.Quatf(float(q.GetReal()), Gf.Vec3f(*[float(x) for x in q.GetImaginary()]))


def _matrix4d(t: np.ndarray):
    from pxr import Gf

    return Gf.Matrix4d(*[float(x) for x in t.T.reshape(-1)])


def _author(stage, asset: Asset, *, state: Mapping[str, float] | None, clip: Sequence[tuple[float, Mapping[str, float]]] | None,
            fps: float, density: float):
    from pxr import Gf, Sdf, UsdGeom, UsdPhysics, UsdSemantics, Vt

    g = asset.graph
    lay = export_layout(g)
    from ..asset.labels import sanitize_name

    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    UsdPhysics.SetStageKilogramsPerUnit(stage, 1.0)
    UsdPhysics.Scene.Define(stage, "/physicsScene")
    root_name = sanitize_name(asset.name)
    root_path = f"/{root_name}"
    root = UsdGeom.Xform.Define(stage, root_path)
    stage.SetDefaultPrim(root.GetPrim())
    UsdPhysics.ArticulationRootAPI.Apply(root.GetPrim())
    rp = root.GetPrim()
    fr = g.frame.to_json()
    rp.CreateAttribute("artlang:frameUp", Sdf.ValueTypeNames.String).Set(fr["up"])
    rp.CreateAttribute("artlang:frameFront", Sdf.ValueTypeNames.String).Set(fr["front"])
    rp.CreateAttribute("artlang:source", Sdf.ValueTypeNames.String).Set(asset.source or "")
    up_rot = np.eye(4)
    up_rot[:3, :3] = rotation_between(g.frame.up, (0.0, 0.0, 1.0))
    if not np.allclose(up_rot, np.eye(4)):
        root.AddTransformOp().Set(_matrix4d(up_rot))

    zero = {j.name: 0.0 for j in g.movable_joints}
    cfg = g.configuration(state)
    body_paths = {}
    body_ops = {}
    for p in g.parts.values():
        ln = lay.link_names[p.name]
        path = f"{root_path}/{ln}"
        x = UsdGeom.Xform.Define(stage, path)
        body_ops[p.name] = x.AddTransformOp()
        body_ops[p.name].Set(_matrix4d(lay.frames[p.name]))
        prim = x.GetPrim()
        UsdPhysics.RigidBodyAPI.Apply(prim)
        mass, com, inertia = mass_properties(lay.local_vertices[p.name], p.faces, density=density)
        evals, evecs = np.linalg.eigh(inertia)
        if np.linalg.det(evecs) < 0:
            evecs[:, 0] = -evecs[:, 0]
        m = UsdPhysics.MassAPI.Apply(prim)
        m.CreateMassAttr(float(mass))
        m.CreateCenterOfMassAttr(Gf.Vec3f(*[float(c) for c in com]))
        m.CreateDiagonalInertiaAttr(Gf.Vec3f(*[float(max(e, 1e-9)) for e in evals]))
        m.CreatePrincipalAxesAttr(_quatf(evecs))
        if p.label:
            labels = UsdSemantics.LabelsAPI.Apply(prim, "class")
            labels.CreateLabelsAttr(Vt.TokenArray([p.label]))
            prim.CreateAttribute("artlang:label", Sdf.ValueTypeNames.String).Set(p.label)
        if p.raw_label:
            prim.CreateAttribute("artlang:rawLabel", Sdf.ValueTypeNames.String).Set(p.raw_label)
        prim.CreateAttribute("artlang:sourceName", Sdf.ValueTypeNames.String).Set(p.name)
        prim.CreateAttribute("artlang:movable", Sdf.ValueTypeNames.Bool).Set(bool(g.is_movable(p.name)))
        if p.has_geometry:
            mesh = UsdGeom.Mesh.Define(stage, f"{path}/geom")
            v = lay.local_vertices[p.name]
            mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(v.astype(np.float32)))
            mesh.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(np.full(len(p.faces), 3, dtype=np.int32)))
            mesh.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(p.faces.astype(np.int32).reshape(-1)))
            mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
            lo, hi = v.min(0), v.max(0)
            mesh.CreateExtentAttr(Vt.Vec3fArray([Gf.Vec3f(*lo.astype(float)), Gf.Vec3f(*hi.astype(float))]))
        body_paths[p.name] = path

    fixed = UsdPhysics.FixedJoint.Define(stage, f"{root_path}/joints/world_fixed")
    fixed.CreateBody1Rel().SetTargets([Sdf.Path(body_paths[g.root])])
    # body0 is the world, so localPos0/localRot0 are world-space: include the root prim's up rotation.
    t_root = up_rot @ lay.frames[g.root]
    fixed.CreateLocalPos0Attr(Gf.Vec3f(*[float(c) for c in t_root[:3, 3]]))
    fixed.CreateLocalRot0Attr(_quatf(t_root[:3, :3]))
    fixed.CreateLocalPos1Attr(Gf.Vec3f(0, 0, 0))
    fixed.CreateLocalRot1Attr(Gf.Quatf(1.0))
    joint_prims = {}
    for j in g.joints:
        jn = lay.joint_names[j.name]
        path = f"{root_path}/joints/{jn}"
        o = lay.origins[j.name]
        if j.type is JointType.FIXED:
            usd_j = UsdPhysics.FixedJoint.Define(stage, path)
            align = np.eye(3)
        elif j.type.is_rotational:
            usd_j = UsdPhysics.RevoluteJoint.Define(stage, path)
            align = rotation_between((1.0, 0.0, 0.0), lay.axes[j.name])
        else:
            usd_j = UsdPhysics.PrismaticJoint.Define(stage, path)
            align = rotation_between((1.0, 0.0, 0.0), lay.axes[j.name])
        usd_j.CreateBody0Rel().SetTargets([Sdf.Path(body_paths[j.parent])])
        usd_j.CreateBody1Rel().SetTargets([Sdf.Path(body_paths[j.child])])
        usd_j.CreateLocalPos0Attr(Gf.Vec3f(*[float(c) for c in o[:3, 3]]))
        usd_j.CreateLocalRot0Attr(_quatf(o[:3, :3] @ align))
        usd_j.CreateLocalPos1Attr(Gf.Vec3f(0.0, 0.0, 0.0))
        usd_j.CreateLocalRot1Attr(_quatf(align))
        prim = usd_j.GetPrim()
        prim.CreateAttribute("artlang:sourceName", Sdf.ValueTypeNames.String).Set(j.name)
        if j.movable:
            usd_j.CreateAxisAttr(UsdPhysics.Tokens.x)
            deg = j.type.is_rotational
            scale = 180.0 / math.pi if deg else 1.0
            if j.lower is not None and j.upper is not None:
                usd_j.CreateLowerLimitAttr(float(j.lower * scale))
                usd_j.CreateUpperLimitAttr(float(j.upper * scale))
            drive = UsdPhysics.DriveAPI.Apply(prim, "angular" if deg else "linear")
            unit = j.unit
            per = math.pi / 180.0 if deg else 1.0  # angular drive gains are per degree in USD
            drive.CreateTypeAttr("force")
            drive.CreateStiffnessAttr(float(DRIVE_STIFFNESS[unit] * per))
            drive.CreateDampingAttr(float(DRIVE_DAMPING[unit] * per))
            drive.CreateTargetPositionAttr(float(cfg[j.name] * scale))
            for key, val in (("q0", j.q0), ("q1", j.q1), ("rest", j.rest), ("state", cfg[j.name])):
                prim.CreateAttribute(f"artlang:{key}", Sdf.ValueTypeNames.Double).Set(float(val))
            if "open_state" in j.attributes:
                prim.CreateAttribute("artlang:openState", Sdf.ValueTypeNames.Int).Set(int(j.attributes["open_state"]))
            child_label = g.parts[j.child].label
            if child_label:
                prim.CreateAttribute("artlang:childLabel", Sdf.ValueTypeNames.String).Set(child_label)
        joint_prims[j.name] = prim

    if clip:
        # Time-sampled body transforms of the motion clip; the default (untimed) value stays the
        # zero configuration the joint frames were authored at.
        stage.SetTimeCodesPerSecond(fps)
        stage.SetStartTimeCode(0)
        stage.SetEndTimeCode(max(0, round(clip[-1][0] * fps)))
        zero_world = g.fk(zero)
        for t, q in clip:
            code = round(t * fps)
            world = g.fk(q)
            for n in g.parts:
                # the export frame moves with its link: T_k(q) · T_k(0)⁻¹ · E_k
                body_ops[n].Set(_matrix4d(world[n] @ transform_inverse(zero_world[n]) @ lay.frames[n]), code)
            for name, value in g.configuration(q).items():
                joint_prims[name].GetAttribute("artlang:state").Set(float(value), code)
    return lay


def export_usd(asset: Asset, path, *, state: Mapping[str, float] | None = None,
               clip: Sequence[tuple[float, Mapping[str, float]]] | None = None, fps: float = 30.0,
               verify: bool = True, verify_newton: bool = False, density: float = 500.0) -> Path:
    """Write a language-annotated physics USD (``.usda`` text or ``.usd``/``.usdc`` binary).

    ``state`` is the final joint state, authored as the drive targets; ``clip`` is a sequence of
    (time s, configuration) samples authored as time-sampled body transforms. With ``verify`` the file
    is reopened with pxr (and loaded into Newton with ``verify_newton``) before it replaces ``path``.
    """
    from pxr import Usd

    path = Path(path)
    if path.suffix.lower() not in (".usd", ".usda", ".usdc"):
        raise ExportError(f"USD output must end in .usd, .usda or .usdc, got {path.name}")
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        with atomic_path(path) as tmp:
            stage = Usd.Stage.CreateNew(str(tmp))
            try:
                _author(stage, asset, state=state, clip=clip, fps=fps, density=density)
            except ArtLangError:
                raise
            except Exception as exc:
                raise ExportError(f"USD export failed: {exc}") from exc
            stage.GetRootLayer().Save()
            del stage
            if verify:
                _verify(tmp, asset, newton=verify_newton)
    except FileNotFoundError as exc:
        raise ExportError(f"USD export failed: {exc}") from None
    return path


def _verify(path: Path, asset: Asset, *, newton: bool) -> None:
    from pxr import Usd, UsdPhysics

    stage = Usd.Stage.Open(str(path))
    if stage is None:
        raise ExportError("exported USD does not reopen")
    joints = [p for p in stage.Traverse() if p.IsA(UsdPhysics.RevoluteJoint) or p.IsA(UsdPhysics.PrismaticJoint)]
    if len(joints) != len(asset.graph.movable_joints):
        raise ExportError(f"exported USD has {len(joints)} movable joints, expected {len(asset.graph.movable_joints)}")
    if newton:
        from ..sim.loadback import newton_joint_summary

        summary = newton_joint_summary(path)
        if len(summary) != len(asset.graph.movable_joints):
            raise ExportError(f"Newton reads {len(summary)} movable joints from the USD, expected "
                              f"{len(asset.graph.movable_joints)}")
