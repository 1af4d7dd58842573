"""Appliance generators: fridge, microwave, oven, dishwasher, washing machine."""

from __future__ import annotations

import math

import numpy as np

from . import meshgen as mg
from ._assembly import (
    FRONT,
    RIGHT,
    P,
    Assembly,
    JointSpec,
    PartSpec,
    Slot,
    add_button,
    add_drawer,
    add_handle,
    add_knob,
    button_pocket,
    hinge_axis,
    uniform,
)
from ._fronts import fill_slots, front_body, make_style, split

FINISHES = ("stainless steel", "white", "black", "silver", "graphite", "cream")


def _pick(rng, options):
    return options[int(rng.integers(len(options)))]


def _knob_angle(rng) -> float:
    # Never a full turn: a knob at 2π looks exactly like one at 0 and could not be observed moving.
    return uniform(rng, 0.5 * math.pi, 1.5 * math.pi)


def build_fridge(asm: Assembly, *, variant: str | None = None, handles: bool | None = None):
    rng = asm.rng
    variants = ("top_freezer", "bottom_freezer", "side_by_side", "french_door")
    if variant is None:
        variant = variants[int(rng.choice(4, p=[0.35, 0.25, 0.2, 0.2]))]
    if variant not in variants:
        raise ValueError(f"fridge variant must be one of {variants}, got {variant!r}")
    wide = variant in ("side_by_side", "french_door")
    W = uniform(rng, 0.75, 0.92) if wide else uniform(rng, 0.55, 0.75)
    D = uniform(rng, 0.6, 0.75)
    H = uniform(rng, 1.7, 1.9)
    plinth = uniform(rng, 0.04, 0.09)
    style = make_style(asm, "fridge", FINISHES, handles=handles, door_t=(0.05, 0.07), drawer_t=(0.05, 0.07),
                       gap=(0.003, 0.005), handle_p=0.85, styles=("bar",), door_deg=(95.0, 120.0), travel=(0.6, 0.8))
    side = _pick(rng, ("left", "right"))
    L, R = -W / 2, W / 2
    if variant == "top_freezer":
        zf = plinth + (H - plinth) * (1.0 - uniform(rng, 0.25, 0.32))
        slots = [
            Slot(L, R, zf, H, "door", hinge=side, row=0, n_rows=2, fine="freezer door"),
            Slot(L, R, plinth, zf, "door", hinge=side, row=1, n_rows=2, fine="refrigerator door"),
        ]
    elif variant == "bottom_freezer":
        zf = plinth + (H - plinth) * uniform(rng, 0.28, 0.36)
        if rng.random() < 0.6:
            slots = [Slot(L, R, zf, H, "door", hinge=side, fine="refrigerator door"),
                     Slot(L, R, plinth, zf, "drawer", fine="freezer drawer")]
        else:
            slots = [Slot(L, R, zf, H, "door", hinge=side, row=0, n_rows=2, fine="refrigerator door"),
                     Slot(L, R, plinth, zf, "door", hinge=side, row=1, n_rows=2, fine="freezer door")]
    elif variant == "side_by_side":
        rm = L + W * uniform(rng, 0.4, 0.48)
        slots = [Slot(L, rm, plinth, H, "door", hinge="left", col=0, n_cols=2, fine="freezer door"),
                 Slot(rm, R, plinth, H, "door", hinge="right", col=1, n_cols=2, fine="refrigerator door")]
    else:
        zf = plinth + (H - plinth) * uniform(rng, 0.3, 0.38)
        slots = [Slot(L, 0.0, zf, H, "door", hinge="left", col=0, n_cols=2, cavity=0, fine="refrigerator door"),
                 Slot(0.0, R, zf, H, "door", hinge="right", col=1, n_cols=2, cavity=0, fine="refrigerator door")]
        k = int(rng.integers(1, 3))
        for i, (a, b) in enumerate(split(plinth, zf, [1.0] * k)[::-1]):
            slots.append(Slot(L, R, a, b, "drawer", row=i, n_rows=k, fine="freezer drawer"))
    body, pockets, fx, depth = front_body(
        asm, W=W, D=D, H=H, slots=slots, bounds=(L, R, plinth, H), wall=uniform(rng, 0.04, 0.05),
        divider=uniform(rng, 0.05, 0.07), back=uniform(rng, 0.05, 0.07), fine=f"{style.material} fridge body",
    )
    fill_slots(asm, body, slots, pockets, style, front_x=fx, depth=depth, body_half_width=W / 2)


def _button_grid(r0, r1, z_top, rows, cols, size, pitch):
    """Centres (r, z, row, col) of a rows × cols button grid hanging from z_top, centred in [r0, r1]."""
    rc = 0.5 * (r0 + r1)
    out = []
    for i in range(rows):
        for j in range(cols):
            out.append((rc + (j - (cols - 1) / 2) * pitch, z_top - size / 2 - i * pitch, i, j))
    return out


