"""SE(3) exponential and logarithm in float64 NumPy, the reference maths of the asset model.

Twists follow the spatial convention of the seed (Eq. joint_transform): ξ = (v, ω) with the linear
part first; a revolute joint about unit axis u through point p has ξ = (−u × p, u), a prismatic joint
along u has ξ = (u, 0). Small angles use Taylor series so exp/log stay accurate near the identity.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "hat",
    "exp_so3",
    "log_so3",
    "exp_se3",
    "log_se3",
    "adjoint",
    "transform_inverse",
    "make_transform",
    "rpy_to_matrix",
    "matrix_to_rpy",
    "revolute_twist",
    "prismatic_twist",
    "twist_axis_point",
    "rotation_between",
]

_SMALL = 1e-6


def hat(w: np.ndarray) -> np.ndarray:
    """Skew-symmetric matrix [w]× of a 3-vector."""
    x, y, z = (float(c) for c in w)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def _series(theta: float) -> tuple[float, float, float]:
    """A = sinθ/θ, B = (1 − cosθ)/θ², C = (θ − sinθ)/θ³, accurate to rounding for every θ ≥ 0.

    B uses the half-angle form 2 sin²(θ/2)/θ², which has no cancellation; C cancels badly in closed
    form up to θ ≈ 1e-2 (θ − sinθ ≈ θ³/6), so it keeps its Taylor series there.
    """
    t2 = theta * theta
    if theta < _SMALL * 100:
        a = 1.0 - t2 / 6.0 + t2 * t2 / 120.0
        b = 0.5 - t2 / 24.0 + t2 * t2 / 720.0
    else:
        a = np.sin(theta) / theta
        h = np.sin(0.5 * theta) / (0.5 * theta)
        b = 0.5 * h * h
    if theta < 1e-2:
        c = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0 - t2 * t2 * t2 / 362880.0
    else:
        c = (theta - np.sin(theta)) / (t2 * theta)
    return float(a), float(b), float(c)


def exp_so3(w: np.ndarray) -> np.ndarray:
    """Rotation matrix exp([w]×) (Rodrigues), exact for any |w|."""
    w = np.asarray(w, dtype=np.float64)
    theta = float(np.linalg.norm(w))
    a, b, _ = _series(theta)
    k = hat(w)
    return np.eye(3) + a * k + b * (k @ k)


def log_so3(r: np.ndarray) -> np.ndarray:
    """Rotation vector w with exp([w]×) = R; stable near 0 and near π."""
    r = np.asarray(r, dtype=np.float64)
    vee = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    # atan2 of (sinθ, cosθ) keeps θ accurate near 0 and π, where arccos of the trace loses digits.
    cos_t = (np.trace(r) - 1.0) * 0.5
    sin_t = 0.5 * float(np.linalg.norm(vee))
    theta = float(np.arctan2(sin_t, cos_t))
    if theta < 1e-5:
        return 0.5 * vee * (1.0 + theta * theta / 6.0)
    if np.pi - theta < 1e-3:
        # Near π the antisymmetric part vanishes; recover the axis from the symmetric part,
        # (R + Rᵀ)/2 = cosθ I + (1 − cosθ) u uᵀ.
        s = (0.5 * (r + r.T) - np.cos(theta) * np.eye(3)) / (1.0 - np.cos(theta))
        i = int(np.argmax(np.diag(s)))
        axis = s[:, i] / np.sqrt(max(s[i, i], 1e-300))
        axis /= np.linalg.norm(axis)
        if np.dot(vee, axis) < 0.0:
            axis = -axis
        return axis * theta
    return vee * (theta / (2.0 * np.sin(theta)))


def exp_se3(xi: np.ndarray, theta: float = 1.0) -> np.ndarray:
    """4×4 transform exp(θ ξ̂) of the twist ξ = (v, ω) (Eq. joint_transform)."""
    xi = np.asarray(xi, dtype=np.float64) * float(theta)
    v, w = xi[:3], xi[3:]
    phi = float(np.linalg.norm(w))
    a, b, c = _series(phi)
    k = hat(w)
    k2 = k @ k
    out = np.eye(4)
    out[:3, :3] = np.eye(3) + a * k + b * k2
    out[:3, 3] = (np.eye(3) + b * k + c * k2) @ v
    return out


def log_se3(t: np.ndarray) -> np.ndarray:
    """Twist ξ = (v, ω) with exp(ξ̂) = T."""
    t = np.asarray(t, dtype=np.float64)
    w = log_so3(t[:3, :3])
    phi = float(np.linalg.norm(w))
    k = hat(w)
    if phi < 1e-2:
        # (1 − A/2B)/φ² cancels in closed form for small φ; its series is 1/12 + φ²/720 + φ⁴/30240.
        p2 = phi * phi
        v_inv = np.eye(3) - 0.5 * k + (1.0 / 12.0 + p2 / 720.0 + p2 * p2 / 30240.0) * (k @ k)
    else:
        a, b, _ = _series(phi)
        v_inv = np.eye(3) - 0.5 * k + (1.0 - a / (2.0 * b)) / (phi * phi) * (k @ k)
    return np.concatenate([v_inv @ t[:3, 3], w])


def adjoint(t: np.ndarray) -> np.ndarray:
    """6×6 adjoint of T for twists ordered (v, ω): Ad_T ξ expresses ξ in the frame T maps into."""
    r, p = t[:3, :3], t[:3, 3]
    out = np.zeros((6, 6))
    out[:3, :3] = r
    out[:3, 3:] = hat(p) @ r
    out[3:, 3:] = r
    return out


def transform_inverse(t: np.ndarray) -> np.ndarray:
    """Inverse of a rigid 4×4 transform."""
    out = np.eye(4)
    r = t[:3, :3]
    out[:3, :3] = r.T
    out[:3, 3] = -r.T @ t[:3, 3]
    return out


def make_transform(rotation: np.ndarray | None = None, translation=None) -> np.ndarray:
    """4×4 transform from a 3×3 rotation and a translation."""
    out = np.eye(4)
    if rotation is not None:
        out[:3, :3] = rotation
    if translation is not None:
        out[:3, 3] = translation
    return out


def rpy_to_matrix(rpy) -> np.ndarray:
    """URDF roll-pitch-yaw (fixed axes X, then Y, then Z) to a rotation matrix."""
    r, p, y = (float(v) for v in rpy)
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def matrix_to_rpy(r: np.ndarray) -> np.ndarray:
    """Inverse of ``rpy_to_matrix`` (gimbal lock resolved with roll = 0)."""
    sp = -float(r[2, 0])
    if abs(sp) > 1.0 - 1e-12:
        pitch = np.copysign(np.pi / 2, sp)
        return np.array([0.0, pitch, np.arctan2(-r[0, 1], r[1, 1])])
    return np.array([np.arctan2(r[2, 1], r[2, 2]), np.arcsin(np.clip(sp, -1, 1)), np.arctan2(r[1, 0], r[0, 0])])


def revolute_twist(axis, point) -> np.ndarray:
    """Unit twist (−u × p, u) of a rotation about the line through ``point`` along ``axis``."""
    u = np.asarray(axis, dtype=np.float64)
    u = u / np.linalg.norm(u)
    return np.concatenate([-np.cross(u, np.asarray(point, dtype=np.float64)), u])


def prismatic_twist(axis) -> np.ndarray:
    """Unit twist (u, 0) of a translation along ``axis``."""
    u = np.asarray(axis, dtype=np.float64)
    return np.concatenate([u / np.linalg.norm(u), np.zeros(3)])


def twist_axis_point(xi: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """Direction and (for rotations) the point of the axis closest to the origin: p = ω × v / |ω|²."""
    v, w = np.asarray(xi[:3], float), np.asarray(xi[3:], float)
    nw = float(np.linalg.norm(w))
    if nw < 1e-12:
        return v / max(float(np.linalg.norm(v)), 1e-300), None
    return w / nw, np.cross(w, v) / (nw * nw)


def rotation_between(a, b) -> np.ndarray:
    """The smallest rotation R with R·â = b̂ (3×3); for opposite vectors, a half turn about the
    coordinate axis least aligned with ``a``."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    a = a / np.linalg.norm(a)
    b = b / np.linalg.norm(b)
    c = float(np.dot(a, b))
    if c > 1.0 - 1e-12:
        return np.eye(3)
    if c < -1.0 + 1e-12:
        p = np.cross(a, np.eye(3)[int(np.argmin(np.abs(a)))])
        p /= np.linalg.norm(p)
        return 2.0 * np.outer(p, p) - np.eye(3)
    v = np.cross(a, b)
    return exp_so3(v / np.linalg.norm(v) * np.arctan2(np.linalg.norm(v), c))
