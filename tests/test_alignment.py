"""Language-alignment metrics of Table ablation (artlang_warp.eval.alignment)."""

from __future__ import annotations

import numpy as np
import pytest

from artlang_warp.asset import load_asset
from artlang_warp.encoders import HashingTextEncoder
from artlang_warp.eval.alignment import (
    bucket_ious,
    case_for,
    mesh_input,
    quick_config,
    resolve_names,
    semantic_alignment,
    trajectory_chamfer,
)

ENC = HashingTextEncoder(384)


def test_bucket_iou_counts_only_buckets_present_in_truth_or_prediction():
    truth = np.array([[0, 0, 1], [1, -1, -1]])
    pred = [truth == 0, np.array([[False, False, True], [False, False, True]]), np.zeros((2, 3), bool)]
    ious = bucket_ious(truth, pred)
    assert ious == pytest.approx([1.0, 1 / 3])  # bucket 2 is in neither mask: not counted


def test_component_compounds_resolve_to_the_component_on_the_named_host():
    asset = load_asset("procedural:cabinet:3")
    got = resolve_names(asset, ["middle door handle", "left door handle", "middle door", "right door"], encoder=ENC)
    assert got == ["middle_door_handle", "left_door_handle", "middle_door", "right_door"]


@pytest.fixture(scope="module")
def cabinet():
    case = case_for("procedural:cabinet:3")
    return case, mesh_input(case, encoder=ENC, cfg=quick_config(), steps=10)


def test_mesh_input_hides_the_true_names(cabinet):
    case, mi = cabinet
    assert sorted(mi.true_name.values()) == sorted(case.state0)
    assert all(n.startswith("part_") for n in mi.asset.graph.parts)


def test_recovered_joints_follow_the_true_trajectory_and_the_naive_warp_does_not(cabinet):
    case, mi = cabinet
    lm = trajectory_chamfer(mi, case, cfg=quick_config())
    assert lm["per_s"]["Ours"]["0"] == 0.0 and lm["per_s"]["NaiveWarp"]["0"] == 0.0  # same samples at s = 0
    assert lm["Ours"] < 3.0  # mm: the recovered hinges are right
    assert lm["NaiveWarp"] > 10 * lm["Ours"]  # a per-point straight-line warp cuts the doors' arcs
    assert lm["moving_parts"] == 5  # three doors and two handles


def test_spatial_names_need_the_spatial_term(cabinet):
    case, mi = cabinet
    res = semantic_alignment(mi, encoder=ENC, cfg=quick_config(), spatial_names=case.spatial)
    assert set(res["l_sem"]) == {"Ours", "NaiveCLIP", "NoSpatial"}
    assert 0.0 <= res["l_spat"]["NaiveCLIP"] < res["l_spat"]["Ours"] <= 1.0
    assert res["l_spat"]["NoSpatial"] < res["l_spat"]["Ours"]
