"""Grounding and calibrated actuation on real and procedural assets, with the default text encoder."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from artlang_warp.asset import load_asset
from artlang_warp.cli.main import main
from artlang_warp.grounding import Status, ground


@pytest.fixture(scope="module")
def cabinet(partnet_dir):
    """PartNet-Mobility 44781: two doors (link_0 left, link_1 right as the viewer sees them) and a drawer."""
    return load_asset(partnet_dir / "44781")


def _only(res, actionable=True):
    ds = [d for d in res.directives if d.actionable == actionable]
    assert len(ds) == 1, res.to_json()
    return ds[0]


def test_left_door_is_link_1_and_half_drawer_is_22cm(cabinet):
    d = _only(cabinet.ground("open the left door"))
    assert (d.status, d.part, d.joint) == (Status.EXECUTED, "link_1", "joint_1")
    assert d.target.value == pytest.approx(math.pi / 2)
    assert d.target.openness == pytest.approx(1.0)
    d = _only(cabinet.ground("pull the drawer out halfway"))
    assert (d.status, d.joint) == (Status.EXECUTED, "joint_2")
    assert d.target.value == pytest.approx(0.22)
    assert d.target.unit == "m"


def test_viewer_and_object_frames_are_mirror_images(cabinet):
    viewer = _only(cabinet.ground("open the left door")).part
    obj = _only(cabinet.ground("open the cabinet's left door")).part
    assert {viewer, obj} == {"link_0", "link_1"}
    assert _only(cabinet.ground("open its right door")).part == viewer


def test_two_identical_doors_abstain_with_both_candidates_and_a_question(cabinet):
    d = _only(cabinet.ground("open the door"))
    assert d.status is Status.ABSTAINED
    assert set(d.candidates[:2]) == {"link_0", "link_1"}
    assert d.question is not None and "left" in d.question and "right" in d.question
    assert d.target is None
    assert cabinet.ground("open the door").configuration == cabinet.graph.rest_configuration()


def test_relation_with_reference_only_landmark(cabinet):
    # In 44781 the drawer sits above the two doors.
    res = cabinet.ground("open the drawer above the left door")
    act = _only(res)
    assert (act.status, act.part) == (Status.EXECUTED, "link_2")
    landmark = _only(res, actionable=False)
    assert landmark.part == "link_1" and landmark.target is None
    assert set(res.configuration) == set(cabinet.movable_joint_names)


@pytest.mark.parametrize("command, reason_word", [
    ("open the left door by 120 degrees", "90°"),
    ("open the drawer by 10 degrees", "slides"),
    ("pull the drawer out by 90 cm", "outside its range"),
    ("turn the drawer", "slides"),
    ("open the left door to minus 10 degrees", "the left door stops at fully closed; the request would take it 10° past"),
    ("close the left door by 30 degrees", "stops at fully closed; the request would take it 30° past closed"),
])
def test_rejected_requests_say_why_and_never_clip(cabinet, command, reason_word):
    res = cabinet.ground(command)
    d = _only(res)
    assert d.status is Status.REJECTED, res.to_json()
    assert reason_word in d.reason
    assert res.configuration == cabinet.graph.rest_configuration()


def test_a_distance_on_a_hinged_part_is_the_travel_of_its_edge(cabinet):
    """"open the left door 3 inches": the door's farthest point travels 7.62 cm along its arc, and the
    result says so; a step from where it stands adds that travel; a part that slides still fits a
    bare distance better; a knob is too small to take one."""
    from artlang_warp.grounding.poses import swing_radius

    r = swing_radius(cabinet.graph, cabinet.graph.joint("joint_1"))
    for q in (0.0, 1.2):  # the farthest vertex from the hinge line in the world, at two angles
        axis, pivot = cabinet.graph.joint_world("joint_1", {"joint_1": q})
        off = cabinet.graph.posed_vertices({"joint_1": q})["link_1"] - pivot
        assert r == pytest.approx(np.linalg.norm(np.cross(off, axis / np.linalg.norm(axis)), axis=1).max())
    d = _only(cabinet.ground("open the left door 3 inches"))
    assert d.status is Status.EXECUTED and d.target.value == pytest.approx(0.0762 / r)
    assert "7.62 cm at its edge" in d.reason
    d = _only(cabinet.ground("open the left door another inch", state={"joint_1": 0.5}))
    assert d.target.value == pytest.approx(0.5 + 0.0254 / r)
    assert _only(cabinet.ground("open it 10 cm")).part == "link_2"  # the drawer
    oven = load_asset("procedural:oven:0")
    d = _only(oven.ground("move the left knob 1 cm"))
    assert d.status is Status.REJECTED and "distance does not apply" in d.reason


def test_relative_targets_use_the_current_state_and_stages_chain(cabinet):
    res = cabinet.ground("pull the drawer out by 10 cm", state={"joint_2": 0.2})
    assert _only(res).target.value == pytest.approx(0.3)
    res = cabinet.ground("open the left door fully, then close it halfway")
    first, second = res.directives
    assert (first.stage, second.stage) == (1, 2)
    assert first.target.value == pytest.approx(math.pi / 2)
    assert second.part == first.part
    assert second.target.value == pytest.approx(math.pi / 4)
    assert len(res.stage_configurations) == 2
    clip = res.clip(seconds_per_stage=1.0, fps=10)
    assert clip[0][1]["joint_1"] == pytest.approx(0.0)
    assert clip[10][1]["joint_1"] == pytest.approx(math.pi / 2)
    assert clip[-1][1]["joint_1"] == pytest.approx(math.pi / 4)


def test_and_on_the_same_part_runs_one_after_the_other(cabinet):
    res = cabinet.ground("open the left door and close it again")
    assert [(d.status, d.stage, d.joint) for d in res.directives] == [(Status.EXECUTED, 1, "joint_1"),
                                                                     (Status.EXECUTED, 2, "joint_1")]
    assert res.stage_configurations[0]["joint_1"] == pytest.approx(math.pi / 2)
    assert res.configuration["joint_1"] == pytest.approx(0.0)


def test_plural_expands_to_every_matching_part(cabinet):
    res = cabinet.ground("open both doors")
    parts = sorted(d.part for d in res.directives if d.status is Status.EXECUTED)
    assert parts == ["link_0", "link_1"]
    assert all(res.configuration[j] == pytest.approx(math.pi / 2) for j in ("joint_0", "joint_1"))


def test_absent_referent_abstains_and_never_falls_back(cabinet):
    d = _only(cabinet.ground("open the microwave"))
    assert d.status is Status.ABSTAINED and d.part is None
    assert d.question


def test_actuate_batch_rows(cabinet):
    rows = cabinet.actuate(["open the left door", "open the door", "pull the drawer out halfway"])
    cols = cabinet.movable_joint_names
    assert rows.shape == (3, len(cols))
    assert rows[0, cols.index("joint_1")] == pytest.approx(math.pi / 2)
    assert np.allclose(rows[1], 0.0)
    assert rows[2, cols.index("joint_2")] == pytest.approx(0.22)


def test_procedural_spatial_names_pick_their_part():
    checked = 0
    for cat, seed in [("cabinet", 0), ("nightstand", 1), ("dresser", 0), ("fridge", 2), ("wardrobe", 3)]:
        a = load_asset(f"procedural:{cat}:{seed}")
        for name, part in a.graph.parts.items():
            j = a.graph.driving_joint(name)
            if not part.label or j is None or "handle" in part.label or j.type.value == "continuous":
                continue
            d = _only(a.ground(f"open the {part.label}"))
            assert (d.status, d.part) == (Status.EXECUTED, name), (cat, seed, part.label, d.to_json())
            checked += 1
    assert checked >= 12


def test_component_compounds_name_the_component_on_the_host(cabinet):
    # Procedural cabinet: separate handle parts, one per door but the right one.
    a = load_asset("procedural:cabinet:3")
    for phrase, part in (("middle door handle", "middle_door_handle"), ("left door handle", "left_door_handle"),
                         ("handle of the middle door", "middle_door_handle")):
        d = _only(a.ground(f"open the {phrase}"))
        assert (d.status, d.part) == (Status.EXECUTED, part), (phrase, d.to_json())
    # PartNet 44781 models its handles inside the door meshes: the left door's handle is the left door.
    d = _only(cabinet.ground("open the left door handle"))
    assert (d.status, d.part, d.joint) == (Status.EXECUTED, "link_1", "joint_1")


def test_ordinals_count_from_the_named_end():
    a = load_asset("procedural:nightstand:1")
    top = _only(a.ground("open the top drawer")).part
    assert _only(a.ground("open the first drawer from the top")).part == top
    bottom = _only(a.ground("open the bottom drawer")).part
    assert _only(a.ground("open the second drawer from the top")).part == bottom
    assert _only(a.ground("open the first drawer from the bottom")).part == bottom
    # Two drawers have no third: it asks which of them, and nothing moves.
    res = a.ground("open the third drawer from the top")
    d = _only(res)
    assert d.status is Status.ABSTAINED and d.reason == "there are only 2 drawers"
    assert d.question == "I see only 2 drawers. Which do you mean: the top drawer or the bottom drawer?"
    assert set(d.candidates) == {top, bottom} and res.configuration == a.graph.rest_configuration()
    d = _only(load_asset("procedural:laptop:0").ground("open the third drawer"))  # no drawer at all
    assert d.status is Status.ABSTAINED and d.reason.startswith("nothing on this asset matches")


def test_an_ordinal_past_a_grid_row_says_how_many_it_counts(partnet_dir):
    grid = load_asset(partnet_dir / "46108")  # four doors, two across and two down
    d = _only(grid.ground("open the third door"))
    assert d.status is Status.ABSTAINED and d.question.startswith("I see only 2 doors from the left. Which do you")
    assert len(d.candidates) == 4


def test_solvers_agree_on_grounding(cabinet):
    for cmd in ["open the drawer above the left door", "open the left door and the drawer", "open the door"]:
        a = ground(cabinet, cmd, solver="enumerate").to_json()
        b = ground(cabinet, cmd, solver="milp").to_json()
        a.pop("solver"), b.pop("solver")
        assert json.dumps(a) == json.dumps(b)


def test_cli_ground_json_shape(cabinet, partnet_dir, capsys):
    rc = main(["ground", str(partnet_dir / "44781"), "open the left door halfway, then open the door", "--json"])
    assert rc == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(doc) >= {"command", "directives", "configuration"}
    for d in doc["directives"]:
        assert set(d) >= {"id", "text", "action", "status", "part", "joint", "target", "stage", "margin",
                          "candidates", "question", "reason"}
        assert d["status"] in ("executed", "abstained", "rejected")
    first, second = doc["directives"]
    assert first["status"] == "executed" and first["target"]["unit"] == "rad"
    assert first["target"]["value"] == pytest.approx(math.pi / 4)
    assert second["status"] == "abstained" and second["question"]
    assert doc["configuration"]["joint_1"] == pytest.approx(math.pi / 4)


def test_cli_ground_bad_state_is_one_line(partnet_dir, tmp_path, capsys):
    bad = tmp_path / "state.json"
    bad.write_text('{"no_such_joint": 1.0}')
    rc = main(["ground", str(partnet_dir / "44781"), "open the door", "--state", str(bad)])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "no_such_joint" in err


def test_cli_ground_picture_shows_the_motion_and_the_question(tmp_path, capsys):
    from PIL import Image

    acted, asked = tmp_path / "acted.png", tmp_path / "asked.png"
    assert main(["ground", "procedural:cabinet:0", "open the left door halfway", "--picture", str(acted)]) == 0
    assert f"wrote picture: {acted}" in capsys.readouterr().out
    rc = main(["ground", "procedural:cabinet:0", "open the left door halfway and the drawer", "--json",
               "--picture", str(asked)])
    doc = json.loads(capsys.readouterr().out)
    assert rc == 0 and doc["written"] == {"picture": str(asked)}
    one, two = (np.asarray(Image.open(p).convert("RGB")) for p in (acted, asked))
    assert one.shape[1] == two.shape[1] and two.shape[0] > 1.5 * one.shape[0]  # the question's panel below
    top = one[40:]  # below the title: the before and after halves differ where the door swung
    half = top.shape[1] // 2
    assert np.abs(top[:, :half - 3].astype(int) - top[:, half + 3:2 * half].astype(int)).sum(-1).max() > 100


def test_cli_ground_picture_of_several_steps_shows_each(tmp_path, capsys):
    """"Open the left door, then close it": before, after step 1 (open) and after step 2 (closed again),
    side by side; the last frame looks like the first and the middle one does not."""
    from PIL import Image

    one, steps = tmp_path / "one.png", tmp_path / "steps.png"
    assert main(["ground", "procedural:cabinet:0", "open the left door", "--picture", str(one)]) == 0
    assert main(["ground", "procedural:cabinet:0", "open the left door, then close it", "--picture", str(steps)]) == 0
    capsys.readouterr()
    a, b = (np.asarray(Image.open(p).convert("RGB")).astype(int) for p in (one, steps))
    assert b.shape[1] > 1.4 * a.shape[1]
    w = (b.shape[1] + 6) // 3  # three frames, 6 px apart
    first, middle, last = (b[80:380, k * w:(k + 1) * w - 6] for k in range(3))  # below the captions
    assert np.abs(first - last).sum(-1).max() < 60 < np.abs(first - middle).sum(-1).max()


def test_cli_ground_picture_must_be_png(tmp_path, capsys):
    out = tmp_path / "p.jpg"
    rc = main(["ground", "procedural:cabinet:0", "open the left door", "--picture", str(out)])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and ".png" in err and not out.exists()


def test_parts_side_by_side_tie_whatever_their_meshes():
    """dresser 0: the top-left drawer's handle is its own part, the top-right one's is in the drawer's
    mesh, so their surface centroids differ by a centimetre; "the top drawer" is still either."""
    dresser = load_asset("procedural:dresser:0")
    d = _only(dresser.ground("open the top drawer"))
    assert d.status is Status.ABSTAINED
    assert set(d.candidates) == {"top_left_drawer", "top_right_drawer"}
    assert _only(dresser.ground("open the top left drawer")).part == "top_left_drawer"
    assert _only(dresser.ground("open the top right drawer")).part == "top_right_drawer"


def test_tilting_a_lid_back_or_forward_moves_it_that_way_from_where_it_is():
    """"tilt the screen back" and "push the screen back" open a laptop further, "forward" closes it a
    little: directions of motion read against the lid's displacement, from the current angle, not
    "back to closed" ("put the screen back" is)."""
    laptop = load_asset("procedural:laptop:0")
    state = {"lid_joint": 1.6}
    (back,) = laptop.ground("tilt the screen back by 10 degrees", state=state).directives
    (fwd,) = laptop.ground("tilt the screen forward by 20 degrees", state=state).directives
    assert back.status is fwd.status is Status.EXECUTED
    assert back.target.value == pytest.approx(1.6 + math.radians(10))
    assert fwd.target.value == pytest.approx(1.6 - math.radians(20))
    (pushed,) = laptop.ground("push the screen back", state=state).directives
    assert pushed.target.value == pytest.approx(laptop.graph.joint("lid_joint").upper)  # tipped back: open
    for command in ("put the screen back", "push the screen back down"):
        (put,) = laptop.ground(command, state=state).directives
        assert put.target.value == pytest.approx(0.0), command  # put back: closed again
    (fwd,) = laptop.ground("push the screen forward").directives  # closed already
    assert fwd.status is Status.REJECTED and fwd.reason.endswith("as far forward as it goes")


@pytest.mark.parametrize("category", ["dishwasher", "oven"])
def test_lift_and_lower_go_up_and_down_whichever_way_the_part_opens(category):
    """A door hinged at its bottom opens steadily downwards: "lower the door" opens it, "lift the door"
    closes it (at rest it is already up: nothing moves); a laptop lid, whose path rises and then falls,
    still lifts open and lowers shut."""
    asset = load_asset(f"procedural:{category}:0")
    (down,) = [d for d in asset.ground("lower the door").directives if d.actionable]
    assert down.status is Status.EXECUTED and down.action == "open" and down.target.openness == pytest.approx(1.0)
    for command in ("drop the door", "drop the door down fully", "have the door dropped", "hoist the door up"):
        (d,) = [d for d in asset.ground(command, state={down.joint: 0.5 * down.target.value}).directives
                if d.actionable]  # every verb of the class, from half open
        assert d.target.openness == pytest.approx(0.0 if "hoist" in command else 1.0), command
    (up,) = [d for d in asset.ground("lift the door").directives if d.actionable]
    assert up.status is Status.EXECUTED and up.action == "close" and up.target.openness == pytest.approx(0.0)
    state = {down.joint: down.target.value}
    (up,) = [d for d in asset.ground("lift the door", state=state).directives if d.actionable]
    assert up.status is Status.EXECUTED and up.action == "close" and up.target.openness == pytest.approx(0.0)
    (bit,) = [d for d in asset.ground("raise the door a bit", state=state).directives if d.actionable]
    assert 0.5 < bit.target.openness < 1.0  # a little of the way up, from where it stands
    laptop = load_asset("procedural:laptop:0")
    (lid,) = laptop.ground("lift the lid").directives
    assert lid.action == "open" and lid.target.openness == pytest.approx(1.0)
    (lid,) = laptop.ground("lower the lid", state={"lid_joint": lid.target.value}).directives
    assert lid.action == "close" and lid.target.openness == pytest.approx(0.0)


def test_later_stages_read_directions_from_where_the_earlier_ones_leave_the_part():
    """"lift the seat, then put it down": stage 2's "down" is read with the seat lifted; at rest the
    seat is already down, and the reason says so."""
    toilet = load_asset("procedural:toilet:0")
    lifted, lowered = toilet.ground("lift the seat, then put it down").directives
    assert lifted.status is lowered.status is Status.EXECUTED and lifted.part == lowered.part == "seat"
    assert lowered.target.openness == pytest.approx(0.0) and lifted.target.openness == pytest.approx(1.0)
    (d,) = toilet.ground("put the seat down").directives
    assert d.status is Status.REJECTED and d.reason == "the seat: it is already as far down as it goes"


def test_an_action_a_pronoun_cannot_do_rejects_it_and_keeps_its_referent():
    """"open the top left drawer, then turn it": the drawer opens; "turn it" is rejected with the reason,
    rather than the drawer going unfound."""
    dresser = load_asset("procedural:dresser:0")
    opened, turned = dresser.ground("open the top left drawer, then turn it").directives
    assert opened.status is Status.EXECUTED and opened.part == "top_left_drawer"
    assert turned.status is Status.REJECTED and turned.part == "top_left_drawer"
    assert turned.reason.endswith("slides and cannot be turned")


def test_turning_a_handle_fixed_to_a_door_is_rejected_and_the_door_still_opens():
    """"Turn the handle and open the door": the safe's handle has no joint of its own, so "turn the
    handle" is rejected with that reason instead of swinging the door open and leaving "open the
    door" rejected as already moving; "pull the handle" still opens the door."""
    safe = load_asset("procedural:safe:0")
    turned, opened = safe.ground("turn the handle and open the door").directives
    assert turned.status is Status.REJECTED and "no joint of its own" in turned.reason
    assert opened.status is Status.EXECUTED and opened.part == "door" and opened.target.openness == pytest.approx(1.0)
    (pulled,) = safe.ground("pull the handle").directives
    assert pulled.status is Status.EXECUTED and pulled.joint == "door_joint"


