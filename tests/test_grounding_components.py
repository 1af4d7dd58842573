"""Components modelled inside a part's own mesh: most PartNet doors and drawers carry their handle in
their own link, and "the handle" names that door or drawer."""

from __future__ import annotations

import re

import pytest

from artlang_warp.asset import load_asset
from artlang_warp.exporters import export_urdf
from artlang_warp.grounding import Status


def _acted(res):
    return [(d.part, d.status) for d in res.directives if d.actionable]


@pytest.fixture(scope="module")
def chest(partnet_dir):
    return load_asset(partnet_dir / "45261")  # five drawers, each with its handle in its own link


@pytest.fixture(scope="module")
def cabinet(partnet_dir):
    return load_asset(partnet_dir / "45213")  # a door with a handle; two drawers without one


def test_visual_parts_are_kept_and_round_trip_through_the_urdf_export(partnet_dir, tmp_path):
    asset = load_asset(partnet_dir / "44781")
    parts = asset.graph.parts
    assert parts["link_0"].attributes["visual_parts"] == "cabinet door surface,handle"
    assert "handle" in parts["link_2"].attributes["visual_parts"].split(",")
    back = load_asset(export_urdf(asset, tmp_path / "cabinet.urdf"))
    by_label = {p.attributes.get("visual_parts") for p in back.graph.parts.values()}
    assert "cabinet door surface,handle" in by_label


def test_the_handle_is_the_part_that_carries_it(partnet_dir):
    microwave = load_asset(partnet_dir / "7167")  # one handle, in the door's link
    for command in ("pull the handle", "grab the handle and open the door", "pull the handle of the door"):
        res = microwave.ground(command)
        assert _acted(res) == [("link_0", Status.EXECUTED)], (command, res.to_json())
        assert res.configuration["joint_0"] > 0.5


def test_handles_in_a_column_are_told_apart_by_place(chest):
    top, second = chest.ground("pull the top handle"), chest.ground("grab the second handle from the top and pull it")
    assert _acted(top) == [("link_0", Status.EXECUTED)]
    assert _acted(second) == [("link_1", Status.EXECUTED)]
    assert len(_acted(chest.ground("pull the handles"))) == 5


def test_a_host_without_that_component_is_not_its_own(cabinet):
    """The drawers of 45213 have no handle and its door has no knob: neither is made up."""
    res = cabinet.ground("pull the handle of the top drawer")
    (d,) = [d for d in res.directives if d.actionable]
    assert d.status is Status.ABSTAINED
    assert d.question.startswith("I found no handle attached to the top drawer.")
    assert res.configuration == cabinet.graph.rest_configuration()
    knob = cabinet.ground("turn the knob on the door")
    assert [d.status for d in knob.directives if d.actionable] == [Status.ABSTAINED]
    assert _acted(cabinet.ground("pull the door handle")) == [("link_0", Status.EXECUTED)]


def test_a_named_host_still_wins_over_a_handle_elsewhere(partnet_dir):
    cabinet = load_asset(partnet_dir / "44781")  # two doors and a drawer, all with handles
    assert _acted(cabinet.ground("pull the drawer handle")) == [("link_2", Status.EXECUTED)]
    assert _acted(cabinet.ground("pull the handle on the left door")) == [("link_1", Status.EXECUTED)]
    door = [d for d in cabinet.ground("pull the door handle").directives if d.actionable]
    assert [d.status for d in door] == [Status.ABSTAINED]  # two doors: which one
    assert "left door" in door[0].question and "drawer" not in door[0].question


def test_a_handle_with_a_link_of_its_own_comes_first(partnet_dir):
    fridge = load_asset(partnet_dir / "12036")  # handle links fixed to the doors
    res = fridge.ground("pull the handle on the bottom door")
    assert _acted(res) == [("handle_link_0", Status.EXECUTED)]


def test_turning_a_handle_in_a_doors_mesh_is_rejected_like_one_fixed_to_it(partnet_dir):
    cabinet = load_asset(partnet_dir / "44781")
    (d,) = [d for d in cabinet.ground("turn the handle of the left door").directives if d.actionable]
    assert d.status is Status.REJECTED and d.reason.endswith("has no joint of its own; it moves with the door")
    fixed = load_asset("procedural:cabinet:0")  # handle links fixed to the doors say the same
    (d,) = [d for d in fixed.ground("turn the left door handle").directives if d.actionable]
    assert d.status is Status.REJECTED and d.reason.endswith("it moves with the left door")


