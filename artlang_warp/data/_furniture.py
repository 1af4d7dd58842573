"""Furniture generators: cabinet, dresser, wardrobe, nightstand, filing cabinet, desk."""

from __future__ import annotations

import math

import numpy as np

from . import meshgen as mg
from ._assembly import P, Assembly, JointSpec, PartSpec, Slot, box_xrz, body_spec, row_hinges, slot_pockets, uniform
from ._fronts import add_shelves, fill_slots, front_body, make_style, pocket_regions, split, top_slab

WOODS = ("oak", "walnut", "white", "birch", "grey painted", "black lacquered", "pine", "cherry", "beech")


def _choose(rng, options) -> str:
    return str(options[int(rng.integers(len(options)))])


def _count(rng, lo: int, hi: int, given: int | None, what: str, lo_ok: int, hi_ok: int) -> int:
    if given is not None:
        given = int(given)
        if not lo_ok <= given <= hi_ok:
            raise ValueError(f"{what} must be in [{lo_ok}, {hi_ok}], got {given}")
        return given
    hi = max(lo, hi)
    return int(rng.integers(lo, hi + 1))


def _door_row(r_lo, r_hi, z0, z1, n, hinges, *, row=0, n_rows=1, cavity=0, group="door", fine=None):
    return [
        Slot(a, b, z0, z1, "door", hinge=h, row=row, n_rows=n_rows, col=j, n_cols=n, cavity=cavity, group=group,
             fine=fine)
        for j, ((a, b), h) in enumerate(zip(split(r_lo, r_hi, [1.0] * n), hinges))
    ]


def _drawer_column(r0, r1, z_lo, z_hi, n, rng, *, graduated=True, col=0, n_cols=1, h_word=None, group="drawer"):
    """n drawers stacked top (row 0) to bottom; lower ones a little taller when graduated."""
    g = uniform(rng, 0.0, 0.2) if graduated else 0.0
    weights = [1.0 + g * k for k in range(n)]  # weights listed bottom-up: the bottom drawer is deepest
    spans = split(z_lo, z_hi, weights)[::-1]
    return [
        Slot(r0, r1, a, b, "drawer", row=k, n_rows=n, col=col, n_cols=n_cols, h_word=h_word, group=group)
        for k, (a, b) in enumerate(spans)
    ]


def _drawer_row(r_lo, r_hi, z0, z1, n, *, row=0, n_rows=1, group="drawer"):
    return [
        Slot(a, b, z0, z1, "drawer", row=row, n_rows=n_rows, col=j, n_cols=n, group=group)
        for j, (a, b) in enumerate(split(r_lo, r_hi, [1.0] * n))
    ]


