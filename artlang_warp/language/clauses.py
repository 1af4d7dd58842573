"""Clauses: splitting a command into stage-ordered clauses, and reading one clause.

A clause is one verb with its objects ("open the left door and the top drawer halfway"). Clauses
joined by "and" share a stage; "then", "after that", "first ... then ...", a comma before a new verb
or a sentence break start the next one; "A after B" and "before B, A" reorder.
"""

from __future__ import annotations

import math

from . import lexicon as lx
from .graph import Frame
from .clause_marks import (DURATION_PRE, SET_PLACES, bare_all, bare_count, but_excepts, index_range, negated_place,
                           note_order)
from .numbers import UNITS, parse_number
from .phrases import Amount, NounPhrase, PhraseReader
from .tokens import Tokens

__all__ = ["Clause", "split_clauses", "read_clause", "take_back", "correction_end", "in_unit_of"]

MOTION_VERBS = frozenset({"turn", "push", "pull", "move", "lift", "lower", "flip", "pop", "light", "unknown"})
"""Verb classes after which "left"/"to the left" is a direction of motion rather than a modifier."""
_ACTION_PARTS = frozenset({"open", "close", "ajar", "on", "off", "back"})
_SIDE_TO_DIRECTION = {"left": "left", "right": "right", "top": "up", "bottom": "down", "front": "out",
                      "back": "in"}  # fmt: skip
_ORDINAL_SEQ = frozenset({"next", "second", "third", "fourth"})
_NOT_BOUNDARY_LIGHT = frozenset({"like", "have", "want", "need", "go", "place"})
_SIMUL_FIRST = lx.SIMUL_PHRASES.first_words() - {"and"}
_FILLER_FIRST = lx.FILLER_PHRASES.first_words()


class Clause:
    """One clause: its verb, particles, amounts and noun phrases, and its stage key."""

    __slots__ = ("a", "b", "key", "verb", "lemma", "verb_words", "action_part", "direction", "dir_frame",
                 "pre_amount", "nps", "frame", "neg", "stray", "typos", "in_turn", "corrects", "asks",
                 "how")  # fmt: skip

    def __init__(self, a: int, b: int, key: float) -> None:
        self.a, self.b, self.key = a, b, key
        self.verb: str | None = None
        """Verb class (see ``lexicon._VERB_LEMMAS``), "unknown" for an unknown verb, None if none."""
        self.lemma: str | None = None
        self.verb_words: list[str] = []
        self.action_part: str | None = None
        self.direction: str | None = None
        self.dir_frame = None
        self.pre_amount: Amount | None = None
        self.nps: list[NounPhrase] = []
        self.frame = None
        self.neg = False
        self.stray = 0
        self.typos = 0
        self.in_turn: str | None = None
        """"One by one", "from left to right": the order its plurals move in, one part after another
        (``Directive.in_turn``); None when they move together."""
        self.corrects = False
        """Said after "no," / "wait, make that" / "sorry, I mean": it takes back the clause before it
        (``take_back``)."""
        self.asks = False
        """Opens with "is" / "are" ("is the left door open?"): with no verb, a question about a state."""
        self.how = False
        """Asks how far a part stands ("how far is the door open?"): its state alone, not yes or no."""


def is_filler(toks: Tokens, i: int, n: int) -> bool:
    """Whether token i is politeness or address ("please", "can you", "robot,"), not a noun."""
    g = toks.tags
    tag = g[i]
    if not tag & lx.FILL or tag & (lx.VERB | lx.NEG):
        return False
    return not tag & lx.NOUN or i + 1 >= n or bool(g[i + 1] & (lx.FILL | lx.VERB | lx.PUNCT))


def _skip_fill(toks: Tokens, i: int, n: int) -> int:
    w = toks.words
    while i < n and (is_filler(toks, i, n) or w[i] == "to"):
        i += 1
    return i


def looks_like_verb(toks: Tokens, i: int, n: int) -> bool:
    """Whether token i reads as a verb starting a new clause ("and lower the lid", not "lower drawer")."""
    w, g = toks.words, toks.tags
    tag = g[i]
    if not tag & lx.VERB or w[i] in _NOT_BOUNDARY_LIGHT:
        return False
    if not (tag & (lx.NOUN | lx.MOD) or w[i] in lx.ATTRIBUTES):
        return True
    j = i + 1
    if j >= n:
        return True
    if tag & lx.MOD and w[j] in lx.MODIFIERS:  # "… and lower right doors": side words before a noun
        k = j
        while k < n and w[k] in lx.MODIFIERS:
            k += 1
        if k < n and g[k] & lx.NOUN:
            return False
    return bool(g[j] & (lx.DET | lx.PRON | lx.QUANT | lx.PART | lx.DIGIT | lx.AMT)) and not g[j] & lx.NOUN


_COPULAS = lx.COPULAS | {"gets", "get", "becomes", "become"}
"""Verbs that link a part to its state in "after the drawer is closed", "once the lid gets lifted"."""


def _state_clause(toks: Tokens, i: int, n: int) -> bool:
    """Whether tokens from i read as "<noun phrase> is <state>" ("after the drawer is closed", "while
    the lid is open"): a clause whose part ends in that state, as if it had said "after closing the
    drawer"."""
    w, g = toks.words, toks.tags
    k = i
    while k < n and k < i + 8 and not g[k] & (lx.PUNCT | lx.SEQ) and w[k] not in _COPULAS:
        k += 1
    if k == i or k >= n or w[k] not in _COPULAS:
        return False
    k += 1
    while k < n and w[k] in ("fully", "completely", "all", "the", "way", "now", "still"):
        k += 1
    return k < n and (w[k] in lx.STATE_ATTRIBUTES or bool(g[k] & lx.PARTICIPLE))


