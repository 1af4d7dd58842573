"""One node per directive: its unary terms over the scene's parts (Sec. "Directive Graph and Structured
Grounding"): U(i, k) = λ_sem s_sem + λ_sp s_sp + λ_act s_act and the null score ν_i (Eq. null_score)."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Mapping

import numpy as np

from ..asset.model import Asset
from ..config import DEFAULT_ACTUATION, GroundingConfig
from ..encoders.text import TextEncoder
from ..language.graph import Action, Directive, DirectiveGraph, Frame, MagnitudeType, RelationType
from ..language.lexicon import VERBS
from ..language.amounts import TEMPERATURE_UNITS
from .arrangement import plural_noun
from .part_names import as_part_kind, implied_attributes, named_by_a_modifier, named_link, without_unknown_compounds
from .scene import Scene, carries
from .scores import SIZE_WORDS, action_scores, frame_axes, null_score, ordinal_beyond, semantic_scores, spatial_scores
from .states import in_state, not_there, state_word
from .whole import (OPENS_TOGETHER, control_parts, names_object, object_category, opening_parts, switches_object,
                    set_by_a_turn, without_object_words)

__all__ = ["Node", "build_nodes", "root_of", "apart_pairs", "bare_pronoun", "on_the_object"]


@dataclass
class Node:
    """Scores of one directive over the scene's parts."""

    d: Directive
    sem: np.ndarray
    sp: np.ndarray
    act: np.ndarray
    act_reasons: list
    sense: np.ndarray
    null: float
    cfg: GroundingConfig
    whole: bool = False
    """A landmark that names the whole object ("the handle on the fridge"): everything is on it."""
    state: str | None = None
    """The state word of the phrase ("open" in "the open door"), when it has one (``states``)."""
    state_ok: np.ndarray | None = None
    """(K,) bool with ``state``: the parts in that state at the start of the directive's stage. ``sem``
    is −∞ on the others; ``sem_words`` keeps the scores of the words alone."""
    sem_words: np.ndarray | None = None
    placed_unmet: int | None = None
    """With ``state`` and a side word: the part the words and the side name when it is not in that
    state ("close the open right door" with only the left one open names the right door, shut); the
    phrase then matches nothing (``outcome``: "the right door is not open"), never the open left door."""
    beyond: list[int] | None = None
    """The parts of its kind when its ordinal counts past the last of them ("the third drawer" of
    two); the directive then matches nothing and asks which of them (``outcome.null_result``)."""
    away: np.ndarray | None = None
    """(K,) bool for an open / close all the way without a state word (``goes_to_an_end``): the parts
    known to stand away from that end (``states.not_there``) where the node was built. A question about
    several parts of the kind lists these (``outcome.null_result``); the assignment's ties are settled
    at the stage's start (``ground._away_from_the_end``)."""

    @property
    def unary(self) -> np.ndarray:
        c = self.cfg
        return c.lambda_sem * self.sem + c.lambda_sp * self.sp + c.lambda_act * self.act

    @property
    def unary_without_action(self) -> np.ndarray:
        c = self.cfg
        return c.lambda_sem * self.sem + c.lambda_sp * self.sp


_SIDE_OF = {RelationType.LEFT_OF: "left", RelationType.RIGHT_OF: "right", RelationType.ABOVE: "top",
            RelationType.BELOW: "bottom", RelationType.IN_FRONT_OF: "front", RelationType.BEHIND: "back"}


def on_the_object(landmark: Node, relation: RelationType) -> bool:
    """Whether a relation to ``landmark`` says nothing beyond the source's own words: every part is on
    the object ("the handle on the fridge" is "the handle"), and a side of it is a side word of the
    source (``object_sides``)."""
    return landmark.whole and (relation is RelationType.ATTACHED_TO or relation in _SIDE_OF)


def object_sides(graph: DirectiveGraph, names_it: list[bool]) -> dict[int, tuple]:
    """Directive → (frame, side words) from its directional relations to a landmark that names the whole
    object: "the drawer on the right side of the desk", "the knob left of the oven" are on that side of
    it, a side modifier; the object's body is not a landmark beside them."""
    out: dict[int, tuple] = {}
    for rel in graph.relations:
        if rel.relation in _SIDE_OF and names_it[rel.target]:
            frame, words = out.get(rel.source, (rel.frame, []))
            out[rel.source] = (frame, words + [_SIDE_OF[rel.relation]])
    return out


