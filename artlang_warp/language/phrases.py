"""Referring expressions r_i: head, modifiers, attributes, ordinals, owners, relations to landmarks.

``NounPhrase`` is the parser's working form of a referring expression (it becomes one or more
``Directive`` once clauses are resolved). ``PhraseReader`` reads them, and amounts through its base
``AmountReader``.
"""

from __future__ import annotations

import math

from . import lexicon as lx
from .amounts import Amount, AmountReader
from .graph import Frame, RelationType
from .numbers import ORDINALS, PERCENT_WORDS, UNITS, parse_number

__all__ = ["NounPhrase", "Amount", "PhraseReader", "share_heads"]

_SIDE_CANON = {"left": "left", "right": "right", "top": "top", "bottom": "bottom", "front": "front",
               "back": "back", "rear": "back", "middle": "middle", "center": "middle",
               "centre": "middle"}  # fmt: skip
_STATE_DEGREES = frozenset({"partially", "partly", "slightly", "half", "fully", "completely", "wide", "halfway",
                            "barely", "somewhat", "mostly", "all"})
"""Degree words before a state attribute in a noun phrase ("the partially open drawer"): the state stands."""
_ORDER_FIRST = frozenset({"one", "in", "from", "starting"})
"""First words of the filler phrases that can follow a head noun ("one by one", "in turn")."""
_UPWARDS = frozenset({"up", "down", "upwards", "downwards"})
"""Last words of "from the bottom up": after an ordinal they say the way it counts."""
_ROOM_SIDES = {"floor": "bottom", "ground": "bottom", "ceiling": "top"}
_HAS_A_TOP = frozenset({"desk", "counter", "table", "stove", "cabinet", "dresser", "nightstand", "sideboard",
                        "bench", "box", "fridge", "freezer", "washer", "dryer", "dishwasher", "oven", "microwave",
                        "toilet", "safe", "wardrobe", "vanity", "chest"})
"""Objects whose top is named with them: "the desk top", "the counter top" (one noun, not "top" after it)."""
_FROM_SIDES = {"top": "top", "bottom": "bottom", "left": "left", "right": "right", "front": "front",
               "back": "back", "rear": "back", "end": "end", "last": "end"}  # fmt: skip
_INDEX_WORDS = frozenset({"number", "no", "nr", "num", "#", "nb"})
_COUNTING = frozenset({"counting", "starting", "counted", "going", "numbered", "beginning"})


_NEG_COPULAS = frozenset({"isn", "aren", "wasn", "weren"})
"""Copulas before "'t" ("that isn't the left one")."""
_NOT_STATE = {"open": "closed", "opened": "closed", "ajar": "closed", "closed": "open", "shut": "open"}
"""The state a negated state word names ("the drawer that is not closed": the open drawer)."""
_STRIDES = {"second": 2, "third": 3, "fourth": 4}
"""Ordinals after "every": the stride of "every second drawer", "every third door"."""


_PARTITIVE_DETS = frozenset({"the", "these", "those", "your", "its", "their"})
"""Determiners of the set in "one of the drawers"."""
_DOERS = frozenset({"i", "you", "we", "u"})
"""Who did it, in "the drawer I just opened", "the door you closed"."""
_DONE_ADVERBS = frozenset({"just", "already", "have", "'ve", "had", "'d", "recently", "previously", "earlier",
                           "last"})
_DONE_STATES = {"opened": "open", "closed": "closed", "shut": "closed", "unlocked": "open"}
"""The state a part is left in by what was done to it ("the drawer I opened": the open drawer)."""
_DONE_WITH_PARTICLE = {"pulled": {"out": "open", "open": "open"}, "pushed": {"in": "closed", "shut": "closed"},
                       "slid": {"out": "open", "in": "closed"}, "lifted": {"up": "open"},
                       "left": {"open": "open", "closed": "closed", "shut": "closed"}}
_SET_SIZES = frozenset({"two", "three", "four", "five", "six", "both", "2", "3", "4", "5", "6"})
"""Sizes of the set in "the smaller of the two doors" (one of them is meant)."""
_ANY_PART = frozenset({"thing", "item", "piece", "bit", "something", "anything", "stuff"})
"""Head nouns that name no kind of part: "the thing on the left" is "the one on the left"."""
_SETTING_HOSTS = frozenset({"knob", "dial", "selector", "switch", "control", "timer", "thermostat", "programmer",
                            "microwave", "oven", "stove", "cooker", "washer", "machine", "dishwasher", "dryer",
                            "toaster", "power", "heat", "fridge", "refrigerator", "freezer"})
"""Heads whose "to" + a name is a setting ("turn the dial to cotton", "set the microwave to defrost")."""
_SETTING_TAILS = frozenset({"setting", "settings", "program", "programme", "mode", "cycle", "option", "function"})
"""Nouns that end a setting's name ("the cotton program")."""
_NOT_A_SETTING = frozenset({"where", "what", "how", "when", "which", "whatever", "wherever", "there", "here",
                            "same", "it", "that", "this", "them", "me", "you", "us", "position", "angle"})
_SETTING_STOPS = frozenset({",", ".", ";", "!", "?", ":", "and", "then", "or", "but", "please", "for", "until"})


