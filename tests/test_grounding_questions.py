"""A clarifying question is an answer key: each option, said back as a command, acts on the part it
names, and the options name different parts."""

from __future__ import annotations

import re

import pytest

from artlang_warp.asset import load_asset
from artlang_warp.grounding import Status

VERB = {"door": "open", "drawer": "open", "lid": "open", "button": "press", "handle": "pull", "knob": "turn"}


def _order(res):
    (d,) = [d for d in res.directives if d.actionable]
    return d


@pytest.mark.parametrize("category", ["cabinet", "dresser", "desk", "wardrobe", "microwave", "fridge",
                                      "washing_machine", "oven"])
def test_question_options_round_trip(category):
    asked = 0
    for seed in range(4):
        asset = load_asset(f"procedural:{category}:{seed}")
        kinds = {(p.label or "").split()[-1] for p in asset.graph.parts.values()} & set(VERB)
        for kind in sorted(kinds):
            verb = VERB[kind]
            d = _order(asset.ground(f"{verb} the {kind}"))
            if d.status is not Status.ABSTAINED or not (d.question or "").startswith("Which"):
                continue
            options = re.split(r", | or ", d.question.split(": ", 1)[1].rstrip("?"))
            if len(options) != len(d.candidates):
                continue  # a long list is cut short
            amount = " by 30 degrees" if verb == "turn" else ""
            answers = [_order(asset.ground(f"{verb} {o}{amount}")) for o in options]
            assert all(a.status is Status.EXECUTED for a in answers), (seed, d.question, [a.question for a in answers])
            assert sorted(a.part for a in answers) == sorted(d.candidates), (seed, d.question)
            asked += 1
    assert asked > 0


@pytest.mark.parametrize("category", ["fridge", "cabinet"])
def test_a_plural_with_nothing_before_it_asks_which_ones(category):
    """"Open them" said first names no parts: the question offers each part and all of them, and each
    option said back acts on the part it names."""
    asset = load_asset(f"procedural:{category}:1")
    res = asset.ground("open them")
    d = _order(res)
    assert d.status is Status.ABSTAINED and res.configuration == asset.graph.rest_configuration()
    assert d.question.startswith("Which should I open: ")
    body, every = d.question.split(": ", 1)[1].rstrip("?").rsplit(" or ", 1)
    options = body.split(", ")
    assert every == ("both" if len(options) == 2 else "all of them")
    answers = [_order(asset.ground(f"open {o}")) for o in options]
    assert sorted(a.part for a in answers) == sorted(d.candidates), d.question


@pytest.mark.parametrize("command", ["halfway", "a bit more", "go to 50%", "to the left", "bake at 350"])
def test_a_command_that_names_no_part_asks_which_part(command, partnet_dir):
    """A command with an amount or a direction and no part at all asks which part, listing the parts
    that move (it had asked "What should I do with : open, close, turn or press it?" and "I could not
    find . Did you mean ..."); nothing moves."""
    asset = load_asset(partnet_dir / "44781")
    res = asset.ground(command)
    (d,) = res.directives
    assert d.status is Status.ABSTAINED and d.reason == "the command names no part", d.reason
    assert d.question.startswith("Which part should I move: ") and "the drawer" in d.question, d.question
    assert res.configuration == asset.graph.rest_configuration()


def _movable_labels(asset):
    g = asset.graph
    labels = [g.parts[j.child].label for j in g.movable_joints if g.parts[j.child].label]
    return [lab for lab in labels if labels.count(lab) == 1 and lab.split()[-1] in VERB]


@pytest.mark.parametrize("category", ["cabinet", "dresser", "wardrobe", "fridge", "desk"])
def test_either_of_two_parts_asks_which_and_moves_nothing(category):
    """"Open A or B" with both there: one of them is wanted, not both, so nothing moves and the question
    offers exactly those two; said back, each option moves its own part. With only A there, A moves."""
    checked = 0
    for seed in range(4):
        asset = load_asset(f"procedural:{category}:{seed}")
        labels = _movable_labels(asset)
        for a, b in zip(labels, labels[1:]):
            verb = VERB[a.split()[-1]]
            if VERB[b.split()[-1]] != verb:
                continue
            res = asset.ground(f"{verb} the {a} or the {b}")
            assert res.configuration == res.initial_configuration, res.to_json()
            asked = [d.question for d in res.directives if d.question]
            assert len(asked) == 1 and f"the {a}" in asked[0] and f"the {b}" in asked[0], res.to_json()
            assert all(d.status is Status.ABSTAINED for d in res.directives if d.actionable)
            alone = asset.ground(f"{verb} the {a} or the toaster")
            moved = {j for j, v in alone.configuration.items() if v != alone.initial_configuration[j]}
            assert moved == {asset.ground(f"{verb} the {a}").directives[0].joint}, alone.to_json()
            checked += 1
    assert checked >= 2


def test_or_marks_one_list_and_and_does_not():
    from artlang_warp.language import parse

    assert [d.either for d in parse("open the left door or the right door").directives] == [0, 0]
    assert [d.either for d in parse("open the left or right door, then close the drawer").directives] == [0, 0, None]
    assert [d.either for d in parse("open the left door and the right door").directives] == [None, None]
    assert all(d.either is None for d in parse("don't open the left door or the right door").directives)
