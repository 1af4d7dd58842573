"""Seeded procedural articulated household objects with ground-truth spatial labels.

``generate(category, seed)`` builds an ``ArticulationGraph`` in the REP-103 frame (up +Z, front +X;
the viewer stands at +X looking back; "left"/"right" follow ``Frame.viewer_right``, never a
hard-coded axis), with
closed, outward-wound meshes per part, realistic sizes in metres and labels such as "left door",
"top drawer" or "second drawer from the top". Every movable joint is observed twice: q0 = 0 is the
closed state (doors shut, drawers in, knobs at their mark) and q1 the open/actuated one, so
``ProceduralAsset.states()`` gives the two meshes the mesh-input recovery is tested on.

Randomness comes only from ``numpy.random.default_rng(seed)``: one category and seed always give
identical arrays.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass, field

import numpy as np

from ..asset.graph import ArticulationGraph, Frame, Joint, JointType, Part
from ..asset.se3 import make_transform, prismatic_twist, revolute_twist
from ..errors import AssetError
from . import _appliances, _furniture, _objects
from . import meshgen as mg
from ._assembly import FRAME_FRONT, FRAME_UP, Assembly, PartSpec, compose_label, ordinal_names, snake

__all__ = ["CATEGORIES", "ProceduralAsset", "generate", "random_asset"]

_BUILDERS = {
    "cabinet": _furniture.build_cabinet,
    "dresser": _furniture.build_dresser,
    "wardrobe": _furniture.build_wardrobe,
    "nightstand": _furniture.build_nightstand,
    "filing_cabinet": _furniture.build_filing_cabinet,
    "desk": _furniture.build_desk,
    "fridge": _appliances.build_fridge,
    "microwave": _appliances.build_microwave,
    "oven": _appliances.build_oven,
    "dishwasher": _appliances.build_dishwasher,
    "washing_machine": _appliances.build_washing_machine,
    "laptop": _objects.build_laptop,
    "box": _objects.build_box,
    "toilet": _objects.build_toilet,
    "trash_can": _objects.build_trash_can,
    "safe": _objects.build_safe,
}

CATEGORIES: tuple[str, ...] = tuple(_BUILDERS)
"""Every category ``generate`` knows, lowercase snake_case."""

_COMMON_OPTIONS = ("segments",)


@dataclass
class ProceduralAsset:
    """One generated asset: the articulation graph plus its ground-truth language and two states."""

    graph: ArticulationGraph
    """Parts (meshes in their link frames, metres) and joints; root "body"; frame up +Z, front +X."""
    category: str
    """Category name, one of ``CATEGORIES``."""
    seed: int
    """The seed it was generated from."""
    labels: dict[str, str]
    """Part name → spatial ground-truth name ("left door", "second drawer from the top", "top drawer handle")."""
    fine_labels: dict[str, str]
    """Part name → fine-grained phrase ("oak cabinet door with a bar handle")."""
    nouns: dict[str, str]
    """Part name → bare noun ("door", "drawer", "knob", "lid", "seat", "handle", "body"...)."""
    open_state: dict[str, int]
    """Joint name → which observed state (0 or 1) is open, for joints with an open/closed meaning
    (doors, drawers, lids, seats, racks). Always 1 here. Knobs, buttons, levers and pedals are absent."""
    primitives: dict[str, tuple] = field(default_factory=dict, repr=False)
    """Part name → the ``meshgen.Prim`` specs (link frame) its mesh was tessellated from."""
    tessellation: mg.Tessellation = field(default_factory=mg.Tessellation, repr=False)
    """The tessellation of the meshes stored in ``graph``."""

    @property
    def state_configurations(self) -> tuple[dict[str, float], dict[str, float]]:
        """Joint coordinates of the two observed states: ({joint: q0}, {joint: q1}) (rad or m)."""
        js = self.graph.movable_joints
        return {j.name: j.q0 for j in js}, {j.name: j.q1 for j in js}

    def states(self, *, independent: bool = False, seed: int | None = None):
        """Per-part meshes in the base frame at the closed state q0 and the open state q1.

        Returns two dicts part name → ``trimesh.Trimesh`` (metres). With ``independent=True`` the
        state-1 meshes are tessellated afresh (other segment counts and cuts, random edge splits,
        shuffled vertex and face order, drawn from ``seed``; default: derived from the asset's seed),
        so no vertex of one state corresponds by index to a vertex of the other.
        """
        import trimesh

        c0, c1 = self.state_configurations
        tf0, tf1 = self.graph.fk(c0), self.graph.fk(c1)
        rng = np.random.default_rng(self.seed + 7919 if seed is None else seed) if independent else None
        out0, out1 = {}, {}
        for name, part in self.graph.parts.items():
            out0[name] = trimesh.Trimesh(_apply(tf0[name], part.vertices), part.faces.copy(), process=False)
            if rng is None:
                v, f = part.vertices, part.faces.copy()
            else:
                tess = mg.Tessellation(
                    segments=int(rng.integers(14, 40)),
                    cuts=int(rng.integers(0, 3)),
                    seed=int(rng.integers(2**31)),
                )
                v, f = mg.build_mesh(self.primitives[name], tess)
                v, f = mg.retessellate(v, f, rng)
            out1[name] = trimesh.Trimesh(_apply(tf1[name], v), f, process=False)
        return out0, out1


def _apply(t: np.ndarray, v: np.ndarray) -> np.ndarray:
    return v @ t[:3, :3].T + t[:3, 3]


def generate(category: str, seed: int = 0, **options) -> ProceduralAsset:
    """A procedural asset of ``category`` from ``seed`` (a non-negative int).

    Every category takes ``segments`` (int ≥ 8, default 24: segments per full turn of round parts).
    Category keywords (None = drawn from the seed; an unsupported one raises ``AssetError`` listing
    those the category takes):

    - cabinet: ``variant`` ("doors", "drawers_over_doors", "drawers_beside_doors"), ``door_count``
      (1–4), ``drawer_count``, ``handles`` (bool), ``shelves`` (bool)
    - dresser: ``rows`` (1–6), ``columns`` (1–3), ``handles``
    - wardrobe: ``door_count`` (1–4), ``drawers`` (bool), ``handles``
    - nightstand: ``variant`` ("drawers", "drawer_over_door"), ``drawer_count``, ``handles``
    - filing_cabinet: ``drawer_count`` (1–5), ``handles``
    - desk: ``pedestals`` ("left", "right", "both"), ``drawer_count`` (per pedestal),
      ``center_drawer`` (bool), ``handles``
    - fridge: ``variant`` ("top_freezer", "bottom_freezer", "side_by_side", "french_door"), ``handles``
    - microwave: ``controls`` ("knobs", "buttons"), ``handles``
    - oven: ``knob_count`` (1–8), ``drawer`` (bool), ``handles``
    - dishwasher: ``rack_count`` (1–2), ``handles``
    - washing_machine: ``hinge`` ("left", "right": the viewer's side), ``handles``
    - box: ``handles``; toilet: ``lever`` (bool); trash_can: ``shape`` ("round", "square"),
      ``pedal`` (bool); safe: ``hinge``; laptop: none.
    """
    key = str(category).strip().lower().replace(" ", "_").replace("-", "_")
    if key not in _BUILDERS:
        raise AssetError(f"unknown procedural category {category!r}; valid: {', '.join(CATEGORIES)}")
    builder = _BUILDERS[key]
    accepted = [p for p in inspect.signature(builder).parameters if p != "asm"]
    bad = sorted(set(options) - set(accepted) - set(_COMMON_OPTIONS))
    if bad:
        raise AssetError(
            f"{key}: unknown option(s) {bad}; supported: {', '.join(sorted(accepted + list(_COMMON_OPTIONS)))}"
        )
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise AssetError(f"seed must be a non-negative integer, got {seed!r}")
    segments = int(options.pop("segments", 24))
    if segments < 8:
        raise AssetError(f"segments must be at least 8, got {segments}")
    asm = Assembly(key, np.random.default_rng(int(seed)))
    try:
        builder(asm, **options)
        return _finalize(asm, int(seed), mg.Tessellation(segments=segments))
    except ValueError as exc:
        raise AssetError(f"{key} (seed {seed}): {exc}") from exc


def random_asset(seed: int, *, categories=None) -> ProceduralAsset:
    """An asset of a category picked from ``categories`` (default all) by ``seed``, built from ``seed``."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise AssetError(f"seed must be a non-negative integer, got {seed!r}")
    cats = tuple(CATEGORIES if categories is None else categories)
    if not cats:
        raise AssetError("random_asset needs at least one category")
    pick = cats[int(np.random.default_rng(int(seed)).integers(len(cats)))]
    return generate(pick, seed)


# ----------------------------------------------------------------------------- finalize
def _assign_labels(specs: list[PartSpec]) -> None:
    shapes: dict = {}
    for s in specs:
        if s.label is None and s.owner is None:
            shapes.setdefault(s.group, set()).add((s.n_rows, s.n_cols))
    for s in specs:
        if s.label is None and s.owner is None:
            s.label = compose_label(s.noun, s.row, s.n_rows, s.col, s.n_cols, v_word=s.v_word, h_word=s.h_word)
            if s.n_rows > 1 or s.n_cols > 1:
                s.attributes.setdefault("row", s.row)
                s.attributes.setdefault("column", s.col)
                s.attributes.setdefault("row_count", s.n_rows)
                s.attributes.setdefault("column_count", s.n_cols)
                # "second left drawer from the top" only makes sense in a regular grid; where rows
                # differ in column count, count rows only for parts that fill their row.
                regular = len(shapes[s.group]) == 1
                names = ordinal_names(s.noun, s.row, s.n_rows, s.col, s.n_cols, v_word=s.v_word, h_word=s.h_word,
                                      vertical=regular or s.n_cols == 1)
                s.attributes["ordinal_names"] = [n for n in names if n != s.label]
    for s in specs:
        if s.owner is not None:
            own = s.owner.label
            s.label = f"{s.noun} of the {own}" if " from the " in own or " row " in own else f"{own} {s.noun}"
    seen: dict[str, int] = {}
    for s in specs:
        if s.label in seen:
            raise ValueError(f"two parts would both be called {s.label!r}")
        seen[s.label] = 1
        s.name = snake(s.label)


def _finalize(asm: Assembly, seed: int, tess: mg.Tessellation) -> ProceduralAsset:
    specs = asm.parts
    _assign_labels(specs)
    parts, joints, prims = [], [], {}
    labels, fine, nouns, open_state = {}, {}, {}, {}
    for s in specs:
        local = tuple(p.shifted(-s.origin) for p in s.prims)
        v, f = mg.build_mesh(local, tess)
        attrs = dict(s.attributes)
        attrs["fine_label"] = s.fine
        attrs["noun"] = s.noun
        parts.append(Part(s.name, v, f, label=s.label, raw_label=s.raw, attributes=attrs))
        prims[s.name] = local
        labels[s.name], fine[s.name], nouns[s.name] = s.label, s.fine, s.noun
        if s.parent is None:
            continue
        j = s.joint
        jt = JointType(j.type)
        offset = s.origin - s.parent.origin
        if jt is JointType.FIXED:
            twist = np.zeros(6)
        elif jt is JointType.PRISMATIC:
            twist = prismatic_twist(j.axis)
        else:
            twist = revolute_twist(j.axis, np.asarray(j.pivot) - s.parent.origin)
        q1 = float(j.q1)
        lower, upper = (min(0.0, q1), max(0.0, q1)) if (j.limited and jt is not JointType.FIXED) else (None, None)
        jattrs = dict(j.attributes)
        jattrs["kind"] = j.kind
        if j.opens:
            jattrs["open_state"] = 1
            open_state[f"{s.name}_joint"] = 1
        joints.append(
            Joint(
                name=f"{s.name}_joint",
                type=jt,
                parent=s.parent.name,
                child=s.name,
                twist=twist,
                J0=make_transform(None, offset),
                q0=0.0,
                q1=q1 if jt is not JointType.FIXED else 0.0,
                lower=lower,
                upper=upper,
                rest=0.0,
                effort=j.effort,
                velocity=j.velocity,
                attributes=jattrs,
            )
        )
    graph = ArticulationGraph(parts, joints, frame=Frame(up=FRAME_UP, front=FRAME_FRONT), root=specs[0].name)
    return ProceduralAsset(
        graph=graph,
        category=asm.category,
        seed=seed,
        labels=labels,
        fine_labels=fine,
        nouns=nouns,
        open_state=open_state,
        primitives=prims,
        tessellation=tess,
    )