class NounPhrase:
    """A referring expression being parsed; becomes one (or, for "them", several) directives."""

    __slots__ = (
        "start", "end", "head", "head_plural", "mods", "sup", "attrs", "ord_index", "ord_from",
        "ord_last", "quant", "count", "frame", "owner", "pron", "other", "one", "rels", "neg",
        "amount", "direction", "dir_frame", "action_part", "rel_particle", "conj_after", "disjunct", "landmark",
        "except_", "except_and", "indexed", "text_end", "stride", "partitive", "step", "step_rel",
    )  # fmt: skip

    def __init__(self, start: int) -> None:
        self.start = start
        self.end = start
        self.head: list[str] = []
        self.head_plural = False
        self.mods: list[str] = []
        self.sup = False
        self.attrs: list[str] = []
        self.ord_index: int | None = None
        self.ord_from: str | None = None
        self.ord_last = False
        self.quant: str | None = None
        self.count: int | None = None
        self.frame: Frame | None = None
        self.owner: str | None = None
        self.pron: str | None = None  # "it" | "them" | "implicit"
        self.partitive = False
        """A count said of a set ("one of the drawers", "two of the doors"): that many of them."""
        self.other = False
        self.one = False
        self.rels: list[tuple[RelationType, NounPhrase, Frame | None]] = []
        self.neg = False
        self.amount: Amount | None = None
        self.direction: str | None = None
        self.dir_frame: Frame | None = None
        self.action_part: str | None = None
        self.rel_particle: str | None = None  # "off" / "on" that began an attachment: "the lid off the pot"
        self.conj_after = False
        self.disjunct = False
        self.landmark = False
        self.except_ = False
        self.stride: int | None = None  # "every other drawer": every second member of the row or column
        self.except_and = False  # joined by "and"/"or" to an exception: "except the left door and the right one"
        self.text_end: int | None = None  # where its words end, when before ``end`` ("the door | that is not ...")
        self.indexed = False  # the ordinal is a digit index ("drawer 2")
        self.step: int | None = None  # "the next one" +1, "the previous one" −1, "the one to its right" 0
        self.step_rel: RelationType | None = None  # the side it was said on: "the next one down" BELOW

    @property
    def headless(self) -> bool:
        return not self.head and self.pron is None

    @property
    def plural(self) -> bool:
        if self.quant in ("either", "any") or self.partitive and self.count == 1:
            return False  # "one of the drawers": a drawer, not said which
        return bool(
            self.head_plural or self.quant or (self.count is not None and self.count > 1)
            or self.pron == "them"
        )  # fmt: skip


