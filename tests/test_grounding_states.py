"""State words in referring expressions: "close the open door", "open the drawer that is closed",
"close the open one" pick parts by the configuration at the start of their stage."""

from __future__ import annotations

import math

import pytest

from artlang_warp.asset import load_asset
from artlang_warp.asset.graph import JointType
from artlang_warp.config import DEFAULT_ACTUATION, DEFAULT_PARSER
from artlang_warp.data.procedural import CATEGORIES
from artlang_warp.encoders.text import default_text_encoder
from artlang_warp.grounding import Status
from artlang_warp.grounding.scene import scene_for
from artlang_warp.grounding.whole import OPENING_NOUNS
from artlang_warp.language import parse


def _kinds(asset):
    """Opening noun (a label's head noun: door, drawer, lid...) → [(joint, q_closed, q_open)] for the
    joints whose own child carries that label and whose open end is known."""
    scene = scene_for(asset, default_text_encoder())
    out: dict[str, list] = {}
    for j in asset.graph.movable_joints:
        dec = scene.endpoints.get(j.name)
        label = asset.graph.parts[j.child].label
        if not label or j.type is JointType.CONTINUOUS or dec is None or dec.margin < DEFAULT_ACTUATION.endpoint_margin:
            continue
        kind = parse(f"open the {label}").directives[0].head.split()[-1]  # "second drawer from the top": drawer
        if kind not in OPENING_NOUNS:  # buttons and knobs are pressed and turned, not opened
            continue
        out.setdefault(kind, []).append((j.name, dec.q_closed(j), dec.q_open(j)))
    return out


def _at(q_closed, q_open, openness):
    return q_closed + openness * (q_open - q_closed)


@pytest.mark.parametrize("category", CATEGORIES)
def test_a_state_word_picks_the_one_part_of_its_kind_in_that_state(category):
    """Over every procedural category (seeds 0-2) and every kind with two or more parts whose open end
    is known: with one of them 60 % open and the rest closed, "close the open <kind>" closes that one;
    with it closed and the rest open, "open the closed <kind>" opens it; with all closed, "close the
    open <kind>" moves nothing and says no such part is open."""
    checked = 0
    for seed in range(3):
        asset = load_asset(f"procedural:{category}:{seed}")
        for kind, joints in _kinds(asset).items():
            if len(joints) < 2:
                continue
            name, qc, qo = joints[seed % len(joints)]
            closed = {n: c for n, c, _ in joints}
            state = {**closed, name: _at(qc, qo, 0.6)}
            res = asset.ground(f"close the open {kind}", state=state)
            (d,) = res.directives
            assert d.status is Status.EXECUTED and d.joint == name, (category, seed, kind, res.to_json())
            assert math.isclose(d.target.value, qc, abs_tol=1e-9)
            state = {n: _at(c, o, 0.6) for n, c, o in joints}
            state[name] = qc
            res = asset.ground(f"open the {kind} that is closed", state=state)
            (d,) = res.directives
            assert d.status is Status.EXECUTED and d.joint == name, (category, seed, kind, res.to_json())
            assert math.isclose(d.target.value, qo, abs_tol=1e-9)
            res = asset.ground(f"close the open {kind}", state=closed)
            (d,) = res.directives
            assert d.status is Status.REJECTED and d.reason == f"no {kind} is open", (category, seed, kind, res.to_json())
            assert res.configuration == asset.graph.configuration(closed)
            checked += 1
    if category in ("fridge", "cabinet", "dresser", "wardrobe"):
        assert checked > 0


def test_later_stages_read_the_state_the_earlier_ones_leave():
    fridge = load_asset("procedural:fridge:0")
    (doors,) = [v for k, v in _kinds(fridge).items() if k == "door"]
    ends = {n: (c, o) for n, c, o in doors}
    half_right = {"right_door_joint": _at(*ends["right_door_joint"], 0.5)}
    # Both doors are open when stage 2 starts: "the open door" is either one, so it asks.
    res = fridge.ground("open the left door, then close the open door", state=half_right)
    first, second = res.directives
    assert first.status is Status.EXECUTED and first.part == "left_door"
    assert second.status is Status.ABSTAINED
    assert second.question == "Which door: the left door or the right door?"
    res = fridge.ground("open the left door, then close the open doors", state=half_right)
    assert sorted(d.joint for d in res.directives if d.stage == 2) == ["left_door_joint", "right_door_joint"]
    for n, (c, _) in ends.items():
        assert res.configuration[n] == pytest.approx(c)
    # Both open at the start; stage 1 closes the right one, so stage 2's "closed door" is the right door.
    both = {n: _at(c, o, 1.0) for n, (c, o) in ends.items()}
    res = fridge.ground("close the right door, then open the closed door", state=both)
    assert [(d.status, d.joint) for d in res.directives] == [(Status.EXECUTED, "right_door_joint")] * 2
    assert res.stage_configurations[0]["right_door_joint"] == pytest.approx(ends["right_door_joint"][0])
    assert res.configuration["right_door_joint"] == pytest.approx(ends["right_door_joint"][1])
    # Read in the starting configuration, no door would be closed.
    (d,) = fridge.ground("open the closed door", state=both).directives
    assert d.status is Status.REJECTED and d.reason == "no door is closed"


def test_the_open_one_with_no_kind():
    fridge = load_asset("procedural:fridge:0")
    (doors,) = [v for k, v in _kinds(fridge).items() if k == "door"]
    opened = {n: _at(c, o, 0.7) for n, c, o in doors}
    one = {"left_door_joint": opened["left_door_joint"]}
    (d,) = fridge.ground("close the open one", state=one).directives
    assert d.status is Status.EXECUTED and d.joint == "left_door_joint"
    (d,) = fridge.ground("close the open one", state=opened).directives
    assert d.status is Status.ABSTAINED and d.question  # two are open: which
    res = fridge.ground("close the open ones", state=opened)
    assert sorted(d.joint for d in res.directives) == ["left_door_joint", "right_door_joint"]
    assert all(d.status is Status.EXECUTED for d in res.directives)


