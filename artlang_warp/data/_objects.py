"""Generators of smaller objects: laptop, box, toilet, trash can, safe."""

from __future__ import annotations

import math

from . import meshgen as mg
from ._assembly import (
    FRONT,
    RIGHT,
    UP,
    P,
    Assembly,
    JointSpec,
    PartSpec,
    Slot,
    add_handle,
    add_knob,
    add_lid,
    body_spec,
    box_xrz,
    hinge_axis,
    uniform,
)
from ._fronts import fill_slots, front_body, make_style


def _pick(rng, options):
    return options[int(rng.integers(len(options)))]


def build_laptop(asm: Assembly):
    rng = asm.rng
    W = uniform(rng, 0.3, 0.36)
    D = uniform(rng, 0.21, 0.25)
    h = uniform(rng, 0.012, 0.02)
    finish = _pick(rng, ("silver", "space grey", "black", "white"))
    kb = (-D / 2 + 0.015, -D / 2 + 0.015 + D * uniform(rng, 0.4, 0.5), -W / 2 + 0.02, W / 2 - 0.02, h - 0.0015, h)
    tp_w, tp_d = uniform(rng, 0.08, 0.12), uniform(rng, 0.05, 0.07)
    tp = (D / 2 - 0.012 - tp_d, D / 2 - 0.012, -tp_w / 2, tp_w / 2, h - 0.001, h)
    body = body_spec(asm, [box_xrz(-D / 2, D / 2, -W / 2, W / 2, 0.0, h, pockets=[kb, tp])],
                     fine=f"{finish} laptop base with a keyboard")
    tl = uniform(rng, 0.005, 0.009)
    z0 = h + 0.001
    screen = (-D / 2 + 0.01, D / 2 - 0.01, -W / 2 + 0.01, W / 2 - 0.01, z0, z0 + 0.001)
    lid = box_xrz(-D / 2, D / 2, -W / 2, W / 2, z0, z0 + tl, pockets=[screen])
    add_lid(asm, body, [lid], P(-D / 2, 0.0, z0), angle=math.radians(uniform(rng, 100.0, 135.0)),
            fine=f"{finish} laptop lid with a screen", raw="laptop_screen_lid")


def build_box(asm: Assembly, *, handles: bool | None = None):
    rng = asm.rng
    W = uniform(rng, 0.25, 0.8)
    D = uniform(rng, 0.2, min(0.5, W))
    H = uniform(rng, 0.15, 0.5)
    wall = uniform(rng, 0.008, 0.02)
    floor = uniform(rng, 0.01, 0.02)
    material = _pick(rng, ("wooden", "cardboard", "plastic", "metal", "woven"))
    inside = (-D / 2 + wall, D / 2 - wall, -W / 2 + wall, W / 2 - wall, floor, H)
    body = body_spec(asm, [box_xrz(-D / 2, D / 2, -W / 2, W / 2, 0.0, H, pockets=[inside])],
                     fine=f"{material} storage box")
    tl = uniform(rng, 0.01, 0.03)
    z0 = H + 0.001
    lid = add_lid(asm, body, [box_xrz(-D / 2, D / 2, -W / 2, W / 2, z0, z0 + tl)], P(-D / 2, 0.0, z0),
                  angle=math.radians(uniform(rng, 95.0, 120.0)), fine=f"{material} box lid", raw="box_lid")
    want = (rng.random() < 0.5) if handles is None else bool(handles)
    if want:
        ln = min(uniform(rng, 0.08, 0.16), 0.5 * W)
        add_handle(asm, lid, D / 2 - uniform(rng, 0.03, 0.05), 0.0, z0 + tl, vertical=False, length=ln,
                   style=_pick(rng, ("bar", "knob")), material="metal", facing="up")
        lid.fine += " with a handle"


def _lid_tilt(s_max: float, h_max: float, clearance: float) -> float:
    """Largest tilt δ (rad) past vertical for which a lid of length s_max and thickness h_max, hinged at
    its bottom back edge, stays ``clearance`` in front of a wall behind the hinge."""
    rho = math.hypot(s_max, h_max)
    return max(0.0, math.asin(min(1.0, clearance / rho)) - math.atan2(h_max, s_max))


