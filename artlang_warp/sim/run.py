"""Drive grounded joint targets through a Newton simulation and report what was reached.

The commanded motion is the smoothstep clip of the grounding stage, q(t) = q_cur + h(u)(q* − q_cur)
with h(u) = 3u² − 2u³ and u the time inside the stage (Eq. smooth_trajectory), one stage after the
other. A Warp kernel evaluates it on the device every physics step and writes the PD drive's position
target and velocity feed-forward, so the whole step loop can be captured in a CUDA graph. Another
kernel tracks, per world and joint, the largest limit violation, the last time the joint was outside
its settle tolerance and any non-finite value, without reading the state back to the host.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np
import warp as wp

from ..asset.model import Asset
from ..errors import SimulationError
from .builder import SimConfig, SimModel, build_model

__all__ = ["JointReport", "SimResult", "simulate", "stage_waypoints", "clip_targets", "clip_targets_reference",
           "directive_reports", "export_outcome", "Stepper", "make_solver"]

_UNLIMITED = 1.0e30


# ---------------------------------------------------------------------------------------- kernels
@wp.kernel
def _clip_targets(
    # inputs
    step: wp.array[wp.int32],
    step_offset: int,
    dt: float,
    stage_seconds: float,
    waypoints: wp.array3d[float],
    q_index: wp.array[wp.int32],
    qd_index: wp.array[wp.int32],
    coords_per_world: int,
    dofs_per_world: int,
    # outputs
    target_q_out: wp.array[float],
    target_qd_out: wp.array[float],
):
    world, j = wp.tid()
    t = float(step[0] + step_offset + 1) * dt
    stages = waypoints.shape[1] - 1
    q = waypoints[world, 0, j]
    qd = float(0.0)
    if stages > 0:
        s = wp.clamp(int(wp.floor(t / stage_seconds)), 0, stages - 1)
        u = wp.clamp((t - float(s) * stage_seconds) / stage_seconds, 0.0, 1.0)
        a = waypoints[world, s, j]
        b = waypoints[world, s + 1, j]
        q = a + (3.0 * u * u - 2.0 * u * u * u) * (b - a)
        if u < 1.0:
            qd = (6.0 * u - 6.0 * u * u) / stage_seconds * (b - a)
    target_q_out[world * coords_per_world + q_index[j]] = q
    target_qd_out[world * dofs_per_world + qd_index[j]] = qd


@wp.kernel
def _track_joints(
    # inputs
    step: wp.array[wp.int32],
    step_offset: int,
    dt: float,
    joint_q: wp.array[float],
    q_index: wp.array[wp.int32],
    coords_per_world: int,
    lower: wp.array[float],
    upper: wp.array[float],
    goal: wp.array2d[float],
    tolerance: wp.array[float],
    # outputs
    violation_out: wp.array2d[float],
    last_outside_out: wp.array2d[float],
    nonfinite_out: wp.array2d[wp.int32],
):
    world, j = wp.tid()
    q = joint_q[world * coords_per_world + q_index[j]]
    if not wp.isfinite(q):
        nonfinite_out[world, j] = 1
        return
    v = wp.max(wp.max(lower[j] - q, q - upper[j]), 0.0)
    violation_out[world, j] = wp.max(violation_out[world, j], v)
    if wp.abs(q - goal[world, j]) > tolerance[j]:
        last_outside_out[world, j] = float(step[0] + step_offset + 1) * dt


@wp.kernel
def _advance_step(step_out: wp.array[wp.int32]):
    step_out[0] = step_out[0] + 1


def clip_targets_reference(t: float, waypoints: np.ndarray, stage_seconds: float) -> tuple[np.ndarray, np.ndarray]:
    """NumPy twin of the clip kernel: (q, qd) at time ``t`` for waypoints (W, S+1, J) (Eq. smooth_trajectory)."""
    w = np.asarray(waypoints, dtype=np.float64)
    stages = w.shape[1] - 1
    if stages == 0:
        return w[:, 0].copy(), np.zeros_like(w[:, 0])
    s = int(np.clip(math.floor(t / stage_seconds), 0, stages - 1))
    u = float(np.clip((t - s * stage_seconds) / stage_seconds, 0.0, 1.0))
    a, b = w[:, s], w[:, s + 1]
    q = a + (3 * u * u - 2 * u ** 3) * (b - a)
    qd = (6 * u - 6 * u * u) / stage_seconds * (b - a) if u < 1.0 else np.zeros_like(a)
    return q, qd


def clip_targets(t: float, waypoints: np.ndarray, stage_seconds: float, *,
                 device=None) -> tuple[np.ndarray, np.ndarray]:
    """The clip kernel evaluated once at time ``t`` (for tests against the reference): (q, qd) of shape (W, J)."""
    from ..kernels._warp import resolve_device

    w = np.asarray(waypoints, dtype=np.float32)
    if w.ndim != 3 or w.shape[1] < 1:
        raise SimulationError(f"waypoints must have shape (W, S+1, J), got {w.shape}")
    if stage_seconds <= 0:
        raise SimulationError("stage_seconds must be positive")
    dev = resolve_device(device)
    n_w, _, n_j = w.shape
    dt = 1e-3
    step = wp.array([int(round(t / dt)) - 1], dtype=wp.int32, device=dev)
    idx = wp.array(np.arange(n_j, dtype=np.int32), dtype=wp.int32, device=dev)
    q = wp.zeros(n_w * n_j, dtype=float, device=dev)
    qd = wp.zeros(n_w * n_j, dtype=float, device=dev)
    wp.launch(_clip_targets, dim=(n_w, n_j),
              inputs=[step, 0, dt, float(stage_seconds), wp.array(w, device=dev), idx, idx, n_j, n_j],
              outputs=[q, qd], device=dev)
    return q.numpy().reshape(n_w, n_j), qd.numpy().reshape(n_w, n_j)


# --------------------------------------------------------------------------------------- reports
@dataclass
class JointReport:
    """What one joint reached against its final commanded target (units of the joint: rad or m)."""

    joint: str
    """Asset joint name."""
    target: float
    """Final commanded value."""
    reached: float
    """Simulated value at the end of the run."""
    error: float
    """reached − target (signed)."""
    settle_time: float | None
    """Seconds from the start after which |q − target| stayed within the settle tolerance; None when it
    was still outside at the end."""
    max_limit_violation: float
    """Largest distance outside [lower, upper] over every physics step (0 for unlimited joints)."""
    unit: str
    """"rad" or "m"."""
    initial: float = 0.0
    """Value at the start."""
    finite: bool = True
    """False when the joint coordinate became NaN or infinite."""

    @property
    def moved(self) -> bool:
        return abs(self.target - self.initial) > 1e-9

    def to_json(self) -> dict:
        return {"joint": self.joint, "unit": self.unit, "initial": self.initial, "target": self.target,
                "reached": self.reached, "error": self.error, "settle_time": self.settle_time,
                "max_limit_violation": self.max_limit_violation, "finite": self.finite}


@dataclass
class SimResult:
    """Outcome of one simulated command on one asset."""

    asset: str
    """Asset name."""
    source: str
    """How the model was built: "direct", "urdf" or "usd"."""
    solver: str
    """Solver name."""
    device: str
    """Warp device."""
    joints: list[JointReport]
    """One report per movable joint, in the asset's joint order."""
    seconds: float
    """Simulated time (s)."""
    motion_seconds: float
    """Duration of the commanded clip (stages × seconds per stage); the rest is the hold."""
    steps: int
    """Physics steps taken."""
    wall_seconds: float
    """Wall-clock time of the step loop (s)."""
    trajectory: list[tuple[float, dict[str, float]]] = field(default_factory=list)
    """Recorded (t, {joint: q}) at every frame, t = 0 included; usable as the USD clip."""
    directives: list[dict] = field(default_factory=list)
    """Per executed directive: id, joint, target, reached, error (empty for explicit targets)."""
    config: SimConfig | None = None
    """Settings used."""

    @property
    def finite(self) -> bool:
        return all(r.finite for r in self.joints)

    def report(self, joint: str) -> JointReport:
        for r in self.joints:
            if r.joint == joint:
                return r
        raise KeyError(joint)

    @property
    def final_configuration(self) -> dict[str, float]:
        return {r.joint: r.reached for r in self.joints}

    def to_json(self) -> dict:
        return {"asset": self.asset, "source": self.source, "solver": self.solver, "device": self.device,
                "seconds": self.seconds, "motion_seconds": self.motion_seconds, "steps": self.steps,
                "dt": None if self.config is None else self.config.dt, "wall_seconds": self.wall_seconds,
                "finite": self.finite, "joints": [r.to_json() for r in self.joints],
                "directives": list(self.directives)}


