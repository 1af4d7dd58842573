"""Commands that name the whole object: "open the fridge", "close the laptop", "open the microwave halfway".

People open a microwave, not its door. The words name the object, and its body is static, so
grounding on the words alone rejects the command ("the microwave body: it is fixed") or finds no
part ("I could not find the fridge"). Here an open/close directive whose phrase names the object
rather than one of its moving parts is grounded on the object's openings instead: its movable doors,
lids, drawers and flaps. Then the structured margin decides as usual. One opening executes
("open the microwave" opens its door). Several abstain with a question that names them ("Which
door: the left door or the right door?").

The object's name in front of a part's noun is dropped from the semantic query ("the microwave
door" → "door"): otherwise the phrase matches the static body labelled "microwave body" best.

A phrase names the object when it matches one of the object's names (its category and the everyday
names of a dataset category, the asset's name, the labels of its static body parts without
"body"/"base") by cosine similarity ≥
``GroundingConfig.object_match``, matches that name better than it matches any movable part's
anchor, and does not end in the last word of a movable part's anchor ("the fridge door" is a door).
"""

from __future__ import annotations

import re

import numpy as np

from ..asset.model import Asset
from ..encoders.text import TextEncoder
from ..language.graph import GENERIC_HEAD, Action, Direction, Directive
from ..language.lexicon import STATE_ATTRIBUTES
from .scene import Scene, moving_kinds

__all__ = ["OPENING_NOUNS", "CONTROL_NOUNS", "LIFTED_OPEN", "lifted_by_move", "OPENS_TOGETHER", "set_by_a_turn",
           "plain_words", "object_category", "object_names", "opening_parts", "control_parts", "switches_object",
           "names_object", "without_object_words", "means_everything"]

OPENING_NOUNS = frozenset({"door", "drawer", "lid", "flap", "hatch", "cover", "gate", "window", "shutter", "screen"})
"""Last words of the anchor phrases of parts that open and close the object."""

CONTROL_NOUNS = frozenset({"switch", "knob", "button", "dial", "lever", "toggle", "valve", "tap"})
"""Last words of the anchor phrases of parts that switch the object on and off: "turn on the faucet"
turns its switch, "turn the oven on" one of its knobs or buttons (never its door)."""

LIFTED_OPEN = frozenset({"lid", "seat", "cover", "cap", "top", "screen", "display", "monitor"})
"""Parts that are lifted open and lowered shut whatever their path ("lower the lid" of a stapler whose
lid swings back past upright still closes it; "put the lid down" closes a box's flap, whose edge
goes down either way)."""

SET_BY_A_TURN: dict[str, frozenset[str]] = {
    "heat": frozenset(), "burner": frozenset({"oven"}), "flame": frozenset({"oven"}), "gas": frozenset({"oven"}),
    "timer": frozenset({"oven", "microwave"}), "power": frozenset({"microwave"}),
    "temperature": frozenset(), "temp": frozenset(), "thermostat": frozenset(),
}
"""What a turning control sets, said in its place, and the categories where it is said (empty: any):
"turn on the left burner" of a stove is its left knob, "turn the heat down" a knob, "set the timer" of
a microwave one of its knobs, as its "power" is (where no part is named so)."""

SET_BY_A_TURN_CATEGORIES = {"oven": (), "microwave": ()}
"""The categories ``SET_BY_A_TURN`` names, as a table for ``object_category`` ("stove" → "oven")."""


def set_by_a_turn(head: str, asset: Asset, scene: Scene) -> bool:
    """Whether ``head`` names what a turning control sets on this asset ("burner" on a stove, "heat")
    rather than a part: no part's anchor phrase has the word."""
    last = head.split()[-1] if head.split() else ""
    where = SET_BY_A_TURN.get(last)
    if where is None or where and object_category(asset, SET_BY_A_TURN_CATEGORIES) not in where:
        return False
    return not any(last in text.split() for text in scene.anchor_texts)


OPENS_TOGETHER: dict[str, frozenset[str]] = {
    "box": frozenset(), "eyeglasses": frozenset({"leg"}), "trash can": frozenset(),
}
"""Object categories whose openings a person works all at once: "open the box" opens both its flaps,
"fold the glasses" folds both legs (a pair of glasses opens by its legs, so "leg" is one of its
opening nouns). Elsewhere several openings ask which ("open the fridge": which door)."""

