"""Sample visibility and visibility- and area-weighted part prototypes (Eq. part_prototype).

p_k = normalize(Σ_{x∈k} a_x v_x f(x)), with a_x the sample's area and v_x the fraction of the
distillation views in which it received a target. The sums run in the Warp pooling kernel
(:func:`artlang_warp.kernels.part_prototypes`).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

__all__ = ["sample_visibility", "field_prototypes", "fill_unseen"]


def sample_visibility(rasters: Sequence, faces: np.ndarray, masks: Sequence[np.ndarray], count: int) -> np.ndarray:
    """(N,) fraction of views in which each sample is a corner of a face that covers a target pixel.

    ``rasters`` are the views' RasterResults of the sample mesh ``faces``; ``masks`` (H, W) bool mark
    the pixels that carry a target feature.
    """
    seen = np.zeros(count, np.int64)
    for r, m in zip(rasters, masks):
        fid = r.face_id[m & (r.face_id >= 0)]
        if fid.size:
            hit = np.zeros(count, bool)
            hit[np.asarray(faces)[np.unique(fid)].reshape(-1)] = True
            seen += hit
    return (seen / max(len(rasters), 1)).astype(np.float32)


def field_prototypes(features: np.ndarray, weights: np.ndarray, part_ids: np.ndarray, part_count: int, *,
                     visibility: np.ndarray | None = None, device=None) -> np.ndarray:
    """(P, d) float32 unit prototypes (Eq. part_prototype); zero rows for parts with no weight."""
    from ..kernels import part_prototypes

    if part_count == 0:
        return np.zeros((0, features.shape[1]), np.float32)
    return part_prototypes(np.asarray(features, np.float32), np.asarray(weights, np.float32),
                           np.asarray(part_ids, np.int32), int(part_count),
                           visibility=None if visibility is None else np.asarray(visibility, np.float32),
                           device=device)


def fill_unseen(features: np.ndarray, weights: np.ndarray, part_ids: np.ndarray, visibility: np.ndarray,
                prototypes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Features and weights with unseen samples filled in.

    A sample no view saw takes its part's prototype; a part no view saw keeps zero features and gets
    zero weight, so dense pooling reports it as empty (−inf) and the grounder falls back on its anchor.
    """
    feats = np.array(features, np.float32, copy=True)
    w = np.array(weights, np.float32, copy=True)
    unseen = visibility <= 0
    feats[unseen] = prototypes[part_ids[unseen]]
    empty = np.linalg.norm(prototypes, axis=1) <= 0
    w[empty[part_ids]] = 0.0
    return feats, w