def build_microwave(asm: Assembly, *, controls: str | None = None, handles: bool | None = None):
    rng = asm.rng
    W = uniform(rng, 0.45, 0.6)
    D = uniform(rng, 0.33, 0.42)
    H = uniform(rng, 0.26, 0.34)
    style = make_style(asm, "microwave", FINISHES, handles=handles, door_t=(0.03, 0.045), drawer_t=(0.02, 0.03),
                       gap=(0.002, 0.003), handle_p=0.5, styles=("bar",), door_deg=(90.0, 110.0))
    door_w = W * uniform(rng, 0.68, 0.78)
    # The door hinges on the body's outer edge, away from the control panel, so it never sweeps the knobs.
    if rng.random() < 0.85:
        door = Slot(-W / 2, -W / 2 + door_w, 0.0, H, "door", hinge="left")
        panel = Slot(-W / 2 + door_w, W / 2, 0.0, H, "panel")
    else:
        door = Slot(W / 2 - door_w, W / 2, 0.0, H, "door", hinge="right")
        panel = Slot(-W / 2, W / 2 - door_w, 0.0, H, "panel")
    kind = controls or ("knobs" if rng.random() < 0.4 else "buttons")
    if kind not in ("knobs", "buttons"):
        raise ValueError(f"microwave controls must be 'knobs' or 'buttons', got {kind!r}")
    fx = D / 2
    pr0, pr1 = panel.r0 + 0.015, panel.r1 - 0.015
    buttons, extra = [], []
    if kind == "buttons":
        size = uniform(rng, 0.014, 0.02)
        pitch = size + uniform(rng, 0.01, 0.016)
        cols = 2 if pr1 - pr0 > 2 * pitch + 0.01 and rng.random() < 0.6 else 1
        rows = int(rng.integers(2, 1 + max(2, min(4, int((H - 0.06) / pitch)))))
        buttons = _button_grid(pr0, pr1, H - 0.03, rows, cols, size, pitch)
        extra = [button_pocket(fx, r, z, size) for r, z, _, _ in buttons]
    body, pockets, fx, depth = front_body(
        asm, W=W, D=D, H=H, slots=[door, panel], bounds=(-W / 2, W / 2, 0.0, H), wall=uniform(rng, 0.02, 0.03),
        divider=0.02, back=uniform(rng, 0.03, 0.05), fine=f"{style.material} microwave body", extra_pockets=extra,
    )
    fill_slots(asm, body, [door], {0: pockets.get(0)}, style, front_x=fx, depth=depth, body_half_width=W / 2)
    if kind == "buttons":
        for r, z, i, j in buttons:
            add_button(asm, body, fx, r, z, size=size, fine=f"{style.material} microwave button",
                       raw="microwave_button", row=i, n_rows=rows, col=j, n_cols=cols)
    else:
        n = int(rng.integers(1, 3))
        rad = min(uniform(rng, 0.016, 0.022), 0.35 * (pr1 - pr0))
        ln = uniform(rng, 0.018, 0.025)
        cont = rng.random() < 0.5
        for i, (a, b) in enumerate(split(0.03, H - 0.03, [1.0] * n)[::-1]):
            add_knob(asm, body, fx, 0.5 * (pr0 + pr1), 0.5 * (a + b), radius=rad, length=ln, angle=_knob_angle(rng),
                     continuous=cont, fine="black microwave timer knob", raw="microwave_knob", row=i, n_rows=n)


