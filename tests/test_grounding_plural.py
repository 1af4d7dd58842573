"""Plural orders act on exactly the parts their words and relations name, and leave out every part an
exception names ("open all the doors left of the right door", "everything except A and B")."""

from __future__ import annotations

import numpy as np
import pytest

from artlang_warp.asset import load_asset
from artlang_warp.grounding import Status

SIDES = {"left of": ("right", -1.0), "right of": ("right", 1.0), "above": ("up", 1.0), "below": ("up", -1.0)}


def _moved(asset, res):
    rest = asset.graph.rest_configuration()
    cfg = res.configuration
    return {j for j in cfg if not np.isclose(cfg[j], rest[j])}


def _executed(res):
    return {d.part for d in res.directives if d.actionable and d.status is Status.EXECUTED}


def _axes(asset):
    frame = asset.graph.frame
    return {"up": np.asarray(frame.up, float), "right": np.asarray(frame.viewer_right, float)}


def _labelled(asset, kind):
    g = asset.graph
    movable = {j.child for j in g.movable_joints}
    return {n: p.label for n, p in g.parts.items() if p.label and p.label.endswith(kind) and n in movable}


@pytest.mark.parametrize("category", ["cabinet", "wardrobe", "dresser", "fridge", "nightstand"])
def test_plural_with_a_side_relation_keeps_only_parts_on_that_side(category):
    """Over generated assets: every part that "open all the <kind>s <side> the <landmark>" moves lies on
    that side of the landmark (centroids, in the asset's own view frame), the landmark itself never
    moves, and when no part of the kind is on that side nothing moves and the order asks."""
    checked = {"acted": 0, "asked": 0}
    for seed in range(6):
        asset = load_asset(f"procedural:{category}:{seed}")
        axes = _axes(asset)
        where = {n: np.asarray(v).mean(axis=0) for n, v in asset.graph.posed_vertices().items()}
        for kind in ("door", "drawer"):
            members = _labelled(asset, kind)
            if len(members) < 2:
                continue
            labels = list(members.values())
            for mark, label in members.items():
                if labels.count(label) != 1:
                    continue
                for words, (axis, sign) in SIDES.items():
                    res = asset.ground(f"open all the {kind}s {words} the {label}")
                    acted = _executed(res)
                    assert mark not in acted, (seed, words, label, res.to_json())
                    for part in acted:
                        offset = (where[part] - where[mark]) @ axes[axis] * sign
                        assert offset > 0, (seed, words, label, part, res.to_json())
                    if acted:
                        checked["acted"] += 1
                    else:
                        checked["asked"] += 1
                        assert not _moved(asset, res), res.to_json()
                        order = next(d for d in res.directives if d.actionable)
                        assert order.status is Status.ABSTAINED and order.question, res.to_json()
    assert checked["acted"] > 0 and checked["asked"] > 0, checked


def test_plural_relation_keeps_the_landmarks_column():
    """"The drawers above the left door" are the drawer over it, not every drawer of the row."""
    asset = load_asset("procedural:cabinet:1")
    res = asset.ground("open the left door and the drawers above it")
    labels = {asset.graph.parts[p].label for p in _executed(res)}
    assert labels == {"left door", "left drawer"}, res.to_json()
    res = asset.ground("open all the doors left of the right door")
    assert {asset.graph.parts[p].label for p in _executed(res)} == {"left door", "middle door"}


def test_plural_below_a_group_is_below_the_whole_row():
    asset = load_asset("procedural:cabinet:1")
    res = asset.ground("open the doors below the drawers")
    assert {asset.graph.parts[p].label for p in _executed(res) if p} >= {"left door", "middle door", "right door"}


def test_plural_with_an_ambiguous_landmark_asks_about_the_landmark():
    asset = load_asset("procedural:cabinet:1")  # three drawers: "the drawer" is any of them
    res = asset.ground("open the doors below the drawer")
    order = next(d for d in res.directives if d.actionable)
    assert order.status is Status.ABSTAINED and "Which drawer" in order.question
    assert not _moved(asset, res)


