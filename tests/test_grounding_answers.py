"""A question about a part's state ("is the left door open?") moves nothing and answers where it stands."""

from __future__ import annotations

import pytest

from artlang_warp.asset import load_asset
from artlang_warp.grounding import Status
from artlang_warp.language import parse


@pytest.fixture(scope="module")
def cabinet(partnet_dir):
    return load_asset(partnet_dir / "44781")  # two doors below a drawer


AJAR = {"joint_1": 0.6}  # the left door 34° open


@pytest.mark.parametrize("command, answers", [
    ("is the left door open?", ["yes: the left door is 38% open (34.38°)"]),
    ("is the right door open", ["no: the right door is closed"]),
    ("is the drawer shut?", ["yes: the drawer is closed"]),
    ("are the doors closed?", ["yes: the right door is closed", "no: the left door is 38% open (34.38°)"]),
    ("is the cabinet open?", ["no: the right door is closed", "yes: the left door is 38% open (34.38°)",
                              "no: the drawer is closed"]),
    # "which ... is open?" and "any" ask about every part of the kind ("which drawers are open?" opened them)
    ("which door is open?", ["no: the right door is closed", "yes: the left door is 38% open (34.38°)"]),
    ("which doors are open?", ["no: the right door is closed", "yes: the left door is 38% open (34.38°)"]),
    ("what door is open", ["no: the right door is closed", "yes: the left door is 38% open (34.38°)"]),
    ("are any doors open?", ["no: the right door is closed", "yes: the left door is 38% open (34.38°)"]),
    ("is any door closed?", ["yes: the right door is closed", "no: the left door is 38% open (34.38°)"]),
    ("what is open?", ["no: the right door is closed", "yes: the left door is 38% open (34.38°)",
                       "no: the drawer is closed"]),
    ("is anything open?", ["no: the right door is closed", "yes: the left door is 38% open (34.38°)",
                           "no: the drawer is closed"]),
])
def test_a_question_moves_nothing_and_answers(cabinet, command, answers):
    res = cabinet.ground(command, state=AJAR)
    assert [d.reason for d in res.directives] == [f"a question, not an order: {a}" for a in answers], res.to_json()
    assert all(d.status is Status.REJECTED and d.target is None for d in res.directives)
    assert res.configuration == cabinet.graph.configuration(AJAR)


@pytest.mark.parametrize("command, answers", [
    ("how far is the left door open?", ["the left door is 38% open (34.38°)"]),
    ("how much is the drawer open", ["the drawer is closed"]),
    ("what angle is the left door at?", ["the left door is 38% open (34.38°)"]),
    ("how far are the doors open?", ["the right door is closed", "the left door is 38% open (34.38°)"]),
])
def test_how_far_a_part_stands_is_answered_not_done(cabinet, command, answers):
    """"How far is the left door open?" answers where it stands (it had been read as "open the left
    door far": rejected as an opening past its end, or done)."""
    res = cabinet.ground(command, state=AJAR)
    assert [d.reason for d in res.directives] == [f"a question, not an order: {a}" for a in answers], res.to_json()
    assert all(d.status is Status.REJECTED and d.target is None for d in res.directives)
    assert res.configuration == cabinet.graph.configuration(AJAR)
    assert all(d.asks and d.action is None for d in parse(command).directives)


def test_asking_is_not_a_polite_order(cabinet):
    for command in ("is it possible to open the drawer?", "can you open the drawer?"):
        (d,) = cabinet.ground(command).directives
        assert d.status is Status.EXECUTED and d.target.openness == pytest.approx(1.0), command
    assert [d.asks for d in parse("is the button pressed?").directives] == [True]
    assert not any(d.asks for d in parse("the door is open, close it").directives)  # a statement: a goal


@pytest.mark.parametrize("spec", ["procedural:laptop:0", "procedural:wardrobe:0"])
def test_a_question_about_what_is_not_there_finds_nothing(spec):
    """"Are the drawers closed?" of a laptop or a wardrobe without drawers: nothing matches (it crashed on
    the fixed body), and the answer says so ("how many doors does it have?" of none had asked what to do
    with doors); "is the body open?" says it does not move."""
    asset = load_asset(spec)
    for command in ("are the drawers closed", "how many drawers does it have?"):
        (d,) = asset.ground(command).directives
        assert d.status is Status.REJECTED and d.question is None, (command, d)
        assert d.reason == "a question, not an order: I see no drawers on it"
    (d,) = asset.ground("is the body open?").directives
    assert d.status is Status.REJECTED and d.reason.endswith("it is fixed and does not move"), d


def test_a_control_whose_on_position_is_unknown_says_where_it_stands(partnet_dir):
    oven = load_asset(partnet_dir / "101773")
    res = oven.ground("is the left knob on?", state={"joint_1": 0.6})
    (d,) = res.directives
    assert d.reason == "a question, not an order: the left knob stands at 34.38°: I cannot tell whether that is on"
    assert res.configuration == oven.graph.configuration({"joint_1": 0.6})


@pytest.mark.parametrize("command, part, openness", [
    ("left door 30°", "link_1", 1 / 3), ("left door: 45 degrees", "link_1", 0.5), ("the drawer 22 cm", "link_2", 0.5),
    ("the drawer, open it", "link_2", 1.0), ("the right door, close it", "link_0", 0.0),
])
def test_a_terse_order_sets_the_part_and_a_topic_is_not_an_order(cabinet, command, part, openness):
    """With no verb, an amount sets the part to it ("left door 30°" had asked what to do with the left
    door); a part named before an order on "it" ("the drawer, open it") is that order's part, not an
    order of its own (it had asked what to do with the drawer, then opened it)."""
    res = cabinet.ground(command, state={"joint_0": 1.0})
    assert [(d.status, d.part) for d in res.directives] == [(Status.EXECUTED, part)], res.to_json()
    assert res.directives[0].target.openness == pytest.approx(openness, abs=1e-3)


def test_a_state_no_joint_tells_is_said_so(cabinet):
    """"Is the drawer empty?" says it cannot tell, and where the drawer stands (it had asked what to do
    with the drawer and with "empty"); an order on such a condition asks whether to go on."""
    (d,) = cabinet.ground("is the drawer empty?", state=AJAR).directives
    assert d.status is Status.REJECTED and d.reason == (
        "a question, not an order: I cannot tell whether the drawer is empty, only where it stands: the drawer is closed")
    for command, part in (("open the left door if the drawer is empty", "link_1"),
                          ("open the drawer provided it's empty", "link_2")):
        res = cabinet.ground(command)
        order = next(r for r in res.directives if r.status is not Status.REJECTED)
        assert order.status is Status.ABSTAINED and order.part == part, res.to_json()
        assert order.question.startswith("I cannot tell whether the drawer is empty. Should I open")
        assert res.configuration == cabinet.graph.rest_configuration()
