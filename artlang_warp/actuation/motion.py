"""Motion: the smoothstep clip (Eq. smooth_trajectory) and the extrapolation sweep (Eq. linear_fraction)."""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from ..asset.graph import Joint

__all__ = ["smoothstep", "clip_stages", "sweep"]


def smoothstep(t):
    """h(t) = 3t² − 2t³ on t ∈ [0, 1] (clamped) (Eq. smooth_trajectory)."""
    t = np.clip(np.asarray(t, dtype=np.float64), 0.0, 1.0)
    return 3.0 * t * t - 2.0 * t ** 3


def clip_stages(configurations: Sequence[Mapping[str, float]], *, seconds_per_stage: float = 1.0,
                fps: float = 30.0) -> list[tuple[float, dict[str, float]]]:
    """Samples (t, configuration) of q(t) = q_cur + h(t)(q* − q_cur), stage after stage.

    ``configurations[0]`` is the starting configuration; each later entry is where a stage ends.
    """
    if not configurations:
        return []
    steps = max(int(round(seconds_per_stage * fps)), 1)
    out = [(0.0, dict(configurations[0]))]
    for s in range(1, len(configurations)):
        a, b = configurations[s - 1], configurations[s]
        for k in range(1, steps + 1):
            h = float(smoothstep(k / steps))
            t = (s - 1) * seconds_per_stage + k / steps * seconds_per_stage
            out.append((t, {n: a[n] + h * (b.get(n, a[n]) - a[n]) for n in a}))
    return out


def sweep(joint: Joint, values: Sequence[float] = (-1.0, -0.5, 0.0, 0.5, 1.0)) -> list[float]:
    """q(s) = q(0) + s (q(1) − q(0)) for each s (Eq. linear_fraction); s outside [0, 1] extrapolates."""
    return [joint.from_normalized(s) for s in values]
