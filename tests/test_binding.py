"""Open-vocabulary part binding: reference view, costs, private dummies, base pinning, naming score."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from artlang_warp.asset import load_asset
from artlang_warp.encoders import HashingTextEncoder
from artlang_warp.encoders.vlm import GENERIC_LABEL, Proposal, SimulatedVLM, ViewImage, part_terms, read_proposals, write_proposals
from artlang_warp.field import (
    BINDING_COSTS,
    apply_binding,
    bind_parts,
    choose_reference_view,
    naming_accuracy,
    static_base,
    view_cameras,
)
from artlang_warp.field.binding import _centroids, _project, match_with_dummies

ENC = HashingTextEncoder(64)


@pytest.fixture(scope="module")
def cabinet():
    return load_asset("procedural:cabinet:3")


@pytest.fixture(scope="module")
def ref(cabinet):
    i, views = choose_reference_view(cabinet, view_cameras(cabinet, 4, size=128))
    return i, views[i]


def _truth(asset):
    return {n: t.noun for n, t in part_terms(asset).items()}


def test_reference_view_sees_most_movable_area(cabinet):
    cams = view_cameras(cabinet, 4, size=64)
    i, _ = choose_reference_view(cabinet, [cams[2], cams[0]])  # back view first, front view second
    assert i == 1
    i, _ = choose_reference_view(cabinet, cams)
    assert i == 0  # the doors face the front camera


def test_static_base(cabinet):
    assert static_base(cabinet) == "body"


def test_match_with_dummies_is_optimal():
    rng = np.random.default_rng(0)
    tau = 0.5
    for _ in range(40):
        K, J = int(rng.integers(1, 5)), int(rng.integers(0, 5))
        C = rng.uniform(0, 1.2, (K, J))
        C[rng.random((K, J)) < 0.2] = 1e6
        got = match_with_dummies(C, tau)
        cost = sum(tau if j is None else C[i, j] for i, j in enumerate(got))
        best = np.inf
        for choice in itertools.product([None, *range(J)], repeat=K):
            used = [j for j in choice if j is not None]
            if len(used) != len(set(used)) or any(j is not None and C[i, j] >= 1e6 for i, j in enumerate(choice)):
                continue
            best = min(best, sum(tau if j is None else C[i, j] for i, j in enumerate(choice)))
        assert cost == pytest.approx(best)
        assert all(j is None or C[i, j] <= tau for i, j in enumerate(got))  # a dummy beats any dearer match


@pytest.mark.parametrize("cost", BINDING_COSTS)
def test_oracle_proposals_name_every_visible_part(cabinet, ref, cost):
    i, view = ref
    vlm = SimulatedVLM(cabinet, encoder=ENC, noise="none")
    props = vlm.propose(view)
    dense = vlm.encode_dense(view) if cost == "feature" else None
    res = bind_parts(cabinet, props, view, cost=cost, dense=dense, encoder=ENC)
    score = naming_accuracy(res, _truth(cabinet))
    assert (score.named_correct, score.named_wrong, score.unnamed) == (score.total, 0, 0)
    assert res.base == "body" and res.parts["body"].noun == "body"
    assert props[res.base_candidate].noun == "body"


def _box_at(view, asset, part, half=6.0, phrase=None):
    q, _ = _project(view.camera, _centroids(asset, [part], None))
    x, y = q[0]
    return Proposal(phrase or part_terms(asset)[part].phrase, (x - half, y - half, x + half, y + half), 0.9)


def test_unmatched_parts_stay_generic(cabinet, ref):
    _, view = ref
    props = [_box_at(view, cabinet, "left_door", 15.0)]
    res = bind_parts(cabinet, props, view)
    assert res.parts["left_door"].noun == "door"
    for n in ("middle_door", "right_door", "left_door_handle", "body"):
        assert res.parts[n].label == GENERIC_LABEL and not res.parts[n].matched
    score = naming_accuracy(res, _truth(cabinet))
    assert score.named_wrong == 0 and score.named_correct == 1 and score.unnamed == score.total - 1


def test_far_proposal_goes_to_the_dummy(cabinet, ref):
    _, view = ref
    p = Proposal("drawer", (0.0, 0.0, 4.0, 4.0), 0.9)  # a corner of the image, far from every centroid
    res = bind_parts(cabinet, [p], view)
    assert res.matched == []
    assert all(b.cost is None for b in res.parts.values())


def test_base_is_pinned(cabinet, ref):
    _, view = ref
    body = _box_at(view, cabinet, "body", 60.0, phrase="white cabinet body")
    # a "door" box centred exactly on the base's centroid must not name the base
    decoy = _box_at(view, cabinet, "body", 20.0, phrase="door")
    res = bind_parts(cabinet, [decoy, body], view)
    assert res.parts["body"].proposal == 1 and res.base_candidate == 1
    res = bind_parts(cabinet, [decoy], view)
    assert res.base_candidate is None and not res.parts["body"].matched
    # a body proposal never names a movable part, even when it sits on a door
    res = bind_parts(cabinet, [_box_at(view, cabinet, "left_door", 15.0, phrase="cabinet body")], view)
    assert not res.parts["left_door"].matched and res.parts["body"].matched


def test_invisible_parts_match_nothing(cabinet):
    back = view_cameras(cabinet, 4, size=64)[2]
    view = ViewImage(camera=back, asset=cabinet)
    ids = view.raster().part_id
    assert "left_door_handle" not in {cabinet.graph.part_names[k] for k in np.unique(ids[ids >= 0])}
    q, _ = _project(back, _centroids(cabinet, ["left_door_handle"], None))
    p = Proposal("handle", (q[0, 0] - 3, q[0, 1] - 3, q[0, 0] + 3, q[0, 1] + 3), 0.9)
    assert not bind_parts(cabinet, [p], view).parts["left_door_handle"].matched


def test_handles_on_drawer_fronts_keep_their_names():
    # a handle centred on its drawer projects onto the drawer box's centre too; the size term keeps them apart
    asset = load_asset("procedural:filing_cabinet:36")
    i, views = choose_reference_view(asset, view_cameras(asset, 4, size=256))
    props = SimulatedVLM(asset, encoder=ENC, noise="none").propose(views[i])
    score = naming_accuracy(bind_parts(asset, props, views[i]), _truth(asset))
    assert score.named_wrong == 0


def test_a_door_whose_box_was_missed_does_not_take_a_long_handle_box(cabinet, ref):
    """A bar handle's box (wide, a few pixels tall) centred on a door has about the door's diagonal;
    the door, whose own box the detector missed, stays unnamed rather than becoming a handle."""
    _, view = ref
    ids = view.raster().part_id
    rows, cols = np.nonzero(ids == cabinet.graph.part_names.index("left_door"))
    q, _ = _project(view.camera, _centroids(cabinet, ["left_door"], None))
    x, y = q[0]
    w = float(np.hypot(np.ptp(cols) + 1, np.ptp(rows) + 1))  # as wide as the door's diagonal
    bar = Proposal("bar handle", (x - w / 2, y - 1.0, x + w / 2, y + 1.0), 0.9)  # 2 px tall at 128 px
    res = bind_parts(cabinet, [bar], view)
    assert not res.parts["left_door"].matched
    assert bind_parts(cabinet, [bar], view, size_weight=0.0).parts["left_door"].noun == "handle"  # the bare cost would


def test_proposals_file_gives_the_same_binding(tmp_path, cabinet, ref):
    _, view = ref
    props = SimulatedVLM(cabinet, encoder=ENC, noise="default", seed=2).propose(view)
    ps = read_proposals(write_proposals(tmp_path / "p.json", props, view.camera))
    a = bind_parts(cabinet, props, view)
    b = bind_parts(cabinet, ps.proposals, ps.camera)
    assert a.labels() == b.labels()
    assert [x.proposal for x in a.parts.values()] == [x.proposal for x in b.parts.values()]


def test_apply_binding_writes_labels_and_keeps_provenance(ref):
    asset = load_asset("procedural:cabinet:3")
    _, view = ref
    view = ViewImage(camera=view.camera, asset=asset)
    props = [_box_at(view, asset, "left_door", 15.0)]
    apply_binding(asset, bind_parts(asset, props, view))
    door, other = asset.graph.parts["left_door"], asset.graph.parts["right_door"]
    assert door.label == "door" and door.attributes["phrase"] == props[0].phrase
    assert door.attributes["label_before_binding"] == "left door" and door.attributes["binding"]["proposal"] == 0
    assert other.label == GENERIC_LABEL and "phrase" not in other.attributes
    assert part_terms(asset)["right_door"].noun == "door"  # ground truth survives the binding


def test_naming_score_counts():
    from artlang_warp.field.binding import NamingScore

    a, b = NamingScore(3, 2, 1, 0, [("x", "drawer", "door")]), NamingScore(2, 1, 0, 1)
    s = a + b
    assert (s.total, s.named_correct, s.named_wrong, s.unnamed) == (5, 3, 1, 1)
    assert s.accuracy == pytest.approx(0.6)


def test_noise_levels_order_naming_accuracy():
    totals = {}
    for level in ("none", "default", "heavy"):
        score = None
        for cat, seed in (("dresser", 1), ("oven", 2), ("cabinet", 3), ("microwave", 4)):
            asset = load_asset(f"procedural:{cat}:{seed}")
            i, views = choose_reference_view(asset, view_cameras(asset, 4, size=128))
            props = SimulatedVLM(asset, encoder=ENC, noise=level, seed=seed).propose(views[i])
            s = naming_accuracy(bind_parts(asset, props, views[i]), _truth(asset))
            score = s if score is None else score + s
        totals[level] = score
    assert totals["none"].named_wrong == 0
    assert totals["none"].accuracy > totals["heavy"].accuracy


def test_partnet_objects_bind(partnet_dir):
    asset = load_asset(partnet_dir / "44781")
    i, views = choose_reference_view(asset, view_cameras(asset, 4, size=128))
    props = SimulatedVLM(asset, encoder=ENC, noise="none").propose(views[i])
    res = bind_parts(asset, props, views[i])
    score = naming_accuracy(res, _truth(asset))
    assert score.named_wrong == 0 and score.named_correct >= 2
    assert res.base == "link_3" and res.parts["link_3"].noun == "body"
