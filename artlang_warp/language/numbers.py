"""Numbers and units in commands: digits, decimals, simple fractions, number words, SI conversion.

The metric values of Eq. typed_target are SI: every unit here converts to radians or metres.
"""

from __future__ import annotations

import math

__all__ = [
    "UNITS",
    "PERCENT_WORDS",
    "CARDINALS",
    "ORDINALS",
    "FRACTION_WORDS",
    "NUMBER_WORDS",
    "parse_number",
    "parse_digits",
    "Number",
]

_DEG = math.pi / 180.0
_TURN = 2.0 * math.pi

UNITS: dict[str, tuple[str, float]] = {}
"""Unit word → (SI unit, factor to SI)."""
for _names, _unit, _factor in (
    (("deg", "degs", "degree", "degrees", "°", "º", "degre", "degres"), "rad", _DEG),
    (("rad", "rads", "radian", "radians"), "rad", 1.0),
    (("turn", "turns", "revolution", "revolutions", "rev", "revs", "rotation", "rotations"), "rad", _TURN),
    (("m", "meter", "meters", "metre", "metres"), "m", 1.0),
    (("cm", "cms", "centimeter", "centimeters", "centimetre", "centimetres"), "m", 0.01),
    (("mm", "millimeter", "millimeters", "millimetre", "millimetres"), "m", 0.001),
    (("in", "inch", "inches", "″", '"'), "m", 0.0254),
    (("ft", "foot", "feet"), "m", 0.3048),
):
    for _n in _names:
        UNITS[_n] = (_unit, _factor)

PERCENT_WORDS = frozenset({"%", "percent", "pct", "percents"})

CARDINALS: dict[str, int] = {
    w: i
    for i, w in enumerate(
        "zero one two three four five six seven eight nine ten eleven twelve thirteen fourteen "
        "fifteen sixteen seventeen eighteen nineteen".split()
    )
}
_TENS = {w: 10 * (i + 2) for i, w in enumerate("twenty thirty forty fifty sixty seventy eighty ninety".split())}
CARDINALS.update(_TENS)
CARDINALS["fourty"] = 40
_SCALES = {"hundred": 100, "thousand": 1000}

ORDINALS: dict[str, int] = {
    w: i + 1
    for i, w in enumerate(
        "first second third fourth fifth sixth seventh eighth ninth tenth eleventh twelfth thirteenth "
        "fourteenth fifteenth sixteenth seventeenth eighteenth nineteenth twentieth".split()
    )
}

FRACTION_WORDS: dict[str, int] = {
    "half": 2, "halves": 2, "third": 3, "thirds": 3, "quarter": 4, "quarters": 4, "fourth": 4,
    "fourths": 4, "fifth": 5, "fifths": 5, "sixth": 6, "sixths": 6, "seventh": 7, "sevenths": 7,
    "eighth": 8, "eighths": 8, "ninth": 9, "ninths": 9, "tenth": 10, "tenths": 10,
}  # fmt: skip
"""Denominator words; "third".."tenth" are fractions only after a count ("a third", "two thirds")."""

_UNICODE_FRACTIONS = {
    "½": 0.5, "¼": 0.25, "¾": 0.75, "⅓": 1 / 3, "⅔": 2 / 3, "⅕": 0.2, "⅖": 0.4, "⅗": 0.6,
    "⅘": 0.8, "⅙": 1 / 6, "⅚": 5 / 6, "⅛": 0.125, "⅜": 0.375, "⅝": 0.625, "⅞": 0.875,
}  # fmt: skip

_SIGN_WORDS = frozenset({"minus", "negative"})
NUMBER_WORDS = frozenset(CARDINALS) | frozenset(_SCALES) | frozenset(FRACTION_WORDS) | {"point", "couple"} | _SIGN_WORDS
"""Every word that can start or continue a spelled-out number."""

_DIGIT_WORDS = {w: i for w, i in CARDINALS.items() if i < 10}


class Number:
    """A parsed number: its value and whether it was said as a fraction ("a quarter", "1/3")."""

    __slots__ = ("value", "fraction")

    def __init__(self, value: float, fraction: bool) -> None:
        self.value = value
        self.fraction = fraction


def parse_digits(tok: str) -> float | None:
    """Value of a digit token ("30", "2.5", ".5", "-20", "1/3", "½", "pi/4", "2pi"), or None if it is not one."""
    if "pi" in tok:
        return pi_value(tok)
    c = tok[0]
    if not (c.isdigit() or c in "-.") and tok not in _UNICODE_FRACTIONS:
        return None
    if tok in _UNICODE_FRACTIONS:
        return _UNICODE_FRACTIONS[tok]
    if "/" in tok:
        num, _, den = tok.partition("/")
        try:
            n, d = float(num), float(den)
        except ValueError:
            return None
        return n / d if d != 0 else math.inf
    try:
        return float(tok)
    except ValueError:
        return None


def pi_value(tok: str) -> float | None:
    """Value of a multiple of π as the tokenizer writes it ("pi", "pi/4", "2pi", "3pi/4"), else None."""
    head, _, den = tok.partition("/")
    k = head[:-2]
    if not head.endswith("pi") or (k and not k.replace(".", "", 1).isdigit()) or (den and not den.isdigit()):
        return None
    value = (float(k) if k else 1.0) * math.pi
    return (value / float(den) if float(den) else math.inf) if den else value


