"""Table-driven tests of the typed parser: each command against its whole expected graph.

The cases live in tests/parser_cases.py (free-form ones written one by one, templated ones generated
from small tables). Besides the graphs, this file checks the error contract, the JSON shape the CLI
prints, determinism, and the CLI module.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from parser_cases import ALL_CASES, FREE_FORM, TEMPLATED, Case  # noqa: E402

from artlang_warp.config import LIMITS  # noqa: E402
from artlang_warp.errors import ParseError  # noqa: E402
from artlang_warp.language import (  # noqa: E402
    Action,
    Direction,
    DirectiveGraph,
    Frame,
    MagnitudeType,
    RelationType,
    Side,
    parse,
)

VALUE_TOL = 1e-9
_BANDS = {"high": (0.9, 1.0), "mid": (0.5, 0.9), "low": (0.0, 0.5), "any": (0.0, 1.0)}


def _check(case: Case) -> None:
    g = parse(case.text)
    got = [d.to_json() for d in g.directives]
    summary = json.dumps(g.to_json()["directives"], indent=None)[:2000]
    assert len(got) == len(case.directives), f"{len(got)} directives, expected {len(case.directives)}: {summary}"
    for k, (d, e) in enumerate(zip(g.directives, case.directives)):
        where = f"directive {k} of {case.text!r}: {d.to_json()}"
        assert d.id == k
        assert (d.action.value if d.action else None) == e.action, where
        assert d.head == e.head, where
        assert d.modifiers == list(e.mods), where
        if e.ordinal is None:
            assert d.ordinal is None, where
        else:
            assert d.ordinal is not None, where
            assert (d.ordinal.index, d.ordinal.from_.value) == tuple(e.ordinal[:2]), where
            if len(e.ordinal) > 2:
                assert d.ordinal.explicit == e.ordinal[2], where
        assert (d.direction.value if d.direction else None) == e.direction, where
        mtype, mval, munit = e.mag
        assert d.magnitude.type.value == mtype, where
        if mval is None:
            assert d.magnitude.value is None, where
        else:
            assert d.magnitude.value is not None and math.isclose(d.magnitude.value, mval, rel_tol=1e-9,
                                                                  abs_tol=VALUE_TOL), where
        assert d.magnitude.unit == munit, where
        assert d.frame.value == e.frame, where
        assert d.stage == e.stage, where
        assert d.actionable == e.act, where
        assert d.plural == e.plural, where
        lo, hi = _BANDS[e.conf]
        assert lo <= d.confidence <= hi and (d.confidence < hi or hi == 1.0), f"confidence {d.confidence}: {where}"
        assert d.refers_to == e.ref, where
        assert d.exclude == list(e.excl), where
        if e.attrs is not None:
            assert d.attributes == list(e.attrs), where
        if e.owner is not None:
            assert d.owner == e.owner, where
        if e.count is not None:
            assert d.count == e.count, where
        if e.sup is not None:
            assert d.superlative == e.sup, where
        if e.neg is not None:
            assert d.negated == e.neg, where
        if e.vague is not None:
            assert d.magnitude.vague == e.vague, where
        assert d.stride == e.stride, where
        assert d.in_turn == e.in_turn, where
    rels = sorted((r.source, r.target, r.relation.value) for r in g.relations)
    want = sorted((r.source, r.target, r.relation) for r in case.relations)
    assert rels == want, f"relations of {case.text!r}: {rels}, expected {want}"


@pytest.mark.parametrize("case", ALL_CASES, ids=[c.id for c in ALL_CASES])
def test_case(case: Case) -> None:
    _check(case)


def test_case_counts() -> None:
    # The issue asks for at least 300 commands; every bullet has free-form cases.
    assert len({c.text for c in ALL_CASES}) >= 300
    topics = {c.topic for c in FREE_FORM}
    assert {"actions", "magnitudes", "referring", "frames", "relations", "stages", "anaphora", "plurals",
            "robustness", "general"} <= topics
    assert len(TEMPLATED) >= 100


# ------------------------------------------------------------------------------------------------
# Errors: a clear ParseError, never another exception.

@pytest.mark.parametrize("bad", ["", "   ", "\n\t", "?!...", "😀😀", "—"])
def test_empty_or_wordless_is_parse_error(bad: str) -> None:
    with pytest.raises(ParseError):
        parse(bad)


def test_overlong_is_parse_error() -> None:
    text = "open the door " * (LIMITS.max_command_chars // 14 + 1)
    assert len(text) > LIMITS.max_command_chars
    with pytest.raises(ParseError, match="limit"):
        parse(text)
    parse(text[: LIMITS.max_command_chars])  # at the limit it parses


@pytest.mark.parametrize("bad", [None, 42, b"open the door", ["open"]])
def test_not_text_is_parse_error(bad) -> None:
    with pytest.raises(ParseError, match="str"):
        parse(bad)  # type: ignore[arg-type]


def test_infinite_amount_is_parse_error() -> None:
    with pytest.raises(ParseError, match="finite"):
        parse("open the door by " + "9" * 400 + " degrees")


@pytest.mark.parametrize("text", ["x's " * 499, "open the drawer below the door next to the fridge " * 38,
                                  "the " + "left and right and " * 100 + "doors", "open it, " * 220])
def test_long_chains_stay_bounded(text: str) -> None:
    # Possessive and relation chains are cut at ParserConfig.max_relation_depth: no recursion error.
    parse(text[: LIMITS.max_command_chars])


def test_possessives_compose() -> None:
    d = parse("open the cabinet's door's handle").directives
    assert [(x.head, x.owner, x.frame) for x in d] == [("handle", "cabinet door", Frame.OBJECT)]


@pytest.mark.parametrize("command,name", [
    ("turn the dial to cotton", "cotton"), ("set the washer to the delicates program", "delicates"),
    ("turn the knob to quick wash", "quick wash"), ("set the microwave to defrost", "defrost"),
    ("turn the knob to grill", "grill"), ("turn the knob to the grill setting", "grill"),
])
def test_a_setting_said_by_its_name_keeps_the_name(command: str, name: str) -> None:
    (d,) = parse(command).directives
    m = d.magnitude
    assert (m.type, m.pose, m.setting) == (MagnitudeType.ABSOLUTE_METRIC, "setting", name)
    assert d.to_json()["magnitude"]["setting"] == name


@pytest.mark.parametrize("command,closing", [
    ("close the door halfway", True), ("close the door a third of the way", True),
    ("close the door most of the way", True), ("close the door to 70%", False), ("open the door halfway", False),
    ("close the door a little", False),
])
def test_a_fraction_of_the_way_to_closed_is_marked(command: str, closing: bool) -> None:
    # the target stage must not open a part back to such a point; "to 70%" is a position said outright
    (d,) = parse(command).directives
    assert d.magnitude.closing is closing
    assert d.to_json()["magnitude"].get("closing", False) is closing


@pytest.mark.parametrize("command", [
    "close all the drawers except the middle one, then open it halfway",
    "open every drawer but the bottom one and then open it halfway",
])
def test_it_after_a_plural_with_one_exception_is_the_exception(command: str) -> None:
    # "it" is singular: the one part the plural left out, not the plural ("them")
    g = parse(command)
    plural = next(d for d in g.directives if d.actionable and d.plural)
    (left_out,) = [d for d in g.directives if d.id in plural.exclude]
    it = g.directives[-1]
    assert it.stage == 2 and it.refers_to == left_out.id


def test_it_after_a_plural_with_two_exceptions_is_the_plural() -> None:
    g = parse("open the drawers except the top one and the bottom one, then close it")
    assert g.directives[-1].refers_to == g.directives[0].id


@pytest.mark.parametrize("command", ["open the left and right doors by 20 and 40 and",
                                     "open the left and right doors by 20, 40,", "open the doors by 20 and 40 degrees,"])
def test_an_amount_list_that_trails_off_parses(command: str) -> None:
    parse(command)  # an amount list that ends in "and" / "," read past the end


def test_it_after_a_plural_alone_is_the_plural() -> None:
    g = parse("open all the drawers, then close it")
    assert g.directives[-1].refers_to == g.directives[0].id


@pytest.mark.parametrize("command, some, count", [
    ("open the drawer if any door is open", True, None), ("open the drawer unless a door is open", True, None),
    ("open the drawer only if both doors are closed", False, 2),
    ("open the drawer if the doors are closed", False, None),
])
def test_a_condition_on_a_set_says_whether_one_will_do(command: str, some: bool, count) -> None:
    g = parse(command)
    order = g.directives[0]
    asked = g.directives[order.condition]
    assert asked.asks and asked.plural and (asked.some, asked.count) == (some, count)
    assert asked.to_json()["some"] is some


@pytest.mark.parametrize("command", ["how many drawers are there?", "how many drawers are open?"])
def test_how_many_asks_about_each_part(command: str) -> None:
    # answered for every drawer, where it stands (it had asked what to do with each)
    (d,) = parse(command).directives
    assert (d.head, d.plural, d.asks, d.action) == ("drawer", True, True, None)


def test_greeting_has_no_directives() -> None:
    g = parse("thanks!")
    assert g.directives == [] and g.relations == [] and g.stages() == []


# ------------------------------------------------------------------------------------------------
# The JSON shape of ``artlang parse --json`` and the dataclass contract.

_KEYS = {"id", "text", "head", "modifiers", "ordinal", "action", "direction", "magnitude", "frame", "stage",
         "actionable", "plural", "confidence"}


def test_json_shape() -> None:
    g = parse("could you open the second drawer from the top below the fridge's left door 20% more, then close it")
    js = json.loads(json.dumps(g.to_json()))
    assert set(js) >= {"command", "directives", "relations"}
    assert js["command"] == g.command
    for d in js["directives"]:
        assert set(d) >= _KEYS
        assert isinstance(d["id"], int) and isinstance(d["text"], str) and isinstance(d["head"], str)
        assert all(isinstance(m, str) for m in d["modifiers"])
        if d["ordinal"] is not None:
            assert isinstance(d["ordinal"]["index"], int)
            assert d["ordinal"]["from"] in {"left", "right", "top", "bottom", "front", "back"}
        assert d["action"] in {"open", "close", "turn", "press", "move", None}
        assert d["direction"] in {"left", "right", "up", "down", "in", "out", None}
        m = d["magnitude"]
        assert m["type"] in {t.value for t in MagnitudeType}
        assert m["value"] is None or isinstance(m["value"], float)
        assert m["unit"] in {"fraction", "rad", "m", "s", None}
        assert d["frame"] in {"camera", "user", "object"}
        assert isinstance(d["stage"], int) and d["stage"] >= 1
        assert isinstance(d["actionable"], bool) and isinstance(d["plural"], bool)
        assert 0.0 <= d["confidence"] <= 1.0
    for r in js["relations"]:
        assert set(r) >= {"source", "target", "relation"}
        assert r["relation"] in {t.value for t in RelationType}
    assert js["directives"][0]["ordinal"] == {"index": 2, "from": "top", "explicit": True}
    assert js["directives"][0]["magnitude"] == {"type": "relative_fraction", "value": 0.2, "unit": "fraction",
                                                "vague": False}
    assert js["relations"][0] == {"source": 0, "target": 1, "relation": "below", "frame": "camera"}


def test_enums_are_str_enums() -> None:
    assert Action.OPEN == "open" and Direction.IN == "in" and Frame.OBJECT == "object"
    assert MagnitudeType.RELATIVE_METRIC == "relative_metric" and Side.TOP == "top"
    assert RelationType.ATTACHED_TO == "attached_to"


def test_graph_api() -> None:
    g = parse("open the left door, then close the drawer below it")
    assert isinstance(g, DirectiveGraph)
    assert g.stages() == [1, 2]
    assert [d.id for d in g.actionable()] == [0, 1]
    d = g.directives[0]
    assert d.query_text == "door"
    small = parse("open the small glass door on the left").directives[0]
    assert small.query_text == "small glass door"
    assert parse("open the fridge's freezer drawer").directives[0].query_text == "fridge freezer drawer"


def test_metric_values_are_si() -> None:
    assert parse("open the door to 90 degrees").directives[0].magnitude.value == pytest.approx(math.pi / 2)
    assert parse("open the drawer 25 mm").directives[0].magnitude.value == pytest.approx(0.025)
    assert parse("open the drawer 1 inch more").directives[0].magnitude.value == pytest.approx(0.0254)


def test_deterministic_and_fresh_objects() -> None:
    a = parse("open both doors halfway, then close them")
    b = parse("open both doors halfway, then close them")
    assert a.to_json() == b.to_json()
    a.directives[0].modifiers.append("left")
    assert parse("open both doors halfway, then close them").directives[0].modifiers == []


def test_text_is_the_span_as_written() -> None:
    g = parse("Open the Fridge's LEFT door and the drawer below it")
    assert [d.text for d in g.directives] == ["the Fridge's LEFT door", "the drawer below it", "it"]


# ------------------------------------------------------------------------------------------------
# CLI module (registered by artlang_warp.cli.main as ``artlang parse``).

def _run_cli(argv: list[str], capsys) -> tuple[int, str]:
    import argparse

    from artlang_warp.cli import parse_cmd

    p = argparse.ArgumentParser()
    parse_cmd.add_arguments(p)
    rc = parse_cmd.run(p.parse_args(argv))
    return rc, capsys.readouterr().out


def test_cli_json(capsys) -> None:
    rc, out = _run_cli(["open the drawer below the left door halfway", "--json"], capsys)
    assert rc == 0
    js = json.loads(out)
    assert js["directives"][0]["magnitude"]["value"] == 0.5
    assert js["relations"] == [{"source": 0, "target": 1, "relation": "below", "frame": "camera"}]


def test_cli_table(capsys) -> None:
    rc, out = _run_cli(["open", "the", "left", "door,", "then", "close", "it"], capsys)
    assert rc == 0
    assert "command: open the left door, then close it" in out
    assert "close" in out and "= #0" in out


def test_cli_error_is_parse_error(capsys) -> None:
    with pytest.raises(ParseError):
        _run_cli(["   "], capsys)


# ------------------------------------------------------------------------------------------------
# Agreement with the procedural command dataset's ground-truth graphs (artlang_warp.data.commands),
# written by a generator independent of the parser: commands the parser has never seen.

def _key(d: dict) -> tuple:
    m = d["magnitude"]
    return (d["action"], d["head"], tuple(d["modifiers"]),
            (d["ordinal"]["index"], d["ordinal"]["from"]) if d["ordinal"] else None, d["direction"], m["type"],
            None if m["value"] is None else round(m["value"], 6), d["frame"], d["stage"], d["actionable"],
            d["plural"])  # fmt: skip


def test_agrees_with_procedural_dataset() -> None:
    commands = pytest.importorskip("artlang_warp.data.commands")
    records = commands.generate(seed=11, n_objects=12, n_commands=400)
    assert len(records) >= 300
    bad = []
    for r in records:
        got = parse(r["command"]).to_json()
        same = [_key(d) for d in got["directives"]] == [_key(d) for d in r["graph"]["directives"]]
        rels = sorted((x["source"], x["target"], x["relation"]) for x in got["relations"])
        want = sorted((x["source"], x["target"], x["relation"]) for x in r["graph"]["relations"])
        if not (same and rels == want):
            bad.append(r["command"])
    assert len(bad) <= 0.02 * len(records), bad[:10]


@pytest.mark.parametrize("command,unless,state,about", [
    ("open the left door only if the drawer is closed", False, "close", ("drawer", [])),
    ("open the right door unless the drawer is open", True, "open", ("drawer", [])),
    ("if the left door is open, close the right door", False, "open", ("door", ["left"])),
    ("open the left door if the right one is closed", False, "close", ("door", ["right"])),
])
def test_a_condition_on_another_part_gates_the_order(command: str, unless: bool, state: str, about: tuple) -> None:
    """The order keeps its own part and is gated by a question about the other one, asked in its stage."""
    g = parse(command)
    (order,) = [d for d in g.directives if not d.asks]
    (asked,) = [d for d in g.directives if d.asks]
    assert (order.condition, order.unless, asked.complement, asked.stage) == (asked.id, unless, state, order.stage)
    assert order.head == "door" and (asked.head, asked.modifiers) == about
    assert g.command == command and all(d.text in command for d in g.directives)


def test_a_lone_condition_is_a_question() -> None:
    (d,) = parse("if the drawer is open").directives
    assert d.asks and d.head == "drawer"


@pytest.mark.parametrize("command, subjects", [
    ("open the left drawer if the left and middle doors are closed", ["the left door", "the middle door"]),
    ("open the right drawer if the left drawer and the left door are closed", ["the left drawer", "the left door"]),
])
def test_a_condition_on_two_named_parts_asks_about_each(command: str, subjects: list[str]) -> None:
    # each is a question gating the order (the "are closed" had become an order to close both)
    g = parse(command)
    order = g.directives[0]
    assert order.action.value == "open" and order.head == "drawer"
    asked = []
    q = g.directives[order.condition]
    while True:
        assert q.asks
        asked.append(q.text)
        if q.condition is None:
            break
        q = g.directives[q.condition]
    assert sorted(asked) == sorted(subjects)
    assert [d for d in g.directives if not d.asks] == [order]


def test_unless_two_named_parts_are_open_gates_on_each() -> None:
    # "unless A and B are open": either one open stops the order, as "unless the doors are open" does
    g = parse("open the drawer unless the left and middle doors are open")
    order = g.directives[0]
    first = g.directives[order.condition]
    second = g.directives[first.condition]
    assert order.unless and first.unless and {first.text, second.text} == {"the left door", "the middle door"}


@pytest.mark.parametrize("command", ["open the following drawers: the top one and the bottom one",
                                     "open these drawers: the top drawer and the bottom drawer"])
def test_a_plural_that_opens_a_list_names_only_the_listed_parts(command: str) -> None:
    # "the following drawers" was an order on every drawer, before the listed ones
    g = parse(command)
    assert [(d.text, d.head, d.stage, d.action.value) for d in g.directives] == [
        (g.directives[0].text, "drawer", 1, "open"), (g.directives[1].text, "drawer", 1, "open")]
    assert [d.modifiers for d in g.directives] == [["top"], ["bottom"]]
    assert not any(d.plural for d in g.directives)


@pytest.mark.parametrize("command, phrase", [
    ("which drawer is the biggest?", "the biggest drawer"), ("which is the widest door?", "the widest door"),
    ("which of the doors is the smallest", "the smallest door"), ("which door is the leftmost?", "the leftmost door"),
])
def test_which_with_a_superlative_asks_about_the_one_part(command: str, phrase: str) -> None:
    # it asked what to do with every drawer, twice
    (d,) = parse(command).directives
    assert (d.text, d.asks, d.complement, d.plural, d.action) == (phrase, True, "which", False, None)


@pytest.mark.parametrize("command", ["which drawer is open?", "which door should I open", "which one"])
def test_other_which_questions_are_not_superlatives(command: str) -> None:
    assert all(d.complement != "which" for d in parse(command).directives)


@pytest.mark.parametrize("command", ["how many doors does the dresser have?", "how many drawers does it have",
                                     "how many knobs do the doors have"])
def test_how_many_of_an_object_asks_about_the_parts_only(command: str) -> None:
    # "does the dresser have" had become a second question, about the dresser
    (d,) = parse(command).directives
    assert d.asks and d.plural and d.head in ("door", "drawer", "knob")
