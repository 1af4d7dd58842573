"""Evaluation: the seed's articulation metrics (Axis Ang, Axis Pos, Part Motion, Chamfer distances)."""

from .metrics import (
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

__all__ = [
    "CHAMFER_SAMPLES",
    "GroundTruthJoint",
    "axis_angle_error",
    "axis_position_error",
    "chamfer_distance",
    "evaluate_recovery",
    "joint_motion",
    "part_motion_error",
    "surface_samples",
]
