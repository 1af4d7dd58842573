"""Endpoint semantics: which observed state of a joint is "open" (Eq. endpoint_classifier).

A permutation-equivariant two-way classifier: each observed state s ∈ {0, 1} of a joint gets a logit
ℓ_s = w · φ(s) from geometric features of the child subtree posed at that state (the rest of the
asset at rest), and p(open = s) = softmax(ℓ)_s. Swapping the two states swaps the probabilities.
Features, normalised by the size of the static base:

- φ₁ fraction of the moving part's surface samples outside the static base's bounding box,
- φ₂ distance of the moving part's centroid from the base's centre,
- φ₃ protrusion: how far the moving part reaches beyond the base's front face.

Open/close requests abstain when |p(open = 1) − p(open = 0)| < ``endpoint_margin``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..asset.graph import ArticulationGraph, Joint
from ..asset.sampling import sample_surface
from ..config import DEFAULT_ACTUATION, ActuationConfig

__all__ = ["EndpointDecision", "endpoint_features", "classify_endpoints", "static_parts"]


@dataclass(frozen=True)
class EndpointDecision:
    """Which observed state of a joint is open."""

    joint: str
    """Joint name."""
    open_state: int
    """0 or 1: the observed state that is open."""
    p_open: tuple[float, float]
    """(p(state 0 is open), p(state 1 is open))."""

    @property
    def margin(self) -> float:
        return abs(self.p_open[1] - self.p_open[0])

    def q_open(self, joint: Joint) -> float:
        return joint.q1 if self.open_state == 1 else joint.q0

    def q_closed(self, joint: Joint) -> float:
        return joint.q0 if self.open_state == 1 else joint.q1


def static_parts(graph: ArticulationGraph) -> list[str]:
    """Parts rigidly attached to the root (the static base)."""
    return [n for n in graph.parts if graph.driving_joint(n) is None]


def _subtree(graph: ArticulationGraph, part: str) -> list[str]:
    out, frontier = [part], [part]
    while frontier:
        nxt = [j.child for j in graph.joints if j.parent in frontier]
        out += nxt
        frontier = nxt
    return out


def endpoint_features(graph: ArticulationGraph, joint: Joint, *, samples: int = 512, seed: int = 0) -> np.ndarray:
    """(2, 3) features φ(s) of the two observed states of ``joint``."""
    rest = graph.rest_configuration()
    base_pts = [graph.posed_vertices(rest)[n] for n in static_parts(graph) if graph.parts[n].has_geometry]
    base = np.concatenate(base_pts) if base_pts else np.zeros((1, 3))
    lo, hi = base.min(0), base.max(0)
    size = float(np.linalg.norm(hi - lo)) or 1.0
    eps = 0.01 * size
    centre = 0.5 * (lo + hi)
    front = graph.frame.front
    front_face = float(np.max(base @ front))
    moving = [n for n in _subtree(graph, joint.child) if graph.parts[n].has_geometry]
    local = {n: sample_surface(graph.parts[n].vertices, graph.parts[n].faces, samples, seed=seed + i)
             for i, n in enumerate(moving)}
    feats = np.zeros((2, 3))
    for s, q in enumerate((joint.q0, joint.q1)):
        cfg = dict(rest)
        cfg[joint.name] = q
        tf = graph.fk(cfg)
        if not moving:
            continue
        pts = np.concatenate([local[n] @ tf[n][:3, :3].T + tf[n][:3, 3] for n in moving])
        outside = np.any((pts < lo - eps) | (pts > hi + eps), axis=1)
        feats[s, 0] = float(outside.mean())
        feats[s, 1] = float(np.linalg.norm(pts.mean(0) - centre)) / size
        feats[s, 2] = max(float(np.max(pts @ front)) - front_face, 0.0) / size
    return feats


def classify_endpoints(graph: ArticulationGraph, *, config: ActuationConfig = DEFAULT_ACTUATION,
                       seed: int = 0) -> dict[str, EndpointDecision]:
    """Endpoint decision for every movable joint (Eq. endpoint_classifier)."""
    w = np.asarray(config.endpoint_weights, dtype=np.float64)
    out = {}
    for j in graph.movable_joints:
        phi = endpoint_features(graph, j, samples=config.endpoint_samples, seed=seed)
        logits = phi @ w * 10.0
        logits -= logits.max()
        p = np.exp(logits) / np.exp(logits).sum()
        out[j.name] = EndpointDecision(j.name, int(np.argmax(p)), (float(p[0]), float(p[1])))
    return out
