"""Commands that describe an arrangement the asset does not have abstain instead of acting elsewhere."""

from __future__ import annotations

import math
import re
from dataclasses import replace

import numpy as np
import pytest

from artlang_warp.asset import load_asset
from artlang_warp.config import DEFAULT_GROUNDING
from artlang_warp.grounding import Status, ground, scene_for
from artlang_warp.grounding.arrangement import describe, relation_holds
from artlang_warp.language import RelationType, parse
from artlang_warp.language.graph import Frame

HOSTS = re.compile(r"(left|right|middle|top|bottom) (door|drawer)")


def _actionable(res):
    ds = [d for d in res.directives if d.actionable]
    assert len(ds) == 1, res.to_json()
    return ds[0]


def _landmark(res):
    ds = [d for d in res.directives if not d.actionable]
    assert len(ds) == 1, res.to_json()
    return ds[0]


@pytest.mark.parametrize("category", ["cabinet", "wardrobe", "fridge", "dresser", "nightstand"])
def test_handle_of_a_named_host_opens_its_handle_or_abstains(category):
    """Over many generated assets: "open the <side> door handle" acts on the handle mounted on that
    door when it has one, and otherwise abstains, moving nothing and naming the door it looked on."""
    seen = {True: 0, False: 0}
    for seed in range(10):
        asset = load_asset(f"procedural:{category}:{seed}")
        parts = asset.graph.parts
        for name, part in parts.items():
            if not HOSTS.fullmatch(part.label or ""):
                continue
            handles = [n for n, p in parts.items() if (p.label or "").endswith("handle")
                       and name in asset.graph.path_to_root(n)]
            res = asset.ground(f"open the {part.label} handle")
            d = _actionable(res)
            seen[bool(handles)] += 1
            if handles:
                assert d.status is Status.EXECUTED and d.part in handles, (seed, part.label, res.to_json())
            else:
                assert d.status is Status.ABSTAINED, (seed, part.label, res.to_json())
                assert f"no handle attached to the {part.label}" in d.question
                assert res.configuration == asset.graph.rest_configuration()
                assert _landmark(res).part == name
    assert seen[True] > 0


def test_missing_handle_offers_the_host_and_the_nearest_reading():
    asset = load_asset("procedural:fridge:4")  # its doors have no handles, its drawers do
    res = asset.ground("open the right door handle")
    d = _actionable(res)
    assert d.status is Status.ABSTAINED
    assert d.candidates[0] == "right_door"
    assert d.question.startswith("I found no handle attached to the right door. Did you mean the right door or the ")
    # the same words with a handle that is there still execute
    assert _actionable(asset.ground("open the top drawer handle")).status is Status.EXECUTED


def test_directional_relation_that_does_not_hold_abstains(partnet_dir):
    cabinet = load_asset(partnet_dir / "44781")  # the drawer sits above the two doors
    res = cabinet.ground("open the drawer below the left door")
    d = _actionable(res)
    assert d.status is Status.ABSTAINED
    assert "no drawer below the left door" in d.question
    assert res.configuration == cabinet.graph.rest_configuration()
    assert _actionable(cabinet.ground("open the drawer above the left door")).status is Status.EXECUTED


def test_landmark_that_exists_is_not_called_missing():
    """No drawer lies below any door of this cabinet: both directives say so, neither asks for the door."""
    asset = load_asset("procedural:cabinet:0")
    res = asset.ground("open the drawer below the door")
    for d in res.directives:
        assert d.status is Status.ABSTAINED
        assert d.question.startswith("I found no drawer below the door.")


def test_forced_choice_never_abstains():
    """γ = −∞ (the alignment metrics' forced choice) keeps the best assignment, arrangement or not."""
    asset = load_asset("procedural:fridge:4")
    forced = replace(DEFAULT_GROUNDING, gamma=-math.inf)
    d = _actionable(ground(asset, "open the right door handle", config=forced))
    assert d.status is Status.EXECUTED