_INTERJECTIONS = frozenset({"no", "nope", "nah", "wait", "oops", "whoops", "sorry", "actually", "correction"})
"""Correction markers that take back what was said only when a comma follows them (or another marker,
or for all but "wait" a determiner): "no, the right door", "wait, make that 60"; not "wait 2 seconds"."""
_NOT_AFTER_NO = frozenset({"more", "less", "further", "farther", "longer", "later", "sooner", "matter", "way"})
_BREAKS = frozenset({",", ".", ";", "!", "?", ":"})
_CORRECTION_FIRST = frozenset(lx.CORRECTION_PHRASES.first_words())


def correction_end(toks: Tokens, i: int, n: int) -> int | None:
    """Where the correction markers starting at token i end ("no , wait , make that" → the index of
    "60"), or None when no correction starts there."""
    w, g = toks.words, toks.tags
    j, said = i, 0
    while j < n:
        if w[j] in _BREAKS and said:
            j += 1
            continue
        m = lx.CORRECTION_PHRASES.match(w, j, n)
        if m is None:
            break
        one = m[1] == j + 1 and w[j] in _INTERJECTIONS
        nxt = m[1]
        if one:
            follows = nxt < n and (w[nxt] == "," or lx.CORRECTION_PHRASES.match(w, nxt, n) is not None
                                   or (w[j] != "wait" and g[nxt] & (lx.DET | lx.DIGIT | lx.NUMW | lx.VERB)))
            if not follows or (w[j] in ("no", "nope", "nah") and nxt < n and w[nxt] in _NOT_AFTER_NO):
                break
            if w[j] == "wait" and _pause(w, nxt, n):
                break  # "open the door, wait, then close it": a pause between two orders
        j, said = nxt, said + 1
    while said and j < n and w[j] in _BREAKS:
        j += 1
    return j if said and j < n else None


_THEN = frozenset({"then", "and", "before", "after", "afterwards", "next", "finally", "now"})


def _pause(w: list[str], k: int, n: int) -> bool:
    """Whether "wait" before token k is a pause in a sequence ("wait, then close it", "wait, and
    close it"): an order follows after the break. "Wait, the right door" takes back what was said."""
    while k < n and w[k] in _BREAKS:
        k += 1
    return k < n and w[k] in _THEN


def _short_of_the_end(reader: PhraseReader, i: int, b: int) -> tuple[Amount, int] | None:
    """"(but) not all the way", "(but) not fully / completely" at i: a partial amount (the vague
    "partial" fraction) and the index after it; None elsewhere."""
    w = reader.w
    k = i + 1 if w[i] == "but" else i
    if k + 1 >= b or w[k] != "not":
        return None
    m = lx.ENDPOINT_PHRASES.match(w, k + 1, b)
    if m is None or w[k + 1] in ("open", "opened", "closed", "shut"):  # "but not open": a state
        return None
    amt = Amount("fraction", reader.vague["partial"], "fraction")
    amt.vague = True
    return amt, m[1]


def _amount_before_verb(reader: PhraseReader, a: int, i: int) -> bool:
    """Whether the words from the clause start ``a`` (past fillers) up to the verb at ``i`` are one
    amount ("fully extend", "slightly raise"), which the clause's preamble reads as its amount."""
    k = _skip_fill(reader.t, a, i)
    got = reader.amount(k, i) if k < i else None
    return got is not None and got[1] == i


def _unit_of_amount(reader: PhraseReader, a: int, i: int) -> bool:
    """Whether verb i is the unit of an amount said just before it ("a half turn clockwise", "one full
    turn to the left"), not a new clause's verb."""
    n = len(reader.w)
    for k in range(max(a, i - 3), i):
        got = reader.amount(k, n)
        if got is not None and got[1] > i:
            return True
    return False


_ASKING = frozenset({"is", "are", "was", "were"})
_WHICH = frozenset({"which", "what"})
_IS = frozenset({"is", "are", "'s", "s"})
"""The copula after a question word, written out or contracted ("what's open")."""
"""Question words that, with a copula after them, ask about parts ("which door is open?")."""


