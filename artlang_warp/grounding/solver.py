"""Exact global assignment with private null nodes (Eqs. structured_assignment, assignment_constraints,
structured_margin).

A problem has n variables; variable i chooses one of ``sizes[i]`` options, the last of which is its
private null node. The energy is Σ_i U_i[k_i] + Σ_(i,j) M_ij[k_i, k_j]; −inf entries are forbidden
(capacity: two actionable directives of one stage on one part; a part as its own landmark).

Two exact solvers that agree: ``solve_enumerate`` (vectorised enumeration over the joint assignment
tensor, used while it has at most ``ENUMERATION_LIMIT`` entries) and ``solve_milp`` (the
product-linearised MILP with McCormick constraints per pairwise term, solved by CBC through PuLP).
Both return the best assignment and, for every variable and option, the best energy with that option
fixed (max-marginals), from which the structured margin Δ_i = E* − max_{k ≠ k_i*} E(k_i = k) follows.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Problem", "Solution", "solve", "solve_enumerate", "solve_milp", "ENUMERATION_LIMIT"]

ENUMERATION_LIMIT = 400_000
"""Largest joint-assignment count solved by enumeration; larger problems go to the MILP."""


@dataclass
class Problem:
    """An assignment problem: unary vectors and pairwise matrices (−inf = forbidden)."""

    unary: list[np.ndarray]
    """Per variable, (n_i,) energies; the last option is the null node."""
    pairwise: list[tuple[int, int, np.ndarray]] = field(default_factory=list)
    """(i, j, M) with M of shape (n_i, n_j)."""

    @property
    def sizes(self) -> list[int]:
        return [len(u) for u in self.unary]

    def energy(self, assignment) -> float:
        e = sum(float(u[k]) for u, k in zip(self.unary, assignment))
        for i, j, m in self.pairwise:
            e += float(m[assignment[i], assignment[j]])
        return e


@dataclass
class Solution:
    """Best assignment and max-marginals."""

    assignment: list[int]
    """Chosen option per variable."""
    energy: float
    """E* (−inf when every assignment is forbidden, which cannot happen while null nodes exist)."""
    marginals: list[np.ndarray]
    """Per variable, (n_i,) best energy with that option fixed (−inf where infeasible)."""
    solver: str
    """"enumerate" or "milp"."""

    def margin(self, i: int) -> float:
        """Δ_i = E* − best energy with variable i's choice forbidden (Eq. structured_margin)."""
        m = self.marginals[i].copy()
        m[self.assignment[i]] = -math.inf
        other = float(m.max()) if m.size else -math.inf
        return math.inf if not math.isfinite(other) else self.energy - other


def solve_enumerate(p: Problem) -> Solution:
    """Exact solution by enumerating every joint assignment as one broadcast tensor."""
    n = len(p.unary)
    if n == 0:
        return Solution([], 0.0, [], "enumerate")
    total = np.zeros([1] * n)
    for i, u in enumerate(p.unary):
        shape = [1] * n
        shape[i] = len(u)
        total = total + np.asarray(u, dtype=np.float64).reshape(shape)
    for i, j, m in p.pairwise:
        total = total + _place(np.asarray(m, dtype=np.float64), i, j, n)
    flat = int(np.argmax(total))
    best = list(np.unravel_index(flat, total.shape))
    marg = []
    for i in range(n):
        axes = tuple(a for a in range(n) if a != i)
        marg.append(total.max(axis=axes) if axes else total.copy())
    return Solution([int(b) for b in best], float(total.reshape(-1)[flat]), marg, "enumerate")


def _place(m: np.ndarray, i: int, j: int, n: int) -> np.ndarray:
    """M_ij reshaped to broadcast over an n-axis tensor (axis i rows, axis j columns)."""
    if i == j:
        raise ValueError("pairwise term on a single variable")
    shape = [1] * n
    if i < j:
        shape[i], shape[j] = m.shape
        return m.reshape(shape)
    shape[j], shape[i] = m.shape[1], m.shape[0]
    return m.T.reshape(shape)


