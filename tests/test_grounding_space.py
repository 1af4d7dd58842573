"""Spatial words resolved on the asset's geometry: "the centre drawer", "the middle door", "between"."""

from __future__ import annotations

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
