"""Language-annotated physics USD export: stage contents through pxr, Newton add_usd + FK, motion clips."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from artlang_warp.asset import load_asset
from artlang_warp.asset.labels import sanitize_name
from artlang_warp.errors import ExportError
from artlang_warp.exporters import export_layout, export_usd
from artlang_warp.exporters import usd as usd_mod

from conftest import partnet_ids
from test_export_urdf import NEWTON_TOL, _custom_asset, _export_frames, _newton_fk, _pose, _random_cfg

pxr = pytest.importorskip("pxr")
from pxr import Usd, UsdGeom, UsdPhysics  # noqa: E402

PARTNET = partnet_ids()
PIDS = PARTNET or [pytest.param("none", marks=pytest.mark.skip("no PartNet-Mobility data"))]
DEG = 180.0 / math.pi
F32 = 1e-5
"""USD float attributes (limits, targets, gains) are float32."""


@pytest.fixture(scope="module")
def exported(partnet_dir, tmp_path_factory):
    """pid → (asset, USD path, export layout)."""
    root = tmp_path_factory.mktemp("usd_export")
    out = {}
    for pid in PARTNET:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            asset = load_asset(partnet_dir / pid)
        out[pid] = (asset, export_usd(asset, root / f"obj_{pid}.usda"), export_layout(asset.graph))
    return out


@pytest.fixture(scope="module")
def newton_mod():
    from artlang_warp.sim.loadback import import_newton

    return import_newton()


def _newton_model(newton, path):
    builder = newton.ModelBuilder()
    builder.add_usd(str(path))
    return builder.finalize(device="cpu")


def _world(stage, path, time=Usd.TimeCode.Default()) -> np.ndarray:
    m = UsdGeom.XformCache(time).GetLocalToWorldTransform(stage.GetPrimAtPath(path))
    return np.array(m).T  # Gf is row-vector


# ------------------------------------------------------------------------------------ stage
@pytest.mark.parametrize("pid", PIDS)
def test_stage_is_a_labelled_physics_articulation(exported, pid):
    asset, path, lay = exported[pid]
    g = asset.graph
    stage = Usd.Stage.Open(str(path))
    root = stage.GetDefaultPrim()
    rp = f"/{sanitize_name(asset.name)}"
    assert str(root.GetPath()) == rp
    assert root.HasAPI(UsdPhysics.ArticulationRootAPI)
    assert UsdGeom.GetStageMetersPerUnit(stage) == 1.0
    assert UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.z
    assert UsdPhysics.GetStageKilogramsPerUnit(stage) == 1.0
    assert any(p.IsA(UsdPhysics.Scene) for p in stage.Traverse())
    assert root.GetAttribute("artlang:frameUp").Get() == "+z" and root.GetAttribute("artlang:frameFront").Get() == "-x"

    prims = list(stage.Traverse())
    revolute = [p for p in prims if p.IsA(UsdPhysics.RevoluteJoint)]
    prismatic = [p for p in prims if p.IsA(UsdPhysics.PrismaticJoint)]
    fixed = [p for p in prims if p.IsA(UsdPhysics.FixedJoint)]
    assert len(revolute) == sum(j.type.is_rotational for j in g.joints)
    assert len(prismatic) == sum(j.type.value == "prismatic" for j in g.joints)
    assert len(fixed) == sum(not j.movable for j in g.joints) + 1  # + the weld of the root to the world

    for n, part in g.parts.items():
        prim = stage.GetPrimAtPath(f"{rp}/{lay.link_names[n]}")
        assert prim.HasAPI(UsdPhysics.RigidBodyAPI) and prim.HasAPI(UsdPhysics.MassAPI)
        assert UsdPhysics.MassAPI(prim).GetMassAttr().Get() > 0
        assert prim.GetAttribute("artlang:sourceName").Get() == n
        assert prim.GetAttribute("artlang:movable").Get() == g.is_movable(n)
        if part.label:
            assert list(prim.GetAttribute("semantics:labels:class").Get()) == [part.label]
            assert prim.GetAttribute("artlang:label").Get() == part.label
        if part.raw_label:
            assert prim.GetAttribute("artlang:rawLabel").Get() == part.raw_label
        if part.has_geometry:
            mesh = UsdGeom.Mesh(stage.GetPrimAtPath(f"{rp}/{lay.link_names[n]}/geom"))
            np.testing.assert_array_equal(np.asarray(mesh.GetPointsAttr().Get()),
                                          lay.local_vertices[n].astype(np.float32))
            np.testing.assert_array_equal(np.asarray(mesh.GetFaceVertexIndicesAttr().Get()), part.faces.reshape(-1))
            assert set(mesh.GetFaceVertexCountsAttr().Get()) == {3}
        # the default (untimed) body transform is the export frame at the all-zero configuration
        np.testing.assert_allclose(_world(stage, f"{rp}/{lay.link_names[n]}"), lay.frames[n], atol=1e-12)

    for j in g.joints:
        prim = stage.GetPrimAtPath(f"{rp}/joints/{lay.joint_names[j.name]}")
        assert prim.IsValid() and prim.GetAttribute("artlang:sourceName").Get() == j.name
        joint = UsdPhysics.Joint(prim)
        assert [str(t) for t in joint.GetBody0Rel().GetTargets()] == [f"{rp}/{lay.link_names[j.parent]}"]
        assert [str(t) for t in joint.GetBody1Rel().GetTargets()] == [f"{rp}/{lay.link_names[j.child]}"]
        if not j.movable:
            assert prim.IsA(UsdPhysics.FixedJoint)
            continue
        rot = j.type.is_rotational
        typed = UsdPhysics.RevoluteJoint(prim) if rot else UsdPhysics.PrismaticJoint(prim)
        assert prim.IsA(UsdPhysics.RevoluteJoint if rot else UsdPhysics.PrismaticJoint)
        assert typed.GetAxisAttr().Get() == "X"
        scale = DEG if rot else 1.0
        if j.lower is not None:
            assert typed.GetLowerLimitAttr().Get() == pytest.approx(j.lower * scale, abs=F32 * max(1, scale))
            assert typed.GetUpperLimitAttr().Get() == pytest.approx(j.upper * scale, abs=F32 * max(1, scale))
        else:
            assert not typed.GetLowerLimitAttr().HasAuthoredValue()
            assert not typed.GetUpperLimitAttr().HasAuthoredValue()
        kind = "angular" if rot else "linear"
        assert prim.HasAPI(UsdPhysics.DriveAPI, kind)
        drive = UsdPhysics.DriveAPI(prim, kind)
        assert drive.GetStiffnessAttr().Get() > 0 and drive.GetDampingAttr().Get() > 0
        assert drive.GetTargetPositionAttr().Get() == pytest.approx(j.rest * scale, abs=F32)
        for key, val in (("q0", j.q0), ("q1", j.q1), ("rest", j.rest), ("state", j.rest)):
            assert prim.GetAttribute(f"artlang:{key}").Get() == val
        if asset.graph.parts[j.child].label:
            assert prim.GetAttribute("artlang:childLabel").Get() == asset.graph.parts[j.child].label


def _assert_joint_frames_agree(path):
    """For every joint, body0 · local0 and body1 · local1 are the same frame at the authored pose (q = 0);
    an empty body0 is the world (UsdPhysics), so the weld of the root is checked too."""
    from pxr import Gf

    stage = Usd.Stage.Open(str(path))
    for prim in stage.Traverse():
        if not prim.IsA(UsdPhysics.Joint):
            continue
        joint = UsdPhysics.Joint(prim)
        frames = []
        for rel, pos, rot in ((joint.GetBody0Rel(), joint.GetLocalPos0Attr(), joint.GetLocalRot0Attr()),
                              (joint.GetBody1Rel(), joint.GetLocalPos1Attr(), joint.GetLocalRot1Attr())):
            targets = rel.GetTargets()
            body = _world(stage, targets[0]) if targets else np.eye(4)
            local = np.eye(4)
            local[:3, :3] = np.array(Gf.Matrix3d(Gf.Rotation(rot.Get()))).T
            local[:3, 3] = np.asarray(pos.Get())
            frames.append(body @ local)
        np.testing.assert_allclose(frames[0], frames[1], atol=1e-5, err_msg=str(prim.GetPath()))


@pytest.mark.parametrize("pid", PIDS)
def test_joint_frames_agree_at_the_authored_pose(exported, pid):
    _assert_joint_frames_agree(exported[pid][1])


def test_joint_frames_agree_for_a_non_z_up_asset(tmp_path):
    _assert_joint_frames_agree(export_usd(_custom_asset(), tmp_path / "cab.usda"))


# ------------------------------------------------------------------------------------ Newton
@pytest.mark.parametrize("pid", PIDS)
def test_newton_add_usd_and_fk_match_our_fk(exported, newton_mod, pid):
    wp, newton = newton_mod
    asset, path, lay = exported[pid]
    g = asset.graph
    model = _newton_model(newton, path)
    rp = f"/{sanitize_name(asset.name)}"
    labels = model.joint_label
    types = model.joint_type.numpy()
    movable = {int(newton.JointType.REVOLUTE), int(newton.JointType.PRISMATIC)}
    assert sum(int(t) in movable for t in types) == len(g.movable_joints)
    qd = model.joint_qd_start.numpy()
    lower, upper = model.joint_limit_lower.numpy(), model.joint_limit_upper.numpy()
    ke, target = model.joint_target_ke.numpy(), model.joint_target_q.numpy()
    q_start = model.joint_q_start.numpy()
    for j in g.movable_joints:
        i = labels.index(f"{rp}/joints/{lay.joint_names[j.name]}")
        want = int(newton.JointType.REVOLUTE if j.type.is_rotational else newton.JointType.PRISMATIC)
        assert int(types[i]) == want
        d = int(qd[i])
        if j.lower is not None:  # back in radians / metres
            np.testing.assert_allclose([lower[d], upper[d]], [j.lower, j.upper], atol=NEWTON_TOL)
        assert ke[d] > 0
        assert target[int(q_start[i])] == pytest.approx(j.rest, abs=NEWTON_TOL)
    bodies = model.body_label
    rng = np.random.default_rng(int(pid) + 3)
    for q in [{j.name: 0.0 for j in g.movable_joints}] + [_random_cfg(g, rng) for _ in range(4)]:
        body_q = _newton_fk(wp, newton, model, {f"{rp}/joints/{lay.joint_names[n]}": v for n, v in q.items()})
        want = _export_frames(g, lay, q)
        for n in g.parts:
            got = _pose(body_q[bodies.index(f"{rp}/{lay.link_names[n]}")])
            np.testing.assert_allclose(got[:3, 3], want[n][:3, 3], atol=NEWTON_TOL, err_msg=f"{n} position at {q}")
            np.testing.assert_allclose(got[:3, :3], want[n][:3, :3], atol=NEWTON_TOL, err_msg=f"{n} rotation at {q}")


def test_export_with_newton_verification(exported, tmp_path):
    asset = next(iter(exported.values()))[0]
    assert export_usd(asset, tmp_path / "v.usda", verify_newton=True).is_file()


# ------------------------------------------------------------------------- state, clip, frames
def test_state_becomes_drive_targets(exported, newton_mod, tmp_path):
    wp, newton = newton_mod
    asset, _, lay = next(iter(exported.values()))
    g = asset.graph
    rng = np.random.default_rng(5)
    state = _random_cfg(g, rng)
    path = export_usd(asset, tmp_path / "s.usda", state=state)
    stage = Usd.Stage.Open(str(path))
    rp = f"/{sanitize_name(asset.name)}"
    model = _newton_model(newton, path)
    q_start, target = model.joint_q_start.numpy(), model.joint_target_q.numpy()
    for j in g.movable_joints:
        prim = stage.GetPrimAtPath(f"{rp}/joints/{lay.joint_names[j.name]}")
        kind, scale = ("angular", DEG) if j.type.is_rotational else ("linear", 1.0)
        assert UsdPhysics.DriveAPI(prim, kind).GetTargetPositionAttr().Get() == pytest.approx(state[j.name] * scale,
                                                                                                abs=F32 * scale)
        assert prim.GetAttribute("artlang:state").Get() == state[j.name]
        i = model.joint_label.index(f"{rp}/joints/{lay.joint_names[j.name]}")
        assert target[int(q_start[i])] == pytest.approx(state[j.name], abs=NEWTON_TOL)


def test_clip_writes_time_samples(exported, tmp_path):
    asset, _, lay = next(iter(exported.values()))
    g = asset.graph
    rng = np.random.default_rng(6)
    clip = [(0.0, _random_cfg(g, rng)), (0.5, _random_cfg(g, rng)), (1.0, _random_cfg(g, rng))]
    path = export_usd(asset, tmp_path / "clip.usda", clip=clip, fps=30.0)
    stage = Usd.Stage.Open(str(path))
    assert (stage.GetStartTimeCode(), stage.GetEndTimeCode(), stage.GetTimeCodesPerSecond()) == (0.0, 30.0, 30.0)
    rp = f"/{sanitize_name(asset.name)}"
    for n in g.parts:
        prim = stage.GetPrimAtPath(f"{rp}/{lay.link_names[n]}")
        op = UsdGeom.Xformable(prim).GetOrderedXformOps()[0]
        assert op.GetTimeSamples() == [0.0, 15.0, 30.0]
    for t, q in clip:
        want = _export_frames(g, lay, q)
        for n in g.parts:
            np.testing.assert_allclose(_world(stage, f"{rp}/{lay.link_names[n]}", Usd.TimeCode(t * 30)), want[n],
                                       atol=1e-12)
        for j in g.movable_joints:
            attr = stage.GetPrimAtPath(f"{rp}/joints/{lay.joint_names[j.name]}").GetAttribute("artlang:state")
            assert attr.Get(Usd.TimeCode(t * 30)) == g.configuration(q)[j.name]
    # the untimed value stays the all-zero configuration the joints were authored at
    for n in g.parts:
        np.testing.assert_allclose(_world(stage, f"{rp}/{lay.link_names[n]}"), lay.frames[n], atol=1e-12)


def test_without_clip_there_are_no_time_samples(exported):
    asset, path, _ = next(iter(exported.values()))
    stage = Usd.Stage.Open(str(path))
    assert all(a.GetNumTimeSamples() == 0 for p in stage.Traverse() for a in p.GetAttributes())


def test_non_z_up_asset_is_rotated_into_z_up(newton_mod, tmp_path):
    wp, newton = newton_mod
    asset = _custom_asset()  # up +y, front +z
    g = asset.graph
    lay = export_layout(g)
    path = export_usd(asset, tmp_path / "cab.usda", verify_newton=True)
    stage = Usd.Stage.Open(str(path))
    assert UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.z
    rp = "/my_cabinet"
    assert stage.GetPrimAtPath(rp).GetAttribute("artlang:frameUp").Get() == "+y"
    r = _world(stage, rp)
    np.testing.assert_allclose(r[:3, :3] @ g.frame.up, [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(r[:3, 3], 0.0, atol=1e-12)
    model = _newton_model(newton, path)
    rng = np.random.default_rng(7)
    for _ in range(4):
        q = _random_cfg(g, rng)
        body_q = _newton_fk(wp, newton, model, {f"{rp}/joints/{lay.joint_names[n]}": v for n, v in q.items()})
        want = _export_frames(g, lay, q)
        for n in g.parts:
            np.testing.assert_allclose(_pose(body_q[model.body_label.index(f"{rp}/{lay.link_names[n]}")]),
                                       r @ want[n], atol=NEWTON_TOL, err_msg=n)


@pytest.mark.parametrize("suffix", [".usd", ".usdc", ".usda"])
def test_binary_and_text_outputs(tmp_path, suffix):
    path = export_usd(_custom_asset(), tmp_path / f"cab{suffix}")
    stage = Usd.Stage.Open(str(path))
    assert stage.GetDefaultPrim().HasAPI(UsdPhysics.ArticulationRootAPI)
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"cab{suffix}"]


# -------------------------------------------------------------------------------- failures
def test_wrong_suffix(tmp_path):
    with pytest.raises(ExportError, match=r"must end in \.usd, \.usda or \.usdc"):
        export_usd(_custom_asset(), tmp_path / "cab.txt")
    assert list(tmp_path.iterdir()) == []


def test_failure_while_authoring_leaves_no_file(tmp_path, monkeypatch):
    calls = {"n": 0}
    real = usd_mod.mass_properties

    def flaky(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == 3:
            raise RuntimeError("degenerate mesh")
        return real(*args, **kwargs)

    monkeypatch.setattr(usd_mod, "mass_properties", flaky)
    with pytest.raises(ExportError, match="USD export failed: degenerate mesh"):
        export_usd(_custom_asset(), tmp_path / "cab.usda")
    assert list(tmp_path.iterdir()) == []


def test_failure_to_verify_leaves_no_file_and_keeps_the_old_one(tmp_path, monkeypatch):
    asset = _custom_asset()
    path = export_usd(asset, tmp_path / "cab.usda")
    before = path.read_bytes()

    def bad(*args, **kwargs):
        raise ExportError("exported USD has 0 movable joints")

    monkeypatch.setattr(usd_mod, "_verify", bad)
    with pytest.raises(ExportError, match="0 movable joints"):
        export_usd(asset, path, state={"hinge": 1.0})
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cab.usda"]
    with pytest.raises(ExportError):
        export_usd(asset, tmp_path / "new.usda")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cab.usda"]
