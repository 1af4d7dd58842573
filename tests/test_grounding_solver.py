"""The exact assignment solvers: hand-solvable cases and agreement on random instances."""

from __future__ import annotations

import math

import numpy as np
import pytest

from artlang_warp.grounding.solver import Problem, solve, solve_enumerate, solve_milp

NEG = -math.inf


def _capacity(n: int) -> np.ndarray:
    """Two directives may not take the same real part (the last option is the null node)."""
    m = np.zeros((n + 1, n + 1))
    m[np.arange(n), np.arange(n)] = NEG
    return m


@pytest.mark.parametrize("solver", [solve_enumerate, solve_milp])
def test_capacity_conflict_pushes_the_weaker_directive_to_its_second_choice(solver):
    # Both directives prefer part 0; the first prefers it more, so the second takes part 1.
    u0 = np.array([2.0, 0.0, 0.1])
    u1 = np.array([1.5, 1.2, 0.1])
    sol = solver(Problem([u0, u1], [(0, 1, _capacity(2))]))
    assert sol.assignment == [0, 1]
    assert sol.energy == pytest.approx(3.2)
    # Δ_1 = 3.2 − best with directive 1 not on part 1: (0, null) → 2.1, (1, 0) → 1.5 → Δ = 1.1
    assert sol.margin(1) == pytest.approx(1.1)


@pytest.mark.parametrize("solver", [solve_enumerate, solve_milp])
def test_reference_landmark_may_be_shared(solver):
    # Two actionable directives constrained by the same landmark: no capacity between landmark and them.
    ua, ub = np.array([1.0, 1.0, 0.0]), np.array([1.0, 1.0, 0.0])
    lm = np.array([0.0, 0.0, 0.0])
    rel = np.zeros((3, 3))
    rel[0, 1] = 0.5  # a on 0 is related to landmark on 1
    rel[1, 0] = 0.4
    pair_ab = _capacity(2)
    sol = solver(Problem([ua, ub, lm], [(0, 1, pair_ab), (0, 2, rel), (1, 2, rel)]))
    a, b, l = sol.assignment
    assert a != b and l in (0, 1)
    assert sol.energy == pytest.approx(2.0 + max(rel[a, l] + rel[b, l] for _ in [0]))


@pytest.mark.parametrize("solver", [solve_enumerate, solve_milp])
def test_null_node_wins_when_no_part_fits(solver):
    sol = solver(Problem([np.array([0.1, 0.2, 0.9])]))
    assert sol.assignment == [2]
    assert sol.margin(0) == pytest.approx(0.7)


@pytest.mark.parametrize("solver", [solve_enumerate, solve_milp])
def test_identical_options_have_zero_margin(solver):
    sol = solver(Problem([np.array([1.0, 1.0, 0.2])]))
    assert sol.margin(0) == pytest.approx(0.0)


def test_solvers_agree_on_random_instances():
    rng = np.random.default_rng(7)
    for _ in range(200):
        n = int(rng.integers(1, 4))
        sizes = rng.integers(2, 6, size=n)
        unary = [rng.normal(size=s) for s in sizes]
        for u in unary:
            if rng.random() < 0.3:
                u[rng.integers(0, len(u) - 1)] = NEG
        pairwise = []
        for i in range(n):
            for j in range(i + 1, n):
                if rng.random() < 0.7:
                    m = rng.normal(size=(sizes[i], sizes[j]))
                    for d in range(min(sizes[i], sizes[j]) - 1):
                        if rng.random() < 0.5:
                            m[d, d] = NEG
                    pairwise.append((i, j, m) if rng.random() < 0.5 else (j, i, m.T.copy()))
        p = Problem(unary, pairwise)
        a, b = solve_enumerate(p), solve_milp(p)
        assert a.energy == pytest.approx(b.energy, abs=1e-6)
        assert p.energy(b.assignment) == pytest.approx(a.energy, abs=1e-6)
        for i in range(n):
            assert np.allclose(a.marginals[i], b.marginals[i], atol=1e-6)
            assert a.margin(i) == pytest.approx(b.margin(i), abs=1e-6)


