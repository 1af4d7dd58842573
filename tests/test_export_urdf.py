"""Language-annotated URDF export: load-back through our loader, yourdfpy and Newton; annotations; atomicity.

Every PartNet-Mobility object in ../shared is exported once (module fixture); the exporter renames
links and joints from their labels, so comparisons map names through ``export_layout(graph)``.
"""

from __future__ import annotations

import json
import math
import re
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from artlang_warp.asset import ArticulationGraph, Asset, Frame, Joint, JointType, Part, load_asset
from artlang_warp.asset.se3 import make_transform, prismatic_twist, revolute_twist, transform_inverse
from artlang_warp.asset.urdf_loader import load_urdf
from artlang_warp.errors import ExportError
from artlang_warp.exporters import ARTLANG_NS, export_layout, export_urdf
from artlang_warp.exporters import urdf as urdf_mod

from conftest import partnet_ids

POSE_TOL = 1e-9
"""float64 path (our loader, yourdfpy): export frames and meshes are written with 17 significant digits."""
NEWTON_TOL = 2e-5
"""Newton holds transforms in float32."""

PARTNET = partnet_ids()
PIDS = PARTNET or [pytest.param("none", marks=pytest.mark.skip("no PartNet-Mobility data"))]
NS = f"{{{ARTLANG_NS}}}"