def test_close_the_door_means_one_that_is_not_shut_already():
    """Of two doors, "close the door" closes the one that is open (at the start, or as an earlier stage
    leaves it); with both open it still asks; "open the door" asks only about the doors not already
    all the way open; a door named outright is closed even when it is shut."""
    fridge = load_asset("procedural:fridge:0")
    (doors,) = [v for k, v in _kinds(fridge).items() if k == "door"]
    ends = {n: (c, o) for n, c, o in doors}
    left_open = {"left_door_joint": _at(*ends["left_door_joint"], 0.6)}
    (d,) = fridge.ground("close the door", state=left_open).directives
    assert (d.status, d.joint) == (Status.EXECUTED, "left_door_joint")
    assert d.target.value == pytest.approx(ends["left_door_joint"][0])
    (d,) = fridge.ground("close the right door", state=left_open).directives
    assert (d.status, d.joint) == (Status.EXECUTED, "right_door_joint")
    both = {n: _at(c, o, 0.6) for n, (c, o) in ends.items()}
    (d,) = fridge.ground("close the door", state=both).directives
    assert d.status is Status.ABSTAINED
    first, second = fridge.ground("open the right door, then close the door").directives
    assert (first.joint, second.status, second.joint) == ("right_door_joint", Status.EXECUTED, "right_door_joint")
    cabinet = load_asset("procedural:cabinet:0")
    wide = {"left_door_joint": cabinet.graph.joint("left_door_joint").upper}
    (d,) = cabinet.ground("open the door", state=wide).directives
    assert d.status is Status.ABSTAINED and d.question == "Which door: the middle door or the right door?"


def test_closing_the_whole_object_closes_every_opening():
    """"close the fridge" / "shut it" closes every door (a closed fridge has all its doors shut);
    "open the fridge" still asks which door, as does an amount ("close the fridge halfway")."""
    fridge = load_asset("procedural:fridge:0")
    (doors,) = [v for k, v in _kinds(fridge).items() if k == "door"]
    one_open = {doors[0][0]: _at(doors[0][1], doors[0][2], 0.8)}
    for cmd in ("close the fridge", "shut it"):
        res = fridge.ground(cmd, state=one_open)
        assert sorted(d.joint for d in res.directives if d.status is Status.EXECUTED) == sorted(n for n, _, _ in doors)
        assert all(res.configuration[n] == pytest.approx(c) for n, c, _ in doors)
    for cmd in ("open the fridge", "close the fridge halfway"):
        (d,) = fridge.ground(cmd, state=one_open).directives
        assert d.status is Status.ABSTAINED, cmd


def test_as_far_as_another_part_goes_where_that_part_stands():
    """"open the right door as far as the left one": the same angle open from its closed end; a
    drawer "as far as" a door: the same fraction of its range; a later stage reads where the earlier
    ones left the landmark; a plural leaves the landmark out; a position outside the range is rejected,
    never clipped; a knob "like the left knob" takes its value."""
    cabinet = load_asset("procedural:cabinet:0")
    ends = {n: (c, o) for js in _kinds(cabinet).values() for n, c, o in js}
    (lc, lo), rc = ends["left_door_joint"], ends["right_door_joint"][0]
    left = {"left_door_joint": _at(lc, lo, 0.4)}
    d = cabinet.ground("open the right door as far as the left one", state=left).directives[0]
    assert (d.status, d.joint) == (Status.EXECUTED, "right_door_joint")
    assert abs(d.target.value - rc) == pytest.approx(abs(left["left_door_joint"] - lc)) and "as far as" in d.reason
    (dc, do) = ends["right_drawer_joint"]
    d = cabinet.ground("open the right drawer as far as the left door", state=left).directives[0]
    assert d.target.value == pytest.approx(_at(dc, do, 0.4))
    res = cabinet.ground("open the left door halfway, then open the right door to the same angle as the left door")
    first, second = res.directives[:2]
    assert abs(second.target.value - rc) == pytest.approx(abs(first.target.value - lc))
    res = cabinet.ground("open the doors like the left door", state=left)
    moved = {d.joint for d in res.directives if d.actionable}
    assert moved == {"middle_door_joint", "right_door_joint"}
    assert res.configuration["left_door_joint"] == left["left_door_joint"]
    (mc, mo) = ends["middle_door_joint"]
    wide = {"left_door_joint": lc + (lo - lc) * 0.99}  # past the middle door's smaller range
    assert abs(wide["left_door_joint"] - lc) > abs(mo - mc)
    d = cabinet.ground("open the middle door as far as the left door", state=wide).directives[0]
    assert d.status is Status.REJECTED and "outside its range" in d.reason
    oven = load_asset("procedural:oven:0")
    d = oven.ground("turn the right knob like the left knob", state={"left_knob_joint": 1.0}).directives[0]
    assert (d.status, d.joint) == (Status.EXECUTED, "right_knob_joint") and d.target.value == pytest.approx(1.0)


