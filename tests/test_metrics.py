"""Articulation metrics (artlang_warp.eval.metrics) against hand-computed values."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from artlang_warp.asset.graph import JointType
from artlang_warp.asset.se3 import exp_se3, prismatic_twist, revolute_twist
from artlang_warp.errors import ArtLangError
from artlang_warp.eval.metrics import (
    CHAMFER_SAMPLES,
    GroundTruthJoint,
    axis_angle_error,
    axis_position_error,
    chamfer_distance,
    evaluate_recovery,
    joint_motion,
    part_motion_error,
    surface_samples,
)

TOL = 1e-9


def test_axis_angle_is_sign_invariant_degrees():
    assert axis_angle_error([0, 0, 1], [0, 0, 1]) == pytest.approx(0.0, abs=1e-6)
    assert axis_angle_error([0, 0, 1], [0, 0, -5]) == pytest.approx(0.0, abs=1e-6)
    assert axis_angle_error([1, 0, 0], [0, 1, 0]) == pytest.approx(90.0)
    assert axis_angle_error([1, 1, 0], [1, 0, 0]) == pytest.approx(45.0)
    assert axis_angle_error([-1, 1, 0], [1, 0, 0]) == pytest.approx(45.0)
    with pytest.raises(ArtLangError):
        axis_angle_error([0, 0, 0], [1, 0, 0])


def test_axis_position_line_to_line():
    # Parallel lines 0.3 apart; the points' offset along the axis does not matter.
    assert axis_position_error([0, 0, 1], [0, 0, 5], [0, 0, -1], [0.3, 0, -2]) == pytest.approx(0.3)
    # Skew lines: x-axis at z=0 and a y-parallel line at z=0.2 → common perpendicular 0.2.
    assert axis_position_error([1, 0, 0], [7, 0, 0], [0, 1, 0], [0, 3, 0.2]) == pytest.approx(0.2)
    # Intersecting lines.
    assert axis_position_error([1, 0, 0], [0, 0, 0], [0, 1, 1], [2, 0, 0]) == pytest.approx(0.0, abs=TOL)


def test_part_motion_geodesic_and_end_position():
    r1 = exp_se3(revolute_twist([0, 0, 1], [1, 0, 0]), np.deg2rad(90))
    r2 = exp_se3(revolute_twist([0, 0, 1], [1, 0, 0]), np.deg2rad(80))
    assert part_motion_error(r1, r2, "revolute") == pytest.approx(10.0)
    tilted = exp_se3(revolute_twist([0, 1, 0], [0, 0, 0]), np.deg2rad(3)) @ r1
    assert part_motion_error(tilted, r1, "revolute") == pytest.approx(3.0)
    p1, p2 = exp_se3(prismatic_twist([1, 0, 0]), 0.30), exp_se3(prismatic_twist([1, 0, 0]), 0.25)
    assert part_motion_error(p1, p2, "prismatic") == pytest.approx(0.05)
    # A rotating prediction of a slide: error is where the part's centre ends up.
    spin = exp_se3(revolute_twist([0, 0, 1], [2.0, 0, 0]), np.pi)
    assert part_motion_error(spin, np.eye(4), "prismatic", center=[2.0, 0, 0]) == pytest.approx(0.0, abs=TOL)
    assert part_motion_error(spin, np.eye(4), "fixed") == pytest.approx(180.0)


def test_joint_motion_matches_twist_exponential():
    m = joint_motion("revolute", [0, 0, 1], [1, 0, 0], np.pi / 2)
    assert np.allclose(m[:3, :3] @ [0, 0, 0] + m[:3, 3], [1, -1, 0])
    assert np.allclose(joint_motion(JointType.PRISMATIC, [0, 2, 0], None, 0.5)[:3, 3], [0, 0.5, 0])
    assert np.allclose(joint_motion("fixed", [0, 0, 0], None, 3.0), np.eye(4))


def test_chamfer_distance_values_in_millimetres():
    a = np.array([[0.0, 0.0, 0.0]])
    b = np.array([[0.0, 0.0, 0.004]])
    assert chamfer_distance(a, b) == pytest.approx(4.0)
    # Asymmetric sets: ½ (mean a→b + mean b→a).
    a = np.array([[0.0, 0, 0], [0.01, 0, 0]])
    b = np.array([[0.0, 0, 0]])
    assert chamfer_distance(a, b) == pytest.approx(0.5 * (5.0 + 0.0))
    box = trimesh.creation.box(extents=[0.5, 0.4, 0.3])
    # The same surface sampled twice: only the sampling floor remains, about half the ~1 cm
    # spacing of 10,000 samples on 0.94 m².
    same = chamfer_distance(box, box.subdivide())
    assert 3.0 < same < 6.0
    shifted = box.copy().apply_translation([0.1, 0, 0])
    assert chamfer_distance(box, shifted) > 4.0 * same
    assert len(surface_samples(box)) == CHAMFER_SAMPLES
    assert np.array_equal(surface_samples(box, 100, seed=3), surface_samples(box, 100, seed=3))
    with pytest.raises(ArtLangError):
        chamfer_distance(np.zeros((0, 3)), b)


def test_evaluate_recovery_of_a_perfect_reading():
    from artlang_warp.asset.recover import recover_articulation

    body = trimesh.creation.box(extents=[0.4, 0.6, 1.0])
    body.apply_translation([-0.2, 0.3, 0.5])
    door = trimesh.creation.box(extents=[0.02, 0.5, 0.8])
    door.apply_translation([0.01, 0.3, 0.5])
    knob = trimesh.creation.box(extents=[0.03, 0.04, 0.1])
    knob.apply_translation([0.035, 0.5, 0.5])
    door = trimesh.util.concatenate([door, knob])
    hinge = exp_se3(revolute_twist([0, 0, 1], [0.02, 0.05, 0]), np.deg2rad(60))
    s0 = {"body": body, "door": door}
    s1 = {"body": body.subdivide(), "door": door.copy().apply_transform(hinge).subdivide()}
    res = recover_articulation(s0, s1)
    truth = {"door": GroundTruthJoint(JointType.REVOLUTE, np.array([0, 0, 1.0]), np.array([0.02, 0.05, 0]), hinge)}
    ev = evaluate_recovery(res, truth, s1)
    (row,) = ev["joints"]
    assert row["type_ok"] and row["motion_unit"] == "deg"
    assert row["axis_ang"] < 1.0 and row["axis_pos"] < 0.01 and row["part_motion"] < 1.0
    assert ev["cd_s"] < 10.0 and ev["cd_m"] < 10.0 and ev["cd_w"] < 10.0
    assert evaluate_recovery(res, truth)["cd_w"] is None