def test_the_part_used_to_do_an_order_picks_the_part_it_is_on():
    """"Use the left handle to open the door", "open the fridge using the right handle": the handle is
    how the door is opened, so it picks the door it is on and is not itself an order to "use";
    "use the left knob to turn it on" is "turn the left knob on"."""
    fridge = load_asset("procedural:fridge:0")
    for command, joint in (("use the left handle to open the door", "left_door_joint"),
                           ("open the fridge using the right handle", "right_door_joint"),
                           ("use the handle to open the left door", "left_door_joint")):
        res = fridge.ground(command)
        (order,) = [d for d in res.directives if d.actionable]
        assert (order.status, order.joint) == (Status.EXECUTED, joint), res.to_json()
        assert not any(d.question for d in res.directives)
    oven = load_asset("procedural:oven:0")
    (d,) = oven.ground("use the left knob to turn it on").directives
    (said,) = oven.ground("turn the left knob on").directives
    assert d.part == "left_knob" and (d.status, d.question) == (said.status, said.question)


def test_upright_is_the_angle_at_which_the_part_stands_up():
    """"Set the screen upright" stands a laptop's flat-closed screen at 90°; a toilet seat that leans
    back at 88° goes there and says it stops short; a door on an upright hinge has no upright angle."""
    laptop = load_asset("procedural:laptop:0")
    for command in ("set the screen upright", "open the lid until it is upright"):
        (d,) = laptop.ground(command).directives
        assert d.status is Status.EXECUTED and d.target.value == pytest.approx(math.pi / 2, abs=1e-6), command
    (d,) = laptop.ground("put the screen upright", state={"lid_joint": 2.0}).directives
    assert d.target.value == pytest.approx(math.pi / 2, abs=1e-6)  # back from further open
    toilet = load_asset("procedural:toilet:0")
    (seat,) = toilet.ground("put the seat upright").directives
    upper = toilet.graph.joint(seat.joint).upper
    assert seat.status is Status.EXECUTED and seat.target.value == pytest.approx(upper)
    assert "short of upright" in seat.reason
    (door,) = load_asset("procedural:fridge:0").ground("set the left door upright").directives
    assert door.status is Status.REJECTED and "upright hinge" in door.reason


