"""SE(3) exp/log against scipy's matrix exponential and logarithm, twist conventions, RPY."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla
from scipy.spatial.transform import Rotation

from artlang_warp.asset.se3 import (
    adjoint,
    exp_se3,
    exp_so3,
    hat,
    log_se3,
    log_so3,
    make_transform,
    matrix_to_rpy,
    prismatic_twist,
    revolute_twist,
    rpy_to_matrix,
    transform_inverse,
    twist_axis_point,
)

TOL = 1e-12
"""Agreement asked of our float64 maths against expm or each other (relative to unit-scale inputs)."""

# Angles across every branch of the implementation: Taylor zone, series/closed-form boundaries,
# generic angles, and the approach to π where the antisymmetric part of R vanishes.
ANGLES = [0.0, 1e-12, 1e-9, 1e-7, 1e-6, 9.9e-6, 1e-5, 1.01e-5, 5e-5, 9.99e-5, 1e-4, 1.01e-4, 3e-4, 1e-3,
          9.9e-3, 1e-2, 1.01e-2, 0.1, 0.5, 1.0, 2.0, 3.0, np.pi - 1e-2, np.pi - 1.01e-3, np.pi - 1e-3,
          np.pi - 9.9e-4, np.pi - 1e-4, np.pi - 1e-6, np.pi - 1e-9]


def _twist_hat(xi: np.ndarray) -> np.ndarray:
    m = np.zeros((4, 4))
    m[:3, :3] = hat(xi[3:])
    m[:3, 3] = xi[:3]
    return m


def _unit(rng) -> np.ndarray:
    u = rng.normal(size=3)
    return u / np.linalg.norm(u)


def _is_rotation(r: np.ndarray) -> bool:
    return np.allclose(r.T @ r, np.eye(3), atol=1e-12) and abs(np.linalg.det(r) - 1.0) < 1e-12


def test_hat_is_the_cross_product_matrix():
    rng = np.random.default_rng(0)
    for _ in range(10):
        a, b = rng.normal(size=3), rng.normal(size=3)
        np.testing.assert_allclose(hat(a) @ b, np.cross(a, b), atol=1e-15)
        np.testing.assert_array_equal(hat(a), -hat(a).T)


@pytest.mark.parametrize("theta", ANGLES)
def test_exp_so3_matches_expm(theta):
    rng = np.random.default_rng(1)
    for _ in range(8):
        w = _unit(rng) * theta
        r = exp_so3(w)
        np.testing.assert_allclose(r, sla.expm(hat(w)), atol=TOL, rtol=0)
        assert _is_rotation(r)


@pytest.mark.parametrize("theta", ANGLES)
def test_exp_se3_matches_expm(theta):
    rng = np.random.default_rng(2)
    for _ in range(8):
        xi = np.r_[rng.normal(size=3), _unit(rng) * theta]
        np.testing.assert_allclose(exp_se3(xi), sla.expm(_twist_hat(xi)), atol=TOL, rtol=0)


def test_exp_se3_theta_scales_the_twist():
    rng = np.random.default_rng(3)
    xi = np.r_[rng.normal(size=3), _unit(rng)]
    for theta in (-2.5, -1e-9, 0.0, 1e-9, 0.7, 3.0):
        np.testing.assert_allclose(exp_se3(xi, theta), sla.expm(_twist_hat(xi * theta)), atol=TOL, rtol=0)
    np.testing.assert_array_equal(exp_se3(xi, 0.0), np.eye(4))


@pytest.mark.parametrize("theta", [t for t in ANGLES if t > 0])
def test_log_so3_inverts_exp(theta):
    rng = np.random.default_rng(4)
    for _ in range(8):
        w = _unit(rng) * theta
        r = sla.expm(hat(w))
        got = log_so3(r)
        np.testing.assert_allclose(got, w, atol=1e-11, rtol=0)
        np.testing.assert_allclose(exp_so3(got), r, atol=TOL, rtol=0)


@pytest.mark.parametrize("theta", [t for t in ANGLES if t > 0])
def test_log_se3_matches_logm_and_inverts_exp(theta):
    rng = np.random.default_rng(5)
    # scipy's logm itself loses digits as θ → π (≈ 1e-6 at π − 1e-9); ours must stay at rounding.
    logm_tol = 1e-10 if np.pi - theta > 1e-3 else 1e-5
    for _ in range(8):
        xi = np.r_[rng.normal(size=3), _unit(rng) * theta]
        t = sla.expm(_twist_hat(xi))
        got = log_se3(t)
        np.testing.assert_allclose(got, xi, atol=1e-11, rtol=0)
        np.testing.assert_allclose(_twist_hat(got), np.real(sla.logm(t)), atol=logm_tol, rtol=0)
        np.testing.assert_allclose(exp_se3(got), t, atol=TOL, rtol=0)


def test_log_so3_at_exactly_pi_gives_a_valid_logarithm():
    for axis in (np.array([1.0, 0, 0]), np.array([0, 1.0, 0]), np.array([0, 0, 1.0]),
                 np.array([1.0, 1.0, 0]) / np.sqrt(2), np.array([1.0, -2.0, 3.0]) / np.sqrt(14)):
        r = 2.0 * np.outer(axis, axis) - np.eye(3)  # rotation by π about axis
        w = log_so3(r)
        assert abs(np.linalg.norm(w) - np.pi) < 1e-12
        assert abs(abs(float(np.dot(w / np.linalg.norm(w), axis))) - 1.0) < 1e-12
        np.testing.assert_allclose(exp_so3(w), r, atol=TOL)


def test_log_of_identity_is_zero():
    np.testing.assert_array_equal(log_so3(np.eye(3)), np.zeros(3))
    np.testing.assert_array_equal(log_se3(np.eye(4)), np.zeros(6))
    t = make_transform(translation=[0.3, -0.2, 1.5])
    np.testing.assert_allclose(log_se3(t), [0.3, -0.2, 1.5, 0, 0, 0], atol=1e-15)


def test_revolute_twist_rotates_points_about_the_line():
    rng = np.random.default_rng(6)
    for _ in range(20):
        u, p = _unit(rng), rng.normal(size=3)
        xi = revolute_twist(u * 2.7, p)  # a non-unit axis is normalised
        np.testing.assert_allclose(xi, np.r_[-np.cross(u, p), u], atol=1e-15)
        theta = rng.uniform(-np.pi, np.pi)
        t = exp_se3(xi, theta)
        r = Rotation.from_rotvec(u * theta).as_matrix()
        for x in rng.normal(size=(5, 3)):
            np.testing.assert_allclose(t[:3, :3] @ x + t[:3, 3], p + r @ (x - p), atol=1e-12)
        for s in (-3.0, 0.0, 1.5):  # points on the axis do not move
            np.testing.assert_allclose(t[:3, :3] @ (p + s * u) + t[:3, 3], p + s * u, atol=1e-12)


def test_revolute_twist_sign_is_right_handed():
    t = exp_se3(revolute_twist([0, 0, 1], [0, 0, 0]), np.pi / 2)
    np.testing.assert_allclose(t[:3, :3] @ [1.0, 0, 0], [0, 1.0, 0], atol=1e-15)


def test_prismatic_twist_translates_along_the_unit_axis():
    rng = np.random.default_rng(7)
    for _ in range(10):
        u = _unit(rng)
        xi = prismatic_twist(u * 0.1)
        np.testing.assert_allclose(xi, np.r_[u, 0, 0, 0], atol=1e-15)
        d = rng.uniform(-2, 2)
        np.testing.assert_allclose(exp_se3(xi, d), make_transform(translation=d * u), atol=1e-15)


def test_twist_axis_point_recovers_axis_and_nearest_point():
    rng = np.random.default_rng(8)
    for _ in range(10):
        u, p = _unit(rng), rng.normal(size=3)
        axis, point = twist_axis_point(revolute_twist(u, p))
        np.testing.assert_allclose(axis, u, atol=1e-14)
        nearest = p - u * np.dot(p, u)  # the point of the line closest to the origin
        np.testing.assert_allclose(point, nearest, atol=1e-14)
    axis, point = twist_axis_point(prismatic_twist([0, 3.0, 0]))
    np.testing.assert_allclose(axis, [0, 1.0, 0])
    assert point is None


def test_adjoint_conjugates_twists():
    rng = np.random.default_rng(9)
    for _ in range(10):
        t = exp_se3(rng.normal(size=6))
        xi = rng.normal(size=6)
        np.testing.assert_allclose(exp_se3(adjoint(t) @ xi), t @ exp_se3(xi) @ transform_inverse(t), atol=1e-11)


def test_transform_inverse():
    rng = np.random.default_rng(10)
    for _ in range(10):
        t = exp_se3(rng.normal(size=6) * 2)
        np.testing.assert_allclose(transform_inverse(t) @ t, np.eye(4), atol=1e-14)
        np.testing.assert_allclose(transform_inverse(t), np.linalg.inv(t), atol=1e-13)


def test_rpy_is_urdf_fixed_axis_xyz():
    rng = np.random.default_rng(11)
    for rpy in rng.uniform(-np.pi, np.pi, size=(20, 3)):
        r = rpy_to_matrix(rpy)
        np.testing.assert_allclose(r, Rotation.from_euler("xyz", rpy).as_matrix(), atol=1e-14)
        np.testing.assert_allclose(rpy_to_matrix(matrix_to_rpy(r)), r, atol=1e-13)


@pytest.mark.parametrize("pitch", [np.pi / 2, -np.pi / 2])
def test_matrix_to_rpy_at_gimbal_lock(pitch):
    r = rpy_to_matrix([0.4, pitch, -1.1])
    rpy = matrix_to_rpy(r)
    assert rpy[0] == 0.0
    np.testing.assert_allclose(rpy_to_matrix(rpy), r, atol=1e-12)


@pytest.mark.parametrize("a, b", [((1, 0, 0), (-1, 0, 0)), ((0, 0, 1), (0, 0, -1)), ((0, 0, 1), (0, 0, 1)),
                                  ((0.3, -0.2, 0.9), (1, 2, 3)), ((0, 1, 0), (0, 0, 1))])
def test_rotation_between_maps_a_onto_b(a, b):
    from artlang_warp.asset.se3 import rotation_between

    r = rotation_between(a, b)
    a = np.asarray(a, float) / np.linalg.norm(a)
    b = np.asarray(b, float) / np.linalg.norm(b)
    np.testing.assert_allclose(r @ a, b, atol=1e-12)
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-12)
    assert np.linalg.det(r) == pytest.approx(1.0)