class PhraseReader(AmountReader):
    """Reads noun phrases (and, through ``AmountReader``, amounts) from a token range."""

    # ------------------------------------------------------------------------------------------
    # Noun phrases.

    def noun_phrase(self, i: int, n: int, depth: int = 0) -> tuple[NounPhrase, int] | None:
        """Parse a referring expression at ``w[i]``; None if there is none."""
        w, g = self.w, self.g
        np = NounPhrase(i)
        j = i
        opened = False  # saw a determiner, quantifier or pre-modifier
        one_of = False  # "the smaller of the two doors": the plural noun names the set, one of it is meant
        while j < n:
            tok, tag = w[j], g[j]
            if tag & lx.QUANT and tok in lx.QUANTS and not np.head:
                np.quant = tok
                np.count = lx.QUANTS[tok] if np.count is None else np.count
                j += 1
                if j < n and w[j] == "of":
                    j += 1
                opened = True
                if tok in ("everything", "anything") and j < n and w[j] == "else":
                    np.other, np.head_plural = True, True  # "close everything else"
                    j += 1
                if tok == "everything":
                    break
                continue
            if tag & lx.PRON and tok in lx.PRONOUNS and not np.head and not np.mods:
                if tok == "same":
                    np.pron = "it"
                    j += 1
                    opened = True
                    continue
                if tok in ("this", "that", "these", "those") and self.np_cont(j + 1, n) and w[j + 1] not in lx.PRO_ONE:
                    pass  # a determiner here
                else:
                    np.pron = "them" if lx.PRONOUNS[tok] else "it"
                    j += 1
                    if j < n and w[j] in lx.PRO_ONE and tok in ("this", "that", "these", "those"):  # "this one"
                        j += 1
                    while j < n and w[j] in ("all", "both", "each") and lx.ENDPOINT_PHRASES.match(w, j, n) is None:
                        # "them all", "them both"; not "open it all the way"
                        np.quant = w[j]
                        np.count = 2 if w[j] == "both" else np.count
                        j += 1
                    np.end = j
                    return np, j
            if tag & lx.DET and tok in lx.DETS and not np.head:
                fr = lx.DETS[tok]
                if fr is not None:
                    np.frame = fr
                if tok in lx.PLURAL_DETS:
                    np.head_plural = True
                j += 1
                opened = True
                continue
            if opened and not np.head and tok in _STATE_DEGREES and j + 2 < n and w[j + 1] in lx.STATE_ATTRIBUTES \
                    and self.np_cont(j + 2, n):
                j += 1  # "the partially open drawer", "the slightly open door": open, however far
                continue
            if np.quant == "every" and not np.head and np.stride is None and j + 1 < n and (
                    tok == "other" and w[j + 1] != "than" or tag & lx.ORD and tok in _STRIDES):
                np.stride = 2 if tok == "other" else _STRIDES[tok]  # "every other drawer", "every third door"
                np.head_plural = True
                j += 1
                continue
            if tok in ("alternate", "alternating") and not np.head and np.stride is None and self.np_cont(j + 1, n):
                np.stride, np.head_plural = 2, True  # "open alternate drawers"
                j += 1
                opened = True
                continue
            if tok in lx.OTHER_WORDS and not np.head:
                if tok == "another" and not self.np_cont(j + 1, n) and not (j + 1 < n and w[j + 1] in lx.PRO_ONE):
                    break
                np.other = True
                if tok in ("others", "rest", "remaining"):
                    np.head_plural = tok != "remaining" or not self.np_cont(j + 1, n)
                j += 1
                if tok in ("others", "rest") and j + 2 < n and w[j] == "of" and w[j + 1] in ("the", "these", "those") \
                        and self.np_cont(j + 2, n):
                    j += 2  # "the rest of the drawers": the other drawers
                elif tok in ("others", "rest") and j + 1 < n and w[j] == "of" and w[j + 1] in ("them", "those", "these") \
                        and not self.np_cont(j + 2, n):
                    j += 2  # "the rest of them": the others
                opened = True
                continue
            if tok in _STEP_WORDS and opened and not np.head and not np.mods and np.step is None and (
                    j + 1 >= n or w[j + 1] in lx.PRO_ONE or w[j + 1] in _STEP_ENDS or self.np_cont(j + 1, n)) \
                    and not (j + 1 < n and lx.singular(w[j + 1])[1]):  # "the following drawers:" lists
                np.step = _STEP_WORDS[tok]  # "the next one", "the following drawer", "the previous one"
                j += 1
                if j >= n or w[j] in _STEP_ENDS:
                    np.one = True  # "then the next": its noun is the last one's
                    break
                continue
            if tok == "next" and opened and not np.head and j + 2 < n and w[j + 1] == "to" and w[j + 2] in ("last", "end"):
                np.ord_index, np.ord_last = 2, True  # "the next-to-last drawer": the second from the end
                j += 3
                continue
            if tag & lx.ORD and not np.head:
                idx = self._ordinal(j)
                if idx is not None:
                    np.ord_index, last = idx
                    np.ord_last = np.ord_last or last
                    j += 1
                    # "second to last", "second from last", "next to last"
                    if j + 1 < n and w[j] in ("to", "from") and w[j + 1] in ("last", "end"):
                        np.ord_last = True
                        j += 2
                    elif j + 2 < n and w[j] == "to" and w[j + 1] in _FROM_SIDES and _FROM_SIDES[w[j + 1]] != "end" \
                            and self.np_cont(j + 2, n):
                        np.ord_from = _FROM_SIDES[w[j + 1]]  # "the second-to-bottom drawer": from the bottom
                        j += 2
                    opened = True
                    continue
            if tok == "next" and not np.head and np.ord_index is None and j + 3 < n and w[j + 1] == "to" \
                    and w[j + 2] in _FROM_SIDES and self.np_cont(j + 3, n):
                np.ord_index = 2  # "the next-to-bottom drawer", "the next-to-last door": second from that end
                if _FROM_SIDES[w[j + 2]] == "end":
                    np.ord_last = True
                else:
                    np.ord_from = _FROM_SIDES[w[j + 2]]
                j += 3
                opened = True
                continue
            if tag & (lx.DIGIT | lx.NUMW) and not np.head and (opened or j == i):
                parsed = parse_number(w, j, n) if w[j] not in ("a", "an", "half") else None
                nxt = parsed[1] if parsed is not None else n
                count_ok = self.np_cont(nxt, n) and w[nxt] not in UNITS and w[nxt] not in lx.STATE_ATTRIBUTES
                if parsed is not None and np.count is None and nxt + 2 < n and w[nxt] == "of" \
                        and w[nxt + 1] in _PARTITIVE_DETS and self.np_cont(nxt + 2, n):
                    val = parsed[0].value  # "one of the drawers", "two of the doors": that many of the set
                    if float(val).is_integer() and 1 <= val < 10_000:
                        np.count, np.partitive, opened = int(val), True, True
                        j = nxt + 2
                        continue
                if parsed is not None and count_ok:
                    val = parsed[0].value
                    if math.isfinite(val) and val >= 0 and float(val).is_integer() and val < 10_000:
                        np.count = int(val)
                        j = parsed[1]
                        opened = True
                        continue
                if parsed is not None and (np.mods or opened) and np.ord_index is None and not self.np_cont(nxt, n) \
                        and (nxt >= n or w[nxt] not in UNITS):
                    val = parsed[0].value  # "the bottom two", "the two", "all three": a count whose noun is left out
                    if math.isfinite(val) and float(val).is_integer() and 2 <= val <= 100:
                        np.count, np.one, np.head_plural = int(val), True, True
                        j = nxt
                        break
                if w[j] not in lx.PRO_ONE:
                    break
            if tok in lx.SUPERLATIVE_PREFIX and j + 1 < n and g[j + 1] & lx.MOD and not np.head:
                np.sup = True
                j += 1
                continue
            if tag & lx.MOD and tok in lx.MODIFIERS and len(np.head) == 1 and np.head[0] in _HAS_A_TOP \
                    and np.owner is None and self.np_cont(j + 1, n):
                np.owner, np.head = np.head[0], []  # "the fridge left door": the fridge's, read as "its left door"
            o = j + (tok == "one" and j + 1 < n and w[j + 1] == "of")  # "the smaller one of the doors"
            free = not np.head and np.count is None
            k = _counted_set(self, o) if free and (np.sup or np.attrs or np.mods or np.ord_index is not None) else None
            counted = j + 3 < n and w[j + 1] == "of" and (
                w[j + 2] in _SET_SIZES or w[j + 2] in _PARTITIVE_DETS and w[j + 3] in _SET_SIZES)
            if k is None and free and tag & lx.MOD and tok in lx.MODIFIERS and counted:
                k = _counted_set(self, j + 1)  # "the top of the four drawers", not "the top of the box"
                if k is not None:
                    np.mods.append(lx.MODIFIERS[tok][0])
            if k is not None:
                # "the smaller of the two doors", "the second of the three drawers", "of two doors": one of them
                j, one_of = k, True
                continue
            # A side noun before "of" is the head: "the top of the box".
            side_noun = tag & lx.NOUN and j + 1 < n and w[j + 1] == "of"
            if tag & lx.MOD and tok in lx.MODIFIERS and not np.head and not side_noun:
                m = lx.MODIFIER_PHRASES.match(w, j, n)
                if m is not None:
                    np.mods.append(lx.MODIFIERS[tok][0])
                    np.sup = True
                    j = m[1]
                    continue
                # A side word followed by a determiner is a preposition ("inside the fridge").
                if j + 1 < n and g[j + 1] & (lx.DET | lx.PRON) and w[j + 1] not in lx.PRO_ONE and not np.head:
                    if tok in ("inside", "outside") or (not opened and not np.mods):
                        break
                canon, sup = lx.MODIFIERS[tok]
                np.mods.append(canon)
                np.sup = np.sup or sup
                j += 1
                opened = True
                # "left hand", "left side" before a noun: the side word's filler.
                while j < n and w[j] in ("hand", "handed", "side") and self.np_cont(j + 1, n):
                    j += 1
                continue
            if tag & lx.ATTR and not np.head and (tok in lx.ATTRIBUTES or tok in lx.STATE_ATTRIBUTES) and not (
                tag & lx.NOUN and not self.np_cont(j + 1, n)
            ):  # "the glass door" has an attribute, "the glass" a head
                if tok in lx.STATE_ATTRIBUTES and not opened:
                    break  # "open" / "closed" right after the verb is a particle, not an attribute
                if tok in lx.STATE_ATTRIBUTES and not self.np_cont(j + 1, n) and not (j + 1 < n and w[j + 1] in lx.PRO_ONE):
                    break  # "close it open" has a particle; "the open one" an attribute
                np.attrs.append(tok)
                j += 1
                opened = True
                continue
            if tok in lx.PRO_ONE and not np.head and (opened or np.mods or np.attrs or np.ord_index is not None):
                np.one = True
                np.head_plural = np.head_plural or tok == "ones"
                j += 1
                break
            if self._is_head_word(j, n, np, opened):
                # Unknown adjective-looking words before another noun are attributes ("colourful").
                if tag == 0 and tok.endswith(lx.ADJ_SUFFIXES) and self._is_head_word(j + 1, n, np, True):
                    np.attrs.append(tok)
                else:
                    np.head.append(tok)
                j += 1
                continue
            break
        if j == i:
            return None
        # "the top, middle and bottom drawers"; not "the top, thanks"
        coordinated = j + 1 < n and w[j] in lx.CONJ_WORDS and (self.np_start(j + 1, n) or bool(g[j + 1] & lx.MOD))
        if not np.head and np.mods and not (np.one or np.ord_index is not None or np.attrs or np.quant or np.other
                                            or coordinated):
            prev = w[j - 1]
            if g[j - 1] & lx.NOUN and prev in lx.MODIFIERS:
                np.head.append(prev)  # "open the top", "the back": the side word names the part
        if np.head:
            last, was_plural = lx.singular(np.head[-1])
            np.head[-1] = last
            np.head_plural = (np.head_plural or was_plural) and not one_of
            if len(np.head) == 1 and last in _ANY_PART:  # "the thing on the left", "all the things", "something"
                np.head = []
                np.one = True
        elif not (np.mods or np.ord_index is not None or np.attrs or np.one or np.quant or np.other or opened):
            return None
        pre = (list(np.mods), np.sup, np.ord_index)
        j = self._step_side(np, j, n)
        j = self._post_head(np, j, n, depth)
        np.end = j
        _split_component(np, *pre)
        _rows_of(np)
        return np, j

    def _step_side(self, np: NounPhrase, j: int, n: int) -> int:
        """The side a step is said on ("the next one down", "the next drawer to the right", "the one
        after it"), read into ``np.step`` / ``np.step_rel``; returns where the phrase goes on."""
        w = self.w
        if np.step is None and (np.one or np.head) and j + 1 < n and w[j] in ("after", "before") \
                and w[j + 1] in ("it", "that", "this") and not self.np_cont(j + 2, n):
            np.step = 1 if w[j] == "after" else -1  # "the one after it": the next one
            return j + 2
        if np.step is None and np.one and not np.mods and j < n and w[j] in _BESIDE_WORDS \
                and not self.np_start(j + 1, n) and not (j + 1 < n and self.place_at(j + 1, n)):
            np.step, np.step_rel = 0, _BESIDE_WORDS[w[j]]  # "the top drawer and the one underneath"
            return j + 1
        if np.step is None or j >= n:
            return j
        k = j + 2 if j + 2 < n and w[j] in ("to", "on") and w[j + 1] == "the" else j
        if k >= n or w[k] not in _STEP_SIDES or (w[k] in _VERTICAL_PREPS and self.np_start(k + 1, n)):
            return j  # "the next one below the sink" has its own landmark
        np.step_rel = _STEP_SIDES[w[k]]
        return k + 1

    def _is_head_word(self, j: int, n: int, np: NounPhrase, opened: bool) -> bool:
        if j >= n:
            return False
        tok, tag = self.w[j], self.g[j]
        if tok in _DIRECTION_FIRST and lx.DIRECTION_PHRASES.match(self.w, j, n) is not None:
            return False  # "counter clockwise", "towards me"
        if tag == 0:
            return lx.is_word(tok) and not tok.endswith("ly")
        if not tag & ~(lx.SEQ | lx.PHRASE) and not np.head and (opened or np.mods or np.attrs):
            return tok.isalpha()  # a word known only inside phrases ("start", "end") is a noun here
        if tag & lx.NOUN:
            # Verb/noun homographs ("switch", "slide") are nouns inside a phrase, not at its start.
            if tag & lx.VERB and not (opened or np.head or np.mods or np.attrs):
                return not self.np_start(j + 1, n) or bool(self.g[j + 1] & lx.NOUN)
            if tok == "top" and np.head and np.head[-1] in _HAS_A_TOP and not self.np_cont(j + 1, n):
                return True  # "under the desk top": the desk's top, one noun
            if tok in ("front", "fronts") and np.head and not self.np_cont(j + 1, n):
                return True  # "pull the drawer front": the drawer's front, one noun
            if tag & (lx.PART | lx.MOD) and np.head:
                return False  # "the drawer up", "the door back"
            if tag & lx.UNIT and np.head:
                return False
            return True
        return False

    def _ordinal(self, j: int) -> tuple[int, bool] | None:
        tok = self.w[j]
        if tok in ORDINALS:
            return ORDINALS[tok], False
        if tok in ("last", "final"):
            return 1, True
        if tok == "penultimate":
            return 2, True
        if tok[0].isdigit():
            digits = tok.rstrip("stndrdth")
            try:
                v = int(digits[:6])
            except ValueError:
                return None
            return (v, False) if v > 0 else None
        return None

    def _post_head(self, np: NounPhrase, j: int, n: int, depth: int) -> int:
        w, g = self.w, self.g
        while j < n:
            tok = w[j]
            if self.before_at(j, n) is not None:
                break  # "return the door to its original position": where it was, not a part
            order = lx.FILLER_PHRASES.match(w, j, n) if tok in _ORDER_FIRST else None
            if order is not None and not (tok == "from" and np.ord_index is not None and np.ord_from is None
                                          and (w[order[1] - 1] in _UPWARDS or "one" in w[j:order[1]]
                                               or "turn" in w[j:order[1]])):  # "the third from the bottom up"
                break  # "open the drawers one by one", "the doors from left to right": how, not which
            # Digit index: "drawer 2", "drawer number 2", "door #1", "door two".
            if np.ord_index is None and (np.head or np.one):
                k = j + 1 if tok in _INDEX_WORDS and j + 1 < n and g[j + 1] & (lx.DIGIT | lx.NUMW) else j
                spelled = w[k] in _SMALL_NUMBER_WORDS and not self._amount_follows(k + 1, n)
                placed = bool(np.mods) and k == j  # "the left door 45": an amount, the door is named
                if (g[k] & lx.DIGIT or (k > j and g[k] & lx.NUMW) or spelled) and not placed:
                    idx = self.index_at(k, n)
                    if idx is not None:
                        np.ord_index, j = idx
                        np.indexed = True
                        continue
            # An ordinal after the head: "the drawer second from the top".
            if np.ord_index is None and np.head and g[j] & lx.ORD and j + 1 < n and w[j + 1] == "from":
                idx = self._ordinal(j)
                if idx is not None:
                    np.ord_index, last = idx
                    np.ord_last = np.ord_last or last
                    j += 1
                    continue
            # "from the top", "counting from the left", "from my left"; "every other drawer from the bottom"
            if (np.ord_index is not None or np.stride is not None) and np.ord_from is None:
                k = j + 1 if tok in _COUNTING else j
                if k + 1 < n and w[k] == "from":
                    k2 = k + 1
                    if w[k2] in ("the", "my", "its", "your", "their"):
                        if w[k2] in ("my", "its", "their"):
                            np.frame = lx.DETS[w[k2]]
                        k2 += 1
                    if k2 < n and w[k2] in _FROM_SIDES:
                        side = _FROM_SIDES[w[k2]]
                        k2 += 1
                        while k2 < n and w[k2] in ("side", "end", "hand", "edge"):
                            k2 += 1
                        if k2 < n and w[k2] == {"bottom": "up", "top": "down"}.get(side):
                            k2 += 1  # "the third drawer from the bottom up": the way it counts
                        if side == "end":
                            np.ord_last = True
                        else:
                            np.ord_from = side
                        j = k2
                        continue
            # "the third drawer down" counts from the top, "the second shelf up" from the bottom.
            if (
                tok in ("down", "up") and np.ord_index is not None and np.ord_from is None and np.head
                and np.head[-1] in lx.STACKED_HEADS and not self.np_start(j + 1, n)
            ):  # fmt: skip
                np.ord_from = "top" if tok == "down" else "bottom"
                j += 1
                continue
            # "The drawer (that) I just opened", "the door you closed": the one in that state now.
            k = j + (tok in ("that", "which"))
            if np.head and k + 1 < n and w[k] in _DOERS:
                k += 1
                while k < n and w[k] in _DONE_ADVERBS:
                    k += 1
                done = _DONE_STATES.get(w[k]) if k < n else None
                if k + 1 < n and w[k] in _DONE_WITH_PARTICLE and w[k + 1] in _DONE_WITH_PARTICLE[w[k]]:
                    done, k = _DONE_WITH_PARTICLE[w[k]][w[k + 1]], k + 1
                if done is not None:
                    np.attrs.append(done)
                    j = k + 1
                    continue
            # Relative clause: "the door that is open", "the drawer which is below the sink",
            # "whichever door is open".
            wh = w[np.start] in ("whichever", "whatever") and tok in lx.COPULAS
            if wh and w[np.start] == "whatever" and not np.head and np.quant is None:
                np.quant = "all"  # "close whatever is open": everything that is
            if tok in ("that", "which") and j + 2 < n and (w[j + 1] in _NEG_COPULAS and w[j + 2] == "'t" or (
                    w[j + 1] in lx.COPULAS and w[j + 2] == "not")) and j + 3 < n and w[j + 3] in _NOT_STATE:
                np.attrs.append(_NOT_STATE[w[j + 3]])  # "the door that isn't open": the closed door
                j += 4
                continue
            if tok in ("that", "which") and j + 2 < n and w[j + 1] in _NEG_COPULAS and w[j + 2] == "'t" \
                    and (self.np_start(j + 3, n) or self.place_at(j + 3, n)):
                np.text_end = j  # "the door that isn't the left one", as "that is not"
                j += 1
                break
            if wh or (tok in ("that", "which", "who") and j + 1 < n and w[j + 1] in lx.COPULAS):
                k = j + 1 if wh else j + 2
                if k < n and w[k] in lx.STATE_ATTRIBUTES:
                    np.attrs.append(w[k])
                    j = k + 1
                    continue
                if k < n and g[k] & lx.PREP:
                    j = k
                    continue
                if k + 1 < n and w[k] == "not" and (self.np_start(k + 1, n) or self.place_at(k + 1, n)):
                    np.text_end = j  # "the door that is not the left one": the clause reads "not ..." as an exception
                    j = k
                    break
            # Possessive: "the cabinet's left door".
            if tok == "'s" and (np.head or np.one) and j + 1 < n and w[j + 1] not in lx.STATE_ATTRIBUTES:
                if g[j + 1] & lx.AMT or w[j + 1] in lx.POV_WORDS or depth >= self.max_depth:
                    break
                sub = self.noun_phrase(j + 1, n, depth + 1)
                if sub is None:
                    break
                possessed, k = sub
                possessed.start = np.start
                possessed.frame = possessed.frame or Frame.OBJECT
                if np.mods or np.ord_index is not None or np.rels or np.pron:
                    owner = NounPhrase(np.start)
                    self._replace(owner, np)
                    owner.end = j
                    owner.landmark = True
                    possessed.rels.insert(0, (RelationType.ATTACHED_TO, owner, None))
                elif np.head:
                    # "the cabinet's door's handle": owners compose outwards ("cabinet door").
                    outer = " ".join(np.attrs + np.head)
                    possessed.owner = f"{outer} {possessed.owner}" if possessed.owner else outer
                self._replace(np, possessed)
                return k
            # "the drawer without a handle": a part it does not carry (not "all the doors without the left one")
            lack = lx.LACKING_PHRASES.match(w, j, n) if depth < self.max_depth else None
            got = self.noun_phrase(lack[1], n, depth + 1) if lack is not None and lack[1] < n else None
            if got is not None and got[0].head and got[0].head != np.head and got[0].head[-1] not in ("one", "ones"):
                got[0].landmark = got[0].neg = True
                np.rels.append((RelationType.ATTACHED_TO, got[0], None))
                j = got[1]
                continue
            # Relations.
            bare_to = w[j] == "to" and (lx.RELATION_PHRASES.match(w, j, n) or (None, j + 1))[1] == j + 1
            if bare_to and np.head and np.head[-1] in _SETTING_HOSTS and np.amount is None \
                    and self._relation_ok(j, j + 1, n):
                got_s = self.named_setting(j + 1, n)
                if got_s is not None:  # "turn the dial to cotton": a setting by its name, not a part
                    np.amount, j = got_s
                    continue
            if g[j] & lx.PREP:
                m = lx.RELATION_PHRASES.match(w, j, n)
                if m is not None and depth < self.max_depth and self._relation_ok(j, m[1], n):
                    rel, k = m
                    pos = self.place_at(j, n)
                    if pos is not None and pos[1] >= k and self.beside_it(np, j, pos[1]):
                        j = pos[1]
                        continue
                    if pos is not None and pos[1] >= k:
                        j = self.position(np, j, pos)
                        continue
                    # "with a handle" relates; "with 2" / "by a third" are amounts (``_relation_ok``)
                    article = k < n and w[k] in ("a", "an") and self.amount(k, n) is None and \
                        not self.is_number_start(k + 1, n)  # "at a 100 degree angle"
                    how = next((i for i in range(k + 1, min(k + 3, n)) if g[i] & lx.VERB), None) if article else None
                    if how is not None and not any(g[i] & lx.NOUN for i in range(k + 1, how + 2) if i < n and i != how):
                        j = how + 1  # "with a push", "with a quick twist": how it moves, not a part
                        continue
                    if k < n and self.np_start(k, n) and (article or not self.is_number_start(k, n)):
                        got = self.landmarks(np, rel, k, n, depth)  # type: ignore[arg-type]
                        if got is not None and rel == RelationType.MATCHES and np.text_end is None:
                            np.text_end = j  # "the right door as far as the left one" names the right door
                        if got is not None:
                            if w[j] in ("off", "on") and rel == RelationType.ATTACHED_TO:
                                np.rel_particle = w[j]  # "take the lid off the pot", "put the lid on the box"
                            j = got
                            continue
                pos = self.place_at(j, n)
                if pos is not None and self.beside_it(np, j, pos[1]):
                    j = pos[1]
                    continue
                if pos is not None:
                    j = self.position(np, j, pos)
                    continue
            break
        return j

    def before_at(self, j: int, n: int) -> tuple[object, int] | None:
        """A phrase at j that names where a part stood when the command began ("where it was", "to its
        original position", ``lx.BEFORE_PHRASES``): (payload, index after), or None."""
        return lx.BEFORE_PHRASES.match(self.w, j, n) if self.w[j] in _BEFORE_FIRST else None

    def beside_it(self, np: NounPhrase, j: int, k: int) -> bool:
        """"The one to its right", "the one on its left" (a place phrase over ``w[j:k]``): beside the part
        said last, read into ``np.step`` 0 and ``np.step_rel``; False for any other place."""
        w = self.w
        if not (np.one and not np.mods and np.step is None and "its" in w[j:k] and k - j <= 3
                and w[k - 1] in ("left", "right")):
            return False
        np.step = 0
        np.step_rel = RelationType.LEFT_OF if w[k - 1] == "left" else RelationType.RIGHT_OF
        return True

    def named_setting(self, k: int, n: int) -> tuple[Amount, int] | None:
        """A setting named by what it does at k ("cotton", "the delicates program", "quick wash",
        "defrost", "grill", "the grill setting"): words that name no place, amount or direction, up
        to the next break; a part's noun only bare or before a word like "setting" ("to the grill" is
        a part). As (pose amount "setting" with the name, end), or None."""
        w, g = self.w, self.g
        i = k + 1 if k < n and w[k] in ("the", "its", "their") else k
        bare = i == k
        words: list[str] = []
        noun = tail = False
        while i < n and w[i] not in _SETTING_STOPS:
            tag = g[i]
            if w[i] in _SETTING_TAILS:
                i, tail = i + 1, True
                break
            if tag & (lx.MOD | lx.DIGIT | lx.NUMW | lx.ORD) or w[i] in _NOT_A_SETTING:
                return None  # "to the top", "to the second mark", "to where it was"
            if tag & ~(lx.ATTR | lx.FILL | lx.NOUN) and lx.VERBS.get(w[i], ("",))[0] != "unknown":
                break  # "defrost", "quick wash" name settings; "to close it" does not
            noun = noun or bool(tag & lx.NOUN)
            words.append(w[i])
            i += 1
        if not words or noun and not (bare or tail):
            return None  # "turn the dial to the drawer": a part
        amt = Amount("pose", None, "setting")
        amt.name, amt.rel = " ".join(words), False
        return amt, i

    def _relation_ok(self, j: int, k: int, n: int) -> bool:
        """A bare "to" relates ("the door to the balcony") unless it starts an amount or a direction
        ("to 30 degrees", "to the end", "to the left", "to my right"); "as far as" unless it is the
        end of the range ("as far as it goes", "as wide as possible")."""
        if lx.ENDPOINT_PHRASES.match(self.w, j, n) is not None:
            return False
        if self.w[j] == "by" and k == j + 1:
            return self.amount(j, n) is None  # "open the drawer by a third": an amount, not "beside"
        if not (self.w[j] == "to" and k == j + 1):
            return True
        if self.amount(j, n) is not None:
            return False
        d = lx.DIRECTION_PHRASES.match(self.w, j, n)
        return d is None

    def _amount_follows(self, k: int, n: int) -> bool:
        return k < n and (self.w[k] in UNITS or self.w[k] in PERCENT_WORDS or self.w[k] in ("of", "per"))

    def index_at(self, k: int, n: int) -> tuple[int, int] | None:
        """A digit index at k ("2", "two", "#2" after "drawer"): (index, end), or None if an amount."""
        got = self.amount(k, n)
        if got is not None and not got[0].bare:
            return None  # "rotate the dial one full turn": an amount, not an index
        parsed = parse_number(self.w, k, n)
        if parsed is None:
            return None
        num, j = parsed
        if self._amount_follows(j, n) or (j < n and self.w[j] in ("times", "time")) or (j < n and self.g[j] & lx.MARK and self.w[j] in ("more", "further", "less")):
            return None
        v = num.value
        if not math.isfinite(v) or v < 1 or not float(v).is_integer() or num.fraction or v > 10_000:
            return None
        return int(v), j

    def place_at(self, j: int, n: int) -> tuple[object, int] | None:
        """The position phrase with no noun after it that starts at j ("on the left", "at the top"):
        (payload, index after), or None."""
        pos = lx.POSITION_PHRASES.match(self.w, j, n) if j < n else None
        return pos if pos is not None and not self.noun_follows(pos[1], n) else None

    def position(self, np: NounPhrase, j: int, pos: tuple[object, int]) -> int:
        """Read the side words of position phrase ``pos`` (a ``POSITION_PHRASES`` match at j) into
        ``np``; index after it."""
        payload, k = pos
        fr = payload[0]  # type: ignore[index]
        said = len(np.mods)
        for t in self.w[j:k]:
            if t in _SIDE_CANON:
                np.mods.append(_SIDE_CANON[t])
            elif t in _ROOM_SIDES:  # "closest to the floor": the lowest
                np.mods.append(_ROOM_SIDES[t])
            elif t in ("far", "very", "extreme", "furthest", "farthest", "most"):
                np.sup = True
            elif t == "between":
                np.mods.append("middle")
            elif t in ("both", "either", "each", "ends", "extremes", "outside", "edges"):
                np.mods.append("outer")  # "the doors at either end": the outermost ones
                np.sup = True
        if len(np.mods) == said and self.w[k - 1] in ("end", "edge"):
            np.mods.append("outer")  # "the door at the end": one of the outermost
            np.sup = True
        if fr is not None:
            np.frame = fr
        return k

    def landmarks(self, np: NounPhrase, rel: RelationType, k: int, n: int, depth: int) -> int | None:
        """Parse the landmark(s) of relation ``rel`` at k and attach them to ``np``; index after, or None."""
        w = self.w
        if rel == RelationType.ATTACHED_TO and (self.amount_at(k, n) or self.amount_at(k - 1, n)):
            return None  # "with a quarter turn", "at medium heat", "on low": amounts
        got = self.noun_phrase(k, n, depth + 1)
        if got is None:
            return None
        lm, j = got
        if w[k] in ("a", "an") and np.plural and not lm.plural:
            lm.head_plural = True  # "every door with a handle": each on a handle of its own
        if rel == RelationType.BETWEEN:
            lms = [lm]
            if j < n and w[j] in ("and", "&", ","):
                got2 = self.noun_phrase(j + 1, n, depth + 1)
                if got2 is not None:
                    lm.conj_after = True
                    lms.append(got2[0])
                    j = got2[1]
            share_heads(lms)
            for x in lms:
                x.landmark = True
                np.rels.append((rel, x, None))
            return j
        lm.landmark = True
        if (
            rel == RelationType.ATTACHED_TO
            and w[k - 1] == "of"
            and lm.head
            and not (lm.mods or lm.ord_index is not None or lm.rels or lm.pron or lm.other or lm.plural)
        ):
            np.owner = " ".join(lm.attrs + lm.head)
            return j
        if rel == RelationType.ATTACHED_TO and lm.head in ([], ["side"], ["hand"], ["end"]) and lm.mods and lm.owner and not (
                lm.rels or lm.ord_index is not None or lm.one or lm.pron or lm.attrs):
            np.mods += lm.mods  # "the door on the cabinet's left": the cabinet's left door
            np.sup = np.sup or lm.sup
            np.frame, np.owner = np.frame or lm.frame, np.owner or lm.owner
            return j
        np.rels.append((rel, lm, None))
        return j

    @staticmethod
    def _replace(dst: NounPhrase, src: NounPhrase) -> None:
        for s in NounPhrase.__slots__:
            setattr(dst, s, getattr(src, s))


