"""Everyday part names: "the laptop screen" is the laptop's lid, "the arms" of glasses are its legs."""

from __future__ import annotations

import numpy as np
import pytest

from artlang_warp.asset import load_asset
from artlang_warp.grounding import Status
from artlang_warp.grounding.part_names import as_part_kind
from artlang_warp.grounding.scene import scene_for
from artlang_warp.encoders.text import default_text_encoder


def _acted(res):
    return [d for d in res.directives if d.actionable]


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("command", ["open the laptop screen", "open the screen", "raise the display"])
def test_laptop_screen_is_its_lid(seed, command):
    asset = load_asset(f"procedural:laptop:{seed}")
    (d,) = _acted(asset.ground(command))
    assert d.status is Status.EXECUTED and d.label == "lid", d
    closed = asset.ground("close the screen")
    assert _acted(closed)[0].label == "lid"


def test_everyday_names_are_per_category():
    """A microwave has no "screen" to stand for: the word is left alone and nothing matches it."""
    asset = load_asset("procedural:microwave:0")
    scene = scene_for(asset, default_text_encoder())
    assert as_part_kind("screen", asset, scene) == "screen"
    (d,) = _acted(asset.ground("open the screen"))
    assert d.status is Status.ABSTAINED


def test_a_part_named_by_the_word_keeps_it():
    asset = load_asset("procedural:laptop:0")
    scene = scene_for(asset, default_text_encoder())
    assert as_part_kind("screen", asset, scene) == "lid"
    assert as_part_kind("left screen", asset, scene) == "left lid"
    lid = next(n for n, p in asset.graph.parts.items() if p.label == "lid")
    asset.graph.parts[lid].label = "screen"
    scene = scene_for(asset, default_text_encoder())
    assert as_part_kind("screen", asset, scene) == "screen"


@pytest.mark.parametrize("command", ["open the detergent drawer", "open the soap drawer"])
def test_a_compound_word_no_part_has_does_not_hide_the_kind(command):
    """The washer's one drawer is "the detergent drawer"; the extra word is in no part's name."""
    asset = load_asset("procedural:washing_machine:0")
    (d,) = _acted(asset.ground(command))
    assert d.status is Status.EXECUTED and d.label == "drawer", d


def test_a_compound_word_a_part_has_still_counts():
    from artlang_warp.grounding.part_names import without_unknown_compounds

    asset = load_asset("procedural:fridge:0")
    scene = scene_for(asset, default_text_encoder())
    assert without_unknown_compounds("freezer door", "freezer door", scene) == "door"
    left = next(n for n, p in asset.graph.parts.items() if p.label == "left door")
    asset.graph.parts[left].label = "freezer door"
    scene = scene_for(asset, default_text_encoder())
    assert without_unknown_compounds("freezer door", "freezer door", scene) == "freezer door"
    (d,) = _acted(asset.ground("open the freezer door"))
    assert d.status is Status.EXECUTED and d.part == left


@pytest.mark.parametrize("spec, command", [
    ("procedural:nightstand:2", "open the microwave door"),  # another object's door
    ("procedural:nightstand:2", "open the cupboard door"),
    ("procedural:cabinet:0", "open the chest of drawers"),  # not what this cabinet is called
])
def test_words_for_another_object_move_nothing(spec, command):
    asset = load_asset(spec)
    res = asset.ground(command)
    assert all(d.status is not Status.EXECUTED for d in _acted(res)), res.to_json()
    assert res.configuration == asset.graph.rest_configuration()


def test_a_fridge_freezer_is_its_drawer_or_one_of_its_doors():
    """A fridge with a door and a drawer: the freezer is the drawer. With two doors and no drawer, the
    freezer is one of the doors: the smaller one (``test_a_fridges_freezer_is_its_smaller_compartment``)."""
    drawer_fridge = load_asset("procedural:fridge:1")
    (d,) = _acted(drawer_fridge.ground("open the freezer"))
    assert d.status is Status.EXECUTED and d.label == "drawer", d
    (d,) = _acted(drawer_fridge.ground("open the freezer door"))
    assert d.status is Status.EXECUTED and d.label == "door", d
    (d,) = _acted(load_asset("procedural:fridge:0").ground("open the freezer"))
    assert d.status is Status.EXECUTED and d.label == "left door", d  # the narrower of a side-by-side


