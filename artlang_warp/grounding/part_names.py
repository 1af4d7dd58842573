"""What people call a part that its label names otherwise: a laptop's "lid" is its screen, a pair of
glasses' "leg" is an arm, a faucet's "switch" is its handle.

The text encoder scores "screen" against "lid" at cosine 0.3: no better than against "dial". So
"open the laptop screen" found nothing on a laptop whose lid is labelled "lid". For the object
categories below, a query whose last word is an everyday name of a part kind the asset has (and no
part of the asset is itself named by that word) is grounded as that part kind: "screen" → "lid".
The table is per category because the words are: a "screen" is not a lid on a microwave.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..asset.model import Asset
from ..language.graph import GENERIC_HEAD, DirectiveGraph
from ..language.lexicon import COMPONENT_NOUNS
from .scene import Scene, moving_kinds
from .whole import EVERYDAY_NAMES, object_category, object_names

__all__ = ["EVERYDAY_PART_NAMES", "ANY_CATEGORY_NAMES", "IMPLIED_SIZE", "REGION_NOUNS", "as_part_kind", "named_link",
           "without_unknown_compounds", "implied_attributes", "regions_as_parts", "named_by_a_modifier"]

EVERYDAY_PART_NAMES: dict[str, dict[str, tuple[str, ...]]] = {
    "laptop": {"lid": ("screen", "display", "monitor", "lcd")},
    "eyeglasses": {"leg": ("arm", "temple", "earpiece")},
    "faucet": {"switch": ("handle", "lever", "tap", "valve")},
    "kitchen pot": {"lid": ("cover", "top")},
    "trash can": {"lid": ("cover", "top", "flap")},
    "box": {"lid": ("cover", "top", "flap")},
    "toilet": {"lid": ("cover",)},
    "stapler": {"lid": ("top", "arm", "head")},
    "washing machine": {"door": ("hatch", "porthole", "window")},
    "camera": {"lens": ("zoom", "zoom ring", "focus ring"), "button": ("shutter", "shutter release", "trigger")},
    "refrigerator": {"drawer": ("freezer", "freezer drawer", "crisper"), "door": ("freezer", "freezer door")},
}
"""Category → part kind (the last word of its anchor phrase) → what people call it."""

ANY_CATEGORY_NAMES: dict[str, tuple[str, ...]] = {"knob": ("dial",), "dial": ("knob",)}
"""Names of a part kind on every object (after its category's own table): an oven's or microwave's
knob is its "dial", a safe's dial its "knob"."""


IMPLIED_SIZE: dict[str, dict[str, str]] = {"refrigerator": {"freezer": "smaller"}}
"""Category → everyday name → the size word it implies where no part bears the name: a fridge's
freezer is its smaller compartment (the top or bottom third, the narrow side of a side-by-side), so
"open the freezer" on a fridge with a large and a small door opens the small one; doors alike still ask."""


_IMPLYING = frozenset(name for table in IMPLIED_SIZE.values() for name in table)


def implied_attributes(words: list[str], asset: Asset, scene: Scene) -> list[str]:
    """Size words an everyday part name implies on this asset (``IMPLIED_SIZE``), for the name's words
    ``words`` (the head noun's)."""
    if not any(w in _IMPLYING for w in words):
        return []
    table = IMPLIED_SIZE.get(object_category(asset, IMPLIED_SIZE), {})
    named = {w for t in scene.anchor_texts for w in t.split()}
    return [size for name, size in table.items() if name in words and name not in named]


_OBJECT_WORDS = frozenset(w for c, names in EVERYDAY_NAMES.items() for n in (c, *names) for w in n.split()) | frozenset(
    w for c in EVERYDAY_PART_NAMES for w in c.split()) | frozenset(
    "microwave oven fridge dishwasher washer dryer cabinet cupboard closet wardrobe dresser desk "
    "table laptop safe box bin toilet stove".split())
"""Words that name objects: "the microwave door" on a nightstand names another object's door and is
left for grounding to reject, not reduced to "door"."""


def as_part_kind(phrase: str, asset: Asset, scene: Scene) -> str:
    """``phrase`` with an everyday part name replaced by the part kind it means on this asset
    ("screen" → "lid" on a laptop, "the left arm" of glasses → "left leg"); otherwise unchanged."""
    if not phrase:
        return phrase
    table = EVERYDAY_PART_NAMES.get(object_category(asset, EVERYDAY_PART_NAMES), {})
    named = {w for t in scene.anchor_texts for w in t.split()}
    for kind, names in [*table.items(), *ANY_CATEGORY_NAMES.items()]:
        if kind not in moving_kinds(scene):
            continue
        for name in sorted(names, key=len, reverse=True):
            if (phrase == name or phrase.endswith(" " + name)) and not set(name.split()) <= named:
                return phrase[: len(phrase) - len(name)] + kind
    return phrase


def without_unknown_compounds(phrase: str, head: str, scene: Scene) -> str:
    """``phrase`` without the leading words of a compound head that no part's name has, when its last
    word names a kind of moving part: "the detergent drawer" of a washer whose one drawer is labelled
    "drawer" is that drawer (the word cannot tell its parts apart, it only lowers every score below
    the null node's). Attributes ("glass") stay for the field; a word some part's name has
    ("freezer" with a "freezer door") or that names an object (``_OBJECT_WORDS``) stays."""
    words, heads = phrase.split(), head.split()
    if len(heads) < 2 or len(words) < len(heads) or words[-len(heads):] != heads:
        return phrase
    if heads[-1] not in moving_kinds(scene):
        return phrase
    known = {w for t in scene.anchor_texts for w in t.split()} | _OBJECT_WORDS
    kept = [w for w in heads[:-1] if w in known]
    return " ".join([*words[: len(words) - len(heads)], *kept, heads[-1]])



REGION_NOUNS = frozenset({"compartment", "section", "side", "half", "chamber", "bay", "area", "portion",
                          "cavity", "space", "zone", "storage"})
"""Nouns that name a region of the object, not a part: "open the bottom compartment" opens the part
that closes it, the bottom one; "the freezer section" is the freezer."""


def regions_as_parts(graph: DirectiveGraph, asset: Asset, scene: Scene) -> DirectiveGraph:
    """``graph`` with each head that ends in a region noun no part's name has (``REGION_NOUNS``) read as
    the part that closes the region: "the freezer compartment" → "freezer", "the bottom section" →
    the bottom part (``GENERIC_HEAD``: placed by its words among the parts that can do the action),
    "both compartments" → both parts, "the compartment" alone → the object ("open the compartment" of a
    microwave opens its door). Words before the region noun stay where a part, the object or an
    everyday part name of its category has them ("drawer", "microwave", "freezer"), else go ("the
    cooking chamber"). Directives keep their text."""
    if not any(d.head.split()[-1:] and d.head.split()[-1] in REGION_NOUNS for d in graph.directives):
        return graph
    named = {w for t in scene.anchor_texts for w in t.split()}
    objects = object_names(asset, scene)
    table = EVERYDAY_PART_NAMES.get(object_category(asset, EVERYDAY_PART_NAMES), {})
    known = named | _OBJECT_WORDS | {w for n in objects for w in n.split()} | {
        w for names in table.values() for n in names for w in n.split()}
    out = []
    for d in graph.directives:
        words = d.head.split()
        if words and words[-1] in REGION_NOUNS and words[-1] not in named:
            kept = [w for w in words[:-1] if w in known and w not in REGION_NOUNS]
            alone = not (kept or d.modifiers or d.ordinal or d.attributes or d.owner or d.plural)
            head = " ".join(kept) or (objects[0] if alone and objects else GENERIC_HEAD)
            d = replace(d, head=head, modifiers=[m for m in d.modifiers if m != words[-1]])
        out.append(d)
    return replace(graph, directives=out) if out != graph.directives else graph


PIECE_NOUNS = frozenset({"front", "face", "panel", "edge", "surface", "frame", "glass", "window", "corner", "rim",
                         "top", "bottom", "end", "lip", "border", "part", "piece", "cover", "plate"})
"""Nouns that name a piece of a part, and so the part itself: "the drawer front", "the door panel"."""


def named_by_a_modifier(texts: list[str], scene: Scene) -> list[tuple[int, str, np.ndarray]]:
    """Queries whose last word names another kind of thing than the word before it, a kind of moving
    part on the asset: "the door button" (of a microwave with or without buttons), "the oven light",
    "the door release". Per such query: (its index, that last word, (K,) bool of the parts whose kind
    the earlier word names). Those parts are what the thing is on, not the thing: their score is
    capped at the last word's own (``build_nodes``), so "push the door button" asks which button, or
    finds none, rather than pushing the door. Components ("door handle", a handle in the door's mesh),
    pieces ("the drawer front", ``PIECE_NOUNS``) and regions are the part itself, or are left to
    ``scores._with_components`` and ``regions_as_parts``."""
    kinds = moving_kinds(scene)
    out = []
    for i, text in enumerate(texts):
        words = text.split()
        if len(words) < 2 or words[-1] in COMPONENT_NOUNS | PIECE_NOUNS | REGION_NOUNS or words[-1] in words[:-1]:
            continue
        hosts = (set(words[:-1]) & kinds) - {words[-1]}
        if hosts:
            mask = np.array([bool(t) and t.split()[-1] in hosts for t in scene.anchor_texts], dtype=bool)
            out.append((i, words[-1], mask))
    return out


def named_link(head: str, asset: Asset, scene: Scene) -> int | None:
    """The scene index of the part a word of ``head`` names as the asset's own files do: a link name
    ("open link_1", "the link_2 drawer") or the name of the joint that moves it ("set joint_0 to 30
    degrees"), compared without case. Only names joined by underscores or with digits count, so a
    plain word ("door") stays a description."""
    words = [w for w in head.split() if "_" in w or any(c.isdigit() for c in w)]
    if not words:
        return None
    by_name = {n.lower(): o for o, n in enumerate(scene.names)}
    for w in words:
        if w in by_name:
            return by_name[w]
        for j in asset.graph.movable_joints:
            if j.name.lower() == w and j.child in scene.names:
                return scene.names.index(j.child)
    return None