def build_cabinet(asm: Assembly, *, variant: str | None = None, door_count: int | None = None,
                  drawer_count: int | None = None, handles: bool | None = None, shelves: bool | None = None):
    rng = asm.rng
    variants = ("doors", "drawers_over_doors", "drawers_beside_doors")
    if variant is None:
        # Only layouts that can hold the requested counts: 4 doors need the doors-only layout,
        # drawers rule it out, more than 3 drawers need the stack beside the doors.
        p = np.array([0.45, 0.3, 0.25])
        if door_count is not None:
            p *= [1.0, float(int(door_count) <= 3), float(int(door_count) <= 2)]
        if drawer_count is not None:
            p *= [0.0, float(int(drawer_count) <= 3), 1.0]
        if p.sum() == 0:
            raise ValueError(f"no cabinet layout has {door_count} doors and {drawer_count} drawers")
        variant = variants[int(rng.choice(3, p=p / p.sum()))]
    if variant not in variants:
        raise ValueError(f"cabinet variant must be one of {variants}, got {variant!r}")
    tall = variant == "doors" and rng.random() < 0.25
    n_doors_hint = None if door_count is None else int(door_count)
    beside = variant == "drawers_beside_doors"
    w_lo, w_hi = (0.7 if beside else 0.5), 1.2
    if n_doors_hint:
        # Doors 0.25–0.6 m wide; beside a drawer stack the doors get 55–70 % of the width.
        w_lo = max(w_lo, 0.25 * n_doors_hint / (0.55 if beside else 1.0))
        w_hi = max(w_lo + 0.02, min(w_hi, 0.6 * n_doors_hint / (0.7 if beside else 1.0)))
    W = uniform(rng, w_lo, w_hi)
    D = uniform(rng, 0.35, 0.6)
    H = uniform(rng, 1.2, 1.9) if tall else uniform(rng, 0.7, 0.95)
    plinth = uniform(rng, 0.05, 0.1) if rng.random() < 0.6 else 0.0
    style = make_style(asm, "cabinet", WOODS, handles=handles, door_t=(0.016, 0.022), drawer_t=(0.016, 0.022))
    slots: list[Slot] = []
    r_lo, r_hi = -W / 2, W / 2
    if variant == "doors":
        n = _count(rng, max(1, math.ceil(W / 0.6)), min(4, int(W / 0.22)), door_count, "door_count", 1, 4)
        if n == 4 and (tall or rng.random() < 0.5 or W < 0.88):
            zm = plinth + 0.5 * (H - plinth)
            slots += _door_row(r_lo, r_hi, zm, H, 2, ["left", "right"], row=0, n_rows=2, cavity=0)
            slots += _door_row(r_lo, r_hi, plinth, zm, 2, ["left", "right"], row=1, n_rows=2, cavity=1)
        else:
            slots += _door_row(r_lo, r_hi, plinth, H, n, row_hinges(n, rng))
    elif variant == "drawers_over_doors":
        strip = uniform(rng, 0.12, 0.2)
        m = _count(rng, 1, min(3, int(W / 0.25)), drawer_count, "drawer_count", 1, 3)
        n = _count(rng, max(1, math.ceil(W / 0.6)), min(3, int(W / 0.22)), door_count, "door_count", 1, 3)
        slots += _drawer_row(r_lo, r_hi, H - strip, H, m)
        slots += _door_row(r_lo, r_hi, plinth, H - strip, n, row_hinges(n, rng))
    else:
        ws = W * uniform(rng, 0.3, 0.45)
        k = _count(rng, 2, min(4, int((H - plinth) / 0.14)), drawer_count, "drawer_count", 1, 5)
        left = rng.random() < 0.5
        rest = W - ws
        n = _count(rng, 1, 1 if rest < 0.5 else 2, door_count, "door_count", 1, 2)
        if left:
            slots += _drawer_column(r_lo, r_lo + ws, plinth, H, k, rng)
            slots += _door_row(r_lo + ws, r_hi, plinth, H, n, row_hinges(n, rng, left_blocked=True))
        else:
            slots += _drawer_column(r_hi - ws, r_hi, plinth, H, k, rng)
            slots += _door_row(r_lo, r_hi - ws, plinth, H, n, row_hinges(n, rng, right_blocked=True))
    extra = []
    if rng.random() < 0.4:
        extra.append(top_slab(W, D, H, thickness=uniform(rng, 0.02, 0.035), overhang=uniform(rng, 0.01, 0.03)))
    wall = uniform(rng, 0.015, 0.02)
    body, pockets, fx, depth = front_body(
        asm, W=W, D=D, H=H, slots=slots, bounds=(r_lo, r_hi, plinth, H), wall=wall, divider=uniform(rng, 0.016, 0.02),
        back=uniform(rng, 0.015, 0.025), fine=f"{style.material} cabinet body", extra_prims=extra,
    )
    fill_slots(asm, body, slots, pockets, style, front_x=fx, depth=depth, body_half_width=W / 2)
    want = (rng.random() < 0.4) if shelves is None else bool(shelves)
    door_cavities = [i for i, s in enumerate(slots) if s.kind == "door"]
    if want and door_cavities and not (variant == "doors" and slots[0].n_rows == 2):
        pocket = pockets[door_cavities[0]]
        count = 1 + int((pocket[3] - pocket[2]) > 0.9)
        add_shelves(asm, body, pocket, front_x=fx, depth=depth, count=count, material=style.material)