def build_nodes(asset: Asset, graph: DirectiveGraph, scene: Scene, encoder: TextEncoder, cfg: GroundingConfig,
                state: dict[str, float], semantic_mode: str, *, stage_states: Mapping[int, dict] | None = None,
                endpoint_margin: float = DEFAULT_ACTUATION.endpoint_margin, reuse=None) -> list[Node]:
    """One node per directive. ``state`` is the configuration the command starts from; ``stage_states``
    maps a stage to the configuration at its start, in which its phrases that name a state ("the open
    door") and its directions of motion ("then put it down") are read (stages it omits start from
    ``state``); ``endpoint_margin`` as in ``ActuationConfig``. ``reuse`` = (nodes built for this graph,
    stages): the nodes of the other stages are kept as they are."""
    texts = [_query(d, asset, scene, encoder, cfg) for d in graph.directives]
    queries = encoder.encode(texts) if texts else np.zeros((0, encoder.dim), np.float32)
    sem_all = semantic_scores(np.asarray(queries, np.float32), scene, cfg, mode=semantic_mode, texts=texts)
    capped = named_by_a_modifier(texts, scene)
    if capped:  # "the door button" with no button: not the door
        last = [w for _, w, _ in capped]
        own = semantic_scores(np.asarray(encoder.encode(last), np.float32), scene, cfg, mode=semantic_mode, texts=last)
        sem_all = sem_all.copy()
        for (i, _, hosts), row in zip(capped, own):
            sem_all[i] = np.where(hosts, np.minimum(sem_all[i], row), sem_all[i])
    k = len(scene.names)
    allowed = np.ones(k, dtype=bool)
    nodes = []
    together, openings, controls, valves = _ways(asset, scene)
    names_it = [(not d.actionable and not d.negated or moves_whole(d)) and d.refers_to is None
                and not scene.movable.all()
                and names_object(texts[i], queries[i], asset, scene, encoder, cfg.object_match)
                for i, d in enumerate(graph.directives)]
    sides = object_sides(graph, names_it)
    for i, d in enumerate(graph.directives):
        if reuse is not None and d.stage not in reuse[1]:
            nodes.append(reuse[0][i])
            continue
        if i in sides:  # "the drawer on the right side of the desk": its right, not right of its body
            frame, words = sides[i]
            d = replace(d, modifiers=list(d.modifiers) + [w for w in words if w not in d.modifiers],
                        frame=d.frame if d.modifiers else frame)
        implied = [a for a in implied_attributes(d.head.split(), asset, scene) if a not in d.attributes]
        if implied and not any(a in SIZE_WORDS for a in d.attributes):
            d = replace(d, attributes=[*d.attributes, *implied])  # "open the freezer": the smaller door
        sem = sem_all[i]
        whole = False
        link = named_link(d.head, asset, scene)
        if link is not None:  # "open link_1", "set joint_0 to 30 degrees": that part, by its own name
            sem = np.where(np.arange(k) == link, max(1.0, float(sem.max())), float(sem.min()))
        setting = d.magnitude.unit in TEMPERATURE_UNITS or d.magnitude.setting is not None
        if valves.any() and setting and d.refers_to is None and (bare_pronoun(d) or names_object(
                texts[i], queries[i], asset, scene, encoder, cfg.object_match)):
            names_it[i] = False  # "set the oven to 180 °C", "the microwave to defrost": what its knobs set
            sem = _opening_scores(scene, valves, encoder, cfg, semantic_mode, float(sem.min()))
        elif valves.any() and set_by_a_turn(d.head, asset, scene):  # "turn on the left burner": the left knob
            sem = _opening_scores(scene, valves, encoder, cfg, semantic_mode, float(sem.min()))
        if d.actionable and d.action is Action.PRESS and (controls.any() or openings.any()) and not d.plural \
                and d.refers_to is None and not names_it[i] \
                and names_object(texts[i], queries[i], asset, scene, encoder, cfg.object_match):
            if controls.any():  # "press the dishwasher": its button
                sem = _opening_scores(scene, controls, encoder, cfg, semantic_mode, float(sem.min()))
            else:
                d = replace(d, action=Action.CLOSE)  # "press the stapler", with nothing to press: its lid, shut
        switching = switches_object(d)
        ways = controls if switching else openings  # "turn on the oven": a knob, not its door
        if not switching and not openings.any():
            ways = valves  # "open the faucet", with nothing that opens: the control it turns, not a button
        if d.actionable and d.action in (Action.OPEN, Action.CLOSE) and not d.plural and d.refers_to is None \
                and ways.any() and not names_it[i] and (bare_pronoun(d) or names_object(
                    texts[i], queries[i], asset, scene, encoder, cfg.object_match)):
            sem = _opening_scores(scene, ways, encoder, cfg, semantic_mode, float(sem.min()))
            if d.asks or not switching and (together is not None or shuts_all(d)):  # "is the fridge open?": each door
                d = replace(d, plural=True)  # "open the box": all its flaps at once; "close the fridge": every door
            elif not switching and d.magnitude.unit != "m":  # "open it 10 cm" still fits a drawer best
                main = main_opening(scene, ways, asset)
                if main is not None:  # "open the washer": its door, not its detergent drawer
                    sem = np.where(np.arange(k) == main, sem, float(sem.min()))
        elif names_it[i]:
            sem = np.where(scene.movable, sem, 1.0)  # a landmark that names the object: its fixed body
            whole = True
        elif d.actionable and d.magnitude.pose == "rest" and d.refers_to is None and (bare_pronoun(d) or names_object(
                texts[i], queries[i], asset, scene, encoder, cfg.object_match)):
            d, whole = replace(d, plural=True), True  # "reset the box": every part of it
        if _the_objects_own(d, texts[i], openings) and \
                object_category(asset, MAIN_OPENING_RATIOS) in MAIN_OPENING_RATIOS:
            main = main_opening(scene, openings, asset)  # "open the fridge door": the fridge's, not its freezer's
            if main is not None and scene.anchor_texts[main].split()[-1:] == texts[i].split()[-1:]:
                sem = np.where(np.arange(k) == main, sem, float(sem.min()))
        if d.lacks:  # "the drawer without a handle": none that carries one
            sem = np.where(_lacking(d, graph, sem_all, scene, asset, cfg), sem, -np.inf)
        at = (stage_states or {}).get(d.stage, state)  # the configuration the directive's stage starts from
        word, ok, words_sem, placed_unmet = state_word(d), None, None, None
        if word is not None:
            ok, words_sem = in_state(word, asset, scene, at, endpoint_margin), sem
            sem = np.where(ok, sem, -np.inf)
            if d.modifiers and not d.plural:  # a side word places the part among all of its kind
                named = _placed_by_words(d, words_sem, scene, asset.graph.frame, cfg, allowed)
                if named is not None and not ok[named]:
                    placed_unmet, sem = named, np.full(k, -np.inf)
        sp = spatial_scores(d, sem, scene, asset.graph.frame, cfg, allowed)
        beyond = ordinal_beyond(d, sem, scene, asset.graph.frame, allowed)
        if beyond is not None:
            sem = np.full(k, -np.inf)  # "the third drawer" of two: none of them
        if d.actionable and not d.asks:  # a question fits any part: it only reads where it stands
            act, reasons, sense = action_scores(d, asset, scene, at)
            if whole and moves_whole(d):  # "roll the trash can forward": the object, which stands fixed
                reasons = [_fixed_whole(scene) if not m else why for m, why in zip(scene.movable, reasons)]
        elif d.actionable:  # a question reads where a part stands: any part with a joint
            fixed = np.array([jn is None for jn in scene.joints], dtype=bool)
            act, sense = np.where(fixed, -np.inf, 0.0), np.ones(k)
            reasons = ["it is fixed and does not move" if f else None for f in fixed]
        else:
            act, reasons, sense = np.zeros(k), [None] * k, np.ones(k)
        away = not_there(d.action is Action.OPEN, asset, scene, at, endpoint_margin) \
            if d.actionable and word is None and goes_to_an_end(d) else None
        nodes.append(Node(d, sem, sp, act, reasons, sense, null_score(sem, d.confidence, cfg), cfg, whole,
                          word, ok, words_sem, placed_unmet, beyond, away))
    return nodes