@pytest.mark.parametrize("command, kept", [
    ("open everything except the left door and the right door", {"left door", "right door"}),
    ("open all doors except the left one and the middle one", {"left door", "middle door"}),
    ("open all the doors but the left door or the right door", {"left door", "right door"}),
])
def test_every_conjunct_of_an_exception_stays_put(command, kept):
    asset = load_asset("procedural:cabinet:1")
    res = asset.ground(command)
    g = asset.graph
    moved = {g.joint(j).child for j in _moved(asset, res)}
    moved_labels = {g.parts[p].label for p in moved}
    assert not moved_labels & kept, res.to_json()
    assert moved_labels, res.to_json()


def test_a_conjunct_of_another_kind_is_a_new_order():
    """"All doors except the left one and the top drawer": a drawer is not one of the doors, so it opens."""
    asset = load_asset("procedural:cabinet:1")
    res = asset.ground("open all the doors except the left one and the middle drawer")
    labels = {asset.graph.parts[p].label for p in _executed(res)}
    assert labels == {"middle door", "right door", "middle drawer"}, res.to_json()



@pytest.mark.parametrize("seed", range(4))
def test_counted_side_plural_takes_the_best_placed(seed):
    """"The top two drawers" of a column are its two highest; "all except the bottom two" the rest."""
    asset = load_asset(f"procedural:filing_cabinet:{seed}")
    movable = {j.child for j in asset.graph.movable_joints}
    drawers = [n for n, p in asset.graph.parts.items()
               if n in movable and "drawer" in (p.label or "") and "handle" not in p.label]
    assert len(drawers) >= 3
    height = {n: np.asarray(v).mean(axis=0) @ np.asarray(asset.graph.frame.up, float)
              for n, v in asset.graph.posed_vertices().items() if n in drawers}
    ranked = sorted(drawers, key=height.get, reverse=True)
    res = asset.ground("open the top two drawers")
    assert _executed(res) == set(ranked[:2]), res.to_json()
    res = asset.ground("open all drawers except the bottom two")
    assert _executed(res) == set(ranked[:-2]), res.to_json()


@pytest.mark.parametrize("seed", range(4))
def test_a_singular_exception_leaves_out_one_part_of_a_column(seed):
    """"All the drawers except the top one" leaves the highest alone, not the two highest: a singular
    exception is a group only where its words tie on several parts."""
    asset = load_asset(f"procedural:filing_cabinet:{seed}")
    movable = {j.child for j in asset.graph.movable_joints}
    drawers = [n for n, p in asset.graph.parts.items()
               if n in movable and "drawer" in (p.label or "") and "handle" not in p.label]
    height = {n: np.asarray(v).mean(axis=0) @ np.asarray(asset.graph.frame.up, float)
              for n, v in asset.graph.posed_vertices().items() if n in drawers}
    ranked = sorted(drawers, key=height.get, reverse=True)
    res = asset.ground("open all the drawers except the top one")
    assert _executed(res) == set(ranked[1:]), res.to_json()
    res = asset.ground("open every drawer but the bottom one")
    assert _executed(res) == set(ranked[:-1]), res.to_json()


def test_a_count_the_asset_cannot_meet_asks_with_grid_names():
    asset = load_asset("procedural:dresser:0")  # two columns of three drawers
    res = asset.ground("open the two left drawers")
    (order,) = [d for d in res.directives if d.actionable]
    assert order.status is Status.ABSTAINED and not _moved(asset, res)
    assert order.question == ("Which 2 do you mean: the top left drawer, the middle left drawer or the "
                              "bottom left drawer?")
    res = asset.ground("open the drawer")
    (order,) = [d for d in res.directives if d.actionable]
    assert order.question.startswith("Which drawer: the top left drawer, the top right drawer, the middle left")


@pytest.mark.parametrize("command", ["open both", "open the two", "open both of them", "open them both"])
def test_a_count_with_no_kind_acts_on_the_parts_that_can_when_they_are_that_many(command):
    """"open both" said first to a two-door fridge opens its two doors (the doors, not their handles);
    said to a cabinet with five movable parts it asks which two, naming them."""
    fridge = load_asset("procedural:fridge:0")
    res = fridge.ground(command)
    assert _executed(res) == {"left_door", "right_door"}, res.to_json()
    assert _moved(fridge, res) == {"left_door_joint", "right_door_joint"}
    cabinet = load_asset("procedural:cabinet:0")
    res = cabinet.ground(command)
    (order,) = [d for d in res.directives if d.actionable]
    assert order.status is Status.ABSTAINED and not _moved(cabinet, res)
    assert order.question.startswith("Which 2 do you mean: the left drawer, the right drawer, the left door")


