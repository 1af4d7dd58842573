"""Typed target conversion (Eq. typed_target): a directive's magnitude → a joint target.

With q_c / q_o the closed / open endpoints of the joint (from the endpoint classifier), q_now its
current value, v the magnitude value, u = sign(q_o − q_c) and σ = +1 towards open, −1 towards closed:

- endpoint:           q* = q_o (open) or q_c (close)
- absolute fraction:  q* = q_c + v (q_o − q_c)              (v is the target openness; a vague one,
                      "open it a bit", that lies behind q_now in the verb's direction is relative)
- relative fraction:  q* = q_now + σ v (q_o − q_c)
- absolute metric:    q* = q_c + u v                        (v in rad or m from the closed end)
- relative metric:    q* = q_now + σ u v

For turn/move/press (no open/closed reading) q_c, q_o are replaced by the first and second observed
states, and σ by the sense the requested direction resolves to; a step with no direction said that
the joint can take only the other way from where it stands ("turn the blade by 90 degrees" at the end
of its range) goes that way, −σ. A target is accepted only when its
unit fits the joint and it lies inside the supported interval; otherwise the directive is rejected
with a reason a person understands. Nothing is ever clipped. Absolute amounts are positions: "open the
drawer to 8 cm" goes to 8 cm from wherever it stands, also when that means pushing it in. Continuous
joints accept any turn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ..asset.graph import Joint, JointType
from ..language.graph import Action, Directive, MagnitudeType

__all__ = ["TargetOutcome", "convert_target", "format_value"]

_TOL = 1e-9


@dataclass(frozen=True)
class TargetOutcome:
    """The joint target of one directive, or why there is none."""

    value: float | None
    """Target in the joint's own coordinate (rad or m); None when rejected."""
    openness: float | None
    """0 closed … 1 open, when the joint has an open/closed reading."""
    reason: str | None = None
    """Why the request was rejected (None when accepted)."""


def format_value(x: float, unit: str | None) -> str:
    """A joint value for people: degrees for angles, centimetres for lengths."""
    if unit == "rad":  # + 0.0: a -0.0 lower limit prints as 0
        return f"{math.degrees(x) + 0.0:.4g}°"
    if unit == "m":
        return f"{x * 100 + 0.0:.4g} cm"
    return f"{x + 0.0:.4g}"


_STEPS = (MagnitudeType.RELATIVE_FRACTION, MagnitudeType.RELATIVE_METRIC)
"""Increments: with no direction said, a step the joint can only take one way goes that way."""


