"""Property tests of the typed parser: any string yields a well-formed graph or a ParseError.

Three generators: arbitrary unicode text, sequences of lexicon words (which reach the deep paths:
relations, anaphora, stages, amounts), and known commands under surface changes (case, spacing,
trailing punctuation, politeness) that must not change the graph. Every example is also checked for
the graph's invariants and parses within the hypothesis deadline.
"""

from __future__ import annotations

import json
import math
import sys
import unicodedata
from datetime import timedelta
from pathlib import Path

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))

from parser_cases import FREE_FORM  # noqa: E402

from artlang_warp.config import LIMITS  # noqa: E402
from artlang_warp.errors import ParseError  # noqa: E402
from artlang_warp.language import DirectiveGraph, MagnitudeType, parse  # noqa: E402
from artlang_warp.language import lexicon as lx  # noqa: E402

SETTINGS = settings(max_examples=300, deadline=timedelta(milliseconds=500), derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])  # fmt: skip

_WORDS = sorted(w for w in lx.TAGS if w.strip()) + [
    "drawer", "door", "credenza", "it", "them", "2", "30", "0.5", "1/3", "½", "-5", "1st", "%", "°", "cm", "'s",
    ",", ".", ";", "!", "?", "then", "and", "Ö", "ｄｏｏｒ", "1/0", "9" * 30,
]  # fmt: skip


def _check_graph(text: str, g: DirectiveGraph) -> None:
    """The invariants every parse satisfies."""
    n = len(g.directives)
    assert g.command == text
    norm = unicodedata.normalize("NFC", text)
    for k, d in enumerate(g.directives):
        assert d.id == k
        assert d.head and isinstance(d.head, str)
        assert d.text in norm
        assert 0.0 <= d.confidence <= 1.0
        assert d.stage >= 1
        if d.refers_to is not None:
            assert 0 <= d.refers_to < k and g.directives[d.refers_to].refers_to is None
        assert all(0 <= x < n and x != k for x in d.exclude)
        if d.negated:
            assert not d.actionable
        if d.ordinal is not None:
            assert d.ordinal.index >= 1
        m = d.magnitude
        if m.type is MagnitudeType.ENDPOINT:
            assert m.value is None and m.unit is None
        elif m.pose is not None and m.type is MagnitudeType.ABSOLUTE_METRIC:  # "until it is upright": from the geometry
            assert m.value is None and m.unit is None
        elif m.pose is not None:  # "10 degrees further than the left door": a step from a matched position;
            # "twice as far as the left door": a multiple of it
            assert m.pose == "matched" and m.type in (MagnitudeType.RELATIVE_METRIC, MagnitudeType.RELATIVE_FRACTION,
                                                      MagnitudeType.ABSOLUTE_FRACTION)
            assert m.value is not None and math.isfinite(m.value)
            assert m.type is not MagnitudeType.ABSOLUTE_FRACTION or m.value > 0.0
        else:
            assert m.value is not None and math.isfinite(m.value)
            if m.type in (MagnitudeType.ABSOLUTE_FRACTION, MagnitudeType.RELATIVE_FRACTION):
                assert m.unit == "fraction"
            else:
                # "s": a time said as a setting; "degC"/"deg": a temperature ("set the oven to 180 °C")
                assert m.unit in ("rad", "m", "s", "degC", "deg")
    assert g.stages() == list(range(1, len(g.stages()) + 1))
    for r in g.relations:
        assert 0 <= r.source < n and 0 <= r.target < n and r.source != r.target
        tgt = g.directives[r.target]
        assert not tgt.actionable and tgt.action is None and tgt.magnitude.type is MagnitudeType.ENDPOINT
    json.dumps(g.to_json(), allow_nan=False)


def _parse_or_error(text: str) -> DirectiveGraph | None:
    try:
        g = parse(text)
    except ParseError as exc:
        assert str(exc)  # a clear message
        return None
    _check_graph(text, g)
    return g


@SETTINGS
@given(st.text(max_size=300))
def test_any_text_gives_graph_or_parse_error(text: str) -> None:
    _parse_or_error(text)


@pytest.mark.parametrize("text", [
    "could you plI\x00\x00\x00\x00\x00\x00\x00\x00\x00nsot\x00\x00",  # a typo of "not" last: no place after it
    "open the drawers not",
    "close the doors that are not",
])
def test_inputs_the_fuzzer_found(text: str) -> None:
    """Inputs `make fuzz` found crashing the parser; each gives a graph or a ParseError."""
    _parse_or_error(text)


@SETTINGS
@given(st.lists(st.sampled_from(_WORDS), min_size=1, max_size=40).map(" ".join))
def test_lexicon_word_soup(text: str) -> None:
    g = _parse_or_error(text)
    if g is not None:
        assert parse(text).to_json() == g.to_json()  # deterministic


@SETTINGS
@given(st.lists(st.sampled_from(_WORDS), min_size=1, max_size=4).map(" ".join))
def test_short_word_soup(text: str) -> None:
    # Short commands reach the ends of the token list, where look-ahead must stop.
    _parse_or_error(text)


@SETTINGS
@given(st.lists(st.sampled_from(_WORDS), min_size=1, max_size=30).map("".join))
def test_glued_words(text: str) -> None:
    _parse_or_error(text)


_CHUNKS = ["open", "the drawer", "'s", "below", "the door", "next to", "between", "and", "it", "them", "then",
           ",", "the other one", "halfway", "by 20 degrees", "2 cm more", "the left", "one", "of the fridge",
           "its", "my left", "from the top", "second", "all", "both", "not", "after", "before", "first"]


@settings(max_examples=100, deadline=timedelta(milliseconds=2000), derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.sampled_from(_CHUNKS), min_size=1, max_size=400).map(lambda xs: " ".join(xs)[:2000]))
def test_long_structured_commands(text: str) -> None:
    # Long chains of relations, possessives, coordination and anaphora up to the length limit.
    _parse_or_error(text)


@settings(max_examples=50, deadline=timedelta(milliseconds=2000), derandomize=True)
@given(st.integers(min_value=1, max_value=200), st.sampled_from(["open the door ", "x", "it ", "and ", "9"]))
def test_overlong_is_always_parse_error(extra: int, chunk: str) -> None:
    text = chunk * (LIMITS.max_command_chars // len(chunk) + extra)
    with pytest.raises(ParseError):
        parse(text)


def _structure(g: DirectiveGraph) -> dict:
    js = g.to_json()
    js.pop("command")
    for d in js["directives"]:
        d.pop("text")
    return js


_SURFACE = st.sampled_from([
    str.upper, str.title, lambda s: "  " + s.replace(" ", "   ") + " ", lambda s: s + ".", lambda s: s + "!",
    lambda s: "please " + s, lambda s: "could you " + s + "?", lambda s: s + ", thanks",
])  # fmt: skip
_BASES = [c.text for c in FREE_FORM if c.topic in ("actions", "magnitudes", "referring", "relations", "stages")]


@SETTINGS
@given(st.sampled_from(_BASES), _SURFACE)
def test_surface_changes_keep_the_graph(text: str, change) -> None:
    a = parse(text)
    b = parse(change(text))
    _check_graph(change(text), b)
    assert _structure(b) == _structure(a)
