"""The paper's hyperparameters, in one place, each beside the equation it belongs to.

Every stage reads its defaults from here; nothing else in the package hard-codes these values.
Config objects are frozen dataclasses: build a modified copy with ``dataclasses.replace``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = [
    "GroundingConfig",
    "BindingConfig",
    "FieldConfig",
    "ActuationConfig",
    "Limits",
    "DEFAULT_GROUNDING",
    "DEFAULT_BINDING",
    "DEFAULT_FIELD",
    "DEFAULT_ACTUATION",
    "LIMITS",
]


@dataclass(frozen=True)
class GroundingConfig:
    """Weights of the structured grounding energy (Sec. "Directive Graph and Structured Grounding")."""

    lambda_sem: float = 1.63
    """λ_sem, weight of the semantic score in the unary term (Eq. structured_assignment)."""
    lambda_sp: float = 0.23
    """λ_sp, weight of the spatial score (Eq. structured_assignment)."""
    lambda_act: float = 0.53
    """λ_act, weight of the action score (Eq. structured_assignment)."""
    lambda_rel: float = 1.0
    """λ_R, weight of the pairwise relational term (Eq. structured_assignment)."""
    g_r: tuple[float, float, float, float, float, float] = (0.08, 0.52, 0.0, 0.0, 0.0, 0.0)
    """Linear relation scorer over the oriented 6-D feature (Eq. relation_score)."""
    beta: float = 0.6
    """β, mix of anchor similarity and dense-field LSE in the semantic score (Eq. semantic_score)."""
    tau_f: float = 0.1
    """τ_f, temperature of the dense log-sum-exp pooling (Eq. semantic_score)."""
    b_null: float = 0.43
    """b_null, bias of the null node (Eq. null_score)."""
    w_ent: float = 0.25
    """w_ent, weight of the semantic entropy in the null node (Eq. null_score)."""
    w_conf: float = 1.0
    """w_conf, weight of the parser's lack of confidence in the null node (Eq. null_score)."""
    tau_s: float = 0.1
    """τ_s, temperature of the semantic softmax whose entropy feeds the null node (Eq. null_score)."""
    gamma: float = 0.005
    """γ, structured-margin threshold below which a directive abstains (Eq. structured_margin)."""


@dataclass(frozen=True)
class ActuationConfig:
    """Calibrated actuation (Sec. "Calibrated Language-to-Joint Actuation")."""

    endpoint_margin: float = 0.1
    """Open/close commands abstain when |p(open) − p(closed)| is below this (Eq. endpoint_classifier)."""
    sweep: tuple[float, ...] = (-1.0, -0.5, 0.0, 0.5, 1.0)
    """Extrapolation values s of the sweep q(s) = q(0) + s(q(1) − q(0)) (Eq. linear_fraction)."""
    clip_seconds: float = 1.0
    """Duration of the smoothstep motion clip h(t) = 3t² − 2t³ (Eq. smooth_trajectory)."""


@dataclass(frozen=True)
class BindingConfig:
    """Open-vocabulary part binding (Eqs. proposal_cost, partial_matching)."""

    tau_dummy: float = 0.5
    """Cost of a part's private dummy in the Hungarian assignment (Eq. partial_matching)."""


@dataclass(frozen=True)
class FieldConfig:
    """Dense semantic field distillation (Eq. field_distillation)."""

    lr: float = 1e-3
    """Adam learning rate."""
    views: int = 8
    """Orbit views K."""
    image_size: int = 128
    """Side of the square distillation renders, in pixels."""
    max_steps: int = 2000
    """Upper bound on optimisation steps; distillation stops earlier when the loss plateaus."""


@dataclass(frozen=True)
class Limits:
    """Bounds on untrusted input (issue: reliability). Raising them is an explicit user choice."""

    max_command_chars: int = 2000
    max_parts: int = 512
    max_mesh_vertices: int = 5_000_000
    max_mesh_faces: int = 10_000_000
    max_proposals: int = 1024
    max_urdf_bytes: int = 50_000_000


DEFAULT_GROUNDING = GroundingConfig()
DEFAULT_ACTUATION = ActuationConfig()
DEFAULT_BINDING = BindingConfig()
DEFAULT_FIELD = FieldConfig()
LIMITS = Limits()
