"""Endpoint semantics (Eq. endpoint_classifier): which observed state of a joint is open."""

from __future__ import annotations

import numpy as np
import pytest

from artlang_warp.actuation.endpoint import classify_endpoints, endpoint_features
from artlang_warp.asset import load_asset
from artlang_warp.config import DEFAULT_ACTUATION

from conftest import partnet_ids

OPENABLE = ("door", "drawer", "lid")


@pytest.mark.parametrize("pid", partnet_ids())
def test_partnet_doors_drawers_lids_open_away_from_zero(partnet_dir, pid):
    """PartNet-Mobility's closed state is the zero configuration for doors, drawers and lids; with
    URDF limits [0, upper] that is observed state 0, so state 1 must be classified open."""
    asset = load_asset(partnet_dir / pid)
    g = asset.graph
    decisions = classify_endpoints(g)
    checked = 0
    for j in g.movable_joints:
        label = g.parts[j.child].label or ""
        if not any(w in label.split() for w in OPENABLE) or j.type.value == "continuous":
            continue
        zero_state = 0 if abs(j.q0) < 1e-9 else 1 if abs(j.q1) < 1e-9 else None
        if zero_state is None:
            continue
        d = decisions[j.name]
        assert d.open_state == 1 - zero_state, (pid, j.name, label, d)
        assert d.margin >= DEFAULT_ACTUATION.endpoint_margin
        checked += 1
    if checked == 0:
        pytest.skip(f"{pid} has no door, drawer or lid")


def test_classifier_is_permutation_equivariant():
    asset = load_asset("procedural:cabinet:4")
    g = asset.graph
    j = g.joint("left_door_joint")
    phi = endpoint_features(g, j)
    # Swapping the observed states swaps the features row for row, so the probabilities swap too.
    j.q0, j.q1 = j.q1, j.q0
    from artlang_warp.asset.se3 import exp_se3

    j.J0 = exp_se3(j.twist, j.q0 - j.q1) @ j.J0  # keep J(q) unchanged with the new reference coordinate
    swapped = endpoint_features(g, j)
    assert np.allclose(phi[::-1], swapped, atol=1e-9)


def test_procedural_open_states_match_ground_truth():
    wrong = []
    for cat in ("cabinet", "fridge", "dresser", "oven", "laptop", "box", "toilet", "dishwasher", "washing_machine"):
        for seed in range(3):
            a = load_asset(f"procedural:{cat}:{seed}")
            dec = classify_endpoints(a.graph)
            for jn, state in a.meta["open_state"].items():
                if dec[jn].open_state != state:
                    wrong.append((cat, seed, jn))
    assert not wrong, wrong
