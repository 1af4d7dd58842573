"""Mesh-input joint recovery (artlang_warp.asset.recover): screw decomposition, registration of
independently tessellated / sampled / noisy states, symmetric parts, base choice, graph building,
state loading, errors, the ``artlang recover`` CLI, and procedural assets."""

from __future__ import annotations

import json

import numpy as np
import pytest
import trimesh

from artlang_warp.asset.graph import JointType
from artlang_warp.asset.recover import (
    RecoveryResult,
    decompose_motion,
    load_state,
    recover_articulation,
    split_labelled_mesh,
    split_point_cloud,
)
from artlang_warp.asset.se3 import exp_se3, prismatic_twist, revolute_twist
from artlang_warp.errors import AssetError
from artlang_warp.eval.metrics import axis_angle_error, axis_position_error

AXIS_TOL_DEG = 1.0
PIVOT_TOL_M = 0.01
MOTION_TOL_DEG = 1.0
MOTION_TOL_M = 0.005


def _box(ext, ctr) -> trimesh.Trimesh:
    m = trimesh.creation.box(extents=ext)
    m.apply_translation(ctr)
    return m


def _cabinet() -> dict[str, trimesh.Trimesh]:
    """An open-front cabinet (+x front) with a door with a handle and a drawer with a pull."""
    body = trimesh.util.concatenate([
        _box([0.5, 0.02, 1.0], [0, -0.29, 0.5]), _box([0.5, 0.02, 1.0], [0, 0.29, 0.5]),
        _box([0.5, 0.6, 0.02], [0, 0, 0.01]), _box([0.5, 0.6, 0.02], [0, 0, 0.99]),
        _box([0.02, 0.6, 1.0], [-0.24, 0, 0.5])])
    door = trimesh.util.concatenate([_box([0.02, 0.56, 0.6], [0.26, 0, 0.68]), _box([0.03, 0.02, 0.1], [0.285, 0.2, 0.68])])
    drawer = trimesh.util.concatenate([_box([0.02, 0.56, 0.3], [0.26, 0, 0.2]), _box([0.4, 0.5, 0.02], [0.05, 0, 0.07]),
                                       _box([0.02, 0.02, 0.04], [0.28, 0, 0.2])])
    return {"body": body, "door": door, "drawer": drawer}


DOOR_AXIS, DOOR_PIVOT, DOOR_ANGLE = np.array([0.0, 0.0, 1.0]), np.array([0.27, -0.28, 0.0]), np.deg2rad(80.0)
DRAWER_AXIS, DRAWER_DIST = np.array([1.0, 0.0, 0.0]), 0.3


def _moved(state: dict, motions: dict) -> dict:
    out = {}
    for name, mesh in state.items():
        m = mesh.copy()
        if name in motions:
            m.apply_transform(motions[name])
        out[name] = m
    return out


@pytest.fixture(scope="module")
def cabinet_states():
    s0 = _cabinet()
    motions = {"door": exp_se3(revolute_twist(DOOR_AXIS, DOOR_PIVOT), DOOR_ANGLE),
               "drawer": exp_se3(prismatic_twist(DRAWER_AXIS), DRAWER_DIST)}
    # Subdivision re-tessellates state 1: no vertex correspondence by index or count.
    s1 = {k: v.subdivide() for k, v in _moved(s0, motions).items()}
    return s0, s1, motions


@pytest.fixture(scope="module")
def cabinet_result(cabinet_states):
    s0, s1, _ = cabinet_states
    return recover_articulation(s0, s1, labels={"door": "door", "drawer": "drawer"})


def _check_door(j):
    assert j.type is JointType.REVOLUTE
    assert axis_angle_error(j.axis, DOOR_AXIS) < AXIS_TOL_DEG
    assert axis_position_error(j.axis, j.pivot, DOOR_AXIS, DOOR_PIVOT) < PIVOT_TOL_M
    # The magnitude's sign goes with the canonical axis: +z here, opening by +80°.
    assert abs(np.rad2deg(j.magnitude * np.sign(j.axis @ DOOR_AXIS)) - 80.0) < MOTION_TOL_DEG