def test_a_multiple_of_another_parts_opening_is_that_many_times_as_far():
    """"Open the right door twice as far as the left one" is twice the left door's angle from its
    closed end, "half as far" half of it; past the range it is rejected, never clipped; the landmark
    does not move; two knobs with no known ends cannot tell a multiple."""
    cabinet = load_asset("procedural:cabinet:0")
    ends = {n: (c, o) for js in _kinds(cabinet).values() for n, c, o in js}
    (lc, lo), rc = ends["left_door_joint"], ends["right_door_joint"][0]
    left = {"left_door_joint": _at(lc, lo, 0.3)}
    opened = abs(left["left_door_joint"] - lc)
    for cmd, factor in (("open the right door twice as far as the left one", 2.0),
                        ("open the right door half as far as the left door", 0.5)):
        res = cabinet.ground(cmd, state=left)
        d = res.directives[0]
        assert (d.status, d.joint) == (Status.EXECUTED, "right_door_joint"), res.to_json()
        assert abs(d.target.value - rc) == pytest.approx(factor * opened)
        assert res.configuration["left_door_joint"] == left["left_door_joint"]
    d = cabinet.ground("open the right door four times as far as the left one", state=left).directives[0]
    assert d.status is Status.REJECTED and "outside its range" in d.reason
    oven = load_asset("procedural:oven:0")
    d = oven.ground("turn the right knob twice as far as the left knob", state={"left_knob_joint": 1.0}).directives[0]
    assert d.status is Status.REJECTED and d.target is None, d.reason


def test_more_or_less_than_another_part_steps_from_where_that_part_stands():
    """"10 degrees further than the left door" is 10° past the left door's opening; "a bit less than
    the left one" a vague step back from it; the landmark does not move; below closed is rejected."""
    import math

    cabinet = load_asset("procedural:cabinet:0")
    ends = {n: (c, o) for js in _kinds(cabinet).values() for n, c, o in js}
    (lc, lo), rc = ends["left_door_joint"], ends["right_door_joint"][0]
    left = {"left_door_joint": _at(lc, lo, 0.4)}
    opened = abs(left["left_door_joint"] - lc)
    res = cabinet.ground("open the right door 10 degrees further than the left door", state=left)
    d = res.directives[0]
    assert (d.status, d.joint) == (Status.EXECUTED, "right_door_joint"), res.to_json()
    assert abs(d.target.value - rc) == pytest.approx(opened + math.radians(10))
    assert d.reason.startswith("a step from the left door, which is")
    assert res.configuration["left_door_joint"] == left["left_door_joint"]
    for command, sign in (("open the right door a bit more than the left one", 1), ("open the right door a bit less than "
                                                                                  "the left one", -1)):
        d = cabinet.ground(command, state=left).directives[0]
        assert d.status is Status.EXECUTED, (command, d)
        assert sign * (abs(d.target.value - rc) - opened) > 0, command
    d = cabinet.ground("open the right door 90 degrees less than the left door", state=left).directives[0]
    assert d.status is Status.REJECTED and "past closed" in d.reason


def test_everything_that_is_closed_leaves_the_open_parts_where_they_are():
    cabinet = load_asset("procedural:cabinet:0")
    kinds = _kinds(cabinet)
    (name, qc, qo) = kinds["door"][0]
    ajar = _at(qc, qo, 0.3)
    res = cabinet.ground("open everything that is closed", state={name: ajar})
    assert name not in {d.joint for d in res.directives}
    assert res.configuration[name] == pytest.approx(ajar)
    moved = {d.joint for d in res.directives if d.status is Status.EXECUTED}
    assert moved == {n for js in kinds.values() for n, _, _ in js} - {name}


def test_a_negated_relative_clause_names_the_other_parts():
    """"the door that is not the left one" is the right door; "the door that isn't open" the closed one."""
    fridge = load_asset("procedural:fridge:0")
    (doors,) = [v for k, v in _kinds(fridge).items() if k == "door"]
    ends = {n: (c, o) for n, c, o in doors}
    for command, joint in (("open the door that is not the left one", "right_door_joint"),
                           ("open the door which isn't the right one", "left_door_joint")):
        d = next(d for d in fridge.ground(command).directives if d.actionable)
        assert (d.status, d.joint) == (Status.EXECUTED, joint), command
    state = {"left_door_joint": _at(*ends["left_door_joint"], 0.8)}
    (d,) = fridge.ground("open the door that isn't open", state=state).directives
    assert (d.status, d.joint) == (Status.EXECUTED, "right_door_joint")


@pytest.mark.parametrize("category", ["cabinet", "fridge", "laptop", "dresser"])
def test_an_absolute_amount_is_a_position_from_wherever_the_part_stands(category):
    """"Open it to 20 %" at 40 % goes to 20 %, "close it to 70 %" to 70 %: a script that sets a
    position gets it whatever the state (Eq. typed_target), with the verb's own direction or not."""
    asset = load_asset(f"procedural:{category}:0")
    checked = 0
    for kind, joints in _kinds(asset).items():
        for jn, qc, qo in joints:
            label = asset.graph.parts[asset.graph.joint(jn).child].label
            state = {**asset.graph.rest_configuration(), jn: _at(qc, qo, 0.4)}
            for command, openness in [(f"close the {label} to 70%", 0.7), (f"open the {label} to 20%", 0.2),
                                      (f"close the {label} to 20%", 0.2), (f"open the {label} to 70%", 0.7)]:
                res = asset.ground(command, state=state)
                (d,) = [d for d in res.directives if d.actionable]
                if d.joint != jn:
                    continue  # the label alone does not single this part out
                assert d.status is Status.EXECUTED, (command, d.reason)
                assert d.target.value == pytest.approx(_at(qc, qo, openness)), command
                checked += 1
    assert checked >= 4


@pytest.mark.parametrize("category", ["cabinet", "fridge", "dresser"])
def test_a_vague_open_past_its_point_goes_a_little_further_never_back(category):
    """"Open the door a little" is ``vague_little`` (25 %) open from closed; said of a door already 60 % open it opens it a
    little more, instead of swinging it back to 25 %."""
    asset = load_asset(f"procedural:{category}:0")
    checked = 0
    for kind, joints in _kinds(asset).items():
        for jn, qc, qo in joints:
            label = asset.graph.parts[asset.graph.joint(jn).child].label
            rest = asset.graph.rest_configuration()
            for openness in (0.0, 0.6):
                res = asset.ground(f"open the {label} a little", state={**rest, jn: _at(qc, qo, openness)})
                (d,) = [d for d in res.directives if d.actionable]
                if d.joint != jn:
                    continue
                assert d.status is Status.EXECUTED, d.reason
                assert d.target.openness == pytest.approx(openness + DEFAULT_PARSER.vague_little)
                checked += 1
    assert checked >= 4


