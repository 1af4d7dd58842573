"""Exact global assignment with private null nodes (Eqs. structured_assignment, assignment_constraints,
structured_margin).

A problem has n variables; variable i chooses one of ``sizes[i]`` options, the last of which is its
private null node. The energy is Σ_i U_i[k_i] + Σ_(i,j) M_ij[k_i, k_j]; −inf entries are forbidden
(capacity: two actionable directives of one stage on one part; a part as its own landmark).

Two exact solvers that agree: ``solve_enumerate`` (vectorised enumeration over the joint assignment
tensor, in chunks of ``ENUMERATION_CHUNK``, used while it has at most ``ENUMERATION_LIMIT`` entries) and ``solve_milp`` (the
product-linearised MILP with McCormick constraints per pairwise term, solved by CBC through PuLP).
Both return the best assignment and, for every variable and option, the best energy with that option
fixed (max-marginals), from which the structured margin Δ_i = E* − max_{k ≠ k_i*} E(k_i = k) follows.
"""

from __future__ import annotations

import itertools
import math
import warnings
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Problem", "Solution", "solve", "solve_enumerate", "solve_milp", "ENUMERATION_LIMIT"]

PRUNE_SLACK = 1.0
"""Options whose bound is within this of a feasible assignment's energy are never pruned, so margins and
candidate rankings below it stay exact (γ and the question's window are far smaller)."""

ENUMERATION_LIMIT = 40_000_000
"""Largest joint-assignment count (per independent component, after pruning) solved by enumeration
(about a second on one core); larger problems go to the MILP, whose max-marginals cost one CBC solve
per (variable, option) considered."""

ENUMERATION_CHUNK = 2_000_000
"""Largest joint-assignment tensor enumeration builds at once (16 MB of float64); larger problems are
enumerated one choice of their largest variables at a time."""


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
    """Exact solution by enumerating every joint assignment: one broadcast tensor while it has at most
    ``ENUMERATION_CHUNK`` entries, else one such tensor per choice of the largest variables (the terms
    that touch a fixed variable fold into the others' unaries), with the max-marginals accumulated."""
    n = len(p.unary)
    if n == 0:
        return Solution([], 0.0, [], "enumerate")
    sizes = p.sizes
    order = sorted(range(n), key=lambda v: -sizes[v])
    outer, inner_count = [], math.prod(sizes)
    while inner_count > ENUMERATION_CHUNK and len(outer) < n - 1:
        outer.append(order[len(outer)])
        inner_count //= sizes[outer[-1]]
    if outer:
        return _enumerate_in_chunks(p, outer)
    return _enumerate_dense(p)


def _enumerate_in_chunks(p: Problem, outer: list[int]) -> Solution:
    n = len(p.unary)
    inner = [v for v in range(n) if v not in outer]
    local = {v: t for t, v in enumerate(inner)}
    marg = [np.full(len(u), -math.inf) for u in p.unary]
    best, best_assign = -math.inf, [len(u) - 1 for u in p.unary]
    for combo in itertools.product(*[range(len(p.unary[v])) for v in outer]):
        fixed = dict(zip(outer, combo))
        const = sum(float(p.unary[v][k]) for v, k in fixed.items())
        if not math.isfinite(const):
            continue
        unary = [np.asarray(p.unary[v], dtype=np.float64).copy() for v in inner]
        pairs = []
        for i, j, m in p.pairwise:
            if i in fixed and j in fixed:
                const += float(m[fixed[i], fixed[j]])
            elif i in fixed:
                unary[local[j]] += m[fixed[i], :]
            elif j in fixed:
                unary[local[i]] += m[:, fixed[j]]
            else:
                pairs.append((local[i], local[j], m))
        if not math.isfinite(const):
            continue
        sub = _enumerate_dense(Problem(unary, pairs))
        e = sub.energy + const
        for t, v in enumerate(inner):
            marg[v] = np.maximum(marg[v], sub.marginals[t] + const)
        for v, k in fixed.items():
            marg[v][k] = max(marg[v][k], e)
        if e > best:
            best = e
            best_assign = [fixed[v] if v in fixed else sub.assignment[local[v]] for v in range(n)]
    return Solution([int(b) for b in best_assign], float(best), marg, "enumerate")


