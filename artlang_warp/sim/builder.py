"""Build a Newton model from an asset: directly with ``ModelBuilder``, or from our own URDF / USD export.

Modelling choices, the same on every build path so that the three paths can be compared:

* The root part is welded to the world; the asset's ``up`` is rotated onto the world +Z (as the USD
  exporter does) and gravity, when on, pulls along −Z.
* **Parts do not collide with each other, nor with anything else.** The design is kinematic-first: a
  language command moves a joint inside its supported interval, and the interval is the only
  constraint. The direct build creates no collision shapes at all; the URDF build clears the
  collide flag of every imported shape; the USD export authors no ``CollisionAPI``. There is no
  ground plane.
* Mass, centre of mass and inertia come from each part's mesh at ``SimConfig.density`` (the same
  function, :func:`~artlang_warp.exporters.layout.mass_properties`, writes the URDF inertials and the
  USD ``MassAPI``, so all three builds carry the same inertia).
* Every movable joint gets a PD drive (position target plus velocity feed-forward) whose gains are
  scaled to the joint's effective inertia and its worst-case gravity load (:func:`joint_gains`), an
  armature, stiff limits (MuJoCo limits are soft: ``limit_ke``/``limit_kd`` are set high) and no
  effort cap. Gains authored in the files are replaced by these, so a drive behaves the same on
  every path.
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Mapping

import numpy as np

from ..asset.graph import JointType
from ..asset.labels import sanitize_name
from ..asset.model import Asset
from ..asset.se3 import rotation_between, transform_inverse
from ..errors import SimulationError
from ..exporters.layout import DEFAULT_DENSITY, export_layout, mass_properties

if TYPE_CHECKING:  # pragma: no cover
    import newton

__all__ = ["SimConfig", "SimModel", "JointGains", "build_model", "joint_gains", "default_solver", "SOLVERS",
           "SOURCES"]

SOLVERS = ("mujoco_cpu", "mujoco_warp", "featherstone", "xpbd")
"""Solver names accepted by ``SimConfig.solver``."""
SOURCES = ("direct", "urdf", "usd")
"""How the Newton model is built: ModelBuilder calls, or our URDF / USD export loaded back."""


@dataclass(frozen=True)
class SimConfig:
    """Simulation settings. Units: seconds, radians, metres, kilograms."""

    fps: float = 60.0
    """Control and recording rate (frames per second); targets are refreshed every physics step."""
    substeps: int = 10
    """Physics steps per frame; dt = 1 / (fps · substeps) = 1/600 s by default. Keep it even so a
    captured CUDA graph ends on the same state buffer it started from."""
    gravity: float = 9.81
    """Magnitude of gravity along the asset's −up (m/s²); 0 switches gravity off. On by default: the
    drives must hold the parts, which is what a simulator user will see."""
    bandwidth: float = 30.0
    """ω, the drive's natural frequency (rad/s): ke ≥ I_eff ω² with I_eff the joint's effective inertia."""
    damping_ratio: float = 1.0
    """ζ of the drive: kd = 2 ζ √(ke · I_eff) (critically damped by default)."""
    sag_fraction: float = 0.25
    """ke is also raised until the worst-case static gravity sag τ_g / ke is this fraction of the
    settle tolerance, so a horizontal hinge (an oven door, a lid) still reaches its target."""
    max_omega_dt: float = 0.5
    """Upper bound on ω · dt of the drive; beyond it an explicit PD spring loses accuracy."""
    target_ke: tuple[float, float] | None = None
    """Fixed drive stiffness (per rad, per m) instead of the inertia-scaled one; None = scaled."""
    target_kd: tuple[float, float] | None = None
    """Fixed drive damping (per rad, per m), used with ``target_ke``; None = 2 ζ √(ke I_eff)."""
    armature: float = 0.01
    """Armature added about every movable joint axis (kg·m² or kg); it keeps very light parts
    (buttons, knobs) well conditioned. XPBD ignores it."""
    limit_ke: float = 1e6
    """Joint-limit stiffness. MuJoCo limits are soft; Newton's default (1e4) lets a heavy drawer
    overshoot its stop by centimetres."""
    limit_kd: float = 1e4
    """Joint-limit damping."""
    effort_limit: float = 1e6
    """Drive effort cap (N or N·m). Source files' effort limits are often placeholders, so they are
    not used: the drive is meant to reach any commanded target inside the interval."""
    density: float = DEFAULT_DENSITY
    """kg/m³ for mass and inertia from the part meshes (open meshes: 10 % of their bounding box)."""
    settle_tol_rad: float = math.radians(0.5)
    """|q − target| below which a rotational joint counts as settled (rad)."""
    settle_tol_m: float = 0.002
    """|q − target| below which a prismatic joint counts as settled (m)."""
    hold_seconds: float = 1.0
    """Simulated time after the last stage of the clip, during which the drives settle."""
    solver: str | None = None
    """One of ``SOLVERS``; None picks ``mujoco_cpu`` on a CPU device and ``mujoco_warp`` on CUDA."""
    solver_iterations: int | None = None
    """Constraint-solver iterations (MuJoCo's default 100 and XPBD's 10 when None)."""

    def __post_init__(self) -> None:
        if self.fps <= 0 or self.substeps < 1:
            raise SimulationError(f"fps must be positive and substeps ≥ 1, got {self.fps}, {self.substeps}")
        if self.solver is not None and self.solver not in SOLVERS:
            raise SimulationError(f"unknown solver {self.solver!r}; choose one of {', '.join(SOLVERS)}")
        if self.settle_tol_rad <= 0 or self.settle_tol_m <= 0:
            raise SimulationError("settle tolerances must be positive")

    @property
    def dt(self) -> float:
        """Physics time step (s)."""
        return 1.0 / (self.fps * self.substeps)

    def tolerance(self, unit: str) -> float:
        """Settle tolerance for a joint unit ("rad" or "m")."""
        return self.settle_tol_rad if unit == "rad" else self.settle_tol_m


def default_solver(config: SimConfig, device) -> str:
    """The solver a config asks for, resolving None by device (MuJoCo C on CPU, MuJoCo-Warp on CUDA)."""
    if config.solver is not None:
        return config.solver
    return "mujoco_warp" if str(device).startswith("cuda") else "mujoco_cpu"


@dataclass(frozen=True)
class JointGains:
    """Drive gains of one joint and the quantities they were derived from."""

    ke: float
    """Position gain (N·m/rad or N/m)."""
    kd: float
    """Velocity gain (N·m·s/rad or N·s/m)."""
    inertia: float
    """Effective inertia about / along the axis, armature included (kg·m² or kg)."""
    gravity_load: float
    """Worst-case static gravity torque / force on the joint over its rotation (N·m or N)."""


def _part_mass(asset: Asset, density: float) -> dict[str, tuple[float, np.ndarray, np.ndarray]]:
    """(mass, com, inertia about com) of every part in its link frame."""
    out = {}
    for name, p in asset.graph.parts.items():
        out[name] = mass_properties(p.vertices, p.faces, density=density)
    return out


def _subtrees(asset: Asset) -> dict[str, list[str]]:
    kids: dict[str, list[str]] = {}
    for j in asset.graph.joints:
        kids.setdefault(j.parent, []).append(j.child)
    out = {}
    for j in asset.graph.joints:
        stack, seen = [j.child], []
        while stack:
            n = stack.pop()
            seen.append(n)
            stack.extend(kids.get(n, []))
        out[j.name] = seen
    return out


def joint_gains(asset: Asset, config: SimConfig, state: Mapping[str, float] | None = None) -> dict[str, JointGains]:
    """PD gains per movable joint, scaled so every joint responds alike whatever its mass.

    I_eff is the subtree's inertia about the axis (revolute) or its mass (prismatic), plus the
    armature, at ``state`` (rest by default). ke = max(I_eff ω², τ_g / (sag_fraction · tol)), capped
    at I_eff (max_omega_dt / dt)², where τ_g is the largest gravity torque the subtree can exert on
    the joint (M g |r⊥| |ĝ⊥| for a hinge, M g |â·ĝ| for a slide); kd = 2 ζ √(ke I_eff).
    """
    g = asset.graph
    world = g.fk(state)
    masses = _part_mass(asset, config.density)
    subtree = _subtrees(asset)
    up = g.frame.up
    out = {}
    for j in g.movable_joints:
        axis, pivot = g.joint_world(j, state)
        axis = axis / np.linalg.norm(axis)
        m_tot, moment, inertia = 0.0, np.zeros(3), 0.0
        for n in subtree[j.name]:
            m, com, i_local = masses[n]
            r = world[n][:3, :3]
            c = r @ com + world[n][:3, 3]
            m_tot += m
            moment += m * c
            if j.type.is_rotational:
                d = c - pivot
                d_perp = d - axis * float(d @ axis)
                inertia += float(axis @ (r @ i_local @ r.T) @ axis) + m * float(d_perp @ d_perp)
        if j.type.is_rotational:
            c_sub = moment / max(m_tot, 1e-12)
            d = c_sub - pivot
            r_perp = float(np.linalg.norm(d - axis * float(d @ axis)))
            g_perp = math.sqrt(max(0.0, 1.0 - float(axis @ up) ** 2))
            load = m_tot * config.gravity * r_perp * g_perp
        else:
            inertia = m_tot
            load = m_tot * config.gravity * abs(float(axis @ up))
        inertia += config.armature
        unit = j.unit
        k = 0 if unit == "rad" else 1
        if config.target_ke is not None:
            ke = float(config.target_ke[k])
        else:
            ke = max(inertia * config.bandwidth ** 2, load / (config.sag_fraction * config.tolerance(unit)))
            ke = min(ke, inertia * (config.max_omega_dt / config.dt) ** 2)
        if config.target_kd is not None:
            kd = float(config.target_kd[k])
        else:
            kd = 2.0 * config.damping_ratio * math.sqrt(ke * inertia)
        out[j.name] = JointGains(ke=ke, kd=kd, inertia=inertia, gravity_load=load)
    return out


@dataclass
class SimModel:
    """A finalized Newton model of an asset (one or many worlds) and where its joints live in it."""

    model: "newton.Model"
    """The Newton model (``world_count`` identical copies of the asset)."""
    asset: Asset
    """The asset it was built from."""
    config: SimConfig
    """Settings it was built with."""
    source: str
    """"direct", "urdf" or "usd"."""
    path: Path | None
    """The URDF / USD file loaded: ``path`` or the export in ``workdir``; None for the direct build and for a
    temporary export, which is removed once Newton has read it."""
    device: str
    """Warp device the model lives on."""
    world_count: int
    """Number of worlds (copies of the asset)."""
    joints: list[str]
    """Movable joint names of the asset, in graph order; the column order of every per-joint array."""
    units: list[str]
    """Per joint: "rad" or "m"."""
    lower: np.ndarray
    """(J,) float64 lower ends of the supported intervals (−inf when unlimited)."""
    upper: np.ndarray
    """(J,) float64 upper ends (+inf when unlimited)."""
    q_index: np.ndarray
    """(J,) int32 index of each joint's coordinate in ``joint_q`` of world 0."""
    qd_index: np.ndarray
    """(J,) int32 index of each joint's DOF in ``joint_qd`` of world 0."""
    coords_per_world: int
    """Length of one world's block of ``joint_q``."""
    dofs_per_world: int
    """Length of one world's block of ``joint_qd``."""
    solver: str = "mujoco_cpu"
    """The solver the model was laid out for (a MuJoCo C batch shares one world; see build_model)."""
    gains: dict[str, JointGains] = field(default_factory=dict)
    """Drive gains per joint."""
    labels: dict[str, str] = field(default_factory=dict)
    """Asset joint name → Newton joint label."""

    @property
    def joint_count(self) -> int:
        return len(self.joints)

    def world_q_index(self, world: int) -> np.ndarray:
        """(J,) indices into ``joint_q`` of world ``world``."""
        return self.q_index + world * self.coords_per_world

    def configuration_array(self, configs: list[Mapping[str, float]]) -> np.ndarray:
        """(len(configs), J) float64 full configurations (rest values where a dict is silent)."""
        g = self.asset.graph
        out = np.zeros((len(configs), len(self.joints)))
        for i, c in enumerate(configs):
            full = g.configuration(c)
            out[i] = [full[n] for n in self.joints]
        return out