def test_a_few_inches_out_of_a_drawer_out_further_is_that_much_further(partnet_dir):
    """The PartNet table 23807's drawers rest 8.8 cm out of closed: "pull out the lowest drawer a few
    inches" moves it 3 inches further out (it had pushed it in to 3 inches from closed); a stated
    distance ("open it 3 cm") stays a position from closed."""
    desk = load_asset(partnet_dir / "23807")
    d = [x for x in desk.ground("pull out the lowest drawer a few inches").directives if x.actionable][0]
    j = desk.graph.joint(d.joint)
    assert d.status is Status.EXECUTED and d.target.value == pytest.approx(j.rest + DEFAULT_PARSER.vague_few * 0.0254)
    d = [x for x in desk.ground("open the lowest drawer 3 cm").directives if x.actionable][0]
    assert d.target.value == pytest.approx(j.lower + 0.03)


def test_a_little_further_past_the_open_end_says_how_far_open_it_is(partnet_dir):
    """The PartNet box 100129's back flap rests 81 % open: "open the box a little" would take it a
    quarter further, past its open end; rejected with how far open it is (it had said "opens at most
    160°; 170° is outside its range"), while the other flap, with room, opens to its end."""
    box = load_asset(partnet_dir / "100129")
    res = box.ground("open the box a little")
    rejected = [d for d in res.directives if d.status is Status.REJECTED]
    assert len(rejected) == 1
    assert rejected[0].reason == "the back lid is already 81% open; 25% further would take it past its open end"
    assert res.configuration[rejected[0].joint] == box.graph.rest_configuration()[rejected[0].joint]


def test_close_whatever_is_open_closes_every_open_part():
    """"Close whatever is open" closes the open door and the open drawer, not a question between them."""
    cabinet = load_asset("procedural:cabinet:0")
    state = {"left_door_joint": 1.0, "right_drawer_joint": 0.1}
    res = cabinet.ground("close whatever is open", state=state)
    assert {d.joint for d in res.directives if d.status is Status.EXECUTED} == set(state)
    assert all(res.configuration[j] == pytest.approx(0.0) for j in state)


def test_closing_most_of_the_way_is_a_position_not_a_step_of_the_range():
    """"Close the door most of the way" from 86 % open leaves it a quarter open, "almost all the way" a
    tenth (positions, as "close it halfway"); "close it a little" is a step from where it stands."""
    fridge = load_asset("procedural:fridge:0")
    j = fridge.graph.joint("left_door_joint")
    state = {j.name: 1.5}
    span = j.upper - j.lower
    for command, openness in (("close the left door most of the way", 1 - DEFAULT_PARSER.vague_mostly),
                              ("close the left door almost all the way", 1 - DEFAULT_PARSER.vague_nearly)):
        (d,) = fridge.ground(command, state=state).directives
        assert d.status is Status.EXECUTED and d.target.value == pytest.approx(j.lower + openness * span), command
    (d,) = fridge.ground("close the left door a little", state=state).directives
    assert d.target.value == pytest.approx(1.5 - DEFAULT_PARSER.vague_little * span)


def test_a_turn_with_no_direction_goes_the_way_the_joint_can(partnet_dir):
    """"Turn the blade by 90 degrees" on a knife whose blade stands at the end of its range (−167°..0°)
    turns it the one way it can go, instead of rejecting +90° as out of range; a turn too large either
    way is still rejected with the range, and a stated direction is kept."""
    knife = load_asset(partnet_dir / "101054")
    (d,) = knife.ground("turn the blade by 90 degrees").directives
    assert d.status is Status.EXECUTED and d.target.value == pytest.approx(-math.pi / 2)
    (d,) = knife.ground("turn the blade by 200 degrees").directives
    assert d.status is Status.REJECTED and "outside its range" in d.reason
    (d,) = knife.ground("turn the blade by 90 degrees", state={"joint_0": -1.0}).directives
    assert d.target.value == pytest.approx(-1.0 - math.pi / 2)  # +90° would pass 0°: the other way
    (d,) = knife.ground("turn the blade by 30 degrees", state={"joint_0": -1.0}).directives
    assert d.target.value == pytest.approx(-1.0 + math.pi / 6)  # both ways fit: the first observed sense


def test_a_minus_sign_says_the_way_of_a_turn(partnet_dir):
    """"Rotate the left door by -20 degrees": the sign is the way, in the joint's own coordinate. From
    closed (0°..90°) that is past the stop, so it is rejected with the range, not turned 20° open; from
    45° open it turns to 25°."""
    cabinet = load_asset(partnet_dir / "44781")
    (d,) = cabinet.ground("rotate the left door by -20 degrees").directives
    assert d.status is Status.REJECTED and "0° and 90°; -20° is outside its range" in d.reason, d.reason
    (d,) = cabinet.ground("rotate the left door by -20 degrees", state={"joint_1": math.radians(45)}).directives
    assert d.status is Status.EXECUTED and d.target.value == pytest.approx(math.radians(25))


def test_reset_goes_back_to_the_rest_position(partnet_dir):
    """"Reset the drawer" puts it back where it stands at rest (it opened it); "reset everything",
    "reset the box" and "reset it" do so for every moving part, the box's flaps included, whose rest
    is part open rather than closed."""
    cabinet = load_asset(partnet_dir / "44781")
    moved = {"joint_1": 0.6, "joint_2": 0.2}
    (d,) = cabinet.ground("reset the drawer", state=moved).directives
    assert d.status is Status.EXECUTED and d.target.value == pytest.approx(0.0) and "rest" in d.reason
    for command in ("reset everything", "reset the cabinet"):
        res = cabinet.ground(command, state=moved)
        assert res.configuration == cabinet.graph.rest_configuration(), command
    box = load_asset(partnet_dir / "100129")
    rest = box.graph.rest_configuration()
    for command in ("reset the box", "reset it"):
        res = box.ground(command, state={"joint_0": -1.0, "joint_1": -1.5})
        assert res.configuration == pytest.approx(rest), command
    assert box.ground("close the box").configuration != pytest.approx(rest)  # closed is not its rest