# --------------------------------------------------------------------------------------- targets
def _is_grounding_result(obj: Any) -> bool:
    return hasattr(obj, "stage_configurations") and hasattr(obj, "initial_configuration")


def stage_waypoints(asset: Asset, targets, state: Mapping[str, float] | None = None) -> list[dict[str, float]]:
    """Full configurations [q_initial, q_after_stage_1, ...] from what the caller commands.

    ``targets`` is a grounding result (its initial and per-stage configurations), one ``{joint: q}``
    dict (one stage) or a list of such dicts (one stage each, cumulative). Values outside a joint's
    supported interval are refused: grounding never emits one (it rejects instead), so such a target is a caller error.
    """
    g = asset.graph
    if _is_grounding_result(targets):
        first = g.configuration(targets.initial_configuration or state)
        stages = [dict(c) for c in targets.stage_configurations]
    elif isinstance(targets, Mapping):
        first, stages = g.configuration(state), [dict(targets)]
    elif isinstance(targets, Sequence) and not isinstance(targets, (str, bytes)):
        first, stages = g.configuration(state), [dict(t) for t in targets]
    else:
        raise SimulationError(f"targets must be a grounding result, a {{joint: value}} dict or a list of them, "
                              f"got {type(targets).__name__}")
    out, cur = [first], dict(first)
    for st in stages:
        for name, v in st.items():
            j = g.joint(name)
            if not j.movable:
                raise SimulationError(f"joint {name!r} is fixed and cannot be driven")
            if not j.contains(float(v), tol=1e-6):
                raise SimulationError(f"target {float(v):g} {j.unit} for joint {name!r} is outside its range "
                                      f"[{j.lower:g}, {j.upper:g}]")
        cur = g.configuration({**cur, **st})
        out.append(dict(cur))
    return out