@pytest.mark.parametrize("category", ["oven", "washing_machine", "safe"])
def test_turning_a_knob_right_is_clockwise_as_the_viewer_sees_it(category):
    """"Turn the knob clockwise / to the right": the top of the knob moves to the viewer's right (a
    knob's centroid barely moves, so its rotation sense decides, not the centroid's path); "left" and
    "counterclockwise" the other way."""
    asset = load_asset(f"procedural:{category}:0")
    g = asset.graph
    knobs = [n for n, p in g.parts.items() if (p.label or "").split()[-1:] in (["knob"], ["dial"])]
    assert knobs
    up, right = np.asarray(g.frame.up, float), np.asarray(g.frame.viewer_right, float)
    for name in knobs:
        label = g.parts[name].label
        j = next(j for j in g.joints if j.child == name)
        mid = 0.5 * (j.lower + j.upper) if j.lower is not None and j.upper is not None else 0.0
        state = {j.name: mid}
        axis, _ = g.joint_world(j, state)
        for command, sign in ((f"turn the {label} clockwise by 10 degrees", 1), (f"turn the {label} to the left by 10 degrees", -1)):
            (d,) = asset.ground(command, state=state).directives
            assert d.status is Status.EXECUTED and d.joint == j.name, (command, d.reason)
            top_moves = float(np.cross(axis, up) @ right) * (d.target.value - mid)
            assert np.sign(top_moves) == sign, command