def build_oven(asm: Assembly, *, knob_count: int | None = None, drawer: bool | None = None,
               handles: bool | None = None):
    rng = asm.rng
    W = uniform(rng, 0.6, 0.76)
    D = uniform(rng, 0.55, 0.65)
    H = uniform(rng, 0.85, 0.92)
    plinth = uniform(rng, 0.02, 0.06)
    strip = uniform(rng, 0.08, 0.12)
    style = make_style(asm, "oven", FINISHES, handles=handles, door_t=(0.035, 0.05), drawer_t=(0.02, 0.03),
                       handle_p=0.9, styles=("bar",))
    with_drawer = (rng.random() < 0.5) if drawer is None else bool(drawer)
    L, R = -W / 2, W / 2
    slots = [Slot(L, R, H - strip, H, "panel")]
    z_door = plinth
    if with_drawer:
        hd = uniform(rng, 0.1, 0.15)
        # A strip between door and drawer keeps the open door's hanging handle clear of the open drawer.
        sep = uniform(rng, 0.05, 0.06)
        slots.append(Slot(L, R, plinth + hd, plinth + hd + sep, "panel"))
        slots.append(Slot(L, R, plinth, plinth + hd, "drawer", fine="oven storage drawer"))
        z_door = plinth + hd + sep
    slots.insert(1, Slot(L, R, z_door, H - strip, "door", hinge="bottom"))
    body, pockets, fx, depth = front_body(
        asm, W=W, D=D, H=H, slots=slots, bounds=(L, R, plinth, H), wall=uniform(rng, 0.03, 0.04),
        divider=uniform(rng, 0.03, 0.04), back=uniform(rng, 0.04, 0.06), fine=f"{style.material} oven body",
    )
    fill_slots(asm, body, slots, pockets, style, front_x=fx, depth=depth, body_half_width=W / 2)
    if knob_count is not None and not 1 <= int(knob_count) <= 8:
        raise ValueError(f"knob_count must be in [1, 8], got {knob_count}")
    n = int(knob_count) if knob_count is not None else int(rng.integers(2, 7))
    rs = np.linspace(L + 0.07, R - 0.07, n) if n > 1 else np.array([0.0])
    pitch = (rs[1] - rs[0]) if n > 1 else W
    rad = min(uniform(rng, 0.018, 0.025), 0.4 * pitch, 0.35 * strip)
    ln = uniform(rng, 0.02, 0.03)
    cont = rng.random() < 0.3
    finish = _pick(rng, ("black", "chrome", "silver", "white"))
    for j, r in enumerate(rs):
        add_knob(asm, body, fx, float(r), H - strip / 2, radius=rad, length=ln, angle=_knob_angle(rng),
                 continuous=cont, fine=f"{finish} oven knob", raw="oven_knob", col=j, n_cols=n)


def build_dishwasher(asm: Assembly, *, rack_count: int | None = None, handles: bool | None = None):
    rng = asm.rng
    W = uniform(rng, 0.44, 0.46) if rng.random() < 0.3 else uniform(rng, 0.59, 0.61)
    D = uniform(rng, 0.55, 0.62)
    H = uniform(rng, 0.82, 0.87)
    kick = uniform(rng, 0.08, 0.12)
    strip = uniform(rng, 0.06, 0.08) if rng.random() < 0.5 else 0.0
    style = make_style(asm, "dishwasher", FINISHES, handles=handles, door_t=(0.04, 0.055), drawer_t=(0.02, 0.03),
                       handle_p=0.8, styles=("bar",))
    L, R = -W / 2, W / 2
    slots = [Slot(L, R, kick, H - strip, "door", hinge="bottom")]
    if strip:
        slots.append(Slot(L, R, H - strip, H, "panel"))
    fx = D / 2
    buttons, extra = [], []
    if strip:
        nb = int(rng.integers(2, 6))
        size = uniform(rng, 0.012, 0.018)
        pitch = size + uniform(rng, 0.012, 0.02)
        r_mid = R - 0.05 - (nb - 1) * pitch / 2 - size
        buttons = [(r_mid + (j - (nb - 1) / 2) * pitch, H - strip / 2, 0, j) for j in range(nb)]
        extra = [button_pocket(fx, r, z, size) for r, z, _, _ in buttons]
    body, pockets, fx, depth = front_body(
        asm, W=W, D=D, H=H, slots=slots, bounds=(L, R, kick, H), wall=uniform(rng, 0.02, 0.03),
        divider=0.03, back=uniform(rng, 0.03, 0.05), fine=f"{style.material} dishwasher body", extra_pockets=extra,
    )
    # The door opens to horizontal or a little past it, so it never tilts up into a sliding rack.
    fill_slots(asm, body, slots, pockets, style, front_x=fx, depth=depth, body_half_width=W / 2, drop_deg=(90.0, 95.0))
    for r, z, i, j in buttons:
        add_button(asm, body, fx, r, z, size=size, fine="dishwasher program button", raw="dishwasher_button",
                   col=j, n_cols=len(buttons))
    if rack_count is not None and int(rack_count) not in (1, 2):
        raise ValueError(f"rack_count must be 1 or 2, got {rack_count}")
    k = int(rack_count) if rack_count is not None else (2 if rng.random() < 0.7 else 1)
    pr0, pr1, pz0, pz1 = pockets[0]
    # Racks ride above the open door, which lies flat just above its bottom edge.
    z_min = max(pz0 + 0.004, kick + style.gap / 2 + style.door_t + 0.01)
    spans = [(z_min, z_min + uniform(rng, 0.15, 0.2))]
    if k == 2:
        z_up = max(0.5 * (pz0 + pz1) + 0.02, spans[0][1] + 0.03)
        spans.append((z_up, min(z_up + uniform(rng, 0.1, 0.15), pz1 - 0.01)))
    for i, (a, b) in enumerate(spans[::-1]):
        slot = Slot(pr0, pr1, a, b, "drawer", row=i, n_rows=k, group="rack")
        add_drawer(asm, body, slot, (pr0 + 0.004, pr1 - 0.004, a - 0.004, b + 0.004), front_x=fx, pocket_depth=depth,
                   thickness=0.0, gap=0.0, travel_frac=uniform(rng, 0.6, 0.8), fine="wire dish rack",
                   raw="dishwasher_rack", noun="rack", panel=False, tray_height_frac=1.0)