def test_a_negated_phrase_naming_several_parts_moves_none_and_asks_nothing():
    """"open the left drawer but not the door" on a cabinet with three doors: the drawer opens, every
    door stays, and no question is asked about which door is not meant."""
    cabinet = load_asset("procedural:cabinet:0")
    for command in ("open the left drawer but not the door", "open the left drawer and not the doors",
                    "don't open the door"):
        res = cabinet.ground(command)
        assert not any(d.question for d in res.directives), (command, res.to_json())
        moved = {j for j, v in res.configuration.items() if v != res.initial_configuration[j]}
        assert moved <= {"left_drawer_joint"}, command
        refs = [d.part for d in res.directives if not d.actionable]
        assert sorted(refs) == ["left_door", "middle_door", "right_door"], (command, refs)


def test_a_pronoun_whose_action_rules_out_some_of_its_parts_rejects_those_and_moves_the_rest(partnet_dir):
    """"open the glasses, then push them down": the legs only swing sideways, so each is rejected with
    the reason; "fold both legs, then slide them left" moves the leg that can and rejects the other,
    rather than asking "I found 2, not 2"."""
    glasses = load_asset(partnet_dir / "101326")
    res = glasses.ground("open it then push it down")
    second = [d for d in res.directives if d.stage == 2]
    assert len(second) == 2 and all(d.status is Status.REJECTED and d.reason.endswith("cannot move down")
                                    for d in second)
    res = glasses.ground("fold both legs, then slide them left")
    second = [d for d in res.directives if d.stage == 2]
    assert sorted(d.status.value for d in second) == ["executed", "rejected"], res.to_json()
    assert not any(d.question for d in res.directives)


@pytest.mark.parametrize("command, kind, asked", [("open everything but one door", "door", "Which door should"),
                                                   ("close all but two drawers", "drawer", "Which 2 drawers should")])
def test_an_exception_that_only_counts_lists_the_parts_of_its_own_kind(command, kind, asked):
    """"Open everything but one door" lists the doors, not "Which part?"; "all but two drawers" asks for two."""
    asset = load_asset("procedural:cabinet:1")
    res = asset.ground(command)
    order = next(d for d in res.directives if d.actionable)
    assert order.status is Status.ABSTAINED and order.question.startswith(asked), res.to_json()
    assert set(order.candidates) == {n for n, p in asset.graph.parts.items() if (p.label or "").endswith(f" {kind}")}
    assert not _moved(asset, res)


@pytest.mark.parametrize("command", ["open all the doors but one", "open every door except two", "open all but one door"])
def test_an_exception_that_only_counts_asks_what_to_leave_out(command):
    """"All the doors but one" does not say which: nothing moves and the question lists the doors."""
    asset = load_asset("procedural:cabinet:1")
    res = asset.ground(command)
    order = next(d for d in res.directives if d.actionable)
    assert order.status is Status.ABSTAINED and "leave out" in order.question, res.to_json()
    doors = {n for n, p in asset.graph.parts.items() if (p.label or "").endswith(" door")}
    assert set(order.candidates) == doors
    assert not _moved(asset, res)


@pytest.mark.parametrize("command, left_out", [
    ("open the drawers that are not on the left", "left"),
    ("open the drawers not on the right", "right"),
    ("open the drawers which aren't at the top", "top"),
])
def test_a_negated_place_leaves_out_the_parts_there(command, left_out):
    """"The drawers that are not on the left" are the others: the place is an exception, not a
    second order for "the left"."""
    asset = load_asset("procedural:dresser:0")
    res = asset.ground(command)
    drawers = {n for n, p in asset.graph.parts.items() if (p.label or "").endswith(" drawer")}
    want = {n for n in drawers if left_out not in asset.graph.parts[n].label.split()}
    assert _executed(res) == want, res.to_json()
    assert not any(d.question for d in res.directives)