def _check_drawer(j):
    assert j.type is JointType.PRISMATIC
    assert axis_angle_error(j.axis, DRAWER_AXIS) < AXIS_TOL_DEG
    assert abs(j.magnitude * np.sign(j.axis @ DRAWER_AXIS) - DRAWER_DIST) < MOTION_TOL_M


# ------------------------------------------------------------------------- decomposition
def test_decompose_revolute_pivot_is_least_squares_and_near_the_part():
    axis, pivot, angle = np.array([0.0, 0.6, 0.8]), np.array([0.3, -0.2, 0.5]), 1.1
    m = exp_se3(revolute_twist(axis, pivot), angle)
    near = pivot + 2.0 * axis + np.array([0.0, 0.8, -0.6]) * 0.1
    u, p, mag = decompose_motion(m[:3, :3], m[:3, 3], "revolute", near=near)
    assert np.allclose(u, axis) and mag == pytest.approx(angle)
    assert axis_position_error(u, p, axis, pivot) < 1e-9
    # The reported point of the axis line is the one nearest ``near``.
    assert np.allclose(p, pivot + 2.0 * axis, atol=1e-9)


def test_decompose_canonical_sign_and_near_pi():
    axis, pivot = np.array([0.0, 0.0, -1.0]), np.array([1.0, 2.0, 0.0])
    m = exp_se3(revolute_twist(axis, pivot), np.pi - 1e-4)
    u, p, mag = decompose_motion(m[:3, :3], m[:3, 3], JointType.REVOLUTE)
    assert np.allclose(u, [0, 0, 1]) and mag == pytest.approx(-(np.pi - 1e-4), abs=1e-6)
    assert axis_position_error(u, p, axis, pivot) < 1e-6
    u, p, mag = decompose_motion(np.eye(3), np.array([0.0, -0.2, 0.0]), "prismatic")
    assert np.allclose(u, [0, 1, 0]) and mag == pytest.approx(-0.2) and p is None
    u, p, mag = decompose_motion(np.eye(3), np.zeros(3), "fixed")
    assert not u.any() and p is None and mag == 0.0


# ---------------------------------------------------------------------------- recovery
def test_cabinet_joints_are_recovered(cabinet_result):
    res = cabinet_result
    assert isinstance(res, RecoveryResult)
    assert res.base == "body" and res.graph.root == "body"
    _check_door(res.joint("door"))
    _check_drawer(res.joint("drawer"))
    for j in res.joints:
        assert 0.9 <= j.confidence <= 1.0 and not j.low_confidence, j.reasons
        assert 0.0 <= j.inlier_fraction <= 1.0 and j.rmse >= 0.0


def test_built_graph_reproduces_the_second_state(cabinet_states, cabinet_result):
    s0, _, motions = cabinet_states
    g = cabinet_result.graph
    assert g.parts["door"].label == "door"
    for j in g.joints:
        assert np.allclose(j.J0, np.eye(4)) and j.q0 == 0.0 and j.rest == 0.0
        assert j.lower == min(0.0, j.q1) and j.upper == max(0.0, j.q1)
        assert j.normalized(j.q1) == 1.0 and j.confidence is not None
        assert j.attributes["low_confidence"] is False
        assert np.allclose(g.parts[j.child].vertices, s0[j.child].vertices)
    posed = g.posed_vertices({j.name: j.q1 for j in g.movable_joints})
    for name, m in motions.items():
        truth = s0[name].vertices @ m[:3, :3].T + m[:3, 3]
        assert np.sqrt(np.mean(np.sum((posed[name] - truth) ** 2, axis=1))) < 0.005


def test_recovery_is_deterministic_for_a_seed(cabinet_states):
    s0, s1, _ = cabinet_states
    a = recover_articulation(s0, s1, seed=3)
    b = recover_articulation(s0, s1, seed=3)
    for ja, jb in zip(a.joints, b.joints):
        assert ja.type is jb.type and np.array_equal(ja.axis, jb.axis) and ja.magnitude == jb.magnitude


