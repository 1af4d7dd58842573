"""Many commands or many variants of one command on one asset at once, as replicated Newton worlds.

Every variant gets its own world (``ModelBuilder.replicate``): the same asset, its own initial
configuration and its own stage targets. Variants with fewer stages hold their last configuration
through the extra stages. One solver steps all worlds together (MuJoCo C merges them into one model
on the CPU; MuJoCo-Warp runs one world per GPU thread block, in a CUDA graph).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from ..asset.model import Asset
from ..errors import SimulationError
from .builder import SimConfig, SimModel, build_model
from .run import JointReport, Stepper, _run_seconds, stage_waypoints

__all__ = ["BatchResult", "simulate_batch", "batch_waypoints"]


@dataclass
class BatchResult:
    """Outcome of a batch: one row per world (variant), one column per movable joint."""

    asset: str
    """Asset name."""
    solver: str
    """Solver name."""
    device: str
    """Warp device."""
    joints: list[str]
    """Movable joint names (columns)."""
    units: list[str]
    """"rad" or "m" per column."""
    target: np.ndarray
    """(W, J) float64 final commanded values."""
    reached: np.ndarray
    """(W, J) float64 simulated values at the end."""
    settle_time: np.ndarray
    """(W, J) float64 settle times (s from the start; NaN where not settled)."""
    max_limit_violation: np.ndarray
    """(W, J) float64 largest distance outside the supported interval."""
    finite: np.ndarray
    """(W, J) bool, False where a coordinate became NaN or infinite."""
    seconds: float
    """Simulated time per world (s)."""
    steps: int
    """Physics steps per world."""
    wall_seconds: float
    """Wall-clock time of the step loop (s), after the first frame (which compiles and captures)."""
    timed_steps: int
    """Physics steps inside ``wall_seconds``."""
    build_seconds: float = 0.0
    """Wall-clock time to build the model and the solver (s)."""
    reports: list[list[JointReport]] = field(default_factory=list)
    """Per world, per joint reports."""

    @property
    def world_count(self) -> int:
        return int(self.target.shape[0])

    @property
    def error(self) -> np.ndarray:
        """(W, J) reached − target."""
        return self.reached - self.target

    @property
    def world_steps_per_second(self) -> float:
        """Worlds × physics steps per wall-clock second, the batch throughput."""
        return self.world_count * self.timed_steps / max(self.wall_seconds, 1e-12)

    def to_json(self) -> dict:
        return {"asset": self.asset, "solver": self.solver, "device": self.device, "worlds": self.world_count,
                "joints": self.joints, "units": self.units, "seconds": self.seconds, "steps": self.steps,
                "wall_seconds": self.wall_seconds, "build_seconds": self.build_seconds,
                "world_steps_per_second": self.world_steps_per_second,
                "max_abs_error": {n: float(np.nanmax(np.abs(self.error[:, i]))) for i, n in enumerate(self.joints)},
                "all_finite": bool(self.finite.all()),
                "max_limit_violation": float(self.max_limit_violation.max(initial=0.0))}


def batch_waypoints(asset: Asset, variants: Sequence, states: Sequence[Mapping[str, float] | None] | None = None
                    ) -> tuple[list[list[dict[str, float]]], int]:
    """Per-variant waypoint lists padded to a common stage count (the last configuration repeated)."""
    if not len(variants):
        raise SimulationError("simulate_batch needs at least one variant")
    if states is not None and len(states) != len(variants):
        raise SimulationError(f"{len(states)} states given for {len(variants)} variants")
    ways = [stage_waypoints(asset, v, None if states is None else states[i]) for i, v in enumerate(variants)]
    stages = max(len(w) - 1 for w in ways)
    padded = [w + [w[-1]] * (stages + 1 - len(w)) for w in ways]
    return padded, stages


def simulate_batch(asset: Asset, variants: Sequence, *, states: Sequence[Mapping[str, float] | None] | None = None,
                   seconds_per_stage: float = 1.0, config: SimConfig | None = None, device=None,
                   source: str = "direct", seconds: float | None = None, model: SimModel | None = None,
                   use_graph: bool | None = None) -> BatchResult:
    """Simulate every variant (a grounding result, ``{joint: q}`` or a list of those) in its own world.

    E.g. 256 variants of "open the left door by X°": ``[{door: x} for x in angles]`` or the grounding
    results of the 256 commands. The clip, drives and reports are those of
    :func:`~artlang_warp.sim.simulate`; parts do not collide. ``model`` reuses a model built with
    ``worlds=len(variants)``.
    """
    config = model.config if model is not None and config is None else (config or SimConfig())
    ways, stages = batch_waypoints(asset, variants, states)
    t0 = time.perf_counter()
    if model is None:
        model = build_model(asset, config=config, source=source, worlds=len(variants), device=device)
    elif model.world_count != len(variants):
        raise SimulationError(f"the prebuilt model has {model.world_count} worlds for {len(variants)} variants")
    wps = np.stack([model.configuration_array(w) for w in ways])
    stepper = Stepper(model, wps, seconds_per_stage=seconds_per_stage, use_graph=use_graph)
    build = time.perf_counter() - t0
    total = _run_seconds(stages, seconds_per_stage, config, seconds)
    frames = max(2, int(round(total * config.fps)))
    import warp as wp

    stepper.frame()  # the first frame pays for kernel loading and, on CUDA, the graph's first launch
    wp.synchronize_device(model.device)
    t1 = time.perf_counter()
    for _ in range(frames - 1):
        stepper.frame()
    wp.synchronize_device(model.device)
    wall = time.perf_counter() - t1
    reports = stepper.reports()
    w_n, j_n = len(reports), model.joint_count

    def grid(get):
        return np.array([[get(reports[w][j]) for j in range(j_n)] for w in range(w_n)], dtype=np.float64)

    return BatchResult(asset=asset.name, solver=stepper.solver_name, device=model.device, joints=list(model.joints),
                       units=list(model.units), target=grid(lambda r: r.target), reached=grid(lambda r: r.reached),
                       settle_time=grid(lambda r: np.nan if r.settle_time is None else r.settle_time),
                       max_limit_violation=grid(lambda r: r.max_limit_violation),
                       finite=grid(lambda r: r.finite).astype(bool), seconds=stepper.time, steps=stepper.steps,
                       wall_seconds=wall, timed_steps=(frames - 1) * config.substeps, build_seconds=build,
                       reports=reports)