# ---------------------------------------------------------------------------------------- solver
def make_solver(sim: SimModel, name: str):
    """A Newton solver for the model. Contacts are disabled: parts do not collide (see sim.builder)."""
    from .loadback import import_newton

    _, newton = import_newton()
    it = sim.config.solver_iterations
    try:
        if name == "mujoco_cpu":
            sizes = {}
            if sim.world_count > 1:
                # Constraint rows are joint limits only (no contacts, no friction loss), each a unit
                # Jacobian row; sizing them here skips an O(bodies²) estimate in the converter.
                nv = sim.model.joint_dof_count
                sizes = dict(njmax=nv + 8, njmax_nnz=(nv + 8) * 4)
            return newton.solvers.SolverMuJoCo(sim.model, use_mujoco_cpu=True, disable_contacts=True,
                                               iterations=it, **sizes)
        if name == "mujoco_warp":
            return newton.solvers.SolverMuJoCo(sim.model, use_mujoco_cpu=False, disable_contacts=True,
                                               iterations=it)
        if name == "featherstone":
            return newton.solvers.SolverFeatherstone(sim.model)
        if name == "xpbd":
            return newton.solvers.SolverXPBD(sim.model, iterations=it or 10)
    except ImportError as exc:
        raise SimulationError(f"solver {name!r} is unavailable ({exc}); pip install 'newton[sim]'") from None
    raise SimulationError(f"unknown solver {name!r}")