def _heights(asset, parts):
    up = np.asarray(asset.graph.frame.up, float)
    posed = asset.graph.posed_vertices(None)
    return {p: float(posed[p].mean(0) @ up) for p in parts}


@pytest.mark.parametrize("command, stride", [("open every other drawer", 2), ("open alternate drawers", 2),
                                             ("open every third drawer", 3)])
def test_every_other_takes_every_nth_row_of_a_column_from_the_top(command, stride):
    """A single column of drawers (two side by side count as one row): "every other drawer" opens the
    first, third, ... rows from the top; "every third" the first, fourth, ..."""
    for seed in (1, 2, 4):
        asset = load_asset(f"procedural:dresser:{seed}")
        drawers = [n for n, p in asset.graph.parts.items() if "drawer" in (p.label or "") and "handle" not in p.label]
        heights = _heights(asset, drawers)
        row, last = {}, None
        for n in sorted(drawers, key=lambda n: -heights[n]):  # drawers within 2 cm of height share a row
            row[n] = 0 if last is None else row[last] + (heights[last] - heights[n] > 0.02)
            last = n
        want = {n for n in drawers if row[n] % stride == 0}
        res = asset.ground(command)
        assert _executed(res) == want, (seed, res.to_json())


@pytest.mark.parametrize("command", ["open every other drawer from the bottom", "open alternate drawers from the bottom",
                                     "open every other drawer counting from the bottom",
                                     "open every other drawer starting from the bottom"])
def test_every_other_counts_from_the_end_it_names(command, partnet_dir):
    """Four drawers in a column: from the bottom, every other one is the bottom and the second from the top."""
    table = load_asset(partnet_dir / "23807")
    drawers = [n for n, p in table.graph.parts.items() if p.label == "drawer"]
    order = sorted(drawers, key=_heights(table, drawers).get)  # bottom first
    res = table.ground(command)
    assert _executed(res) == {order[0], order[2]}, res.to_json()
    assert _executed(table.ground("open every other drawer from the top")) == {order[1], order[3]}


def test_every_other_in_a_grid_asks_for_a_row_or_column_and_takes_one_when_named():
    asset = load_asset("procedural:dresser:0")  # 3 rows × 2 columns
    (d,) = asset.ground("open every other drawer").directives
    assert d.status is Status.ABSTAINED and "3 rows and 2 columns" in d.question
    res = asset.ground("open every other drawer in the left column")
    assert {asset.graph.parts[p].label for p in _executed(res)} == {"top left drawer", "bottom left drawer"}


def _moves(res):
    """Per motion step, the joints it changes."""
    cfgs = [res.initial_configuration, *res.stage_configurations]
    return [{j for j in b if b[j] != a[j]} for a, b in zip(cfgs, cfgs[1:])]


def test_one_by_one_moves_the_parts_one_step_each_in_reading_order():
    """"Open the drawers one by one": one motion step per drawer, rows from the top, each from the
    left, to the configuration "open the drawers" reaches in one step; a later stage comes after."""
    asset = load_asset("procedural:dresser:0")
    together = asset.ground("open the drawers")
    res = asset.ground("open the drawers one by one, then close the top left drawer")
    steps = _moves(res)
    order = [asset.graph.joint(next(iter(s))).child for s in steps[:6]]
    assert all(len(s) == 1 for s in steps) and len(steps) == 7, steps
    labels = [asset.graph.parts[p].label for p in order]
    assert labels == [f"{row} {side} drawer" for row in ("top", "middle", "bottom") for side in ("left", "right")]
    assert res.stage_configurations[5] == together.configuration
    last = [d for d in res.directives if d.text == "the top left drawer"]
    assert [d.stage for d in last] == [7]
    assert sorted(d.stage for d in res.directives if d.text == "the drawers") == [1, 2, 3, 4, 5, 6]


@pytest.mark.parametrize("command, side", [("open the drawers from the bottom up", "bottom"),
                                           ("open the drawers from right to left", "right"),
                                           ("open the drawers, starting at the top", "top")])
