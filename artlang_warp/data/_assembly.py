"""Building blocks shared by the category generators: part/joint specs, spatial labels, fronts.

Geometry is authored in the base frame (REP-103: up +Z, front +X) using front-face coordinates
``(x, r, z)`` where ``r`` runs along the viewer's right (``Frame.viewer_right``); every link frame is
axis-aligned with the base at the closed state, so a spec's primitives move into its link frame by a
plain translation.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np

from ..asset.graph import Frame
from . import meshgen as mg

FRAME_UP, FRAME_FRONT = "+z", "+x"
_F = Frame(up=FRAME_UP, front=FRAME_FRONT)
FRONT = _F.front.copy()
UP = _F.up.copy()
RIGHT = _F.viewer_right  # the viewer's right, computed rather than assumed
ORDINALS = ("first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth", "tenth")


def P(x: float, r: float, z: float) -> np.ndarray:
    """Base-frame point at depth x along the front, r along the viewer's right, height z (metres)."""
    return x * FRONT + r * RIGHT + z * UP


def box_xrz(x0, x1, r0, r1, z0, z1, *, pockets=()) -> mg.Prim:
    """Axis-aligned box given by front-face coordinate ranges; ``pockets`` as ((x0,x1,r0,r1,z0,z1), ...)."""
    regions = [(P(a[0], a[2], a[4]), P(a[1], a[3], a[5])) for a in pockets]
    return mg.box(P(x0, r0, z0), P(x1, r1, z1), pockets=regions)