class Stepper:
    """The physics loop of one model: targets from the clip kernel, solver step, tracking kernel.

    ``waypoints`` is (W, S+1, J) float: world w's configuration before stage 1 and after every stage.
    """

    def __init__(self, sim: SimModel, waypoints: np.ndarray, *, seconds_per_stage: float, solver: str | None = None,
                 use_graph: bool | None = None):
        from .loadback import import_newton

        _, newton = import_newton()
        self.newton = newton
        self.sim = sim
        cfg = sim.config
        self.dt = cfg.dt
        w = np.asarray(waypoints, dtype=np.float64)
        if w.shape[0] != sim.world_count or w.shape[2] != sim.joint_count:
            raise SimulationError(f"waypoints {w.shape} do not match {sim.world_count} worlds × "
                                  f"{sim.joint_count} joints")
        if seconds_per_stage <= 0:
            raise SimulationError(f"seconds per stage must be positive, got {seconds_per_stage}")
        self.waypoints = w
        self.stage_seconds = float(seconds_per_stage)
        self.solver_name = solver or sim.solver
        if sim.world_count > 1 and (self.solver_name == "mujoco_cpu") != (sim.solver == "mujoco_cpu"):
            raise SimulationError(f"a {sim.world_count}-world model laid out for {sim.solver} cannot run on "
                                  f"{self.solver_name}; build it with SimConfig(solver={self.solver_name!r})")
        dev = sim.device
        model = sim.model
        n_w, n_j = sim.world_count, sim.joint_count
        # initial configuration of every world, also as the first drive target
        q0 = model.joint_q.numpy()
        for k in range(n_w):
            q0[sim.world_q_index(k)] = w[k, 0]
        model.joint_q.assign(q0)
        model.joint_qd.zero_()
        self.state_0, self.state_1 = model.state(), model.state()
        self.control = model.control()
        self.control.joint_target_q.assign(q0)
        newton.eval_fk(model, model.joint_q, model.joint_qd, self.state_0)
        self.solver = make_solver(sim, self.solver_name)
        self.step_counter = wp.zeros(1, dtype=wp.int32, device=dev)
        self.waypoints_wp = wp.array(w.astype(np.float32), dtype=float, device=dev)
        self.q_index = wp.array(sim.q_index, dtype=wp.int32, device=dev)
        self.qd_index = wp.array(sim.qd_index, dtype=wp.int32, device=dev)
        lo = np.where(np.isfinite(sim.lower), sim.lower, -_UNLIMITED).astype(np.float32)
        hi = np.where(np.isfinite(sim.upper), sim.upper, _UNLIMITED).astype(np.float32)
        self.lower = wp.array(lo, dtype=float, device=dev)
        self.upper = wp.array(hi, dtype=float, device=dev)
        self.goal = wp.array(w[:, -1].astype(np.float32), dtype=float, device=dev)
        self.tolerance = wp.array(np.array([cfg.tolerance(u) for u in sim.units], np.float32), dtype=float, device=dev)
        self.violation = wp.zeros((n_w, n_j), dtype=float, device=dev)
        self.last_outside = wp.zeros((n_w, n_j), dtype=float, device=dev)
        self.nonfinite = wp.zeros((n_w, n_j), dtype=wp.int32, device=dev)
        self.steps = 0
        self.graph = None
        cuda = str(dev).startswith("cuda")
        # an odd substep count would leave the newest state in the other buffer after each replay
        want_graph = (use_graph is None or use_graph) and cfg.substeps % 2 == 0
        self._device_clock = bool(want_graph and cuda)
        if self._device_clock:
            states = (self.state_0, self.state_1)
            try:
                with wp.ScopedCapture(device=dev) as capture:
                    self._substeps()
                self.graph = capture.graph
            except Exception as exc:  # a solver path that cannot be captured still runs, launch by launch
                import warnings

                warnings.warn(f"CUDA graph capture failed ({exc}); stepping without a graph", RuntimeWarning)
                self.graph, self._device_clock = None, False
                self.state_0, self.state_1 = states

    def _substeps(self) -> None:
        # Time is step_counter (on the device, advanced by a kernel, so a captured graph replays it)
        # plus a host-side offset (used without a graph: one launch fewer per step).
        sim, cfg, model = self.sim, self.sim.config, self.sim.model
        n_w, n_j = sim.world_count, sim.joint_count
        dev = sim.device
        for k in range(cfg.substeps):
            offset = 0 if self._device_clock else self.steps + k
            wp.launch(_clip_targets, dim=(n_w, n_j),
                      inputs=[self.step_counter, offset, self.dt, self.stage_seconds, self.waypoints_wp, self.q_index,
                              self.qd_index, sim.coords_per_world, sim.dofs_per_world],
                      outputs=[self.control.joint_target_q, self.control.joint_target_qd], device=dev)
            self.state_0.clear_forces()
            self.solver.step(self.state_0, self.state_1, self.control, None, self.dt)
            self.state_0, self.state_1 = self.state_1, self.state_0
            if self.solver_name == "xpbd":  # XPBD only advances body poses
                self.newton.eval_ik(model, self.state_0, self.state_0.joint_q, self.state_0.joint_qd)
            wp.launch(_track_joints, dim=(n_w, n_j),
                      inputs=[self.step_counter, offset, self.dt, self.state_0.joint_q, self.q_index,
                              sim.coords_per_world, self.lower, self.upper, self.goal, self.tolerance],
                      outputs=[self.violation, self.last_outside, self.nonfinite], device=dev)
            if self._device_clock:
                wp.launch(_advance_step, dim=1, inputs=[], outputs=[self.step_counter], device=dev)

    def frame(self) -> None:
        """Advance one frame (``substeps`` physics steps)."""
        if self.graph is not None:
            wp.capture_launch(self.graph)
        else:
            self._substeps()
        self.steps += self.sim.config.substeps

    @property
    def time(self) -> float:
        return self.steps * self.dt

    def joint_values(self) -> np.ndarray:
        """(W, J) current joint coordinates (copies to the host)."""
        q = self.state_0.joint_q.numpy()
        sim = self.sim
        return np.stack([q[sim.world_q_index(k)] for k in range(sim.world_count)]).astype(np.float64)

    def reports(self) -> list[list[JointReport]]:
        """Per world, per joint reports at the current time."""
        sim = self.sim
        reached = self.joint_values()
        viol = self.violation.numpy()
        last = self.last_outside.numpy()
        bad = self.nonfinite.numpy()
        now = self.time
        out = []
        for k in range(sim.world_count):
            row = []
            for i, name in enumerate(sim.joints):
                target = float(self.waypoints[k, -1, i])
                finite = not bad[k, i] and math.isfinite(reached[k, i])
                outside_now = not finite or abs(reached[k, i] - target) > sim.config.tolerance(sim.units[i])
                settle = None if outside_now or last[k, i] >= now - 0.5 * self.dt else (
                    0.0 if last[k, i] == 0.0 else float(last[k, i]) + self.dt)
                row.append(JointReport(joint=name, target=target, reached=float(reached[k, i]),
                                       error=float(reached[k, i] - target), settle_time=settle,
                                       max_limit_violation=float(viol[k, i]), unit=sim.units[i],
                                       initial=float(self.waypoints[k, 0, i]), finite=bool(finite)))
            out.append(row)
        return out


