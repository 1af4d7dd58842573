"""Building blocks of the command dataset: object views, referring expressions, surface templates.

An ``ObjectView`` is what the generator knows about an asset as ground truth, independently of the
grounder: every part's noun and unique spatial name, its joint and the joint's closed/open endpoints,
and its box and centroid at rest in the base frame. Referring expressions (``RefExpr``) carry the text
and the structured fields the parser should recover (head, canonical modifiers, ordinal, frame) beside
the part they denote; relations between parts are decided from the geometry here, never from the
grounding scores.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np

from ..asset.graph import JointType
from ..language.graph import RelationType

__all__ = [
    "ABSENT_NOUNS",
    "RELATION_WORDS",
    "VERBS",
    "ObjectView",
    "PartView",
    "RefExpr",
    "geometric_labels",
    "label_structure",
    "view_from_asset",
]

SIDE_CANON = {"left": "left", "right": "right", "top": "top", "bottom": "bottom", "middle": "middle",
              "center": "middle", "centre": "middle", "upper": "top", "lower": "bottom", "front": "front",
              "back": "back", "inner": "inner", "outer": "outer"}
"""Label words that are spatial modifiers, to their canonical form (as the parser's lexicon has them)."""

ORDINAL_WORDS = ("first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth", "tenth")

OPENABLE_NOUNS = frozenset({"door", "drawer", "lid", "seat", "rack", "flap", "hatch", "cover", "tray"})
TURNABLE_NOUNS = frozenset({"knob", "dial", "wheel", "lens", "switch", "handle", "lever"})
PRESSABLE_NOUNS = frozenset({"button", "key"})

ABSENT_NOUNS = ("lid", "drawer", "door", "knob", "button", "shelf", "lever", "pedal", "wheel", "dial",
                "rack", "seat", "tray", "faucet", "zipper", "hinge", "antenna", "keyboard", "fan")
"""Nouns used for absent-referent commands, each only on objects with no part of that noun or a
near-synonym (``_SYNONYMS``)."""

_SYNONYMS = {"lid": {"lid", "cover", "seat", "top"}, "door": {"door", "hatch", "flap", "gate"},
             "drawer": {"drawer", "tray", "rack"}, "tray": {"tray", "drawer", "rack"},
             "rack": {"rack", "tray", "drawer", "shelf"}, "knob": {"knob", "dial", "switch", "wheel"},
             "dial": {"dial", "knob", "wheel"}, "wheel": {"wheel", "knob", "dial"},
             "button": {"button", "key", "switch"}, "seat": {"seat", "lid"}, "shelf": {"shelf", "rack"},
             "lever": {"lever", "handle", "switch"}, "faucet": {"faucet", "switch", "spout"},
             "keyboard": {"keyboard", "key", "button"}}

VERBS = {
    ("open", "revolute"): [("open", None, "{v} {re}"), ("swing open", None, "swing open {re}"),
                           ("pull open", None, "pull open {re}"), ("open up", None, "open up {re}")],
    ("open", "prismatic"): [("open", None, "{v} {re}"), ("pull out", "out", "pull out {re}"),
                            ("pull out", "out", "pull {re} out"), ("slide out", "out", "slide out {re}")],
    ("open", "lid"): [("open", None, "{v} {re}"), ("lift", "up", "lift {re}"), ("raise", "up", "raise {re}")],
    ("close", "revolute"): [("close", None, "{v} {re}"), ("shut", None, "shut {re}"),
                            ("swing shut", None, "swing {re} shut")],
    ("close", "prismatic"): [("close", None, "{v} {re}"), ("push in", "in", "push in {re}"),
                             ("push in", "in", "push {re} in"), ("shut", None, "shut {re}")],
    ("close", "lid"): [("close", None, "{v} {re}"), ("shut", None, "shut {re}"), ("lower", "down", "lower {re}")],
    ("turn", "any"): [("turn", None, "{v} {re}"), ("rotate", None, "rotate {re}"), ("twist", None, "twist {re}")],
    ("press", "any"): [("press", None, "{v} {re}"), ("push", None, "push {re}")],
}
"""(action, joint class) → [(verb as written, direction it implies, clause pattern)]; the first entry is
the canonical phrasing, the others paraphrases. ``{re}`` is the referring expression with its determiner."""

RELATION_WORDS = {
    RelationType.BELOW: ["below", "under", "beneath"],
    RelationType.ABOVE: ["above", "over"],
    RelationType.LEFT_OF: ["to the left of", "left of"],
    RelationType.RIGHT_OF: ["to the right of", "right of"],
    RelationType.NEXT_TO: ["next to", "beside"],
    RelationType.ATTACHED_TO: ["on", "attached to"],
}
"""Relation → phrases (first canonical)."""

POLITE = ["please {c}", "could you {c}?", "can you {c}?", "{c}, please", "i'd like you to {c}"]


@dataclass
class PartView:
    """Ground truth about one part."""

    name: str
    """Part (link) name."""
    noun: str
    """Bare noun ("door", "drawer", "knob", "handle", "body")."""
    label: str | None
    """Unique spatial name among the object's parts ("left door", "second drawer from the top"), or None."""
    joint: str | None
    """Driving joint, None for static parts."""
    jtype: JointType | None
    """Type of the driving joint."""
    unit: str | None
    """"rad" or "m" (None for static parts)."""
    q0: float
    q1: float
    """The two observed joint coordinates."""
    q_closed: float | None
    """Closed endpoint for joints with an open/closed reading, else None."""
    q_open: float | None
    """Open endpoint for joints with an open/closed reading, else None."""
    lower: float | None
    upper: float | None
    """Supported interval (None for continuous joints)."""
    centroid: np.ndarray
    """(3,) vertex centroid at rest, base frame, metres."""
    lo: np.ndarray
    hi: np.ndarray
    """(3,) box corners at rest."""
    parent: str | None = None
    """Part this one is rigidly mounted on (a handle's door), None when none."""
    rest: float = 0.0
    """Joint value at rest (0 clamped into the supported interval): where a command without a state
    starts."""
    own_joint: bool = True
    """False when the driving joint belongs to a parent part (handles)."""

    @property
    def movable(self) -> bool:
        return self.joint is not None

    @property
    def openable(self) -> bool:
        return self.q_closed is not None and self.jtype in (JointType.REVOLUTE, JointType.PRISMATIC)

    def contains(self, q: float) -> bool:
        if self.jtype is JointType.CONTINUOUS:
            return True
        return self.lower - 1e-9 <= q <= self.upper + 1e-9


@dataclass
class ObjectView:
    """Ground-truth view of an asset for command generation."""

    spec: str
    """How to load the asset (``load_asset`` argument or ``partnet:<id>``)."""
    category: str
    """Category word used in possessives ("cabinet", "washing machine")."""
    parts: dict[str, PartView]
    right: np.ndarray
    """(3,) the viewer's right in the base frame."""
    up: np.ndarray
    front: np.ndarray
    size: float
    """Diagonal of the asset's box at rest (m)."""

    def by_noun(self, noun: str) -> list[PartView]:
        return [p for p in self.parts.values() if p.noun == noun]

    def by_label(self, label: str) -> PartView | None:
        for p in self.parts.values():
            if p.label == label:
                return p
        return None

    def nouns(self) -> set[str]:
        return {p.noun for p in self.parts.values()}

    def absent_nouns(self) -> list[str]:
        present = self.nouns()
        out = []
        for n in ABSENT_NOUNS:
            if not (_SYNONYMS.get(n, {n}) | {n}) & present:
                out.append(n)
        return out


@dataclass
class RefExpr:
    """A referring expression with the fields the parser should recover and the part it denotes."""

    text: str
    """As written, with its determiner ("the left door", "its right door")."""
    head: str
    modifiers: list[str] = field(default_factory=list)
    superlative: bool = False
    ordinal: tuple[int, str, bool] | None = None
    """(index, counted-from side, explicit)."""
    attributes: list[str] = field(default_factory=list)
    """Non-spatial words before the noun ("flush" in "the flush lever")."""
    frame: str = "camera"
    owner: str | None = None
    part: str | None = None
    """Ground-truth part, None for an absent referent or an ambiguous expression."""
    candidates: list[str] = field(default_factory=list)
    """Parts the expression fits (one for a resolvable expression; several when ambiguous)."""
    relations: list[tuple[RelationType, RefExpr]] = field(default_factory=list)
    """Landmarks this expression is constrained by, in textual order."""
    tags: set[str] = field(default_factory=set)


# ----------------------------------------------------------------------------- labels
def label_structure(label: str) -> tuple[str, list[str], tuple[int, str, bool] | None] | None:
    """(head, canonical modifiers, ordinal) of a spatial name, or None for forms the dataset skips
    (grid names with two ordinals, owner forms "handle of the ...")."""
    words = label.lower().split()
    if " of the " in f" {label} " or " row " in f" {label} " or " column " in f" {label} ":
        return None
    ordinal = None
    if "from" in words:
        i = words.index("from")
        if i + 2 >= len(words) + 0 or words[i + 1] != "the" or words[i + 2] not in SIDE_CANON:
            return None
        side = SIDE_CANON[words[i + 2]]
        words = words[:i]
        if not words or words[0] not in ORDINAL_WORDS:
            return None
        ordinal = (ORDINAL_WORDS.index(words[0]) + 1, side, True)
        words = words[1:]
    mods = [SIDE_CANON[w] for w in words if w in SIDE_CANON]
    head = " ".join(w for w in words if w not in SIDE_CANON)
    if not head:
        return None
    return head, mods, ordinal


def _swap_lr(text: str) -> str:
    return re.sub(r"\b(left|right)\b", lambda m: "right" if m.group(1) == "left" else "left", text)


def geometric_labels(view_parts: list[PartView], right: np.ndarray, up: np.ndarray) -> dict[str, str]:
    """Spatial names from geometry for parts that come with nouns only (PartNet-Mobility).

    Parts of one noun are clustered into rows (by height) and columns (by the viewer's right); when
    every part gets its own cell the names follow the procedural convention ("top drawer", "left door",
    "second drawer from the top", "top left drawer"); otherwise the group stays unnamed.
    """
    from ._assembly import compose_label

    out: dict[str, str] = {}
    groups: dict[str, list[PartView]] = {}
    for p in view_parts:
        groups.setdefault(p.noun, []).append(p)
    for noun, ps in groups.items():
        if len(ps) == 1:
            out[ps[0].name] = noun
            continue
        ext = np.array([p.hi - p.lo for p in ps])
        c = np.array([p.centroid for p in ps])
        rows = _clusters(-(c @ up), 0.35 * float(np.median(np.abs(ext @ up))))
        cols = _clusters(c @ right, 0.35 * float(np.median(np.abs(ext @ right))))
        n_rows, n_cols = max(rows) + 1, max(cols) + 1
        cells = set(zip(rows, cols))
        if len(cells) != len(ps) or n_rows * n_cols != len(ps):
            continue
        for p, r, k in zip(ps, rows, cols):
            out[p.name] = compose_label(noun, r, n_rows, k, n_cols)
    return out


def _clusters(x: np.ndarray, tol: float) -> list[int]:
    """1-D clusters in ascending order of ``x``: a new cluster where consecutive values differ by > tol."""
    order = np.argsort(x, kind="stable")
    ids = np.zeros(len(x), dtype=int)
    cur = 0
    for a, b in zip(order[:-1], order[1:]):
        if x[b] - x[a] > max(tol, 1e-4):
            cur += 1
        ids[b] = cur
    return [int(i) for i in ids]


_PARTNET_CATEGORY = {"StorageFurniture": "cabinet", "Refrigerator": "fridge", "TrashCan": "trash can",
                     "KitchenPot": "pot", "Eyeglasses": "glasses", "Table": "table"}


def view_from_asset(asset, spec: str) -> ObjectView:
    """The ground-truth view of a loaded asset.

    Procedural assets bring their authored labels, nouns and open states (``asset.meta``); other
    assets (PartNet-Mobility) use their part labels as nouns, names from ``geometric_labels`` and the
    convention that the closed endpoint is the supported limit nearest the rest value 0.
    """
    g = asset.graph
    meta = asset.meta or {}
    rest = g.rest_configuration()
    posed = g.posed_vertices(rest)
    frame = g.frame
    procedural = bool(meta.get("procedural"))
    nouns = meta.get("nouns", {}) if procedural else {}
    labels = meta.get("labels", {}) if procedural else {}
    open_state = meta.get("open_state", {}) if procedural else {}
    parts: dict[str, PartView] = {}
    for name, part in g.parts.items():
        if not part.has_geometry:
            continue
        v = posed[name]
        j = g.driving_joint(name)
        noun = nouns.get(name) if procedural else _partnet_noun(part.label)
        if noun is None:
            continue
        qc = qo = None
        if j is not None and j.type is not JointType.CONTINUOUS:
            if procedural:
                if j.name in open_state:
                    qo, qc = (j.q1, j.q0) if open_state[j.name] == 1 else (j.q0, j.q1)
            elif noun in OPENABLE_NOUNS:
                # doors, drawers and lids rest closed; folding parts (knife blades, glasses legs) often
                # rest open, so they get no open/closed reading here
                a, b = j.q0, j.q1
                qc, qo = (a, b) if abs(a) <= abs(b) else (b, a)
        parent = None
        jp = g.parent_joint(name)
        if jp is not None and jp.type is JointType.FIXED and j is not None:
            parent = jp.parent
        parts[name] = PartView(
            name=name, noun=noun, label=labels.get(name) if procedural else None,
            joint=None if j is None else j.name, jtype=None if j is None else j.type,
            unit=None if j is None else j.unit, q0=0.0 if j is None else float(j.q0),
            q1=0.0 if j is None else float(j.q1), q_closed=qc, q_open=qo,
            lower=None if j is None else j.lower, upper=None if j is None else j.upper,
            centroid=v.mean(0), lo=v.min(0), hi=v.max(0), parent=parent,
            own_joint=j is not None and j.child == name, rest=0.0 if j is None else float(rest[j.name]))
    if not procedural:
        names = geometric_labels([p for p in parts.values() if p.movable], frame.viewer_right, frame.up)
        for n, lab in names.items():
            parts[n].label = lab
    allv = np.concatenate([np.stack([p.lo, p.hi]) for p in parts.values()]) if parts else np.zeros((2, 3))
    size = float(np.linalg.norm(allv.max(0) - allv.min(0))) or 1.0
    if procedural:
        category = str(meta.get("category", "object")).replace("_", " ")
    else:
        cat = str(meta.get("category") or "object")
        category = _PARTNET_CATEGORY.get(cat, cat.lower())
    return ObjectView(spec=spec, category=category, parts=parts, right=np.asarray(frame.viewer_right, float),
                      up=np.asarray(frame.up, float), front=np.asarray(frame.front, float), size=size)


def _partnet_noun(label: str | None) -> str | None:
    if not label:
        return None
    words = label.lower().split()
    if words[-1] == "body" or words[-1] == "base":
        return "body"
    return words[-1]


# ----------------------------------------------------------------------------- expressions
def label_expr(p: PartView) -> RefExpr | None:
    """The canonical expression "the <label>" of a part with a usable spatial name."""
    if p.label is None:
        return None
    st = label_structure(p.label)
    if st is None:
        return None
    head, mods, ordinal = st
    attrs = []
    words = head.split()
    if len(words) > 1 and words[-1] == p.noun:
        head, attrs = p.noun, words[:-1]
    return RefExpr(text=f"the {p.label}", head=head, modifiers=mods, ordinal=ordinal, part=p.name,
                   candidates=[p.name], attributes=attrs)


def paraphrase_expr(view: ObjectView, p: PartView, rng: np.random.Generator) -> RefExpr | None:
    """A different surface form of the part's name with the same meaning, or None when it has none."""
    base = label_expr(p)
    if base is None:
        return None
    head, mods = base.head, base.modifiers
    options = []
    words = p.label.split()
    if any(w in ("top", "bottom") for w in words) and base.ordinal is None:
        options.append(("upper_lower", " ".join({"top": "upper", "bottom": "lower"}.get(w, w) for w in words)))
    if any(w in ("left", "right") for w in words) and base.ordinal is None:
        options.append(("hand", " ".join(f"{w}-hand" if w in ("left", "right") else w for w in words)))
    if len(mods) == 1 and base.ordinal is None and mods[0] in ("left", "right", "top", "bottom"):
        prep = "on" if mods[0] in ("left", "right") else "at"
        options.append(("postpos", f"{head} {prep} the {mods[0]}"))
        sib = view.by_noun(p.noun)
        if len(sib) >= 2:
            options.append(("superlative", f"{mods[0]}most {head}"))
    if "middle" in words or "center" in words:
        options.append(("centre", " ".join("centre" if w in ("middle", "center") else w for w in words)))
    if not options:
        return None
    tag, text = options[int(rng.integers(len(options)))]
    out = RefExpr(text=f"the {text}", head=head, modifiers=list(mods), ordinal=base.ordinal, part=p.name,
                  candidates=[p.name], tags={"paraphrase", f"para_{tag}"}, attributes=list(base.attributes))
    out.superlative = tag == "superlative"
    return out


def ordinal_expr(view: ObjectView, p: PartView, rng: np.random.Generator) -> RefExpr | None:
    """"the second drawer from the top" for a part in a single row or column of ≥ 3 siblings."""
    sib = [s for s in view.by_noun(p.noun) if s.label is not None]
    if len(sib) < 3 or p.label is None:
        return None
    c = np.array([s.centroid for s in sib])
    ext = np.array([s.hi - s.lo for s in sib])
    for axis, ends in ((view.up, ("top", "bottom")), (view.right, ("left", "right"))):
        proj = c @ axis
        other = view.right if axis is view.up else view.up
        spread_other = float(np.ptp(c @ other))
        if spread_other > 0.3 * float(np.median(np.abs(ext @ other))):
            continue  # not a single row/column
        order = np.argsort(-proj if ends[0] == "top" else proj, kind="stable")
        gaps = np.diff(np.sort(proj))
        if gaps.size and gaps.min() < 0.3 * float(np.median(np.abs(ext @ axis))):
            continue
        idx = [sib[i].name for i in order].index(p.name)
        n = len(sib)
        if rng.random() < 0.5:
            k, side = idx + 1, ends[0]
        else:
            k, side = n - idx, ends[1]
        text = f"the {ORDINAL_WORDS[k - 1]} {p.noun} from the {side}"
        return RefExpr(text=text, head=p.noun, ordinal=(k, side, True), part=p.name, candidates=[p.name],
                       tags={"ordinal"} | ({"ordinal_long"} if n >= 4 else set()))
    return None


def frame_expr(view: ObjectView, p: PartView, rng: np.random.Generator) -> RefExpr | None:
    """The part named in the object's frame ("its left door" for the viewer's right door) or the user's
    ("the door on my left")."""
    base = label_expr(p)
    if base is None or not any(m in ("left", "right") for m in base.modifiers + ([base.ordinal[1]] if base.ordinal else [])):
        return None
    if rng.random() < 0.65:
        mirrored = _swap_lr(p.label)
        poss = "its" if rng.random() < 0.5 else f"the {view.category}'s"
        st = label_structure(mirrored)
        if st is None:
            return None
        _, mods, ordinal = st
        owner = None if poss == "its" else view.category
        return RefExpr(text=f"{poss} {mirrored}", head=base.head, modifiers=mods, ordinal=ordinal, frame="object",
                       owner=owner, part=p.name, candidates=[p.name], tags={"object_frame"},
                       attributes=list(base.attributes))
    if len(base.modifiers) != 1 or base.ordinal is not None:
        return None
    side = base.modifiers[0]
    words = " ".join(base.attributes + [base.head])
    return RefExpr(text=f"the {words} on my {side}", head=base.head, modifiers=[side], frame="user",
                   part=p.name, candidates=[p.name], tags={"user_frame"}, attributes=list(base.attributes))


# ----------------------------------------------------------------------------- relations
_DIR = {RelationType.ABOVE: ("up", 1.0), RelationType.BELOW: ("up", -1.0),
        RelationType.LEFT_OF: ("right", -1.0), RelationType.RIGHT_OF: ("right", 1.0)}


def relation_target(view: ObjectView, noun: str, rel: RelationType, landmark: PartView,
                    exclude: set[str] = frozenset()) -> tuple[PartView | None, bool]:
    """The part of ``noun`` that stands in ``rel`` to ``landmark``, decided from the boxes at rest.

    Directional relations: among the candidates lying beyond the landmark along the direction (their
    near face past the landmark's far face, less 30% of their own extent), the one nearest the landmark
    by centroid, when the next is at least 1.3 times as far. ``next_to``: the one candidate touching the
    landmark (box gap ≤ 2% of the object's size) — none when two touch it, as in the middle of a row
    or in a grid — or, when none touches, the nearest by gap with the 1.3 rule. ``attached_to``: the candidate mounted on the landmark. Returns
    (part or None when no unique answer, whether other candidates also lay in the direction).
    """
    cands = [p for p in view.by_noun(noun) if p.name != landmark.name and p.name not in exclude
             and p.label is not None]
    if not cands:
        return None, False
    if rel is RelationType.ATTACHED_TO:
        on = [p for p in cands if p.parent == landmark.name]
        return (on[0], False) if len(on) == 1 else (None, False)
    if rel in _DIR:
        name, sign = _DIR[rel]
        u = (view.up if name == "up" else view.right) * sign
        beyond = []
        for p in cands:
            near = min(p.lo @ u, p.hi @ u)
            far_l = max(landmark.lo @ u, landmark.hi @ u)
            ext = abs((p.hi - p.lo) @ u)
            if near >= far_l - 0.3 * ext:
                beyond.append(p)
        pool = beyond
        dist = [float(np.linalg.norm(p.centroid - landmark.centroid)) for p in pool]
    elif rel is RelationType.NEXT_TO:
        gaps = [float(np.linalg.norm(np.maximum(0, np.maximum(p.lo - landmark.hi, landmark.lo - p.hi)))) for p in cands]
        touching = [p for p, g in zip(cands, gaps) if g <= 0.02 * view.size]
        if len(touching) > 1:
            return None, True  # two neighbours (a row's middle, a grid): "next to" names neither
        if touching:
            return touching[0], len(cands) > 1
        pool = cands
        dist = [g + 0.25 * float(np.linalg.norm(p.centroid - landmark.centroid)) for p, g in zip(cands, gaps)]
    else:
        return None, False
    if not pool:
        return None, False
    order = np.argsort(dist, kind="stable")
    if len(pool) > 1 and dist[order[1]] < 1.3 * dist[order[0]] + 1e-6:
        return None, len(pool) > 1
    return pool[int(order[0])], len(pool) > 1


def between_target(view: ObjectView, noun: str, a: PartView, b: PartView) -> PartView | None:
    """The candidate whose centroid projects strictly between two landmarks and lies nearest their
    segment, when unique."""
    seg = b.centroid - a.centroid
    length = float(np.linalg.norm(seg))
    if length < 1e-6:
        return None
    u = seg / length
    inside = []
    for p in view.by_noun(noun):
        if p.name in (a.name, b.name) or p.label is None:
            continue
        t = float((p.centroid - a.centroid) @ u)
        if 0.15 * length < t < 0.85 * length:
            off = float(np.linalg.norm(p.centroid - a.centroid - t * u))
            inside.append((off, p))
    if len(inside) != 1:
        return None
    return inside[0][1]


def degrees(x: float) -> float:
    return math.degrees(x)