def test_a_knob_is_a_dial_and_a_dial_a_knob_on_any_object():
    oven = load_asset("procedural:oven:0")  # knobs labelled "left knob", "right knob"
    for side in ("left", "right"):
        (d,) = oven.ground(f"turn the {side} dial by 45 degrees").directives
        assert (d.status, d.part) == (Status.EXECUTED, f"{side}_knob"), d
    safe = load_asset("procedural:safe:0")  # one part labelled "dial"
    (d,) = safe.ground("turn the knob by 90 degrees").directives
    assert (d.status, d.part) == (Status.EXECUTED, "dial"), d


def test_a_fridges_freezer_is_its_smaller_compartment():
    """"Open the freezer" on a fridge with no part named freezer: its smaller door (the top one of a
    top-freezer, the narrow side of a side-by-side); two drawers alike still ask."""
    for seed, want in ((2, "top_door"), (0, "left_door")):
        fridge = load_asset(f"procedural:fridge:{seed}")
        doors = [n for n, p in fridge.graph.parts.items() if (p.label or "").endswith("door")]
        posed = fridge.graph.posed_vertices(None)
        size = {n: float(np.prod(posed[n].max(0) - posed[n].min(0))) for n in doors}
        assert min(size, key=size.get) == want
        (d,) = fridge.ground("open the freezer").directives
        assert (d.status, d.part) == (Status.EXECUTED, want), d.to_json()
    (d,) = load_asset("procedural:fridge:4").ground("open the freezer").directives
    assert d.status is Status.ABSTAINED


@pytest.mark.parametrize("command, want", [
    ("open the freezer compartment", "top_door"),  # the smaller of a top-freezer's two doors
    ("open the freezer section", "top_door"),
    ("open the bottom compartment", "bottom_door"),
    ("open the lower section halfway", "bottom_door"),
    ("open the top half", "top_door"),
])
def test_a_region_of_the_object_is_the_part_that_closes_it(command, want):
    fridge = load_asset("procedural:fridge:2")
    (d,) = _acted(fridge.ground(command))
    assert (d.status, d.part) == (Status.EXECUTED, want), d.to_json()
    assert d.target.openness == pytest.approx(0.5 if "halfway" in command else 1.0)  # "half" is no amount
    assert d.text.split()[-1] in ("compartment", "section", "top")  # said as it was said


def test_a_region_alone_is_the_object():
    """"Open the compartment" of a microwave is its door; of a fridge, as "open the fridge", its
    fresh-food door (twice its freezer's size); "both compartments" are both."""
    (d,) = _acted(load_asset("procedural:microwave:0").ground("open the cooking chamber"))
    assert d.status is Status.EXECUTED and d.label.endswith("door"), d.to_json()
    fridge = load_asset("procedural:fridge:2")
    (d,) = _acted(fridge.ground("open the compartment"))
    assert (d.status, d.part) == (Status.EXECUTED, _acted(fridge.ground("open the fridge"))[0].part), d.to_json()
    assert d.part != _acted(fridge.ground("open the freezer"))[0].part
    both = _acted(fridge.ground("open both compartments"))
    assert sorted(d.part for d in both if d.status is Status.EXECUTED) == ["bottom_door", "top_door"]


def test_a_part_named_by_a_region_word_keeps_it():
    """Where a part's own name has the word, it is that part: a fridge whose top door is labelled
    "compartment door"."""
    fridge = load_asset("procedural:fridge:2")
    fridge.graph.parts["top_door"].label = "compartment door"
    (d,) = _acted(fridge.ground("open the compartment"))
    assert (d.status, d.part) == (Status.EXECUTED, "top_door"), d.to_json()


