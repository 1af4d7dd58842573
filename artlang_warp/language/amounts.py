"""Amounts: the typed magnitude m_i of a directive, read before the action fixes its type.

An ``Amount`` records what was said: an endpoint ("fully"), a fraction of the range ("halfway",
"30%", "a quarter of the way", "a little") or a metric amount in SI units ("20 degrees" → 0.349 rad),
and whether it was marked relative ("by", "more", "another") or absolute ("to", "at"). The parser
turns it into one of the five types of Eq. typed_target once it knows the action.
"""

from __future__ import annotations

import math

from ..errors import ParseError
from . import lexicon as lx
from .numbers import FRACTION_WORDS, PERCENT_WORDS, UNITS, parse_number
from .tokens import Tokens

__all__ = ["Amount", "AmountReader", "TEMPERATURE_UNITS", "temperature"]


_TIMES_WORDS = {"once": 1, "twice": 2, "thrice": 3}
"""Counts of whole turns said in one word ("spin the wheel twice")."""

_SECONDS = {"second": 1.0, "seconds": 1.0, "sec": 1.0, "secs": 1.0, "s": 1.0, "minute": 60.0, "minutes": 60.0,
            "min": 60.0, "mins": 60.0, "hour": 3600.0, "hours": 3600.0, "ms": 1e-3, "millisecond": 1e-3,
            "milliseconds": 1e-3}
"""Time words in an amount, in seconds ("to 2 minutes"); a duration elsewhere is skipped ("wait 2 s")."""
_SCALES = {"celsius": "C", "centigrade": "C", "c": "C", "°c": "C", "ºc": "C", "fahrenheit": "F", "f": "F",
           "°f": "F", "ºf": "F"}
"""Temperature scales said after a number ("180 °C", "350 degrees Fahrenheit", "400F")."""
_DEGREE_WORDS = frozenset({"deg", "degs", "degree", "degrees", "°", "º"})
TEMPERATURE_UNITS = frozenset({"degC", "deg"})
"""Units of a temperature amount: ``degC`` (degrees Celsius, Fahrenheit converted) or ``deg`` (degrees of
heat on a scale not said: "preheat the oven to 350"). No joint is marked in either."""


def temperature(value: float, scale: str | None) -> Amount:
    """A temperature set ("to 180 °C"), absolute unless "by" makes it a step: degrees Celsius, or
    degrees on an unsaid scale when ``scale`` is None."""
    if scale == "F":
        value = (value - 32.0) * 5.0 / 9.0
    amt = Amount("metric", value, "deg" if scale is None else "degC")
    amt.rel = False
    return amt


_SAME_NOUNS = frozenset({"amount", "angle", "distance", "extent", "degree", "way", "much", "bit"})
"""Nouns of "the same amount" ("open the right door the same amount"): the last amount said again."""
_AMOUNT_NOUNS = frozenset({"angle", "position", "opening", "tilt", "incline", "setting", "mark", "gap"})
"""Nouns that an amount with a unit describes rather than a part ("a 100 degree angle")."""
_SETTING_NOUNS = frozenset({"setting", "heat", "power", "speed", "level", "position", "flame"})
"""Nouns after a setting word: "to medium heat", "at medium power"."""
_SETTING_WORDS = frozenset({"medium", "high", "highest", "max", "maximum", "full", "low", "lowest", "min", "minimum"})
"""Settings said after "on" ("put the burner on medium", "leave it on high"): the amount, not "switch on"."""


class Amount:
    """An amount before its type is fixed: kind endpoint | fraction | metric | pose, SI value (for a
    pose: its name in ``unit``), relativity."""

    __slots__ = ("kind", "value", "unit", "rel", "vague", "bare", "number", "times", "extent", "name")

    def __init__(self, kind: str, value: float | None = None, unit: str | None = None) -> None:
        self.kind = kind
        self.value = value
        self.unit = unit
        self.rel: bool | None = None
        """True for "by"/"more", False for "to"/"at", None when unmarked."""
        self.vague = False
        self.bare = False
        """A number with no unit, no "%" and no "of the way" ("open it to 30")."""
        self.name: str | None = None
        """The name of a setting (kind pose, unit "setting"): "turn the dial to cotton"."""
        self.number: float | None = None
        """The number said, for a bare one (its ``value`` is a fraction: 30 → 0.3)."""
        self.times = False
        """A count of whole turns ("turn the dial three times", "twice"): a turn for turning verbs only."""
        self.extent = False
        """A vague amount that says how much of the way ("partway", "most of the way", "nearly all the
        way"), a position like "halfway", not a step like "a little"."""