def uniform(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


# ----------------------------------------------------------------------------- specs
@dataclass
class JointSpec:
    type: str
    axis: np.ndarray | None = None
    """(3,) unit axis in the base frame (revolute: rotation axis; prismatic: direction)."""
    pivot: np.ndarray | None = None
    """(3,) a point on a rotation axis in the base frame, metres (the child's link origin)."""
    q1: float = 0.0
    """Second observed coordinate (rad or m); q0 = 0 is the closed state."""
    limited: bool = True
    kind: str = ""
    """What the joint does: "door", "drawer", "lid", "seat", "knob", "button", "lever", "pedal", "handle"..."""
    opens: bool = False
    """Whether q1 is an "open" state (doors, drawers, lids, seats, racks)."""
    effort: float | None = None
    velocity: float | None = None
    attributes: dict = field(default_factory=dict)


@dataclass
class PartSpec:
    noun: str
    prims: list
    """Primitives in the base frame at the closed state."""
    origin: np.ndarray
    """(3,) link origin in the base frame at the closed state, metres."""
    fine: str = ""
    raw: str = ""
    parent: "PartSpec | None" = None
    joint: JointSpec | None = None
    group: str | None = None
    """Siblings labelled together (same noun, spatial words relative to each other)."""
    row: int = 0
    n_rows: int = 1
    col: int = 0
    n_cols: int = 1
    v_word: str | None = None
    h_word: str | None = None
    label: str | None = None
    """Fixed label (skips spatial composition), e.g. "body", "dial"."""
    owner: "PartSpec | None" = None
    """Label is "<owner label> <noun>" (handles)."""
    attributes: dict = field(default_factory=dict)
    name: str = ""


class Assembly:
    """Collects part specs for one asset; ``generate`` turns them into an ArticulationGraph."""

    def __init__(self, category: str, rng: np.random.Generator):
        self.category = category
        self.rng = rng
        self.parts: list[PartSpec] = []

    def add(self, spec: PartSpec) -> PartSpec:
        self.parts.append(spec)
        return spec


# ----------------------------------------------------------------------------- labels
def _position_word(i: int, n: int, ends: tuple[str, str]):
    """A plain word ("top", "middle", "bottom"), an ordinal (ordinal, end), or None for a lone part."""
    if n <= 1:
        return None
    if i == 0:
        return ends[0]
    if i == n - 1:
        return ends[1]
    if n % 2 == 1 and i == n // 2:
        return "middle"
    return (ORDINALS[i], ends[0]) if i < n / 2 else (ORDINALS[n - 1 - i], ends[1])


def compose_label(noun: str, row: int, n_rows: int, col: int, n_cols: int, *, v_word=None, h_word=None) -> str:
    """Spatial name of a part among siblings: row 0 is the top, column 0 the viewer's leftmost.

    "top drawer", "left door", "top left drawer", "second drawer from the top",
    "second left drawer from the top".
    """
    v = v_word if v_word is not None else _position_word(row, n_rows, ("top", "bottom"))
    h = h_word if h_word is not None else _position_word(col, n_cols, ("left", "right"))
    if isinstance(v, tuple) and isinstance(h, tuple):
        return f"{noun} in the {v[0]} row from the {v[1]} and the {h[0]} column from the {h[1]}"
    if isinstance(v, tuple):
        return f"{v[0]} {h + ' ' if h else ''}{noun} from the {v[1]}"
    if isinstance(h, tuple):
        return f"{h[0]} {v + ' ' if v else ''}{noun} from the {h[1]}"
    words = [w for w in (v, h) if w]
    if words == ["middle", "middle"]:
        words = ["middle"]
    return " ".join(words + [noun])


def ordinal_names(noun: str, row: int, n_rows: int, col: int, n_cols: int, *, v_word=None, h_word=None,
                  vertical: bool = True) -> list[str]:
    """Every ordinal phrase that also names the part ("second drawer from the top", ...); ``vertical=False``
    leaves out the counts from the top and bottom."""
    out = []
    h = h_word if h_word is not None else _position_word(col, n_cols, ("left", "right"))
    v = v_word if v_word is not None else _position_word(row, n_rows, ("top", "bottom"))
    hw = h + " " if isinstance(h, str) else ""
    vw = v + " " if isinstance(v, str) else ""
    if vertical and n_rows >= 2:
        out += [f"{ORDINALS[row]} {hw}{noun} from the top", f"{ORDINALS[n_rows - 1 - row]} {hw}{noun} from the bottom"]
    if n_cols >= 2:
        out += [f"{ORDINALS[col]} {vw}{noun} from the left", f"{ORDINALS[n_cols - 1 - col]} {vw}{noun} from the right"]
    return out


def snake(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", text.lower()).strip("_") or "part"


# ----------------------------------------------------------------------------- hinges
def hinge_axis(free_dir: np.ndarray, toward: np.ndarray) -> np.ndarray:
    """Rotation axis that swings a panel's free edge (along ``free_dir`` from the hinge) toward ``toward``."""
    a = np.cross(free_dir, toward)
    return a / np.linalg.norm(a)


def row_hinges(n: int, rng, *, left_blocked: bool = False, right_blocked: bool = False) -> list[str]:
    """Hinge sides for a row of n side-hinged doors such that no open door sweeps another part.

    A door hinged on an interior edge sweeps the space in front of its hinge-side neighbour, so that
    neighbour must itself swing away (or nothing may be there).
    """
    if left_blocked and right_blocked:
        raise ValueError("a door row needs a free side")
    if left_blocked:
        return ["right"] * n
    if right_blocked:
        return ["left"] * n
    if n == 1:
        return [("left", "right")[int(rng.integers(2))]]
    half = n // 2
    out = ["left"] * half + ["right"] * half
    if n % 2:
        out.insert(half, ("left", "right")[int(rng.integers(2))])
    return out


def door_angle(rng, hinge_at_edge: bool, lo_deg: float = 90.0, hi_deg: float = 120.0) -> float:
    """Open angle (rad): a hinge on the body's side edge may pass 90°; an interior one stops at 90°."""
    if hinge_at_edge:
        return math.radians(uniform(rng, lo_deg, hi_deg))
    return math.radians(uniform(rng, min(lo_deg, 80.0), 90.0))


# ----------------------------------------------------------------------------- fronts
@dataclass
class Slot:
    """A rectangle of a front face (viewer-right r0..r1, height z0..z1, metres) and what fills it."""

    r0: float
    r1: float
    z0: float
    z1: float
    kind: str  # "door" | "drawer" | "panel"
    hinge: str | None = None
    row: int = 0
    n_rows: int = 1
    col: int = 0
    n_cols: int = 1
    cavity: int | None = None
    """Slots with the same cavity id share one pocket (a double door over one cupboard)."""
    group: str | None = None
    h_word: str | None = None
    fine: str | None = None
    """Fine-grained noun phrase override ("freezer door")."""


def _slot_layout(slot: "Slot", noun: str) -> dict:
    """The PartSpec fields a front part takes from its slot: sibling group and grid position."""
    return {"group": slot.group or noun, "row": slot.row, "n_rows": slot.n_rows, "col": slot.col,
            "n_cols": slot.n_cols, "h_word": slot.h_word}


def slot_pockets(slots: list[Slot], bounds, *, wall: float, divider: float) -> dict[int, tuple]:
    """Pocket rectangles (r0, r1, z0, z1) per slot index; inset by ``wall`` at the bounds, half a
    divider elsewhere. Slots of kind "panel" get none."""
    r_lo, r_hi, z_lo, z_hi = bounds
    groups: dict = {}
    for i, s in enumerate(slots):
        if s.kind == "panel":
            continue
        groups.setdefault(("c", s.cavity) if s.cavity is not None else ("s", i), []).append(i)
    out = {}
    for members in groups.values():
        r0 = min(slots[i].r0 for i in members)
        r1 = max(slots[i].r1 for i in members)
        z0 = min(slots[i].z0 for i in members)
        z1 = max(slots[i].z1 for i in members)

        def inset(v, bound, sign):
            return v + sign * (wall if abs(v - bound) < 1e-9 else divider / 2)

        rect = (inset(r0, r_lo, 1), inset(r1, r_hi, -1), inset(z0, z_lo, 1), inset(z1, z_hi, -1))
        for i in members:
            out[i] = rect
    return out


def handle_prims(x: float, r: float, z: float, *, vertical: bool, length: float, style: str, rng,
                 facing: str = "front") -> list:
    """A handle standing on a face at (x, r, z): a bar on two posts or a knob.

    ``facing="front"``: on a plane x = const facing +front (bar vertical or along r);
    ``facing="up"``: on a plane z = const facing up (bar along r).
    """
    if style == "knob":
        rad = uniform(rng, 0.012, 0.018)
        ln = uniform(rng, 0.02, 0.03)
        if facing == "up":
            return [mg.cylinder(P(x, r, z + ln / 2), (rad, rad, ln / 2), axis="z")]
        return [mg.cylinder(P(x + ln / 2, r, z), (ln / 2, rad, rad), axis="x")]
    post = uniform(rng, 0.010, 0.014)
    stand = uniform(rng, 0.022, 0.035)
    bar_t = uniform(rng, 0.008, 0.012)
    bar_w = uniform(rng, 0.012, 0.018)
    h = length / 2
    if facing == "up":
        posts = [(r - h + post, r - h + 2 * post), (r + h - 2 * post, r + h - post)]
        prims = [box_xrz(x - post / 2, x + post / 2, a, b, z, z + stand) for a, b in posts]
        prims.append(box_xrz(x - bar_w / 2, x + bar_w / 2, r - h, r + h, z + stand, z + stand + bar_t))
    elif vertical:
        posts = [(z - h + post, z - h + 2 * post), (z + h - 2 * post, z + h - post)]
        prims = [box_xrz(x, x + stand, r - post / 2, r + post / 2, a, b) for a, b in posts]
        prims.append(box_xrz(x + stand, x + stand + bar_t, r - bar_w / 2, r + bar_w / 2, z - h, z + h))
    else:
        posts = [(r - h + post, r - h + 2 * post), (r + h - 2 * post, r + h - post)]
        prims = [box_xrz(x, x + stand, a, b, z - post / 2, z + post / 2) for a, b in posts]
        prims.append(box_xrz(x + stand, x + stand + bar_t, r - h, r + h, z - bar_w / 2, z + bar_w / 2))
    return prims


def add_handle(asm: Assembly, owner: PartSpec, x, r, z, *, vertical, length, style, material: str,
               facing: str = "front") -> PartSpec:
    """A handle as a fixed child of ``owner``, its link origin at its foot on the owner's face."""
    kind = "knob-style" if style == "knob" else "bar"
    return asm.add(
        PartSpec(
            noun="handle",
            prims=handle_prims(x, r, z, vertical=vertical, length=length, style=style, rng=asm.rng, facing=facing),
            origin=P(x, r, z),
            fine=f"{material} {kind} handle",
            raw=f"{asm.category}_{owner.noun}_handle",
            parent=owner,
            joint=JointSpec("fixed", kind="handle"),
            owner=owner,
            attributes={"style": style},
        )
    )


def add_door(
    asm: Assembly,
    parent: PartSpec,
    slot: Slot,
    *,
    front_x: float,
    thickness: float,
    gap: float,
    angle: float,
    fine: str,
    raw: str,
    noun: str = "door",
    body_half_width: float | None = None,
) -> PartSpec:
    """A panel over ``slot`` a gap in front of the face x = front_x, hinged on ``slot.hinge``.

    Side hinges sit on the panel's back edge (the door swings clear of the body's side); a bottom
    hinge sits on the front-bottom edge (a drop-down door lies above the hinge line when open).
    """
    r0, r1, z0, z1 = slot.r0 + gap / 2, slot.r1 - gap / 2, slot.z0 + gap / 2, slot.z1 - gap / 2
    x0, x1 = front_x + gap, front_x + gap + thickness
    zc, rc = 0.5 * (z0 + z1), 0.5 * (r0 + r1)
    if slot.hinge == "left":
        pivot, free = P(x0, r0, zc), RIGHT
    elif slot.hinge == "right":
        pivot, free = P(x0, r1, zc), -RIGHT
    elif slot.hinge == "bottom":
        pivot, free = P(x1, rc, z0), UP
    else:
        raise ValueError(f"door hinge must be left, right or bottom, got {slot.hinge!r}")
    joint = JointSpec(
        "revolute",
        axis=hinge_axis(free, FRONT),
        pivot=pivot,
        q1=angle,
        kind="door",
        opens=True,
        effort=20.0,
        velocity=1.5,
        attributes={"hinge": slot.hinge},
    )
    return asm.add(
        PartSpec(
            noun=noun,
            prims=[box_xrz(x0, x1, r0, r1, z0, z1)],
            origin=pivot,
            fine=fine,
            raw=raw,
            parent=parent,
            joint=joint,
            **_slot_layout(slot, noun),
            attributes={"hinge": slot.hinge, "extent": (x1 - x0, r1 - r0, z1 - z0)},
        )
    )


def add_drawer(
    asm: Assembly,
    parent: PartSpec,
    slot: Slot,
    pocket: tuple,
    *,
    front_x: float,
    pocket_depth: float,
    thickness: float,
    gap: float,
    travel_frac: float,
    fine: str,
    raw: str,
    noun: str = "drawer",
    panel: bool = True,
    tray_height_frac: float | None = None,
) -> PartSpec:
    """A drawer: a front panel over ``slot`` plus an open tray inside the pocket, sliding along +front.

    ``panel=False`` gives a rack (a tray only, its front a little behind the face x = front_x).
    Travel is ``travel_frac`` × tray depth so the tray never leaves the pocket.
    """
    rng = asm.rng
    pr0, pr1, pz0, pz1 = pocket
    clear = 0.004
    tray_front = front_x + gap if panel else front_x - 0.01
    tray_back = front_x - pocket_depth + 0.01
    frac = tray_height_frac if tray_height_frac is not None else uniform(rng, 0.6, 0.9)
    tz0 = pz0 + clear
    tz1 = tz0 + frac * (pz1 - pz0 - 2 * clear)
    tr0, tr1 = pr0 + clear, pr1 - clear
    wall = min(0.012, 0.2 * (tr1 - tr0), 0.2 * (tz1 - tz0))
    tray = box_xrz(
        tray_back,
        tray_front,
        tr0,
        tr1,
        tz0,
        tz1,
        pockets=[(tray_back + wall, tray_front - wall, tr0 + wall, tr1 - wall, tz0 + wall, tz1)],
    )
    prims = [tray]
    r0, r1, z0, z1 = slot.r0 + gap / 2, slot.r1 - gap / 2, slot.z0 + gap / 2, slot.z1 - gap / 2
    if panel:
        prims.insert(0, box_xrz(front_x + gap, front_x + gap + thickness, r0, r1, z0, z1))
        origin = P(front_x + gap, 0.5 * (r0 + r1), 0.5 * (z0 + z1))
    else:
        origin = P(tray_front, 0.5 * (tr0 + tr1), tz0)
    travel = travel_frac * (tray_front - tray_back)
    joint = JointSpec(
        "prismatic", axis=FRONT.copy(), q1=travel, kind=noun, opens=True, effort=50.0, velocity=0.5
    )
    return asm.add(
        PartSpec(
            noun=noun,
            prims=prims,
            origin=origin,
            fine=fine,
            raw=raw,
            parent=parent,
            joint=joint,
            **_slot_layout(slot, noun),
            attributes={"extent": (thickness, r1 - r0, z1 - z0), "tray_depth": tray_front - tray_back},
        )
    )


def add_knob(
    asm: Assembly,
    parent: PartSpec,
    x: float,
    r: float,
    z: float,
    *,
    radius: float,
    length: float,
    angle: float,
    continuous: bool,
    fine: str,
    raw: str,
    noun: str = "knob",
    group: str | None = None,
    row: int = 0,
    n_rows: int = 1,
    col: int = 0,
    n_cols: int = 1,
    label: str | None = None,
) -> PartSpec:
    """A knob on the plane x facing +front: a cylinder with a pointer ridge, turning clockwise as the
    viewer sees it (axis −front) by ``angle`` rad between the observed states."""
    x0 = x + 0.0005
    pointer_w = 0.25 * radius
    prims = [
        mg.cylinder(P(x0 + length / 2, r, z), (length / 2, radius, radius), axis="x"),
        box_xrz(x0 + length, x0 + length + 0.004, r - pointer_w / 2, r + pointer_w / 2, z, z + 0.85 * radius),
    ]
    joint = JointSpec(
        "continuous" if continuous else "revolute",
        axis=-FRONT,
        pivot=P(x, r, z),
        q1=angle,
        limited=not continuous,
        kind=noun,
        effort=1.0,
        velocity=3.0,
    )
    return asm.add(
        PartSpec(
            noun=noun,
            prims=prims,
            origin=P(x, r, z),
            fine=fine,
            raw=raw,
            parent=parent,
            joint=joint,
            group=group or (None if label else noun),
            row=row,
            n_rows=n_rows,
            col=col,
            n_cols=n_cols,
            label=label,
        )
    )


def button_pocket(x: float, r: float, z: float, size: float) -> tuple:
    """The recess (x0,x1,r0,r1,z0,z1) a pressed button moves into."""
    m = size / 2 + 0.002
    return (x - 0.012, x, r - m, r + m, z - m, z + m)


def add_button(
    asm: Assembly,
    parent: PartSpec,
    x: float,
    r: float,
    z: float,
    *,
    size: float,
    fine: str,
    raw: str,
    group: str = "button",
    row: int = 0,
    n_rows: int = 1,
    col: int = 0,
    n_cols: int = 1,
    label: str | None = None,
) -> PartSpec:
    """A square push button in a ``button_pocket`` of the face x, pressed 3–5 mm along −front."""
    rng = asm.rng
    protrude = uniform(asm.rng, 0.006, 0.01)
    travel = uniform(rng, 0.003, 0.005)
    prims = [box_xrz(x - 0.004, x + protrude, r - size / 2, r + size / 2, z - size / 2, z + size / 2)]
    joint = JointSpec("prismatic", axis=-FRONT, q1=travel, kind="button", effort=5.0, velocity=0.1)
    return asm.add(
        PartSpec(
            noun="button",
            prims=prims,
            origin=P(x, r, z),
            fine=fine,
            raw=raw,
            parent=parent,
            joint=joint,
            group=None if label else group,
            row=row,
            n_rows=n_rows,
            col=col,
            n_cols=n_cols,
            label=label,
        )
    )


def add_lid(
    asm: Assembly,
    parent: PartSpec,
    prims: list,
    pivot: np.ndarray,
    *,
    angle: float,
    fine: str,
    raw: str,
    noun: str = "lid",
    label: str | None = None,
    kind: str = "lid",
) -> PartSpec:
    """A panel on top hinged along a back edge through ``pivot`` (parallel to the viewer's right),
    its front edge swinging upward by ``angle`` rad."""
    joint = JointSpec(
        "revolute",
        axis=hinge_axis(FRONT, UP),
        pivot=np.asarray(pivot, np.float64),
        q1=angle,
        kind=kind,
        opens=True,
        effort=10.0,
        velocity=1.5,
        attributes={"hinge": "back"},
    )
    return asm.add(
        PartSpec(
            noun=noun, prims=prims, origin=np.asarray(pivot, np.float64), fine=fine, raw=raw,
            parent=parent, joint=joint, label=label or noun,
        )
    )


def body_spec(asm: Assembly, prims: list, *, fine: str) -> PartSpec:
    return asm.add(
        PartSpec(noun="body", prims=prims, origin=np.zeros(3), fine=fine, raw=f"{asm.category}_body", label="body")
    )