def test_two_knobs_alike_still_ask_which_when_turned_one_way():
    """Both of an oven's knobs can turn clockwise, so "turn the knob clockwise" asks which."""
    (d,) = load_asset("procedural:oven:0").ground("turn the knob clockwise").directives
    assert d.status is Status.ABSTAINED and "Which knob" in d.question


def test_a_knob_setting_said_after_on_is_where_it_turns_to():
    """"Put the left knob on medium" turns it halfway through its range (it used to look for a part
    named "medium"); "to low" is on, just past the low end; "on high" the far end; "to the minimum" 0."""
    from artlang_warp.config import DEFAULT_PARSER

    oven = load_asset("procedural:oven:0")
    j = oven.graph.joint("left_knob_joint")
    lo, hi = j.lower, j.upper
    for cmd, frac in (("put the left knob on medium", 0.5), ("turn the left knob to low", DEFAULT_PARSER.setting_low),
                      ("set the left knob on high", 1.0), ("turn the left knob to the minimum", 0.0)):
        d = _only(oven.ground(cmd))
        assert d.status is Status.EXECUTED and d.part == "left_knob", (cmd, d.reason, d.question)
        assert math.isclose(d.target.value, lo + frac * (hi - lo), abs_tol=1e-9), (cmd, d.target.value)


@pytest.mark.parametrize("command, part", [
    ("press the second button", "middle_button"),  # a column of buttons: counted from the top
    ("press the first button", "top_button"),
    ("press the last button", "bottom_button"),
    ("press the third button", "bottom_button"),
])
def test_an_unsaid_ordinal_counts_along_the_line_its_parts_form(command, part):
    """The microwave's three buttons stand in a column: "the second button", whose head counts from the
    left by default, counts from the top instead (it asked as if there were no second button); a row
    of buttons still counts from the left."""
    (d,) = load_asset("procedural:microwave:0").ground(command).directives
    assert d.status is Status.EXECUTED and d.part == part, d
    (d,) = load_asset("procedural:washing_machine:0").ground("press the second button").directives
    assert d.status is Status.EXECUTED and d.part == "middle_button", d