def test_chunked_enumeration_matches_the_dense_tensor(monkeypatch):
    """Problems over ``ENUMERATION_CHUNK`` are enumerated one choice of their largest variables at a
    time: the same best energy, a best assignment and every max-marginal, forbidden entries included."""
    import artlang_warp.grounding.solver as s

    rng = np.random.default_rng(3)
    for trial in range(40):
        n = int(rng.integers(2, 6))
        sizes = rng.integers(2, 6, size=n)
        unary = [rng.normal(size=sz) for sz in sizes]
        unary[0][0] = NEG
        pairwise = [(i, j, np.where(rng.random((sizes[i], sizes[j])) < 0.2, NEG, rng.normal(size=(sizes[i], sizes[j]))))
                    for i in range(n) for j in range(i + 1, n) if rng.random() < 0.6]
        p = Problem(unary, pairwise)
        dense = s.solve_enumerate(p)
        monkeypatch.setattr(s, "ENUMERATION_CHUNK", int(rng.integers(1, 12)))
        chunked = s.solve_enumerate(p)
        monkeypatch.undo()
        assert chunked.energy == pytest.approx(dense.energy)
        assert p.energy(chunked.assignment) == pytest.approx(dense.energy)
        for a, b in zip(chunked.marginals, dense.marginals):
            assert np.array_equal(np.isfinite(a), np.isfinite(b)), trial
            assert np.allclose(a[np.isfinite(a)], b[np.isfinite(b)])


def test_auto_switches_to_milp_for_large_problems(monkeypatch):
    import artlang_warp.grounding.solver as s

    monkeypatch.setattr(s, "ENUMERATION_LIMIT", 10)
    p = Problem([np.array([1.0, 0.0, 0.0, 0.1])] * 3, [(0, 1, _capacity(3)), (1, 2, _capacity(3)), (0, 2, _capacity(3))])
    sol = s.solve(p)
    assert sol.solver == "milp"
    assert sol.energy == pytest.approx(s.solve_enumerate(p).energy)


def test_auto_with_pruning_is_exact_and_margins_are_conservative():
    rng = np.random.default_rng(11)
    for _ in range(200):
        n = int(rng.integers(1, 5))
        sizes = rng.integers(2, 8, size=n)
        unary = [rng.normal(size=s) * rng.choice([0.1, 1.0, 3.0]) for s in sizes]
        pairwise = []
        for i in range(n):
            for j in range(i + 1, n):
                if rng.random() < 0.5:
                    m = rng.normal(size=(sizes[i], sizes[j])) * 0.5
                    for d in range(min(sizes[i], sizes[j]) - 1):
                        m[d, d] = NEG  # capacity: not both on the same real option
                    pairwise.append((i, j, m))
        p = Problem(unary, pairwise)
        exact, auto = solve_enumerate(p), solve(p)
        assert auto.energy == pytest.approx(exact.energy, abs=1e-9)
        assert p.energy(auto.assignment) == pytest.approx(exact.energy, abs=1e-9)
        for i in range(n):
            assert auto.margin(i) <= exact.margin(i) + 1e-9
            if exact.margin(i) > 1e-9:
                assert auto.assignment[i] == exact.assignment[i]


def test_near_ties_keep_exact_marginals_for_the_question():
    # Two options 0.002 apart and many far below: the runner-up must keep its exact max-marginal.
    u = np.array([1.0, 0.998] + [0.3] * 8 + [0.2])
    sol = solve(Problem([u]))
    assert sol.assignment == [0]
    assert sol.margin(0) == pytest.approx(0.002)
    order = np.argsort(-sol.marginals[0], kind="stable")
    assert list(order[:2]) == [0, 1]
