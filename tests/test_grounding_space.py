"""Spatial words resolved on the asset's geometry: "the centre drawer", "the middle door", "between"."""

from __future__ import annotations

import numpy as np
import pytest

from artlang_warp.asset import load_asset
from artlang_warp.grounding import Status


def _executed(res):
    return {d.part for d in res.directives if d.actionable and d.status is Status.EXECUTED}


@pytest.mark.parametrize("seed", [1, 3])
def test_centre_drawer_of_a_desk_with_one_pedestal(seed):
    """The drawer over the knee-hole is "the centre drawer", though the pedestal's drawers make the
    candidate set lopsided; "the middle left drawer" is still the pedestal's middle one."""
    asset = load_asset(f"procedural:desk:{seed}")
    for command in ("open the center drawer", "open the centre drawer"):
        res = asset.ground(command)
        assert {asset.graph.parts[p].label for p in _executed(res)} == {"center drawer"}, res.to_json()
    if seed == 3:
        res = asset.ground("open the middle left drawer")
        assert {asset.graph.parts[p].label for p in _executed(res)} == {"middle left drawer"}


def test_middle_of_a_row_on_one_side_is_the_rows_middle():
    """A set that does not span the object is centred on itself: the middle door of three doors."""
    asset = load_asset("procedural:cabinet:1")
    res = asset.ground("open the middle door")
    assert {asset.graph.parts[p].label for p in _executed(res)} == {"middle door"}


def test_the_two_landmarks_of_between_are_two_parts():
    """"Between the top drawer and the middle drawer" of a column of three has no drawer between:
    the order asks rather than putting both landmarks on the top drawer and opening the middle one."""
    asset = load_asset("procedural:desk:2")
    res = asset.ground("open the drawer between the top drawer and the middle drawer")
    landmarks = [d for d in res.directives if not d.actionable]
    assert len({d.part for d in landmarks}) == 2, res.to_json()
    assert next(d for d in res.directives if d.actionable).status is Status.ABSTAINED
    res = asset.ground("open the drawer between the top drawer and the bottom drawer")
    assert {asset.graph.parts[p].label for p in _executed(res)} == {"middle drawer"}


def test_parts_in_one_row_tie_though_their_centroids_differ_by_millimetres():
    """Wardrobe 1 has two drawers in its bottom row with equal boxes; the one with a handle has its
    surface centroid 6 mm lower. "the bottom drawer" is either, so it asks; the side words that do
    tell them apart still act."""
    wardrobe = load_asset("procedural:wardrobe:1")
    (d,) = wardrobe.ground("pull out the bottom drawer").directives
    assert d.status is Status.ABSTAINED
    assert d.question == "Which drawer: the left drawer or the right drawer?"
    for side in ("left", "right"):
        (d,) = wardrobe.ground(f"pull out the bottom {side} drawer").directives
        assert (d.status, d.part) == (Status.EXECUTED, f"{side}_drawer")


def _faces(asset, kind):
    """Part → area of its rest box's face towards the viewer, for the movable parts whose label's head
    noun is ``kind`` (one per joint: the joint's own child)."""
    from artlang_warp.language import parse

    frame = asset.graph.frame
    right, up = np.abs(np.asarray(frame.viewer_right, float)), np.abs(np.asarray(frame.up, float))
    posed = asset.graph.posed_vertices()
    out = {}
    for j in asset.graph.movable_joints:
        label = asset.graph.parts[j.child].label
        v = np.asarray(posed.get(j.child, ()))
        if not label or len(v) == 0 or parse(f"open the {label}").directives[0].head.split()[-1] != kind:
            continue
        ext = v.max(0) - v.min(0)
        out[j.child] = float((ext @ right) * (ext @ up))
    return out


@pytest.mark.parametrize("category", ["cabinet", "dresser", "wardrobe", "nightstand", "filing_cabinet", "desk",
                                      "fridge", "washing_machine", "microwave", "oven"])