_ROW_NOUNS = frozenset({"row", "column", "stack", "tier"})


def _rows_of(np: NounPhrase) -> None:
    """"the top row of drawers" → "the top drawers"; "the middle row" → the middle ones: a row or a
    column is its members, placed by the side words said of it."""
    if not np.head or np.head[-1] not in _ROW_NOUNS or np.pron is not None:
        return
    np.head_plural = True
    np.count = None
    for t, (rel, lm, _fr) in enumerate(np.rels):
        if rel == RelationType.ATTACHED_TO and lm.head and not lm.rels:
            np.head = list(lm.head)
            np.attrs += [a for a in lm.attrs if a not in np.attrs]
            del np.rels[t]
            return
    np.head = []


def _split_component(np: NounPhrase, mods: list[str], sup: bool, ord_index: int | None) -> None:
    """"the left door handle" → "the handle attached to the left door": a compound whose head is a
    component on a host part names the component on that host ("the door handle" is the handle on
    the door, not a door); the side words and the ordinal before it (``mods``, ``sup``, ``ord_index``,
    read before the head) describe the host, words after it stay with the component. A plural
    compound with nothing before its host names the hosts in the plural too ("the door handles")."""
    if len(np.head) < 2 or np.head[-1] not in lx.COMPONENT_NOUNS or np.head[-2] not in lx.COMPONENT_HOSTS or np.landmark:
        return
    lm = NounPhrase(np.start)
    lm.end = np.end
    lm.head = np.head[:-1]
    lm.landmark = True
    lm.mods, lm.sup, lm.frame = list(mods), sup, np.frame
    # "the door handles": the handles on the doors, each on its own
    lm.head_plural = np.head_plural and not mods and ord_index is None
    if ord_index is not None:
        lm.ord_index, lm.ord_from, lm.ord_last, lm.indexed = np.ord_index, np.ord_from, np.ord_last, np.indexed
        np.ord_index, np.ord_from, np.ord_last, np.indexed = None, None, False, False
    np.head = np.head[-1:]
    np.mods = np.mods[len(mods):]
    np.sup = bool(np.mods) and np.sup
    np.rels.insert(0, (RelationType.ATTACHED_TO, lm, None))


