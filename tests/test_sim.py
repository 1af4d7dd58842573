"""Newton simulation bridge: reach, no motion without an executed directive, batches, exports, CLI.

Everything runs on one solver path (MuJoCo C, ``SolverMuJoCo(use_mujoco_cpu=True)``) so that a cold
kernel cache compiles one pipeline only; models are built once per module where cases can share them.
"""

from __future__ import annotations

import json
import math
import tempfile
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from conftest import partnet_ids

pytest.importorskip("newton")
pytest.importorskip("mujoco")
pytest.importorskip("mujoco_warp")

from artlang_warp.asset import load_asset  # noqa: E402
from artlang_warp.errors import SimulationError  # noqa: E402
from artlang_warp.sim import (SimConfig, build_model, clip_targets, clip_targets_reference,  # noqa: E402
                              export_outcome, simulate, simulate_batch, stage_waypoints)

DEG = math.pi / 180.0
DOOR_TOL = 1.0 * DEG
DRAWER_TOL = 0.005


def _joint_of(asset, label: str) -> str:
    for part in asset.graph.parts.values():
        if part.label == label:
            return asset.graph.driving_joint(part.name).name
    raise AssertionError(f"no part labelled {label!r}")


@pytest.fixture(scope="module")
def cabinet():
    return load_asset("procedural:cabinet:0")


@pytest.fixture(scope="module")
def cabinet_model(cabinet):
    return build_model(cabinet)


@pytest.fixture(scope="module")
def cabinet_targets(cabinet):
    return {_joint_of(cabinet, "left door"): 60 * DEG, _joint_of(cabinet, "left drawer"): 0.10}


@pytest.fixture(scope="module")
def cabinet_run(cabinet, cabinet_model, cabinet_targets):
    return simulate(cabinet, cabinet_targets, model=cabinet_model)


# ------------------------------------------------------------------------------------- clip kernel
def test_clip_kernel_matches_reference_and_grounding_clip():
    from artlang_warp.actuation.motion import clip_stages

    rng = np.random.default_rng(0)
    way = rng.uniform(-1, 1, size=(3, 4, 2))  # 3 worlds, 3 stages, 2 joints
    for t in (0.0, 0.1, 0.5, 0.999, 1.0, 1.25, 2.5, 3.0, 4.0):
        q, qd = clip_targets(t, way, 1.0)
        q_ref, qd_ref = clip_targets_reference(t, way, 1.0)
        assert np.allclose(q, q_ref, atol=1e-5) and np.allclose(qd, qd_ref, atol=1e-4)
    # the kernel follows the grounding stage's clip (Eq. smooth_trajectory) sample for sample
    configs = [{"a": float(way[0, s, 0]), "b": float(way[0, s, 1])} for s in range(4)]
    for t, cfg in clip_stages(configs, seconds_per_stage=0.5, fps=10):
        q, _ = clip_targets(t, way[:1], 0.5)
        assert np.allclose(q[0], [cfg["a"], cfg["b"]], atol=1e-5)


def test_stage_waypoints_refuses_out_of_range_and_fixed(cabinet):
    door = _joint_of(cabinet, "left door")
    j = cabinet.graph.joint(door)
    with pytest.raises(SimulationError, match="outside its range"):
        stage_waypoints(cabinet, {door: j.upper + 0.5})
    fixed = next(x.name for x in cabinet.graph.joints if not x.movable)
    with pytest.raises(SimulationError, match="fixed"):
        stage_waypoints(cabinet, {fixed: 0.1})
    way = stage_waypoints(cabinet, [{door: 0.5}, {door: 1.0}])
    assert [w[door] for w in way] == [j.rest, 0.5, 1.0]