def test_in_turn_starts_from_the_named_side(command, side):
    asset = load_asset("procedural:dresser:1" if side != "right" else "procedural:dresser:0")
    res = asset.ground(command)
    frame = asset.graph.frame
    axis = np.asarray(frame.up if side in ("top", "bottom") else frame.viewer_right, float)
    posed = asset.graph.posed_vertices(None)
    where = [float(posed[asset.graph.joint(next(iter(s))).child].mean(0) @ axis) for s in _moves(res)]
    assert len(where) > 2
    assert where == sorted(where, reverse=side in ("top", "right")), where


@pytest.mark.parametrize("seed", [0, 6])  # 3 × 2 and 5 × 2 drawers
@pytest.mark.parametrize("command, row, column", [
    ("open the middle drawers", "middle", None),
    ("open the drawers in the middle row", "middle", None),
    ("open the top row of drawers", "top", None),
    ("close the bottom row", "bottom", None),
    ("open the drawers in the left column", None, "left"),
    ("open the middle ones", "middle", None),
])
def test_rows_and_columns_of_a_grid(seed, command, row, column):
    """A dresser's grid of drawers: "the middle drawers" and "the middle row" are the middle row's two,
    not all of them; "the left column" its left ones."""
    asset = load_asset(f"procedural:dresser:{seed}")
    res = asset.ground(command)
    labels = {asset.graph.parts[p].label for p in _executed(res)}
    drawers = {p.label for p in asset.graph.parts.values() if "drawer" in (p.label or "") and "handle" not in p.label}
    want = {lb for lb in drawers if (row is None or lb.startswith(f"{row} ")) and (column is None or column in lb.split())}
    assert labels == want, res.to_json()


def test_the_doors_at_either_end_are_the_outermost():
    """"The doors at either end" / "on both sides" of a three-door cabinet are its left and right
    doors; "the door at the end" asks which of those two."""
    asset = load_asset("procedural:cabinet:0")
    for command in ("open the doors at either end", "open the doors on both sides"):
        assert _executed(asset.ground(command)) == {"left_door", "right_door"}, command
    (d,) = asset.ground("open the door at the end").directives
    assert d.status is Status.ABSTAINED and set(d.candidates) == {"left_door", "right_door"}


def test_farthest_from_a_landmark_is_the_other_end():
    """"The door furthest from the left door" is the right door, "the doors farthest from the middle
    door" both end doors; "the door farthest from the drawers" above all three doors asks which."""
    asset = load_asset("procedural:cabinet:0")
    res = asset.ground("open the door furthest from the left door")
    assert _executed(res) == {"right_door"}, res.to_json()
    res = asset.ground("open the drawer farthest away from the right door")
    assert _executed(res) == {"left_drawer"}, res.to_json()
    res = asset.ground("open the doors farthest from the middle door")
    assert _executed(res) == {"left_door", "right_door"}, res.to_json()
    order = asset.ground("open the door farthest from the drawers").directives[0]
    assert order.status is Status.ABSTAINED and not _moved(asset, asset.ground("open the door farthest from the drawers"))


def test_a_plural_none_of_whose_parts_can_act_rejects_each_and_moves_nothing_else(partnet_dir):
    """The PartNet oven's knobs turn without end: "close all the knobs" rejects each knob with why,
    instead of closing the one part of another kind that can close (the door)."""
    oven = load_asset(partnet_dir / "101773")
    res = oven.ground("close all the knobs")
    knobs = {n for n, p in oven.graph.parts.items() if p.label == "knob"}
    assert len(knobs) == 3
    assert {d.part for d in res.directives} == knobs
    assert all(d.status is Status.REJECTED and "turns without end" in d.reason for d in res.directives)
    assert res.configuration == oven.graph.rest_configuration()
    said = []
    for d in oven.ground("turn the knobs to the right").directives:
        assert d.status is Status.REJECTED and "turns without end" in d.reason
        said.append(d.reason.split(":")[0])  # one knob of "the knobs", told apart from the other two
    assert len(set(said)) == 3 and all(s.startswith("the ") and s.endswith(" knob") for s in said), said