@pytest.mark.parametrize("noise", [0.0, 0.001, 0.005])
def test_point_clouds_with_part_ids_and_noise(cabinet_states, noise):
    s0, s1, _ = cabinet_states
    rng = np.random.default_rng(7)

    def cloud(state):
        pts, ids = [], []
        for k, m in enumerate(state.values()):
            p, _ = trimesh.sample.sample_surface(m, 6000, seed=int(rng.integers(1 << 30)))
            pts.append(p + rng.normal(0.0, noise, p.shape))
            ids.append(np.full(len(p), k))
        return split_point_cloud(np.concatenate(pts), np.concatenate(ids), names=list(state))

    res = recover_articulation(cloud(s0), cloud(s1))
    door, drawer = res.joint("door"), res.joint("drawer")
    tol = 1.0 + 400.0 * noise  # graceful: a degree and a half at 1 mm, three at 5 mm
    assert door.type is JointType.REVOLUTE and axis_angle_error(door.axis, DOOR_AXIS) < tol
    assert axis_position_error(door.axis, door.pivot, DOOR_AXIS, DOOR_PIVOT) < PIVOT_TOL_M + 2 * noise
    assert drawer.type is JointType.PRISMATIC and axis_angle_error(drawer.axis, DRAWER_AXIS) < tol
    assert not door.low_confidence and not drawer.low_confidence
    assert res.graph.parts["door"].faces.shape == (0, 3)  # point-cloud parts keep their points


def test_still_part_is_fixed_and_explicit_base(cabinet_states):
    s0, s1, _ = cabinet_states
    s0 = dict(s0, knob=_box([0.03, 0.05, 0.05], [0.26, 0.2, 0.2]))
    s1 = dict(s1, knob=_box([0.03, 0.05, 0.05], [0.26, 0.2, 0.2]).subdivide())
    res = recover_articulation(s0, s1)
    assert res.base == "body" and res.joint("knob").type is JointType.FIXED
    res = recover_articulation(s0, s1, base="drawer")
    assert res.base == "drawer" and np.allclose(res.base_motion[:3, 3], [DRAWER_DIST, 0, 0], atol=0.005)
    assert any("moved" in w for w in res.warnings)
    # Relative to the drawer, the body slides back by the drawer's travel.
    body = res.joint("body")
    assert body.type is JointType.PRISMATIC and axis_angle_error(body.axis, DRAWER_AXIS) < AXIS_TOL_DEG
    assert abs(abs(body.magnitude) - DRAWER_DIST) < MOTION_TOL_M
    # A plain slab door as the base reads as 80° about its hinge or 100° about its middle: the
    # choice is either right or every joint says the base was ambiguous.
    res = recover_articulation(s0, s1, base="door")
    body = res.joint("body")
    right = axis_position_error(body.axis, body.pivot, DOOR_AXIS, DOOR_PIVOT) < PIVOT_TOL_M
    assert right or all(j.low_confidence for j in res.joints)


def test_whole_object_moved_between_observations(cabinet_states):
    s0, s1, _ = cabinet_states
    carry = exp_se3(revolute_twist([0, 0, 1], [1.0, 0.5, 0.0]), 0.4) @ exp_se3(prismatic_twist([0, 1, 0]), 0.2)
    s1 = _moved(s1, {n: carry for n in s1})
    res = recover_articulation(s0, s1, base="body")
    assert np.allclose(res.base_motion, carry, atol=0.01)
    _check_door(res.joint("door"))
    _check_drawer(res.joint("drawer"))


def test_handle_is_attached_to_its_door(cabinet_states):
    s0, s1, motions = cabinet_states
    handle = _box([0.02, 0.035, 0.12], [0.28, -0.2, 0.68])
    s0 = dict(s0, handle=handle)
    s1 = dict(s1, handle=handle.copy().apply_transform(motions["door"]).subdivide())
    res = recover_articulation(s0, s1)
    j = res.joint("handle")
    assert j.type is JointType.FIXED and j.parent == "door" and not j.low_confidence, j.reasons
    assert res.driving("handle") is res.joint("door")
    g = res.graph
    assert g.parent_joint("handle").parent == "door" and g.parent_joint("handle").attributes["moves_with"] == "door"
    door = g.parent_joint("door")
    posed = g.posed_vertices({door.name: door.q1})
    truth = handle.vertices @ motions["door"][:3, :3].T + motions["door"][:3, 3]
    assert np.abs(posed["handle"] - truth).max() < 0.005
    star = recover_articulation(s0, s1, attach=False)
    h = star.joint("handle")
    assert h.parent == "body" and h.type is JointType.REVOLUTE
    assert axis_position_error(h.axis, h.pivot, DOOR_AXIS, DOOR_PIVOT) < PIVOT_TOL_M