def convert_target(d: Directive, joint: Joint, q_now: float, *, q_closed: float | None, q_open: float | None,
                   sense: int = 1, what: str = "the part", pose_at: float | None = None) -> TargetOutcome:
    """Eq. typed_target for one directive on one joint.

    ``q_closed``/``q_open`` come from the endpoint classifier (None when it abstained or the joint has
    no open/closed reading); ``sense`` is σ for turn/move/press requests (±1); ``pose_at`` is the
    joint value of a pose the magnitude names ("upright"), a position like an absolute metric.
    """
    m = d.magnitude
    unit = joint.unit
    opening = d.action in (Action.OPEN, Action.CLOSE)
    if opening:
        if q_closed is None or q_open is None:
            return TargetOutcome(None, None, f"cannot tell which way {what} opens")
        qc, qo = q_closed, q_open
        sigma = 1 if d.action is Action.OPEN else -1
    else:
        qc, qo = joint.q0, joint.q1
        if q_closed is not None and q_open is not None:
            qc, qo = q_closed, q_open
        sigma = 1 if sense >= 0 else -1
    span = qo - qc
    u = 1.0 if span >= 0 else -1.0
    if m.type in (MagnitudeType.ABSOLUTE_METRIC, MagnitudeType.RELATIVE_METRIC) and m.unit != unit and m.pose is None:
        kind = {"rad": "an angle", "m": "a distance", "s": "a time"}.get(m.unit or "", "a temperature")
        moves = "slides" if unit == "m" else "rotates"
        return TargetOutcome(None, None, f"{what} {moves}, so {kind} cannot be applied to it")
    v = m.value
    if m.pose == "matched" and m.type in _STEPS:  # "10 degrees further than the left door": from there
        if pose_at is None:
            return TargetOutcome(None, None, f"cannot tell where {what} should step from")
        q_now, m = pose_at, replace(m, pose=None)
    if m.type is MagnitudeType.ENDPOINT:
        if opening:
            target = qo if d.action is Action.OPEN else qc
        elif joint.type is JointType.CONTINUOUS:
            return TargetOutcome(None, None, f"{what} turns without end; say by how much (e.g. 'by 90 degrees')")
        else:
            target = qo if sigma > 0 else qc
    elif m.type is MagnitudeType.ABSOLUTE_FRACTION and joint.type is JointType.CONTINUOUS and v != 0.0:
        return TargetOutcome(None, None, f"{what} turns without end and has no range to take {v:.0%} of; "
                                         "say by how much (e.g. 'by 90 degrees') or to which angle")
    elif m.pose is not None:
        if pose_at is None:
            return TargetOutcome(None, None, f"cannot tell at which angle {what} is {m.pose}")
        target = pose_at
    elif v is None or not math.isfinite(v):
        return TargetOutcome(None, None, "the amount is not a number")
    elif m.type is MagnitudeType.ABSOLUTE_FRACTION:
        target = qc + v * span
        if (m.vague or m.closing) and opening and sigma * (target - q_now) * u < 0 and sigma < 0:
            # "close it most of the way / a third of the way" where it is closed further: never opened back
            if abs(q_now - qc) <= _TOL or abs(span) <= 1e-12:
                return TargetOutcome(None, None, f"{what} is already closed")
            return TargetOutcome(None, None, f"{what} is already closed further than that "
                                             f"({(q_now - qc) / span:.0%} open)")
        if m.vague and opening and sigma * (target - q_now) * u < 0:
            target = q_now + sigma * v * span  # "open it a bit" past that point: a bit further, never back
            if not joint.contains(target, tol=_TOL):
                return TargetOutcome(None, None, f"{what} is already {(q_now - qc) / span:.0%} open; {v:.0%} "
                                                 "further would take it past its open end")
    elif m.type is MagnitudeType.RELATIVE_FRACTION:
        target = q_now + sigma * v * span
    elif m.type is MagnitudeType.ABSOLUTE_METRIC:
        target = qc + u * v if opening or joint.type is not JointType.CONTINUOUS else v
        if m.vague and opening and sigma > 0 and (target - q_now) * u < 0:
            target = q_now + u * v  # "pull it out a few inches" where it is out further: that much further
    else:  # relative metric
        target = q_now + sigma * u * v
    if not opening and d.direction is None and m.type in _STEPS and joint.type is not JointType.CONTINUOUS \
            and v >= 0 and not joint.contains(target, tol=_TOL) and joint.contains(2.0 * q_now - target, tol=_TOL):
        # "turn the blade by 90 degrees" where it turns only one way from here; a minus sign says the way
        target = 2.0 * q_now - target
    openness = (target - qc) / span if opening or (q_closed is not None and abs(span) > 1e-12) else None
    if joint.type is JointType.CONTINUOUS:
        return TargetOutcome(float(target), None, None)
    if not joint.contains(target, tol=_TOL):
        lo, hi = joint.lower, joint.upper
        if opening:
            limit = max(abs(qo - qc), 0.0)
            if (target - qc) * u >= 0:  # beyond the open end
                reason = (f"{what} opens at most {format_value(limit, unit)}; "
                          f"{format_value(abs(target - qc), unit)} is outside its range")
            else:  # "close it 30 degrees" from 20 open, "open it to minus 10 degrees"
                reason = (f"{what} stops at fully closed; the request would take it "
                          f"{format_value(abs(target - qc), unit)} past closed")
        else:
            reason = (f"{what} moves between {format_value(lo, unit)} and {format_value(hi, unit)}; "
                      f"{format_value(target, unit)} is outside its range")
        return TargetOutcome(None, None, reason)
    return TargetOutcome(float(target), None if openness is None else float(openness), None)