def _wp_transform(wp, t: np.ndarray):
    q = wp.quat_from_matrix(wp.mat33(*[float(x) for x in t[:3, :3].reshape(-1)]))
    return wp.transform(wp.vec3(*[float(x) for x in t[:3, 3]]), q)


def _root_name(asset: Asset) -> str:
    return sanitize_name(asset.name)


def _dfs_joints(g) -> list:
    """Joints in depth-first order from the root: MuJoCo's body tree wants it."""
    kids: dict[str, list] = {}
    for j in g.joints:
        kids.setdefault(j.parent, []).append(j)
    out, stack = [], list(reversed(kids.get(g.root, [])))
    while stack:
        j = stack.pop()
        out.append(j)
        stack.extend(reversed(kids.get(j.child, [])))
    return out


def _direct_builder(newton, wp, asset: Asset, config: SimConfig):
    """One world built with add_link / add_joint_*: bodies at the export frames E_k, no shapes."""
    g = asset.graph
    lay = export_layout(g)
    root = _root_name(asset)
    up = np.eye(4)
    up[:3, :3] = rotation_between(g.frame.up, (0.0, 0.0, 1.0))
    b = newton.ModelBuilder(up_axis=newton.Axis.Z, gravity=(0.0, 0.0, -config.gravity))
    body = {}
    order = _dfs_joints(g)
    for name in [g.root] + [j.child for j in order]:
        p = g.parts[name]
        mass, com, inertia = mass_properties(lay.local_vertices[name], p.faces, density=config.density)
        body[name] = b.add_link(xform=_wp_transform(wp, up @ lay.frames[name]), com=wp.vec3(*com.tolist()),
                                inertia=wp.mat33(*inertia.reshape(-1).tolist()), mass=float(mass),
                                label=f"{root}/{lay.link_names[name]}")
    joint_ids = [b.add_joint_fixed(-1, body[g.root], parent_xform=_wp_transform(wp, up @ lay.frames[g.root]),
                                   label=f"{root}/fixed_base")]
    for j in order:
        label = f"{root}/{lay.joint_names[j.name]}"
        common = dict(parent_xform=_wp_transform(wp, lay.origins[j.name]), child_xform=wp.transform_identity(),
                      label=label)
        if j.type is JointType.FIXED:
            joint_ids.append(b.add_joint_fixed(body[j.parent], body[j.child], **common))
            continue
        limits = {}
        if j.lower is not None and j.upper is not None:
            limits = dict(limit_lower=float(j.lower), limit_upper=float(j.upper))
        add = b.add_joint_revolute if j.type.is_rotational else b.add_joint_prismatic
        joint_ids.append(add(body[j.parent], body[j.child], axis=wp.vec3(*lay.axes[j.name].tolist()), **limits,
                             **common))
    b.add_articulation(joint_ids, label=root)
    return b, lay