def split_clauses(reader: PhraseReader) -> list[Clause]:
    """Cut the token list into clauses and give each a stage key (a float; ranks become stages)."""
    toks = reader.t
    w, g = toks.words, toks.tags
    n = len(w)
    out: list[Clause] = []
    a = 0
    key = max_key = 0.0
    content = False
    pending: str | None = None  # a clause-initial subordinator's effect on the next main clause
    light_clause: bool | None = None  # whether the current clause's verb is a light verb ("leave")
    verb_at = -2  # index of the current clause's first verb
    sub_key = 0.0
    i = 0
    orders: list[tuple[int, tuple]] = []  # filler phrases met: their order phrases go to their clauses below

    fixing = False  # the next clause takes back the one before it

    def close(end: int, kind: str, start: int) -> None:
        nonlocal a, key, max_key, content, pending, light_clause, fixing
        if content:
            out.append(Clause(a, end, key))
            out[-1].corrects, fixing = fixing, False
        if kind == "fix":  # "..., no, the right door": the same stage, said again
            fixing = bool(out)
            if out:
                key = out[-1].key
            a, content, light_clause = start, False, None
            return
        if content and pending is not None and kind in ("seq", "same", "comma"):
            kind = {"before": "pre", "after": "seq", "while": "same"}[pending]
            pending = None
        elif kind == "comma":
            kind = "seq"
        light_clause = None
        if kind == "seq":
            key = max_key + 1.0
        elif kind == "pre":  # main clause of "before B, A": A runs before B
            key = sub_key - 0.5
        elif kind == "earlier":  # "A after B": B runs before A
            key = key - 0.5
        elif kind == "later":
            key = max_key + 1.0
        elif kind == "first":  # "open the door, but first close the drawer": before everything so far
            key = min((cl.key for cl in out), default=key) - 1.0
        max_key = max(max_key, key)
        a = start
        content = False

    lead = correction_end(toks, 0, n) if n else None
    if lead is not None:  # "No, open the right door", "Actually, close it": nothing to take back
        i = a = lead
    while i < n:
        tok, tag = w[i], g[i]
        if (content and (tok in _BREAKS or tag & lx.NEG or tok in _CORRECTION_FIRST)) or \
                (not content and out and i == a):
            end = correction_end(toks, i + 1 if tok in _BREAKS else i, n)
            if end is not None:  # "open the left door, no, the right door"
                close(i, "fix", end)
                i = end
                continue
        if tok in _FILLER_FIRST:  # "go ahead and open": the "and" is part of the filler
            m = lx.FILLER_PHRASES.match(w, i, n)
            if m is not None:
                orders.append((i, m))
                i = m[1]
                continue
        if tag & lx.PUNCT and tok in ".;!?:":
            close(i, "seq", i + 1)
            i += 1
            continue
        if tok == "to" and content and i + 1 < n and g[i + 1] & lx.VERB and 0 <= verb_at < i and \
                lx.VERBS[w[verb_at]][1] == "use" and lx.VERBS[w[i + 1]][0] != "light":
            close(i, "same", i + 1)  # "use the handle to open the door": the purpose is the order
            i += 1
            continue
        if tag & lx.SEQ:
            m = lx.SEQ_PHRASES.match(w, i, n)
            if m is not None:
                word = w[i + 1] if tok == "and" and i + 1 < n else tok
                ok = True
                if word in lx.CLAUSE_ONLY_SEQ:
                    ok = not content or (i > 0 and w[i - 1] in (",", "and")) or tok == "and"
                    if ok and word in _ORDINAL_SEQ:
                        j = m[1]
                        k = _skip_fill(toks, j, n)
                        ok = j >= n or w[j] == "," or (k < n and looks_like_verb(toks, k, n))
                        if word == "next" and j < n and w[j] == "to":
                            ok = False
                if ok:
                    close(i, "seq", m[1])
                    i = m[1]
                    continue
            m = lx.FIRST_PHRASES.match(w, i, n)
            if m is not None:
                j = m[1]
                after = _skip_fill(toks, j, n)
                verb_next = j >= n or w[j] == "," or (after < n and g[after] & (lx.VERB | lx.NEG))
                if not content and verb_next:
                    a = j + 1 if j < n and w[j] == "," else j
                    if out and (w[i - 1] == "but" or m[0] == "before"):  # "... . But first, close the drawer"
                        key = min(cl.key for cl in out) - 1.0
                    i = a
                    continue
                ordinal = i > 0 and bool(g[i - 1] & lx.DET)  # "the first and third drawers"
                if content and not ordinal and (j >= n or w[j] in (",", ".", ";", "then", "and")) \
                        and m[0] != "before" and w[i - 1] not in ("but", ",", "and"):
                    close(i, "keep", j)  # "open the door first, then ..."
                    i = j
                    continue
                if content and not ordinal and verb_next:  # "open the door, but first close the drawer"
                    close(i, "first", j + 1 if j < n and w[j] == "," else j)
                    i = j + 1 if j < n and w[j] == "," else j
                    continue
            m = lx.SUB_PHRASES.match(w, i, n)
            if m is not None:
                kind, j = m
                after = _skip_fill(toks, j, n)
                verb_next = after < n and (bool(g[after] & lx.VERB) or _state_clause(toks, after, n))
                if kind == "while" and not verb_next:
                    m = None
                elif not content and (verb_next or kind != "while"):
                    # Clause-initial subordinate: "before opening the door, close the drawer".
                    a = j
                    if kind == "before":
                        key = max_key + 1.0
                        max_key = key
                        sub_key = key
                    pending = kind
                    i = j
                    continue
                elif content and verb_next:
                    close(i, {"before": "later", "after": "earlier", "while": "same"}[kind], j)  # type: ignore[index]
                    i = j
                    continue
        if tag & lx.CONJ or tok == ",":
            m = lx.SIMUL_PHRASES.match(w, i, n) if tok == "and" else None
            if m is not None:
                close(i, "same", m[1])
                i = m[1]
                continue
            j = _skip_fill(toks, i + 1, n)
            while j < n and (g[j] & lx.NEG or w[j] == "'t"):
                j += 1
            if content and _does_the_same(w, i + 1, n):
                close(i, "comma" if tok == "," else "same", i + 1)  # "open the left door and do the same to the right one"
                i += 1
                continue
            if j < n and content:
                if g[j] & lx.SEQ and (lx.SEQ_PHRASES.match(w, j, n) or lx.FIRST_PHRASES.match(w, j, n)):
                    i += 1  # the marker itself closes the clause
                    continue
                if looks_like_verb(toks, j, n):
                    close(i, "comma" if tok == "," else "same", i + 1)
                    i += 1
                    continue
        if tok in _SIMUL_FIRST:
            m = lx.SIMUL_PHRASES.match(w, i, n)
            if m is not None:
                close(i, "same", m[1])
                i = m[1]
                continue
        if content and tag & lx.VERB and i > a and i - 1 != verb_at and i + 1 < n and looks_like_verb(toks, i, n) \
                and not _amount_before_verb(reader, a, i):
            # A verb right after a finished object starts a new clause even without "and" (not after
            # an amount said first: "fully extend the drawer").
            prev = g[i - 1]
            ends_phrase = prev == 0 or prev & (lx.NOUN | lx.PART | lx.DIGIT | lx.UNIT | lx.PRON | lx.AMT)
            if ends_phrase and not prev & (lx.DET | lx.QUANT) and not tag & lx.NOUN \
                    and not _unit_of_amount(reader, a, i):  # "a half turn clockwise": the amount's unit
                if g[i + 1] & (lx.DET | lx.PRON | lx.QUANT | lx.PART) and (
                    not tag & lx.PART or light_clause is False and reader.amount(i + 1, n) is None
                ):  # "leave the door open", "crack the window open a bit": complements, not verbs
                    close(i, "same", i)
                    light_clause = None
        if tag & lx.VERB and light_clause is None:
            light_clause = lx.VERBS[tok][0] == "light"
            verb_at = i
        if not (tag & (lx.FILL | lx.PUNCT | lx.CONJ)) or tag & (lx.VERB | lx.NOUN):
            content = True
        i += 1
    close(n, "keep", n)
    # An order phrase ("one by one") is its clause's; one said apart ("open the drawers, one at a time")
    # belongs to the clause before it.
    for at, m in orders:
        host = next((cl for cl in out if cl.a <= at < cl.b), None) or next(
            (cl for cl in reversed(out) if cl.b <= at), out[0] if out else None)
        if host is not None:
            note_order(host, w, at, m)
    return out