def _placed_by_words(d: Directive, words_sem: np.ndarray, scene: Scene, frame_obj, cfg: GroundingConfig,
                     allowed) -> int | None:
    """The part a phrase's words and side words name before its state word narrows them: the best of
    λ_sem·s_sem + λ_sp·s_sp over every part of its kind (Eq. semantic_score's unary without the state)."""
    sp = spatial_scores(d, words_sem, scene, frame_obj, cfg, allowed)
    u = cfg.lambda_sem * words_sem + cfg.lambda_sp * sp
    finite = np.isfinite(u)
    return int(np.argmax(np.where(finite, u, -np.inf))) if finite.any() else None


KIND_TOL = 0.05
"""Parts whose semantic score is within this of the best are of the kind a lacked phrase names."""


def _lacking(d: Directive, graph: DirectiveGraph, sem_all: np.ndarray, scene: Scene, asset: Asset,
             cfg: GroundingConfig) -> np.ndarray:
    """(K,) bool: the parts that carry none of what ``d.lacks`` names: no part of that kind attached to
    them (``arrangement.relation_holds``) and none modelled in their own mesh. A kind the asset does
    not clearly have (its best score under its null node) rules nothing out."""
    from .arrangement import relation_holds

    k = len(scene.names)
    ok = np.ones(k, dtype=bool)
    for t in d.lacks:
        lack = graph.directives[t]
        sem = sem_all[t]
        if not np.isfinite(sem).any() or cfg.lambda_sem * float(sem.max()) < null_score(sem, lack.confidence, cfg):
            continue
        kind = np.flatnonzero(sem >= float(sem.max()) - KIND_TOL)
        ok[kind] = False  # a handle is not a door without a handle
        for o in range(k):
            above = set(asset.graph.path_to_root(scene.names[o]))  # what it hangs from is not on it
            if carries(scene, o, lack.head) or any(
                    m != o and scene.names[m] not in above and
                    relation_holds(scene, RelationType.ATTACHED_TO, asset.graph.frame, Frame.CAMERA, o, m)
                    for m in kind):
                ok[o] = False
    return ok


