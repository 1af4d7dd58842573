"""Phrases that name a place, not a kind ("open the left one", "the top", "both"), said with nothing
before them: they act on the one movable part the words single out, and otherwise ask."""

from __future__ import annotations

import numpy as np
import pytest

from artlang_warp.asset import load_asset
from artlang_warp.data.procedural import CATEGORIES
from artlang_warp.grounding import Status
from artlang_warp.language import parse

SIDES = {"left": ("right", -1.0), "right": ("right", 1.0), "top": ("up", 1.0), "bottom": ("up", -1.0)}


def _movers(asset, can_open=False):
    """Joint -> its child's centroid, for every movable joint (with ``can_open``: only those whose part,
    named by its label, is not rejected by "open the <label>")."""
    posed = asset.graph.posed_vertices()
    out = {}
    for j in asset.graph.movable_joints:
        if len(posed.get(j.child, ())) == 0:
            continue
        label = asset.graph.parts[j.child].label
        if can_open and (not label or asset.ground(f"open the {label}").directives[0].status is Status.REJECTED):
            continue
        out[j.name] = np.asarray(posed[j.child]).mean(axis=0)
    return out


@pytest.mark.parametrize("category", CATEGORIES)
@pytest.mark.parametrize("side", list(SIDES))
def test_a_side_with_no_kind_moves_only_the_outermost_part(category, side):
    """Over every procedural category (seeds 0-2): "open the <side> one" either moves nothing (a
    question, or a rejection with its reason), or moves exactly one joint, and that joint's part lies furthest to
    that side among the movable parts that can open (centroids in the asset's view frame)."""
    for seed in range(3):
        asset = load_asset(f"procedural:{category}:{seed}")
        frame = asset.graph.frame
        axis_name, sign = SIDES[side]
        axis = sign * np.asarray(frame.up if axis_name == "up" else frame.viewer_right, float)
        res = asset.ground(f"open the {side} one")
        (d,) = res.directives
        rest = asset.graph.rest_configuration()
        moved = {j for j, v in res.configuration.items() if not np.isclose(v, rest[j])}
        if d.status is not Status.EXECUTED:  # asks, or names the fixed part it found there
            assert (d.question or d.status is Status.REJECTED and d.reason) and not moved, res.to_json()
            continue
        centroids = _movers(asset, can_open=True)
        reach = {j: float(c @ axis) for j, c in centroids.items()}
        assert d.joint in centroids
        assert reach[d.joint] >= max(reach.values()) - 1e-6, (category, seed, side, d.joint, reach)
        assert moved <= {d.joint}


def test_two_door_fridge_left_and_right_one():
    fridge = load_asset("procedural:fridge:0")
    for side in ("left", "right"):
        for command in (f"open the {side} one", f"open the {side}", f"open the one on the {side}"):
            (d,) = fridge.ground(command).directives
            assert d.status is Status.EXECUTED and d.part == f"{side}_door", (command, d)


def test_several_kinds_on_one_side_ask():
    cabinet = load_asset("procedural:cabinet:0")  # a drawer above a door on the left
    (d,) = cabinet.ground("open the left one").directives
    assert d.status is Status.ABSTAINED
    assert d.question == "Which do you mean: the left drawer or the left door?"


def test_side_nouns_are_not_shared_as_a_head():
    """"the top and the bottom": two places, not a part called "bottom" twice."""
    g = parse("open the top and the bottom")
    assert [d.modifiers for d in g.directives] == [["top"], ["bottom"]]
    assert all(d.head in ("part", "top", "bottom") for d in g.directives)
    assert parse("open the top and bottom drawers").directives[0].head == "drawer"


def test_top_and_bottom_doors_of_a_partnet_fridge(partnet_dir):
    fridge = load_asset(partnet_dir / "12036")  # two doors, one above the other
    res = fridge.ground("open the top and the bottom")
    assert [d.status for d in res.directives] == [Status.EXECUTED, Status.EXECUTED]
    up = np.asarray(fridge.graph.frame.up, float)
    height = {j: float(c @ up) for j, c in _movers(fridge).items()}
    top, bottom = (d.joint for d in res.directives)
    assert height[top] > height[bottom]
    assert {d.part for d in res.directives} == {"link_0", "link_1"}  # the doors, not their handles