_HOW_WORDS = frozenset({"far", "much", "wide", "open", "high", "long"})
_HAVE = frozenset({"does", "do", "did", "has", "have"})
_WHAT_WORDS = frozenset({"angle", "position", "state", "setting"})


def _how_question(w: list[str], i: int, b: int) -> int | None:
    """Where the copula of a question about how far a part stands starts ("how far (open) is", "how
    much is", "how open is", "what angle is", "what position are"), where the parts of "how many
    drawers are there?" start, or None."""
    if i + 2 < b and w[i] == "how" and w[i + 1] == "many":
        return i + 2  # "how many drawers are there?": each of them, where it stands
    if i + 2 < b and w[i] == "how" and w[i + 1] in _HOW_WORDS:
        k = i + 2
        if k < b and w[k] in ("open", "out", "up"):
            k += 1
        return k if k < b and w[k] in _ASKING else None
    if i + 2 < b and w[i] == "what" and w[i + 1] in _WHAT_WORDS and w[i + 2] in _ASKING:
        return i + 2
    return None


def read_clause(reader: PhraseReader, cl: Clause) -> None:
    """Fill a clause from its tokens: verb and particles, then the body of phrases and amounts."""
    toks = reader.t
    w, g = toks.words, toks.tags
    i, b = cl.a, cl.b
    cl.typos = sum(toks.typos[cl.a : cl.b])
    cl.asks = i < b and w[i] in _ASKING
    k = _how_question(w, i, b)
    if k is not None:  # "how far is the door open?", "what angle is the lid at?": its state, asked
        cl.asks = cl.how = True
        if w[i:i + 2] == ["how", "many"]:  # "how many doors does the dresser have?": the doors, of the object
            b = cl.b = next((j for j in range(k + 1, b) if w[j] in _HAVE), b)
        i = k
    # "which drawers are open?": asked about every one of them, not an order
    which = k is None and i + 1 < b and w[i] in _WHICH and (reader.np_cont(i + 1, b) or w[i + 1] in _IS) \
        and any(t in lx.COPULAS or t in _IS for t in w[i + 1 : b])  # "which door is open?", "what's open?"
    cl.asks = cl.asks or which
    # Preamble: politeness, negation, pre-verb amounts ("fully open"), the verb and its particles.
    while i < b:
        tok, tag = w[i], g[i]
        if tag & lx.NEG:
            m = lx.NEG_PHRASES.match(w, i, b)
            if m is not None or tok in lx.NEG_WORDS:
                cl.neg = True
                i = m[1] if m is not None else i + 1
                continue
        if tok == "," or tok == "and" and not cl.verb:
            i += 1
            continue
        if not cl.verb and _does_the_same(w, i, b):
            i += 3  # "(and) do the same (thing) to / with / for the right door": the last order again, there
            if i < b and w[i] in ("thing", "again"):
                i += 1
            if i < b and w[i] in ("to", "with", "for", "on"):
                i += 1
            if cl.pre_amount is None:
                cl.pre_amount = Amount("same")
            continue
        if tok in _FILLER_FIRST:
            m = lx.FILLER_PHRASES.match(w, i, b)
            if m is not None:
                i = m[1]
                continue
        if tag & lx.FILL and (not tag & lx.NOUN or i + 1 >= b or g[i + 1] & (lx.FILL | lx.VERB | lx.PUNCT)):
            if not tag & lx.VERB or (_skip_fill(toks, i + 1, b) < b and g[_skip_fill(toks, i + 1, b)] & lx.VERB):
                i += 1
                continue
        if tok in _MODALS and i == cl.a and i + 1 < b and g[i + 1] & lx.DET and "be" in w[i + 2 : b]:
            i += 1  # "can the drawer be opened?": a request, not a can
            continue
        if tok == "to" and i + 1 < b and g[i + 1] & lx.VERB:
            i += 1
            continue
        if tag & (lx.VERB | lx.PARTICIPLE) and _verb_reading(reader, i, b):
            cls, lemma = lx.VERBS.get(tok) or lx.PARTICIPLES[tok]  # "pulled the drawer out", "turnd" → "turned"
            j = i + 1
            if cls == "light":
                k = _skip_fill(toks, j, b)
                if k < b and g[k] & lx.VERB and lx.VERBS[w[k]][0] != "light" and _verb_reading(reader, k, b):
                    i = k
                    continue
            cl.verb, cl.lemma = cls, lemma
            cl.verb_words = [lemma]
            i = j
            while i < b and w[i] in lx.PARTICLES and reader.amount(i, b) is None:
                if not _particle_after_verb(reader, i, b):
                    break
                cl.verb_words.append(w[i])
                if not (cls in ("open", "close") and w[i] in ("up", "down")):  # "open up" is idiom
                    _set_particle(cl, lx.PARTICLES[w[i]])
                i += 1
            break
        if tag & (lx.AMT | lx.MARK) and cl.pre_amount is None:
            got = reader.amount(i, b)
            if got is not None:
                cl.pre_amount, i = got
                continue
        if tag in (0, lx.ATTR) and tok.isalpha() and i + 1 < b and g[i + 1] & (lx.DET | lx.PRON | lx.QUANT):
            # an unknown word, or an attribute that cannot start a noun phrase: "flush the toilet"
            cl.verb, cl.lemma = "unknown", tok[:-3] if tok.endswith("ing") and len(tok) > 5 else tok
            cl.verb_words = [cl.lemma]
            i += 1
            break
        break
    _read_body(reader, cl, i)
    if which and not cl.nps:  # "what is open?": about everything; "open" the state asked, not an order
        everything = NounPhrase(cl.a)
        everything.quant, everything.head_plural, everything.end = "everything", True, cl.a + 1
        cl.nps.append(everything)
        cl.verb_words = []
    if cl.asks:
        for np in cl.nps:  # "which door is open?", "is any drawer open?", "is anything open?": each one is answered
            if which and not np.neg and np.pron is None:
                np.head_plural = True
            if np.quant == "any":
                np.quant = "all"
            elif np.quant is None and not np.head and w[np.start] in ("anything", "something"):
                np.quant, np.head_plural = "everything", True
    if cl.lemma == "give":
        _give(reader, cl)


