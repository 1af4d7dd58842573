"""Answers to questions about a part's state: "is the left door open?" moves nothing and says where
the door stands ("no: the left door is closed"), read from the configuration its stage starts in and
the endpoint classifier's open and closed ends."""

from __future__ import annotations

from ..actuation.targets import format_value
from ..asset.model import Asset
from .scene import Scene

__all__ = ["state_answer", "state_said", "told_by_position", "AT_AN_END"]

AT_AN_END = 0.02
"""Fraction of its range within which a part counts as at an end (closed, fully open)."""

_ASKED = {"open": "open", "ajar": "ajar", "close": "closed", "on": "on", "off": "off", "press": "pressed",
          "pressed": "pressed", "closed": "closed", "opened": "open", "shut": "closed"}


def state_said(asked: str) -> str:
    """A question's complement as said after "is" ("close": "closed", "press": "pressed")."""
    return _ASKED.get(asked, asked)


def told_by_position(asked: str | None) -> bool:
    """Whether a joint's position tells the state ``asked`` ("open", "closed", "on"; not "empty")."""
    return asked is None or asked in _ASKED


def state_answer(asset: Asset, scene: Scene, opt: int, start: dict, asked: str | None, what: str,
                 endpoint_margin: float) -> str:
    """The answer to "is <what> <asked>?" for scene part ``opt`` at configuration ``start``: "yes: the
    left door is 35% open (31.5°)", "no: the oven is off"; with no state asked (None: "is the door
    lowered?", whose answer depends on which way it opens), the state alone; where the part's ends are
    unknown, where it stands ("the knob stands at 30°: I cannot tell whether that is on")."""
    if not told_by_position(asked):  # "is the drawer empty?"
        told = state_answer(asset, scene, opt, start, None, what, endpoint_margin)
        return f"I cannot tell whether {what} is {asked}, only where it stands: {told}"
    jn = scene.joints[opt]
    if jn is None:
        return f"{what} does not move"
    j = asset.graph.joint(jn)
    q = float(start[jn])
    word = _ASKED.get(asked or "", "open")
    dec = scene.endpoints.get(jn)
    if dec is None or dec.margin < endpoint_margin:
        return f"{what} stands at {format_value(q, j.unit)}: I cannot tell whether that is {word}"
    qc, qo = dec.q_closed(j), dec.q_open(j)
    span = qo - qc
    openness = (q - qc) / span if abs(span) > 1e-12 else 0.0
    shut = openness <= AT_AN_END
    if word in ("on", "off"):
        state = "off" if shut else "on"
    elif word == "pressed":
        state = "not pressed" if shut else "pressed"
    elif shut:
        state = "closed"
    elif openness >= 1.0 - AT_AN_END:
        state = "fully open"
    else:
        state = f"{openness:.0%} open ({format_value(abs(q - qc), j.unit)})"
    yes = {"open": not shut, "on": not shut, "pressed": not shut, "closed": shut, "off": shut,
           "ajar": not shut and openness < 1.0 - AT_AN_END}[word]
    return f"{what} is {state}" if asked is None else f"{'yes' if yes else 'no'}: {what} is {state}"