def build_toilet(asm: Assembly, *, lever: bool | None = None):
    rng = asm.rng
    Wb = uniform(rng, 0.35, 0.4)
    D = uniform(rng, 0.6, 0.7)
    Hb = uniform(rng, 0.38, 0.42)
    Td, Tw, Th = uniform(rng, 0.15, 0.2), uniform(rng, 0.38, 0.48), uniform(rng, 0.3, 0.4)
    ts, tl = uniform(rng, 0.015, 0.025), uniform(rng, 0.012, 0.02)
    finish = _pick(rng, ("white", "white", "ivory", "black"))
    with_lever = (rng.random() < 0.6) if lever is None else bool(lever)
    lever_room = 0.016 if with_lever else 0.0
    x_tank = -D / 2 + Td
    g = tl + uniform(rng, 0.03, 0.045) + lever_room
    x_h = x_tank + g
    a_x = (D / 2 - 0.005 - (x_h + 0.005)) / 2
    a_y = Wb / 2 - 0.005
    x_c = x_h + 0.005 + a_x
    band = uniform(rng, 0.05, 0.07)
    pw, pd = 0.7 * (a_y - band), 0.7 * (a_x - band)
    bowl = (x_c - pd, x_c + pd, -pw, pw, Hb - uniform(rng, 0.15, 0.25), Hb)
    body = body_spec(asm, [
        box_xrz(-D / 2, D / 2, -Wb / 2, Wb / 2, 0.0, Hb, pockets=[bowl]),
        box_xrz(-D / 2, x_tank, -Tw / 2, Tw / 2, Hb, Hb + Th),
    ], fine=f"{finish} ceramic toilet")
    zs0 = Hb + 0.001
    z_axis = zs0 + ts + 0.0005
    pivot = P(x_h, 0.0, z_axis)
    s_max, h_max = 2 * a_x + 0.005, tl + 0.0005
    tilt = min(math.radians(uniform(rng, 0.0, 8.0)), _lid_tilt(s_max, h_max, g - 0.006 - lever_room))
    lid_angle = math.pi / 2 + tilt
    seat = mg.ring(P(x_c, 0.0, zs0 + ts / 2), (a_x, a_y, ts / 2), (a_x - band, a_y - band))
    add_lid(asm, body, [seat], pivot, angle=lid_angle - uniform(rng, 0.0, 0.05), fine=f"{finish} toilet seat",
            raw="toilet_seat", noun="seat", kind="seat")
    lid = mg.cylinder(P(x_c, 0.0, z_axis + 0.0005 + tl / 2), (a_x, a_y, tl / 2))
    add_lid(asm, body, [lid], pivot, angle=lid_angle, fine=f"{finish} toilet lid", raw="toilet_lid")
    if with_lever:
        z = Hb + Th - uniform(rng, 0.04, 0.07)
        rp = -Tw / 2 + 0.04
        ln = uniform(rng, 0.05, 0.08)
        arm = box_xrz(x_tank + 0.004, x_tank + 0.014, rp - 0.008, rp + ln, z - 0.006, z + 0.006)
        joint = JointSpec("revolute", axis=hinge_axis(RIGHT, -UP), pivot=P(x_tank + 0.004, rp, z),
                          q1=math.radians(uniform(rng, 25.0, 40.0)), kind="lever", effort=2.0, velocity=2.0)
        asm.add(PartSpec(noun="lever", prims=[arm], origin=P(x_tank + 0.004, rp, z), fine="chrome flush lever",
                         raw="toilet_flush_lever", parent=body, joint=joint, label="flush lever"))