def _enumerate_dense(p: Problem) -> Solution:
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


def _components(p: Problem) -> list[list[int]]:
    """Groups of variables linked by pairwise terms; groups are independent of each other."""
    parent = list(range(len(p.unary)))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for i, j, _ in p.pairwise:
        parent[find(i)] = find(j)
    groups: dict[int, list[int]] = {}
    for v in range(len(p.unary)):
        groups.setdefault(find(v), []).append(v)
    return list(groups.values())


def _greedy_energy(p: Problem) -> float:
    """Energy of a feasible assignment (a lower bound on E*): greedy, falling back to all-null."""
    best = p.energy([len(u) - 1 for u in p.unary])
    assign = [len(u) - 1 for u in p.unary]
    for i in sorted(range(len(p.unary)), key=lambda v: -float(np.max(p.unary[v]))):
        for k in np.argsort(-p.unary[i], kind="stable"):
            trial = list(assign)
            trial[i] = int(k)
            e = p.energy(trial)
            if math.isfinite(e):
                assign = trial
                break
    e = p.energy(assign)
    return max(best, e) if math.isfinite(e) else best


def _prune(p: Problem) -> tuple[Problem, list[np.ndarray], np.ndarray]:
    """Drop options that cannot come within ``PRUNE_SLACK`` of the energy of a known feasible assignment.

    Returns the reduced problem, the kept option indices per variable, and per variable the upper
    bound of every dropped option (−inf for kept ones). Null options are always kept.
    """
    lb = _greedy_energy(p)
    keep = [np.ones(len(u), dtype=bool) for u in p.unary]
    dropped_ub = [np.full(len(u), -math.inf) for u in p.unary]
    for _ in range(3):
        umax = [float(np.max(np.where(k, u, -math.inf))) for u, k in zip(p.unary, keep)]
        pmax = []
        for i, j, m in p.pairwise:
            sub = np.where(keep[i][:, None] & keep[j][None, :], m, -math.inf)
            pmax.append((np.max(sub, axis=1), np.max(sub, axis=0), float(np.max(sub))))
        changed = False
        total_u, total_p = sum(umax), sum(t[2] for t in pmax)
        for v, u in enumerate(p.unary):
            ub = u + (total_u - umax[v])
            rest_p = total_p
            for (i, j, _), (row, col, mx) in zip(p.pairwise, pmax):
                if i == v:
                    ub = ub + row
                    rest_p -= mx
                elif j == v:
                    ub = ub + col
                    rest_p -= mx
            ub = ub + rest_p
            drop = keep[v] & (ub < lb - PRUNE_SLACK)
            drop[len(u) - 1] = False
            if drop.any():
                dropped_ub[v][drop] = ub[drop]
                keep[v] &= ~drop
                changed = True
        if not changed:
            break
    idx = [np.flatnonzero(k) for k in keep]
    sub = Problem([u[k] for u, k in zip(p.unary, idx)],
                  [(i, j, m[np.ix_(idx[i], idx[j])]) for i, j, m in p.pairwise])
    return sub, idx, dropped_ub


def _solve_component(p: Problem, method: str) -> tuple[Solution, list[np.ndarray], list[np.ndarray]]:
    sub, idx, dropped_ub = _prune(p)
    count = 1
    for s_ in sub.sizes:
        count *= s_
    sol = solve_enumerate(sub) if count <= ENUMERATION_LIMIT else solve_milp(sub, marginal_options=4)
    return sol, idx, dropped_ub


def _merged_edges(p: Problem) -> dict[tuple[int, int], np.ndarray]:
    """Pairwise terms summed per variable pair, oriented (i < j)."""
    edges: dict[tuple[int, int], np.ndarray] = {}
    for i, j, m in p.pairwise:
        m = np.asarray(m, dtype=np.float64)
        key, mm = ((i, j), m) if i < j else ((j, i), m.T)
        edges[key] = edges[key] + mm if key in edges else mm.copy()
    return edges


