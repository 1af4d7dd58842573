"""Grounding results and their JSON form (the ``artlang ground --json`` contract)."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from ..actuation.motion import clip_stages

__all__ = ["Status", "Target", "DirectiveResult", "GroundingResult"]


class Status(str, Enum):
    """What happened to a directive."""

    EXECUTED = "executed"
    ABSTAINED = "abstained"
    """Not acted on: ambiguous (margin below γ), no matching part, or unclear endpoints; see ``question``."""
    REJECTED = "rejected"
    """Understood but impossible: out of range, incompatible action or unit; see ``reason``."""


@dataclass(frozen=True)
class Target:
    """A joint target in the joint's own coordinate."""

    value: float
    """rad or m, as the input file defines the joint coordinate."""
    openness: float | None
    """0 closed … 1 open, when the joint's open endpoint is known."""
    unit: str
    """"rad" or "m"."""

    def to_json(self) -> dict:
        return {"value": self.value, "openness": self.openness, "unit": self.unit}


@dataclass
class DirectiveResult:
    """The outcome of one directive (one entry per part for an expanded plural)."""

    id: int
    """Directive id in the parsed graph."""
    text: str
    """The referring expression as written."""
    action: str | None
    """Canonical action, None for a reference-only landmark."""
    status: Status
    """executed, abstained or rejected."""
    part: str | None
    """Part (URDF link) name acted on or referred to."""
    joint: str | None
    """Driving joint name (URDF joint) of ``part``."""
    target: Target | None
    """Joint target of an executed action; None for landmarks and non-executed directives."""
    stage: int
    """1-based motion step: the command's stage, counted after any plural that moved in turn ("open
    the drawers one by one": one step per drawer)."""
    margin: float | None
    """Structured margin Δ_i (Eq. structured_margin); None where undefined. For a phrase with no kind
    that its side words alone resolve ("the left one", see ``outcome.sole_mover``), the part's
    spatial-score lead over the next movable part instead; None when its state word alone leaves one
    part ("the open one")."""
    candidates: list[str] = field(default_factory=list)
    """Competing parts, best first (for abstentions), or the chosen part."""
    question: str | None = None
    """Clarifying question when abstaining."""
    reason: str | None = None
    """Why the directive was rejected or abstained."""
    actionable: bool = True
    """False for reference-only landmarks."""
    label: str | None = None
    """Label of ``part``."""

    def to_json(self) -> dict:
        margin = self.margin
        if margin is not None and margin == float("inf"):
            margin = None
        return {
            "id": self.id,
            "text": self.text,
            "action": self.action,
            "status": self.status.value,
            "part": self.part,
            "joint": self.joint,
            "target": None if self.target is None else self.target.to_json(),
            "stage": self.stage,
            "margin": margin,
            "candidates": list(self.candidates),
            "question": self.question,
            "reason": self.reason,
            "actionable": self.actionable,
            "label": self.label,
        }


@dataclass
class GroundingResult:
    """All directives of a command, grounded, with the configurations the stages produce."""

    command: str
    """The command as given."""
    directives: list[DirectiveResult]
    """One entry per directive (plurals expand to one entry per part)."""
    initial_configuration: dict[str, float]
    """Joint values before the command (rest values for joints the state omitted)."""
    stage_configurations: list[dict[str, float]]
    """Configuration after each motion step, in order: one per stage of the command, and one per part
    of a plural moved in turn."""
    parsed: object = None
    """The DirectiveGraph the command parsed into."""
    solver: str | None = None
    """Which exact solver ran ("enumerate" or "milp")."""

    @property
    def configuration(self) -> dict[str, float]:
        """The final configuration after all executed directives."""
        return dict(self.stage_configurations[-1] if self.stage_configurations else self.initial_configuration)

    @property
    def executed(self) -> list[DirectiveResult]:
        return [d for d in self.directives if d.status is Status.EXECUTED and d.actionable]

    @property
    def abstained(self) -> list[DirectiveResult]:
        return [d for d in self.directives if d.status is Status.ABSTAINED]

    @property
    def rejected(self) -> list[DirectiveResult]:
        return [d for d in self.directives if d.status is Status.REJECTED]

    def clip(self, *, seconds_per_stage: float = 1.0, fps: float = 30.0) -> list[tuple[float, dict[str, float]]]:
        """The smoothstep motion q(t) = q_cur + h(t)(q* − q_cur), stage by stage (Eq. smooth_trajectory)."""
        return clip_stages([self.initial_configuration, *self.stage_configurations],
                           seconds_per_stage=seconds_per_stage, fps=fps)

    def to_json(self) -> dict:
        return {
            "command": self.command,
            "directives": [d.to_json() for d in self.directives],
            "configuration": self.configuration,
            "stages": [dict(c) for c in self.stage_configurations],
            "solver": self.solver,
        }