def test_relation_holds_follows_the_tree_and_the_geometry():
    asset = load_asset("procedural:cabinet:0")
    from artlang_warp.encoders.text import default_text_encoder

    scene = scene_for(asset, default_text_encoder())
    i = {n: k for k, n in enumerate(scene.names)}
    on = RelationType.ATTACHED_TO
    frame = asset.graph.frame

    def holds(rel, a, b):
        return relation_holds(scene, rel, frame, Frame.CAMERA, i[a], i[b])

    assert holds(on, "left_door_handle", "left_door") and holds(on, "left_door", "left_door_handle")
    assert holds(on, "left_door_handle", "body") and holds(on, "left_door", "left_door")
    assert not holds(on, "left_door_handle", "right_door")
    left, right = (holds(RelationType.LEFT_OF, "left_door", "right_door"),
                   holds(RelationType.LEFT_OF, "right_door", "left_door"))
    assert left != right  # exactly one side holds
    assert holds(RelationType.NEXT_TO, "left_door", "right_drawer")  # proximity only ranks


def test_describe_reads_like_the_command():
    g = parse("open the second drawer from the top below the left door")
    assert [describe(d) for d in g.directives] == ["the second drawer from the top", "the left door"]


def test_plural_landmark_is_the_whole_group(partnet_dir):
    """101773: three knobs in a row, then five buttons to their right. "Right of the knobs" is
    beyond the whole row, and the button next to it fits best."""
    oven = load_asset(partnet_dir / "101773")
    res = oven.ground("press the button to the right of the knobs")
    assert (_actionable(res).status, _actionable(res).part) == (Status.EXECUTED, "link_4")
    marks = [d for d in res.directives if not d.actionable]
    assert sorted(d.part for d in marks) == ["link_1", "link_2", "link_3"]
    assert all(d.status is Status.EXECUTED for d in marks)
    cabinet = load_asset(partnet_dir / "44781")  # the drawer sits above both doors
    assert _actionable(cabinet.ground("open the drawer above the doors")).part == "link_2"
    d = _actionable(cabinet.ground("open the drawer below the doors"))
    assert d.status is Status.ABSTAINED and d.question.startswith("I found no drawer below the doors.")


def test_a_side_relation_does_not_make_the_words_fit():
    """oven 0 has a door and knobs but no drawer: the door below the knobs is not "the drawer"."""
    oven = load_asset("procedural:oven:0")
    d = _actionable(oven.ground("open the drawer below the knobs"))
    assert d.status is Status.ABSTAINED and d.question.startswith("I could not find the drawer")
    assert oven.ground("open the drawer below the knobs").configuration == oven.graph.rest_configuration()


@pytest.mark.parametrize("spec, command", [
    ("procedural:nightstand:0", "open the drawer left of the drawers"),  # one column: none is left of it
    ("23807", "open the drawer left of the top drawer"),  # the next drawer is 2 mm to the left, below it
])
def test_a_column_has_nothing_beside_it(spec, command, partnet_dir):
    asset = load_asset(spec if spec.startswith("procedural") else partnet_dir / spec)
    res = asset.ground(command)
    assert _actionable(res).status is Status.ABSTAINED, res.to_json()
    assert res.configuration == asset.graph.rest_configuration()


def test_arrangement_questions_tell_the_options_apart(partnet_dir):
    oven = load_asset(partnet_dir / "101773")  # five buttons in a row above the door
    d = _actionable(oven.ground("press the button below the door"))
    options = d.question.split("Did you mean ", 1)[1].rstrip("?").split(" or ")
    assert len(options) == len(set(options)) >= 2
    # Each option, said back, names one button of the row, and a different one each time.
    chosen = [_actionable(oven.ground(f"press {o}")) for o in options]
    assert all(c.status is Status.EXECUTED for c in chosen), [c.question for c in chosen]
    assert len({c.part for c in chosen}) == len(options)


def test_reference_to_a_plural_order_does_not_crash():
    cabinet = load_asset("procedural:cabinet:0")
    res = cabinet.ground("open the drawers then close the door next to them")
    opened = {d.part for d in res.directives if d.actionable and d.status is Status.EXECUTED and d.stage == 1}
    assert opened == {"left_drawer", "right_drawer"}


