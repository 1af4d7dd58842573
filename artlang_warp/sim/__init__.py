"""Newton simulation bridge: build a model of an asset, drive grounded targets, batch worlds.

Parts do not collide with each other (the design is kinematic-first; no collision shapes or contacts
are created), the root is welded to the world and gravity is on. See ``sim.builder`` for the
modelling choices and ``sim.run`` for the drive and the reports.
"""

from .batch import BatchResult, batch_waypoints, simulate_batch
from .builder import SOLVERS, SOURCES, JointGains, SimConfig, SimModel, build_model, default_solver, joint_gains
from .loadback import import_newton, newton_joint_summary
from .run import (JointReport, SimResult, Stepper, clip_targets, clip_targets_reference, directive_reports,
                  export_outcome, simulate, stage_waypoints)

__all__ = [
    "BatchResult",
    "JointGains",
    "JointReport",
    "SOLVERS",
    "SOURCES",
    "SimConfig",
    "SimModel",
    "SimResult",
    "Stepper",
    "batch_waypoints",
    "build_model",
    "clip_targets",
    "clip_targets_reference",
    "default_solver",
    "directive_reports",
    "export_outcome",
    "import_newton",
    "joint_gains",
    "newton_joint_summary",
    "simulate",
    "simulate_batch",
    "stage_waypoints",
]
