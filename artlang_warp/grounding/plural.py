"""Plural phrases: orders on a group ("open all drawers", "both doors", "them", "close everything")
act on every matching part, and plural landmarks ("the button right of the knobs") stand for their
whole group."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..asset.model import Asset
from ..config import ActuationConfig
from ..language.graph import GENERIC_HEAD, Action, DirectiveGraph, RelationType
from .arrangement import (DIRECTIONAL, RELATION_WORDS, describe, in_line, landmark_parts, lies_between,
                          plural_noun, relation_holds)
from .groups import with_group
from .nodes import Node, on_the_object
from .outcome import actuate_part, generic_movers, null_result, one_per_joint, part_name, result
from .question import part_phrases, shared_noun, spoken_list
from .result import DirectiveResult, Status
from .scene import Scene
from .scores import placed, placed_band
from .sequence import every_nth, in_turn_order
from .whole import means_everything, opening_parts

__all__ = ["plural_members", "group_landmarks", "group_results", "expand_plural", "relation_filter",
           "unnamed_exception", "landmark_of_members"]

_FROM_THE_GROUP = DIRECTIONAL | {RelationType.FAR_FROM}
"""Relations to a plural landmark that mean its whole group: "right of the knobs" (beyond the row),
"farthest from the drawers" (from all of them)."""

NEXT_TO_BAND = 0.05
"""A member of a plural is "next to" a landmark when its box gap to it is within this fraction of the
asset's size of the nearest member's gap ("the doors next to the middle door": its two neighbours)."""


COUNT_CUT = 0.2
"""A counted plural with a side word ("the top two drawers") takes the N best-placed parts when the
N-th is placed better than the next by at least this much spatial score (siblings span about
[−1, 1]); a tie at the cut leaves the count unmet, and the order asks."""


def _kind_members(node: Node, *, able: bool = True) -> np.ndarray:
    """(K,) bool: the parts the plural's words name (near-ties of the best semantic score) that can act
    (with ``able`` False: whether they can or not)."""
    ok = np.isfinite(node.sem) & (np.isfinite(node.act) if able else True)
    if not ok.any():
        return ok
    return ok & (node.sem >= float(node.sem[ok].max()) - 0.05)


def plural_members(node: Node, taken: set[int]) -> list[int]:
    """The parts a plural phrase names: its kind, narrowed by its side words and count ("the top two
    drawers": the two highest, see ``COUNT_CUT``; "the left drawers": those near the leftmost)."""
    members = _kind_members(node)
    if not members.any():
        return []
    idx = np.flatnonzero(members)
    want = node.d.count
    spatial = placed(node.d)
    if spatial and want is not None and 0 < want < len(idx):
        order = idx[np.argsort(-node.sp[idx], kind="stable")]
        if node.sp[order[want - 1]] - node.sp[order[want]] >= COUNT_CUT:
            return [int(i) for i in order[:want] if int(i) not in taken]
    if spatial:
        kind = members.copy()
        sp_best = float(node.sp[members].max())
        members &= node.sp >= sp_best - placed_band(node.sp[members])
        if want is None and members.sum() == 1 and kind.sum() >= 4 and node.d.ordinal is None:
            members = _better_half(node.sp, kind)
    return [int(i) for i in np.flatnonzero(members) if int(i) not in taken]


def _better_half(sp: np.ndarray, kind: np.ndarray) -> np.ndarray:
    """A plural whose side word picks out a single part of a longer line ("the upper drawers" of a chest
    of five: only the top one is at the top) means the half of the line on that side, the middle one of
    an odd count left out (the top two of four or five), when the half's last part is placed better than
    the next by ``COUNT_CUT``; otherwise the single part stays."""
    idx = np.flatnonzero(kind)
    order = idx[np.argsort(-sp[idx], kind="stable")]
    half = len(order) // 2
    out = np.zeros_like(kind)
    if sp[order[half - 1]] - sp[order[half]] >= COUNT_CUT:
        out[order[:half]] = True
    else:
        out[order[0]] = True
    return out


def group_landmarks(graph: DirectiveGraph, nodes: list[Node], root: list[int]) -> dict[int, list[int]]:
    """Reference-only plurals that name a group, and their members: landmarks of directional relations
    and of "farthest from" only ("right of the knobs": beyond the row) and exclusions ("all doors but
    the left ones"); and a negated phrase that names several parts alike ("open the drawer but not the door": no door).
    "On the handles", "next to the doors" mean any one member, so those stay one-part variables, as
    does a plural whose words match nothing clearly."""
    out = {}
    for i, node in enumerate(nodes):
        negated = node.d.negated and not node.d.actionable  # "but not the door": none of them moves
        if root[i] != i or not (node.d.plural or negated) or node.d.actionable or means_everything(node.d) or \
                unnamed_exception(node.d) or any(
                root[t] == i and nodes[t].d.actionable for t in range(len(nodes))):
            continue
        rels = [r.relation for r in graph.relations if root[r.target] == i]
        excluded = any(i in (root[x] for x in nd.d.exclude if 0 <= x < len(nodes)) for nd in nodes)
        if not (excluded or negated) and (not rels or not all(r in _FROM_THE_GROUP for r in rels)):
            continue
        members = [m for m in plural_members(node, set()) if np.isfinite(node.sem[m])]
        if negated and not node.d.plural and members:  # "except the top one": the parts its words tie on
            u = node.unary_without_action[members]
            members = [members[j] for j in landmark_parts(u, node.cfg.gamma)]
        if len(members) > 1 and max(float(node.unary_without_action[m]) for m in members) >= node.null:
            out[i] = members
    return out


def landmark_of_members(i: int, graph: DirectiveGraph, nodes: list[Node], root: list[int],
                        done: list[DirectiveResult], scene: Scene, asset: Asset) -> list[DirectiveResult] | None:
    """A plural landmark that stays a one-part variable ("the handles on the doors": on any of them)
    is reported as the members that the executed parts of its plural orders stand in relation to (each
    handle's door), rather than as one part it could not pick; None when it is not such a landmark."""
    node = nodes[i]
    if root[i] != i or not node.d.plural or node.d.actionable:
        return None
    members = plural_members(node, set())
    index = {n: k for k, n in enumerate(scene.names)}
    found: set[int] = set()
    for rel in graph.relations:
        if root[rel.target] != i or not nodes[root[rel.source]].d.plural:
            continue
        acted = [index[r.part] for r in done if r.id in (rel.source, root[rel.source]) and r.status is Status.EXECUTED and r.part]
        found |= {m for m in members for a in acted
                  if relation_holds(scene, rel.relation, asset.graph.frame, rel.frame, a, m)}
    if not found:
        return None
    return [result(node.d, Status.EXECUTED, scene, asset, m, None) for m in sorted(found, key=lambda m: scene.names[m])]


def unnamed_exception(d) -> bool:
    """An exception that says only how many ("all the doors but one", "every drawer except two"):
    it names no particular part, so what it leaves out must be asked."""
    return d.negated and not d.actionable and d.count is not None and not d.modifiers and d.ordinal is None \
        and not d.attributes


def group_results(node: Node, members: list[int], scene: Scene, asset: Asset) -> list[DirectiveResult]:
    """One executed reference per member of a plural landmark, or why nothing matched."""
    if not members:
        return [null_result(node, scene, asset, None)]
    return [result(node.d, Status.EXECUTED, scene, asset, m, None) for m in sorted(members, key=lambda m: scene.names[m])]


def expand_plural(node: Node, source: Node, asset: Asset, scene: Scene, start: dict, config_now: dict,
                  used: set[str], taken: set[int], excluded: set[int] | None, keep: "RelationFilter",
                  act_cfg: ActuationConfig, unnamed: Node | None = None,
                  matched: tuple[int | None, str] | None = None, initial: dict | None = None) -> list[DirectiveResult]:
    """A plural directive ("all drawers", "both doors", "them") acts on every matching part that stands
    in its relations (``keep``: "the doors left of the right door"), except the parts it excludes
    ("except the top one") and the joints other directives of the stage move. ``unnamed``: an
    exception that only counts ("everything but one door"), whose kind the question lists; ``matched``
    and ``initial`` as in ``actuate_part``."""
    d = node.d
    if keep.question is not None:  # its landmark is not one part: ask about that first
        r = result(d, Status.ABSTAINED, scene, asset, None, None)
        r.reason, r.question = keep.reason, keep.question
        return [r]
    if excluded is None:  # "everything except the left one" where nothing is the left one; "all but one"
        r = result(d, Status.ABSTAINED, scene, asset, None, None)
        r.reason = f"cannot tell what '{d.text}' leaves out"
        kind = unnamed if unnamed is not None and unnamed.d.head != GENERIC_HEAD else source
        members = [] if means_everything(kind.d) else plural_members(kind, set())
        if 1 < len(members) <= 6:
            r.candidates = [scene.names[m] for m in members]
            opts = part_phrases(members, scene, asset.graph.frame, d.frame, among_all=True)
            noun = shared_noun(members, scene)
            many = unnamed.d.count if unnamed is not None and (unnamed.d.count or 1) > 1 else None
            which = f"{many} {plural_noun(noun)}" if many else noun  # "all but two drawers"
            r.question = f"Which {which} should I leave out: {spoken_list(opts)}?"
        else:
            r.question = "Which part should I leave out?"
        return [r]
    # parts other orders of the stage move are left to them; a question asks about them all the same
    # ("open the freezer only if both doors are closed": is the freezer's door closed too?)
    busy = set() if d.asks else {scene.joints[m] for m in taken}
    resets = d.magnitude.pose in ("rest", "before")  # "reset everything", "put everything back the way it was"
    everything = means_everything(source.d) or (resets and source.whole)  # "reset the box" too
    # "open both" with nothing before it, "close the open ones", "the bottom ones": the parts that can
    # (in that state, placed there)
    counted_generic = source is node and d.head == GENERIC_HEAD and d.actionable and (
        d.count is not None or node.state is not None or placed(d))  # "close the bottom row", "the left ones"
    if everything and d.action not in (Action.OPEN, Action.CLOSE) and not resets:
        r = result(d, Status.ABSTAINED, scene, asset, None, None)
        r.reason = f"'{d.text}' is understood with open and close only"
        r.question = f"Which part should I {d.verb or (d.action.value if d.action else 'move')}?"
        return [r]
    if everything and resets:
        members = one_per_joint([m for m in range(len(scene.names)) if scene.movable[m]], asset, scene)
        if d.magnitude.pose == "before" and initial is not None:  # what the command has moved, if anything
            members = [m for m in members if abs(start[scene.joints[m]] - initial[scene.joints[m]]) > 1e-9] or members
    elif everything:  # everything that opens and closes: doors, lids, drawers with known ends
        members = [m for m in _known_openings(scene, act_cfg)
                   if source.state_ok is None or source.state_ok[m]]  # "everything that is open"
    elif counted_generic:
        members = generic_movers(node, scene, asset)
    else:
        named_kind = [int(m) for m in np.flatnonzero(_kind_members(source, able=False)) if scene.joints[m]]
        if d.actionable and named_kind and not np.isfinite(node.act[named_kind]).any():
            members = named_kind  # "close all the knobs" where no knob can: each says why, not the door
        else:
            members = plural_members(source, set())
    named = one_per_joint([m for m in members if scene.joints[m] not in busy], asset, scene)
    members = [m for m in named if np.isfinite(node.act[m])]
    # A pronoun's own action may rule out parts its antecedent named ("fold both legs, then slide them
    # left"): those are rejected with the reason, the others act.
    unable = [m for m in named if m not in members] if d.actionable and not everything else []
    if unable and not members:
        return _rejections(node, unable, scene, asset)
    if not members and not unable and excluded and _the_others(d):
        members = _other_openings(node, scene, asset, act_cfg, busy | {scene.joints[m] for m in excluded})
        everything = bool(members)
    best_u = max((float(source.unary_without_action[m]) for m in members), default=-math.inf)
    if not members or (best_u < source.null and not (everything or counted_generic)):
        r = null_result(node, scene, asset, None)
        return [r]
    if keep.tests:
        kept = keep.apply(members, scene, asset)
        if not kept:
            r = result(d, Status.ABSTAINED, scene, asset, None, None)
            r.candidates = [scene.names[m] for m in members]
            r.reason = f"no {keep.words} on this asset"
            named = part_phrases(members, scene, asset.graph.frame, d.frame, among_all=True)
            r.question = f"I found no {keep.words}. Did you mean {spoken_list(named)}?"
            return [r]
        members = kept
        unable = keep.apply(unable, scene, asset) if unable else []
    want = source.d.count  # "both drawers but the left one": both counts before the exception
    if want is not None and want != len(members) + len(unable):
        kind = one_per_joint([int(m) for m in np.flatnonzero(_kind_members(source)) if scene.joints[m] not in busy],
                             asset, scene)
        options = members if len(members) > want else kind
        r = result(d, Status.ABSTAINED, scene, asset, None, None)
        r.candidates = [scene.names[m] for m in options]
        r.reason = f"'{d.text}' asks for {want} parts but {len(members)} match"
        named = part_phrases(options, scene, asset.graph.frame, d.frame, among_all=True)
        listed = spoken_list(named)
        r.question = (f"Which {want} do you mean: {listed}?" if len(options) > want else
                      f"I found {len(options)}, not {want}: {listed}. Should I {d.verb or 'move'} "
                      f"{'it' if len(options) == 1 else 'them'}?")
        return [r]
    left_out = {scene.joints[m] for m in excluded}
    if matched is not None and matched[0] is not None:
        left_out.add(scene.joints[matched[0]])  # "open the doors like the left door": the other doors
    members = [m for m in members if scene.joints[m] not in left_out]
    unable = [m for m in unable if scene.joints[m] not in left_out]
    if not members and not unable and excluded and _the_others(d):
        members = _other_openings(node, scene, asset, act_cfg, left_out | busy)
    if not members:
        return [null_result(node, scene, asset, None)]
    stride = d.stride or source.d.stride
    if stride:
        side = d.stride_from or source.d.stride_from or d.in_turn or source.d.in_turn
        members, why = every_nth(members, stride, scene, asset.graph.frame, d.frame, side)
        if why is not None:
            r = result(d, Status.ABSTAINED, scene, asset, None, None)
            r.candidates = [scene.names[m] for m in members]
            r.reason, r.question = why
            return [r]
    out = []
    ordered = in_turn_order(members, d.in_turn, scene, asset.graph.frame, d.frame) if d.in_turn else \
        sorted(members, key=lambda m: scene.names[m])
    for m in ordered:
        r = result(d, Status.EXECUTED, scene, asset, m, None)
        actuate_part(r, node, m, asset, scene, start, config_now, used, act_cfg, matched, initial)
        out.append(r)
    return out + _rejections(node, unable, scene, asset)


_OTHERS = frozenset({"rest", "others", "remaining", "remainder"})


def _the_others(d) -> bool:
    """"The rest", "the others", "the remaining ones": the parts not named before it."""
    return d.refers_to is None and bool(_OTHERS & set(d.text.lower().split()))


def _other_openings(node: Node, scene: Scene, asset: Asset, act_cfg: ActuationConfig, left_out: set[str]) -> list[int]:
    """"Close the drawer and open the others" where the drawer is the only one of its kind: the other
    doors, lids and drawers (ends known, not ``left_out`` joints) that the order can move."""
    return [m for m in one_per_joint(_known_openings(scene, act_cfg), asset, scene)
            if scene.joints[m] not in left_out and np.isfinite(node.act[m])]


def _known_openings(scene: Scene, act_cfg: ActuationConfig) -> list[int]:
    """The doors, lids and drawers whose open and closed ends are known (what "everything" opens)."""
    known = {j for j, e in scene.endpoints.items() if e.margin >= act_cfg.endpoint_margin}
    openings = opening_parts(scene)
    return [m for m in range(len(scene.names)) if openings[m] and scene.joints[m] in known]


def _rejections(node: Node, parts: list[int], scene: Scene, asset: Asset) -> list[DirectiveResult]:
    """One rejected result per part the directive's action cannot move, with the reason."""
    out = []
    for m in sorted(parts, key=lambda m: scene.names[m]):
        r = result(node.d, Status.REJECTED, scene, asset, m, None)
        r.reason = f"{part_name(asset, scene, m)}: {node.act_reasons[m]}"
        out.append(r)
    return out


@dataclass
class RelationFilter:
    """The relations a plural order's parts must stand in, as facts (``arrangement``), or why its
    landmark cannot be told (``reason``, ``question``)."""

    tests: list = field(default_factory=list)
    """(relation, frame, landmark parts, group?) per relation; "between" as (BETWEEN, frame, pairs, False)."""
    words: str = ""
    reason: str | None = None
    question: str | None = None

    def apply(self, members: list[int], scene: Scene, asset: Asset) -> list[int]:
        """The members that pass every test. A side relation keeps the members in the landmark's
        column or row (``in_line``) where any is, else every member on that side."""
        keep = list(members)
        for rel, frame, marks, group in self.tests:
            if rel is RelationType.BETWEEN:
                keep = [m for m in keep if any(lies_between(scene, asset.graph.frame, frame, m, a, b) for a, b in marks)]
            elif rel in (RelationType.NEXT_TO, RelationType.FAR_FROM):
                near = _nearest(scene, members, marks, far=rel is RelationType.FAR_FROM)
                keep = [m for m in keep if m in near]
            elif rel in DIRECTIONAL:
                where, marks = (with_group(scene, marks), [len(scene.names)]) if group else (scene, marks)
                side = [(m, l) for m in keep if m not in marks for l in marks
                        if relation_holds(where, rel, asset.graph.frame, frame, m, l)]
                lined = [m for m, l in side if in_line(where, rel, asset.graph.frame, frame, m, l)]
                keep = list(dict.fromkeys(lined or [m for m, _ in side]))
            else:
                keep = [m for m in keep if any(relation_holds(scene, rel, asset.graph.frame, frame, m, l) for l in marks)]
        return keep


def _nearest(scene: Scene, members: list[int], marks: list[int], far: bool = False) -> set[int]:
    """The members nearest each landmark part (box gap within ``NEXT_TO_BAND`` of the nearest), or
    with ``far`` the farthest ("the doors farthest from the drawers")."""
    out = set()
    lo, hi = scene.lo, scene.hi
    for l in marks:
        others = [m for m in members if m != l]
        if not others:
            continue
        gaps = np.array([np.linalg.norm(np.maximum(0.0, np.maximum(lo[m] - hi[l], lo[l] - hi[m]))) for m in others])
        if far:
            out |= {m for m, g in zip(others, gaps) if g >= gaps.max() - NEXT_TO_BAND * scene.size}
        else:
            out |= {m for m, g in zip(others, gaps) if g <= gaps.min() + NEXT_TO_BAND * scene.size}
    return out


def relation_filter(src: int, graph: DirectiveGraph, nodes: list[Node], root: list[int], groups: dict,
                    chosen: dict, by_dir: dict) -> RelationFilter:
    """What the relations of plural order ``src`` ("open the doors below the drawers") ask of its parts.

    A landmark stands for the part it was grounded on, or for every member when it is plural ("the
    drawers below the doors": below the row as one box, see ``groups``; "the handles on the doors":
    on any of them). A landmark that is neither (ambiguous, or not found) leaves nothing to test
    against, so the order asks what the landmark asks."""
    out = RelationFilter()
    words = []
    between = []
    for rel in graph.relations:
        if root[rel.source] != src:
            continue
        t = root[rel.target]
        mark = nodes[t].d
        if on_the_object(nodes[t], rel.relation):
            continue  # on the object, or a side of it (a side word of the order)
        if t in groups:
            marks, group = groups[t], rel.relation in DIRECTIONAL
        elif mark.plural:
            marks, group = plural_members(nodes[t], set()), rel.relation in DIRECTIONAL
        elif chosen.get(t) is not None:
            marks, group = [chosen[t]], False
        else:
            base = by_dir.get(t)
            out.reason = f"cannot tell which {mark.head} '{nodes[src].d.text}' is relative to"
            out.question = base.question if base is not None and base.question else f"Which {mark.head} do you mean?"
            return out
        if not marks:
            out.reason = f"nothing on this asset matches '{mark.text}'"
            out.question = f"I could not find {mark.text}. Which part do you mean?"
            return out
        if rel.relation is RelationType.BETWEEN:
            between.append((marks, describe(mark)))
            continue
        out.tests.append((rel.relation, rel.frame, marks, group and len(marks) > 1))
        words.append(f"{RELATION_WORDS[rel.relation]} {describe(mark)}")
    if len(between) >= 2:
        (m1, w1), (m2, w2) = between[:2]
        frame = next(r.frame for r in graph.relations if root[r.source] == src and r.relation is RelationType.BETWEEN)
        out.tests.append((RelationType.BETWEEN, frame, [(a, b) for a in m1 for b in m2 if a != b], False))
        words.append(f"between {w1} and {w2}")
    src_d = nodes[src].d
    out.words = f"{describe(src_d)[4:]} {' and '.join(words)}"
    return out
