"""Plural landmarks: "the button to the right of the knobs", "the drawer below the doors".

A plural landmark names a group, not one of its members. The relation is scored against the group
as one box: its members' union box, their mean centroid, the nearest member's tree distance. So
"right of the knobs" means beyond the whole row of knobs, and the button next to the row scores
highest (φ₂ of Eq. relation_score). The group becomes one extra, virtual part of the scene, and the
relation term reaches the source as a unary term λ_R P(k, G) (Eqs. relation_score,
structured_assignment).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..language.graph import Frame, RelationType
from .scene import Scene
from .scores import relation_features

__all__ = ["with_group", "group_relation_features"]


def with_group(scene: Scene, members: list[int]) -> Scene:
    """``scene`` with one more part at index K: the union of ``members`` (geometry and tree only)."""
    m = np.asarray(members, dtype=np.int64)
    k = len(scene.names)
    dist = np.zeros((k + 1, k + 1))
    dist[:k, :k] = scene.graph_distance
    dist[:k, k] = dist[k, :k] = scene.graph_distance[:, m].min(axis=1)
    lineal = np.zeros((k + 1, k + 1), dtype=bool)
    lineal[:k, :k] = scene.lineal
    lineal[:k, k] = lineal[k, :k] = scene.lineal[:, m].any(axis=1)
    lineal[k, k] = True
    return replace(
        scene, names=[*scene.names, "+".join(scene.names[i] for i in members)],
        centroids=np.vstack([scene.centroids, scene.centroids[m].mean(axis=0)]),
        lo=np.vstack([scene.lo, scene.lo[m].min(axis=0)]), hi=np.vstack([scene.hi, scene.hi[m].max(axis=0)]),
        movable=np.append(scene.movable, False), joints=[*scene.joints, None],
        anchor_texts=[*scene.anchor_texts, scene.anchor_texts[members[0]]], graph_distance=dist, lineal=lineal,
        extras={})


def group_relation_features(scene: Scene, members: list[int], rel: RelationType, frame_obj,
                            frame: Frame) -> tuple[np.ndarray, np.ndarray]:
    """φ(k, G) of every part k against the group's box (K, 6), and which parts may take the source
    (K,) bool: not the group's own members ("the drawer left of the drawers" is not one of them)."""
    k = len(scene.names)
    phi = relation_features(with_group(scene, members), rel, frame_obj, frame)[:k, k]
    allowed = np.ones(k, dtype=bool)
    allowed[members] = False
    return phi, allowed