def test_symmetric_slab_door_prefers_the_hinge_on_its_edge():
    """A plain slab fits four readings equally; the plausibility prior keeps the edge hinge."""
    body = _box([0.4, 0.6, 1.0], [-0.2, 0.25, 0.5])
    door = _box([0.02, 0.5, 1.0], [0.01, 0.25, 0.5])
    pivot = np.array([0.02, 0.0, 0.0])
    m = exp_se3(revolute_twist([0, 0, 1], pivot), np.deg2rad(70))
    s0 = {"body": body, "door": door}
    s1 = {"body": body.subdivide(), "door": door.copy().apply_transform(m).subdivide()}
    j = recover_articulation(s0, s1).joint("door")
    assert j.type is JointType.REVOLUTE and axis_angle_error(j.axis, [0, 0, 1]) < AXIS_TOL_DEG
    assert axis_position_error(j.axis, j.pivot, [0, 0, 1], pivot) < PIVOT_TOL_M
    assert len(j.alternatives) >= 1  # the symmetric readings are reported...
    assert not j.low_confidence, j.reasons  # ...but the edge hinge wins clearly


def test_hinge_polish_recovers_a_door_slid_in_its_own_plane():
    """Noisy scans of a thick slab door: a motion whose hinge line sits 2.5 cm off (the door slid
    along its own width in state 1, which trimmed point-to-plane ICP barely feels) is polished back
    onto the hinge, and a correct motion stays put."""
    from artlang_warp.asset.recover import polish_turn
    from artlang_warp.asset.registration import PairRegistration, sample_geometry, sampling_floor
    from artlang_warp.config import DEFAULT_RECOVERY as cfg

    rng = np.random.default_rng(4)
    door = _box([0.055, 0.5, 1.7], [0.0275, 0.25, 0.85])
    pivot, angle = np.array([0.055, 0.0, 0.0]), np.deg2rad(105.0)
    m = exp_se3(revolute_twist([0, 0, 1], pivot), angle)
    clouds = [trimesh.sample.sample_surface(door, 4000, seed=i)[0] + rng.normal(0, 0.005, (4000, 3)) for i in range(2)]
    clouds[1] = clouds[1] @ m[:3, :3].T + m[:3, 3]
    s0, s1 = (sample_geometry(c, 4000, rng) for c in clouds)
    floor = 0.5 * (sampling_floor(s0, rng, trim=cfg.fit_trim) + sampling_floor(s1, rng, trim=cfg.fit_trim))
    reg = PairRegistration(s0, s1, rng=rng, floor=floor, config=cfg)
    width_1 = m[:3, :3] @ np.array([0.0, 1.0, 0.0])  # the door's width direction at state 1
    for offset, tol in ((0.025, 0.005), (-0.025, 0.005), (0.0, 0.005)):
        start = reg.evaluate(m[:3, :3], m[:3, 3] + offset * width_1)
        polished = polish_turn(reg, start, s0.points, floor, cfg)
        assert polished.fit <= start.fit
        u, p, mag = decompose_motion(polished.rotation, polished.translation, "revolute")
        assert axis_angle_error(u, [0, 0, 1]) < 1e-6  # the axis is held
        assert axis_position_error(u, p, [0, 0, 1], pivot) < tol, (offset, p)
        assert abs(np.rad2deg(abs(mag)) - 105.0) < MOTION_TOL_DEG