def _give(reader: PhraseReader, cl: Clause) -> None:
    """"give the knob a quarter turn", "give the drawer a pull": the action is the noun's verb."""
    w = reader.w
    for k in range(cl.a, cl.b):
        entry = lx.VERBS.get(w[k])
        if entry is not None and entry[0] != "light":
            cl.verb, cl.lemma = entry
            cl.verb_words = ["give", w[k]]
            kept = [np for np in cl.nps if not np.start <= k <= np.end]
            if len(kept) < len(cl.nps):
                cl.stray = max(0, cl.stray - 1)
            cl.nps = kept
            return


def _verb_reading(reader: PhraseReader, i: int, b: int) -> bool:
    """A verb/noun or verb/modifier homograph is a verb only before its object, not before a noun."""
    g = reader.g
    tag = g[i]
    if not tag & (lx.NOUN | lx.MOD):
        return True
    j = i + 1
    if j >= b:
        return not tag & lx.NOUN
    return not (g[j] & lx.NOUN and not g[j] & lx.MOD) and not (g[j] == 0 and lx.is_word(reader.w[j]))


def _particle_after_verb(reader: PhraseReader, i: int, b: int) -> bool:
    # "turn left knob": a modifier of what follows, not a particle.
    return not (reader.w[i] in ("left", "right", "back", "close") and reader.np_cont(i + 1, b))


def _set_particle(target: NounPhrase | Clause, code: str, frame: Frame | None = None) -> None:
    """Record a particle on a noun phrase or the clause: an action complement or a direction."""
    if code in _ACTION_PARTS:
        if target.action_part is None:
            target.action_part = code
        return
    if target.direction is None:
        target.direction = code
        if frame is not None:
            target.dir_frame = frame


def _contrast_at(w: list[str], i: int, b: int) -> bool:
    """ ", just / only …" or "but (just / only) …" after a negated object: the part that is meant."""
    if w[i] in ("just", "only") and i > 0 and w[i - 1] == ",":
        return True
    return w[i] == "but" and i + 1 < b and w[i + 1] != "not" and (w[i + 1] in ("just", "only", "the", "rather")
                                                               or w[i + 1] in ("this", "that"))


def _does_the_same(w: list[str], i: int, n: int) -> bool:
    """"do the same" at i: the last order again ("and do the same to the right door")."""
    return i + 2 < n and w[i] == "do" and w[i + 1] == "the" and w[i + 2] == "same"


_MODALS = frozenset({"can", "could", "would", "will", "should", "may", "might", "must", "shall"})
_ROTATIONS = frozenset({"clockwise", "cw", "counterclockwise", "anticlockwise", "ccw", "widdershins"})