def _ways(asset: Asset, scene: Scene) -> tuple:
    """The object's category's ``OPENS_TOGETHER`` nouns (None elsewhere), its openings, its controls
    and the controls that turn, as (K,) masks; computed once per scene."""
    key = (asset.meta.get("category"), tuple(scene.anchor_texts), tuple(scene.movable))
    cached = scene.extras.get("ways")
    if cached is None or cached[0] != key:
        together = OPENS_TOGETHER.get(object_category(asset))
        controls = control_parts(scene)
        turning = np.array([j is not None and asset.graph.joint(j).type.is_rotational for j in scene.joints], bool)
        cached = scene.extras["ways"] = (key, together, opening_parts(scene, together or frozenset()), controls,
                                         controls & turning)
    return cached[1:]


_WHOLE_MOTION = frozenset({"push", "pull", "move", "lift", "lower"})
"""Verb classes that move a thing from where it stands: said of the object itself with no word for
the state it should end in ("roll the trash can forward", "lift the box", "push the bin back"), they ask
to move the object as a whole, which stands fixed; "pull the microwave open" opens it."""
_STATE_COMPLEMENTS = frozenset({"open", "close", "ajar", "on", "off"})


def moves_whole(d: Directive) -> bool:
    """Whether an order with a moving verb and no state word would move the object it names as a whole
    (``_WHOLE_MOTION``)."""
    if not d.actionable or d.negated or not d.verb or d.complement in _STATE_COMPLEMENTS or d.magnitude.pose == "rest":
        return False  # "reset the box": each of its parts
    entry = VERBS.get(d.verb.split()[0])
    return entry is not None and entry[0] in _WHOLE_MOTION


def _fixed_whole(scene: Scene) -> str:
    """Why the object named as a whole cannot be moved: "it stands fixed as a whole; its lid and wheels
    move"."""
    kinds = [t.split()[-1] for t, m in zip(scene.anchor_texts, scene.movable) if m and t]
    said = [plural_noun(w) if kinds.count(w) > 1 else w for w in dict.fromkeys(kinds)]
    if not said:
        return "it stands fixed as a whole"
    listed = said[0] if len(said) == 1 else f"{', '.join(said[:-1])} and {said[-1]}"
    return f"it stands fixed as a whole; {'its ' + listed} {'moves' if len(kinds) == 1 else 'move'}"


def shuts_all(d: Directive) -> bool:
    """Closing the whole object all the way ("close the fridge", "shut it"): every opening it has, as
    a closed fridge has every door shut (opening it still asks which door)."""
    return d.action is Action.CLOSE and d.magnitude.type is MagnitudeType.ENDPOINT


def goes_to_an_end(d: Directive) -> bool:
    """A singular open / close all the way, which prefers a part not already there (``Node.away``);
    not on / off ("turn the microwave on" presses a button, whichever end it stands at)."""
    return not d.plural and d.action in (Action.OPEN, Action.CLOSE) and \
        d.magnitude.type is MagnitudeType.ENDPOINT and not switches_object(d)