@pytest.mark.parametrize("spec, command, part", [
    ("procedural:desk:3", "pull the handle between the top left drawer handle and the bottom left drawer handle",
     "middle_left_drawer_handle"),
    ("procedural:nightstand:1", "pull the handle above the bottom drawer", "top_drawer_handle"),  # a bare "handle"
    ("procedural:dishwasher:1", "open the door below the top rack", "door"),  # the door is 29 cm nearer, 7 cm lower
])
def test_arrangements_that_are_there_execute(spec, command, part):
    d = _actionable(load_asset(spec).ground(command))
    assert (d.status, d.part) == (Status.EXECUTED, part), d


def test_between_is_checked_on_both_landmarks():
    cabinet = load_asset("procedural:cabinet:0")  # three doors in a row under two drawers
    res = cabinet.ground("open the door between the left door and the right door")
    assert (_actionable(res).status, _actionable(res).part) == (Status.EXECUTED, "middle_door")
    d = _actionable(cabinet.ground("open the drawer between the left door and the right door"))
    assert d.status is Status.ABSTAINED
    assert d.question.startswith("I found no drawer between the left door and the right door.")


def _column(asset, kind):
    """The movable parts labelled ``kind``, highest first, and the viewer's up and right axes."""
    g = asset.graph
    up, right = (np.asarray(v, float) for v in (g.frame.up, g.frame.viewer_right))
    where = {n: np.asarray(v).mean(axis=0) for n, v in g.posed_vertices().items() if len(v)}
    parts = [j.child for j in g.movable_joints if (g.parts[j.child].label or "").endswith(kind)]
    return sorted(parts, key=lambda p: -float(where[p] @ up)), {p: float(where[p] @ right) for p in parts}


def _acted(res):
    return [(d.stage, d.part) for d in res.directives if d.actionable and d.status is Status.EXECUTED]


@pytest.mark.parametrize("command,first,step", [
    ("open the top drawer, then the next one", 0, 1),
    ("open the top drawer then the next", 0, 1),
    ("open the top drawer, then the next one down", 0, 1),
    ("open the bottom drawer and the next one up", -1, -1),
    ("open the second drawer and the one after it", 1, 1),
    ("open the third drawer, then the previous one", 2, -1),
    ("open the top drawer, then the next drawer, then the next one", 0, 1),
])
@pytest.mark.parametrize("obj", ["45261", "23807"])
def test_the_next_one_is_the_neighbour_on_from_the_part_said_last(command, first, step, obj, partnet_dir):
    """"The next one" / "the previous one" / "the one after it" is the drawer beside the one said last,
    on the side away from where that one was placed (down from the top drawer, up from the bottom one,
    on in the count of "the second"); a chain of them walks on the same way. Heights from the meshes."""
    asset = load_asset(partnet_dir / obj)
    order, _ = _column(asset, "drawer")
    start = first % len(order)
    n_steps = command.count("next") + command.count("previous") + command.count("after it")
    want = [order[start + k * step] for k in range(n_steps + 1)]
    acted = _acted(asset.ground(command))
    assert [p for _, p in acted] == want, acted
    if "then" in command:
        assert [s for s, _ in acted] == sorted(s for s, _ in acted) and acted[0][0] < acted[-1][0]


def test_the_one_to_its_side_is_beside_the_part_said_last(partnet_dir):
    """"Open the left door, then the one to its right": the right door, after the left; "its" is the
    door said before, not the cabinet (whose own right is the viewer's left)."""
    cabinet = load_asset(partnet_dir / "44781")
    doors, x = _column(cabinet, "door")
    left, right = sorted(doors, key=lambda p: x[p])
    assert _acted(cabinet.ground("open the left door, then the one to its right")) == [(1, left), (2, right)]
    assert _acted(cabinet.ground("open the right door and the one on its left")) == [(1, right), (1, left)]


@pytest.mark.parametrize("said,same", [
    ("open the door on the cabinet's left", "open the cabinet's left door"),
    ("open the door on the cabinet's right side", "open the cabinet's right door"),
])
def test_a_side_of_the_object_after_the_part_is_the_objects_side(said, same, partnet_dir):
    """"The door on the cabinet's left" is the cabinet's left door (the cabinet's own side), not a door
    attached to some part called "left"."""
    cabinet = load_asset(partnet_dir / "44781")
    got, want = _acted(cabinet.ground(said)), _acted(cabinet.ground(same))
    assert got == want and len(got) == 1
