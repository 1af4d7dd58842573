"""Calibrated actuation: endpoint semantics, typed targets, motion clips and sweeps."""

from .endpoint import EndpointDecision, classify_endpoints, endpoint_features, static_parts
from .motion import clip_stages, smoothstep, sweep
from .targets import TargetOutcome, convert_target, format_value

__all__ = [
    "EndpointDecision",
    "classify_endpoints",
    "endpoint_features",
    "static_parts",
    "clip_stages",
    "smoothstep",
    "sweep",
    "TargetOutcome",
    "convert_target",
    "format_value",
]