@pytest.mark.parametrize("command", ["push the door button", "hit the door release", "press the door latch button"])
def test_a_thing_named_after_the_part_it_is_on_is_not_that_part(command, partnet_dir):
    """"The door button" of a microwave without buttons is no button it has, not its door: the door
    stays shut and the answer says what was not found."""
    microwave = load_asset(partnet_dir / "7167")
    res = microwave.ground(command)
    (d,) = _acted(res)
    assert d.status is Status.ABSTAINED and d.reason.startswith("nothing on this asset matches"), d.to_json()
    assert res.configuration == microwave.graph.rest_configuration()


def test_the_door_button_among_buttons_is_one_of_the_buttons():
    microwave = load_asset("procedural:microwave:0")  # a door and three buttons
    (d,) = _acted(microwave.ground("press the door button"))
    assert d.status is Status.ABSTAINED and d.question.startswith("Which button"), d.to_json()
    assert all(microwave.graph.parts[c].label.endswith("button") for c in d.candidates)
    for command in ("open the door", "open the microwave door"):
        (d,) = _acted(microwave.ground(command))
        assert d.status is Status.EXECUTED and d.part == "door", command


@pytest.mark.parametrize("command, plain", [("pull the top drawer front", "pull the top drawer"),
                                            ("push the bottom drawer front in", "push the bottom drawer in"),
                                            ("close the drawer fronts", "close the drawers")])
def test_a_drawer_front_is_the_drawer(command, plain, partnet_dir):
    """"The drawer front" is the drawer itself (it had been read as the drawer and a second part named
    "front"): the same parts move to the same places as the order without "front"."""
    chest = load_asset(partnet_dir / "45261")
    state = {j.name: 0.5 * j.upper for j in chest.graph.movable_joints}
    res, want = chest.ground(command, state=state), chest.ground(plain, state=state)
    assert [(d.part, d.status) for d in res.directives] == [(d.part, d.status) for d in want.directives]
    assert res.configuration == want.configuration and res.configuration != state


def test_a_cameras_shutter_is_one_of_its_buttons(partnet_dir):
    """"Press the shutter" on the PartNet camera asks which of its two buttons (it had found nothing),
    as "press the button" does; the lens is its "zoom ring"."""
    camera = load_asset(partnet_dir / "102873")
    (d,) = _acted(camera.ground("press the shutter"))
    (b,) = _acted(camera.ground("press the button"))
    assert d.status is Status.ABSTAINED and set(d.candidates) == set(b.candidates)
    assert d.question.startswith("Which button")
    (z,) = _acted(camera.ground("turn the zoom ring by 30 degrees"))
    assert z.status is Status.EXECUTED and camera.graph.parts[z.part].label == "lens"


def test_a_part_or_joint_named_as_the_urdf_names_it_is_that_part(partnet_dir):
    """Scripts name links and joints as the files do: "open link_1" opens link_1, "set joint_0 to 30
    degrees" moves joint_0's part to 30°, "the drawer above link_0" uses link_0 as the landmark (they
    had found nothing: "link_1" was read as "link" number 1, "joint_0" as "joint" and an amount 0); a
    name the asset lacks finds nothing."""
    import math

    asset = load_asset(partnet_dir / "44781")
    (d,) = _acted(asset.ground("open link_1"))
    assert (d.status, d.part, d.joint) == (Status.EXECUTED, "link_1", "joint_1")
    (d,) = _acted(asset.ground("set joint_0 to 30 degrees"))
    assert (d.status, d.part) == (Status.EXECUTED, "link_0") and d.target.value == pytest.approx(math.radians(30))
    (d,) = _acted(asset.ground("open the drawer above link_0"))
    assert d.status is Status.EXECUTED and asset.graph.parts[d.part].label == "drawer"
    (d,) = _acted(asset.ground("open link_9"))
    assert d.status is Status.ABSTAINED
    cabinet = load_asset("procedural:cabinet:0")
    (d,) = _acted(cabinet.ground("open left_door halfway"))
    assert (d.status, d.part) == (Status.EXECUTED, "left_door") and d.target.openness == pytest.approx(0.5)
