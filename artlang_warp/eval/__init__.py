"""Evaluation: the seed's articulation metrics (Axis Ang, Axis Pos, Part Motion, Chamfer distances) and
the grounding protocol behind ``artlang eval`` (imported on first use: it loads the dataset tools)."""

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

_PROTOCOL = {"run_protocol", "evaluate_record", "evaluate_records", "calibrate_gamma"}


def __getattr__(name: str):
    if name in _PROTOCOL:
        from . import protocol

        return getattr(protocol, name)
    if name == "write_report":
        from .report import write_report

        return write_report
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "run_protocol",
    "evaluate_record",
    "evaluate_records",
    "calibrate_gamma",
    "write_report",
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