def _side_as(cl: Clause, nps: list[NounPhrase], side: str, frame: Frame | None) -> None:
    """A side after the object: a direction for motion verbs ("slide it left"), else a modifier."""
    if cl.verb in MOTION_VERBS or cl.verb is None and not nps or side not in _SIDE_TO_DIRECTION:
        targets = nps or [cl]
        for t in targets:
            _set_particle(t, _SIDE_TO_DIRECTION.get(side, side), frame)
        return
    for np in nps:
        np.mods.append(side)
        if frame is not None and np.frame is None:
            np.frame = frame


def _read_body(reader: PhraseReader, cl: Clause, i: int) -> None:
    toks = reader.t
    w, g = toks.words, toks.tags
    b = cl.b
    open_nps: list[NounPhrase] = []
    post_seen = False
    neg_next = except_next = disj = False
    contrast = False  # "don't close the left door, just the right one": what follows is done

    def take(np: NounPhrase) -> None:  # a phrase of this clause, open to the words after it
        open_nps.append(np)
        cl.nps.append(np)

    while i < b:
        tok, tag = w[i], g[i]
        m = reader.before_at(i, b)
        if m is not None and not reader.np_cont(m[1], b):  # "put it back where it was": where it stood at first
            before = Amount("pose", None, "before")
            before.rel = False
            if open_nps and open_nps[-1].amount is None:
                open_nps[-1].amount = before
            elif cl.pre_amount is None:
                cl.pre_amount = before
            i = m[1]
            continue
        if tok in ("each", "apiece") and open_nps and open_nps[-1].plural and (
                i + 1 >= b or w[i + 1] in _BREAKS or w[i + 1] in ("and", "then")):
            i += 1  # "open the doors 45 degrees each": the amount is each one's
            continue
        counted = bare_count(w, i, b, g if open_nps and not open_nps[-1].head else None) \
            if except_next and open_nps else None
        span = index_range(reader, open_nps, i, b)
        if span is not None:  # "drawers 2 through 4": drawers 3 and 4 too
            more, i = span
            for np in more:
                np.neg, np.disjunct = neg_next or cl.neg and not contrast, disj
                take(np)
            continue
        placed = negated_place(reader, open_nps, i, b) if except_next else None
        if placed is not None:  # "the doors that are not on the left": the ones there are left out
            np, i = placed
            np.neg, np.except_, np.disjunct = True, True, disj
            neg_next = except_next = False
            take(np)
            continue
        if counted is not None:  # "all the doors but one": one of them, not said which
            if counted[2] is not None and bare_all(open_nps[-1]):  # "all but one door": all the doors
                open_nps[-1].head, open_nps[-1].head_plural = [lx.singular(counted[2])[0]], True
            np = NounPhrase(i)
            np.one, np.count, np.end = True, counted[0], counted[1]
            if counted[2] is not None:
                np.head = [lx.singular(counted[2])[0]]
            np.head_plural = counted[0] > 1
            np.neg, np.except_, np.disjunct = True, True, disj
            neg_next = except_next = False
            take(np)
            i = counted[1]
            continue
        short = _short_of_the_end(reader, i, b)
        if short is not None:  # "open the door but not all the way", "open it not fully": part of the way
            amt, i = short
            if open_nps and open_nps[-1].amount is None:
                open_nps[-1].amount = amt
            elif cl.pre_amount is None:
                cl.pre_amount = amt
            continue
        if cl.neg and open_nps and not contrast and _contrast_at(w, i, b):
            contrast = True  # "don't close the left door, just the right one"
            i += 2 if tok == "but" and i + 1 < b and w[i + 1] in ("just", "only") else 1
            continue
        if tag & lx.CONJ:
            m = lx.CONJ_PHRASES.match(w, i, b)
            if m is not None or tok in lx.CONJ_WORDS:
                if tok in ("or", "nor"):
                    disj = True
                    for np in open_nps:
                        np.disjunct = True
                if tok == "but" and open_nps and but_excepts(open_nps[-1], w, i, b, g):
                    neg_next = except_next = True  # "all doors but the left one": except
                    i += 1
                    continue
                if open_nps:
                    open_nps[-1].conj_after = True
                if tok == "but" and i + 1 < b and w[i + 1] == "not":
                    neg_next = except_next = True
                    i += 2
                    continue
                i = m[1] if m is not None else i + 1
                continue
        if tag & lx.NEG:
            m = lx.NEG_PHRASES.match(w, i, b)
            if m is not None or tok in lx.NEG_WORDS:
                neg_next = True
                except_next = except_next or tok in ("except", "excluding", "but", "other", "apart", "without") or (
                    tok == "not" and i >= 2 and w[i - 1] in lx.COPULAS and w[i - 2] in ("that", "which")) or (
                    tok in ("isn", "aren", "wasn", "weren") and i >= 1 and w[i - 1] in ("that", "which"))  # "that is not"
                k = m[1] if m is not None else i + 1
                if tok == "not" and open_nps and open_nps[-1].end == i and negated_place(reader, open_nps, k, b):
                    except_next = True  # "the drawers not on the left"
                i = k
                continue
        if tag & (lx.PREP | lx.MARK | lx.FILL) or tok in ("as", "relative", "facing", "from"):
            m = lx.FRAME_PHRASES.match(w, i, b)
            if m is not None:
                cl.frame = m[0]
                i = m[1]
                continue
            if tok == "from" and i + 4 < b and w[i + 1] == "the" and w[i + 3] == "'s" and w[i + 4] in lx.POV_WORDS:
                cl.frame = Frame.USER if w[i + 2] in ("user", "speaker") else Frame.OBJECT
                i += 5
                while i < b and w[i] in ("of", "view"):
                    i += 1
                continue
        if tag & (lx.PREP | lx.PART | lx.MARK) or tok in ("counter", "anti", "toward", "towards", "away"):
            m = lx.DIRECTION_PHRASES.match(w, i, b)
            if m is not None and not (m[1] < b and (w[m[1]] == "of" or reader.noun_follows(m[1], b))):
                side, frame = m[0]  # type: ignore[misc]
                if side == "$2":
                    side = w[i + 2]
                    side = {"rear": "back"}.get(side, side)
                if open_nps and cl.verb not in MOTION_VERBS and reader.beside_it(open_nps[-1], i, m[1]):
                    i = m[1]  # "then the one to its right": beside the part said last
                    continue
                _side_as(cl, open_nps, side, frame)
                post_seen = True
                i = m[1]
                continue
        if tag & (lx.DIGIT | lx.NUMW) or tok in DURATION_PRE:
            k = i + 1 if tok in DURATION_PRE else i
            got_n = parse_number(w, k, b) if k < b and g[k] & (lx.DIGIT | lx.NUMW) else None
            timer = bool(open_nps) and "timer" in open_nps[-1].head  # "set the timer for 5 minutes": a setting
            if got_n is not None and got_n[1] < b and w[got_n[1]] in lx.TIME_WORDS and not timer:
                i = got_n[1] + 1  # "wait 2 seconds", "slowly over 3 seconds": durations are not amounts
                continue
            if got_n is not None and timer and tok in DURATION_PRE:
                i += 1  # the amount is read from the number on
                continue
            last = open_nps[-1] if open_nps else None
            if last is not None and last.indexed and last.conj_after and tok not in DURATION_PRE:
                idx = reader.index_at(i, b)
                if idx is not None:  # "drawers 1 and 2": another index of the same head
                    np = NounPhrase(i)
                    np.head, np.ord_index, np.indexed, np.end = list(last.head), idx[0], True, idx[1]
                    last.head_plural = False
                    np.neg, np.disjunct = neg_next or cl.neg and not contrast, disj
                    take(np)
                    i = idx[1]
                    continue
        if tag & (lx.AMT | lx.MARK | lx.NUMW | lx.DIGIT | lx.UNIT) or tok == "on":  # "on medium": a setting
            got = reader.amount(i, b)
            if got is not None:
                if tok == "on" and cl.verb in ("turn", "flip"):
                    for t in open_nps or [cl]:  # "turn the burner on low": on, at that setting
                        _set_particle(t, "on")
                amt, i = got
                waiting = [np for np in open_nps if np.amount is None]
                listed = _amount_list(reader, amt, i, b, len(waiting)) if len(waiting) > 1 else None
                if listed is not None:  # "the left and right doors by 20 and 40 degrees (respectively)"
                    for np, one in zip(waiting, listed[0]):
                        np.amount = one
                    i = listed[1]
                elif open_nps:
                    for np in open_nps:
                        if np.amount is None:
                            np.amount = amt
                elif cl.pre_amount is None:
                    cl.pre_amount = amt
                post_seen = True
                continue
        if tok in _FILLER_FIRST and tag & lx.PART:
            m = lx.FILLER_PHRASES.match(w, i, b)
            if m is not None:  # "open the drawers in turn": how, not which way
                i = m[1]
                continue
        if tag & lx.PART and tok in lx.PARTICLES and _particle_after_object(reader, i, b):
            code = lx.PARTICLES[tok]
            excepted = [np for np in open_nps if np.except_ or np.except_and]
            if code in ("left", "right") and open_nps and cl.verb not in MOTION_VERBS and tok in _ROTATIONS:
                i += 1  # "open the left door 45 degrees clockwise": the way it swings, not which door
                continue
            if code in ("left", "right") and open_nps and cl.verb not in MOTION_VERBS:
                _side_as(cl, open_nps, code, None)
            elif excepted and open_nps[-1] in excepted:
                pass  # "open the drawers but the top one stays shut": the state of what is left out
            else:
                for t in open_nps or [cl]:
                    _set_particle(t, code)
            post_seen = True
            i += 1
            continue
        if tag & lx.PREP and open_nps:
            # A relation after an amount or particle still belongs to the last object.
            m = lx.RELATION_PHRASES.match(w, i, b)
            if m is not None and reader.np_start(m[1], b) and not reader.is_number_start(m[1], b):
                last = open_nps[-1]
                got_j = reader.landmarks(last, m[0], m[1], b, 0)  # type: ignore[arg-type]
                if got_j is not None:
                    i = got_j
                    continue
        if tok in _FILLER_FIRST:
            m = lx.FILLER_PHRASES.match(w, i, b)
            if m is not None:
                i = m[1]
                continue
        if tag & lx.PARTICIPLE and open_nps and cl.verb in (None, "light") and not reader.noun_follows(i + 1, b):
            cl.verb, cl.lemma = lx.PARTICIPLES[tok]  # "have the drawer pulled out", "I want the lid lifted"
            cl.verb_words = [] if cl.asks else [cl.lemma]  # "is the button pressed?" says a state, not an order
            i += 1
            continue
        if reader.np_start(i, b) or tag & (lx.ORD | lx.DIGIT | lx.NUMW):
            got = reader.noun_phrase(i, b)
            if got is not None:
                np, i = got
                np.neg = neg_next or cl.neg and not contrast
                np.except_ = except_next
                prev = open_nps[-1] if open_nps else None
                np.except_and = not except_next and prev is not None and prev.conj_after and (prev.except_ or prev.except_and)
                if (np.except_ or np.except_and) and len(np.head) == 1 and np.head[0] in np.mods \
                        and np.head[0] in SET_PLACES:
                    np.head = []  # "all drawers except the top and bottom": the bottom one of them, not a part
                np.disjunct = disj
                neg_next = except_next = False
                if post_seen:
                    open_nps = []
                    post_seen = False
                take(np)
                continue
        if tag & lx.VERB and cl.verb is None and not cl.nps:
            cl.verb, cl.lemma = lx.VERBS[tok]
            cl.verb_words = [cl.lemma]
            i += 1
            continue
        if tag & (lx.FILL | lx.PUNCT) or tok in lx.COPULAS or tok in ("that", "which", "so", "to"):
            m = lx.FILLER_PHRASES.match(w, i, b)
            i = m[1] if m is not None else i + 1
            continue
        cl.stray += 1
        i += 1