def build_dresser(asm: Assembly, *, rows: int | None = None, columns: int | None = None, handles: bool | None = None):
    rng = asm.rng
    W = uniform(rng, 0.7, 1.6)
    D = uniform(rng, 0.4, 0.55)
    H = uniform(rng, 0.7, 1.3)
    plinth = uniform(rng, 0.04, 0.1)
    style = make_style(asm, "dresser", WOODS, handles=handles, door_t=(0.018, 0.022), drawer_t=(0.018, 0.024),
                       handle_p=0.85)
    if rows is None:
        n_rows = int(np.clip(round((H - plinth) / uniform(rng, 0.17, 0.27)), 2, 6))
    else:
        n_rows = _count(rng, 1, 1, rows, "rows", 1, 6)
    default_cols = 1 if W < 0.9 else (2 if (W >= 1.2 and rng.random() < 0.7) or rng.random() < 0.3 else 1)
    cols = _count(rng, default_cols, default_cols, columns, "columns", 1, 3)
    split_top = n_rows >= 3 and cols < 3 and W / (cols + 1) >= 0.25 and rng.random() < 0.4
    top_cols = cols + 1 if split_top else cols
    weights = [0.75 if (split_top and i == 0) else 1.0 + 0.05 * i for i in range(n_rows)]
    spans = split(plinth, H, weights[::-1])[::-1]
    slots = []
    for i, (z0, z1) in enumerate(spans):
        c = top_cols if i == 0 else cols
        for j, (a, b) in enumerate(split(-W / 2, W / 2, [1.0] * c)):
            slots.append(Slot(a, b, z0, z1, "drawer", row=i, n_rows=n_rows, col=j, n_cols=c, group="drawer"))
    extra = [top_slab(W, D, H, thickness=uniform(rng, 0.02, 0.035), overhang=uniform(rng, 0.01, 0.03))]
    body, pockets, fx, depth = front_body(
        asm, W=W, D=D, H=H, slots=slots, bounds=(-W / 2, W / 2, plinth, H), wall=uniform(rng, 0.015, 0.02),
        divider=uniform(rng, 0.016, 0.02), back=uniform(rng, 0.015, 0.025), fine=f"{style.material} dresser body",
        extra_prims=extra,
    )
    fill_slots(asm, body, slots, pockets, style, front_x=fx, depth=depth, body_half_width=W / 2)


def build_wardrobe(asm: Assembly, *, door_count: int | None = None, drawers: bool | None = None,
                   handles: bool | None = None):
    rng = asm.rng
    n_hint = None if door_count is None else int(door_count)
    if n_hint:
        W = uniform(rng, max(0.45, 0.36 * n_hint), max(0.5, min(1.6, 0.62 * n_hint)))
    else:
        W = uniform(rng, 0.8, 1.6)
    D = uniform(rng, 0.5, 0.62)
    H = uniform(rng, 1.8, 2.2)
    plinth = uniform(rng, 0.05, 0.1)
    style = make_style(asm, "wardrobe", WOODS, handles=handles, door_t=(0.018, 0.025), drawer_t=(0.018, 0.022),
                       handle_p=0.8, styles=("bar", "bar", "knob"))
    with_drawers = (rng.random() < 0.4) if drawers is None else bool(drawers)
    n = _count(rng, max(1, math.ceil(W / 0.6)), min(4, int(W / 0.35)), door_count, "door_count", 1, 4)
    slots = []
    z_doors = plinth
    if with_drawers:
        hd = uniform(rng, 0.18, 0.26)
        m = 1 if W < 1.0 else int(rng.integers(1, 3))
        slots += _drawer_row(-W / 2, W / 2, plinth, plinth + hd, m)
        z_doors = plinth + hd
    slots += _door_row(-W / 2, W / 2, z_doors, H, n, row_hinges(n, rng))
    body, pockets, fx, depth = front_body(
        asm, W=W, D=D, H=H, slots=slots, bounds=(-W / 2, W / 2, plinth, H), wall=uniform(rng, 0.016, 0.022),
        divider=uniform(rng, 0.016, 0.022), back=uniform(rng, 0.015, 0.025), fine=f"{style.material} wardrobe body",
    )
    fill_slots(asm, body, slots, pockets, style, front_x=fx, depth=depth, body_half_width=W / 2,
               handle_height=uniform(rng, 0.95, 1.15))
    door_index = next(i for i, s in enumerate(slots) if s.kind == "door")
    r0, r1, z0, z1 = pockets[door_index]
    shelf_z = z1 - uniform(rng, 0.3, 0.45)
    if rng.random() < 0.7:
        add_shelves(asm, body, pockets[door_index], front_x=fx, depth=depth, count=1, material=style.material,
                    heights=[shelf_z])
    if rng.random() < 0.6:
        zr, rad = shelf_z - 0.08, 0.012
        rail = mg.cylinder(P(fx - depth / 2, 0.5 * (r0 + r1), zr), (rad, (r1 - r0) / 2 - 0.002, rad), axis="y")
        asm.add(PartSpec(noun="rail", prims=[rail], origin=P(fx - depth / 2, 0.5 * (r0 + r1), zr),
                         fine="chrome clothes rail", raw="wardrobe_rail", parent=body,
                         joint=JointSpec("fixed", kind="rail"), label="rail"))


