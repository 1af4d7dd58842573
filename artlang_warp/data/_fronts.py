"""Box bodies with a front face of doors and drawers, shared by furniture and appliances."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import meshgen as mg
from ._assembly import (
    P,
    Assembly,
    JointSpec,
    PartSpec,
    Slot,
    add_door,
    add_drawer,
    add_handle,
    box_xrz,
    body_spec,
    door_angle,
    slot_pockets,
    uniform,
)

HANDLE_MATERIALS = ("brushed steel", "brass", "black metal", "chrome", "wooden", "satin nickel")


@dataclass
class Style:
    """How one asset's fronts look and move."""

    material: str
    """Material word of the fronts ("oak", "stainless steel")."""
    thing: str
    """Category word used in fine labels ("cabinet", "fridge")."""
    door_t: float
    """Door thickness, m."""
    drawer_t: float
    """Drawer front thickness, m."""
    gap: float
    """Gap between fronts and between a front and the body, m."""
    handle_p: float
    """Probability that a door or drawer has a handle."""
    handle_style: str
    """"bar", "knob" or "mixed" (knobs on narrow fronts)."""
    handle_material: str
    door_deg: tuple[float, float] = (90.0, 120.0)
    """Open-angle range of side-hinged doors on the body's edge, degrees."""
    travel: tuple[float, float] = (0.7, 0.9)
    """Drawer travel as a fraction of the tray depth."""


def make_style(asm: Assembly, thing: str, materials, *, handles: bool | None, door_t, drawer_t, gap=(0.002, 0.004),
               handle_p: float = 0.75, styles=("bar", "knob", "mixed"), door_deg=(90.0, 120.0), travel=(0.7, 0.9)):
    rng = asm.rng
    p = handle_p if handles is None else float(bool(handles))
    return Style(
        material=str(materials[int(rng.integers(len(materials)))]),
        thing=thing,
        door_t=uniform(rng, *door_t),
        drawer_t=uniform(rng, *drawer_t),
        gap=uniform(rng, *gap),
        handle_p=p,
        handle_style=str(styles[int(rng.integers(len(styles)))]),
        handle_material=str(HANDLE_MATERIALS[int(rng.integers(len(HANDLE_MATERIALS)))]),
        door_deg=door_deg,
        travel=travel,
    )


def pocket_regions(pockets: dict, front_x: float, depth: float) -> list[tuple]:
    """Distinct pocket rectangles as box regions (x0, x1, r0, r1, z0, z1) behind the face x = front_x."""
    seen = []
    for rect in pockets.values():
        if rect not in seen:
            seen.append(rect)
    return [(front_x - depth, front_x, r[0], r[1], r[2], r[3]) for r in seen]


def front_body(asm: Assembly, *, W, D, H, slots, bounds, wall, divider, back, fine, extra_pockets=(), extra_prims=()):
    """The body box (depth D along front, width W, height H, feet at z = 0) with one pocket per slot
    (or per shared cavity). Returns (body spec, pockets per slot index, front_x, pocket depth)."""
    pockets = slot_pockets(slots, bounds, wall=wall, divider=divider)
    front_x, depth = D / 2, D - back
    regions = pocket_regions(pockets, front_x, depth) + list(extra_pockets)
    prims = [box_xrz(-D / 2, D / 2, -W / 2, W / 2, 0.0, H, pockets=regions)] + list(extra_prims)
    return body_spec(asm, prims, fine=fine), pockets, front_x, depth


def _wants_handle(asm: Assembly, style: Style) -> str | None:
    if asm.rng.random() >= style.handle_p:
        return None
    return style.handle_style