def test_closing_most_of_the_way_what_is_closed_further_moves_nothing():
    """"Close the lid most of the way" on a closed laptop is already done: rejected as closed
    (it had read as a step past closed: "would take it 29.76° past closed"); from wide open it closes
    to a quarter open."""
    laptop = load_asset("procedural:laptop:0")
    (d,) = laptop.ground("close the lid most of the way").directives
    assert d.status is Status.REJECTED and d.reason == "the lid is already closed"
    j = laptop.graph.joint("lid_joint")
    (d,) = laptop.ground("close the lid most of the way", state={"lid_joint": j.upper}).directives
    assert d.status is Status.EXECUTED and d.target.openness == pytest.approx(0.25)


@pytest.mark.parametrize("command, holds_closed, holds_open", [
    ("open the left drawer if all the doors are closed", True, False),
    ("open the left drawer if the doors are closed", True, False),
    ("open the left drawer if any door is open", False, True),
    ("open the left drawer unless a door is open", True, False),
    ("open the left drawer if the doors are not open", True, False),  # none of them open
    ("open the left drawer unless the doors are open", True, False),
    ("open the left drawer unless all the doors are open", True, True),  # one open is not all
    ("open the left drawer if no door is open", True, False),
    ("open the left drawer if none of the doors are open", True, False),
    ("open the left drawer if some door is open", False, True),
    ("open the left drawer if at least one door is open", False, True),
])
def test_a_condition_on_a_set_of_parts(command, holds_closed, holds_open):
    """A condition on several parts holds of every one ("all the doors", "the doors") or of any one
    ("any door", "unless a door is open"); it had asked which part the condition was about. Read with
    every door closed, then with the left door open."""
    cabinet = load_asset("procedural:cabinet:0")
    for state, holds in (({}, holds_closed), ({"left_door_joint": 1.0}, holds_open)):
        res = cabinet.ground(command, state=state)
        order = res.directives[0]  # the order comes first, then the condition's answers
        assert order.status is (Status.EXECUTED if holds else Status.REJECTED), (state, res.to_json())
        if not holds:
            assert order.reason.startswith("not done: it was to be done"), order.reason


def test_a_condition_on_the_whole_set_gates_the_order_on_it():
    """"Open the doors if both doors are closed" with the left door open is not done (it opened the
    right door, reading "the closed doors"); "close the doors if they are open" still closes the open
    ones."""
    fridge = load_asset("procedural:fridge:0")
    state = {"left_door_joint": 1.0}
    res = fridge.ground("open the doors if both doors are closed", state=state)
    assert res.configuration == pytest.approx({**fridge.graph.rest_configuration(), **state})
    res = fridge.ground("close the doors if they are open", state=state)
    assert res.configuration["left_door_joint"] == 0.0


def test_both_of_two_doors_in_a_condition():
    """"Close the left door if both doors are open" with only the left one open: not done (it closed
    the door, reading the condition as 'the open left door'); "both doors" of three, where the answer
    depends on which two, asks."""
    fridge = load_asset("procedural:fridge:0")
    res = fridge.ground("close the left door if both doors are open", state={"left_door_joint": 1.0})
    (order,) = [d for d in res.directives if not d.reason or not d.reason.startswith("a condition")]
    assert order.status is Status.REJECTED and "the right door is closed" in order.reason
    assert res.configuration["left_door_joint"] == pytest.approx(1.0)
    cabinet = load_asset("procedural:cabinet:0")
    res = cabinet.ground("open the left drawer only if both doors are closed", state={"left_door_joint": 1.0})
    assert res.directives[0].status is Status.ABSTAINED and res.configuration["left_drawer_joint"] == 0.0
    res = cabinet.ground("open the left drawer only if both doors are closed")  # every door closed: any two are
    assert res.directives[0].status is Status.EXECUTED


@pytest.mark.parametrize("command", ["close the open right door", "close the right door if it is open",
                                     "close the right door only if it's open"])
def test_a_side_word_is_not_overruled_by_a_state_word(command):
    """With only the left door open, "close the open right door" closed the LEFT door (the right-most
    of the open doors); the side word places the door among all doors, and the right door is not open."""
    cabinet = load_asset("procedural:cabinet:0")
    state = {"left_door_joint": 1.0}
    res = cabinet.ground(command, state=state)
    (d,) = res.directives
    assert d.status is Status.REJECTED and d.reason == "the right door is not open", res.to_json()
    assert d.candidates == ["right_door"]
    assert res.configuration["left_door_joint"] == pytest.approx(1.0)
    assert cabinet.ground("close the open left door", state=state).configuration["left_door_joint"] == 0.0


def test_the_other_door_in_a_condition_is_not_the_orders_door():
    """"Open the right door if the other door is open" opened the left door (the condition was read as
    "the open right door"); "the other door" is another door than the order's, asked about."""
    fridge = load_asset("procedural:fridge:0")  # two doors: the other one is the left door
    res = fridge.ground("open the right door if the other door is open", state={"left_door_joint": 1.0})
    order = res.directives[0]
    assert order.status is Status.EXECUTED and order.part == "right_door", res.to_json()
    assert res.configuration["left_door_joint"] == pytest.approx(1.0)
    res = fridge.ground("open the right door if the other door is open")
    assert res.directives[0].status is Status.REJECTED and res.configuration["right_door_joint"] == 0.0
    cabinet = load_asset("procedural:cabinet:0")  # three doors: which other one
    res = cabinet.ground("open the right door if the other door is open", state={"left_door_joint": 1.0})
    order = res.directives[0]
    assert order.status is Status.ABSTAINED and "the left door or the middle door" in order.question
    assert res.configuration["right_door_joint"] == 0.0