def share_heads(nps: list[NounPhrase]) -> None:
    """Coordinated heads: "the left and right doors" → two doors, each singular.

    Also undoes the quantifier of a correlative "both X and Y" / "either X or Y".
    """
    for k, np in enumerate(nps):
        if np.quant in ("both", "either") and np.conj_after and k + 1 < len(nps):
            np.quant = None
            np.count = None
        if not np.headless or np.one or not np.conj_after:
            continue
        for donor in nps[k + 1 :]:
            if donor.head and len(donor.head) == 1 and donor.head[0] in donor.mods:
                break  # a side noun ("the top and the bottom") names a place, not a kind to share
            if donor.head:
                np.head = list(donor.head)
                if np.ord_index is not None and np.ord_from is None:
                    np.ord_from = donor.ord_from  # "the second and third drawers from the top"
                if not np.attrs:
                    np.attrs = list(donor.attrs)
                np.owner = np.owner or donor.owner
                if donor.head_plural and donor.quant is None and donor.count is None:
                    donor.head_plural = False
                break
            if not donor.headless:
                break


_STEP_WORDS = {"next": 1, "following": 1, "previous": -1, "preceding": -1}
"""A step along the row from the part said last: "then the next one", "the previous drawer"."""
_STEP_ENDS = frozenset({",", ".", ";", "!", "?", "and", "then", "too", "as", "please", "halfway", "fully", "all"})
_VERTICAL_PREPS = {"below": RelationType.BELOW, "under": RelationType.BELOW, "above": RelationType.ABOVE}
_STEP_SIDES = {
    **_VERTICAL_PREPS, "down": RelationType.BELOW, "up": RelationType.ABOVE, "left": RelationType.LEFT_OF,
    "right": RelationType.RIGHT_OF, "over": None, "along": None, "across": None,
}
"""Words that say which way a step goes ("the next one down"); "over", "along" say only that it is one."""
_BESIDE_WORDS = {**_VERTICAL_PREPS, "underneath": RelationType.BELOW, "beneath": RelationType.BELOW}
"""A side with nothing after it, said of "the one": beside the part said last ("and the one underneath")."""

_DIRECTION_FIRST = lx.DIRECTION_PHRASES.first_words()
_BEFORE_FIRST = lx.BEFORE_PHRASES.first_words()
_SMALL_NUMBER_WORDS = frozenset(
    "one two three four five six seven eight nine ten eleven twelve".split()
)


def _counted_set(reader, o: int) -> int | None:
    """Where the plural noun of a set starts after the "of" at ``o`` ("of the two doors", "of both
    doors", "of the doors", "of two doors"), or None when no such set follows."""
    w, n = reader.w, len(reader.w)
    if o + 2 >= n or w[o] != "of":
        return None
    if w[o + 1] in _SET_SIZES:  # "of both doors", "of two doors"
        k = o + 2
    elif w[o + 1] in _PARTITIVE_DETS:
        k = o + 2 + (w[o + 2] in _SET_SIZES)
    else:
        return None
    plural = any(lx.singular(x)[1] for x in w[k:min(k + 3, n)])  # the set: "doors", "fridge doors"
    return k if reader.np_cont(k, n) and plural else None
