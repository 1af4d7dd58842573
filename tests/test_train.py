"""Learning: the energy is w · Φ exactly, the structural SVM fits a few commands, the endpoint
classifier trains by cross-entropy, the weights file round-trips."""

from __future__ import annotations

import itertools
import json
import sys
from dataclasses import replace

import numpy as np
import pytest

import artlang_warp.grounding  # noqa: F401  (loads grounding.ground)
from artlang_warp.asset import load_asset
from artlang_warp.config import DEFAULT_ACTUATION, DEFAULT_GROUNDING
from artlang_warp.encoders import default_text_encoder
from artlang_warp.grounding import Status, ground
from artlang_warp.grounding.solver import solve_enumerate
from artlang_warp.language import parse
from artlang_warp.train.energy import build_problem, config_from_weights, energy_terms, weights_of
from artlang_warp.train.features import FEATURE_DIM, features, joint_features
from artlang_warp.train.svm import (
    WEIGHTS_PATH,
    _qp,
    build_examples,
    endpoint_dataset,
    impute,
    load_trained_actuation,
    load_trained_config,
    load_weights,
    save_weights,
    train_endpoint,
    train_ssvm,
)

GROUND = sys.modules["artlang_warp.grounding.ground"]

COMMANDS = [
    ("procedural:cabinet:0", "open the door below the left drawer", {}),
    ("procedural:cabinet:0", "open the left door and pull out the right drawer, then close the middle door", {}),
    ("procedural:cabinet:0", "open the door", {}),
    ("procedural:cabinet:0", "open the right door, then close it halfway", {}),
    ("procedural:dresser:0", "close the drawer above the bottom left drawer by 5 cm", {"middle_left_drawer_joint": 0.2}),
    ("procedural:dresser:0", "turn the top left drawer", {}),
    ("procedural:oven:0", "turn the left knob by 90 degrees and open the door", {}),
    ("procedural:laptop:0", "open the microwave", {}),
    # the query rewrites, the whole object, and plural landmarks that ground scores as one box
    ("procedural:laptop:0", "open the laptop screen", {}),
    ("procedural:washing_machine:0", "open the detergent drawer", {}),
    ("procedural:fridge:0", "open the fridge", {}),
    ("procedural:cabinet:0", "pull the handle on the cabinet", {}),
    ("procedural:oven:0", "open the door below the knobs", {}),
    ("procedural:dresser:0", "open the drawer left of the right drawers", {}),
    # state words, on/off orders, and an object whose openings open together
    ("procedural:fridge:0", "close the open door and the closed one", {"left_door_joint": 1.0}),
    ("procedural:microwave:0", "turn on the microwave and open the door", {}),
    ("procedural:box:0", "open the box, then lift the lid", {}),
    # a side of the whole object is a side word; an exception that only counts
    ("procedural:oven:0", "turn the knob on the left of the oven by 30 degrees and open the door", {}),
    ("procedural:cabinet:1", "open all the doors but one and the left drawer", {}),
]


@pytest.fixture(scope="module")
def encoder():
    return default_text_encoder()


@pytest.fixture(scope="module")
def assets():
    cache = {}

    def get(spec):
        if spec not in cache:
            cache[spec] = load_asset(spec)
        return cache[spec]

    return get


@pytest.mark.parametrize("spec, command, state", COMMANDS)
def test_energy_of_every_assignment_is_w_dot_phi(spec, command, state, encoder, assets, monkeypatch):
    """The problem ``ground`` solves and w·Φ agree on every assignment (−inf ⇔ no Φ)."""
    seen = {}
    real = GROUND.solve

    def spy(p, method="auto"):
        seen["p"] = p
        return real(p, method=method)

    monkeypatch.setattr(GROUND, "solve", spy)
    asset = assets(spec)
    graph = parse(command)
    res = ground(asset, graph, state=state, encoder=encoder)
    p = seen["p"]  # the last pass: later stages read in the configurations the earlier ones leave
    stages = sorted({d.stage for d in graph.directives})
    starts = dict(zip(stages, [res.initial_configuration, *res.stage_configurations[:-1]]))
    terms = energy_terms(asset, graph, state, encoder=encoder, stage_states=starts)
    w = weights_of(DEFAULT_GROUNDING)
    assert p.sizes == [terms.k + 1] * terms.n
    checked = 0
    for a in itertools.product(*[range(s) for s in p.sizes]):
        e = p.energy(a)
        phi = features(terms, a)
        if not np.isfinite(e):
            assert phi is None
            continue
        assert phi is not None and phi.shape == (FEATURE_DIM,)
        assert w @ phi == pytest.approx(e, abs=1e-6)
        checked += 1
    assert checked > 0