def _export_for(asset: Asset, source: str, out: Path, config: SimConfig,
                state: Mapping[str, float] | None) -> Path:
    from ..exporters import export_urdf, export_usd

    stem = _root_name(asset)
    if source == "urdf":
        return export_urdf(asset, out / f"{stem}.urdf", state=state, verify=False, density=config.density)
    return export_usd(asset, out / f"{stem}.usda", state=state, verify=False, density=config.density)


def _file_builder(newton, wp, asset: Asset, config: SimConfig, source: str, path: Path):
    b = newton.ModelBuilder(up_axis=newton.Axis.Z, gravity=(0.0, 0.0, -config.gravity))
    # Set before importing so every imported DOF starts from sane values; the per-joint drive
    # gains are patched afterwards by label.
    b.default_joint_cfg.limit_ke = config.limit_ke
    b.default_joint_cfg.limit_kd = config.limit_kd
    b.default_joint_cfg.armature = config.armature
    b.default_joint_cfg.effort_limit = config.effort_limit
    if source == "urdf":
        up = np.eye(4)
        up[:3, :3] = rotation_between(asset.graph.frame.up, (0.0, 0.0, 1.0))
        b.add_urdf(str(path), xform=_wp_transform(wp, up), floating=False, enable_self_collisions=False)
    else:
        b.add_usd(str(path), floating=False)
    collide = int(newton.ShapeFlags.COLLIDE_SHAPES) | int(newton.ShapeFlags.COLLIDE_PARTICLES)
    for i in range(len(b.shape_flags)):
        b.shape_flags[i] = int(b.shape_flags[i]) & ~collide
    return b, export_layout(asset.graph)