def _milp_best(p: Problem, fixed: tuple[int, int] | None = None, forbid: tuple[int, int] | None = None):
    with warnings.catch_warnings():
        # PuLP 3.x announces its 4.0 API on every variable; the 3.x API used here is stable.
        warnings.simplefilter("ignore", DeprecationWarning)
        return _milp_best_quiet(p, fixed, forbid)


def _milp_best_quiet(p: Problem, fixed, forbid):
    import pulp

    prob = pulp.LpProblem("artlang_grounding", pulp.LpMaximize)
    x = {}
    for i, u in enumerate(p.unary):
        for k, val in enumerate(u):
            if math.isfinite(val) and not (fixed and fixed[0] == i and fixed[1] != k) \
                    and not (forbid and forbid == (i, k)):
                x[i, k] = pulp.LpVariable(f"x_{i}_{k}", cat="Binary")
        opts = [x[i, k] for k in range(len(u)) if (i, k) in x]
        if not opts:
            return None
        prob += pulp.lpSum(opts) == 1, f"one_{i}"
    obj = [float(p.unary[i][k]) * v for (i, k), v in x.items()]
    for t, (i, j, m) in enumerate(p.pairwise):
        for a in range(m.shape[0]):
            if (i, a) not in x:
                continue
            for b in range(m.shape[1]):
                if (j, b) not in x:
                    continue
                val = float(m[a, b])
                if val == 0.0:
                    continue
                if not math.isfinite(val):
                    prob += x[i, a] + x[j, b] <= 1, f"forbid_{t}_{a}_{b}"
                    continue
                y = pulp.LpVariable(f"y_{t}_{a}_{b}", lowBound=0, upBound=1)
                prob += y <= x[i, a], f"mc1_{t}_{a}_{b}"
                prob += y <= x[j, b], f"mc2_{t}_{a}_{b}"
                prob += y >= x[i, a] + x[j, b] - 1, f"mc3_{t}_{a}_{b}"
                obj.append(val * y)
    prob += pulp.lpSum(obj)
    status = prob.solve(pulp.PULP_CBC_CMD(msg=False))
    if pulp.LpStatus[status] != "Optimal":
        return None
    assign = []
    for i, u in enumerate(p.unary):
        ks = [k for k in range(len(u)) if (i, k) in x and (x[i, k].value() or 0) > 0.5]
        assign.append(ks[0])
    return assign, p.energy(assign)


def solve_milp(p: Problem, *, marginal_options: int | None = None) -> Solution:
    """Exact solution of the product-linearised MILP (CBC via PuLP), with max-marginals.

    Max-marginals need one solve per (variable, option); ``marginal_options`` limits them to the best
    few options by unary energy (the others get −inf), which keeps margins exact whenever the runner-up
    is among them.
    """
    best = _milp_best(p)
    if best is None:
        raise RuntimeError("the grounding MILP has no feasible solution")
    assign, energy = best
    marg = []
    for i, u in enumerate(p.unary):
        m = np.full(len(u), -math.inf)
        m[assign[i]] = energy
        order = np.argsort(-np.asarray(u))
        opts = [int(k) for k in order if math.isfinite(u[k]) and int(k) != assign[i]]
        if marginal_options is not None:
            opts = opts[:marginal_options]
        for k in opts:
            r = _milp_best(p, fixed=(i, k))
            if r is not None:
                m[k] = r[1]
        marg.append(m)
    return Solution(assign, energy, marg, "milp")


def solve(p: Problem, *, method: str = "auto") -> Solution:
    """Exact solve, choosing enumeration for small problems and the MILP for large ones."""
    count = 1
    for s in p.sizes:
        count *= s
    if method == "enumerate" or (method == "auto" and count <= ENUMERATION_LIMIT):
        return solve_enumerate(p)
    return solve_milp(p, marginal_options=None if method == "milp" else 4)