def test_size_words_pick_the_biggest_or_smallest_or_ask(category):
    """"open the biggest/smallest <kind>" over seeds 0-3: it never acts on a part 10 % or more off
    the extreme size, and it acts when one part is 25 % past every other; "the small <kinds>" act on
    the parts of the smallest size."""
    checked = 0
    for seed in range(4):
        asset = load_asset(f"procedural:{category}:{seed}")
        for kind in ("door", "drawer"):
            faces = _faces(asset, kind)
            if len(faces) < 2:
                continue
            for word, pick in (("biggest", max), ("smallest", min)):
                best = pick(faces.values())
                others = sorted(a for a in faces.values() if a != best)
                res = asset.ground(f"open the {word} {kind}")
                (d,) = [d for d in res.directives if d.actionable]
                if d.status is Status.EXECUTED:
                    assert abs(np.log(faces[d.part] / best)) < np.log(1.1), (category, seed, word, d.part, faces)
                else:
                    assert d.status is Status.ABSTAINED, res.to_json()
                clear = others and all(abs(np.log(best / a)) > np.log(1.25) for a in others)
                if clear and sum(1 for a in faces.values() if a == best) == 1:
                    assert d.status is Status.EXECUTED, (category, seed, word, faces, res.to_json())
                checked += 1
    if category in ("cabinet", "dresser", "wardrobe", "fridge"):
        assert checked > 0


def test_the_small_drawers_of_a_dresser_are_its_top_row():
    dresser = load_asset("procedural:dresser:2")  # two small drawers over four wide ones
    res = dresser.ground("open the small drawers")
    assert sorted(d.part for d in res.directives) == ["top_left_drawer", "top_right_drawer"]
    (d,) = dresser.ground("open the small left drawer").directives
    assert (d.status, d.part) == (Status.EXECUTED, "top_left_drawer")
    (d,) = dresser.ground("open the big drawer").directives  # four of one size
    assert d.status is Status.ABSTAINED and len(d.candidates) == 4


def _only(res, status=Status.EXECUTED):
    (d,) = [d for d in res.directives if d.actionable]
    assert d.status is status, res.to_json()
    return d


@pytest.mark.parametrize("command, want", [
    ("open the drawer next to the middle left drawer", "middle_right_drawer"),  # not the ones above and below
    ("open the drawer beside the top right one", "top_left_drawer"),
    ("open the drawer diagonal from the top left drawer", "middle_right_drawer"),  # the nearest across a corner
    ("open the drawer diagonally opposite the bottom right drawer", "middle_left_drawer"),
    ("open the drawer catty-corner to the top right drawer", "middle_left_drawer"),
])
def test_next_to_is_beside_and_diagonal_is_across_a_corner(command, want):
    """In a dresser's 3 × 2 grid of drawers, "next to" a drawer is the one in its row before those
    stacked on it; "diagonal from" one is in another row and another column."""
    assert _only(load_asset("procedural:dresser:0").ground(command)).part == want


def test_the_drawers_diagonal_to_one_are_all_off_its_row_and_column():
    res = load_asset("procedural:dresser:0").ground("open the drawers diagonal to the top left drawer")
    assert _executed(res) == {"middle_right_drawer", "bottom_right_drawer"}, res.to_json()


def test_a_column_has_no_diagonal():
    d = _only(load_asset("procedural:filing_cabinet:0").ground("open the drawer diagonal from the top drawer"),
              Status.ABSTAINED)
    assert d.reason == "no drawer diagonal from the top drawer on this asset", d


def test_the_question_lists_what_stands_next_to_the_settled_landmark(partnet_dir):
    """"The drawer next to the middle drawer" of a chest of five asks about the two beside it: not the
    middle drawer itself, nor the bottom one (next to another landmark)."""
    d = _only(load_asset(partnet_dir / "45261").ground("open the drawer next to the middle drawer"), Status.ABSTAINED)
    assert d.question == "Which drawer: the second drawer from the top or the second drawer from the bottom?", d
    grid = load_asset(partnet_dir / "46108")  # four doors, 2 × 2
    d = _only(grid.ground("open the door next to the bottom left one"))
    assert grid.ground("open the bottom right door").directives[0].part == d.part