def _add_markers(newton, b) -> None:
    """One massless 1 mm sphere per body, for a batch that MuJoCo C runs as one shared world.

    Newton's MuJoCo converter excludes contacts between every pair of bodies that has no colliding
    shape, one exclusion at a time through an O(bodies) name lookup: minutes for 256 copies of a
    cabinet. A marker on every body (and no collision filter pairs) leaves nothing to exclude. The
    markers never touch anything: the solver runs with contacts disabled.
    """
    cfg = newton.ModelBuilder.ShapeConfig(density=0.0)
    for body in range(b.body_count):
        b.add_shape_sphere(body, radius=0.001, cfg=cfg, label=f"{b.body_label[body]}/marker")


def _find_joint(labels: list[str], export_name: str, what: str) -> int:
    hits = [i for i, lab in enumerate(labels) if lab == export_name or lab.endswith("/" + export_name)]
    if len(hits) != 1:
        raise SimulationError(f"{what}: expected one Newton joint labelled …/{export_name}, found {len(hits)}")
    return hits[0]


def _configure_joints(newton, b, asset: Asset, lay, config: SimConfig, gains: dict[str, JointGains],
                      initial: Mapping[str, float], what: str) -> dict[str, int]:
    """Patch drive, limit and armature settings of every movable joint in builder ``b``; joint indices."""
    labels = list(b.joint_label)
    q_start, qd_start = list(b.joint_q_start), list(b.joint_qd_start)
    found = {}
    mode = int(newton.JointTargetMode.POSITION_VELOCITY)
    for j in asset.graph.movable_joints:
        ji = _find_joint(labels, lay.joint_names[j.name], what)
        qi, di = q_start[ji], qd_start[ji]
        gj = gains[j.name]
        b.joint_target_ke[di] = gj.ke
        b.joint_target_kd[di] = gj.kd
        b.joint_target_mode[di] = mode
        b.joint_armature[di] = config.armature
        b.joint_limit_ke[di] = config.limit_ke
        b.joint_limit_kd[di] = config.limit_kd
        b.joint_effort_limit[di] = config.effort_limit
        b.joint_velocity_limit[di] = 1e6
        b.joint_damping[di] = 0.0
        b.joint_friction[di] = 0.0
        b.joint_q[qi] = float(initial[j.name])
        b.joint_target_q[qi] = float(initial[j.name])
        b.joint_target_qd[di] = 0.0
        found[j.name] = ji
    return found


