"""Positions named by another part: "open the right door as far as the left one", "set the right knob
like the left knob". The landmark of the order's ``matches`` relation stands somewhere when the
order's stage starts; the order's part goes to the same opening, as the absolute target of Eq.
typed_target."""

from __future__ import annotations

from typing import Mapping

from ..actuation.targets import format_value
from ..asset.graph import Joint, JointType
from ..asset.model import Asset
from .scene import Scene

__all__ = ["matched_position"]


def matched_position(asset: Asset, scene: Scene, joint: Joint, landmark: int | None, state: Mapping[str, float],
                     endpoint_margin: float, name: str, factor: float = 1.0) -> tuple[float | None, str]:
    """The value of ``joint`` at which its part is open ``factor`` times as far as the landmark part
    (scene index ``landmark``, called ``name``) stands under ``state``, and a note saying so; or
    (None, why not).

    With both open ends known (endpoint margin at least ``endpoint_margin``): the same amount open from
    the closed end where the two joints share a unit ("as far as the left door": 35° open; "twice as
    far": 70°), else the same fraction of the range (a door as far as a drawer: 50 % open). Without
    them, two joints of one kind take the landmark's value as it stands (two knobs), with no multiple
    of it; anything else cannot be told.
    """
    if landmark is None:
        return None, "say which one part to match"
    lj = scene.joints[landmark]
    if lj is None:
        return None, f"{name} does not move, so it has no position to match"
    other = asset.graph.joint(lj)
    if other.name == joint.name:
        return None, f"it moves with {name}, so it cannot be matched to it"
    q = float(state[other.name])
    ends = [scene.endpoints.get(j.name) for j in (joint, other)]
    if all(e is not None and e.margin >= endpoint_margin for e in ends) and JointType.CONTINUOUS not in \
            (joint.type, other.type):
        (qc, qo), (lc, lo) = ((e.q_closed(j), e.q_open(j)) for e, j in zip(ends, (joint, other)))
        said = "as far as" if factor == 1.0 else f"{_times(factor)} as far as"
        if other.unit == joint.unit:
            amount = abs(q - lc)
            return qc + (1.0 if qo >= qc else -1.0) * factor * amount, \
                f"{said} {name}: {format_value(factor * amount, other.unit)} open"
        openness = factor * ((q - lc) / (lo - lc) if abs(lo - lc) > 1e-12 else 0.0)
        return qc + openness * (qo - qc), f"{said} {name}: {openness:.0%} open"
    if factor != 1.0:
        return None, f"cannot tell how far open {name} stands, so not {_times(factor)} as far"
    if other.type is joint.type:
        return q, f"where {name} stands: {format_value(q, other.unit)}"
    return None, f"cannot tell how far open {name} stands"


def _times(factor: float) -> str:
    """A multiple in words: "twice", "half", "3 times"."""
    return {2.0: "twice", 0.5: "half"}.get(factor, f"{factor:.3g} times")
