"""Orders gated by the state of another part ("open the right door only if the drawer is closed"):
the condition is read where its stage starts, and the order runs only when it holds."""

from __future__ import annotations

from typing import Mapping

from ..asset.model import Asset
from ..language.conditions import said_of_every
from ..language.graph import Directive
from .answers import state_answer, state_said, told_by_position
from .outcome import part_name, result
from .result import DirectiveResult, Status
from .scene import Scene
from .states import in_state

__all__ = ["condition_gate", "quantified_gate", "mark_conditions"]

QUESTION_PREFIX = "a question, not an order: "


def condition_gate(d: Directive, unless: bool, asked: Directive, condition: DirectiveResult | None,
                   opt: int | None, asset: Asset, scene: Scene, start: Mapping[str, float], endpoint_margin: float,
                   own: int | None = None) -> DirectiveResult | None:
    """None when the order ``d`` may run under the question ``asked`` (one link of ``Directive.condition``;
    ``unless``: it runs when the answer is no); else its result. ``condition`` is the question's result,
    ``opt`` the part it settled on (None when it could not), ``own`` the part the order settled on. Not
    settled: the order asks the question's question ("Which drawer: …?"); settled and not holding
    (holding, for ``unless``): not done, with the answer as why."""
    word = asked.complement
    if opt is None or word is None:
        return _which_parts(d, condition, f"cannot tell which part the condition '{asked.text} {word}' is about",
                            scene, asset)
    if not _told(word, opt, scene, endpoint_margin):
        # "… if the drawer is empty": nothing here tells; "… if the button is pressed" with its ends unknown
        return _cannot_tell(d, asked, "is", word, scene, asset, own)
    holds = bool(in_state(_AS_OPENNESS.get(word, word), asset, scene, start, endpoint_margin)[opt])
    if holds != unless:
        return None
    r = result(d, Status.REJECTED, scene, asset, own, None)
    answer = state_answer(asset, scene, opt, start, word, asked.text, endpoint_margin)
    said = "unless" if unless else "only if"
    r.reason = f"not done: it was to be done {said} {asked.text} is {state_said(word)}, and " \
               f"{answer.split(': ', 1)[-1]}"
    return r


def quantified_gate(d: Directive, unless: bool, asked: Directive, condition: DirectiveResult | None,
                    members: list[int], asset: Asset, scene: Scene, start: Mapping[str, float],
                    endpoint_margin: float, own: int | None = None) -> DirectiveResult | None:
    """Like :func:`condition_gate` for a condition on several parts: "only if both doors are closed",
    "if the doors are closed" hold when every member is so, "if any door is open", "unless a door is
    open" (``asked.some``) when one is. Negated ("if the doors are not open", "unless the doors are
    open": ``unless``), a plural not said with "all" / "both" / a count is read as none of them being
    so, so the order stops when any one is. Members whose state nothing tells make the order ask, and
    so does a count that more parts fit ("both doors" of three) when the answer depends on which."""
    word = asked.complement
    verb = "are" if asked.plural and asked.text.split(" ", 1)[0].lower() not in _ONE_OF else "is"
    if not members or word is None:
        r = result(d, Status.ABSTAINED, scene, asset, None, None)
        r.reason = f"cannot tell which parts the condition '{asked.text} {verb} {state_said(word)}' is about"
        return r
    if not all(_told(word, m, scene, endpoint_margin) for m in members):
        return _cannot_tell(d, asked, verb, word, scene, asset, own)
    holding = in_state(_AS_OPENNESS.get(word, word), asset, scene, start, endpoint_margin)
    held = [m for m in members if holding[m]]
    want = asked.count if asked.count is not None and not asked.some and asked.count < len(members) else None
    if want is not None and want <= len(held) < len(members):  # some of the ways to pick them hold, some not
        return _which_parts(d, condition, f"cannot tell which parts the condition '{asked.text} {verb} "
                            f"{state_said(word)}' is about", scene, asset, own)
    if asked.some or unless and not said_of_every(asked):  # "unless a door is open", "if the doors are not open": any one stops it
        holds = bool(held)
    else:
        holds = len(held) >= (want or len(members))
    if holds != unless:
        return None
    r = result(d, Status.REJECTED, scene, asset, own, None)
    said = "unless" if unless else "only if"
    told = [m for m in members if (m in held) == unless]
    answers = "; ".join(state_answer(asset, scene, m, start, word, part_name(asset, scene, m), endpoint_margin)
                        .split(": ", 1)[-1] for m in told)
    r.reason = f"not done: it was to be done {said} {asked.text} {verb} {state_said(word)}, and {answers}"
    return r


def _told(word: str, m: int, scene: Scene, endpoint_margin: float) -> bool:
    """Whether part m's position tells the state ``word`` (its ends known with enough margin)."""
    jn = scene.joints[m]
    dec = scene.endpoints.get(jn) if jn is not None else None
    return told_by_position(word) and dec is not None and dec.margin >= endpoint_margin


def _cannot_tell(d: Directive, asked: Directive, verb: str, word: str, scene: Scene, asset: Asset,
                 own: int | None) -> DirectiveResult:
    """The order asks whether to go on: nothing here tells whether the condition holds."""
    r = result(d, Status.ABSTAINED, scene, asset, own, None)
    r.reason = f"cannot tell whether {asked.text} {verb} {word}"
    act = d.action.value if d.action is not None else "do that to"
    r.question = f"I cannot tell whether {asked.text} {verb} {word}. Should I {act} {d.text} anyway?"
    return r


def _which_parts(d: Directive, condition: DirectiveResult | None, reason: str, scene: Scene, asset: Asset,
                 own: int | None = None) -> DirectiveResult:
    """The order asks the condition's own question ("Which drawer: …?"): its parts are not settled."""
    r = result(d, Status.ABSTAINED, scene, asset, own, None)
    r.reason = reason
    r.question = condition.question if condition is not None else None
    r.candidates = list(condition.candidates) if condition is not None else []
    return r


_ONE_OF = frozenset({"any", "either", "a", "an", "some", "every", "each"})
"""First words of a condition's subject that take "is" ("every door is closed", "any door is open")."""
_AS_OPENNESS = {"on": "open", "press": "open", "pressed": "open", "off": "closed", "close": "closed"}
"""A state said as on, off or pressed, as the openness that shows it (on: off its closed end)."""


def mark_conditions(results: list[DirectiveResult], directives: list[Directive]) -> None:
    """The answers of questions that gate orders read as conditions, not questions asked."""
    gating = {d.condition for d in directives if d.condition is not None}
    for r in results:
        if r.id in gating and r.reason and r.reason.startswith(QUESTION_PREFIX):
            r.reason = "a condition, not an order: " + r.reason[len(QUESTION_PREFIX):]
