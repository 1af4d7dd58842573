"""Language: the typed command parser and the directive graph it produces.

``parse(command)`` turns a natural-language command into a ``DirectiveGraph`` (Sec.
"Language-conditioned control graph"): directives d_i = (referring expression r_i, action v_i, typed
magnitude m_i, frame F_i, stage s_i, actionable η_i) with a parser confidence c_i, and relations
(i, j, relation) from a constrained entity to its landmark. Deterministic, model-free, about 0.03 ms
for a typical command (``benchmarks/bench_parser.py``).

How the parser reads a command (each rule is documented where it is implemented):

- Actions: paraphrases map to ``Action.OPEN``/``CLOSE`` ("pull out", "push in", "shut", "pop open",
  "leave ajar", "fold"...); "lift/raise" and "lower" add the direction up/down; neutral motion verbs
  with a side ("slide the door to the left") give ``Action.MOVE`` and a ``Direction``; "turn/rotate/
  twist" give ``TURN`` ("turn on/off" open/close); "press", and "push" on a button, give ``PRESS``.
  An unknown verb gives ``action=None`` and a low confidence.
- Magnitudes (Eq. typed_target, see ``MagnitudeType``): absolute types are positions (a fraction is
  the target openness, a metric value the distance from closed), relative types signed increments.
  Metric values are SI (rad, m). Vague amounts use the fractions of ``config.ParserConfig``.
- Referring expressions: the head is open-vocabulary (any noun phrase that is not a verb, stopword,
  modifier, number or unit), singular; spatial words become canonical ``modifiers``; "-most" forms
  set ``superlative``; ordinals and digit indices become ``Ordinal``; other adjectives stay in
  ``attributes`` and ``query_text``; a possessor becomes ``owner`` and puts the modifiers in the
  object frame.
- Frames: camera by default; "my left" / "from my point of view" → user; "its left" / "the fridge's
  left door" → object.
- Stages: "and" keeps one stage; "then", "after that", "first ... then", a comma before a new verb
  and sentence breaks start the next; "A after B" and "before B, A" put B first.
- Anaphora: "it"/"them"/"that one" copy the referent and set ``refers_to``; "the other one" copies the
  head and lists the excluded directives in ``exclude``; a clause without object ("then close") acts
  on the previous clause's objects.
"""

from .graph import (
    GENERIC_HEAD,
    UNIT_FRACTION,
    UNIT_M,
    UNIT_RAD,
    Action,
    Direction,
    Directive,
    DirectiveGraph,
    Frame,
    Magnitude,
    MagnitudeType,
    Ordinal,
    Relation,
    RelationType,
    Side,
)
from .parser import parse

__all__ = [
    "parse",
    "DirectiveGraph",
    "Directive",
    "Relation",
    "Magnitude",
    "Ordinal",
    "Action",
    "Direction",
    "MagnitudeType",
    "Frame",
    "Side",
    "RelationType",
    "GENERIC_HEAD",
    "UNIT_FRACTION",
    "UNIT_RAD",
    "UNIT_M",
]