SWITCH_VERBS = frozenset({"turn", "switch", "power", "flip", "start", "stop", "light", "ignite"})
"""Verbs that, read as open/close, mean on/off ("turn on", "switch off", "turn the oven on", "start the
dishwasher")."""

EVERYDAY_NAMES = {
    "storage furniture": ("cabinet", "cupboard", "dresser", "wardrobe", "chest of drawers", "nightstand"),
    "kitchen pot": ("pot", "saucepan"), "eyeglasses": ("glasses", "spectacles"),
    "trash can": ("bin", "trash bin", "garbage can", "rubbish bin", "waste bin"),
    "washing machine": ("washer", "machine", "laundry machine"), "refrigerator": ("fridge",), "table": ("desk",),
    "microwave": ("microwave oven",), "oven": ("cooker", "stove"), "faucet": ("tap", "water", "sink"),
    "safe": ("strongbox",),
    "coffee machine": ("coffee maker",), "filing cabinet": ("file cabinet", "cabinet"),
    "cabinet": ("cupboard",), "wardrobe": ("closet",), "nightstand": ("bedside table",),
    "dresser": ("chest of drawers",), "toilet": ("loo",), "laptop": ("notebook", "computer"),
}
"""What people call objects of a category whose dataset name they would not say (PartNet-Mobility's
"StorageFurniture" is a cabinet)."""

_BODY_WORDS = frozenset({"body", "base", "frame", "housing", "main", "part", "shell", "case", "carcass"})


def plain_words(text: str) -> str:
    """Lower-case words of a name or category ("TrashCan" → "trash can", "partnet_7167" → "")."""
    text = re.sub(r"([a-z])([A-Z])", r"\1 \2", str(text))  # "TrashCan" → "Trash Can"
    words = [w for w in re.split(r"[^A-Za-z]+", text.lower()) if w and w not in ("partnet", "procedural", "asset")]
    return " ".join(words)


def object_names(asset: Asset, scene: Scene) -> list[str]:
    """What the object may be called: its category, the asset's name, its static parts' labels minus
    body words ("refrigerator body" → "refrigerator"); empty when nothing names it."""
    key = (asset.meta.get("category"), asset.name)
    cached = scene.extras.get("object_names_of")
    if cached is not None and cached[0] == key:
        return cached[1]
    category = plain_words(asset.meta.get("category") or "")
    found = [category, *EVERYDAY_NAMES.get(category, ()), plain_words(asset.name)]
    for name, movable in zip(scene.names, scene.movable):
        words = plain_words(asset.graph.parts[name].label or "").split()
        if not movable and _BODY_WORDS & set(words):  # "refrigerator body", not "shelf"
            found.append(" ".join(w for w in words if w not in _BODY_WORDS))
    names = list(dict.fromkeys(n for n in found if n))
    scene.extras["object_names_of"] = (key, names)
    return names


def switches_object(d: Directive) -> bool:
    """An on/off order: open/close said with a switching verb ("turn on", "switch the tap off", "shut off
    the water")."""
    if not d.verb:
        return d.asks and d.complement in ("on", "off")  # "is the oven on?"
    verb = d.verb.split()[0]
    if d.complement in ("open", "close", "ajar"):
        return False  # "flip the laptop open", "turn the door closed": a state of the part, not on/off
    return verb in SWITCH_VERBS or (verb == "shut" and d.complement == "off")


def _movable_ending_in(scene: Scene, nouns: frozenset[str]) -> np.ndarray:
    """(K,) bool: movable parts whose anchor phrase's last word is one of ``nouns``."""
    return np.array([bool(m) and t.split()[-1] in nouns if t else False
                     for t, m in zip(scene.anchor_texts, scene.movable)], dtype=bool)


def control_parts(scene: Scene) -> np.ndarray:
    """(K,) bool: movable parts whose anchor phrase ends in a control noun ("knob", "top button")."""
    return _movable_ending_in(scene, CONTROL_NOUNS)