@pytest.mark.parametrize("spec", [("washing_machine", 90), ("toilet", 13)])
def test_axes_snap_to_the_object_axes(spec):
    """Round doors and lids fit almost the same whatever small spin about their normal ICP lands on;
    snapping re-reads each hinge about the object's axis it is within a few degrees of."""
    from dataclasses import replace

    from artlang_warp.config import DEFAULT_RECOVERY
    from artlang_warp.data.procedural import generate

    pa = generate(*spec)
    s0, s1 = pa.states(independent=True)
    truth = {j.child: pa.graph.joint_world(j, pa.state_configurations[0])[0] for j in pa.graph.movable_joints}
    errors = {}
    for snap in (0.0, DEFAULT_RECOVERY.snap_deg):
        res = recover_articulation(s0, s1, frame=pa.graph.frame, config=replace(DEFAULT_RECOVERY, snap_deg=snap))
        errors[snap] = {j.child: axis_angle_error(j.axis, truth[j.child]) for j in res.joints
                        if j.child in truth and j.type is not JointType.FIXED}
    assert max(errors[0.0].values()) > 0.05  # the free reading is a little off...
    assert max(errors[DEFAULT_RECOVERY.snap_deg].values()) < 0.01  # ...the snapped one is exact


def test_a_half_turn_opens_away_from_the_body(partnet_dir):
    """PartNet 12036's fridge doors turn 180°: ±180° end in the same place, and the recovered sweep is
    the one that keeps each door out of the body (half-way poses match the true ones)."""
    from artlang_warp.eval.alignment import partnet_case

    case = partnet_case(partnet_dir / "12036")
    res = recover_articulation(case.state0, case.state1, frame=case.graph.frame, seed=8)
    half_true = case.graph.posed_vertices({j: 0.5 * (case.q0[j] + case.q1[j]) for j in case.q0})
    half = res.graph.posed_vertices({j.name: 0.5 * j.magnitude for j in res.joints if j.type is JointType.REVOLUTE})
    for door in ("link_0", "link_1"):
        assert abs(abs(res.driving(door).magnitude) - np.pi) < np.deg2rad(1)
        assert np.abs(half[door] - half_true[door]).max() < 0.01, door


def test_a_truly_tilted_hinge_is_not_snapped():
    body = _box([0.4, 0.6, 1.0], [-0.2, 0.25, 0.5])
    door = _box([0.02, 0.5, 1.0], [0.01, 0.25, 0.5])
    pivot = np.array([0.02, 0.0, 0.0])
    tilt = np.array([np.sin(np.deg2rad(3.0)), 0.0, np.cos(np.deg2rad(3.0))])
    m = exp_se3(revolute_twist(tilt, pivot), np.deg2rad(70))
    s0 = {"body": body, "door": door}
    s1 = {"body": body.subdivide(), "door": door.copy().apply_transform(m).subdivide()}
    j = recover_articulation(s0, s1).joint("door")
    assert axis_angle_error(j.axis, tilt) < 0.5 < axis_angle_error(j.axis, [0, 0, 1])


def test_spun_round_knob_is_flagged_not_silently_wrong():
    body = _box([0.4, 0.6, 0.6], [-0.2, 0.0, 0.3])
    knob = trimesh.creation.cylinder(radius=0.03, height=0.02, sections=48)
    knob.apply_transform(exp_se3(revolute_twist([0, 1, 0], [0, 0, 0]), np.pi / 2))  # axis along x
    knob.apply_translation([0.01, 0.0, 0.3])
    spin = exp_se3(revolute_twist([1, 0, 0], [0.0, 0.0, 0.3]), np.deg2rad(90))
    s0 = {"body": body, "knob": knob}
    s1 = {"body": body.subdivide(), "knob": knob.copy().apply_transform(spin).subdivide()}
    j = recover_articulation(s0, s1).joint("knob")
    assert j.low_confidence and any("symmetric" in r for r in j.reasons)