def build_washing_machine(asm: Assembly, *, handles: bool | None = None, hinge: str | None = None):
    rng = asm.rng
    W = uniform(rng, 0.58, 0.62)
    D = uniform(rng, 0.5, 0.62)
    H = uniform(rng, 0.82, 0.87)
    strip = uniform(rng, 0.1, 0.14)
    finish = _pick(rng, ("white", "white", "silver", "graphite"))
    gap = uniform(rng, 0.002, 0.004)
    L, R = -W / 2, W / 2
    wd = uniform(rng, 0.2, 0.3)
    zs = H - strip
    slots = [Slot(L, L + wd, zs, H, "drawer", fine="detergent drawer"), Slot(L + wd, R, zs, H, "panel"),
             Slot(L, R, 0.0, zs, "panel")]
    fx = D / 2
    rad_k = uniform(rng, 0.025, 0.035)
    r_knob = R - uniform(rng, 0.06, 0.09)
    nb = int(rng.integers(0, 4))
    size = uniform(rng, 0.012, 0.018)
    pitch = size + uniform(rng, 0.015, 0.025)
    r_b0 = r_knob - rad_k - 0.03 - (nb - 1) * pitch
    buttons = [(r_b0 + j * pitch, zs + strip / 2) for j in range(nb)]
    R_door = min(uniform(rng, 0.15, 0.2), (zs - 0.08) / 2, W / 2 - 0.06)
    rc = uniform(rng, -0.02, 0.02)
    zc = min(max(zs / 2 + uniform(rng, 0.0, 0.03), R_door + 0.04), zs - R_door - 0.03)
    side = hinge or ("left" if rng.random() < 0.8 else "right")
    if side not in ("left", "right"):
        raise ValueError(f"washing machine hinge must be 'left' or 'right', got {side!r}")
    s = 0.6 * R_door
    drum = (fx - uniform(rng, 0.3, D - 0.1), fx, rc - s, rc + s, zc - s, zc + s)
    extra = [button_pocket(fx, r, z, size) for r, z in buttons] + [drum]
    body, pockets, fx, depth = front_body(
        asm, W=W, D=D, H=H, slots=slots, bounds=(L, R, 0.0, H), wall=0.02, divider=0.02,
        back=uniform(rng, 0.03, 0.05), fine=f"{finish} washing machine body", extra_pockets=extra,
    )
    style = make_style(asm, "washing machine", (finish,), handles=False, door_t=(0.02, 0.025), drawer_t=(0.02, 0.025))
    fill_slots(asm, body, slots, pockets, style, front_x=fx, depth=depth, body_half_width=W / 2,
               drawer_tray_frac=0.8)
    t = uniform(rng, 0.04, 0.07)
    x0 = fx + gap
    inner = 0.7 * R_door
    door_prims = [
        mg.ring(P(x0 + t / 2, rc, zc), (t / 2, R_door, R_door), (inner, inner), axis="x"),
        mg.cylinder(P(x0 + t / 2, rc, zc), (0.3 * t, inner - 0.001, inner - 0.001), axis="x"),
    ]
    sign = 1.0 if side == "left" else -1.0
    pivot = P(x0, rc - sign * (R_door + 0.012), zc)
    free = sign * RIGHT
    joint = JointSpec("revolute", axis=hinge_axis(free, FRONT), pivot=pivot, q1=math.radians(uniform(rng, 80.0, 90.0)),
                      kind="door", opens=True, effort=20.0, velocity=1.5, attributes={"hinge": side})
    door = asm.add(PartSpec(noun="door", prims=door_prims, origin=pivot,
                            fine="round washing machine door with a glass window", raw="washing_machine_door",
                            parent=body, joint=joint, label="door", attributes={"hinge": side, "radius": R_door}))
    want = (rng.random() < 0.5) if handles is None else bool(handles)
    if want:
        add_handle(asm, door, x0 + t, rc + sign * 0.85 * R_door, zc, vertical=True, length=0.08, style="bar",
                   material="chrome")
    add_knob(asm, body, fx, r_knob, zs + strip / 2, radius=rad_k, length=uniform(rng, 0.02, 0.03),
             angle=_knob_angle(rng), continuous=rng.random() < 0.6, fine="program selector knob",
             raw="washing_machine_knob", label="knob")
    for j, (r, z) in enumerate(buttons):
        add_button(asm, body, fx, r, z, size=size, fine="washing machine button", raw="washing_machine_button",
                   col=j, n_cols=nb)
