"""Does the asset hold the arrangement a command describes? The check after the structured assignment.

The relation term of Eq. structured_assignment is soft: it ranks pairs of parts, and a pair that
breaks the relation only loses energy. When the described arrangement is not on the asset at all
("the right door handle" on a cabinet whose right door has no handle), the best assignment still
picks something: a handle on another door, or another door as the landmark. Executing it acts on a
part the user did not mean. So after the solve, every relation edge whose source executed is checked:

* the landmark's own words pick the parts L = {l : U(t, l) ≥ max U(t, ·) − γ} (its unary term, ties
  kept; the relation may choose among them but not move the landmark off its words), and
* the relation must hold, as a fact of the geometry and the kinematic tree, between the source's part
  and some part of L (``relation_holds``).

When it does not, the source abstains and says which arrangement it could not find, naming what the
words alone would have picked ("I found no handle attached to the right door. Did you mean the right
door or the top drawer handle?"); a landmark that its words name alone is reported on that part.
"""

from __future__ import annotations

import numpy as np

from ..language.graph import Directive, Frame, RelationType
from .scene import Scene, moves_with
from .scores import _REL_AXIS, frame_axes

__all__ = ["relation_holds", "in_line", "lies_between", "landmark_parts", "describe", "plural_noun", "RELATION_WORDS",
           "DIRECTIONAL"]

RELATION_WORDS = {
    RelationType.LEFT_OF: "left of", RelationType.RIGHT_OF: "right of", RelationType.ABOVE: "above",
    RelationType.BELOW: "below", RelationType.IN_FRONT_OF: "in front of", RelationType.BEHIND: "behind",
    RelationType.ATTACHED_TO: "attached to", RelationType.NEXT_TO: "next to", RelationType.BETWEEN: "between",
    RelationType.FAR_FROM: "farthest from", RelationType.MATCHES: "as far as",
    RelationType.DIAGONAL_TO: "diagonal from",
}
"""How a relation reads in a question: "no handle *attached to* the right door" ("attached to" reads
right for "on", "of" and "with" alike)."""

SIDE_MIN_COS = 0.3
"""A directional relation holds when the source's centroid lies within about 70° of the named
direction from the landmark's (cos ≥ this): a drawer 2 mm to the left of the one above it is not
"left of" it."""

MOUNT_GAP = 0.01
"""Largest box gap, as a fraction of the asset's size, at which two parts that are not on one path
to the root still count as mounted on each other (a button on a separate control panel)."""

_ORDINALS = ("first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth", "tenth")
DIRECTIONAL = frozenset({RelationType.LEFT_OF, RelationType.RIGHT_OF, RelationType.ABOVE, RelationType.BELOW,
                          RelationType.IN_FRONT_OF, RelationType.BEHIND})


def _mounted(scene: Scene, k: int, l: int) -> bool:
    """Part k sits on part l: their boxes touch and k's centroid lies inside l's box on two axes."""
    lo, hi = scene.lo, scene.hi
    gap = np.linalg.norm(np.maximum(0.0, np.maximum(lo[k] - hi[l], lo[l] - hi[k])))
    if gap > MOUNT_GAP * scene.size:
        return False
    c = scene.centroids[k]
    inside = (c >= lo[l] - MOUNT_GAP * scene.size) & (c <= hi[l] + MOUNT_GAP * scene.size)
    return int(inside.sum()) >= 2


def _side_cos(scene: Scene, rel: RelationType, frame_obj, frame: Frame, k: int, l: int) -> float:
    """Cosine between the offset from l's centroid to k's and the relation's direction, in the view
    plane: depth does not count for above/below/left/right (a door 29 cm in front of a rack and 7 cm
    lower is below it), height does not count for in front of/behind."""
    axes = frame_axes(frame_obj, frame)
    name, sign = _REL_AXIS[rel]
    drop = axes["up"] if name == "front" else axes["front"]
    delta = scene.centroids[k] - scene.centroids[l]
    delta = delta - (delta @ drop) * drop
    norm = float(np.linalg.norm(delta))
    return float(delta @ (axes[name] * sign)) / norm if norm > 1e-9 else 0.0