def test_knobs_that_turn_without_end_turn_off_to_their_rest_angle(partnet_dir):
    """The PartNet oven's knobs have no closed stop: "turn the left knob off", "turn all the knobs
    off", "turn the knobs back to zero" take each to its rest angle (the URDF's 0), saying so; a bare
    "close" of a knob, "turn it on" and a setting ("to low") have no position there and are rejected;
    "turn off the oven" still keeps to the controls that have a closed end."""
    oven = load_asset(partnet_dir / "101773")
    g = oven.graph
    knobs = {n for n, p in g.parts.items() if p.label == "knob"}
    joint_of = {j.child: j.name for j in g.movable_joints}
    state = {joint_of[n]: 1.0 + i for i, n in enumerate(sorted(knobs))}
    (d,) = oven.ground("turn the left knob off", state=state).directives
    assert d.status is Status.EXECUTED and d.part in knobs and d.target.value == g.joint(d.joint).rest
    assert "rest angle" in d.reason and state[d.joint] != 0.0
    for cmd in ("turn all the knobs off", "turn the knobs back to zero", "turn the knobs back"):
        res = oven.ground(cmd, state=state)
        assert _executed(res) == knobs, (cmd, res.to_json())
        assert all(res.configuration[joint_of[n]] == g.joint(joint_of[n]).rest for n in knobs), cmd
    for cmd in ("close the left knob", "turn the left knob on", "turn the middle knob to low"):
        (d,) = oven.ground(cmd, state=state).directives
        assert d.status is Status.REJECTED and "turns without end" in d.reason, (cmd, d.reason)
    res = oven.ground("turn off the oven", state=state)
    assert not _executed(res) & knobs, res.to_json()


def test_one_of_a_set_asks_which_instead_of_moving_them_all(partnet_dir):
    """"Open one of the drawers" is one drawer, not said which: it asks, as "open a drawer" does (it had
    opened all five); "two of the drawers" asks which two."""
    dresser = load_asset(partnet_dir / "45261")
    for cmd, start in (("open one of the drawers", "Which drawer"), ("open two of the drawers", "Which 2")):
        res = dresser.ground(cmd)
        assert [d.status for d in res.directives] == [Status.ABSTAINED], (cmd, [d.to_json() for d in res.directives])
        assert res.directives[0].question.startswith(start), res.directives[0].question
        assert res.configuration == dresser.graph.rest_configuration()


def test_the_rest_after_a_counted_plural_is_every_other_part(partnet_dir):
    """"Open the top two drawers halfway and the rest fully": the rest are the three the count left (it
    had asked which drawer to leave out); "the same amount" repeats the amount said before."""
    dresser = load_asset(partnet_dir / "45261")
    res = dresser.ground("open the top two drawers halfway and the rest fully")
    got = {d.part: d.target.openness for d in res.directives if d.status is Status.EXECUTED}
    assert got == {"link_0": 0.5, "link_1": 0.5, "link_2": 1.0, "link_3": 1.0, "link_4": 1.0}, res.to_json()
    res = dresser.ground("open the top three drawers, then close the rest", state={"joint_3": 0.4, "joint_4": 0.4})
    assert {d.part for d in res.directives if d.stage == 2 and d.target.openness == 0.0} == {"link_3", "link_4"}
    cabinet = load_asset(partnet_dir / "44781")
    res = cabinet.ground("open the left door halfway and the right door the same amount")
    assert [(d.part, d.target.openness) for d in res.directives] == [("link_1", 0.5), ("link_0", 0.5)]


@pytest.mark.parametrize("command, moved", [
    ("close everything but leave the drawer as it is", {"joint_0", "joint_1"}),
    ("close the doors without touching the drawer", {"joint_0", "joint_1"}),
    ("close the right door and leave the rest", {"joint_0"}),
    ("don't close the left door, just the right one", {"joint_0"}),
])
def test_what_is_left_alone_stays_and_nothing_asks_about_it(partnet_dir, command, moved):
    """The part left alone keeps its place and no question is asked about it ("leave the drawer as it
    is" had asked what to do with the drawer; "without touching the drawer" had closed it; "…, just the
    right one" had closed nothing)."""
    cabinet = load_asset(partnet_dir / "44781")
    state = {"joint_0": 1.0, "joint_1": 1.0, "joint_2": 0.2}
    res = cabinet.ground(command, state=state)
    assert Status.ABSTAINED not in {d.status for d in res.directives}, res.to_json()
    changed = {j for j, v in res.configuration.items() if abs(v - state.get(j, 0.0)) > 1e-9}
    assert changed == moved, (command, res.configuration)


