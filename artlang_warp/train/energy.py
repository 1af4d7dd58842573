"""The grounding energy with its weights factored out (Eqs. structured_assignment, null_score,
relation_score), for learning.

``ground`` scores an assignment k = (k_1 … k_n) of the directive variables to parts or their null
nodes by

    E(k) = Σ_i [k_i ≠ ∅] (λ_sem s_sem(i,k_i) + λ_sp s_sp(i,k_i) + λ_act s_act(i,k_i))
         + Σ_i [k_i = ∅] (b_null + w_ent H_i + w_conf (1 − c_i))
         + Σ_(i,j)∈R [k_i, k_j ≠ ∅] λ_R g_r · φ_r(k_i, k_j)

under the hard assignment constraints (two actionable directives of one stage never share a part; a
part is not its own landmark). Every term is linear in w = (λ_sem, λ_sp, λ_act, λ_R g_r, b_null,
w_ent, w_conf), so E(k) = w · Φ(k) with Φ from ``artlang_warp.train.features``. ``energy_terms``
computes the weight-free score arrays once per (asset, graph, state) with the functions of
``grounding.scores`` and mirrors how ``grounding.ground`` (and ``grounding.nodes``) turns directives into variables (anaphora
tied to their referent, plurals expanded outside the assignment, capacity and exclusion pairs,
relation edges between roots, plural landmarks scored as one box against the source).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..config import DEFAULT_GROUNDING, GroundingConfig
from ..grounding.groups import group_relation_features
from ..grounding.nodes import apart_pairs, build_nodes, on_the_object, root_of
from ..grounding.plural import group_landmarks
from ..grounding.scene import Scene, scene_for
from ..grounding.scores import entropy, relation_features, softmax
from ..grounding.solver import Problem
from ..language.graph import DirectiveGraph, RelationType
from ..language.lexicon import COMPONENT_NOUNS

__all__ = ["EnergyTerms", "energy_terms", "weights_of", "config_from_weights", "build_problem", "WEIGHT_NAMES"]

WEIGHT_NAMES = ("lambda_sem", "lambda_sp", "lambda_act", "g_1", "g_2", "g_3", "g_4", "g_5", "g_6",
                "b_null", "w_ent", "w_conf")
"""Order of the weight vector w; g_j stands for λ_R · g_r[j]."""

NEG = -math.inf


@dataclass
class EnergyTerms:
    """Weight-free score arrays of one grounding problem (V variables over K parts)."""

    k: int
    """Candidate part count K (option K is a variable's null node)."""
    variables: list[int]
    """Directive id of each variable, in ``ground``'s order."""
    sem: np.ndarray
    """(V, K) s_sem of each variable's directive."""
    sp: np.ndarray
    """(V, K) s_sp."""
    act: np.ndarray
    """(V, K) s_act summed over the actionable directives the variable carries (itself and the
    anaphora tied to it); −inf where one of them cannot act on the part."""
    entropy: np.ndarray
    """(V,) H(softmax(s_sem / τ_s)) of the null node."""
    doubt: np.ndarray
    """(V,) 1 − c_i of the null node."""
    capacity: list[tuple[int, int]] = field(default_factory=list)
    """Variable pairs that may not take the same part."""
    relations: list[tuple[int, int, np.ndarray, np.ndarray]] = field(default_factory=list)
    """(source variable, landmark variable, φ (K, K, 6), allowed (K, K) bool) per relation edge: a part
    is not its own landmark, except a component in its host's mesh ("the left door handle")."""
    group_relations: list[tuple[int, np.ndarray, np.ndarray]] = field(default_factory=list)
    """(source variable, φ (K, 6), allowed (K,) bool) per relation to a plural landmark ("the drawer
    below the knobs"), which ``ground`` scores as a unary term against the group's joint box; the
    group's own members are not allowed."""
    scene: Scene | None = None

    @property
    def n(self) -> int:
        return len(self.variables)


def weights_of(config: GroundingConfig) -> np.ndarray:
    """The 12-vector w of a config (λ_R folded into g)."""
    g = np.asarray(config.g_r, dtype=np.float64) * config.lambda_rel
    return np.concatenate([[config.lambda_sem, config.lambda_sp, config.lambda_act], g,
                           [config.b_null, config.w_ent, config.w_conf]]).astype(np.float64)


def config_from_weights(w: np.ndarray, base: GroundingConfig = DEFAULT_GROUNDING, **changes) -> GroundingConfig:
    """A config carrying w (with λ_R = 1 and g_r = the learned λ_R g_r)."""
    from dataclasses import replace

    w = [float(x) for x in np.asarray(w, dtype=np.float64)]
    return replace(base, lambda_sem=w[0], lambda_sp=w[1], lambda_act=w[2], lambda_rel=1.0, g_r=tuple(w[3:9]),
                   b_null=w[9], w_ent=w[10], w_conf=w[11], **changes)


def energy_terms(asset, graph: DirectiveGraph, state: Mapping[str, float] | None = None, *, encoder,
                 config: GroundingConfig = DEFAULT_GROUNDING, mode: str = "global",
                 semantic_mode: str = "combined", stage_states: Mapping[int, dict] | None = None) -> EnergyTerms:
    """The score arrays of ``ground(asset, graph, state, mode=mode)`` without its weights.

    Only β, τ_f and τ_s of ``config`` enter (they shape the scores themselves); the learned weights
    do not. ``stage_states`` as in ``grounding.nodes.build_nodes``: the configurations that state
    words in later stages ("then close the open door") are read in; by default the starting one.
    """
    scene = scene_for(asset, encoder)
    initial = asset.graph.configuration(state)
    ds = graph.directives
    n_dir = len(ds)
    k = len(scene.names)
    nodes = build_nodes(asset, graph, scene, encoder, config, initial, semantic_mode, stage_states=stage_states)
    sem = [nd.sem for nd in nodes]
    sp = [nd.sp for nd in nodes]
    act = [nd.act if nd.d.actionable else np.zeros(k) for nd in nodes]
    ent, doubt = [], []
    for nd in nodes:
        finite = nd.sem[np.isfinite(nd.sem)]
        ent.append(entropy(softmax(finite, config.tau_s)) if finite.size else 0.0)
        doubt.append(1.0 - float(nd.d.confidence))
    root = [root_of(graph, i) for i in range(n_dir)]
    plural = {i for i in range(n_dir) if nodes[root[i]].d.plural and ds[i].actionable}  # as ground reads it
    groups = group_landmarks(graph, nodes, root) if mode == "global" else {}
    variables = [i for i in range(n_dir) if root[i] == i and i not in plural and i not in groups]
    var_of = {i: v for v, i in enumerate(variables)}
    v_act = []
    for i in variables:
        a = act[i].copy() if ds[i].actionable else np.zeros(k)
        for t in range(n_dir):
            if t != i and root[t] == i and t not in plural and ds[t].actionable:
                a = a + np.where(np.isfinite(act[t]), act[t], 0.0)  # as ground: it does not hide the part
        v_act.append(a)
    capacity: list[tuple[int, int]] = []
    relations: list[tuple[int, int, np.ndarray, np.ndarray]] = []
    group_relations: list[tuple[int, np.ndarray, np.ndarray]] = []
    if mode != "independent":
        def stage_users(i):
            return {ds[t].stage for t in range(n_dir) if root[t] == i and ds[t].actionable}

        apart = apart_pairs(graph, root)  # "between A and B": A and B are two parts
        for a in range(len(variables)):
            for b in range(a + 1, len(variables)):
                ia, ib = variables[a], variables[b]
                conflict = bool(stage_users(ia) & stage_users(ib)) or frozenset((ia, ib)) in apart
                excl = ib in ds[ia].exclude or ia in ds[ib].exclude or \
                    any(root[x] in (ia, ib) for x in ds[ia].exclude + ds[ib].exclude if 0 <= x < n_dir)
                if conflict or excl:
                    capacity.append((a, b))
        if mode == "global":
            for rel in graph.relations:
                s, t = root[rel.source], root[rel.target]
                r = RelationType.NEXT_TO if rel.relation is RelationType.BETWEEN else rel.relation
                if s in var_of and groups.get(t):  # a plural landmark: one box, a unary term on the source
                    group_relations.append((var_of[s], *group_relation_features(scene, groups[t], r, asset.graph.frame,
                                                                                 rel.frame)))
                    continue
                if s not in var_of or t not in var_of or s == t:
                    continue
                if on_the_object(nodes[t], r):
                    continue  # "the handle on the fridge" is "the handle"; "right of the desk" a side word
                phi = relation_features(scene, r, asset.graph.frame, rel.frame)
                # a component may be modelled inside its host's mesh ("the left door handle")
                own = r is RelationType.ATTACHED_TO and ds[s].head in COMPONENT_NOUNS
                allowed = np.ones((k, k), dtype=bool) if own else ~np.eye(k, dtype=bool)
                relations.append((var_of[s], var_of[t], phi, allowed))
    V = len(variables)
    pick = np.asarray(variables, dtype=np.int64)
    return EnergyTerms(
        k=k, variables=variables,
        sem=np.asarray(sem, dtype=np.float64).reshape(n_dir, k)[pick] if V else np.zeros((0, k)),
        sp=np.asarray(sp, dtype=np.float64).reshape(n_dir, k)[pick] if V else np.zeros((0, k)),
        act=np.asarray(v_act, dtype=np.float64).reshape(V, k),
        entropy=np.asarray([ent[i] for i in variables], dtype=np.float64),
        doubt=np.asarray([doubt[i] for i in variables], dtype=np.float64),
        capacity=capacity, relations=relations, group_relations=group_relations, scene=scene)


def build_problem(terms: EnergyTerms, w: np.ndarray, *, loss: list[np.ndarray] | None = None) -> Problem:
    """The assignment problem of ``terms`` under weights w; ``loss`` (per variable, (K+1,)) is added
    to the unary terms for loss-augmented inference."""
    w = np.asarray(w, dtype=np.float64)
    k = terms.k
    unary = []
    with np.errstate(invalid="ignore"):
        for v in range(terms.n):
            u = w[0] * terms.sem[v] + w[1] * terms.sp[v] + w[2] * terms.act[v]
            u = np.where(np.isneginf(terms.act[v]), NEG, u)
            null = w[9] + w[10] * terms.entropy[v] + w[11] * terms.doubt[v]
            u = np.append(u, null)
            if loss is not None:
                u = u + loss[v]
            unary.append(u)
    pairwise = []
    for a, b in terms.capacity:
        m = np.zeros((k + 1, k + 1))
        m[np.arange(k), np.arange(k)] = NEG
        pairwise.append((a, b, m))
    for v, phi, allowed in terms.group_relations:
        unary[v][:k] = unary[v][:k] + np.where(allowed, phi @ w[3:9], NEG)
    for s, t, phi, allowed in terms.relations:
        m = np.zeros((k + 1, k + 1))
        p = np.where(allowed, phi @ w[3:9], NEG)
        m[:k, :k] = p
        pairwise.append((s, t, m))
    return Problem(unary, pairwise)