def test_a_condition_on_two_named_parts_holds_of_both():
    """"Open the left drawer if the left and middle doors are closed" closed both doors (the condition
    was read as orders); each part is asked about and the drawer opens only when both hold."""
    cabinet = load_asset("procedural:cabinet:0")
    command = "open the left drawer if the left and middle doors are closed"
    res = cabinet.ground(command, state={"left_door_joint": 1.0})
    assert res.directives[0].status is Status.REJECTED and "the left door is 48% open" in res.directives[0].reason
    assert res.configuration["left_door_joint"] == pytest.approx(1.0)
    assert res.configuration["left_drawer_joint"] == 0.0
    res = cabinet.ground(command, state={"right_door_joint": 1.0})
    assert res.directives[0].status is Status.EXECUTED and res.configuration["left_drawer_joint"] > 0.0
    assert res.configuration["right_door_joint"] == pytest.approx(1.0)
    command = "open the right drawer if the left drawer and the left door are closed"
    assert cabinet.ground(command).directives[0].status is Status.EXECUTED
    res = cabinet.ground(command, state={"left_drawer_joint": 0.1})
    assert res.directives[0].status is Status.REJECTED and res.configuration["right_drawer_joint"] == 0.0


def test_which_part_is_the_biggest_is_answered_with_its_name():
    """"Which door is the biggest?" names the door (it asked what to do with each door); of parts
    alike in size it says so instead of asking which one."""
    fridge = load_asset("procedural:fridge:0")
    res = fridge.ground("which door is the biggest?")
    (d,) = res.directives
    biggest = max(("left_door", "right_door"), key=lambda n: fridge.graph.parts[n].surface_area)
    assert d.status is Status.REJECTED and d.part == biggest, res.to_json()
    assert d.reason.startswith(f"a question, not an order: the biggest door is the {biggest.split('_')[0]} door")
    assert res.configuration == pytest.approx(fridge.graph.rest_configuration())
    cabinet = load_asset("procedural:cabinet:0")  # three doors of one width
    (d,) = cabinet.ground("which door is the widest?").directives
    assert d.status is Status.REJECTED and d.question is None and "are alike in that" in d.reason
    assert sorted(d.candidates) == ["left_door", "middle_door", "right_door"]


def test_only_if_they_are_all_open_gates_on_every_part():
    """"Close the drawers only if they are all open" with one drawer open closed that drawer (read as
    "close the open drawers"); "all" after the copula makes it a condition on every drawer; "close the
    drawers if they are open" still closes the open ones."""
    dresser = load_asset("procedural:dresser:1")
    drawers = [j for j in dresser.movable_joint_names if "drawer" in j]
    one = {"top_drawer_joint": 0.2}
    res = dresser.ground("close the drawers only if they are all open", state=one)
    assert res.directives[0].status is Status.REJECTED and res.configuration["top_drawer_joint"] == pytest.approx(0.2)
    every = {j: 0.2 for j in drawers}
    res = dresser.ground("close the drawers only if they are all open", state=every)
    assert all(res.configuration[j] == 0.0 for j in drawers), res.to_json()
    assert dresser.ground("close the drawers if they are open", state=one).configuration["top_drawer_joint"] == 0.0


def test_the_drawer_i_just_opened_is_the_open_one():
    """"Close the drawer I just opened" closes the open drawer (it had read "opened" as the order and
    asked which drawer to open); "that I opened" made a second order."""
    dresser = load_asset("procedural:dresser:1")
    for command in ("close the drawer I just opened", "close the drawer that I opened",
                    "push in the drawer I pulled out"):
        res = dresser.ground(command, state={"top_drawer_joint": 0.2})
        (d,) = res.directives
        assert d.status is Status.EXECUTED and d.part == "top_drawer" and d.target.value == 0.0, command


def test_a_plural_landmark_is_not_asked_about():
    """"Open the door next to the drawers", where three doors fit: one question, which door; the
    drawers (any one of them is meant) are listed, not asked about ("Which drawer?" came too)."""
    cabinet = load_asset("procedural:cabinet:0")
    res = cabinet.ground("open the door next to the drawers")
    asked = [d for d in res.directives if d.question]
    assert len(asked) == 1 and asked[0].question.startswith("Which door"), res.to_json()
    listed = [d for d in res.directives if not d.actionable]
    assert sorted(d.part for d in listed) == ["left_drawer", "right_drawer"]
    assert all(d.status is Status.EXECUTED for d in listed)


def test_the_smaller_of_the_two_doors_is_the_smaller_door():
    """"Open the smaller of the two doors" (and "the bigger one of both doors") picks that door, as
    "the smaller door" does; it had asked which part, reading "the two doors" as a landmark."""
    fridge = load_asset("procedural:fridge:0")
    for short, long in (("open the smaller door", "open the smaller of the two doors"),
                        ("open the bigger door", "open the bigger one of both doors")):
        (want,) = fridge.ground(short).directives
        (got,) = fridge.ground(long).directives
        assert got.status is Status.EXECUTED and got.part == want.part, long