def _load_quiet(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_asset(path)


@pytest.fixture(scope="module")
def exported(partnet_dir, tmp_path_factory):
    """pid → (original asset, exported URDF path, the export reloaded by our loader, layout)."""
    root = tmp_path_factory.mktemp("urdf_export")
    out = {}
    for pid in PARTNET:
        asset = _load_quiet(partnet_dir / pid)
        path = export_urdf(asset, root / pid / f"obj_{pid}.urdf")
        graph, robot = load_urdf(path)
        out[pid] = (asset, path, Asset(graph=graph, name=robot, source=str(path)), export_layout(asset.graph))
    return out


def _random_cfg(graph, rng) -> dict[str, float]:
    q = {}
    for j in graph.movable_joints:
        lo, hi = (j.lower, j.upper) if j.lower is not None else (-math.pi, math.pi)
        q[j.name] = float(rng.uniform(lo, hi))
    return q


def _export_frames(graph, layout, q) -> dict[str, np.ndarray]:
    """Where each export frame E_k sits at configuration q: T_k(q) T_k(0)⁻¹ E_k."""
    world = graph.fk(q)
    zero = graph.fk({j.name: 0.0 for j in graph.movable_joints})
    return {n: world[n] @ transform_inverse(zero[n]) @ layout.frames[n] for n in graph.parts}


def _quat_matrix(qx, qy, qz, qw) -> np.ndarray:
    return np.array([
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
        [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
        [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)],
    ])


def _pose(row) -> np.ndarray:
    return make_transform(_quat_matrix(*[float(x) for x in row[3:7]]), [float(x) for x in row[:3]])


def _lines_equal(a_axis, a_point, b_axis, b_point, tol):
    """Two rotation axes given as (direction, point) describe the same oriented line."""
    np.testing.assert_allclose(a_axis, b_axis, atol=tol)
    d = np.asarray(b_point) - np.asarray(a_point)
    np.testing.assert_allclose(d - a_axis * np.dot(d, a_axis), 0.0, atol=tol)


# -------------------------------------------------------------------------------- files & XML
@pytest.mark.parametrize("pid", PIDS)
def test_export_writes_urdf_meshes_sidecar_and_annotations(exported, pid):
    asset, path, _, lay = exported[pid]
    g = asset.graph
    text = path.read_text(encoding="utf-8")
    assert re.search(rf'<robot xmlns:artlang="{re.escape(ARTLANG_NS)}"', text)
    root = ET.fromstring(text)
    links = {el.get("name"): el for el in root.findall("link")}
    assert sorted(links) == sorted(lay.link_names.values())
    meshes = sorted(p.name for p in (path.parent / f"{path.stem}_meshes").iterdir())
    assert meshes == sorted(f"{lay.link_names[n]}.obj" for n, p in g.parts.items() if p.has_geometry)
    for name, part in g.parts.items():
        ann = links[lay.link_names[name]].find(f"{NS}part")
        assert ann is not None and ann.get("source_name") == name
        assert ann.get("label") == part.label and ann.get("raw_label") == part.raw_label
    for j in g.joints:
        el = root.find(f"joint[@name='{lay.joint_names[j.name]}']")
        assert el.get("type") == j.type.value
        assert el.find(f"{NS}joint").get("source_name") == j.name
        if j.lower is not None:
            lim = el.find("limit")
            assert (float(lim.get("lower")), float(lim.get("upper"))) == (j.lower, j.upper)
    assert root.find(f"{NS}frame").attrib == {"up": "+z", "front": "-x"}
    assert root.find(f"{NS}state") is None

    sidecar = json.loads(path.with_name(f"{path.stem}.artlang.json").read_text(encoding="utf-8"))
    assert sidecar["format"] == "artlang-urdf-sidecar" and sidecar["robot"] == asset.name
    assert sidecar["frame"] == {"up": "+z", "front": "-x"} and sidecar["state"] is None
    assert [(d["link"], d["source_name"], d["label"], d["movable"]) for d in sidecar["links"]] == [
        (lay.link_names[n], n, p.label, g.is_movable(n)) for n, p in g.parts.items()]
    assert [(d["joint"], d["source_name"], d["type"]) for d in sidecar["joints"]] == [
        (lay.joint_names[j.name], j.name, j.type.value) for j in g.joints]
    assert sidecar["meta"] == asset.meta
    # the staging folder is gone
    assert sorted(p.name for p in path.parent.iterdir()) == sorted(
        [path.name, f"{path.stem}_meshes", f"{path.stem}.artlang.json"])


# ------------------------------------------------------------------------------ our loader
@pytest.mark.parametrize("pid", PIDS)
def test_reload_with_our_loader_has_the_same_joints(exported, pid):
    asset, _, back, lay = exported[pid]
    g, h = asset.graph, back.graph
    assert len(h.joints) == len(g.joints) and h.part_count == g.part_count
    info_a = {j["name"]: j for j in asset.info()["joints"]}
    info_b = {j["name"]: j for j in back.info()["joints"]}
    for j in g.joints:
        a, b = info_a[j.name], info_b[lay.joint_names[j.name]]
        assert b["type"] == a["type"]
        assert (b["lower"], b["upper"]) == (a["lower"], a["upper"])
        assert (b["q0"], b["q1"], b["rest"]) == (a["q0"], a["q1"], a["rest"])
        assert (b["parent"], b["child"]) == (lay.link_names[j.parent], lay.link_names[j.child])
        np.testing.assert_allclose(b["axis"], a["axis"], atol=POSE_TOL)
        if a["pivot"] is not None:
            _lines_equal(np.array(a["axis"]), a["pivot"], np.array(b["axis"]), b["pivot"], POSE_TOL)
        else:
            assert b["pivot"] is None
        if j.movable:
            assert h.joint(lay.joint_names[j.name]).attributes["source_name"] == j.name
    for n, p in g.parts.items():
        q = h.parts[lay.link_names[n]]
        assert (q.label, q.raw_label) == (p.label, p.raw_label)
        assert q.attributes == p.attributes
    assert h.frame.to_json() == g.frame.to_json()
    assert not hasattr(h, "recorded_state")


@pytest.mark.parametrize("pid", PIDS)
def test_reloaded_export_poses_like_the_original(exported, pid):
    asset, _, back, lay = exported[pid]
    g, h = asset.graph, back.graph
    rng = np.random.default_rng(int(pid))
    for _ in range(6):
        q = _random_cfg(g, rng)
        want = g.posed_vertices(q)
        got = h.posed_vertices({lay.joint_names[k]: v for k, v in q.items()})
        for n in g.parts:
            assert got[lay.link_names[n]].shape == want[n].shape
            np.testing.assert_allclose(got[lay.link_names[n]], want[n], atol=POSE_TOL, rtol=0, err_msg=n)
        np.testing.assert_array_equal(h.parts[lay.link_names[n]].faces, g.parts[n].faces)


# --------------------------------------------------------------------------------- yourdfpy
_YOURDFPY_TYPES = {"revolute": "revolute", "continuous": "continuous", "prismatic": "prismatic", "fixed": "fixed"}


@pytest.mark.parametrize("pid", PIDS)
def test_yourdfpy_reads_the_export(exported, pid):
    import yourdfpy

    asset, path, _, lay = exported[pid]
    g = asset.graph
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = yourdfpy.URDF.load(str(path), build_scene_graph=True, load_meshes=True)
    assert len(u.robot.joints) == len(g.joints)
    assert u.base_link == lay.link_names[g.root]
    zero = {lay.joint_names[j.name]: 0.0 for j in g.movable_joints}
    u.update_cfg(zero)
    info = {j["name"]: j for j in asset.info()["joints"]}
    for j in g.joints:
        yj = u.joint_map[lay.joint_names[j.name]]
        assert yj.type == _YOURDFPY_TYPES[j.type.value]
        assert (yj.parent, yj.child) == (lay.link_names[j.parent], lay.link_names[j.child])
        if j.lower is not None:
            assert (yj.limit.lower, yj.limit.upper) == (j.lower, j.upper)
        elif j.movable:
            assert yj.limit is None or yj.limit.lower is None
        if j.movable:
            assert abs(np.linalg.norm(yj.axis) - 1.0) < 1e-12
            # the joint frame is the child's link frame at q = 0: its axis in the base frame at rest
            tf = u.get_transform(frame_to=yj.child, frame_from=u.base_link)
            np.testing.assert_allclose(tf[:3, :3] @ yj.axis, info[j.name]["axis"], atol=POSE_TOL)
    rng = np.random.default_rng(int(pid) + 1)
    for k in range(4):
        q = _random_cfg(g, rng)
        u.update_cfg({lay.joint_names[n]: v for n, v in q.items()})
        want = _export_frames(g, lay, q)
        for n in g.parts:
            np.testing.assert_allclose(u.get_transform(frame_to=lay.link_names[n], frame_from=u.base_link), want[n],
                                       atol=POSE_TOL, rtol=0, err_msg=n)
        if k == 0:
            np.testing.assert_allclose(u.scene.bounds, asset.bounds(q), atol=POSE_TOL)


# ------------------------------------------------------------------------------------ Newton
@pytest.fixture(scope="module")
def newton_mod():
    from artlang_warp.sim.loadback import import_newton

    return import_newton()


def _newton_fk(wp, newton, model, values: dict[str, float]) -> np.ndarray:
    jq = model.joint_q.numpy().copy()
    starts = model.joint_q_start.numpy()
    for label, v in values.items():
        jq[starts[model.joint_label.index(label)]] = v
    state = model.state()
    newton.eval_fk(model, wp.array(jq, dtype=wp.float32, device=model.device), model.joint_qd, state)
    return state.body_q.numpy()


@pytest.mark.parametrize("pid", PIDS)
def test_newton_reads_the_export(exported, newton_mod, pid):
    wp, newton = newton_mod
    asset, path, _, lay = exported[pid]
    g = asset.graph
    builder = newton.ModelBuilder()
    builder.add_urdf(str(path), floating=False)
    model = builder.finalize(device="cpu")
    robot = asset.name
    labels = model.joint_label
    types = model.joint_type.numpy()
    kinds = {int(newton.JointType.REVOLUTE): "revolute", int(newton.JointType.PRISMATIC): "prismatic",
             int(newton.JointType.FIXED): "fixed"}
    movable_newton = sum(kinds.get(int(t)) in ("revolute", "prismatic") for t in types)
    assert movable_newton == len(g.movable_joints)
    qd = model.joint_qd_start.numpy()
    lower, upper, axes = model.joint_limit_lower.numpy(), model.joint_limit_upper.numpy(), model.joint_axis.numpy()
    x_p, parents = model.joint_X_p.numpy(), model.joint_parent.numpy()
    rest = _newton_fk(wp, newton, model, {})
    info = {j["name"]: j for j in asset.info()["joints"]}
    for j in g.joints:
        i = labels.index(f"{robot}/{lay.joint_names[j.name]}")
        want = {"continuous": "revolute"}.get(j.type.value, j.type.value)
        assert kinds[int(types[i])] == want
        if not j.movable:
            continue
        d = int(qd[i])
        if j.lower is not None:
            np.testing.assert_allclose([lower[d], upper[d]], [j.lower, j.upper], atol=NEWTON_TOL)
        else:
            assert lower[d] <= -1e9 and upper[d] >= 1e9
        parent_pose = _pose(rest[parents[i]]) if parents[i] >= 0 else np.eye(4)
        axis_w = parent_pose[:3, :3] @ _pose(x_p[i])[:3, :3] @ axes[d]
        np.testing.assert_allclose(axis_w, info[j.name]["axis"], atol=NEWTON_TOL)
    bodies = model.body_label
    rng = np.random.default_rng(int(pid) + 2)
    for _ in range(3):
        q = _random_cfg(g, rng)
        body_q = _newton_fk(wp, newton, model, {f"{robot}/{lay.joint_names[n]}": v for n, v in q.items()})
        want = _export_frames(g, lay, q)
        for n in g.parts:
            got = _pose(body_q[bodies.index(f"{robot}/{lay.link_names[n]}")])
            np.testing.assert_allclose(got, want[n], atol=NEWTON_TOL, err_msg=n)


def test_export_with_newton_verification(exported, tmp_path):
    pid = next(iter(exported))
    asset = exported[pid][0]
    path = export_urdf(asset, tmp_path / "v.urdf", verify_newton=True)
    assert path.is_file()


# ------------------------------------------------------------------------- state & custom asset
def test_state_is_recorded_and_restored(exported, tmp_path):
    pid = next(iter(exported))
    asset, _, _, lay = exported[pid]
    g = asset.graph
    j = g.movable_joints[0]
    value = j.rest + 0.5 * ((j.upper if j.upper is not None else 1.0) - j.rest)
    path = export_urdf(asset, tmp_path / "s.urdf", state={j.name: value})
    root = ET.fromstring(path.read_bytes())
    st = root.find(f"{NS}state")
    assert st is not None
    recorded = {q.get("joint"): float(q.get("value")) for q in st.findall(f"{NS}q")}
    want = {lay.joint_names[n]: v for n, v in g.configuration({j.name: value}).items()}
    assert recorded == want
    graph, _ = load_urdf(path)
    assert graph.recorded_state == want
    sidecar = json.loads((tmp_path / "s.artlang.json").read_text(encoding="utf-8"))
    assert sidecar["state"] == want


def _custom_asset() -> Asset:
    import trimesh

    box = trimesh.creation.box(extents=(1.0, 0.6, 1.0))
    door = trimesh.creation.box(extents=(0.5, 0.02, 0.9))
    knob = trimesh.creation.icosphere(subdivisions=1, radius=0.03)
    parts = [
        Part("body_link", box.vertices, box.faces, label="body", raw_label="furniture_body"),
        Part("door_link", np.asarray(door.vertices) + [0.25, 0.31, 0.0], door.faces, label="left door",
             attributes={"colour": "red", "fine": "the left door"}),
        Part("knob_link", knob.vertices, knob.faces, label="knob"),
        Part("wheel_link", knob.vertices, knob.faces),
        Part("empty_link"),
    ]
    joints = [
        # hinge line off the link origin, oblique axis, observed states strictly inside the limits
        Joint("hinge", JointType.REVOLUTE, "body_link", "door_link",
              twist=revolute_twist([0.0, 0.1, 1.0], [0.5, -0.3, 0.0]), J0=make_transform(translation=[0.1, -0.2, 0.05]),
              q0=0.2, q1=1.1, lower=-0.1, upper=1.6, rest=0.3, confidence=0.75,
              attributes={"open_state": 1, "low_confidence": False, "residual": 0.001}),
        Joint("knob_fix", JointType.FIXED, "door_link", "knob_link", twist=np.zeros(6),
              J0=make_transform(translation=[0.45, 0.05, 0.0])),
        Joint("spin", JointType.CONTINUOUS, "body_link", "wheel_link", twist=revolute_twist([1, 0, 0], [0, 0, -0.5]),
              J0=make_transform(translation=[0.3, 0.0, -0.5]), q0=0.0, q1=2 * math.pi),
        Joint("slide", JointType.PRISMATIC, "body_link", "empty_link", twist=prismatic_twist([0, 1, 0]),
              J0=np.eye(4), q0=0.05, q1=0.3, lower=0.0, upper=0.4, rest=0.05, effort=30.0, velocity=0.5),
    ]
    graph = ArticulationGraph(parts, joints, frame=Frame(up="+y", front="+z"))
    return Asset(graph=graph, name="my cabinet", source="hand-made", meta={"category": "cabinet", "seed": 3})


def test_custom_asset_round_trip_keeps_coordinates_and_annotations(tmp_path):
    asset = _custom_asset()
    g = asset.graph
    lay = export_layout(g)
    assert lay.link_names == {"body_link": "body", "door_link": "left_door", "knob_link": "knob",
                              "wheel_link": "wheel_link", "empty_link": "empty_link"}
    path = export_urdf(asset, tmp_path / "out" / "cab.urdf", verify_newton=True)
    h, robot = load_urdf(path)
    assert robot == "my cabinet"
    assert h.frame.to_json() == {"up": "+y", "front": "+z"}
    hinge = h.joint("left_door_joint")
    assert (hinge.q0, hinge.q1, hinge.rest, hinge.lower, hinge.upper) == (0.2, 1.1, 0.3, -0.1, 1.6)
    assert hinge.confidence == 0.75
    assert hinge.attributes["open_state"] == 1
    assert hinge.attributes["low_confidence"] is False
    assert hinge.attributes["residual"] == 0.001
    back = Asset(graph=h, name=robot)
    assert back.info()["joints"][[j.name for j in h.joints].index("left_door_joint")]["low_confidence"] is False
    slide = h.joint("empty_link_joint")
    assert (slide.q0, slide.q1, slide.rest, slide.effort, slide.velocity) == (0.05, 0.3, 0.05, 30.0, 0.5)
    spin = h.joint("wheel_link_joint")
    assert spin.type is JointType.CONTINUOUS and spin.lower is None
    assert h.parts["left_door"].attributes["colour"] == "red"
    assert h.parts["body"].raw_label == "furniture_body"
    assert not h.parts["empty_link"].has_geometry
    rng = np.random.default_rng(0)
    for _ in range(5):
        q = _random_cfg(g, rng)
        want = g.posed_vertices(q)
        got = h.posed_vertices({lay.joint_names[k]: v for k, v in q.items()})
        for n in g.parts:
            np.testing.assert_allclose(got[lay.link_names[n]], want[n], atol=POSE_TOL)
    # normalized coordinates survive: the reloaded joint reaches the same pose at the same s
    for s in (0.0, 0.5, 1.0):
        np.testing.assert_allclose(
            h.posed_vertices({"left_door_joint": hinge.from_normalized(s)})["left_door"],
            g.posed_vertices({"hinge": g.joint("hinge").from_normalized(s)})["door_link"], atol=POSE_TOL)


def test_keep_names(exported, tmp_path):
    pid = next(iter(exported))
    asset = exported[pid][0]
    path = export_urdf(asset, tmp_path / "k.urdf", rename=False)
    h, _ = load_urdf(path)
    assert sorted(h.parts) == sorted(asset.graph.parts)
    assert sorted(j.name for j in h.joints) == sorted(j.name for j in asset.graph.joints)


# ------------------------------------------------------------------------------- failures
def test_wrong_suffix(tmp_path):
    with pytest.raises(ExportError, match=r"must end in \.urdf"):
        export_urdf(_custom_asset(), tmp_path / "x.xml")
    assert list(tmp_path.iterdir()) == []


def _fail_on_call(n, exc=RuntimeError("boom")):
    calls = {"n": 0}

    def fn(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] >= n:
            raise exc
        return fn.real(*args, **kwargs)

    return fn


def test_failure_while_building_leaves_no_file(tmp_path, monkeypatch):
    fail = _fail_on_call(3)
    fail.real = urdf_mod.mass_properties
    monkeypatch.setattr(urdf_mod, "mass_properties", fail)
    with pytest.raises(ExportError, match="URDF export failed: boom"):
        export_urdf(_custom_asset(), tmp_path / "out" / "cab.urdf")
    assert not (tmp_path / "out").exists() or list((tmp_path / "out").iterdir()) == []


def test_failure_while_staging_leaves_no_file(tmp_path, monkeypatch):
    fail = _fail_on_call(1, OSError("disk full"))
    fail.real = urdf_mod.sidecar_path
    monkeypatch.setattr(urdf_mod, "sidecar_path", fail)  # after the meshes and the URDF are staged
    with pytest.raises(OSError, match="disk full"):
        export_urdf(_custom_asset(), tmp_path / "cab.urdf")
    assert list(tmp_path.iterdir()) == []


def test_failure_to_load_back_leaves_no_file(tmp_path, monkeypatch):
    def bad_verify(*args, **kwargs):
        raise ExportError("Newton reads different joints")

    monkeypatch.setattr(urdf_mod, "_verify", bad_verify)
    with pytest.raises(ExportError, match="did not load back: Newton reads different joints"):
        export_urdf(_custom_asset(), tmp_path / "cab.urdf")
    assert list(tmp_path.iterdir()) == []


def test_failure_while_moving_into_place_leaves_no_file(tmp_path, monkeypatch):
    import os as real_os

    class _Os:
        """os with a replace() that fails when the sidecar moves into place (after the meshes did)."""

        def __getattr__(self, name):
            return getattr(real_os, name)

        @staticmethod
        def replace(src, dst):
            if str(dst).endswith(".artlang.json") and Path(dst).parent == tmp_path:
                raise OSError("device removed")
            return real_os.replace(src, dst)

    monkeypatch.setattr(urdf_mod, "os", _Os())
    with pytest.raises(OSError, match="device removed"):
        export_urdf(_custom_asset(), tmp_path / "cab.urdf")
    assert list(tmp_path.iterdir()) == []


def test_failed_re_export_keeps_the_previous_export(tmp_path, monkeypatch):
    asset = _custom_asset()
    path = export_urdf(asset, tmp_path / "cab.urdf")

    def snapshot():
        return {str(p.relative_to(tmp_path)): p.read_bytes() for p in sorted(tmp_path.rglob("*")) if p.is_file()}

    before = snapshot()
    monkeypatch.setattr(urdf_mod, "_verify", lambda *a, **k: (_ for _ in ()).throw(ExportError("nope")))
    asset.graph.parts["door_link"].label = "right door"
    with pytest.raises(ExportError):
        export_urdf(asset, path)
    assert snapshot() == before
