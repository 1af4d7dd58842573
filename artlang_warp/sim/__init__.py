"""Newton simulation bridge."""

from .loadback import newton_joint_summary

__all__ = ["newton_joint_summary"]