# ------------------------------------------------------------------------------------------- reach
@pytest.mark.slow
def test_door_and_drawer_reach_targets(cabinet, cabinet_run, cabinet_targets):
    res = cabinet_run
    assert res.finite and res.solver == "mujoco_cpu" and res.source == "direct"
    for joint, target in cabinet_targets.items():
        rep = res.report(joint)
        tol = DOOR_TOL if rep.unit == "rad" else DRAWER_TOL
        assert abs(rep.error) < tol, rep
        assert rep.settle_time is not None and rep.settle_time <= res.seconds
        assert rep.max_limit_violation < 1e-3
    # joints nobody commanded hold still
    for rep in res.joints:
        if rep.joint not in cabinet_targets:
            assert abs(rep.reached - rep.initial) < 1e-4 and rep.settle_time == 0.0
    # the recorded trajectory starts at the initial configuration and ends where the report says
    t0, q0 = res.trajectory[0]
    t1, q1 = res.trajectory[-1]
    assert t0 == 0.0 and abs(t1 - res.seconds) < 1e-9
    assert all(abs(q1[r.joint] - r.reached) < 1e-6 for r in res.joints)
    assert json.loads(json.dumps(res.to_json()))["finite"] is True


@pytest.mark.slow
@pytest.mark.skipif(not partnet_ids(), reason="../shared/data/partnet_mobility is not present")
def test_partnet_door_and_drawer_reach_targets(partnet_dir):
    asset = load_asset(partnet_dir / "44781")
    kinds = {j.name: j.type.value for j in asset.graph.movable_joints}
    door = next(n for n, k in kinds.items() if k == "revolute")
    drawer = next(n for n, k in kinds.items() if k == "prismatic")
    res = simulate(asset, [{door: 75 * DEG}, {drawer: 0.3}], seconds_per_stage=0.75)
    assert abs(res.report(door).error) < DOOR_TOL
    assert abs(res.report(drawer).error) < DRAWER_TOL
    assert res.finite


@pytest.mark.slow
def test_drawer_at_its_stop_stays_inside_the_limit(cabinet, cabinet_model):
    drawer = _joint_of(cabinet, "right drawer")
    upper = cabinet.graph.joint(drawer).upper
    res = simulate(cabinet, {drawer: upper}, model=cabinet_model, record=False)
    rep = res.report(drawer)
    assert abs(rep.error) < DRAWER_TOL
    assert rep.max_limit_violation < DRAWER_TOL  # stiff limits: MuJoCo's soft default overshoots by cm


# -------------------------------------------------------------------------- no motion without action
@pytest.mark.slow
def test_abstained_and_rejected_directives_produce_no_motion(cabinet, cabinet_model):
    from artlang_warp.grounding import DirectiveResult, GroundingResult, Status, Target

    initial = cabinet.graph.configuration({_joint_of(cabinet, "middle door"): 0.4})
    door = _joint_of(cabinet, "left door")
    directives = [
        DirectiveResult(id=0, text="the drawer", action="open", status=Status.ABSTAINED, part=None, joint=None,
                        target=None, stage=1, margin=0.0, candidates=["left_drawer", "right_drawer"],
                        question="Which drawer?"),
        DirectiveResult(id=1, text="the left door", action="open", status=Status.REJECTED, part="left_door",
                        joint=door, target=Target(value=7.0, openness=None, unit="rad"), stage=2, margin=1.0,
                        reason="out of range"),
    ]
    result = GroundingResult(command="open the drawer, then open the left door by 400 degrees",
                             directives=directives, initial_configuration=dict(initial),
                             stage_configurations=[dict(initial), dict(initial)])
    res = simulate(cabinet, result, model=cabinet_model, seconds_per_stage=0.5, record=True)
    assert res.directives == []
    for rep in res.joints:
        assert rep.target == pytest.approx(initial[rep.joint])
        drift = max(abs(q[rep.joint] - initial[rep.joint]) for _, q in res.trajectory)
        assert drift < 1e-4, (rep.joint, drift)