def build_trash_can(asm: Assembly, *, shape: str | None = None, pedal: bool | None = None):
    rng = asm.rng
    shape = shape or _pick(rng, ("round", "square"))
    if shape not in ("round", "square"):
        raise ValueError(f"trash can shape must be 'round' or 'square', got {shape!r}")
    material = _pick(rng, ("stainless steel", "white plastic", "black plastic", "grey plastic"))
    wall, floor = uniform(rng, 0.005, 0.01), uniform(rng, 0.01, 0.02)
    tl = uniform(rng, 0.01, 0.02)
    if shape == "round":
        R = uniform(rng, 0.12, 0.2)
        H = uniform(rng, 0.3, 0.7)
        body = body_spec(asm, [mg.cup(P(0.0, 0.0, H / 2), (R, R, H / 2), wall=wall, floor=floor)],
                         fine=f"round {material} trash can")
        lid_prim = mg.cylinder(P(0.0, 0.0, H + 0.001 + tl / 2), (R + 0.005, R + 0.005, tl / 2))
        back, xf = -(R + 0.005), R
    else:
        W, D = uniform(rng, 0.25, 0.4), uniform(rng, 0.2, 0.35)
        H = uniform(rng, 0.35, 0.7)
        inside = (-D / 2 + wall, D / 2 - wall, -W / 2 + wall, W / 2 - wall, floor, H)
        body = body_spec(asm, [box_xrz(-D / 2, D / 2, -W / 2, W / 2, 0.0, H, pockets=[inside])],
                         fine=f"square {material} trash can")
        lid_prim = box_xrz(-D / 2 - 0.005, D / 2 + 0.005, -W / 2 - 0.005, W / 2 + 0.005, H + 0.001, H + 0.001 + tl)
        back, xf = -D / 2 - 0.005, D / 2
    add_lid(asm, body, [lid_prim], P(back, 0.0, H + 0.001), angle=math.radians(uniform(rng, 80.0, 110.0)),
            fine=f"{material} trash can lid", raw="trash_can_lid")
    want = (rng.random() < 0.5) if pedal is None else bool(pedal)
    if want:
        lp, wp, zp = uniform(rng, 0.05, 0.09), uniform(rng, 0.04, 0.06), uniform(rng, 0.03, 0.05)
        x0 = xf + 0.004
        plate = box_xrz(x0, x0 + lp, -wp, wp, zp, zp + 0.01)
        pivot = P(x0, 0.0, zp + 0.005)
        top = min(math.radians(uniform(rng, 10.0, 18.0)), math.asin(min(1.0, (zp - 0.005) / lp)))
        joint = JointSpec("revolute", axis=hinge_axis(FRONT, -UP), pivot=pivot, q1=top, kind="pedal",
                          effort=10.0, velocity=2.0)
        asm.add(PartSpec(noun="pedal", prims=[plate], origin=pivot, fine="foot pedal", raw="trash_can_pedal",
                         parent=body, joint=joint, label="pedal"))


def build_safe(asm: Assembly, *, hinge: str | None = None):
    rng = asm.rng
    W = uniform(rng, 0.35, 0.6)
    H = uniform(rng, 0.3, 0.7)
    D = uniform(rng, 0.3, 0.5)
    side = hinge or _pick(rng, ("left", "right"))
    if side not in ("left", "right"):
        raise ValueError(f"safe hinge must be 'left' or 'right', got {side!r}")
    style = make_style(asm, "safe", ("black steel", "grey steel", "dark green steel", "beige steel"), handles=False,
                       door_t=(0.04, 0.07), drawer_t=(0.04, 0.07), gap=(0.002, 0.003), door_deg=(90.0, 110.0))
    slots = [Slot(-W / 2, W / 2, 0.0, H, "door", hinge=side)]
    wall = uniform(rng, 0.03, 0.06)
    body, pockets, fx, depth = front_body(asm, W=W, D=D, H=H, slots=slots, bounds=(-W / 2, W / 2, 0.0, H), wall=wall,
                                          divider=wall, back=wall, fine=f"{style.material} safe body")
    (door,) = fill_slots(asm, body, slots, pockets, style, front_x=fx, depth=depth, body_half_width=W / 2)
    door.fine = f"{style.material} safe door with a dial and a handle"
    x = fx + style.gap + style.door_t
    sign = 1.0 if side == "left" else -1.0  # +1: the free edge is on the viewer's right
    rad = min(uniform(rng, 0.03, 0.045), 0.12 * W)
    r_dial = -sign * 0.1 * W
    z_dial = H / 2 + uniform(rng, 0.0, 0.15) * H
    add_knob(asm, door, x, r_dial, z_dial, radius=rad, length=uniform(rng, 0.02, 0.03),
             angle=uniform(rng, 0.5 * math.pi, 1.5 * math.pi), continuous=True, fine="combination dial",
             raw="safe_dial", noun="dial", label="dial")
    ln = min(uniform(rng, 0.08, 0.14), 0.3 * W)
    add_handle(asm, door, x, sign * 0.25 * W, H / 2 - 0.1 * H, vertical=False, length=ln, style="bar",
               material="chrome")