def test_closing_a_fraction_of_the_way_never_opens():
    """"Close the left door a third of the way" leaves it two thirds open when it is open wider, and
    is already done when it is closed or closed further (it had opened a closed door to two thirds);
    "close it to 70 %" is a position said outright and still goes there."""
    cabinet = load_asset("procedural:cabinet:0")
    j = cabinet.graph.joint("left_door_joint")
    span = j.upper - j.lower
    for command in ("close the left door a third of the way", "close the left door halfway"):
        (d,) = cabinet.ground(command).directives
        assert d.status is Status.REJECTED and d.reason == "the left door is already closed", command
    (d,) = cabinet.ground("close the left door a third of the way", state={j.name: j.upper}).directives
    assert d.status is Status.EXECUTED and d.target.value == pytest.approx(j.lower + 2 / 3 * span)
    (d,) = cabinet.ground("close the left door halfway", state={j.name: j.lower + 0.25 * span}).directives
    assert d.status is Status.REJECTED and d.reason == "the left door is already closed further than that (25% open)"
    (d,) = cabinet.ground("close the left door to 70%", state={j.name: j.lower + 0.25 * span}).directives
    assert d.status is Status.EXECUTED and d.target.openness == pytest.approx(0.7)


@pytest.mark.parametrize("state, drawer", [({"joint_2": 0.2}, 0.0), ({"joint_2": 0.0}, 0.0)])
def test_a_condition_on_the_part_itself_narrows_the_order(partnet_dir, state, drawer):
    """"Close the drawer if it is open" closes it when it is open and says so when it is not (it had
    opened the drawer: "it is open" was read as a second order); "if the drawer is open, close it" too."""
    cabinet = load_asset(partnet_dir / "44781")
    for command in ("close the drawer if it is open", "if the drawer is open, close it"):
        res = cabinet.ground(command, state=state)
        assert len(res.directives) == 1 and res.configuration["joint_2"] == pytest.approx(drawer), res.to_json()
        d = res.directives[0]
        if state["joint_2"] > 0:
            assert d.status is Status.EXECUTED and d.part == "link_2"
        else:
            assert d.status is Status.REJECTED and d.reason == "no drawer is open"


@pytest.mark.parametrize("command, drawer_open, runs", [
    ("open the left door only if the drawer is closed", False, True),
    ("open the left door only if the drawer is closed", True, False),
    ("open the left door unless the drawer is open", True, False),
    ("open the left door if the drawer is open", True, True),
    ("if the drawer is closed, open the left door", True, False),
])
def test_a_condition_on_another_part_gates_the_order(partnet_dir, command, drawer_open, runs):
    """The order runs only when the other part stands as the condition says, read where its stage
    starts; the condition moves nothing and reads as one (these had closed the left door, or opened
    the drawer as an order of its own)."""
    cabinet = load_asset(partnet_dir / "44781")
    state = {"joint_2": 0.2 if drawer_open else 0.0}
    res = cabinet.ground(command, state=state)
    order = next(d for d in res.directives if d.part == "link_1")
    cond = next(d for d in res.directives if d.part == "link_2")
    assert cond.status is Status.REJECTED and cond.reason.startswith("a condition, not an order: ")
    assert res.configuration["joint_2"] == pytest.approx(state["joint_2"])
    if runs:
        assert order.status is Status.EXECUTED and res.configuration["joint_1"] == pytest.approx(math.pi / 2)
    else:
        assert order.status is Status.REJECTED and order.reason.startswith("not done: it was to be done ")
        assert res.configuration["joint_1"] == 0.0


@pytest.mark.parametrize("state, runs", [({"joint_1": 1.0, "joint_0": 0.0}, True), ({"joint_1": 1.0, "joint_0": 0.5}, False),
                                         ({"joint_1": 0.0, "joint_0": 0.0}, False)])
def test_conditions_joined_by_and_must_all_hold(partnet_dir, state, runs):
    """"Open the drawer if the left door is open and the right door is closed": each condition is asked
    and the drawer opens only when both hold (the second had been an order to close the right door)."""
    cabinet = load_asset(partnet_dir / "44781")
    res = cabinet.ground("open the drawer if the left door is open and the right door is closed", state=state)
    drawer = next(d for d in res.directives if d.part == "link_2")
    asked = [d for d in res.directives if d.part in ("link_0", "link_1")]
    assert len(asked) == 2 and all(d.reason.startswith("a condition, not an order: ") for d in asked)
    assert (drawer.status is Status.EXECUTED) == runs, drawer
    assert res.configuration["joint_0"] == state["joint_0"] and res.configuration["joint_1"] == state["joint_1"]


def test_a_state_word_before_the_objects_name_keeps_the_object(partnet_dir):
    """"Close the open microwave door", "close the fridge if it is open": the state word does not hide the
    object's name (they had said "no microwave door is open" and "no fridge is open" with the door open);
    a condition's other orders are gated with it ("…, close it and turn the top knob": the knob too)."""
    microwave = load_asset(partnet_dir / "7167")
    for command in ("close the open microwave door", "if the microwave door is open, close it"):
        d = microwave.ground(command, state={"joint_0": 1.0}).directives[0]
        assert (d.status, d.part, d.target.value) == (Status.EXECUTED, "link_0", 0.0), (command, d)
    res = microwave.ground("if the microwave door is open, close it and turn the top knob 90 degrees")
    assert res.configuration == microwave.graph.rest_configuration()
    assert {d.status for d in res.directives} == {Status.REJECTED}
    fridge = load_asset(partnet_dir / "12036")
    d = fridge.ground("close the fridge if it is open", state={"joint_1": 1.0}).directives[0]
    assert (d.status, d.part) == (Status.EXECUTED, "link_1"), d


def test_leaving_an_open_part_open_keeps_it_where_it_is(partnet_dir):
    """"Leave the left door open" of a door 57° open leaves it there (it had swung it to 90°); of a closed
    door it opens it."""
    cabinet = load_asset(partnet_dir / "44781")
    res = cabinet.ground("leave the left door open and close the right door", state={"joint_0": 1.0, "joint_1": 1.0})
    left = next(d for d in res.directives if d.part == "link_1")
    assert left.status is Status.EXECUTED and left.target.value == pytest.approx(1.0) and "left as it is" in left.reason
    assert res.configuration["joint_0"] == 0.0
    opened = cabinet.ground("leave the left door open").directives[0]
    assert opened.target.value == pytest.approx(math.pi / 2)


