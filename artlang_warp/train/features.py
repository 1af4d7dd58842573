"""Joint feature map Φ of the grounding energy: E(k) = w · Φ(x, k) (Eq. training_objective).

With w = (λ_sem, λ_sp, λ_act, λ_R g_r[0..5], b_null, w_ent, w_conf) (``energy.WEIGHT_NAMES``), the
12 components of Φ for an assignment k of the directive variables are

    Φ_1 = Σ_{i: k_i≠∅} s_sem(i, k_i)     Φ_2 = Σ s_sp(i, k_i)     Φ_3 = Σ s_act(i, k_i)
    Φ_{4..9} = Σ_{(i,j)∈R, k_i,k_j≠∅} φ_r(k_i, k_j)                  (the oriented 6-D relation feature)
    Φ_10 = #{i: k_i = ∅}   Φ_11 = Σ_{k_i=∅} H_i   Φ_12 = Σ_{k_i=∅} (1 − c_i)

An assignment that breaks a hard constraint (an impossible action, a shared part within a stage, a
part as its own landmark) has no feature vector: ``features`` returns None for it.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from ..config import DEFAULT_GROUNDING, GroundingConfig
from ..language.graph import DirectiveGraph
from .energy import EnergyTerms, energy_terms

__all__ = ["features", "joint_features", "FEATURE_DIM"]

FEATURE_DIM = 12


def features(terms: EnergyTerms, assignment: Sequence[int]) -> np.ndarray | None:
    """Φ(k) for an assignment (one option per variable, ``terms.k`` = null), or None if infeasible."""
    k = terms.k
    phi = np.zeros(FEATURE_DIM)
    a = [int(x) for x in assignment]
    if len(a) != terms.n:
        raise ValueError(f"assignment has {len(a)} entries for {terms.n} variables")
    for v, opt in enumerate(a):
        if opt == k:
            phi[9] += 1.0
            phi[10] += terms.entropy[v]
            phi[11] += terms.doubt[v]
            continue
        if not 0 <= opt < k or not np.isfinite(terms.act[v, opt]) or not np.isfinite(terms.sem[v, opt]):
            return None  # an action the part cannot do, or a state word it does not meet
        phi[0] += terms.sem[v, opt]
        phi[1] += terms.sp[v, opt]
        phi[2] += terms.act[v, opt]
    for x, y in terms.capacity:
        if a[x] == a[y] and a[x] != k:
            return None
    for v, rel, allowed in terms.group_relations:
        if a[v] == k:
            continue
        if not allowed[a[v]]:
            return None
        phi[3:9] += rel[a[v]]
    for s, t, rel, allowed in terms.relations:
        if a[s] == k or a[t] == k:
            continue
        if not allowed[a[s], a[t]]:
            return None
        phi[3:9] += rel[a[s], a[t]]
    return phi


def joint_features(asset, graph: DirectiveGraph, assignment: Sequence[int], *,
                   state: Mapping[str, float] | None = None, encoder=None,
                   config: GroundingConfig = DEFAULT_GROUNDING, mode: str = "global") -> np.ndarray | None:
    """Φ(asset, graph, assignment): ``features`` of the terms ``energy_terms`` computes."""
    from ..encoders.text import default_text_encoder

    terms = energy_terms(asset, graph, state, encoder=encoder or default_text_encoder(), config=config, mode=mode)
    return features(terms, assignment)