def test_labelled_single_mesh_per_state(cabinet_states):
    s0, s1, _ = cabinet_states

    def merged(state):
        mesh = trimesh.util.concatenate(list(state.values()))
        labels = np.concatenate([np.full(len(m.faces), n, dtype=object) for n, m in state.items()])
        return mesh, labels

    m0, l0 = merged(s0)
    m1, l1 = merged(s1)
    parts0 = split_labelled_mesh(m0, l0)
    assert set(parts0) == set(s0) and len(parts0["door"].faces) == len(s0["door"].faces)
    res = recover_articulation(parts0, split_labelled_mesh(m1, l1))
    _check_door(res.joint("door"))


def test_split_labelled_mesh_mapping_and_errors():
    mesh = _box([1, 1, 1], [0, 0, 0])
    parts = split_labelled_mesh(mesh, {"a": list(range(6)), "b": list(range(6, 12))})
    assert len(parts["a"].faces) == 6 and len(parts["b"].vertices) <= 8
    with pytest.raises(AssetError, match="shares faces"):
        split_labelled_mesh(mesh, {"a": [0, 1], "b": [1, 2]})
    with pytest.raises(AssetError, match="out of range"):
        split_labelled_mesh(mesh, {"a": [99]})
    with pytest.raises(AssetError, match="face labels"):
        split_labelled_mesh(mesh, [0, 1])
    assert set(split_labelled_mesh(mesh, np.arange(12) % 2)) == {"part_0", "part_1"}


def test_load_state_layouts(tmp_path, cabinet_states):
    s0, _, _ = cabinet_states
    folder = tmp_path / "folder"
    folder.mkdir()
    for name, m in s0.items():
        m.export(folder / f"{name}.obj")
    np.save(folder / "cloud.npy", np.random.default_rng(0).random((50, 3)))
    (folder / "notes.txt").write_text("ignored")
    st = load_state(folder)
    assert set(st) == {"body", "door", "drawer", "cloud"} and st["cloud"].shape == (50, 3)
    assert len(st["door"].faces) == len(s0["door"].faces)

    mesh = trimesh.util.concatenate(list(s0.values()))
    sizes = np.cumsum([0] + [len(m.faces) for m in s0.values()])
    mesh.export(tmp_path / "sidecar.ply")
    (tmp_path / "sidecar.parts.json").write_text(json.dumps(
        {n: list(range(int(sizes[i]), int(sizes[i + 1]))) for i, n in enumerate(s0)}))
    st = load_state(tmp_path / "sidecar.ply")
    assert {n: len(m.faces) for n, m in st.items()} == {n: len(m.faces) for n, m in s0.items()}

    tagged = mesh.copy()
    tagged.face_attributes["part"] = np.repeat(np.arange(len(s0)), np.diff(sizes))
    tagged.export(tmp_path / "tagged.ply")
    st = load_state(tmp_path / "tagged.ply")
    assert sorted(st) == ["part_0", "part_1", "part_2"] and len(st["part_1"].faces) == len(s0["door"].faces)

    scene = trimesh.Scene()
    for n, m in s0.items():
        scene.add_geometry(m, geom_name=n, node_name=n)
    scene.export(tmp_path / "scene.glb")
    st = load_state(tmp_path / "scene.glb")
    assert set(st) == set(s0)
    assert np.allclose(st["door"].bounds, s0["door"].bounds, atol=1e-5)

    pts = np.random.default_rng(1).random((30, 3))
    np.savez(tmp_path / "cloud.npz", points=pts, part_ids=np.arange(30) % 3, part_names=np.array(["a", "b", "c"]))
    st = load_state(tmp_path / "cloud.npz")
    assert sorted(st) == ["a", "b", "c"] and len(st["a"]) == 10

    s0["door"].export(tmp_path / "plain.stl")
    with pytest.raises(AssetError, match="no part labels"):
        load_state(tmp_path / "plain.stl")
    with pytest.raises(AssetError, match="not found"):
        load_state(tmp_path / "missing")
    (tmp_path / "empty").mkdir()
    with pytest.raises(AssetError, match="holds no part meshes"):
        load_state(tmp_path / "empty")