def relation_holds(scene: Scene, rel: RelationType, frame_obj, frame: Frame, k: int, l: int) -> bool:
    """Whether source part k stands in ``rel`` to landmark part l, as a fact rather than a score.

    Directional relations hold when k and l do not move with one joint and k's centroid lies
    towards the named side of l's in the view plane (φ₁ of Eq. relation_score without depth, at least ``SIDE_MIN_COS``). ``attached_to`` ("on", "of", "in", "with") holds for a part and
    itself (a component modelled inside its host's mesh), for parts on one path to the root (the
    handle on the drawer, the drawer in the cabinet) and for a part mounted on a static one
    (``_mounted``: a button on a separate control panel; a door's handle moves with the door, so the
    door beside a drawer is not the drawer's handle). "Diagonal from" holds when k lies in neither l's
    row nor its column (``in_line`` both ways). "Next to" and "farthest from" only rank, so they
    always hold; "between" is checked on its two landmarks together (``lies_between``).
    """
    if rel in DIRECTIONAL:  # a drawer's own handle is not below, above or beside it
        return not moves_with(scene)[k, l] and _side_cos(scene, rel, frame_obj, frame, k, l) >= SIDE_MIN_COS
    if rel is RelationType.ATTACHED_TO:  # what sits on a moving part moves with it
        m = scene.movable
        return bool(k == l or scene.lineal[k, l] or (_mounted(scene, k, l) and not m[l])
                    or (_mounted(scene, l, k) and not m[k]))
    if rel is RelationType.DIAGONAL_TO:
        return k != l and not in_line(scene, RelationType.ABOVE, frame_obj, frame, k, l) and \
            not in_line(scene, RelationType.RIGHT_OF, frame_obj, frame, k, l)
    return True


def in_line(scene: Scene, rel: RelationType, frame_obj, frame: Frame, k: int, l: int) -> bool:
    """Whether parts k and l are in one column (above/below, in front/behind) or one row (left/right):
    the centroid of one lies within the other's extent across the relation's direction, in the view
    plane. "The drawers above the left door" are those of its column, not every drawer within the
    70° of ``SIDE_MIN_COS``."""
    axes = frame_axes(frame_obj, frame)
    name, _ = _REL_AXIS[rel]
    across = axes["up"] if name == "right" else axes["right"]
    half = 0.5 * np.abs(scene.hi - scene.lo) @ np.abs(across)
    c = scene.centroids @ across
    return bool(abs(c[k] - c[l]) <= max(half[k], half[l]))


BETWEEN_BAND = (0.1, 0.5)
"""A part lies between two others when, in the view plane, its centroid projects onto the segment
joining theirs at least this far (first value, as a fraction of the segment) from either end, and
lies off the segment by at most the second value times its length."""


def lies_between(scene: Scene, frame_obj, frame: Frame, k: int, a: int, b: int) -> bool:
    """Whether part k stands between parts a and b (``BETWEEN_BAND``), depth ignored."""
    axes = frame_axes(frame_obj, frame)
    plane = np.stack([axes["right"], axes["up"]])
    p, pa, pb = (plane @ scene.centroids[i] for i in (k, a, b))
    seg = pb - pa
    n2 = float(seg @ seg)
    if n2 < 1e-12 or k in (a, b) or moves_with(scene)[k, a] or moves_with(scene)[k, b]:
        return False
    t = float((p - pa) @ seg) / n2
    off = float(np.linalg.norm(p - pa - t * seg)) / np.sqrt(n2)
    end, width = BETWEEN_BAND
    return end <= t <= 1.0 - end and off <= width


def landmark_parts(unary: np.ndarray, gamma: float) -> list[int]:
    """The parts a directive's own words pick: within γ of its best unary score (ties kept)."""
    if len(unary) == 0 or not np.isfinite(unary).any():
        return []
    best = float(np.max(unary))
    return [int(i) for i in np.flatnonzero(unary >= best - max(gamma, 0.0))]


def plural_noun(noun: str) -> str:
    """English plural of a head noun's last word ("door" → "doors", "shelf" → "shelves")."""
    if noun.endswith(("s", "x", "ch", "sh")):
        return noun + "es"
    if noun.endswith("f"):
        return noun[:-1] + "ves"
    if noun.endswith("y") and noun[-2:-1] not in "aeiou":
        return noun[:-1] + "ies"
    return noun + "s"


def describe(d: Directive) -> str:
    """The referring expression of a directive on its own: "the right door", "the second drawer from the top"."""
    words = list(d.modifiers) + list(d.attributes) + [plural_noun(d.head) if d.plural else d.head]
    phrase = " ".join(w for w in words if w)
    if d.ordinal is not None:
        n = d.ordinal.index
        nth = _ORDINALS[n - 1] if 1 <= n <= len(_ORDINALS) else f"{n}th"
        phrase = f"{nth} {phrase} from the {d.ordinal.from_.value}"
    if not d.modifiers and not d.attributes and d.ordinal is None and "_" in d.head:
        return d.head  # a name as the asset's files spell it: "link_0"
    return f"the {phrase}"