def _particle_after_object(reader: PhraseReader, i: int, b: int) -> bool:
    tok = reader.w[i]
    if tok in lx.ATTACH_WORDS and reader.np_start(i + 1, b) and not reader.amount_at(i + 1, b):
        return False  # "in the cabinet": a relation; "in a quarter of the way": a particle
    if tok in ("left", "right", "back", "open", "closed", "shut") and reader.np_cont(i + 1, b):
        return False
    return True


_BARE_UNITS = {"rad": ("rad", math.pi / 180.0), "m": ("m", 0.01)}
"""A bare number said to correct a metric amount takes its usual unit: degrees for an angle,
centimetres for a length ("45 degrees, wait, make that 60")."""


def take_back(reader: PhraseReader, clauses: list[Clause]) -> list[Clause]:
    """Apply corrections: a clause marked ``corrects`` replaces what it says again in the clause before
    it. With a verb of its own it replaces that clause ("open the door, no, close it"); with objects it
    replaces the objects, which keep the amount said for the first ("open the left door 45 degrees,
    no, the right one"); with only an amount it replaces the amount ("wait, make that 60": 60 in the
    unit said before)."""
    out: list[Clause] = []
    for cl in clauses:
        if not cl.corrects or not out:
            out.append(cl)
            continue
        prev = out[-1]
        new_amount = cl.pre_amount if cl.pre_amount is not None else next(
            (np.amount for np in cl.nps if np.amount is not None and np.pron == "implicit"), None)
        real = [np for np in cl.nps if np.pron != "implicit"]
        if cl.verb is not None or cl.action_part is not None:
            if not real or all(np.pron is not None for np in real):
                cl.nps = prev.nps  # "open the door, no, close it": the same door
            out[-1] = cl
        elif real:
            old = next((np.amount for np in reversed(prev.nps) if np.amount is not None), None)
            head = next((np.head for np in reversed(prev.nps) if np.head), [])
            for np in real:
                if np.amount is None:
                    np.amount = old
                if not np.head and np.pron is None:
                    np.head = list(head)  # "the top drawer, sorry, the bottom one": the bottom drawer
            prev.nps = real
        elif new_amount is not None:
            target = next((np for np in reversed(prev.nps) if np.amount is not None), None)
            old = target.amount if target is not None else prev.pre_amount
            amount = in_unit_of(new_amount, old)
            if amount.rel is None and old is not None:
                amount.rel = old.rel  # "turn the knob to 3, no, 4": to 4
            if target is not None:
                target.amount = amount
            else:
                prev.pre_amount = amount
    return out


