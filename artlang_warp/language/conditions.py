"""Conditions on a part's state: "close the drawer if it is open", "if the left door is closed, open it",
"open the right door only if the drawer is closed", "open the lid unless it is already open".

A condition is cut out of the command before the rest is parsed. Said of the part the order acts on
("it", "they", or the same noun), it narrows the order to parts in that state (a state attribute, as in
"close the open drawer"). Said of another part, it becomes a question ("is the drawer closed?") in the
order's stage, and the order is gated by the answer (``Directive.condition``, ``Directive.unless``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

from ..errors import ParseError
from . import lexicon as lx
from .graph import GENERIC_HEAD, Directive, DirectiveGraph
from .tokens import Tokens

__all__ = ["Condition", "find_conditions", "with_conditions", "said_of_every", "unknown_state_question", "state_question",
           "OPPOSITE_STATE"]

_MARKS = (("only", "if"), ("as", "long", "as"), ("provided", "that"), ("in", "case"), ("if",), ("provided",),
          ("unless",))
"""Words that open a condition. ("When", "once", "after" a state are a state to reach first: "open the
door once the drawer is closed" closes the drawer, then opens the door.)"""
_MARK_FIRST = frozenset(m[0] for m in _MARKS)
_COPULAS = frozenset({"is", "are", "'s", "was", "were", "isn", "aren", "wasn", "weren"})
_NOT_AFTER = frozenset({"not", "n't", "'t"})
_FILLERS = frozenset({"already", "still", "now", "currently", "fully", "completely", "all", "the", "way"})
_STATES = lx.STATE_ATTRIBUTES
_SWITCHED = frozenset({"on", "off", "pressed"})
"""States of a switch or button: read from the joint's position too, but not a state word of a part."""
OPPOSITE_STATE = {"open": "closed", "opened": "closed", "closed": "open", "shut": "open"}
"""A state and the one that holds where it does not ("unless it is open": closed)."""
_PLURAL_COPULAS = frozenset({"are", "were"})
_PRONOUNS = frozenset({"it", "they", "them", "this", "that", "these", "those"})
_AFTER = frozenset({",", ".", ";", "!", "?", "then", "and"})


@dataclass
class Condition:
    """A condition cut from the command: its span, its subject and the state the order needs."""

    start: int
    """Character offset of its first word (the mark) in the command."""
    end: int
    """Character offset just after its last word."""
    subject: str
    """The subject as written ("the drawer", "it")."""
    subject_words: list[str]
    """Its words, normalised."""
    state: str
    """The state it asks for, as said ("open", "closed"), negation not applied."""
    holds_when: bool
    """True when the order runs if the state holds; False for "unless" and "if … not"."""
    leads: bool
    """True when it comes before its order ("if the drawer is open, close it"), False after it."""
    conj: int | None = None
    """For a conjunct ("… and the left door is open"), the index of its "and" / "or"."""
    every: bool = False
    """Said with "all" / "both" after the copula ("only if they are all open"): of every part at once."""

    @property
    def checkable(self) -> bool:
        """Whether the state is a part's state word ("open"), which narrows an order on that part; a
        switch's ("on", "pressed") and one no joint tells ("empty") are asked instead."""
        return self.state in _STATES

    @property
    def pronoun(self) -> bool:
        return len(self.subject_words) == 1 and self.subject_words[0] in _PRONOUNS

    @property
    def needed_state(self) -> str | None:
        """The state the order's own part must be in ("unless it is open": closed), None when it has no
        plain opposite ("unless it is ajar")."""
        return self.state if self.holds_when else OPPOSITE_STATE.get(self.state)


def find_conditions(toks: Tokens) -> list[Condition]:
    """The conditions of a command, in order: a mark, a subject of at most six words (twelve joined by
    "and", with "are" / "were"), a copula, optionally "not" / "already", and a state word, followed by
    a break, "then", "and" or the end (or, for one that leads, by its order)."""
    w = toks.words
    n = len(w)
    out: list[Condition] = []
    if _MARK_FIRST.isdisjoint(w):
        return out
    i = 0
    while i < n:
        mark = next((m for m in _MARKS if tuple(w[i:i + len(m)]) == m), None) if w[i] in _MARK_FIRST else None
        if mark is None:
            i += 1
            continue
        got = _condition_at(toks, i, len(mark))
        if got is None:
            i += 1
            continue
        group = [got[0]]
        k = got[1]
        while k < n and w[k] in ("and", "or"):  # "if the drawer is closed and the left door is open"
            more = _condition_at(toks, k, 1, unless=w[i] == "unless", first=group[0])
            if more is None:
                break
            group.append(more[0])
            k = more[1]
        if any(w[c.conj] == "or" for c in group[1:] if c.conj is not None):
            i = k  # "if A or B": not read (an order gated by either is not supported); left as it was
            continue
        out += group
        i = k
    return out


def _condition_at(toks: Tokens, i: int, mark_len: int, *, unless: bool | None = None,
                  first: Condition | None = None) -> tuple[Condition, int] | None:
    """The condition whose mark (or, for a conjunct, "and" / "or") starts at i; a conjunct takes the
    mark's sense (``unless``) and the place of the ``first`` condition of its group."""
    w = toks.words
    n = len(w)
    s = i + mark_len
    c = next((k for k in range(s + 1, min(s + 13, n)) if w[k] in _COPULAS), None)
    if c is None:
        return None
    # "if the left and middle doors are closed": a coordinated subject with a plural copula
    coordinated = "and" in w[s + 1:c - 1] and w[c] in _PLURAL_COPULAS
    if c - s > (12 if coordinated else 6):
        return None
    if any((x in _AFTER and not (coordinated and x == "and")) or x in _COPULAS for x in w[s:c]):
        return None
    k = c + 1
    negated = every = False
    while k < n and (w[k] in _NOT_AFTER or w[k] in _FILLERS or w[k] == "both"):
        negated = negated or w[k] in _NOT_AFTER
        every = every or (w[k] in ("all", "both") and w[k + 1:k + 3] != ["the", "way"])  # "they are all open"
        k += 1
    if k >= n or not (w[k] in _STATES or w[k] in _SWITCHED or _unknown_state(toks, k)):
        return None
    state = w[k]
    k += 1
    while k < n and w[k] in _FILLERS:
        k += 1
    starts = i == 0 or w[i - 1] in _AFTER
    rest = [x for x in w[k:] if x not in _AFTER]
    leads = first.leads if first is not None else starts and bool(rest)  # "if the drawer is open(,) close it"
    if not leads and k < n and w[k] not in _AFTER:
        return None  # more follows a trailing condition: not one this reads
    if unless is None:
        unless = w[i] == "unless"
    subject = toks.text[toks.starts[s]:toks.ends[c - 1]]
    cond = Condition(toks.starts[i], toks.ends[k - 1], subject, w[s:c], state, holds_when=negated == unless,
                     leads=leads, conj=i if first is not None else None, every=every)
    return cond, k


def with_conditions(command: str, text: str, conds: list[Condition],
                    parse: Callable[[str], DirectiveGraph]) -> DirectiveGraph:
    """The graph of ``command`` (``text``: its normalised form, which the conditions' spans index) with
    its conditions applied: the rest parsed on its own, then each condition narrowing or gating the
    orders of the stage it belongs to (the stage after the words before it when it leads, else the
    last of them)."""
    rest, cut_at = _cut(text, conds)
    if not any(ch.isalnum() for ch in rest):  # only a condition ("if the drawer is open"): the question it asks
        return state_question(command, conds[0].subject, conds[0].state, parse)
    graph = parse(rest)
    directives, relations = list(graph.directives), list(graph.relations)
    for cond, at in zip(conds, cut_at):
        before = _stages_in(rest[:at], parse)
        stage = before + 1 if cond.leads else max(before, 1)
        orders = [d for d in directives if d.actionable and d.stage == stage]
        if not orders:
            continue
        subject, none = _as_any(cond.subject)
        asked = parse(f"is {subject} {cond.state}")
        questions = [d for d in asked.directives if d.asks]
        if not questions:
            continue
        q = questions[0]
        for x in questions:
            if x.head == GENERIC_HEAD and not cond.pronoun:  # "… if the right one is closed": the order's kind
                x.head = orders[0].head
        if len(questions) > 1:  # "if the left and middle doors are closed": each asked, every one must hold
            _gate_on_each(directives, relations, asked, questions, orders, stage, cond)
            continue
        if cond.leads and not cond.pronoun:  # "if the drawer is open, close it": "it" is the drawer
            for d in orders:
                if d.text.lower() in _PRONOUNS:  # also "…, then if the door is closed open it": not the drawer
                    _take_subject(d, q)
        same_part = None
        if cond.pronoun and cond.every:  # "close the drawers only if they are all open": every one, a gate
            _name_as(q, orders[0])
            q.plural, q.count = orders[0].plural, orders[0].count
        if not cond.checkable:
            q.complement = cond.state  # "… if the drawer is empty": asked, and the order asks whether to go on
            if cond.pronoun:  # "open the drawer provided it's empty": the drawer
                _name_as(q, orders[0])
                same_part = orders[0].id  # the question is about the order's own part
        # the order's own part, narrowed by the state ("close the drawer if the drawer is open"); not a
        # condition on a set or any one of it ("close the left door if both doors are open")
        whole_set = said_of_every(q)  # "if both doors are closed": a condition on the set, not a state of it
        other = any(x in lx.OTHER_WORDS for x in cond.subject_words)  # "if the other door is open": not this one
        same = [d for d in orders if not cond.every and (cond.pronoun or q.head == d.head and set(q.modifiers)
                <= set(d.modifiers) and q.plural == d.plural and not q.some and not whole_set and not other)]
        need = cond.needed_state if cond.checkable else None
        if same and need is not None:  # "close the drawer if it is open": the open drawer
            for d in same:
                d.attributes.append(need)
            orders = [d for d in orders if d not in same]  # "…, close it and turn the knob": the knob is gated
            if not orders or cond.pronoun:
                continue
        _append_asked(directives, relations, asked, stage)  # "is the drawer closed?", at the stage's start
        if same_part is not None:
            q.refers_to = same_part
        if other:  # the other part of the kind than the orders'
            q.exclude = [d.id for d in orders if d.head == q.head]
        _gate(orders, q, not cond.holds_when if not none else cond.holds_when)
    return DirectiveGraph(command, directives, relations)


def _name_as(q: Directive, o: Directive) -> None:
    """The question ``q`` names the order ``o``'s part ("it", "they" of the condition)."""
    q.text, q.head, q.modifiers, q.ordinal, q.owner = o.text, o.head, list(o.modifiers), o.ordinal, o.owner
    q.confidence = o.confidence


def _append_asked(directives: list[Directive], relations: list, asked: DirectiveGraph, stage: int) -> None:
    """Append the question graph ``asked`` to the command's directives and relations (ids moved past
    them), asked at the start of ``stage``."""
    offset = len(directives)
    for d in asked.directives:
        d.id += offset
        d.stage = stage
        d.refers_to = None if d.refers_to is None else d.refers_to + offset
        d.exclude = [x + offset for x in d.exclude]
        directives.append(d)
    relations += [replace(r, source=r.source + offset, target=r.target + offset) for r in asked.relations]


def _gate(orders: list[Directive], q: Directive, unless: bool) -> None:
    """Gate ``orders`` on the question ``q``; an order with a condition already keeps it too (both
    must hold: the earlier one is asked by this one)."""
    for d in orders:
        if d.condition is not None and q.condition is None:
            q.condition, q.unless = d.condition, d.unless
        d.condition, d.unless = q.id, unless


def _gate_on_each(directives: list[Directive], relations: list, asked: DirectiveGraph, questions: list[Directive],
                  orders: list[Directive], stage: int, cond: Condition) -> None:
    """A condition on coordinated subjects ("if the drawer and the left door are closed"): each subject
    asked at the start of the orders' stage, the orders gated on all of them (never narrowed). Negated
    ("unless the left and middle doors are open", "if … are not open"), any one of them in the state
    stops the order, as "unless the doors are open" does."""
    _append_asked(directives, relations, asked, stage)
    for q in questions:
        if not cond.checkable:
            q.complement = cond.state
        if q.head != GENERIC_HEAD and q.text.split()[-1:] != [q.head] and not q.plural:
            q.text = " ".join(["the", *q.modifiers, q.head])  # "the left" of "the left and middle doors"
        _gate(orders, q, not cond.holds_when)


_ANY_OF = (("at", "least", "one", "of"), ("at", "least", "one"), ("none", "of"), ("one", "of"), ("some", "of"),
           ("no",), ("some",), ("one",))
"""Openings of a condition's subject that mean any one part ("if some door is open", "if at least one of
the doors is open", "if one door is open"), or none ("if no door is open", "if none of the doors are open")."""


def _as_any(subject: str) -> tuple[str, bool]:
    """The subject said with "any" where it means any one part of the kind, and whether it said none
    ("no door": the condition holds when no door is in the state, as "unless any door is")."""
    words = subject.split()
    low = [x.lower() for x in words]
    for lead in _ANY_OF:
        if tuple(low[:len(lead)]) == lead and len(words) > len(lead):
            of = " of" if lead[-1] == "of" else ""
            return "any" + of + " " + " ".join(words[len(lead):]), lead[0] in ("no", "none")
    return subject, False


_EVERY = frozenset({"all", "both", "every", "each"})


def said_of_every(q: Directive) -> bool:
    """Whether a condition's subject names the whole set with "all" / "both" / "every" / "each" or a
    count ("if both doors are closed", "unless all the doors are open"): a condition on every member,
    not a state that narrows an order on the same parts ("close the doors if the doors are open": the
    open ones), and not "none of them" when negated."""
    return q.count is not None or q.text.split(" ", 1)[0].lower() in _EVERY


def _take_subject(d: Directive, q: Directive) -> None:
    """The order's pronoun names the condition's subject ("if the drawer is open, close it")."""
    d.refers_to = None
    d.text, d.head, d.modifiers, d.ordinal, d.owner = q.text, q.head, list(q.modifiers), q.ordinal, q.owner
    d.plural, d.count, d.frame, d.attributes = q.plural, q.count, q.frame, list(q.attributes)
    d.confidence = max(d.confidence, q.confidence)  # "it" has its antecedent now


def _unknown_state(toks: Tokens, k: int) -> bool:
    """A word at k that says a state no joint's position tells ("empty", "locked", "stuck", "full"): an
    adjective or an unknown word, not a noun, a place or a number."""
    tag = toks.tags[k]
    return toks.words[k].isalpha() and not tag & (lx.NOUN | lx.MOD | lx.ORD | lx.DIGIT | lx.NUMW | lx.PREP) and (
        tag == 0 or bool(tag & lx.ATTR))


def unknown_state_question(toks: Tokens) -> tuple[str, str] | None:
    """(subject, state) of a question about a state no joint tells ("is the drawer empty?", "are the
    doors locked?"), or None."""
    w = toks.words
    n = len(w)
    if not w or w[0] not in ("is", "are"):
        return None
    while n and w[n - 1] in ("?", ".", "!"):
        n -= 1
    if n < 3 or w[n - 1] in _STATES or not _unknown_state(toks, n - 1):
        return None
    if any(x in _AFTER or x in _COPULAS for x in w[1:n - 1]) or n - 2 > 6:
        return None
    return toks.text[toks.starts[1]:toks.ends[n - 2]], w[n - 1]


def state_question(command: str, subject: str, state: str, parse: Callable[[str], DirectiveGraph]) -> DirectiveGraph:
    """The graph of a question about ``subject``'s ``state`` ("is the drawer empty?"): its directives ask,
    with the state said as their complement."""
    known = state in _STATES
    asked = parse(f"is {subject} {state if known else 'open'}")
    for d in asked.directives:
        if d.asks and not known:
            d.complement = state
    return DirectiveGraph(command, asked.directives, asked.relations)


def _cut(command: str, conds: list[Condition]) -> tuple[str, list[int]]:
    """The command without its conditions, and where each was in the text that is left."""
    parts, at, pos = [], [], 0
    for c in conds:
        parts.append(command[pos:c.start])
        at.append(sum(len(p) for p in parts))
        pos = c.end
    parts.append(command[pos:])
    return "".join(parts), at


def _stages_in(text: str, parse: Callable[[str], DirectiveGraph]) -> int:
    """How many stages the words before a condition make (0 for none: "if …" first)."""
    if not any(ch.isalnum() for ch in text):
        return 0
    try:
        g = parse(text)
    except ParseError:
        return 0
    return max((d.stage for d in g.directives if d.actionable), default=0)