def test_a_condition_on_a_switch_whose_ends_are_unknown_asks(partnet_dir):
    """"Open the door if the button is pressed" on the dishwasher 12553, whose button's ends are not
    known: the door does not open on a guess (it had opened, the condition read as an order to press)."""
    dishwasher = load_asset(partnet_dir / "12553")
    res = dishwasher.ground("open the door if the button is pressed", state={"joint_1": 0.05})
    door = next(d for d in res.directives if d.part == "link_0")
    assert door.status is Status.ABSTAINED and door.question.startswith("I cannot tell whether the button is pressed")
    assert res.configuration["joint_0"] == 0.0


@pytest.mark.parametrize("category", ["cabinet", "dresser", "fridge", "microwave", "laptop"])
@pytest.mark.parametrize("back", ["put it back where it was", "return it to its original position",
                                  "undo that", "put it back the way it was"])
def test_back_where_it_was_is_where_the_command_found_it(category, back):
    """"Open the X, then <back>": the second stage takes the part to the value it had when the command
    began (a part-open start included), not to its closed end or its rest; "put everything back the
    way it was" after opening everything returns every part the command moved."""
    checked = 0
    for seed in range(3):
        asset = load_asset(f"procedural:{category}:{seed}")
        for kind, joints in _kinds(asset).items():
            for name, q_closed, q_open in joints[:1]:
                label = asset.graph.parts[asset.graph.joint(name).child].label
                if len(joints) > 1 and label.split()[-1] == kind and label == kind:
                    continue
                state = {name: _at(q_closed, q_open, 0.3)}
                res = asset.ground(f"open the {label} all the way, then {back}", state=state)
                acted = [d for d in res.directives if d.actionable]
                assert [d.status for d in acted] == [Status.EXECUTED] * 2, res.to_json()
                assert acted[0].target.value == pytest.approx(q_open), res.to_json()
                assert acted[1].target.value == pytest.approx(state[name]) and acted[1].stage == 2, res.to_json()
                assert res.configuration[name] == pytest.approx(state[name])
                checked += 1
        start = {j.name: _at(*_ends(asset, j), 0.2) for j in asset.graph.movable_joints if _ends(asset, j)}
        res = asset.ground("open everything, then put everything back the way it was", state=start)
        for jn, q in res.initial_configuration.items():
            assert res.configuration[jn] == pytest.approx(q), (jn, res.to_json())
    assert checked >= 2


def _ends(asset, joint):
    """(closed, open) of a joint whose open end is known, else None."""
    dec = scene_for(asset, default_text_encoder()).endpoints.get(joint.name)
    if dec is None or joint.type is JointType.CONTINUOUS or dec.margin < DEFAULT_ACTUATION.endpoint_margin:
        return None
    return dec.q_closed(joint), dec.q_open(joint)


@pytest.mark.parametrize("category", CATEGORIES)
def test_toggle_sends_an_opening_to_its_other_end(category):
    """"toggle the <part>" said of a door, lid or drawer: closed it opens fully, mostly open it closes
    (every procedural category, seed 0, every part of a kind with known ends)."""
    asset = load_asset(f"procedural:{category}:0")
    checked = 0
    for kind, joints in _kinds(asset).items():
        if len(joints) != 1:
            continue  # "the <kind>" names one part only when there is one
        ((name, qc, qo),) = joints
        for openness, goal in ((0.0, qo), (0.8, qc)):
            res = asset.ground(f"toggle the {kind}", state={name: _at(qc, qo, openness)})
            (d,) = res.directives
            assert d.status is Status.EXECUTED and d.joint == name, (category, kind, openness, res.to_json())
            assert math.isclose(d.target.value, goal, abs_tol=1e-6), (category, kind, openness, d.target)
            checked += 1
    if not checked:
        pytest.skip(f"no kind with one part of known ends in procedural:{category}:0")


def test_a_position_beside_halfway_is_a_position(partnet_dir):
    """"Close the door a bit less than halfway" from fully open puts it at 37.5 % (a position near
    halfway, not a step of a bit); "open it a bit more than halfway" from closed at 62.5 %."""
    cabinet = load_asset(partnet_dir / "44781")
    span = math.pi / 2
    (d,) = cabinet.ground("close the left door a bit less than halfway", state={"joint_1": span}).directives
    assert d.status is Status.EXECUTED and d.target.value == pytest.approx((0.5 - 0.5 * DEFAULT_PARSER.vague_little) * span)
    (d,) = cabinet.ground("open the left door a bit more than halfway").directives
    assert d.status is Status.EXECUTED and d.target.value == pytest.approx((0.5 + 0.5 * DEFAULT_PARSER.vague_little) * span)


def test_a_lid_put_down_closes_and_put_up_opens(partnet_dir):
    """"Put the front lid down" closes a box's flap as "lower the front lid" does (its edge goes down
    both ways, so the way down alone does not tell); "put the front lid up" opens it, where before it
    was rejected as unable to move up; a dishwasher door pushed down still opens."""
    box = load_asset(partnet_dir / "100129")
    lowered = box.ground("lower the front lid").directives[0].target.value
    (d,) = box.ground("put the front lid down").directives
    assert d.status is Status.EXECUTED and d.action == "close" and d.target.value == pytest.approx(lowered)
    raised = box.ground("raise the front lid").directives[0].target.value
    (d,) = box.ground("put the front lid up").directives
    assert d.status is Status.EXECUTED and d.action == "open" and d.target.value == pytest.approx(raised)
    (d,) = load_asset(partnet_dir / "12553").ground("push the door down").directives
    assert d.status is Status.EXECUTED and d.target.value == pytest.approx(math.pi / 2)
