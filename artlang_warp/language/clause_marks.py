"""Small readers the clause body leans on: counts that only say how many to leave out ("all the
doors but one"), places said after a negation ("the doors that are not on the left"), index ranges
("drawers 2 through 4") and order phrases ("one by one", "from left to right")."""

from __future__ import annotations

from typing import TYPE_CHECKING

from . import lexicon as lx
from .numbers import parse_number
from .phrases import NounPhrase, PhraseReader

if TYPE_CHECKING:
    from .clauses import Clause

__all__ = ["bare_count", "bare_all", "but_excepts", "note_order", "index_range", "negated_place",
           "DURATION_PRE", "SET_PLACES"]

_CLAUSE_END = (",", ".", ";", "and", "then", "!", "?")


def bare_count(w: list[str], i: int, b: int, g: list[int] | None = None) -> tuple[int, int, str | None] | None:
    """A count alone at i ("but one", "except for two", "but one of them"), or with ``g`` given a count
    and a bare noun ending the phrase ("all but one door"): (count, end, noun or None), or None."""
    if i < b and w[i] == "for":
        i += 1
    if i < b and w[i] == "one":
        value, j = 1, i + 1
    else:
        got = parse_number(w, i, b) if i < b else None
        if got is None or got[0].fraction or not (float(got[0].value).is_integer() and 1 <= got[0].value <= 100):
            return None
        value, j = int(got[0].value), got[1]
    if j + 2 <= b and w[j] == "of" and w[j + 1] in ("them", "those", "these"):
        j += 2
    noun = None
    if g is not None and j < b and (g[j] & lx.NOUN or (g[j] == 0 and lx.is_word(w[j]))) and (
            j + 1 >= b or w[j + 1] in _CLAUSE_END):
        noun, j = w[j], j + 1
    if j < b and w[j] not in _CLAUSE_END:
        return None
    return value, j, noun


ORDER_SIDES = frozenset({"left", "right", "top", "bottom"})
"""Side words an order phrase starts from ("from the left")."""
SET_PLACES = ORDER_SIDES | {"middle"}
"""Side nouns that, left out of a set, name a place in it ("all drawers except the top and bottom")."""
DURATION_PRE = frozenset({"for", "over", "within", "in", "during"})
"""Words before a duration ("over 3 seconds", "in 2 seconds"), skipped with it."""


def note_order(cl: Clause, w: list[str], i: int, m: tuple) -> None:
    """An order phrase ("one by one", "from left to right", "starting at the top") makes the clause's
    plurals move in turn: from the side it names first, else in reading order."""
    if m[0] != "turn":
        return
    side = next((t for t in w[i:m[1]] if t in ORDER_SIDES), None)
    if side is None and cl.in_turn not in (None, "reading"):
        return  # "from top to bottom one at a time": the side said first stands
    cl.in_turn = side or "reading"


_RANGE_WORDS = frozenset({"through", "thru", "to", "till", "until"})
_RANGE_MAX = 20
"""Longest index range read ("drawers 2 through 4"); a longer one is left as said."""


def index_range(reader: PhraseReader, open_nps: list[NounPhrase], i: int, b: int) -> tuple[list[NounPhrase], int] | None:
    """The indices after the last one in "drawers 2 through 4", "doors one to three": one phrase per
    index past the first, of its head (index after), or None."""
    last = open_nps[-1] if open_nps else None
    if last is None or not last.indexed or last.ord_index is None or last.end != i or i + 1 >= b \
            or reader.w[i] not in _RANGE_WORDS:
        return None
    if reader.w[i] not in ("through", "thru") and not last.head_plural:
        return None  # "open drawer 2 to 10" is an amount; "drawers 2 to 4" a range
    got = reader.index_at(i + 1, b)
    if got is None or not last.ord_index < got[0] <= last.ord_index + _RANGE_MAX:
        return None
    last.head_plural = False
    out = []
    for v in range(last.ord_index + 1, got[0] + 1):
        np = NounPhrase(i)
        np.head, np.ord_index, np.indexed, np.end = list(last.head), v, True, got[1]
        out.append(np)
    return out, got[1]


def negated_place(reader: PhraseReader, open_nps: list[NounPhrase], i: int, b: int) -> tuple[NounPhrase, int] | None:
    """A position alone after a negation ("the doors that are not on the left", "the drawers not at the
    top"): the ones placed there, of the last phrase's kind, as an exception (index after), or None."""
    if not open_nps:
        return None
    pos = reader.place_at(i, b)
    if pos is None:
        return None
    np = NounPhrase(i)
    np.one, np.head_plural = True, open_nps[-1].head_plural or open_nps[-1].quant is not None
    np.end = reader.position(np, i, pos)
    return (np, np.end) if np.mods else None


def bare_all(np: NounPhrase) -> bool:
    """"all" with its noun still to come ("all but one door"); not "everything"."""
    return not np.head and np.quant == "all" and np.pron is None


def but_excepts(last: NounPhrase, w: list[str], i: int, b: int, g: list[int]) -> bool:
    """Whether "but" at ``i`` means "except": after a plural or quantifier and before a phrase of the
    same kind ("all doors but the left one", "everything but the drawers"), not "both doors but the
    drawer too"."""
    if not (last.quant is not None or last.head_plural) or i + 1 >= b:
        return False
    if bare_count(w, i + 1, b, g if not last.head else None) is not None:
        return True  # "all the doors but one", "all but one door"
    if w[i + 1] not in ("the", "this", "that", "these", "those", "its"):
        return False
    ahead = w[i + 1:min(b, i + 7)]
    if any(a in ("too", "also") for a in ahead):
        return False
    kind = {h.rstrip("s") for h in last.head}
    if len(ahead) >= 2 and ahead[1] in SET_PLACES and (len(ahead) == 2 or ahead[2] in _CLAUSE_END):
        return True  # "all the drawers but the middle": the middle one of them
    return not last.head or any(a in ("one", "ones") or a.rstrip("s") in kind for a in ahead)