def test_margins_and_assignment_match_ground(encoder, assets):
    asset = assets("procedural:cabinet:0")
    graph = parse("open the door below the left drawer")
    res = ground(asset, graph, encoder=encoder)
    terms = energy_terms(asset, graph, encoder=encoder)
    sol = solve_enumerate(build_problem(terms, weights_of(DEFAULT_GROUNDING)))
    for v, i in enumerate(terms.variables):
        r = next(d for d in res.directives if d.id == i)
        assert terms.scene.names[sol.assignment[v]] == r.part
        # ground keeps λ_sem·s_sem in float32 (the embeddings' dtype); Φ is float64
        assert sol.margin(v) == pytest.approx(r.margin, abs=1e-6)
    phi = joint_features(asset, graph, sol.assignment, encoder=encoder)
    assert weights_of(DEFAULT_GROUNDING) @ phi == pytest.approx(sol.energy, abs=1e-6)


def test_config_round_trip_through_the_weight_vector():
    w = np.arange(1, 13, dtype=float) / 10
    cfg = config_from_weights(w, gamma=0.02)
    assert np.allclose(weights_of(cfg), w) and cfg.gamma == 0.02 and cfg.lambda_rel == 1.0


def test_qp_solves_the_one_plane_problem():
    a = np.array([2.0, 0.0, 1.0] + [0.0] * 9)
    w, xi = _qp([(a, 1.0)], C=1e3, dim=12)
    # min ½‖w‖² s.t. w·a ≥ 1 (slack too expensive): w = a / ‖a‖²
    assert np.allclose(w, a / (a @ a), atol=1e-5) and xi == pytest.approx(0.0, abs=1e-5)
    w, xi = _qp([(a, 1.0)], C=1e-3, dim=12)  # slack is cheap: the dual variable sits at C, w = C a
    assert np.allclose(w, 1e-3 * a, atol=1e-6) and xi == pytest.approx(1.0 - 1e-3 * (a @ a), abs=1e-5)
    w, _ = _qp([(-a, 1.0)], C=1e3, dim=12)  # λ_sem ≥ 0 binds
    assert w[0] >= -1e-7


@pytest.fixture(scope="module")
def tiny_examples(encoder):
    from artlang_warp.data.commands import generate_for_view, object_view
    from artlang_warp.eval.protocol import AssetCache

    recs = []
    for spec, seed in (("procedural:cabinet:0", 1), ("procedural:nightstand:1", 2), ("procedural:laptop:0", 3)):
        rs = generate_for_view(object_view(spec), 14, seed=seed)
        for r in rs:
            r["id"] = f"t{len(recs)}"
            recs.append(r)
    return build_examples(recs, encoder=encoder, assets=AssetCache())


def _train_accuracy(examples, w):
    ok = n = 0
    for ex in examples:
        sol = solve_enumerate(build_problem(ex.terms, w))
        for v, o in enumerate(sol.assignment):
            ok += bool(ex.accept[v][o])
            n += 1
    return ok / n


def test_ssvm_learns_from_a_bad_start(tiny_examples):
    assert len(tiny_examples) >= 30
    bad = weights_of(replace(DEFAULT_GROUNDING, b_null=20.0))  # the null node wins everything
    assert _train_accuracy(tiny_examples, bad) < 0.5
    res = train_ssvm(tiny_examples, C=100.0, max_iter=40, rounds=2, w0=bad)
    assert _train_accuracy(tiny_examples, res.w) > 0.9
    assert (res.w[:3] >= -1e-7).all()
    last = res.history[-1]
    assert last["violation"] <= last["xi"] + 1e-3 or len(res.history) == 80
    for ex in tiny_examples:
        assert impute(ex, res.w) is not None


def test_endpoint_classifier_fits_and_is_permutation_equivariant(assets):
    objs = [assets(s) for s in ("procedural:cabinet:0", "procedural:fridge:1", "procedural:dresser:2")]
    X, y = endpoint_dataset(objs)
    assert len(y) >= 6 and set(y) == {1}
    w, fit = train_endpoint(X, y)
    assert fit["accuracy"] == 1.0 and fit["decisive"] == 1.0
    _, flipped = train_endpoint(X[:, ::-1], 1 - y)
    assert flipped["accuracy"] == 1.0


def test_weights_file_round_trip(tmp_path):
    g = replace(DEFAULT_GROUNDING, lambda_sem=2.5, g_r=(0.1, 0.2, 0.3, 0.0, -0.1, 0.0), gamma=0.01)
    a = replace(DEFAULT_ACTUATION, endpoint_weights=(1.0, 2.0, 3.0))
    path = save_weights(tmp_path / "w.json", g, a, training={"note": "test"})
    assert load_trained_config(path) == g
    assert load_trained_actuation(path) == a
    doc = json.loads(path.read_text())
    doc["version"] = 99
    path.write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="version"):
        load_weights(path)


def test_shipped_weights_load_and_ground():
    if not WEIGHTS_PATH.is_file():
        pytest.skip("no trained weights shipped")
    cfg = load_trained_config()
    assert cfg.lambda_sem > 0 and np.isfinite(weights_of(cfg)).all()
    asset = load_asset("procedural:cabinet:0")
    d = asset.ground("open the left door", config=cfg).directives[0]
    assert (d.status, d.part) == (Status.EXECUTED, "left_door")