def object_category(asset: Asset, among=None) -> str:
    """The asset's category in plain words, an everyday name mapped to its dataset category ("glasses"
    → "eyeglasses", "TrashCan" → "trash can"). With ``among`` (a table keyed by category), a category
    in it stays itself and an everyday name maps to the first category of the table that it names."""
    category = plain_words(asset.meta.get("category") or "")
    known = EVERYDAY_NAMES if among is None else among
    if category in known:
        return category
    return next((c for c, names in EVERYDAY_NAMES.items() if category in names and c in known), category)


def opening_parts(scene: Scene, extra: frozenset[str] = frozenset()) -> np.ndarray:
    """(K,) bool: movable parts whose anchor phrase ends in an opening noun ("door", "top drawer"), or
    in one of ``extra`` (the category's own, ``OPENS_TOGETHER``)."""
    return _movable_ending_in(scene, OPENING_NOUNS | extra)


def _name_vectors(scene: Scene, names: list[str], encoder: TextEncoder) -> np.ndarray:
    key = ("object_names", encoder.name, tuple(names))
    cached = scene.extras.get("object_names")
    if cached is None or cached[0] != key:
        cached = scene.extras["object_names"] = (key, np.asarray(encoder.encode(names), np.float64))
    return cached[1]


def names_object(phrase: str, query: np.ndarray | None, asset: Asset, scene: Scene, encoder: TextEncoder,
                 threshold: float) -> bool:
    """Whether a phrase (and its unit-norm embedding, encoded here when None) names the whole object
    rather than a moving part."""
    names = object_names(asset, scene)
    if not names or not phrase:
        return False
    words = phrase.split()
    if len(words) > 1 and words[0] in STATE_ATTRIBUTES:  # "the open fridge": the fridge, in that state
        phrase, query = " ".join(words[1:]), None
    if phrase.split()[-1] in moving_kinds(scene):
        return False  # "the fridge door": a door, whatever the embedding says
    q = np.asarray(encoder.encode([phrase])[0] if query is None else query, np.float64)
    to_object = float(np.max(_name_vectors(scene, names, encoder) @ q))
    moving = scene.movable
    to_part = float(np.max(scene.anchors[moving].astype(np.float64) @ q)) if moving.any() else -1.0
    return to_object >= threshold and to_object > to_part


def without_object_words(phrase: str, asset: Asset, scene: Scene, encoder: TextEncoder, threshold: float) -> str:
    """``phrase`` without leading words that name the object: "microwave door" → "door", "fridge door
    handle" → "door handle", "microwave drawer" → "drawer" (which a microwave may not have: then that
    is what grounding says, instead of matching the fixed "microwave body"); otherwise unchanged."""
    words = phrase.split()
    if len(words) > 2 and words[0] in STATE_ATTRIBUTES:  # "open microwave door": the state, then the name
        return f"{words[0]} {without_object_words(' '.join(words[1:]), asset, scene, encoder, threshold)}"
    if len(words) < 2 or phrase in {t for t, m in zip(scene.anchor_texts, scene.movable) if m}:
        return phrase  # "stapler body" is the name of a moving part
    if phrase in object_names(asset, scene):
        return phrase  # "microwave oven" names the object itself
    for j in range(len(words) - 1, 0, -1):
        prefix = " ".join(words[:j])
        if names_object(prefix, None, asset, scene, encoder, threshold):
            return " ".join(words[j:])
    return phrase


_EVERYTHING_WORDS = frozenset({"everything", "all", "every", "each", "anything", "whole", "entire", "whatever",
                               "something", "what"})
"""Words of a plural without a noun that take in every part ("what" and "something" of a question:
"what is open?", "is something open?")."""


def means_everything(d: Directive) -> bool:
    """ "close everything", "open all of it": a plural without a noun, antecedent or qualifier."""
    return d.plural and d.head == GENERIC_HEAD and d.refers_to is None and not d.modifiers and \
        d.ordinal is None and bool(_EVERYTHING_WORDS & set(d.text.lower().split()))


def lifted_by_move(d: Directive, anchor: str) -> bool:
    """Whether ``d`` moves a lifted-open part (:data:`LIFTED_OPEN`) up or down with a plain motion verb
    ("put the lid down", "push the screen down", "bring the seat up"): it opens (up) or closes (down)
    it, as "raise" and "lower" do, whichever way its geometry goes."""
    words = anchor.split()
    return d.action is Action.MOVE and d.direction in (Direction.UP, Direction.DOWN) and bool(words) \
        and words[-1] in LIFTED_OPEN