@pytest.mark.parametrize("word,sign", [("upper", 1.0), ("top", 1.0), ("lower", -1.0), ("bottom", -1.0)])
@pytest.mark.parametrize("obj", ["45261", "23807"])
def test_a_side_plural_of_one_column_takes_that_half_of_it(word, sign, obj, partnet_dir):
    """"Open the upper drawers" of a single column of four or five: the half of the column on that side
    (the middle one of five left out), not the one drawer at the very top. Heights from the meshes."""
    asset = load_asset(partnet_dir / obj)
    up = np.asarray(asset.graph.frame.up, float)
    where = {n: np.asarray(v).mean(axis=0) @ up for n, v in asset.graph.posed_vertices().items() if len(v)}
    drawers = sorted(_labelled(asset, "drawer"), key=lambda p: -sign * where[p])
    assert len(drawers) >= 4
    res = asset.ground(f"open the {word} drawers")
    assert _executed(res) == set(drawers[: len(drawers) // 2]), res.to_json()
    assert _executed(asset.ground(f"open the {word} drawer")) == {drawers[0]}


@pytest.mark.parametrize("category", ["cabinet", "desk", "nightstand", "wardrobe", "dresser"])
@pytest.mark.parametrize("rest", ["the rest", "everything else", "the others"])
def test_the_rest_after_one_part_is_the_others_of_its_kind_else_every_other_opening(category, rest):
    """"Open the <part> and close the rest": the other parts of its kind ("leave the left door open
    and close the rest": the other doors), or, where it is the only one of its kind ("close the drawer
    and open the others" on a cabinet with one drawer) and always for "everything else", every other
    door, lid and drawer; the named part opens. "Leave the <part> alone and open <rest>" opens those
    and leaves it where it stood."""
    from artlang_warp.config import DEFAULT_ACTUATION
    from artlang_warp.encoders.text import default_text_encoder
    from artlang_warp.grounding.scene import scene_for
    from artlang_warp.grounding.whole import opening_parts

    checked = 0
    for seed in range(3):
        asset = load_asset(f"procedural:{category}:{seed}")
        g = asset.graph
        scene = scene_for(asset, default_text_encoder())
        ends = {j: e for j, e in scene.endpoints.items() if e.margin >= DEFAULT_ACTUATION.endpoint_margin}
        ways = {scene.joints[m]: scene.names[m] for m in np.flatnonzero(opening_parts(scene)) if scene.joints[m] in ends}
        labels = {j: g.parts[p].label for j, p in ways.items()}
        for jn, label in labels.items():
            if list(labels.values()).count(label) != 1 or len(ways) < 3:
                continue
            kind = _kind(label)
            same = {j for j, lab in labels.items() if _kind(lab) == kind}
            others = set(ways) - {jn} if rest == "everything else" or len(same) == 1 else same - {jn}
            opened = {j: ends[j].q_open(g.joint(j)) for j in ways}
            closed = {j: ends[j].q_closed(g.joint(j)) for j in ways}
            res = asset.ground(f"open the {label} and close {rest}", state=opened)
            for j in ways:
                want = closed[j] if j in others else opened[j]
                assert res.configuration[j] == pytest.approx(want), (label, j, res.to_json())
            res = asset.ground(f"leave the {label} alone and open {rest}", state=closed)
            for j in ways:
                want = opened[j] if j in others else closed[j]
                assert res.configuration[j] == pytest.approx(want), (label, j, res.to_json())
            checked += 1
            break
    assert checked >= 1


def _kind(label):
    """The head noun of a part's label ("second drawer from the top": drawer)."""
    from artlang_warp.language import parse

    return parse(f"open the {label}").directives[0].head.split()[-1]
