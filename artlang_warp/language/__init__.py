"""Language: the typed command parser and the directive graph it produces.

``parse(command)`` turns a natural-language command into a ``DirectiveGraph`` (Sec.
"Language-conditioned control graph"): directives d_i = (referring expression, action, typed
magnitude, frame, stage, actionable) with a parser confidence, and relations between them.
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
