"""State words in a referring expression: "close the open door", "open the drawer that is closed",
"shut the ajar lid" name the parts whose joint stands in that state at the start of the directive's
stage (after the stages before it have moved their joints)."""

from __future__ import annotations

from typing import Mapping

import numpy as np

from ..asset.graph import JointType
from ..asset.model import Asset
from ..language.graph import Directive
from .scene import Scene

__all__ = ["OPEN_WORDS", "CLOSED_WORDS", "OPEN_EPS", "state_word", "in_state", "not_there"]

OPEN_WORDS = frozenset({"open", "opened", "ajar"})
CLOSED_WORDS = frozenset({"closed", "shut"})

OPEN_EPS = 0.02
"""A part is open when its joint stands more than this fraction of the way from its closed end to its
open end; at or below it the part is closed (a door left 1° ajar of 90° counts as closed)."""


def state_word(d: Directive) -> str | None:
    """The state the phrase names ("open", "closed", "ajar", as said), or None; None too when it names
    both ("the open closed door")."""
    words = [a for a in d.attributes if a in OPEN_WORDS or a in CLOSED_WORDS]
    if not words or (any(a in OPEN_WORDS for a in words) and any(a in CLOSED_WORDS for a in words)):
        return None
    return words[-1]


def in_state(word: str, asset: Asset, scene: Scene, configuration: Mapping[str, float],
             endpoint_margin: float) -> np.ndarray:
    """(K,) bool: the parts that stand in the state ``word`` names under ``configuration``.

    Openness is (q − q_closed) / (q_open − q_closed) with the ends from the endpoint classifier; a part
    is open when its openness exceeds ``OPEN_EPS``. A part fixed to the base, or turned by a continuous
    joint, is neither open nor closed. A part whose open end is unknown (endpoint margin below
    ``endpoint_margin``) is not ruled out: its joint abstains later, asking which end is open.
    """
    openness, unknown = _openness(asset, scene, configuration, endpoint_margin)
    known = np.isfinite(openness)
    return unknown | (known & ((np.where(known, openness, 0.0) > OPEN_EPS) == (word in OPEN_WORDS)))


def not_there(opening: bool, asset: Asset, scene: Scene, configuration: Mapping[str, float],
              endpoint_margin: float) -> np.ndarray:
    """(K,) bool: the parts whose joint stands more than ``OPEN_EPS`` of its range away from its open
    end (``opening``) or closed end under ``configuration``; never a part whose open end is unknown."""
    openness, _ = _openness(asset, scene, configuration, endpoint_margin)
    known = np.isfinite(openness)
    o = np.where(known, openness, 0.0)
    return known & ((o < 1.0 - OPEN_EPS) if opening else (o > OPEN_EPS))


def _openness(asset: Asset, scene: Scene, configuration: Mapping[str, float],
              endpoint_margin: float) -> tuple[np.ndarray, np.ndarray]:
    """(K,) openness of each part's joint under ``configuration`` (NaN for a fixed part, a continuous
    joint or an open end not known) and (K,) bool: the open end is not known (endpoint margin below
    ``endpoint_margin``)."""
    g = asset.graph
    openness = np.full(len(scene.names), np.nan)
    unknown = np.zeros(len(scene.names), dtype=bool)
    for k, jn in enumerate(scene.joints):
        if jn is None:
            continue
        j = g.joint(jn)
        if j.type is JointType.CONTINUOUS:
            continue
        dec = scene.endpoints.get(jn)
        if dec is None or dec.margin < endpoint_margin:
            unknown[k] = True
            continue
        q_closed, q_open = dec.q_closed(j), dec.q_open(j)
        span = q_open - q_closed
        openness[k] = (configuration[jn] - q_closed) / span if abs(span) > 1e-12 else 0.0
    return openness, unknown