BARE_PRONOUNS = frozenset({"it", "this", "that"})
"""Pronouns that, with nothing before them, mean the object the command is said to: "open it" to a
laptop opens the laptop, as "open the laptop" does."""


def bare_pronoun(d: Directive) -> bool:
    """A singular pronoun with no antecedent ("open it" as the first words), which names the object."""
    return d.refers_to is None and not d.modifiers and d.ordinal is None and \
        " ".join(d.text.lower().split()) in BARE_PRONOUNS


def _query(d: Directive, asset: Asset, scene: Scene, encoder: TextEncoder, cfg: GroundingConfig) -> str:
    """The semantic query of a directive on this asset: without the object's own name ("the microwave
    door" → "door"), in the asset's part words ("screen" → "lid" on a laptop), without compound words no
    part has ("detergent drawer" → "drawer")."""
    text = without_object_words(d.query_text, asset, scene, encoder, cfg.object_match)
    return without_unknown_compounds(as_part_kind(text, asset, scene), as_part_kind(d.head, asset, scene), scene)


def _the_objects_own(d: Directive, query: str, openings: np.ndarray) -> bool:
    """"The fridge door": an order on an opening named with the object's own name and nothing else that
    places it (the query lost the object's words), where the object has openings."""
    return d.actionable and d.action in (Action.OPEN, Action.CLOSE) and not d.plural and d.refers_to is None \
        and not (d.modifiers or d.ordinal is not None or d.attributes) and query != d.query_text \
        and len(query.split()) == 1 and bool(openings.any())


MAIN_OPENING_RATIO = 3.0
"""An object's opening is its main one when its face towards the viewer is at least this many times
the next largest opening's: a washer's door against its detergent drawer, an oven's door against its
warming drawer. Openings nearer in size (two cabinet doors) ask. A distance ("open it 10 cm") still
fits a sliding opening best, so it is left to the scores."""

MAIN_OPENING_RATIOS = {"refrigerator": 1.5}
"""Categories whose main opening may be nearer in size to the next: a fridge's fresh-food door is about
twice its freezer's (top or bottom third, the narrow side of a side-by-side), and "open the fridge"
means that one; doors alike (French doors) still ask."""


def main_opening(scene: Scene, openings: np.ndarray, asset: Asset) -> int | None:
    """The scene index of the object's main opening (``MAIN_OPENING_RATIO``, ``MAIN_OPENING_RATIOS``),
    or None."""
    idx = np.flatnonzero(openings)
    if len(idx) < 2:
        return None
    axes = frame_axes(asset.graph.frame, Frame.CAMERA)
    ext = np.abs(scene.hi[idx] - scene.lo[idx])
    area = (ext @ np.abs(axes["right"])) * (ext @ np.abs(axes["up"]))
    order = np.argsort(-area)
    ratio = MAIN_OPENING_RATIOS.get(object_category(asset, MAIN_OPENING_RATIOS), MAIN_OPENING_RATIO)
    return int(idx[order[0]]) if area[order[0]] >= ratio * area[order[1]] else None


def _opening_scores(scene: Scene, openings: np.ndarray, encoder: TextEncoder, cfg: GroundingConfig,
                    semantic_mode: str, floor: float) -> np.ndarray:
    """Semantic scores of a phrase that names the whole object: each opening scores as its own anchor
    phrase would ("door" on a door), every other part the phrase's lowest score (see ``whole``)."""
    nouns = sorted({scene.anchor_texts[o] for o in np.flatnonzero(openings)})
    by_noun = semantic_scores(np.asarray(encoder.encode(nouns), np.float32), scene, cfg, mode=semantic_mode, texts=nouns)
    return np.where(openings, by_noun.max(axis=0), floor)


def root_of(graph: DirectiveGraph, i: int) -> int:
    """Follow anaphora links to the directive that carries the referring expression."""
    seen = set()
    d = graph.directives[i]
    while d.refers_to is not None and d.refers_to not in seen and 0 <= d.refers_to < len(graph.directives):
        seen.add(d.id)
        d = graph.directives[d.refers_to]
    return d.id


def apart_pairs(graph: DirectiveGraph, root: list[int]) -> set[frozenset[int]]:
    """Directive pairs that must take two parts: the landmarks of one "between A and B"."""
    between: dict[int, set[int]] = {}
    for rel in graph.relations:
        if rel.relation is RelationType.BETWEEN:
            between.setdefault(root[rel.source], set()).add(root[rel.target])
    return {frozenset((x, y)) for ts in between.values() for x in ts for y in ts if x != y}