def _turns(count: float) -> Amount:
    """``count`` whole turns, relative ("twice": by 720°)."""
    amt = Amount("metric", count * 2.0 * math.pi, "rad")
    amt.rel, amt.times = True, True
    return amt


class AmountReader:
    """Reads amounts from a token range; ``PhraseReader`` adds noun phrases on top."""

    def __init__(self, toks: Tokens, max_depth: int, vague: dict[str, float], few: tuple[float, float]) -> None:
        self.t = toks
        self.w = toks.words
        self.g = toks.tags
        self.max_depth = max_depth
        self.vague = vague
        """Vague amount key → fraction (``ParserConfig.vague_*``; "low": ``setting_low``)."""
        self.few = few
        """Counts meant by "a few" and "several"."""
        self.beside = False
        """True while :meth:`_near_a_bound` reads the amount it moves (which then stays as said)."""

    # ------------------------------------------------------------------------------------------
    # Helpers.

    def np_cont(self, i: int, n: int) -> bool:
        """Whether token i continues a noun phrase (a noun, modifier, attribute or unknown word)."""
        if i >= n:
            return False
        tag = self.g[i]
        return (tag == 0 and lx.is_word(self.w[i])) or bool(tag & lx.NP_CONT)

    def noun_follows(self, i: int, n: int) -> bool:
        """Like ``np_cont``, but "open"/"shut" count only before a noun ("on the left shut": a
        complement, so "on the left" is a position; "on the left open door": a relation)."""
        if not self.np_cont(i, n):
            return False
        return self.w[i] not in lx.STATE_ATTRIBUTES or self.np_cont(i + 1, n)

    def _setting_after_on(self, i: int, n: int) -> bool:
        """Whether "on" before token i names a setting: "on medium", "on the high setting", "on low
        heat"; not "on the low shelf" (a part) nor "on the top" (a position)."""
        w = self.w
        if i < n and w[i] in ("the", "its", "their"):
            i += 1
        if i >= n or w[i] not in _SETTING_WORDS:
            return False
        return i + 1 >= n or w[i + 1] in _SETTING_NOUNS or not self.np_cont(i + 1, n)

    def np_start(self, i: int, n: int) -> bool:
        if i >= n:
            return False
        tag = self.g[i]
        return (tag == 0 and lx.is_word(self.w[i])) or bool(tag & lx.NP_START)

    def is_number_start(self, i: int, n: int) -> bool:
        return i < n and bool(self.g[i] & (lx.DIGIT | lx.NUMW))

    # ------------------------------------------------------------------------------------------
    # Amounts.

    def amount(self, i: int, n: int) -> tuple[Amount, int] | None:
        """Parse an amount at ``w[i]`` ("to 30%", "by 20 degrees", "a little more", "halfway")."""
        w, g = self.w, self.g
        vague_values, few = self.vague, self.few
        # "medium" is a setting only after "to" / "at" / "on" (read here or by the relation before it):
        # "turn it to medium", "at medium heat"; "the medium drawer" is a size
        before = i - 2 if i > 1 and w[i - 1] in ("the", "its", "their") else i - 1  # "to the medium setting"
        setting = w[i] == "medium" and before >= 0 and w[before] in ("to", "at", "on")
        on_setting = w[i] == "on" and self._setting_after_on(i + 1, n)
        if not g[i] & (lx.AMT | lx.MARK | lx.NUMW | lx.DIGIT | lx.UNIT) and not (setting or on_setting):
            return None
        said = i + 2 if on_setting and w[i + 1] in ("the", "its", "their") else i + 1
        if on_setting and w[said] == "medium":
            got = self.amount(said, n)
            if got is not None:
                got[0].rel = False  # a setting is a position, not a step
            return got
        same = self._same_amount(i, n)
        if same is not None:  # "and the right door the same amount": as much as the order before
            return same
        if w[i] == "half" and i >= 2 and w[i - 1] in lx.MODIFIERS and g[i - 2] & lx.DET and not (
                i + 1 < n and w[i + 1] in ("a", "an", "way")):
            return None  # "open the top half": a region, not an amount
        k = i
        rel: bool | None = None
        while k < n:
            if lx.ENDPOINT_PHRASES.match(w, k, n) is not None or lx.LOW_END_PHRASES.match(w, k, n) is not None:
                break
            m = lx.REL_PRE.match(w, k, n)
            if m is not None:
                rel, k = True, m[1]
                if w[k - 1] in ("a", "an") and k < n and (w[k] in FRACTION_WORDS or lx.VAGUE_PHRASES.match(w, k - 1, n)):
                    k -= 1  # "by a third", "by a little": the article belongs to the amount
                continue
            m = lx.ABS_PRE.match(w, k, n)
            if m is not None and m[1] < n:
                rel, k = False, m[1]
                continue
            if w[k] in ("a", "an", "the") and k > i and k + 2 < n and g[k + 1] & lx.DIGIT and w[k + 2] in UNITS:
                k += 1  # "to a 45 degree angle", "to the 90 degree mark"
                continue
            if w[k] in lx.HEDGES and k + 1 < n and g[k + 1] & (lx.DIGIT | lx.NUMW | lx.AMT | lx.MARK):
                v = lx.VAGUE_PHRASES.match(w, k, n)
                if v is None or (v[1] == k + 1 and g[k + 1] & (lx.DIGIT | lx.NUMW)):
                    k += 1
                    continue
            break
        if k >= n:
            return None
        amt: Amount | None = None
        tok = w[k]
        k0 = i
        named = self._named_angle(k, n) if k > i and w[k - 1] in ("a", "one") else None
        if named is not None:  # "by a full turn": "by a" was read as the prefix
            amt, k = named
        m = lx.ENDPOINT_PHRASES.match(w, k, n) if amt is None else None
        if m is not None and not (tok in ("full", "wide", "max") and self.noun_follows(m[1], n)):
            amt, k = Amount("endpoint"), m[1]
        m = lx.LOW_END_PHRASES.match(w, k, n) if amt is None else None
        if m is not None and not self.noun_follows(m[1], n):  # "to zero": none of the way; "to low": on, low
            amt, k = Amount("fraction", vague_values["low"] if m[0] == "low" else 0.0, "fraction"), m[1]
            amt.rel = False
        m = lx.POSE_PHRASES.match(w, k, n) if amt is None else None
        if m is not None and not self.np_cont(m[1], n):  # "until it is upright", not "the upright freezer"
            amt, k = Amount("pose", None, m[0]), m[1]  # type: ignore[arg-type]
            if m[0] == "perpendicular":  # "open the door perpendicular": 90° open
                amt = Amount("metric", 0.5 * math.pi, "rad")
            amt.rel = False
        if amt is None and tok in _PAST_WORDS and k + 1 < n:
            bound = self._near_a_bound(None, k, n)
            if bound is not None:  # "past halfway", "just over halfway"
                return bound
        if amt is None:
            m = lx.VAGUE_PHRASES.match(w, k, n)
            bound = self._near_a_bound(m[0], m[1], n) if m is not None and m[1] < n else None
            if bound is not None:  # "a bit more than halfway", "almost halfway", "a little past halfway"
                return bound
            if m is not None and not (self.np_cont(m[1], n) and not g[m[1]] & lx.MARK
                                      and not self._verb_with_object(m[1], n)):  # "slightly open the door"
                amt = Amount("fraction", vague_values[m[0]], "fraction")  # type: ignore[index]
                amt.vague = True
                amt.extent = m[0] in _EXTENTS
                if w[m[1] - 1] == "more":
                    amt.rel = True  # "a little more": from where it is
                k = m[1]
        half_way = tok in ("half", "mid") and k + 1 < n and w[k + 1] == "way"
        if amt is None and (tok in ("halfway", "midway") or half_way):
            amt = Amount("fraction", 0.5, "fraction")
            if k > 0 and w[k - 1] in _PAST_WORDS and not self.beside:  # "just over halfway": "over" is no amount word
                narrowed = k > 1 and w[k - 2] in _NARROWING
                amt.value += _PAST_WORDS[w[k - 1]] * 0.5 * vague_values["slight" if narrowed else "little"]
                amt.vague, rel = True, False  # a position near halfway, not a step
            k += 1 if tok in ("halfway", "midway") else 2
        if amt is None and tok in ("the", "its", "their") and k > i and k + 1 < n and w[k + 1] == "medium":
            k, tok = k + 1, "medium"  # "to the medium setting"
        if amt is None and tok == "medium" and (k > i or setting) and (k + 1 >= n or w[k + 1] in _SETTING_NOUNS or not (
                self.np_cont(k + 1, n) or w[k + 1] in ("one", "ones"))):  # "to medium (heat)", not "the medium one"
            amt, k = Amount("fraction", 0.5, "fraction"), k + 2 if k + 1 < n and w[k + 1] in _SETTING_NOUNS else k + 1
        if amt is None and (tok in ("few", "several") or (tok == "a" and k + 1 < n and w[k + 1] == "few")):
            j = k + (2 if tok == "a" else 1)
            if j < n and w[j] in UNITS:
                unit, factor = UNITS[w[j]]
                amt = Amount("metric", (few[1] if tok == "several" else few[0]) * factor, unit)
                amt.vague = True
                k = j + 1
        if amt is None and tok in _TIMES_WORDS and not self.np_start(k + 1, n):  # not "once the door is open"
            amt, k = _turns(_TIMES_WORDS[tok]), k + 1
        if amt is None and w[k] in _ONE_UNIT and k > i and w[k - 1] in _ONE_BEFORE:
            unit, factor = UNITS[w[k]]  # "by an inch", "another degree", "an extra inch": the prefix said one
            amt, k = Amount("metric", factor, unit), k + 1
        if amt is None and g[k] & (lx.DIGIT | lx.NUMW):
            amt, k = self._number_amount(k, n)  # type: ignore[misc]
            if amt is None:
                return None
        if amt is None:
            # A bare "more" / "further" / "less" ("open it a bit further" is handled above).
            k = k0
            while k < n and w[k] in lx.HEDGES:
                k += 1
            if k < n and w[k] in _BARE_RELATIVE:
                bound = self._past_a_bound(k, n)
                if bound is not None:  # "more than halfway", "less than 10 cm"
                    return bound
                amt = Amount("fraction", vague_values["little"] * _BARE_RELATIVE[w[k]], "fraction")
                amt.vague = True
                amt.rel = True
                return amt, k + 1
        if amt is None:
            return None
        if rel is not None:
            amt.rel = rel
        if amt.kind == "metric" and k < n and w[k] in _AMOUNT_NOUNS:
            k += 1  # "to a 45 degree angle", "at a 10 cm opening"
        while k < n:
            m = lx.REL_POST.match(w, k, n)
            if m is None:
                break
            amt.rel = True
            if m[0] < 0 and amt.value is not None:  # type: ignore[operator]
                amt.value = -amt.value
            k = m[1]
        return amt, k

    def _same_amount(self, i: int, n: int) -> tuple[Amount, int] | None:
        """ "(by) the same amount / angle / distance", "the same": the amount said last, as kind "same"
        (the parser puts that amount in its place); None elsewhere ("the same door")."""
        w = self.w
        if w[i] == "to" and i + 1 < n and w[i + 1] == "match" and not self.np_cont(i + 2, n):
            return Amount("same"), i + 2  # "open the left door 45 degrees and the right one to match"
        k = i + 1 if w[i] in ("by", "to") else i
        if k + 1 >= n or w[k] != "the" or w[k + 1] != "same":
            return None
        j = k + 2
        if j < n and w[j] in _SAME_NOUNS:
            j += 1
        elif j < n and self.np_cont(j, n):
            return None  # "the same door"
        if j < n and w[j] == "as":
            return None  # "the same angle as the left one": a match of a position
        amt = Amount("same")
        amt.rel = True if w[i] == "by" else None
        return amt, j

    def _past_a_bound(self, k: int, n: int) -> tuple[Amount, int] | None:
        """"More than halfway", "less than 10 cm", "no more than 30 degrees": the amount said after
        "than", a little past it (an eighth of the range, or a tenth of a metric amount) the way the
        comparative points; "no more" / "no less" than it is the bound itself. None when no amount
        follows "than" ("more than the left door" compares with a part)."""
        w = self.w
        if k + 2 > n or w[k + 1] != "than":
            return None
        got = self.amount(k + 2, n)
        if got is None or got[0].kind not in ("fraction", "metric") or got[0].value is None:
            return None
        amt, j = got
        if not (k > 0 and w[k - 1] in ("no", "not")):
            step = 0.5 * self.vague["little"] if amt.kind == "fraction" else 0.1 * abs(amt.value)
            amt.value = amt.value + _BARE_RELATIVE[w[k]] * step
            amt.vague = True
        return amt, j

    def _verb_with_object(self, j: int, n: int) -> bool:
        """A verb at j followed by its object ("open the door", "open it"), not an adjective of a noun."""
        g = self.g
        return bool(g[j] & lx.VERB) and j + 1 < n and bool(g[j + 1] & (lx.DET | lx.PRON | lx.QUANT))

    def _near_a_bound(self, kind: str | None, j: int, n: int) -> tuple[Amount, int] | None:
        """A position said next to another amount: "a bit more than halfway", "slightly less than 10 cm",
        "a little past halfway", "just over halfway", "almost halfway". ``kind`` is the vague phrase
        that ends at j (None: none was said, ``w[j]`` is "past" / "over" / "beyond" / "under"). The
        amount after the comparison, moved the way it points by half the vague amount (a fraction:
        "a bit more than halfway" 0.5 + 0.125) or a tenth of itself (a metric amount); with no vague
        phrase by a slight step, or by as much as "more than" when no hedge narrows it ("past halfway"
        0.625, "just over halfway" 0.575); "almost X" is the "nearly" share of X. None when no such
        comparison follows, or it is followed by a part ("a bit more than the left door")."""
        w, vague = self.w, self.vague
        if kind is None:
            sign, at = _PAST_WORDS[w[j]], j + 1
        elif w[j - 1] in _BARE_RELATIVE and w[j] == "than":  # "a little more" read as the phrase
            sign, at = _BARE_RELATIVE[w[j - 1]], j + 1
        elif j + 1 < n and w[j] in _BARE_RELATIVE and w[j + 1] == "than":
            sign, at = _BARE_RELATIVE[w[j]], j + 2
        elif w[j] in _PAST_WORDS:
            sign, at = _PAST_WORDS[w[j]], j + 1
        elif kind == "nearly":
            sign, at = 0.0, j
        else:
            return None
        self.beside = True
        try:
            got = self.amount(at, n) if at < n else None
        finally:
            self.beside = False
        if got is None or got[0].kind not in ("fraction", "metric") or got[0].value is None or got[0].rel \
                or got[0].vague or (got[0].kind == "metric" and got[0].unit not in ("m", "rad")):
            return None  # "past the left door", "over 3 seconds", "almost a bit"
        amt, e = got
        if sign == 0.0:
            amt.value = amt.value * vague["nearly"]
        elif amt.kind == "fraction":
            narrowed = kind is None and at >= 2 and w[at - 2] in _NARROWING
            share = vague["slight"] if narrowed else vague[kind] if kind is not None else vague["little"]
            amt.value = amt.value + sign * 0.5 * share
        else:
            amt.value = amt.value + sign * 0.1 * abs(amt.value)
        amt.vague = True
        if amt.kind == "fraction":
            amt.rel = False  # a position beside halfway, not a step (a metric amount keeps its verb's reading)
        return amt, e

    def _named_angle(self, k: int, n: int) -> tuple[Amount, int] | None:
        """"full turn" (2π) or "right angle" (π/2) at k, after "a"/"one" ("by a full turn", "to a
        right angle")."""
        w = self.w
        if k + 1 < n and w[k] == "right" and w[k + 1] == "angle":
            return Amount("metric", 0.5 * math.pi, "rad"), k + 2
        if k < n and w[k] == "full":
            m = lx.TURN_NOUNS.match(w, k, n)  # "full turn", "full rotation"
            if m is not None:
                return Amount("metric", 2.0 * math.pi, "rad"), m[1]
        return None

    def _number_amount(self, k: int, n: int) -> tuple[Amount | None, int]:
        w, g = self.w, self.g
        if w[k] in ("a", "one"):
            got = self._named_angle(k + 1, n)
            if got is not None:
                return got
        if w[k] in ("a", "an") and k + 1 < n and w[k + 1] in _ONE_UNIT:  # "an inch", "a degree"
            unit, factor = UNITS[w[k + 1]]
            return Amount("metric", factor, unit), k + 2
        parsed = parse_number(w, k, n)
        if parsed is None:
            return None, k
        num, j = parsed
        value = num.value
        if not math.isfinite(value):
            raise ParseError(f"amount {self.t.text[self.t.starts[k]:self.t.ends[j - 1]]!r} is not a finite number")
        if j < n and w[j] in ("times", "time") and value > 0:  # "turn the dial three times"
            return _turns(value), j + 1
        if j < n and w[j] == "full" and j + 1 < n and w[j + 1] in UNITS:  # "one full turn"
            j += 1
        if j + 1 < n and w[j] in _BARE_RELATIVE and w[j + 1] in UNITS and w[j + 1] != "in":
            unit, factor = UNITS[w[j + 1]]  # "5 more cm", "ten fewer degrees"
            amt = Amount("metric", value * factor * _BARE_RELATIVE[w[j]], unit)
            amt.rel = True
            return amt, j + 2
        scaled = self._scale(j, n)
        if scaled is not None:  # "to 180 degrees Celsius", "350F": a temperature, which no joint is marked in
            return temperature(value, scaled[0]), scaled[1]
        if j < n and w[j] in UNITS and not (w[j] == "in" and self.np_start(j + 1, n)):
            unit, factor = UNITS[w[j]]
            return Amount("metric", value * factor, unit), j + 1
        if j < n and w[j] in _SECONDS:  # "set the timer to 2 minutes": a time, which no joint is marked in
            amt = Amount("metric", value * _SECONDS[w[j]], "s")
            amt.rel = False  # "for 5 minutes" sets the timer to that; "by" still makes a step
            return amt, j + 1
        if j < n and (w[j] in PERCENT_WORDS or (w[j] == "per" and j + 1 < n and w[j + 1] == "cent")):
            j += 2 if w[j] == "per" else 1
            m = lx.OF_WAY.match(w, j, n) if j < n else None
            if m is not None:
                j = m[1]
            return Amount("fraction", value / 100.0, "fraction"), j
        if "pi" in w[k]:  # "open the door pi/4", "turn the knob by 2pi": radians
            return Amount("metric", value, "rad"), j
        m = lx.OF_WAY.match(w, j, n) if j < n else None
        if m is not None:
            return Amount("fraction", value, "fraction"), m[1]
        if num.fraction:
            return Amount("fraction", value, "fraction"), j
        if not g[k] & lx.DIGIT:
            return None, k  # a number word needs a unit ("two" alone is a count or an index)
        # A bare number before a noun is a count ("open 2 drawers"), not an amount.
        if self.np_cont(j, n) and not (j < n and g[j] & (lx.PART | lx.MARK)):
            return None, k
        amt = Amount("fraction", value if abs(value) <= 1.0 else value / 100.0, "fraction")
        amt.bare, amt.number = True, value
        return amt, j

    def _scale(self, j: int, n: int) -> tuple[str, int] | None:
        """The temperature scale said at j, as (scale, end): "°C", "degrees F", "Fahrenheit";
        a bare "c" or "f" only where no noun follows ("400 f", not "2 f drawers")."""
        w = self.w
        k = j
        if k < n and w[k] in _DEGREE_WORDS:
            k += 1
        if k >= n or w[k] not in _SCALES:
            return None
        if len(w[k]) == 1 and self.np_cont(k + 1, n):
            return None
        return _SCALES[w[k]], k + 1

    def amount_at(self, k: int, n: int) -> bool:
        """Whether an amount starts at k (keeps "with a quarter turn" from being a relation)."""
        return k < n and self.amount(k, n) is not None


_ONE_UNIT = frozenset({"inch", "foot", "cm", "centimeter", "centimetre", "mm", "millimeter", "millimetre", "meter",
                       "metre", "degree", "radian"})
"""Units said with "a" / "an" for one of them ("open the drawer an inch"); not "a turn" ("give it a turn")."""

_ONE_BEFORE = frozenset({"a", "an", "another", "extra", "additional", "further", "more"})
"""The last word of a relative prefix that counts one unit ("by an inch", "another degree")."""

_EXTENTS = frozenset({"partial", "mostly", "nearly"})
"""Vague amounts of the way ("partway", "most of the way", "almost all the way"): positions."""

_PAST_WORDS = {"past": 1.0, "over": 1.0, "beyond": 1.0, "under": -1.0}
"""Words that put a position beside an amount ("past halfway", "just under halfway"): which way."""
_NARROWING = frozenset({"just", "barely", "slightly"})
"""Hedges before "over" / "past" that make the step a slight one ("just over halfway")."""
_BARE_RELATIVE = {"more": 1.0, "further": 1.0, "farther": 1.0, "wider": 1.0, "extra": 1.0, "less": -1.0,
                  "narrower": -1.0, "fewer": -1.0}
