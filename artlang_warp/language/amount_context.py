"""Amounts read in their context: a temperature where degrees set heat, "the same amount" said again,
an amount said with no verb, and the multiple of a matched position."""

from __future__ import annotations

import copy
import math

from .amounts import TEMPERATURE_UNITS, Amount, temperature
from .clauses import Clause

__all__ = ["said_again", "sets_to", "as_temperature", "factor_of"]

_HEAT_VERBS = frozenset({"preheat", "heat", "reheat", "warm"})
"""Verbs whose amount is a temperature ("preheat the oven to 350", "heat it to 200 degrees")."""
_TEMPERATURE_HEADS = frozenset({"oven", "stove", "cooker", "grill", "broiler",
                                "toaster", "heat", "fridge", "refrigerator"})
"""Heads whose setting in degrees is a temperature under a setting verb ("set the oven to 180 degrees",
"the fridge to 4 degrees"): a knob turned to 180 degrees is an angle."""
_HEAT_NOUNS = frozenset({"temperature", "temp", "thermostat"})
"""Heads whose degrees are a temperature under any verb ("lower the temperature to 150")."""
_SETTING_VERB_CLASSES = frozenset({"light", "turn", "move", None})
"""Verb classes under which a cooker's degrees are a temperature ("set the oven to 180 degrees", "turn
the oven to 200 degrees", "the oven to 180 degrees"), where "open the oven 90 degrees" opens its door."""


def said_again(amt: Amount | None, rel: bool | None) -> Amount | None:
    """The amount said last, for "the same amount" ("by the same amount": a step of it); None when no
    amount was said before."""
    if amt is None:
        return None
    out = copy.copy(amt)
    if rel is not None:
        out.rel = rel
    return out


def sets_to(amt: Amount | None) -> bool:
    """Whether an amount said with no verb sets the part to it ("left door 30°", "the drawer 10 cm",
    "top drawer halfway"): a metric amount or a share of the way, not a count of turns or a vague
    step; it is then a position (absolute) unless "by" made it a step."""
    if amt is None or amt.times or amt.kind not in ("metric", "fraction") or amt.vague and not amt.extent:
        return False
    if amt.rel is None:
        amt.rel = False
    return True


def as_temperature(amt: Amount | None, cl: Clause, head: str) -> Amount | None:
    """The amount as a temperature where degrees or a bare number set heat: after a heating verb
    ("preheat the oven to 350", "heat it to 200 degrees") or of a head that names heat or a cooker
    ("set the oven to 180 degrees", "the temperature to 200", "raise the temperature by 20 degrees");
    else as read."""
    if amt is None or amt.unit in TEMPERATURE_UNITS or amt.times or amt.vague:
        return amt
    noun = head.rsplit(" ", 1)[-1]
    heat = noun in _HEAT_NOUNS
    if not (heat or cl.lemma in _HEAT_VERBS or noun in _TEMPERATURE_HEADS and cl.verb in _SETTING_VERB_CLASSES):
        return amt  # "open the oven 90 degrees": its door
    step = amt.rel is None and cl.verb in ("turn", "move")
    if not heat and (amt.rel or step):
        return amt  # "turn the oven by 90 degrees", "move the oven 30 degrees": an angle of it, a step
    if amt.kind == "metric" and amt.unit == "rad":
        value = math.degrees(float(amt.value))  # type: ignore[arg-type]
    elif amt.bare and amt.number is not None and abs(amt.number) > 1.0:
        value = amt.number
    else:
        return amt
    out = temperature(value, None)
    out.rel = bool(amt.rel) or step  # "turn up the temperature 20 degrees": a step
    return out


def factor_of(amt: Amount | None) -> float | None:
    """The multiple an amount says of a matched position: "twice" / "three times" (as far as the left
    door), "half"; None for a step or a vague amount ("a bit more than the left one")."""
    if amt is None:
        return None
    if amt.times:
        return float(amt.value) / (2.0 * math.pi)  # counted as whole turns
    if amt.kind == "fraction" and not (amt.vague or amt.rel or amt.bare) and amt.value is not None and amt.value > 0.0:
        return float(amt.value)
    return None