def _amount_list(reader: PhraseReader, first: Amount, i: int, b: int, count: int) -> tuple[list[Amount], int] | None:
    """``count`` amounts said as a list after ``first`` (which ends at i): "20 and 40 degrees", "10,
    20 and 30 cm", one for each phrase before it, in order; a bare number takes the unit said last
    ("20 and 40 degrees": 20°). None unless exactly ``count`` amounts are listed."""
    w = reader.w
    amts, ends = [first], [i]
    while len(amts) < count and i + 1 < b and w[i] in (",", "and"):
        k = i + 1 + (w[i] == "," and i + 2 < b and w[i + 1] == "and")
        got = reader.amount(k, b) if k < b else None
        if got is None:
            return None
        amts.append(got[0])
        i = got[1]
        ends.append(i)
    if len(amts) != count or i + 1 < b and w[i] in (",", "and") and reader.amount(i + 1, b) is not None:
        return None
    unit_word = w[ends[-1] - 1]
    if amts[-1].kind == "metric" and unit_word in UNITS:
        unit, factor = UNITS[unit_word]
        for k, a in enumerate(amts):
            if a.bare and a.number is not None:
                amts[k] = Amount("metric", a.number * factor, unit)
                amts[k].rel = a.rel
    for a in amts[1:]:
        a.rel = first.rel if a.rel is None else a.rel  # "by 20 and 40 degrees": both steps
    if i < b and w[i] == "respectively":
        i += 1
    return amts, i


def in_unit_of(new: Amount, old: Amount | None) -> Amount:
    """A bare number said after a metric amount, in that amount's usual unit: a correction ("45
    degrees, wait, make that 60", relative as the old one was) or a further step ("30 degrees and then
    30 more", a step)."""
    if not new.bare or new.number is None or old is None or old.kind != "metric" or old.unit not in _BARE_UNITS:
        return new
    unit, factor = _BARE_UNITS[old.unit]
    amount = Amount("metric", new.number * factor, unit)
    amount.rel = old.rel if new.rel is None else new.rel
    return amount