def fill_slots(asm: Assembly, body: PartSpec, slots: list[Slot], pockets: dict, style: Style, *, front_x, depth,
               body_half_width: float, drop_deg=(80.0, 90.0), handle_height: float | None = None,
               drawer_tray_frac=None) -> list[PartSpec]:
    """A door or drawer (with an optional fixed handle) for every non-panel slot."""
    rng = asm.rng
    out = []
    for i, s in enumerate(slots):
        if s.kind == "panel":
            continue
        handle = _wants_handle(asm, style)
        width, height = s.r1 - s.r0, s.z1 - s.z0
        if handle == "mixed":
            handle = "knob" if width < 0.45 and s.kind == "drawer" else "bar"
        noun_phrase = s.fine or f"{style.thing} {s.kind}"
        with_handle = f" with a {'knob' if handle == 'knob' else 'bar handle'}" if handle else ""
        fine = f"{style.material} {noun_phrase}{with_handle}"
        raw = f"{asm.category}_{s.kind}"
        if s.kind == "door":
            if s.hinge == "bottom":
                angle = math.radians(uniform(rng, *drop_deg))
            else:
                edge = (s.hinge == "left" and abs(s.r0 + body_half_width) < 1e-6) or (
                    s.hinge == "right" and abs(s.r1 - body_half_width) < 1e-6
                )
                angle = door_angle(rng, edge, *style.door_deg)
            part = add_door(
                asm, body, s, front_x=front_x, thickness=style.door_t, gap=style.gap, angle=angle, fine=fine, raw=raw,
            )
            x = front_x + style.gap + style.door_t
            if handle:
                if s.hinge == "bottom":
                    ln = min(uniform(rng, 0.4, 0.8) * width, width - 0.08)
                    add_handle(asm, part, x, 0.5 * (s.r0 + s.r1), s.z1 - uniform(rng, 0.04, 0.07), vertical=False,
                               length=ln, style=handle, material=style.handle_material)
                else:
                    inset = min(uniform(rng, 0.035, 0.06), width / 4)
                    r = s.r1 - inset if s.hinge == "left" else s.r0 + inset
                    ln = min(uniform(rng, 0.12, 0.45), 0.6 * height)
                    if handle_height is not None and s.z0 + ln / 2 + 0.03 < handle_height < s.z1 - ln / 2 - 0.03:
                        z = handle_height
                    elif s.z1 < 1.0:
                        z = s.z1 - 0.04 - ln / 2  # low doors: handle near the top edge, within reach
                    else:
                        z = 0.5 * (s.z0 + s.z1)
                    add_handle(asm, part, x, r, z, vertical=True, length=ln, style=handle,
                               material=style.handle_material)
        else:
            part = add_drawer(
                asm, body, s, pockets[i], front_x=front_x, pocket_depth=depth, thickness=style.drawer_t,
                gap=style.gap, travel_frac=uniform(rng, *style.travel), fine=fine, raw=raw,
                tray_height_frac=drawer_tray_frac,
            )
            if handle:
                ln = min(uniform(rng, 0.1, 0.35), 0.6 * width)
                z = 0.5 * (s.z0 + s.z1) + (0.2 * height if height > 0.3 else 0.0)
                add_handle(asm, part, front_x + style.gap + style.drawer_t, 0.5 * (s.r0 + s.r1), z, vertical=False,
                           length=ln, style=handle, material=style.handle_material)
        out.append(part)
    return out


def add_shelves(asm: Assembly, body: PartSpec, pocket: tuple, *, front_x: float, depth: float, count: int,
                material: str, heights=None) -> list[PartSpec]:
    """Fixed shelves inside a cavity, evenly spaced unless ``heights`` (z, m) are given."""
    r0, r1, z0, z1 = pocket
    t = 0.016
    zs = heights if heights is not None else [z0 + (z1 - z0) * (k + 1) / (count + 1) for k in range(count)]
    out = []
    for k, z in enumerate(sorted(zs, reverse=True)):
        prim = box_xrz(front_x - depth + 0.001, front_x - 0.015, r0 + 0.001, r1 - 0.001, z - t / 2, z + t / 2)
        out.append(asm.add(PartSpec(
            noun="shelf", prims=[prim], origin=P(front_x - depth / 2, 0.5 * (r0 + r1), z), fine=f"{material} shelf",
            raw=f"{asm.category}_shelf", parent=body, joint=JointSpec("fixed", kind="shelf"), group="shelf", row=k,
            n_rows=len(zs),
        )))
    return out


def split(lo: float, hi: float, weights) -> list[tuple[float, float]]:
    """Consecutive intervals of [lo, hi] proportional to ``weights``."""
    w = np.asarray(weights, np.float64)
    edges = lo + (hi - lo) * np.concatenate([[0.0], np.cumsum(w) / w.sum()])
    edges[-1] = hi
    return [(float(a), float(b)) for a, b in zip(edges[:-1], edges[1:])]


def top_slab(W, D, H, *, thickness, overhang, back=0.0) -> mg.Prim:
    """A worktop on the body's top face, overhanging the front and sides by ``overhang`` m."""
    return box_xrz(-D / 2 + back, D / 2 + overhang, -W / 2 - overhang, W / 2 + overhang, H, H + thickness)
