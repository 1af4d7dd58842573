"""Directive results: executed, abstained or rejected with its reason and question, and the joint
target an executed directive sets (Eq. typed_target, inside the supported interval)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..actuation.targets import convert_target
from ..asset.graph import JointType
from ..asset.model import Asset
from ..config import ActuationConfig
from ..language.graph import GENERIC_HEAD, Action, Direction, Directive, MagnitudeType
from ..language.lexicon import PARTICIPLES, VERBS
from ..language.parser import REST
from ..language.which import WHICH
from .nodes import Node
from .answers import state_answer
from .arrangement import plural_noun
from .matched import matched_position
from .poses import distance_as_angle, upright_angle
from .question import clarifying_question, part_phrases, shared_noun, spoken_list
from .result import DirectiveResult, Status, Target
from .scene import Scene, carries
from .states import OPEN_EPS
from .scores import _members, frame_axes, opening_goes, ordinal_span, placed, placed_band, spatial_scores, \
    setting_reason, turns_back_to_rest
from .whole import CONTROL_NOUNS, LIFTED_OPEN, lifted_by_move, means_everything, switches_object

__all__ = ["part_name", "result", "null_result", "actuate_part", "one_per_joint"]


def part_name(asset: Asset, scene: Scene, opt: int) -> str:
    """How a result names part ``opt``: by its label, told apart from the other parts of that label
    ("the left knob" of three knobs), else by its link name."""
    label = asset.graph.parts[scene.names[opt]].label
    if not label:
        return f"part {scene.names[opt]}"
    if sum(asset.graph.parts[n].label == label for n in scene.names) > 1:
        return part_phrases([opt], scene, asset.graph.frame, among_all=True)[0]
    return f"the {label}"


def rejected_name(node: Node, asset: Asset, scene: Scene, opt: int) -> str:
    """What a rejection names: the words, where they name the whole object ("the trash can", not its
    body); else the part."""
    return node.d.text if node.whole and node.d.text else part_name(asset, scene, opt)


PRONOUN_TEXTS = frozenset({"it", "them", "that", "this"})
"""Directive texts that are a pronoun alone: they name no part by their words."""


GENERIC_BAND = 0.5
"""Spatial-score band (siblings span about [−1, 1]) within which a phrase with no kind ("the left
one") leaves several movers in play; a single mover ahead of the rest by this much is the one meant."""


def one_per_joint(members: list[int], asset: Asset, scene: Scene) -> list[int]:
    """One part per driving joint, the joint's own child first (the door, not the handle fixed to it)."""
    def own(m):
        return asset.graph.joint(scene.joints[m]).child != scene.names[m]

    out, seen = [], set()
    for m in sorted(members, key=own):
        if scene.joints[m] not in seen:
            seen.add(scene.joints[m])
            out.append(m)
    return out


def _placed_movers(node: Node, scene: Scene, asset: Asset) -> tuple[list[int], np.ndarray | None]:
    """The parts that can do the action, one per joint (the joint's own child first), and their spatial
    scores under the phrase's side words or ordinal (None when it has neither)."""
    d = node.d
    ok = scene.movable & np.isfinite(node.act) & (True if node.state_ok is None else node.state_ok)
    movers = [int(o) for o in np.flatnonzero(ok)]
    first = {j: n for n, j in enumerate(dict.fromkeys(scene.joints[o] for o in movers))}
    movers = sorted(one_per_joint(movers, asset, scene), key=lambda o: first[scene.joints[o]])
    if not movers or not placed(d):
        return movers, None
    among = np.full(len(scene.names), -np.inf)
    among[movers] = 1.0
    return movers, spatial_scores(d, among, scene, asset.graph.frame, node.cfg, np.isfinite(among))


def generic_movers(node: Node, scene: Scene, asset: Asset) -> list[int]:
    """The parts a phrase with no kind ("the one on the right", "both") can mean: one per joint that
    can do the action, narrowed by the phrase's side words or ordinal to those placed near the best
    (within ``GENERIC_BAND`` and ``scores.placed_band``)."""
    movers, sp = _placed_movers(node, scene, asset)
    if sp is None:
        return movers
    scores = np.array([float(sp[o]) for o in movers])
    best = float(scores.max())
    return [o for o in movers if sp[o] >= best - min(GENERIC_BAND, placed_band(scores))]


def names_no_kind(d: Directive) -> bool:
    """A phrase that names a place, not a kind: "the left one", "the top", "the bottom"."""
    return d.head == GENERIC_HEAD or (bool(d.head) and d.head in d.modifiers)


def sole_mover(node: Node, scene: Scene, asset: Asset) -> tuple[int, float] | None:
    """The one part a singular phrase with no kind and a side word can mean, with its spatial lead over
    the next mover: "open the left one" said first to a two-door fridge is its left door. None when
    the words place several movers within ``GENERIC_BAND`` of the best, or when only one part can do
    the action (nothing to tell it apart from): the directive asks. A state word sets a part apart too:
    "close the open one" is the one part that is open (lead ∞: no other part is in that state)."""
    d = node.d
    if not (d.actionable and d.action is not None and not d.plural and names_no_kind(d)):
        return None
    movers, sp = _placed_movers(node, scene, asset)
    if node.state is not None and len(movers) == 1:
        return movers[0], math.inf
    if sp is None or len(movers) < 2:  # a side word with nothing to set the part apart from: ask
        return None
    order = sorted(movers, key=lambda o: -float(sp[o]))
    lead = float(sp[order[0]] - sp[order[1]])
    return (order[0], lead) if lead >= GENERIC_BAND else None


_KEEPING = frozenset({"leave", "keep"})


def _kept_as_it_is(d: Directive, q: float, q_closed: float | None, q_open: float | None) -> bool:
    """ "Leave / keep the door open" of a door that is open: it stays where it is, partly open or not."""
    if d.action is not Action.OPEN or d.magnitude.type is not MagnitudeType.ENDPOINT or not d.verb \
            or d.verb.split()[0] not in _KEEPING or q_closed is None or q_open is None or q_open == q_closed:
        return False
    return (q - q_closed) / (q_open - q_closed) > OPEN_EPS


def result(d: Directive, status: Status, scene: Scene, asset: Asset, opt: int | None, margin) -> DirectiveResult:
    part = None if opt is None else scene.names[opt]
    joint = None if opt is None or not d.actionable else scene.joints[opt]
    return DirectiveResult(
        id=d.id, text=d.text, action=None if d.action is None else d.action.value, status=status, part=part,
        joint=joint, target=None, stage=d.stage, margin=None if margin is None or not math.isfinite(margin) else float(margin),
        candidates=[] if part is None else [part], actionable=d.actionable,
        label=None if part is None else asset.graph.parts[part].label)


def away_from_the_end(node: Node, options: list[int]) -> list[int]:
    """Of parts the assignment cannot tell apart, those an open / close all the way would move
    (``Node.away``), when any would ("open the door" with one of three doors already open: the other
    two); else all of them."""
    if node.away is None:
        return options
    moving = [o for o in options if node.away[o]]
    return moving or options


def null_result(node: Node, scene: Scene, asset: Asset, margin) -> DirectiveResult:
    """A directive whose null node won: rejected when the part exists but cannot do the action, else
    abstained because nothing on the asset matches."""
    d = node.d
    if node.beyond is not None:  # "the third drawer" of two
        r = result(d, Status.ABSTAINED, scene, asset, None, margin)
        members = one_per_joint(node.beyond, asset, scene)
        r.candidates = [scene.names[o] for o in members[:6]]
        noun = shared_noun(members, scene) or "part"
        many = plural_noun(noun) if len(members) != 1 else noun
        mask = np.zeros(len(scene.names), dtype=bool)
        mask[node.beyond] = True
        span = ordinal_span(d, mask, scene, asset.graph.frame)
        count = f"{len(members)} {many}"
        if 1 < span < len(members):  # "the third door" of a 2 × 2 grid
            count = f"{span} {plural_noun(noun)} from the {getattr(d.ordinal.from_, 'value', d.ordinal.from_)}"
        r.reason = f"there are only {count}" if len(members) > 1 else f"there is only one {noun}"
        opts = part_phrases(members[:6], scene, asset.graph.frame, d.frame, among_all=True)
        r.question = f"I see only {count}. Which do you mean: {spoken_list(opts)}?" \
            if len(members) > 1 else f"I see only one {noun}. Do you mean {opts[0]}?"
        return r
    unmet = _state_unmet(node)
    if unmet:
        r = result(d, Status.REJECTED, scene, asset, None, margin)
        r.candidates = [scene.names[o] for o in unmet]
        r.reason = f"no {d.head or 'part'} is {node.state}"
        if node.placed_unmet is not None:  # "close the open right door": the right door, not open
            name = part_phrases(unmet, scene, asset.graph.frame, d.frame, among_all=True)[0]
            r.reason = f"{name} is not {node.state}"
        return r
    u = node.unary_without_action
    best = int(np.argmax(u))
    if d.actionable and d.action is not None and not np.isfinite(node.act[best]) and u[best] > node.null:
        r = result(d, Status.REJECTED, scene, asset, best, margin)
        r.joint = scene.joints[best]
        r.reason = f"{rejected_name(node, asset, scene, best)}: {node.act_reasons[best]}"
        return r
    r = result(d, Status.ABSTAINED, scene, asset, None, margin)
    head = d.head.split()[-1:] if d.head else []
    finite = np.isfinite(node.sem) & (np.isfinite(node.act) if d.actionable else True)
    ties = [int(o) for o in np.flatnonzero(finite & (node.sem >= node.sem[finite].max() - 0.05))] if finite.any() else []
    ties = away_from_the_end(node, ties) if len(ties) > 2 else ties
    if d.action is not None and len(ties) > 1 and all(scene.anchor_texts[o].split()[-1:] == head for o in ties):
        # Several parts of the kind named ("pull the handle" among three drawer handles): the null
        # node won on their tie, and the question is which one, not what else was meant.
        r.candidates = [scene.names[o] for o in ties]
        r.reason = "ambiguous: several parts fit equally well"
        r.question = clarifying_question(d.head, ties[:6], scene, asset.graph.frame, d.frame)
        return r
    if d.actionable and not d.text.strip():  # "halfway", "a bit more", "go to 50%": no part said at all
        movers = generic_movers(node, scene, asset) if d.action is not None else \
            [o for o in range(len(scene.names)) if scene.joints[o] is not None]
        entry = VERBS.get(d.verb.split()[0]) if d.verb else None
        verb = d.verb if entry is not None and entry[0] not in ("unknown", "light") else \
            d.action.value if d.action is not None else "move"
        r.candidates = [scene.names[o] for o in movers[:6]]
        r.reason = "the command names no part"
        opts = part_phrases(movers, scene, asset.graph.frame, d.frame, among_all=True) if 1 < len(movers) <= 6 else []
        r.question = f"Which part should I {verb}" + (f": {spoken_list(opts)}?" if opts else "?")
        return r
    if d.actionable and d.action is not None and names_no_kind(d):
        # "open the one on the right" with nothing before it: the parts that could do it, one per joint.
        movers = generic_movers(node, scene, asset)
        if 1 <= len(movers) <= 6:
            r.candidates = [scene.names[o] for o in movers]
            r.reason = f"'{d.text}' names no kind of part"
            if d.plural and len(movers) > 1:  # "open them" with nothing before it
                opts = part_phrases(movers, scene, asset.graph.frame, d.frame, among_all=True)
                every = "both" if len(opts) == 2 else "all of them"
                r.question = f"Which should I {d.verb or d.action.value}: {', '.join(opts)} or {every}?"
            else:
                r.question = clarifying_question(GENERIC_HEAD, movers, scene, asset.graph.frame, d.frame)
            return r
    said = [o for o, t in enumerate(scene.anchor_texts) if d.head and (t == d.head or t.endswith(" " + d.head))]
    if d.actionable and d.action is not None and len(said) == 1 and not np.isfinite(node.act[said[0]]):
        r = result(d, Status.REJECTED, scene, asset, said[0], margin)  # "open the oven body": it cannot
        r.joint = scene.joints[said[0]]
        r.reason = f"{rejected_name(node, asset, scene, said[0])}: {node.act_reasons[said[0]]}"
        return r
    ranked = [int(o) for o in np.argsort(-node.sem, kind="stable")][:3]
    r.candidates = [scene.names[o] for o in ranked]
    names = list(dict.fromkeys(scene.anchor_texts[o] for o in ranked))
    if d.asks and d.plural and not d.modifiers and d.ordinal is None:  # "how many doors does it have?" of none
        r.status = Status.REJECTED
        r.reason = f"a question, not an order: I see no {plural_noun(d.head)} on it" if d.head != GENERIC_HEAD \
            else f"a question, not an order: nothing on this asset matches '{d.text}'"
        r.question = None
    elif d.action is None and d.actionable:
        r.reason = f"I do not know how to '{d.verb or 'do that'}'"
        r.question = f"What should I do with {d.text}: open, close, turn or press it?"
    else:
        r.reason = f"nothing on this asset matches '{d.text}'"
        listed = [f"the {n}" for n in names[:3]]
        r.question = f"I could not find {d.text}. Did you mean {spoken_list(listed) if listed else 'another part'}?"
    return r


def _state_unmet(node: Node) -> list[int]:
    """The parts a phrase with a state word names, when none of them is in that state ("close the open
    drawer" with every drawer shut); else []."""
    if node.placed_unmet is not None:
        return [node.placed_unmet]
    words = node.sem_words
    if node.state is None or words is None or node.state_ok is None:
        return []
    kind = _members(words, np.ones(len(words), dtype=bool))  # the near-ties of the words' best score
    return [] if (kind & node.state_ok).any() else [int(o) for o in np.flatnonzero(kind)]


_UP_DOWN_VERBS = frozenset(v for table in (VERBS, PARTICIPLES) for v, (c, _) in table.items() if c in ("lift", "lower"))
"""Verbs that say which way the part goes, up or down: where opening moves a part steadily down
(``scores.opening_goes``), "lower the door" or "drop it" opens it and "lift the door" closes it; elsewhere they
open and close ("lower the lid" closes a laptop)."""


_TOGGLE_VERBS = frozenset({"toggle"})
"""Press verbs that, said of an opening rather than a control, swap its state ("toggle the door")."""


def _toggles_opening(d: Directive, anchor: str) -> bool:
    """Whether ``d`` toggles a door, lid or drawer (its part's noun is not a control's)."""
    words = anchor.split()
    return bool(d.verb) and d.verb.split()[0] in _TOGGLE_VERBS and bool(words) and words[-1] not in CONTROL_NOUNS


def actuate_part(r: DirectiveResult, node: Node, opt: int, asset: Asset, scene: Scene, start: dict,
                 config_now: dict, used: set[str], act_cfg: ActuationConfig,
                 matched: tuple[int | None, str] | None = None, initial: dict | None = None) -> None:
    """Turn an executed directive on part ``opt`` into its joint target (or a rejection) from the
    stage's ``start``; ``matched`` is the landmark of its ``matches`` relation: (its part, or None when
    it has none, and its words); ``initial`` the configuration the command began in (for "put it back
    where it was"; the stage's start when None)."""
    d = node.d
    if switches_object(d) and d.action in (Action.OPEN, Action.CLOSE) and scene.anchor_texts[opt].split()[-1:] == ["button"]:
        d = replace(d, action=Action.PRESS)  # "turn on the top button", "switch the oven off" at a button: press it
        r.action = d.action.value
    if d.asks:  # "is the left door open?": nothing moves; the reason answers
        r.status, r.action = Status.REJECTED, None
        name = part_phrases([opt], scene, asset.graph.frame, d.frame, among_all=True)[0]  # "the left door"
        vertical = d.direction in (Direction.UP, Direction.DOWN)  # "lowered": depends on the way it opens
        if d.complement == WHICH:  # "which drawer is the biggest?": the part, and where it stands
            told = state_answer(asset, scene, opt, start, None, "it", act_cfg.endpoint_margin)
            r.reason = f"a question, not an order: {d.text} is {name}; {told}"
            return
        asked = d.complement or (d.action.value if d.action is not None and not vertical else None)
        r.reason = "a question, not an order: " + state_answer(asset, scene, opt, start, asked, name,
                                                               act_cfg.endpoint_margin)
        return
    jn = scene.joints[opt]
    j = asset.graph.joint(jn)
    named = d.text and d.text.lower() not in PRONOUN_TEXTS and not means_everything(d) \
        and not d.plural  # one part of "the knobs" is "the knob"
    what = d.text if named else part_name(asset, scene, opt)
    if d.action is None:
        r.status, r.reason = Status.ABSTAINED, f"I do not know how to '{d.verb or 'do that'}'"
        r.question = f"What should I do with {what}: open, close, turn or press it?"
        return
    if d.action is Action.TURN and (j.child != scene.names[opt] or carries(scene, opt, d.head)):
        host = asset.graph.parts[j.child].label or j.child  # a handle fixed to a door, or in its mesh
        r.status, r.reason = Status.REJECTED, f"{what} has no joint of its own; it moves with the {host}"
        return
    if jn in used:
        r.status, r.reason = Status.REJECTED, f"{what} is already being moved in this stage"
        return
    dec = scene.endpoints.get(jn)
    known = dec is not None and dec.margin >= act_cfg.endpoint_margin
    rest_note = None
    if j.type is JointType.CONTINUOUS and turns_back_to_rest(d):  # "turn the knob off": no stop to close on
        d = replace(d, action=Action.TURN, magnitude=REST)
        rest_note = "back to its rest angle, taken as off (it turns without end and has no closed stop)"
    if d.action in (Action.OPEN, Action.CLOSE) and not known:
        on = switches_object(d)  # "turn on the faucet": its on position is its open end
        opens = d.action is Action.OPEN
        state = ("on" if opens else "off") if on else "open" if opens else "closed"
        verb = "turns" if on else "opens" if opens else "closes"
        particle = f" {state}" if on else ""  # "turns the tap off", "opens the tap"
        r.status = Status.ABSTAINED
        r.reason = f"cannot tell which way {what} {verb}{particle} " \
                   f"(endpoint margin {0.0 if dec is None else dec.margin:.2f})"
        r.question = f"Which position of {what} is {state}?"
        if named and d.head and d.head.split()[-1] not in scene.anchor_texts[opt].split():
            # the object or what it gives ("turn off the water"): ask about the part that does it
            part = part_name(asset, scene, opt)
            r.question = f"Which position of {part} {verb} {what}{particle}?"
        return
    if d.action is Action.PRESS and known and _toggles_opening(d, scene.anchor_texts[opt]):
        # "toggle the left door": a door, lid or drawer goes to the other end from where it is
        frac = (start[jn] - dec.q_closed(j)) / (dec.q_open(j) - dec.q_closed(j) or 1.0)
        d = replace(d, action=Action.OPEN if frac < 0.5 else Action.CLOSE)
        r.action = d.action.value
    if known and lifted_by_move(d, scene.anchor_texts[opt]):
        # "put the lid down", "push the screen down", "bring the seat up": as "lower" / "raise" do
        d = replace(d, action=Action.OPEN if d.direction is Direction.UP else Action.CLOSE)
        r.action = d.action.value
    up_down = bool(d.verb) and d.verb.split()[0] in _UP_DOWN_VERBS
    if known and up_down and d.action in (Action.OPEN, Action.CLOSE) and d.direction is not None \
            and scene.anchor_texts[opt].split()[-1] not in LIFTED_OPEN:
        up = frame_axes(asset.graph.frame, d.frame)["up"]
        goes = opening_goes(asset, scene, opt, dec.q_closed(j), dec.q_open(j), up)  # "lower the dishwasher door"
        if goes is not None:
            to_open = (goes > 0) == (d.direction is Direction.UP)
            if to_open != (d.action is Action.OPEN):
                m = d.magnitude
                if m.vague and m.type is MagnitudeType.ABSOLUTE_FRACTION:  # "raise it a bit": from where it is
                    m = replace(m, type=MagnitudeType.RELATIVE_FRACTION)
                d = replace(d, action=Action.OPEN if to_open else Action.CLOSE, magnitude=m)
                r.action = d.action.value
    q_closed = dec.q_closed(j) if known else None
    q_open = dec.q_open(j) if known else None
    sense = int(node.sense[opt])
    if d.action is Action.PRESS and known:
        sense = -1  # pressing pushes towards the housed (closed) end; convert_target maps σ = −1 there
    pose_at = note = None
    m = d.magnitude
    if m.unit == "m" and j.unit == "rad" and m.value is not None and m.pose is None \
            and m.type in (MagnitudeType.ABSOLUTE_METRIC, MagnitudeType.RELATIVE_METRIC):
        theta, note = distance_as_angle(asset.graph, j, m.value)  # "open the door 3 inches"
        if theta is None:
            r.status, r.reason = Status.REJECTED, f"{what}: {note}"
            return
        d = replace(d, magnitude=replace(m, value=theta, unit="rad"))
    if d.magnitude.pose == "matched":  # "as far as the left door": where that part stands
        mark, name = matched if matched is not None else (None, "")
        factor = d.magnitude.value if d.magnitude.type is MagnitudeType.ABSOLUTE_FRACTION else 1.0  # "twice as far"
        pose_at, note = matched_position(asset, scene, j, mark, start, act_cfg.endpoint_margin, name, factor)
        if pose_at is not None and d.magnitude.type in (MagnitudeType.RELATIVE_FRACTION, MagnitudeType.RELATIVE_METRIC):
            where = note.replace(f"as far as {name}: ", "").replace(f"where {name} stands: ", "at ")
            note = f"a step from {name}, which is {where}"
        if pose_at is None:
            r.status, r.reason = Status.REJECTED, f"{what}: {note}"
            return
    elif d.magnitude.setting is not None:  # "turn the dial to cotton": no position is named so
        r.status, r.reason = Status.REJECTED, f"{what}: {setting_reason(d.magnitude.setting)}"
        return
    elif d.magnitude.pose == "rest":  # "reset the drawer": where it stands at rest
        pose_at, note = float(j.rest), rest_note or "back to its rest position"
    elif d.magnitude.pose == "before":  # "put it back where it was": where it stood when the command began
        pose_at = float((initial or start)[jn])
        note = "back where it was" if abs(pose_at - start[jn]) > 1e-9 else "already where it was"
    elif d.magnitude.pose is not None:  # "set the screen upright": the angle its geometry gives
        pose_at, note = upright_angle(asset.graph, j, start, frame_axes(asset.graph.frame, d.frame)["up"])
        if pose_at is None:
            r.status, r.reason = Status.REJECTED, f"{what}: {note}"
            return
    if _kept_as_it_is(d, start[jn], q_closed, q_open):  # "leave the door open" when it is open
        pose_at, note = float(start[jn]), "already open; left as it is"
        d = replace(d, magnitude=replace(d.magnitude, type=MagnitudeType.ABSOLUTE_METRIC, pose="kept"))
    out = convert_target(d, j, start[jn], q_closed=q_closed, q_open=q_open, sense=sense, what=what,
                         pose_at=pose_at)
    if out.value is None:
        r.status, r.reason = Status.REJECTED, out.reason
        return
    r.target = Target(out.value + 0.0, out.openness, j.unit)  # + 0.0: no "-0.0" in results
    if note is not None:
        r.reason = note  # "it stops 5° short of upright"
    config_now[jn] = out.value + 0.0
    used.add(jn)