def build_model(asset: Asset, *, config: SimConfig | None = None, source: str = "direct", path=None,
                worlds: int = 1, device=None, state: Mapping[str, float] | None = None,
                workdir=None) -> SimModel:
    """Build a finalized Newton model of ``asset``: ``worlds`` copies, each welded to the world.

    ``source`` "direct" uses ModelBuilder calls; "urdf" / "usd" load ``path`` (or, when None, a fresh
    export of the asset into ``workdir`` or a temporary folder, removed once read) with ``add_urdf`` /
    ``add_usd``, so the exports are proven loadable. Joints are found by label (importers reorder them).
    ``state`` is the initial configuration (rest where silent). Parts do not collide (see the module
    docstring).
    """
    from .loadback import import_newton
    from ..kernels._warp import init_warp, resolve_device

    config = config or SimConfig()
    if source not in SOURCES:
        raise SimulationError(f"unknown model source {source!r}; choose one of {', '.join(SOURCES)}")
    if worlds < 1:
        raise SimulationError(f"worlds must be ≥ 1, got {worlds}")
    g = asset.graph
    if not g.movable_joints:
        raise SimulationError(f"asset {asset.name!r} has no movable joint to simulate")
    init_warp()
    wp, newton = import_newton()
    dev = resolve_device(device)
    initial = g.configuration(state)
    gains = joint_gains(asset, config, initial)
    file_path = None
    try:
        if source == "direct":
            b, lay = _direct_builder(newton, wp, asset, config)
        else:
            if path is not None or workdir is not None:
                file_path = Path(path) if path is not None else _export_for(asset, source, Path(workdir), config,
                                                                            state)
                b, lay = _file_builder(newton, wp, asset, config, source, file_path)
            else:  # Newton reads the file (and its meshes) while building: nothing is left behind
                with tempfile.TemporaryDirectory(prefix="artlang_sim_") as tmp:
                    b, lay = _file_builder(newton, wp, asset, config, source,
                                           _export_for(asset, source, Path(tmp), config, state))
    except SimulationError:
        raise
    except Exception as exc:  # an importer or builder rejecting the asset: one clear line
        raise SimulationError(f"could not build a Newton model of {asset.name!r} from {source}: {exc}") from exc
    found = _configure_joints(newton, b, asset, lay, config, gains, initial, f"{source} model of {asset.name!r}")
    coords, dofs = b.joint_coord_count, b.joint_dof_count
    q_index = np.array([b.joint_q_start[found[n.name]] for n in g.movable_joints], dtype=np.int32)
    qd_index = np.array([b.joint_qd_start[found[n.name]] for n in g.movable_joints], dtype=np.int32)
    labels = {n.name: b.joint_label[found[n.name]] for n in g.movable_joints}
    if worlds > 1:
        main = newton.ModelBuilder(up_axis=newton.Axis.Z, gravity=(0.0, 0.0, -config.gravity))
        # MuJoCo C simulates one world only, so on that path the copies share one world; they never
        # touch (contacts are disabled), so this changes nothing physically. Other solvers get a
        # world each.
        shared = default_solver(config, dev) == "mujoco_cpu"
        if shared:
            _add_markers(newton, b)
        main.replicate(b, worlds, separate_worlds=not shared)
        if shared:
            main.shape_collision_filter_pairs.clear()
        b = main
    try:
        model = b.finalize(device=dev)
    except Exception as exc:
        raise SimulationError(f"Newton could not finalize the {source} model of {asset.name!r}: {exc}") from exc
    if model.joint_coord_count != coords * worlds or model.joint_dof_count != dofs * worlds:
        raise SimulationError("replicated worlds do not have equal coordinate blocks")
    last = list(model.joint_label)
    q_start_last = model.joint_q_start.numpy()
    for n, lab in labels.items():
        # the copies keep the template's joint order: check it on the last world
        i = [k for k, l in enumerate(last) if l == lab][-1]
        if int(q_start_last[i]) != int(q_index[g.movable_joints.index(g.joint(n))]) + (worlds - 1) * coords:
            raise SimulationError(f"joint {n!r} is not at the same offset in every world")
    lower = np.array([-np.inf if j.lower is None else j.lower for j in g.movable_joints])
    upper = np.array([np.inf if j.upper is None else j.upper for j in g.movable_joints])
    return SimModel(model=model, asset=asset, config=config, source=source, path=file_path, device=str(dev),
                    world_count=worlds, joints=[j.name for j in g.movable_joints],
                    units=[j.unit for j in g.movable_joints], lower=lower, upper=upper, q_index=q_index,
                    qd_index=qd_index, coords_per_world=coords, dofs_per_world=dofs,
                    solver=default_solver(config, dev), gains=gains, labels=labels)


def body_world_transforms(sim: SimModel, state, world: int = 0) -> dict[str, np.ndarray]:
    """Newton body poses of one world as 4×4 matrices in the asset's base frame, keyed by part name.

    Used to check Newton's FK against ours: a part's export frame E_k moves with its link frame.
    """
    lay = export_layout(sim.asset.graph)
    up = np.eye(4)
    up[:3, :3] = rotation_between(sim.asset.graph.frame.up, (0.0, 0.0, 1.0))
    up_inv = transform_inverse(up)
    labels = list(sim.model.body_label)
    body_q = state.body_q.numpy()
    bodies_per_world = len(labels) // sim.world_count
    out = {}
    for name in sim.asset.graph.parts:
        link = lay.link_names[name]
        hits = [i for i, lab in enumerate(labels[:bodies_per_world]) if lab.endswith("/" + link)]
        if len(hits) != 1:
            continue
        x = body_q[hits[0] + world * bodies_per_world]
        t = np.eye(4)
        qx, qy, qz, qw = (float(v) for v in x[3:7])
        t[:3, :3] = np.array([
            [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
            [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
            [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)],
        ])
        t[:3, 3] = x[:3]
        out[name] = up_inv @ t
    return out