def test_handles_named_by_their_hosts_in_the_plural():
    """On procedural:cabinet:0 three doors and the right drawer have handles, the left drawer none."""
    cabinet = load_asset("procedural:cabinet:0")
    res = cabinet.ground("pull the door handles")
    assert sorted(p for p, s in _acted(res) if s is Status.EXECUTED) == \
        ["left_door_handle", "middle_door_handle", "right_door_handle"]
    marks = [d for d in res.directives if not d.actionable]
    assert sorted(d.part for d in marks) == ["left_door", "middle_door", "right_door"]
    assert all(d.status is Status.EXECUTED for d in marks)  # each handle's door, not a question
    assert _acted(cabinet.ground("pull the handles of the drawers")) == [("right_drawer_handle", Status.EXECUTED)]
    assert len(_acted(cabinet.ground("pull the handles"))) == 4  # a drawer handle is a handle too
    both = [d for d in cabinet.ground("pull both door handles").directives if d.actionable]
    assert [d.status for d in both] == [Status.ABSTAINED] and both[0].question.startswith("Which 2")


@pytest.mark.parametrize("pid", ["44781", "46108"])
def test_which_handle_options_said_back_pull_that_part(partnet_dir, pid):
    asset = load_asset(partnet_dir / pid)
    (d,) = [d for d in asset.ground("pull the handle").directives if d.actionable]
    assert d.status is Status.ABSTAINED and d.question.startswith("Which handle: ")
    options = re.split(r", | or ", d.question.split(": ", 1)[1].rstrip("?"))
    assert all(o.endswith(" handle") for o in options) and len(options) == len(d.candidates)
    answers = [_acted(asset.ground(f"pull {o}")) for o in options]
    assert all(len(a) == 1 and a[0][1] is Status.EXECUTED for a in answers), (d.question, answers)
    assert sorted(a[0][0] for a in answers) == sorted(d.candidates)


def test_the_drawer_with_a_handle_is_the_one_that_has_one():
    cabinet = load_asset("procedural:cabinet:0")  # only the right drawer has a handle
    for command in ("open the drawer with a handle", "open the drawer that has a handle",
                    "open all the drawers with a handle"):
        assert _acted(cabinet.ground(command)) == [("right_drawer", Status.EXECUTED)], command
    every = cabinet.ground("open every door that has a handle")  # each on a handle of its own
    assert sorted(_acted(every)) == [(f"{s}_door", Status.EXECUTED) for s in ("left", "middle", "right")]


@pytest.mark.parametrize("phrase", ["without a handle", "with no handle", "that has no handle",
                                    "that doesn't have a handle", "that does not have a handle",
                                    "that doesnt have a handle"])
def test_the_drawer_without_a_handle_is_the_one_that_has_none(phrase):
    from artlang_warp.language import parse

    g = parse(f"open the drawer {phrase}")
    order, handle = g.directives
    assert order.lacks == [handle.id] and handle.negated and not handle.actionable and not g.relations
    cabinet = load_asset("procedural:cabinet:0")  # only the right drawer has a handle
    assert _acted(cabinet.ground(f"open the drawer {phrase}")) == [("left_drawer", Status.EXECUTED)]


def test_nothing_without_what_every_candidate_carries():
    cabinet = load_asset("procedural:cabinet:0")  # every door has a handle
    res = cabinet.ground("open the doors without handles")
    assert [s for _, s in _acted(res)] == [Status.ABSTAINED]
    assert res.configuration == cabinet.graph.rest_configuration()
    # a kind the asset does not have rules nothing out: the drawers still tie
    (d,) = [d for d in cabinet.ground("open the drawer without a knob").directives if d.actionable]
    assert d.status is Status.ABSTAINED and d.question.startswith("Which drawer")
    # "all the doors without the left one" is an exception, not a missing part
    from artlang_warp.language import parse

    order = parse("open all the doors without the left one").directives[0]
    assert order.exclude and not order.lacks


def test_the_cli_says_what_a_drawer_without_a_handle_is_without(capsys):
    from artlang_warp.cli.main import main

    assert main(["ground", "procedural:cabinet:0", "open the drawer without a handle"]) == 0
    rows = capsys.readouterr().out.splitlines()
    assert any(r.split()[2:4] == ["executed", "left_drawer"] for r in rows[2:])
    assert [r.split()[3] for r in rows if r.endswith("not on it")] == \
        ["left_door_handle", "middle_door_handle", "right_door_handle", "right_drawer_handle"]