def _run_seconds(stage_count: int, seconds_per_stage: float, config: SimConfig, seconds: float | None) -> float:
    return float(seconds) if seconds is not None else stage_count * seconds_per_stage + config.hold_seconds


def simulate(asset: Asset, result_or_targets, *, seconds_per_stage: float = 1.0, config: SimConfig | None = None,
             device=None, record: bool = True, state: Mapping[str, float] | None = None, source: str = "direct",
             model: SimModel | None = None, seconds: float | None = None) -> SimResult:
    """Simulate a grounded command (or explicit targets) on ``asset`` with PD drives following the clip.

    ``result_or_targets``: a grounding result, ``{joint: q}`` or a list of those (one per stage); see
    :func:`stage_waypoints`. Each stage lasts ``seconds_per_stage`` and follows the smoothstep clip
    q(t) = q_cur + h(u)(q* − q_cur), h(u) = 3u² − 2u³ (Eq. smooth_trajectory); then the drives hold
    for ``config.hold_seconds`` (or the run lasts ``seconds`` in all). Abstained and rejected
    directives change no stage configuration, so they produce no motion. ``model`` reuses a model
    built by :func:`~artlang_warp.sim.build_model` (one world); otherwise one is built from ``source``.
    Parts do not collide with each other; gravity is on (see :class:`SimConfig`).
    """
    config = model.config if model is not None and config is None else (config or SimConfig())
    way = stage_waypoints(asset, result_or_targets, state)
    if model is None:
        model = build_model(asset, config=config, source=source, device=device, state=way[0])
    elif model.world_count != 1:
        raise SimulationError("simulate() drives one world; use simulate_batch() for many")
    elif model.config != config:
        raise SimulationError("the prebuilt model was built with a different SimConfig")
    wps = model.configuration_array(way)[None]
    stepper = Stepper(model, wps, seconds_per_stage=seconds_per_stage)
    total = _run_seconds(len(way) - 1, seconds_per_stage, config, seconds)
    frames = max(1, int(round(total * config.fps)))
    traj = []
    if record:
        traj.append((0.0, dict(zip(model.joints, map(float, wps[0, 0])))))
    t0 = time.perf_counter()
    for f in range(frames):
        stepper.frame()
        if record:
            q = stepper.joint_values()[0]
            traj.append(((f + 1) / config.fps, dict(zip(model.joints, map(float, q)))))
    wp.synchronize_device(model.device)
    wall = time.perf_counter() - t0
    reports = stepper.reports()[0]
    res = SimResult(asset=asset.name, source=model.source, solver=stepper.solver_name, device=model.device,
                    joints=reports, seconds=stepper.time, motion_seconds=(len(way) - 1) * seconds_per_stage,
                    steps=stepper.steps, wall_seconds=wall, trajectory=traj, config=config)
    if _is_grounding_result(result_or_targets):
        res.directives = directive_reports(result_or_targets, res, seconds_per_stage=seconds_per_stage)
    return res