def _is_fraction_token(tok: str) -> bool:
    return ("/" in tok and "pi" not in tok) or tok in _UNICODE_FRACTIONS


def parse_number(w: list[str], i: int, n: int) -> tuple[Number, int] | None:
    """Parse a number starting at ``w[i]`` (tokens up to ``n``); return it and the index after it.

    Handles digits and decimals, "1/3", mixed "1 1/2" and "2½", unicode fractions, number words up to
    the thousands ("one hundred and twenty", "twenty-five"), "N point D", fractions said in words
    ("a quarter", "three quarters", "two thirds", "half", "a half", "half a"), "N and a half", and
    "a couple (of)".
    """
    tok = w[i]
    if tok in _SIGN_WORDS:  # "minus 10 degrees", "negative forty five"
        got = parse_number(w, i + 1, n) if i + 1 < n and w[i + 1] not in _SIGN_WORDS else None
        return (Number(-got[0].value, got[0].fraction), got[1]) if got is not None else None
    v = parse_digits(tok)
    if v is not None:
        frac = _is_fraction_token(tok)
        j = i + 1
        if "pi" in tok and j + 1 < n and w[j] == "over":  # "pi over 4"
            den = parse_number(w, j + 1, n)
            if den is not None and den[0].value:
                return Number(v / den[0].value, False), den[1]
        # "1 1/2", "2½": a whole number followed by a fraction token.
        if not frac and j < n and _is_fraction_token(w[j]) and float(v).is_integer():
            extra = parse_digits(w[j])
            if extra is not None:
                v += math.copysign(extra, v) if v else extra
                j += 1
        return _and_a_fraction(w, j, n, Number(v, frac))
    if tok in ("a", "an", "one"):
        # "a quarter", "an eighth", "a half", "a hundred", "a couple", "one third".
        if i + 1 >= n:
            return None
        nxt = w[i + 1]
        if nxt in FRACTION_WORDS:
            j = i + 2
            return _and_a_fraction(w, j, n, Number(1.0 / FRACTION_WORDS[nxt], True))
        if tok != "one" and nxt in _SCALES:
            return _spelled(w, i + 1, n, start=1.0)
        if tok != "one" and nxt == "couple":
            j = i + 2
            if j < n and w[j] == "of":
                j += 1
            return Number(2.0, False), j
        if tok != "one":
            return None
    if tok == "half":
        j = i + 1
        if j < n and w[j] in ("a", "an"):  # "half a turn"
            j += 1
        return Number(0.5, True), j
    if tok == "quarter":  # "a quarter turn" without the article
        return Number(0.25, True), i + 1
    if tok == "couple":
        j = i + 1
        if j < n and w[j] == "of":
            j += 1
        return Number(2.0, False), j
    if tok in CARDINALS or tok in _SCALES:
        return _spelled(w, i, n)
    return None


def _spelled(w: list[str], i: int, n: int, start: float | None = None) -> tuple[Number, int] | None:
    """Spelled-out cardinal from ``w[i]``, then an optional denominator or "point D D".

    Word order is checked so that adjacent separate numbers stay apart: a unit may follow a tens word
    or a scale ("twenty five", "hundred five"), a tens word may follow a scale, and a scale may follow
    anything.
    """
    total = 0.0
    current = start if start is not None else 0.0
    last = "unit" if start is not None else ""  # kind of the previous word: unit, teen, tens, scale
    j = i
    while j < n:
        t = w[j]
        if t in CARDINALS:
            val = CARDINALS[t]
            kind = "tens" if val >= 20 else ("teen" if val >= 10 else "unit")
            if last and not (
                (kind == "unit" and last in ("tens", "scale")) or (kind in ("teen", "tens") and last == "scale")
            ):
                break
            current += val
            last = kind
            j += 1
        elif t in _SCALES and last and last != "scale":
            scale = _SCALES[t]
            if scale >= 1000:
                total = (total + current) * scale
                current = 0.0
            else:
                current = current * scale
            last = "scale"
            j += 1
            # "one hundred and twenty": "and" continues only into a following number word.
            if j + 1 < n and w[j] == "and" and w[j + 1] in CARDINALS:
                j += 1
        else:
            break
    if not last:
        return None
    value = total + current
    # "three quarters", "two thirds", "one fifth".
    if j < n and w[j] in FRACTION_WORDS and value != 0:
        value = value / FRACTION_WORDS[w[j]]
        return _and_a_fraction(w, j + 1, n, Number(value, True))
    if j + 1 < n and w[j] == "point" and w[j + 1] in _DIGIT_WORDS:
        j += 1
        scale = 0.1
        while j < n and w[j] in _DIGIT_WORDS:
            value += _DIGIT_WORDS[w[j]] * scale
            scale /= 10.0
            j += 1
    return _and_a_fraction(w, j, n, Number(value, False))


def _and_a_fraction(w: list[str], j: int, n: int, num: Number) -> tuple[Number, int]:
    """Absorb "and a half" / "and a quarter" after a whole number ("one and a half turns")."""
    if (
        j + 2 < n
        and w[j] == "and"
        and w[j + 1] in ("a", "an", "one")
        and w[j + 2] in FRACTION_WORDS
        and float(num.value).is_integer()
    ):
        return Number(num.value + 1.0 / FRACTION_WORDS[w[j + 2]], num.fraction), j + 3
    return num, j