@pytest.mark.slow
def test_grounded_command_reaches_and_rejection_does_not_move(cabinet, cabinet_model):
    from artlang_warp.encoders import HashingTextEncoder
    from artlang_warp.grounding import Status, ground

    enc = HashingTextEncoder()
    res = ground(cabinet, "open the left door by 400 degrees", encoder=enc)
    assert [d.status for d in res.directives] == [Status.REJECTED]
    sim = simulate(cabinet, res, model=cabinet_model, seconds_per_stage=0.5, record=False)
    assert all(abs(r.reached - r.initial) < 1e-4 for r in sim.joints) and sim.directives == []

    res = ground(cabinet, "open the left door by 45 degrees", encoder=enc)
    assert res.directives[0].status is Status.EXECUTED
    sim = simulate(cabinet, res, model=cabinet_model, seconds_per_stage=0.5, record=False)
    (rep,) = sim.directives
    assert rep["joint"] == _joint_of(cabinet, "left door") and abs(rep["error"]) < DOOR_TOL


# ------------------------------------------------------------------------------------ build paths
@pytest.mark.slow
def test_urdf_and_usd_exports_simulate_like_the_direct_model(cabinet, cabinet_run, cabinet_targets, tmp_path,
                                                              monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    for source in ("urdf", "usd"):
        res = simulate(cabinet, cabinet_targets, source=source, record=False, config=cabinet_run.config)
        assert res.source == source
        for a, b in zip(res.joints, cabinet_run.joints):
            assert a.joint == b.joint and abs(a.reached - b.reached) < 1e-4, (source, a, b)
    assert list(tmp_path.iterdir()) == []  # the temporary exports are gone once Newton has read them


# ----------------------------------------------------------------------------------------- batch
@pytest.mark.slow
def test_batch_of_door_angles_matches_single_runs(cabinet, cabinet_model):
    door = _joint_of(cabinet, "left door")
    angles = [10 * DEG, 35 * DEG, 60 * DEG, 90 * DEG, 110 * DEG]
    res = simulate_batch(cabinet, [{door: a} for a in angles], seconds_per_stage=0.75)
    col = res.joints.index(door)
    assert res.world_count == len(angles) and res.finite.all()
    assert np.all(np.abs(res.reached[:, col] - angles) < DOOR_TOL)
    assert res.world_steps_per_second > 0
    single = simulate(cabinet, {door: angles[2]}, model=cabinet_model, seconds_per_stage=0.75, record=False)
    assert abs(single.report(door).reached - res.reached[2, col]) < 1e-4
    with pytest.raises(SimulationError, match="at least one"):
        simulate_batch(cabinet, [])


# --------------------------------------------------------------------------------------- exports
@pytest.mark.slow
def test_outcome_exports_record_state_and_motion_and_load_in_newton(cabinet, cabinet_run, cabinet_targets,
                                                                     tmp_path):
    import newton
    from pxr import Usd, UsdGeom

    from artlang_warp.exporters.urdf import ARTLANG_NS

    cfg = cabinet.graph.configuration(cabinet_targets)
    written = export_outcome(cabinet, cabinet_run, configuration=cfg, urdf=tmp_path / "cab.urdf",
                             usd=tmp_path / "cab.usda")  # verify=True loads both into Newton
    root = ET.parse(written["urdf"]).getroot()
    state = {q.get("joint"): float(q.get("value")) for q in root.iter(f"{{{ARTLANG_NS}}}q")}
    assert len(state) == len(cfg) and sorted(state.values()) == pytest.approx(sorted(cfg.values()))
    sidecar = json.loads((tmp_path / "cab.artlang.json").read_text())
    assert sorted(sidecar["state"].values()) == pytest.approx(sorted(cfg.values()))

    stage = Usd.Stage.Open(written["usd"])
    assert stage.GetEndTimeCode() == pytest.approx(round(cabinet_run.seconds * cabinet_run.config.fps))
    door_prim = next(p for p in stage.Traverse() if p.GetName() == "left_door")
    op = UsdGeom.Xformable(door_prim).GetOrderedXformOps()[0]
    assert len(op.GetTimeSamples()) == len(cabinet_run.trajectory)
    labels = [p.GetAttribute("artlang:label").Get() for p in stage.Traverse() if p.HasAttribute("artlang:label")]
    assert "left door" in labels

    # the drive targets authored in the USD are the commanded configuration
    builder = newton.ModelBuilder()
    builder.add_usd(str(written["usd"]))
    model = builder.finalize(device="cpu")
    starts, targets = model.joint_q_start.numpy(), model.joint_target_q.numpy()
    door = _joint_of(cabinet, "left door")
    i = next(k for k, lab in enumerate(model.joint_label) if lab.endswith("/left_door_joint"))
    assert targets[starts[i]] == pytest.approx(cfg[door], abs=1e-5)


# ------------------------------------------------------------------------------------------- CLI
@pytest.mark.slow
def test_cli_simulate_json_and_animated_usd(tmp_path, capsys):
    from artlang_warp.cli.main import main

    out = tmp_path / "open.usda"
    code = main(["simulate", "procedural:cabinet:0", "open the left door by 60 degrees", "--encoder", "hashing",
                 "--json", "--usd", str(out), "--seconds", "0.75", "--hold", "0.5"])
    assert code == 0
    doc = json.loads(capsys.readouterr().out)
    (d,) = doc["directives"]
    assert d["status"] == "executed" and abs(d["error"]) < DOOR_TOL and d["reached"] == pytest.approx(
        d["target"]["value"], abs=DOOR_TOL)
    assert doc["simulation"]["finite"] and doc["written"]["usd"] == str(out) and out.exists()
    assert main(["simulate", "procedural:cabinet:0", "open the door", "--seconds", "0"]) == 2
    assert "--seconds must be positive" in capsys.readouterr().err


# -------------------------------------------------------------------------- every PartNet object
@pytest.mark.slow
@pytest.mark.parametrize("pid", partnet_ids() or ["none"])
def test_partnet_builds_loads_back_and_holds_still(pid, partnet_dir, tmp_path):
    """Direct model, URDF and USD exports loaded back: same FK as ours, and at rest nothing moves."""
    import warnings

    import newton

    from artlang_warp.asset.se3 import transform_inverse
    from artlang_warp.exporters.layout import export_layout
    from artlang_warp.sim.builder import body_world_transforms

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        asset = load_asset(partnet_dir / pid)
    g = asset.graph
    probe = {j.name: (0.3 if j.lower is None else 0.5 * (j.lower + j.upper)) for j in g.movable_joints}
    lay = export_layout(g)
    zero = g.fk({n: 0.0 for n in probe})
    want = {n: t @ transform_inverse(zero[n]) @ lay.frames[n] for n, t in g.fk(probe).items()}
    config = SimConfig()
    for source in ("direct", "urdf", "usd"):
        sim = build_model(asset, source=source, config=config, workdir=tmp_path / source)
        assert sim.joints == [j.name for j in g.movable_joints]
        # FK of the loaded model at a non-trivial configuration equals ours
        q = sim.model.joint_q.numpy()
        q[sim.q_index] = [probe[n] for n in sim.joints]
        sim.model.joint_q.assign(q)
        state = sim.model.state()
        newton.eval_fk(sim.model, sim.model.joint_q, sim.model.joint_qd, state)
        got = body_world_transforms(sim, state)
        assert len(got) == g.part_count
        err = max(float(np.abs(got[n] - want[n]).max()) for n in got)
        assert err < 1e-4, (source, err)
        # held at rest under gravity: finite, still, inside the limits
        res = simulate(asset, {}, model=sim, seconds=0.3, record=False)
        assert res.finite, (source, res.joints)
        for rep in res.joints:
            assert abs(rep.reached - rep.initial) < config.tolerance(rep.unit), (source, rep)
            assert rep.max_limit_violation < 1e-3, (source, rep)
