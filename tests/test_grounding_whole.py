"""'Open the microwave': a phrase that names the whole object acts on its doors, lids and drawers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from artlang_warp.asset import load_asset
from artlang_warp.config import DEFAULT_GROUNDING
from artlang_warp.encoders.text import default_text_encoder
from artlang_warp.grounding import Status, scene_for
from artlang_warp.grounding.whole import control_parts, names_object, object_names, opening_parts

CATEGORIES = {"microwave": "microwave", "laptop": "laptop", "dishwasher": "dishwasher", "oven": "oven",
              "box": "box", "trash_can": "trash can", "safe": "safe", "fridge": "fridge", "cabinet": "cabinet",
              "washing_machine": "washing machine"}


def _actionable(res):
    ds = [d for d in res.directives if d.actionable]
    assert len(ds) == 1, res.to_json()
    return ds[0]


@pytest.mark.parametrize("category", sorted(CATEGORIES))
def test_open_the_object_opens_its_only_opening_or_asks_which(category):
    counts = {"one": 0, "several": 0}
    for seed in range(4):
        asset = load_asset(f"procedural:{category}:{seed}")
        scene = scene_for(asset, default_text_encoder())
        openings = {scene.names[i] for i, o in enumerate(opening_parts(scene)) if o}
        res = asset.ground(f"open the {CATEGORIES[category]}")
        d = _actionable(res)
        assert openings, category
        if len(openings) == 1:
            counts["one"] += 1
            assert (d.status, d.part) == (Status.EXECUTED, next(iter(openings))), res.to_json()
            assert d.target.openness == pytest.approx(1.0)
        else:
            counts["several"] += 1
            assert d.status is not Status.REJECTED, res.to_json()
            if d.status is Status.ABSTAINED:
                assert set(d.candidates) <= openings and len(d.candidates) >= 2
                assert d.question.startswith("Which")
            else:
                assert d.part in openings
    assert sum(counts.values()) == 4


def test_real_microwave_and_dishwasher(partnet_dir):
    microwave = load_asset(partnet_dir / "7167")  # a door and two knobs on a fixed body
    opened = _actionable(microwave.ground("open the microwave"))
    assert (opened.status, opened.part, opened.target.openness) == (Status.EXECUTED, "link_0", pytest.approx(1.0))
    closed = _actionable(microwave.ground("close the microwave", state={"joint_0": opened.target.value}))
    assert closed.status is Status.EXECUTED and closed.target.openness == pytest.approx(0.0)
    dishwasher = load_asset(partnet_dir / "12553")
    d = _actionable(dishwasher.ground("open the dishwasher halfway"))
    assert (d.status, d.part) == (Status.EXECUTED, "link_0")
    assert d.target.value == pytest.approx(math.pi / 4)


def test_a_part_named_after_the_object_stays_a_part():
    asset = load_asset("procedural:fridge:0")
    enc = default_text_encoder()
    scene = scene_for(asset, enc)
    assert "fridge" in object_names(asset, scene)
    phrases = ["fridge", "refrigerator", "fridge door", "door", "handle"]
    got = [names_object(p, v, asset, scene, enc, DEFAULT_GROUNDING.object_match) for p, v in zip(phrases, enc.encode(phrases))]
    assert got == [True, True, False, False, False]
    door = _actionable(asset.ground("open the fridge door"))
    assert door.status is Status.ABSTAINED and door.question == "Which door: the left door or the right door?"


def test_without_a_name_for_the_object_nothing_changes():
    asset = load_asset("procedural:microwave:0")
    asset.meta["category"] = None
    asset.name = "asset"
    d = _actionable(asset.ground("open the microwave"))
    assert d.status is Status.ABSTAINED and d.question.startswith("I could not find the microwave")


def test_question_over_different_kinds_qualifies_within_each_kind():
    asset = load_asset("procedural:cabinet:0")  # three doors and two drawers
    d = _actionable(asset.ground("open the cabinet"))
    assert d.status is Status.ABSTAINED
    assert d.question.startswith("Which do you mean: the left door, the middle door, the right door")


def test_object_words_in_front_of_a_part_noun_are_dropped(partnet_dir):
    """'the microwave door' is the door, not the body labelled 'microwave body'."""
    d = _actionable(load_asset(partnet_dir / "7167").ground("open the microwave door please"))
    assert (d.status, d.part) == (Status.EXECUTED, "link_0")
    d = _actionable(load_asset(partnet_dir / "12553").ground("open the dishwasher door halfway"))
    assert (d.status, d.part, d.target.value) == (Status.EXECUTED, "link_0", pytest.approx(math.pi / 4))


def test_dataset_category_answers_to_its_everyday_name(partnet_dir):
    cabinet = load_asset(partnet_dir / "44781")  # PartNet-Mobility "StorageFurniture"
    d = _actionable(cabinet.ground("open the cabinet"))
    assert d.status is Status.ABSTAINED
    assert d.question == "Which do you mean: the left door, the right door or the drawer?"


def test_everything_means_every_part_that_can_do_it(partnet_dir):
    desk = load_asset(partnet_dir / "23807")
    opened = {j.name: j.q1 for j in desk.graph.movable_joints}
    res = desk.ground("close everything", state=opened)
    assert {d.part for d in res.directives if d.status is Status.EXECUTED} == {"link_0", "link_1", "link_2", "link_3"}
    assert all(d.target.openness == pytest.approx(0.0) for d in res.directives)
    oven = load_asset("procedural:oven:0")  # a door with a handle fixed to it, and two knobs
    res = oven.ground("open everything")
    assert [(d.status, d.part) for d in res.directives] == [(Status.EXECUTED, "door")]
    # a pronoun with nothing to refer to is not "everything"
    assert [d.status for d in oven.ground("open them").directives] == [Status.ABSTAINED]


def test_everything_respects_exclusions_and_the_other_orders():
    cabinet = load_asset("procedural:cabinet:0")  # three doors, two drawers
    opened = {j.name: j.q1 for j in cabinet.graph.movable_joints}
    res = cabinet.ground("close everything except the left door", state=opened)
    assert res.configuration["left_door_joint"] == opened["left_door_joint"]
    assert all(res.configuration[j] == 0.0 for j in opened if j != "left_door_joint")
    res = cabinet.ground("close everything and open the left door", state=opened)
    assert not [d for d in res.directives if d.status is Status.REJECTED]
    assert res.configuration["left_door_joint"] > 0 and res.configuration["middle_door_joint"] == 0.0
    res = cabinet.ground("open everything but the drawers")
    assert {d.part for d in res.directives if d.actionable and d.status is Status.EXECUTED} == \
        {"left_door", "middle_door", "right_door"}
    dresser = load_asset("procedural:dresser:0")
    res = dresser.ground("open all drawers but the top ones")
    moved = {d.part for d in res.directives if d.actionable and d.status is Status.EXECUTED}
    assert moved and not {"top_left_drawer", "top_right_drawer"} & moved
    d = _actionable(load_asset("procedural:microwave:0").ground("press everything"))
    assert d.status is Status.ABSTAINED and d.question == "Which part should I press?"


@pytest.mark.parametrize("spec, command, status, part", [
    ("procedural:wardrobe:0", "pull out the shelf", Status.REJECTED, "shelf"),  # a fixed part, not the object
    ("46108", "open the drawer", Status.ABSTAINED, None),  # four doors, no drawer
    ("103100", "open the stapler body", Status.EXECUTED, "link_0"),  # a moving part named like the object
    ("procedural:microwave:0", "close the oven", Status.ABSTAINED, None),  # another object's name
])
def test_only_the_objects_own_names_name_it(spec, command, status, part, partnet_dir):
    asset = load_asset(spec if spec.startswith("procedural") else partnet_dir / spec)
    d = _actionable(asset.ground(command))
    assert (d.status, d.part) == (status, part), d


def test_a_part_the_object_lacks_is_not_found_rather_than_fixed(partnet_dir):
    d = _actionable(load_asset(partnet_dir / "7167").ground("open the microwave drawer"))
    assert d.status is Status.ABSTAINED and d.question.startswith("I could not find the microwave drawer")


def test_an_exclusion_that_names_nothing_stops_the_plural():
    cabinet = load_asset("procedural:cabinet:0")
    res = cabinet.ground("open everything except the left one")
    assert res.configuration == cabinet.graph.rest_configuration()
    assert _actionable(res).question == "Which part should I leave out?"
    res = cabinet.ground("open both drawers but the left one")  # "both" counts before the exception
    assert [(d.status, d.part) for d in res.directives if d.actionable] == [(Status.EXECUTED, "right_drawer")]


@pytest.mark.parametrize("category", ["laptop", "microwave", "fridge", "box", "oven"])
def test_open_it_with_nothing_before_it_is_the_object(category):
    """"open it" as the first words means the object: the same part, or the same question, as
    "open the <object>"; after "open the door", "then close it" is still the door."""
    for seed in range(3):
        asset = load_asset(f"procedural:{category}:{seed}")
        by_name = _actionable(asset.ground(f"open the {CATEGORIES[category]}"))
        by_pronoun = _actionable(asset.ground("open it"))
        assert (by_pronoun.status, by_pronoun.part, by_pronoun.question) == \
            (by_name.status, by_name.part, by_name.question), (category, seed)
    microwave = load_asset("procedural:microwave:0")
    first, then = microwave.ground("open the door, then close it").directives
    assert first.part == then.part == "door" and then.target.openness == pytest.approx(0.0)


@pytest.mark.parametrize("category", sorted(CATEGORIES))
def test_turn_on_the_object_works_its_controls_never_its_openings(category):
    """"turn on the oven", "switch the microwave off", "start the washer": the object's switches, knobs and buttons (one
    executes, several ask which), never a door or lid, which "open the <object>" would move."""
    for seed in range(3):
        asset = load_asset(f"procedural:{category}:{seed}")
        scene = scene_for(asset, default_text_encoder())
        controls = {scene.names[i] for i, c in enumerate(control_parts(scene)) if c}
        openings = {scene.names[i] for i, o in enumerate(opening_parts(scene)) if o}
        name = CATEGORIES[category]
        for command in (f"turn on the {name}", f"switch the {name} off", f"start the {name}"):
            res = asset.ground(command)
            moved = {d.part for d in res.directives if d.status is Status.EXECUTED}
            assert not moved & openings, (command, seed, res.to_json())
            d = _actionable(res)
            if d.status is Status.ABSTAINED and d.candidates and controls:
                assert set(d.candidates) <= controls, (command, seed, res.to_json())


@pytest.mark.parametrize("command, openness", [("flip the laptop open", 1.0), ("flip the laptop closed", 0.0)])
def test_a_switching_verb_with_a_state_word_opens_or_closes(command, openness):
    """"Flip" switches things on and off, but "flip the laptop open" says the state: its lid opens."""
    laptop = load_asset("procedural:laptop:0")
    d = _actionable(laptop.ground(command, state={"lid_joint": 0.5}))
    assert d.status is Status.EXECUTED and d.part == "lid" and d.target.openness == pytest.approx(openness), d


def test_turning_a_button_on_or_off_presses_it():
    microwave = load_asset("procedural:microwave:0")
    (pressed,) = microwave.ground("press the top button").directives
    for command in ("turn on the top button", "switch the top button off"):
        (d,) = microwave.ground(command).directives
        assert (d.status, d.part, d.action) == (Status.EXECUTED, "top_button", "press")
        assert d.target.value == pytest.approx(pressed.target.value)
    (d,) = load_asset("procedural:oven:0").ground("turn on the oven").directives
    assert d.status is Status.ABSTAINED and d.question == "Which knob: the left knob or the right knob?"


def test_starting_a_dishwasher_presses_its_button(partnet_dir):
    dishwasher = load_asset(partnet_dir / "12553")  # a door and one button
    for command in ("start the dishwasher", "turn the dishwasher on", "stop the dishwasher"):
        (d,) = dishwasher.ground(command).directives
        assert (d.status, d.part, d.action) == (Status.EXECUTED, "link_1", "press"), (command, d)


def test_a_switch_whose_on_position_is_unknown_asks_which_is_on(partnet_dir):
    """The question asks for the position the command wants: on for "turn on", off for "turn off" (an
    off command had asked which position is on)."""
    faucet = load_asset(partnet_dir / "148")
    for command, question in [("turn on the faucet", "Which position of the switch turns the faucet on?"),
                              ("turn the tap off", "Which position of the switch turns the tap off?"),
                              ("turn it on", "Which position of the switch is on?"),
                              ("turn on the water", "Which position of the switch turns the water on?"),
                              ("shut off the water", "Which position of the switch turns the water off?"),
                              ("turn the switch off", "Which position of the switch is off?")]:
        (d,) = faucet.ground(command).directives
        assert d.status is Status.ABSTAINED and d.part == "link_0", (command, d)
        assert d.question == question, (command, d.question)
    (d,) = faucet.ground("open the faucet").directives  # nothing opens: its turning control, not its base
    assert d.status is Status.ABSTAINED and d.part == "link_0", d
    assert d.question == "Which position of the switch opens the faucet?", d
    (d,) = load_asset(partnet_dir / "102873").ground("open the camera").directives  # buttons do not open it
    assert d.status is Status.REJECTED and "fixed" in d.reason


def test_a_box_opens_all_its_flaps_and_glasses_fold_both_legs(partnet_dir):
    """Categories whose openings people work at once (``OPENS_TOGETHER``): the object's name acts on
    every opening, as the plural would; a fridge with two doors opens one of them (its bigger door, see
    ``test_open_the_fridge_is_its_clearly_bigger_door_and_the_freezer_the_smaller``), not both."""
    box = load_asset(partnet_dir / "100129")  # two lids
    by_name = box.ground("open the box")
    by_plural = box.ground("open both lids")
    assert [(d.status, d.part, d.target.value) for d in by_name.directives] == \
        [(d.status, d.part, d.target.value) for d in by_plural.directives]
    assert len(by_name.directives) == 2 and all(d.status is Status.EXECUTED for d in by_name.directives)
    glasses = load_asset(partnet_dir / "101326")  # two legs
    folded = glasses.ground("fold the glasses")
    assert sorted(d.part for d in folded.directives) == ["link_0", "link_1"]
    assert folded.configuration == glasses.ground("fold both legs").configuration
    (d,) = load_asset(partnet_dir / "12036").ground("open the fridge").directives
    assert d.status is Status.EXECUTED and d.part == "link_0"


@pytest.mark.parametrize("side", ["left", "right"])
def test_a_side_of_the_whole_object_is_a_side_word(side):
    """"The knob on the left of the oven" is its left knob: a side of the object, not a part left of
    its body (which no knob is)."""
    asset = load_asset("procedural:oven:0")
    res = asset.ground(f"turn the knob on the {side} of the oven by 30 degrees")
    d = _actionable(res)
    assert d.status is Status.EXECUTED and asset.graph.parts[d.part].label == f"{side} knob", res.to_json()


def test_parts_alike_on_one_side_of_the_object_still_ask():
    """A desk whose drawers are all in its right pedestal: "the drawer on the right side of the desk"
    could be any of them, so it asks; "the top drawer on the right side" is the top one; the plural
    is all of them."""
    asset = load_asset("procedural:desk:0")
    movable = {j.child for j in asset.graph.movable_joints}
    drawers = {n for n in movable if "drawer" in (asset.graph.parts[n].label or "") and "handle" not in asset.graph.parts[n].label}
    d = _actionable(asset.ground("open the drawer on the right side of the desk"))
    assert d.status is Status.ABSTAINED and set(d.candidates) == drawers
    d = _actionable(asset.ground("open the top drawer on the right side of the desk"))
    assert d.status is Status.EXECUTED and d.part == "top_drawer"
    res = asset.ground("open the drawers on the right side of the desk")
    assert {d.part for d in res.directives if d.actionable and d.status is Status.EXECUTED} == drawers


@pytest.mark.parametrize("spec, command, label", [
    ("procedural:microwave:0", "open the microwave oven", "door"),
    ("procedural:trash_can:0", "open the rubbish bin", "lid"),
    ("procedural:washing_machine:0", "open the machine door", "door"),
])
def test_everyday_names_of_the_object(spec, command, label):
    """Words people use for the whole object ("microwave oven", "rubbish bin", "the machine") name it,
    and a multi-word name is not cut into an object word and a part ("microwave" + "oven")."""
    asset = load_asset(spec)
    (d,) = [r for r in asset.ground(command).directives if r.actionable]
    assert d.status is Status.EXECUTED and d.label == label, d


@pytest.mark.parametrize("command", ["roll the trash can forward", "push the bin back", "lift the trash can",
                                     "move the trash can to the left", "pull the trash can"])
def test_moving_the_whole_object_is_rejected_not_done_to_a_part(command, partnet_dir):
    """A moving verb said of the object with no word for the state it should end in moves the object
    itself, which stands fixed: the lid stays shut and the reason says what does move."""
    can = load_asset(partnet_dir / "11361")
    res = can.ground(command)
    d = _actionable(res)
    assert d.status is Status.REJECTED, res.to_json()
    assert d.reason.endswith("it stands fixed as a whole; its lid and wheels move"), d.reason
    assert res.configuration == can.graph.rest_configuration()


@pytest.mark.parametrize("command", ["pull the trash can open", "open the trash can", "lift the lid of the trash can"])
def test_a_state_word_still_opens_the_object(command, partnet_dir):
    can = load_asset(partnet_dir / "11361")
    d = _actionable(can.ground(command))
    assert d.status is Status.EXECUTED and d.label == "lid" and d.target.openness == pytest.approx(1.0), d


@pytest.mark.parametrize("seed", range(4))
def test_the_main_opening_of_a_washer_is_its_door(seed):
    """A washer's door is four times its detergent drawer: "open the washer" opens the door; "open the
    drawer" still opens the drawer. A fridge's fresh-food door is about twice its freezer drawer, and
    "open the fridge" is that door too."""
    washer = load_asset(f"procedural:washing_machine:{seed}")
    d = _actionable(washer.ground("open the washer"))
    assert d.status is Status.EXECUTED and d.label == "door", d
    assert _actionable(washer.ground("open the drawer")).label == "drawer"
    assert _actionable(washer.ground("open it 10 cm")).label == "drawer"  # a distance fits the slider
    d = _actionable(load_asset("procedural:fridge:1").ground("open the fridge"))
    assert d.status is Status.EXECUTED and d.label == "door", d


@pytest.mark.parametrize("seed", range(6))
def test_open_the_fridge_is_its_clearly_bigger_door_and_the_freezer_the_smaller(seed, partnet_dir):
    """"Open the fridge" opens the opening whose face is at least 1.5 times every other's (the fresh-food
    door) and asks where two are alike (side-by-side, French doors); "open the freezer" never opens that
    bigger one, and "the fridge door" is that one too; "close the fridge" still closes every door. Areas
    from the meshes, over generated fridges and the PartNet-Mobility one."""
    from artlang_warp.grounding.nodes import MAIN_OPENING_RATIOS

    fridge = load_asset(f"procedural:fridge:{seed}") if seed < 5 else load_asset(partnet_dir / "12036")
    scene = scene_for(fridge, default_text_encoder())
    ways = [scene.names[m] for m in np.flatnonzero(opening_parts(scene))]
    g = fridge.graph
    right, up = (np.abs(np.asarray(v, float)) for v in (g.frame.viewer_right, g.frame.up))
    ext = {n: np.ptp(np.asarray(g.posed_vertices()[n]), axis=0) for n in ways}
    area = sorted(((float((e @ right) * (e @ up)), n) for n, e in ext.items()), reverse=True)
    d = _actionable(fridge.ground("open the fridge"))
    if area[0][0] >= MAIN_OPENING_RATIOS["refrigerator"] * area[1][0]:
        assert d.status is Status.EXECUTED and d.part == area[0][1], (area, d)
        assert _actionable(fridge.ground("open the freezer")).part != area[0][1]
        if fridge.graph.parts[area[0][1]].label.endswith("door"):  # "the fridge door": that door too
            assert _actionable(fridge.ground("open the fridge door")).part == area[0][1]
    else:
        assert d.status is Status.ABSTAINED, (area, d)
    doors = {n for n in ways if (g.parts[n].label or "").endswith("door")}
    closed = fridge.ground("close the fridge")
    assert {r.part for r in closed.directives if r.status is Status.EXECUTED} >= doors


def test_a_pronoun_after_something_not_on_the_asset_is_the_order_before_it(partnet_dir):
    """"Open the top door, take out the milk, then close it": the milk is not part of the fridge, so
    "it" is the door; the milk itself is not found."""
    fridge = load_asset(partnet_dir / "12036")
    opened, milk, closed = fridge.ground("open the top door, take out the milk, then close it").directives
    assert opened.status is closed.status is Status.EXECUTED and opened.part == closed.part == "link_1"
    assert closed.target.openness == pytest.approx(0.0) and milk.status is Status.ABSTAINED
    (d,) = [d for d in fridge.ground("open the top door and close it").directives if d.text == "it"]
    assert d.part == "link_1"  # a pronoun whose antecedent is found stays with it


def test_a_burner_of_a_stove_is_the_knob_that_turns_it(partnet_dir):
    """A stove's burners are not parts: "turn the right burner off" is its right knob (back to its rest
    angle: the PartNet oven's knobs turn without end), "turn off the burners" every knob, "turn the
    right burner to medium" the procedural oven's right knob, halfway; the oven answers to "stove".
    A microwave has no burner to find."""
    oven = load_asset(partnet_dir / "101773")
    knobs = {n for n, p in oven.graph.parts.items() if p.label == "knob"}
    d = _actionable(oven.ground("turn the right burner off", state={"joint_3": 1.0}))
    knob = _actionable(oven.ground("turn the right knob off", state={"joint_3": 1.0}))
    assert d.status is Status.EXECUTED and d.part == knob.part and d.target.value == 0.0, d.reason
    res = oven.ground("turn off the burners")
    assert {x.part for x in res.directives if x.status is Status.EXECUTED} == knobs, res.to_json()
    d = _actionable(oven.ground("turn off the stove"))
    assert "could not find" not in (d.question or "") and d.part not in knobs, d.question
    gen = load_asset("procedural:oven:0")
    d = _actionable(gen.ground("turn the right burner to medium"))
    j = gen.graph.joint(d.joint)
    assert d.status is Status.EXECUTED and d.part == "right_knob"
    assert math.isclose(d.target.value, 0.5 * (j.lower + j.upper))
    d = _actionable(gen.ground("turn on the left burner"))
    assert d.part == "left_knob" and d.question == "Which position of the left knob turns the left burner on?"
    d = _actionable(load_asset(partnet_dir / "7167").ground("turn the left burner on"))
    assert d.status is Status.ABSTAINED and d.part is None


def test_pressing_the_whole_object_presses_its_button_or_shuts_it(partnet_dir):
    """"Press the dishwasher" presses its one button (it had been rejected as its fixed body); "press
    the oven" asks which of its buttons (its knobs turn and cannot be pressed); "press the stapler",
    which has nothing to press, shuts it as "close the stapler" does (it had swung its magazine arm
    160° open)."""
    washer = load_asset(partnet_dir / "12553")
    d = _actionable(washer.ground("press the dishwasher"))
    assert d.status is Status.EXECUTED and washer.graph.parts[d.part].label == "button"
    d = _actionable(load_asset(partnet_dir / "101773").ground("press the oven"))
    assert d.status is Status.ABSTAINED and d.question.startswith("Which button")
    stapler = load_asset(partnet_dir / "103100")
    for cmd in ("press the stapler", "press down on the stapler"):
        res, shut = stapler.ground(cmd), stapler.ground("close the stapler")
        assert res.configuration == shut.configuration and _actionable(res).status is Status.EXECUTED, cmd


def test_a_time_set_on_a_timer_moves_nothing_and_says_why(partnet_dir):
    """A microwave's timer is one of its knobs, and no knob is marked in minutes: "set the timer for 5
    minutes" / "set the timer knob to 2 minutes" move nothing and say how to ask instead (the first had
    been "I could not find the timer", the second a turn to 2 % of the range); a duration said of
    another order is still skipped ("open the door for 5 seconds" opens it)."""
    microwave = load_asset(partnet_dir / "7167")
    knobs = {n for n, p in microwave.graph.parts.items() if p.label == "knob"}
    for cmd in ("set the timer for 5 minutes", "set the timer knob to 2 minutes"):
        res = microwave.ground(cmd)
        d = _actionable(res)
        assert d.status is Status.REJECTED and d.part in knobs and "not marked in time" in d.reason, (cmd, d.reason)
        assert res.configuration == microwave.graph.rest_configuration()
    assert _actionable(microwave.ground("open the door for 5 seconds")).status is Status.EXECUTED


@pytest.mark.parametrize("command", ["set the oven to 180 degrees", "preheat the oven to 350", "heat it to 400 F",
                                     "turn the oven to 200 degrees celsius", "set the temperature to 200 °C"])
def test_a_temperature_moves_no_knob_and_says_why(command, partnet_dir):
    """An oven's knobs are not marked in degrees of heat: a temperature moves nothing and says how to ask
    instead, naming a knob (the first had been "the oven body: it is fixed", the second asked what to do,
    the third split "F" off as a part, the fourth split "celsius" off); an angle of a knob stays one."""
    oven = load_asset(partnet_dir / "101773")
    knobs = {n for n, p in oven.graph.parts.items() if p.label == "knob"}
    res = oven.ground(command)
    assert len(res.directives) == 1, [d.to_json() for d in res.directives]
    d = res.directives[0]
    assert d.status is Status.REJECTED and d.part in knobs and "marked as a temperature" in d.reason, d.reason
    assert res.configuration == oven.graph.rest_configuration()
    turned = oven.ground("turn the left knob to 180 degrees").directives[0]
    assert turned.status is Status.EXECUTED and turned.target.value == pytest.approx(math.pi)


@pytest.mark.parametrize("command", ["set the power to high", "turn the knob", "turn the power up to full"])
def test_a_setting_no_endless_knob_has_is_rejected_without_asking_which(command, partnet_dir):
    """A microwave's two knobs turn without end: an end or a share of a range they do not have is
    rejected at once with how to say it instead; asking "which knob?" first (as it had) led only to the
    same rejection. ("power" is a microwave's knob, as its "timer" is.)"""
    microwave = load_asset(partnet_dir / "7167")
    knobs = {n for n, p in microwave.graph.parts.items() if p.label == "knob"}
    res = microwave.ground(command)
    assert len(res.directives) == 1, [d.to_json() for d in res.directives]
    d = res.directives[0]
    assert d.status is Status.REJECTED and d.part in knobs and "turns without end" in d.reason, d
    turned = microwave.ground("turn the top knob by 90 degrees").directives[0]
    assert turned.status is Status.EXECUTED and turned.target.value == pytest.approx(math.pi / 2)


@pytest.mark.parametrize("source,command,name", [
    ("procedural:washing_machine:0", "turn the dial to cotton", "cotton"),
    ("procedural:washing_machine:0", "set the washer to the delicates program", "delicates"),
    ("7167", "set the microwave to defrost", "defrost"),
    ("101773", "turn the left knob to grill", "grill"),
])
def test_a_setting_said_by_its_name_moves_nothing_and_says_why(source, command, name, partnet_dir):
    """No joint's positions carry names: "turn the dial to cotton" rejects on the knob with how to say
    it instead (it had been two orders, the knob turned with no amount and "I could not find
    cotton"; "set the microwave to defrost" had asked what to do with the microwave)."""
    asset = load_asset(source if source.startswith("procedural") else partnet_dir / source)
    res = asset.ground(command)
    assert len(res.directives) == 1, [d.to_json() for d in res.directives]
    d = res.directives[0]
    assert d.status is Status.REJECTED and "knob" in asset.graph.parts[d.part].label, d
    assert f"where '{name}' is is not known" in d.reason, d.reason
    assert res.configuration == asset.graph.rest_configuration()


def test_a_temperature_on_an_object_without_controls_says_so(partnet_dir):
    """A fridge with no knob: "set the fridge to 4 degrees" says no part is marked as a temperature (it
    had been read as turning the whole fridge by 4°); "open the fridge to 90 degrees" is still an angle."""
    fridge = load_asset(partnet_dir / "12036")
    d = fridge.ground("set the fridge to 4 degrees").directives[0]
    assert d.status is Status.REJECTED and "marked as a temperature" in d.reason, d.reason
    opened = fridge.ground("open the top door to 90 degrees").directives[0]
    assert opened.status is Status.EXECUTED and opened.target.value == pytest.approx(math.pi / 2), opened.reason


@pytest.mark.parametrize("command", ["preheat the oven", "bake a cake", "cook the food"])
def test_a_verb_that_moves_no_joint_asks_what_to_do(command, partnet_dir):
    """Cooking verbs name no motion: "preheat the oven" asks what to do with it (it had been rejected
    as moving the fixed oven body), "bake a cake" / "cook the food" ask too (they had been corrected to
    "make a" and "look the fold"); nothing moves."""
    oven = load_asset(partnet_dir / "101773")
    res = oven.ground(command)
    d = _actionable(res)
    assert d.status is Status.ABSTAINED and d.question.startswith("What should I do with"), (d.reason, d.question)
    assert d.reason == f"I do not know how to '{command.split()[0]}'"
    assert res.configuration == oven.graph.rest_configuration()


def test_an_action_on_the_fixed_body_named_is_rejected_with_why(partnet_dir):
    """"Open the oven body" is found and cannot open: rejected with why (it had asked "I could not find
    the oven body. Did you mean the oven body, ...?")."""
    oven = load_asset(partnet_dir / "101773")
    for cmd in ("open the oven body", "press the body"):
        d = _actionable(oven.ground(cmd))
        assert d.status is Status.REJECTED and d.reason == "the oven body: it is fixed and cannot move", cmd
        assert oven.graph.parts[d.part].label == "oven body"