def _solve_core(p: Problem, method: str) -> Solution:
    """Solve one component: eliminate leaf variables by max-product, solve what remains, back-substitute.

    Reference-only landmarks hang off their source by one relation edge; eliminating them exactly
    (message μ(k) = max_x U_l[x] + M[k, x]) leaves only the actionable directives, whose capacity
    constraints form a clique, for the enumeration or the MILP. Max-marginals of an eliminated leaf
    follow from its parent's: MM_l(x) = max_k MM_s(k) − μ(k) + U_l[x] + M[k, x].
    """
    n = len(p.unary)
    unary = [np.asarray(u, dtype=np.float64).copy() for u in p.unary]
    edges = _merged_edges(p)
    alive = set(range(n))
    stack = []  # (leaf, parent, M oriented parent × leaf, leaf unary at elimination, message)
    while len(alive) > 1:
        degree = {v: 0 for v in alive}
        for (i, j) in edges:
            degree[i] += 1
            degree[j] += 1
        leaf = next((v for v in sorted(alive) if degree[v] == 1), None)
        if leaf is None:
            break
        (i, j), m = next(((k, m) for k, m in edges.items() if leaf in k))
        del edges[(i, j)]
        parent, mm = (i, m) if j == leaf else (j, m.T)
        ul = unary[leaf]
        with np.errstate(invalid="ignore"):
            msg = np.max(mm + ul[None, :], axis=1)
        unary[parent] = unary[parent] + msg
        stack.append((leaf, parent, mm, ul, msg))
        alive.discard(leaf)
    core = sorted(alive)
    local = {v: t for t, v in enumerate(core)}
    cp = Problem([unary[v] for v in core], [(local[i], local[j], m) for (i, j), m in edges.items()])
    sol, idx, dropped_ub = _solve_component(cp, method)
    assign = [0] * n
    marg: list[np.ndarray] = [np.full(len(u), -math.inf) for u in p.unary]
    cap = max((float(np.max(d)) for d in dropped_ub), default=-math.inf)
    for t, v in enumerate(core):
        assign[v] = int(idx[t][sol.assignment[t]])
        m = dropped_ub[t].copy()
        m[idx[t]] = sol.marginals[t]
        # Any assignment that uses a dropped option has energy at most that option's bound, so the
        # exact max-marginal of every option is at most max(pruned max-marginal, largest bound):
        # raising the marginals to that cap keeps margins conservative (never above the exact ones).
        marg[v] = np.maximum(m, cap)
    for leaf, parent, mm, ul, msg in reversed(stack):
        k = assign[parent]
        assign[leaf] = int(np.argmax(mm[k] + ul))
        with np.errstate(invalid="ignore"):
            rest = np.where(np.isfinite(marg[parent]), marg[parent] - msg, -math.inf)
            marg[leaf] = np.max(rest[:, None] + mm + ul[None, :], axis=0)
    return Solution(assign, float(sol.energy), marg, sol.solver)


def solve(p: Problem, *, method: str = "auto") -> Solution:
    """Exact solve. ``auto`` splits the problem into independent components, eliminates leaf variables
    exactly, drops options that provably cannot beat a feasible assignment (their bound still caps the
    margin, so margins stay conservative), and enumerates what remains while it is small enough, else
    solves it as a MILP. ``enumerate`` and ``milp`` force one exact method on the whole problem."""
    if method != "auto":
        return solve_enumerate(p) if method == "enumerate" else solve_milp(p)
    n = len(p.unary)
    assign = [0] * n
    marg: list[np.ndarray] = [np.full(len(u), -math.inf) for u in p.unary]
    solvers = set()
    parts = []
    for comp in _components(p):
        local = {v: t for t, v in enumerate(comp)}
        cp = Problem([p.unary[v] for v in comp],
                     [(local[i], local[j], m) for i, j, m in p.pairwise if i in local])
        sol = _solve_core(cp, method)
        solvers.add(sol.solver)
        parts.append((comp, sol))
    total = sum(sol.energy for _, sol in parts)
    for comp, sol in parts:
        others = total - sol.energy
        for t, v in enumerate(comp):
            assign[v] = sol.assignment[t]
            marg[v] = sol.marginals[t] + others
    return Solution(assign, float(total), marg, "milp" if "milp" in solvers else "enumerate")