def _status(d) -> str:
    s = getattr(d, "status", None)
    return str(getattr(s, "value", s))


def _q_at(res: SimResult, t: float, joint: str) -> float:
    if not res.trajectory:
        return res.report(joint).reached
    times = np.array([tt for tt, _ in res.trajectory])
    i = int(np.argmin(np.abs(times - t)))
    return float(res.trajectory[i][1][joint])


def directive_reports(result, sim: SimResult, *, seconds_per_stage: float = 1.0) -> list[dict]:
    """Reached against target per executed directive, in the joint's unit.

    ``index`` is the directive's position in ``result.directives`` (plurals expand to several entries
    with one id). Directive stages are 1-based. A directive's joint is read when its stage target
    stops being the commanded one: at the start of the next stage that retargets the joint, else at
    the end of the run.
    """
    stages = list(result.stage_configurations)
    out = []
    for index, d in enumerate(result.directives):
        if _status(d) != "executed" or not getattr(d, "actionable", True):
            continue
        joint, tgt = getattr(d, "joint", None), getattr(d, "target", None)
        if joint is None or tgt is None:
            continue
        value = float(tgt["value"] if isinstance(tgt, Mapping) else tgt.value)
        stage = getattr(d, "stage", None)
        read_at = None
        if isinstance(stage, int) and 1 <= stage <= len(stages):
            mine = stages[stage - 1].get(joint, value)
            for k in range(stage, len(stages)):
                if abs(stages[k].get(joint, mine) - mine) > 1e-12:
                    read_at = k * seconds_per_stage
                    break
        reached = sim.report(joint).reached if read_at is None else _q_at(sim, read_at, joint)
        out.append({"index": index, "id": getattr(d, "id", None), "part": getattr(d, "part", None), "joint": joint,
                    "target": value, "reached": reached, "error": reached - value, "unit": sim.report(joint).unit})
    return out


def export_outcome(asset: Asset, sim: SimResult, *, configuration: Mapping[str, float] | None = None,
                   urdf=None, usd=None, verify: bool = True) -> dict[str, str]:
    """Write the outcome: a URDF recording the commanded configuration (``<artlang:state>`` and the
    sidecar) and/or a USD with the simulated motion as time-sampled body transforms and the commanded
    configuration as drive targets. Both are language-annotated and, with ``verify``, loaded back
    into Newton before they replace the outputs. ``configuration`` defaults to the final targets."""
    from ..exporters import export_urdf, export_usd

    cfg = dict(configuration) if configuration is not None else {r.joint: r.target for r in sim.joints}
    fps = sim.config.fps if sim.config is not None else 60.0
    written = {}
    if urdf is not None:
        written["urdf"] = str(export_urdf(asset, urdf, state=cfg, verify=verify, verify_newton=verify))
    if usd is not None:
        written["usd"] = str(export_usd(asset, usd, state=cfg, clip=sim.trajectory or None, fps=fps, verify=verify,
                                        verify_newton=verify))
    return written