def build_nightstand(asm: Assembly, *, variant: str | None = None, drawer_count: int | None = None,
                     handles: bool | None = None):
    rng = asm.rng
    variants = ("drawers", "drawer_over_door")
    if variant is None:
        variant = variants[int(rng.random() < 0.4 and drawer_count in (None, 1))]
    if variant not in variants:
        raise ValueError(f"nightstand variant must be one of {variants}, got {variant!r}")
    W = uniform(rng, 0.4, 0.6)
    D = uniform(rng, 0.35, 0.45)
    H = uniform(rng, 0.5, 0.7)
    plinth = uniform(rng, 0.03, 0.1)
    style = make_style(asm, "nightstand", WOODS, handles=handles, door_t=(0.016, 0.02), drawer_t=(0.016, 0.02),
                       handle_p=0.8, styles=("knob", "bar", "mixed"))
    if variant == "drawers":
        k = _count(rng, 2, 3, drawer_count, "drawer_count", 1, 4)
        slots = _drawer_column(-W / 2, W / 2, plinth, H, k, rng)
    else:
        if drawer_count not in (None, 1):
            raise ValueError("a drawer_over_door nightstand has exactly one drawer")
        zd = H - uniform(rng, 0.12, 0.18)
        slots = [Slot(-W / 2, W / 2, zd, H, "drawer")]
        slots += _door_row(-W / 2, W / 2, plinth, zd, 1, row_hinges(1, rng))
    extra = []
    if rng.random() < 0.5:
        extra.append(top_slab(W, D, H, thickness=uniform(rng, 0.018, 0.03), overhang=uniform(rng, 0.005, 0.02)))
    body, pockets, fx, depth = front_body(
        asm, W=W, D=D, H=H, slots=slots, bounds=(-W / 2, W / 2, plinth, H), wall=uniform(rng, 0.014, 0.018),
        divider=uniform(rng, 0.016, 0.02), back=uniform(rng, 0.012, 0.02), fine=f"{style.material} nightstand body",
        extra_prims=extra,
    )
    fill_slots(asm, body, slots, pockets, style, front_x=fx, depth=depth, body_half_width=W / 2)


def build_filing_cabinet(asm: Assembly, *, drawer_count: int | None = None, handles: bool | None = None):
    rng = asm.rng
    n = _count(rng, 2, 4, drawer_count, "drawer_count", 1, 5)
    W = uniform(rng, 0.38, 0.48)
    D = uniform(rng, 0.5, 0.7)
    plinth = uniform(rng, 0.02, 0.05)
    H = plinth + n * uniform(rng, 0.26, 0.33)
    style = make_style(asm, "filing cabinet", ("grey steel", "white steel", "black steel", "beige metal"),
                       handles=handles, door_t=(0.015, 0.02), drawer_t=(0.015, 0.02), handle_p=0.95,
                       styles=("bar",), travel=(0.75, 0.9))
    slots = _drawer_column(-W / 2, W / 2, plinth, H, n, rng, graduated=False)
    body, pockets, fx, depth = front_body(
        asm, W=W, D=D, H=H, slots=slots, bounds=(-W / 2, W / 2, plinth, H), wall=uniform(rng, 0.012, 0.016),
        divider=uniform(rng, 0.014, 0.018), back=uniform(rng, 0.012, 0.018),
        fine=f"{style.material} filing cabinet body",
    )
    fill_slots(asm, body, slots, pockets, style, front_x=fx, depth=depth, body_half_width=W / 2)