def test_input_errors(cabinet_states):
    s0, s1, _ = cabinet_states
    with pytest.raises(AssetError, match="same parts"):
        recover_articulation(s0, {k: v for k, v in s1.items() if k != "door"})
    with pytest.raises(AssetError, match="base 'lid'"):
        recover_articulation(s0, s1, base="lid")
    with pytest.raises(AssetError, match="at least two parts"):
        recover_articulation({"a": s0["door"]}, {"a": s1["door"]})
    with pytest.raises(AssetError, match="no geometry"):
        recover_articulation(dict(s0, x=np.zeros((0, 3))), dict(s1, x=np.zeros((0, 3))))
    with pytest.raises(AssetError, match=r"\(N, 3\)"):
        recover_articulation(dict(s0, x=np.zeros((10, 2))), dict(s1, x=np.zeros((10, 2))))
    with pytest.raises(AssetError, match="unknown parts"):
        recover_articulation(s0, s1, labels={"lid": "lid"})


# -------------------------------------------------------------------------------- CLI
def test_cli_recover_then_info(tmp_path, cabinet_states, capsys):
    from artlang_warp.cli.main import main

    s0, s1, _ = cabinet_states
    for k, st in ((0, s0), (1, s1)):
        d = tmp_path / f"state{k}"
        d.mkdir()
        for name, m in st.items():
            m.export(d / f"{name}.ply")
    (tmp_path / "labels.json").write_text(json.dumps({"door": "left door"}))
    out = tmp_path / "asset"
    rc = main(["recover", str(tmp_path / "state0"), str(tmp_path / "state1"), "--labels",
               str(tmp_path / "labels.json"), "--out", str(out)])
    assert rc == 0 and (out / "asset.json").is_file()
    capsys.readouterr()
    assert main(["info", str(out), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    joints = {j["child"]: j for j in info["joints"]}
    assert info["root"] == "body" and set(joints) == {"door", "drawer"}
    assert joints["door"]["type"] == "revolute" and joints["drawer"]["type"] == "prismatic"
    assert axis_angle_error(joints["door"]["axis"], DOOR_AXIS) < AXIS_TOL_DEG
    assert axis_position_error(joints["door"]["axis"], joints["door"]["pivot"], DOOR_AXIS, DOOR_PIVOT) < PIVOT_TOL_M
    assert joints["door"]["low_confidence"] is False and joints["door"]["confidence"] > 0.5
    assert {p["name"]: p["label"] for p in info["parts"]}["door"] == "left door"


def test_cli_recover_errors_are_one_line(tmp_path, capsys):
    from artlang_warp.cli.main import main

    rc = main(["recover", str(tmp_path / "nope0"), str(tmp_path / "nope1"), "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "not found" in err


# ------------------------------------------------------------------------ procedural
def _procedural():
    try:
        from artlang_warp.data import procedural
    except ImportError as exc:  # the generator is optional for the recovery tests
        pytest.skip(f"procedural generator not available: {exc}")
    return procedural


def _true_joints(pa):
    c0, _ = pa.state_configurations
    out = {}
    for j in pa.graph.movable_joints:
        if pa.graph.parent_joint(j.parent) is None or not pa.graph.is_movable(j.parent):
            axis, pivot = pa.graph.joint_world(j, c0)
            out[j.child] = (j, axis, pivot)
    return out


@pytest.mark.parametrize("category,seed", [("cabinet", 0), ("microwave", 1), ("dresser", 2), ("fridge", 3)])
def test_procedural_assets_independent_states(category, seed):
    pa = _procedural().generate(category, seed)
    s0, s1 = pa.states(independent=True)
    res = recover_articulation(s0, s1, seed=seed)
    assert res.base == pa.graph.root
    checked = 0
    for child, (gj, axis, pivot) in _true_joints(pa).items():
        rj = res.joint(child)
        if rj.low_confidence:
            continue  # flagged joints may be wrong; the benchmark checks that they are the wrong ones
        assert (rj.type is gj.type) or (rj.type.is_rotational and gj.type.is_rotational), child
        assert axis_angle_error(rj.axis, axis) < AXIS_TOL_DEG, child
        if gj.type.is_rotational:
            assert axis_position_error(rj.axis, rj.pivot, axis, pivot) < PIVOT_TOL_M, child
        checked += 1
    assert checked >= 1
