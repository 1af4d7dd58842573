"""Structured grounding: scores, exact global assignment with null nodes, margins and abstention."""

from .ground import MODES, actuate, ground, ground_many
from .result import DirectiveResult, GroundingResult, Status, Target
from .scene import Scene, anchor_text, scene_for
from .solver import Problem, Solution, solve, solve_enumerate, solve_milp

__all__ = [
    "ground",
    "ground_many",
    "actuate",
    "MODES",
    "GroundingResult",
    "DirectiveResult",
    "Status",
    "Target",
    "Scene",
    "scene_for",
    "anchor_text",
    "Problem",
    "Solution",
    "solve",
    "solve_enumerate",
    "solve_milp",
]