def build_desk(asm: Assembly, *, pedestals: str | None = None, drawer_count: int | None = None,
               center_drawer: bool | None = None, handles: bool | None = None):
    """A desk top on one or two drawer pedestals (the other end on a panel leg), maybe a centre drawer."""
    rng = asm.rng
    layouts = ("left", "right", "both")
    if pedestals is None:
        pedestals = layouts[int(rng.choice(3, p=[0.35, 0.35, 0.3]))]
    if pedestals not in layouts:
        raise ValueError(f"desk pedestals must be one of {layouts}, got {pedestals!r}")
    W = uniform(rng, 1.0, 1.6)
    D = uniform(rng, 0.55, 0.75)
    tt = uniform(rng, 0.025, 0.04)
    top_z = uniform(rng, 0.72, 0.76)
    zb = top_z - tt
    wp = uniform(rng, 0.38, 0.45)
    ov = uniform(rng, 0.02, 0.04)
    fx = D / 2 - ov
    x_back = -D / 2 + 0.02
    plinth = uniform(rng, 0.0, 0.06)
    style = make_style(asm, "desk", WOODS, handles=handles, door_t=(0.016, 0.02), drawer_t=(0.016, 0.022),
                       handle_p=0.8)
    wall, divider, back = uniform(rng, 0.014, 0.018), uniform(rng, 0.016, 0.02), uniform(rng, 0.012, 0.02)
    depth = fx - x_back - back
    sides = ["left", "right"] if pedestals == "both" else [pedestals]
    with_center = (rng.random() < 0.45) if center_drawer is None else bool(center_drawer)
    named_sides = len(sides) == 2 or with_center
    prims, slot_sets = [box_xrz(-D / 2, D / 2, -W / 2, W / 2, zb, top_z)], []
    inner = {"left": -W / 2, "right": W / 2}
    for side in ("left", "right"):
        lo, hi = (-W / 2, -W / 2 + wp) if side == "left" else (W / 2 - wp, W / 2)
        if side in sides:
            k = _count(rng, 2, 4, drawer_count, "drawer_count", 1, 5)
            slots = _drawer_column(lo, hi, plinth, zb, k, rng, h_word=side if named_sides else None)
            slot_sets.append((slots, (lo, hi, plinth, zb), 0.0))
            inner[side] = hi if side == "left" else lo
        else:
            leg_t = uniform(rng, 0.03, 0.05)
            lo, hi = (-W / 2, -W / 2 + leg_t) if side == "left" else (W / 2 - leg_t, W / 2)
            prims.append(box_xrz(x_back, fx, lo, hi, 0.0, zb))
            inner[side] = hi if side == "left" else lo
    if with_center:
        hc = uniform(rng, 0.08, 0.11)
        lo, hi = inner["left"], inner["right"]
        slots = [Slot(lo, hi, zb - hc, zb, "drawer", h_word="center", group="drawer")]
        slot_sets.append((slots, (lo, hi, zb - hc, zb), zb - hc))
    body = body_spec(asm, prims, fine=f"{style.material} desk")
    for slots, bounds, z_foot in slot_sets:
        pk = slot_pockets(slots, bounds, wall=wall, divider=divider)
        prims.append(box_xrz(x_back, fx, bounds[0], bounds[1], z_foot, zb, pockets=pocket_regions(pk, fx, depth)))
        fill_slots(asm, body, slots, pk, style, front_x=fx, depth=depth, body_half_width=W / 2)
