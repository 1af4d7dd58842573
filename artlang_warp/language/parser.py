"""The typed parser: command text → ``DirectiveGraph`` (Sec. "Language-conditioned control graph").

Deterministic and model-free. Three passes over the tokens: cut into stage-ordered clauses
(``clauses.split_clauses``), read each clause's verb, particles, amounts and referring expressions
(``clauses.read_clause``), then resolve: canonical actions, typed magnitudes (Eq. typed_target),
frames, anaphora ("it", "them", "the other one"), elided heads and ids, edges and stages.
"""

from __future__ import annotations

import re
from dataclasses import replace

from ..config import DEFAULT_PARSER, LIMITS, Limits, ParserConfig
from ..errors import ParseError
from . import lexicon as lx
from .amount_context import as_temperature, factor_of, said_again, sets_to
from .amounts import TEMPERATURE_UNITS
from .clauses import Clause, in_unit_of, read_clause, split_clauses, take_back
from .conditions import find_conditions, state_question, unknown_state_question, with_conditions
from .which import WHICH, which_phrase
from .graph import (
    ENDPOINT,
    GENERIC_HEAD,
    UNIT_FRACTION,
    Action,
    Direction,
    Directive,
    DirectiveGraph,
    Frame,
    Magnitude,
    MagnitudeType,
    Ordinal,
    Relation,
    RelationType,
    Side,
)
from .phrases import Amount, NounPhrase, PhraseReader, share_heads
from .tokens import tokenize

__all__ = ["parse"]

_DIRECTIONS = {d.value: d for d in Direction}
_SIDES = {s.value: s for s in Side}
_OPPOSITE = {"top": "bottom", "bottom": "top", "left": "right", "right": "left", "front": "back", "back": "front"}
_VERB_ACTION = {"open": Action.OPEN, "close": Action.CLOSE, "turn": Action.TURN, "press": Action.PRESS,
                "lift": Action.OPEN, "lower": Action.CLOSE, "pop": Action.OPEN, "crack": Action.OPEN}  # fmt: skip
_VERB_DIRECTION = {"lift": Direction.UP, "lower": Direction.DOWN}
_OFF_OPENS = frozenset({"take", "lift", "pull", "pry", "pop", "raise"})
"""Verbs after which "off" means off the object (open: "take the lid off"), not switched off."""
_ON_CLOSES = frozenset({"put", "place", "set", "snap", "fit", "screw"})
"""Verbs after which "on" puts a cover onto the object (close: "put the lid on"), not switches it on."""
_COVERS = frozenset({"lid", "cap", "cover", "top", "hood", "flap", "plug", "stopper", "cork", "seat"})
"""Head nouns that "put ... on" closes ("put the lid back on"; "put the light on" switches it on)."""
_TIPPED_BACK = frozenset({"screen", "display", "monitor", "seat", "lid"})
"""Hinged parts that "push ... back" tips towards the back ("push the screen back": further open),
where a drawer or door pushed back goes back to closed."""
_BACK_FORTH = frozenset({"back", "backward", "backwards", "forward", "forwards"})
"""The words of "push the screen back / forward" (not "push the lid in")."""
_KEEP_VERBS = frozenset({"leave", "keep", "let"})
"""Light verbs that, with no state or amount, leave the part as it is ("leave the drawer alone")."""
_TILT_VERBS = frozenset({"tilt", "lean", "angle", "rock", "recline", "tip"})
"""Verbs after which "back" is a direction (towards the back: "tilt the screen back") rather than a
return to the closed state ("push the drawer back"), and "forward"/"back" move the part that way
rather than open or close it."""


def parse(command: str, *, config: ParserConfig = DEFAULT_PARSER, limits: Limits = LIMITS) -> DirectiveGraph:
    """Parse a natural-language command into a typed directive graph.

    Raises ``ParseError`` for input that is not a string, is empty or blank, has no words, is longer
    than ``limits.max_command_chars``, or states an amount that is not a finite number. Anything else
    yields a graph: unknown verbs and words lower the directives' confidence instead of failing.
    """
    if not isinstance(command, str):
        raise ParseError(f"command must be a str, not {type(command).__name__}")
    if len(command) > limits.max_command_chars:
        raise ParseError(
            f"command is {len(command)} characters long; the limit is {limits.max_command_chars} "
            "(LIMITS.max_command_chars)"
        )
    if not command.strip():
        raise ParseError("command is empty")
    toks = tokenize(command)
    if not any(t.isalnum() for t in toks.words):
        raise ParseError(f"command {command[:60]!r} contains no words")
    if _calls_off(toks.words):  # "stop", "cancel that", "forget it": nothing to do
        return DirectiveGraph(command)
    which = which_phrase(toks.words)
    if which is not None:  # "which drawer is the biggest?": asked of the biggest drawer, answered with its name
        return _which_question(command, parse(which, config=config, limits=limits))
    unknown = unknown_state_question(toks)
    if unknown is not None:  # "is the drawer empty?": asked, and answered with what can be told
        return state_question(command, *unknown, lambda text: parse(text, config=config, limits=limits))
    conds = find_conditions(toks)
    if conds:  # "close the drawer if it is open", "open the door only if the drawer is closed"
        return with_conditions(command, toks.text, conds, lambda text: parse(text, config=config, limits=limits))
    return _Resolver(toks, command, config).run()


def _which_question(command: str, phrase: DirectiveGraph) -> DirectiveGraph:
    """The graph of a "which … is the …est" question: the phrase's part, asked about (``which.WHICH``)."""
    for d in phrase.directives:
        if d.actionable:
            d.asks, d.complement, d.plural, d.action, d.verb = True, WHICH, False, None, None
    return DirectiveGraph(command, phrase.directives, phrase.relations)


_CALL_OFF = frozenset({("stop",), ("cancel",), ("cancel", "that"), ("cancel", "it"), ("nevermind",),
                       ("never", "mind"), ("forget", "it"), ("forget", "that"), ("nothing",), ("do", "nothing"),
                       ("abort",), ("halt",)})
"""Whole commands that call everything off ("stop", "cancel that", "forget it"): no directive."""


_CALL_OFF_WORDS = frozenset(w for phrase in _CALL_OFF for w in phrase)


def _calls_off(words: list[str]) -> bool:
    """Whether the command's words, less politeness and punctuation, call everything off."""
    core = tuple(w for w in words if w.isalnum() and (w in _CALL_OFF_WORDS or not lx.TAGS.get(w, 0) & lx.FILL))
    return core in _CALL_OFF


class _Resolver:
    """Turns clauses into directives: actions, magnitudes, anaphora, ids, relations and stages."""

    def __init__(self, toks, command: str, config: ParserConfig) -> None:
        self.toks = toks
        self.command = command
        self.cfg = config
        vague = {
            "crack": config.vague_crack, "slight": config.vague_slight, "little": config.vague_little,
            "some": config.vague_some, "partial": config.vague_partial, "lot": config.vague_lot,
            "mostly": config.vague_mostly, "nearly": config.vague_nearly, "low": config.setting_low,
        }  # fmt: skip
        self.reader = PhraseReader(toks, config.max_relation_depth, vague, (config.vague_few, config.vague_several))
        self.directives: list[Directive] = []
        self.steps: dict[int, RelationType] = {}  # directive id → the way its step went ("the next one")
        self.relations: list[Relation] = []
        self.last_group: list[Directive] = []
        self.last_amount: Amount | None = None
        self.kept: list[Directive] = []

    def run(self) -> DirectiveGraph:
        clauses = split_clauses(self.reader)
        for cl in clauses:
            read_clause(self.reader, cl)
        clauses = take_back(self.reader, clauses)  # "open the left door, no, the right door"
        _instruments(clauses, self.reader.w)
        _grasps(clauses)
        # "from my point of view" holds for the whole command unless a clause says otherwise.
        frame = next((cl.frame for cl in clauses if cl.frame is not None), None)
        for cl, nxt in zip(clauses, clauses[1:]):
            if cl.verb is not None and not cl.nps and nxt.nps and nxt.verb is not None and nxt.key == cl.key:
                # "open and close the door": both verbs act on the object, one after the other.
                cl.nps, nxt.nps = nxt.nps, []
                nxt.key = cl.key + 0.25
        active: list[Clause] = []
        prev: Clause | None = None
        for cl in clauses:
            if frame is not None and cl.frame is None:
                cl.frame = frame
            said = cl.verb is not None or cl.action_part is not None
            if not (cl.nps or said or cl.pre_amount is not None or cl.direction is not None):
                continue  # "thanks", "from my point of view" on its own
            if not said and prev is not None:
                # Elided verb: "open the door, then the drawer", "... then to 90 degrees".
                last = prev.nps[-1] if prev.nps else None
                cl.verb, cl.lemma, cl.verb_words = prev.verb, prev.lemma, prev.verb_words
                cl.action_part = prev.action_part or (last.action_part if last is not None else None)
                cl.direction = cl.direction or prev.direction or (last.direction if last is not None else None)
            if not cl.nps:
                imp = NounPhrase(cl.b)
                imp.pron = "implicit"
                imp.neg = cl.neg
                cl.nps.append(imp)
            active.append(cl)
            if cl.verb is not None:
                prev = cl
        stage_of = {k: s for s, k in enumerate(sorted({cl.key for cl in active}), start=1)}
        for cl in active:
            share_heads(cl.nps)
            self._emit_clause(cl, stage_of[cl.key])
        for k in self.kept:  # "close everything but leave the drawer as it is": not the drawer
            for e in self.directives:
                if e.actionable and e.plural and e.id < k.id and k.id not in e.exclude and (
                        e.head == GENERIC_HEAD or e.head == k.head):
                    e.exclude.append(k.id)
        self._topics()
        self._introduced_lists()
        self._one_after_the_other()
        ranks = {s: k + 1 for k, s in enumerate(sorted({d.stage for d in self.directives}))}
        for d in self.directives:  # stages 1, 2, ... with none left empty (a topic joins its order's)
            d.stage = ranks[d.stage]
        return DirectiveGraph(self.command, self.directives, self.relations)

    def _topics(self) -> None:
        """"The drawer, open it", "left door: 30 degrees": a part named alone, with no verb, amount or
        state, that a later order takes up ("it", the same part) is that order's topic, not an order
        of its own: it is dropped, and the order names the part itself."""
        topics = set()
        for d in self.directives:
            if not d.actionable or d.action is not None or d.verb or d.complement or d.asks \
                    or d.magnitude.type is not MagnitudeType.ENDPOINT \
                    or any(d.id in (r.source, r.target) for r in self.relations):
                continue
            if any(e.refers_to == d.id and e.id > d.id and e.actionable for e in self.directives):
                topics.add(d.id)
        for d in self.directives:  # the order names the part itself now ("open it" of "the drawer, open it")
            if d.refers_to in topics:
                d.text = self.directives[d.refers_to].text
        self._drop(topics)

    def _drop(self, dropped: set[int]) -> None:
        """Remove the directives ``dropped`` (ids), renumbering the rest and what refers to them."""
        if not dropped:
            return
        kept = [d for d in self.directives if d.id not in dropped]
        new_id = {d.id: k for k, d in enumerate(kept)}
        for d in kept:
            d.id = new_id[d.id]
            d.refers_to = None if d.refers_to is None or d.refers_to in dropped else new_id.get(d.refers_to)
            d.exclude = [new_id[x] for x in d.exclude if x in new_id]
            d.lacks = [new_id[x] for x in d.lacks if x in new_id]
        self.relations = [replace(r, source=new_id[r.source], target=new_id[r.target]) for r in self.relations
                          if r.source in new_id and r.target in new_id]
        self.directives = kept

    def _introduced_lists(self) -> None:
        """"Open the following drawers: the top one and the bottom one": a plural phrase that opens a list
        after a colon ("the following …", "these …", "those …") names the listed parts, not every part of
        its kind; it is dropped, and the list (its verb elided) takes its stage."""
        dropped = set()
        for d in self.directives:
            words = d.text.lower().split()
            if not (d.actionable and d.plural and words and (words[:2] == ["the", "following"]
                                                             or words[0] in ("these", "those"))):
                continue
            if not re.search(re.escape(d.text) + r"\s*:", self.command, re.IGNORECASE):
                continue
            listed = [e for e in self.directives if e.stage == d.stage + 1 and e.actionable and not e.plural
                      and e.head == d.head and e.action == d.action and e.id > d.id]
            if not listed:
                continue
            for e in listed:
                e.stage = d.stage
                e.head = e.head.removeprefix("following ")  # "the top one" of "the following drawers"
            dropped.add(d.id)
        self._drop(dropped)

    def _one_after_the_other(self) -> None:
        """"Open the left door and close it again": an order on a part an earlier order of its stage
        moves cannot run at once with it, so it starts the next stage (and the stages after move on)."""
        for d in self.directives:
            r = self.directives[d.refers_to] if d.refers_to is not None else None
            if not d.actionable or r is None or not r.actionable or r.stage != d.stage or r.id >= d.id \
                    or r.action is None or d.action is None:  # "grab the handle and pull it out": one motion
                continue
            s = d.stage
            for e in self.directives:
                if e.stage > s or (e.stage == s and e.id >= d.id):
                    e.stage += 1

    # ------------------------------------------------------------------------------------------

    def _clause_conf(self, cl: Clause) -> float:
        c = self.cfg
        conf = c.conf_typo ** cl.typos if cl.typos else 1.0
        if cl.stray:
            conf *= c.conf_stray ** min(cl.stray, 20)
        if cl.verb == "unknown":
            conf *= c.conf_unknown_verb
        return conf

    def _emit_clause(self, cl: Clause, stage: int) -> None:
        base = self._clause_conf(cl)
        group: list[Directive] = []
        either: list[Directive] = []  # "the left door or the right door"
        prev = None
        for np in cl.nps:
            made = self._emit_top(np, cl, stage, base)
            sets = [d for d in group if d.plural and not d.negated]
            if np.except_ and not sets and prev is not None and prev.text_end is not None and group:
                sets = [group[-1]]  # "the door that is not the left one": another part than that
            prev = np
            # "everything except the left door and the right door": a conjunct of an exception is
            # excepted too when it can be a member of the set ("all doors except the left one and
            # the drawer" still opens the drawer).
            excepted = np.except_ or np.except_and and bool(made) and all(
                any(d.head == GENERIC_HEAD or d.head.split()[-1:] == m.head.split()[-1:] for d in sets) for m in made)
            if excepted and not np.except_:
                for m in made:
                    m.negated, m.actionable = True, False
            if excepted:
                for d in sets:
                    d.exclude.extend(m.id for m in made)
            group.extend(made)
            if np.disjunct:
                either += [d for d in made if d.actionable and not d.plural]
        if len(either) > 1:  # "open the left door or the right door": one of them
            for d in either:
                d.either = either[0].id
        acted = [d for d in group if d.actionable]
        if acted:
            self.last_group = acted

    def _emit_top(self, np: NounPhrase, cl: Clause, stage: int, base: float) -> list[Directive]:
        made = self._make(np, cl, stage, base, landmark=False, frame_hint=np.dir_frame or cl.dir_frame)
        for d in made:
            # The head is known only now for "it"/"them" ("press the button, then push it again").
            action, direction, factor = self._action(cl, np, d.head)
            amount = np.amount or cl.pre_amount
            if amount is not None and amount.kind == "same":  # "the right door the same amount"
                amount = said_again(self.last_amount, amount.rel)
            elif amount is not None and amount.bare and amount.rel and self.last_amount is not None:
                amount = in_unit_of(amount, self.last_amount)  # "30 degrees and then 30 more": degrees
            elif amount is not None:
                self.last_amount = amount
            amount = as_temperature(amount, cl, d.head)
            if action is None and amount is not None and amount.unit in TEMPERATURE_UNITS:
                action = Action.TURN  # "preheat the oven to 350": what a knob sets, if one is marked so
            if amount is None and (np.action_part == "ajar" or cl.action_part == "ajar" or cl.verb == "crack"):
                amount = Amount("fraction", self.cfg.vague_crack, UNIT_FRACTION)
                amount.vague = True
            magnitude, mfactor = self._magnitude(amount, action)
            if amount is None and _matches(np):  # "open the right door as far as the left one"
                magnitude = MATCHED
            elif _matches(np) and factor_of(amount) is not None:  # "twice as far as the left one"
                magnitude = Magnitude(MagnitudeType.ABSOLUTE_FRACTION, factor_of(amount), UNIT_FRACTION, pose="matched")
            elif amount is None and cl.lemma == "reset":  # "reset the drawer": back to its rest position
                magnitude = REST
            elif amount is None and cl.lemma in _RESTORE_VERBS:  # "undo that", "restore the drawer"
                magnitude = BEFORE
            elif _matches(np) and magnitude.type in (MagnitudeType.RELATIVE_FRACTION, MagnitudeType.RELATIVE_METRIC):
                magnitude = replace(magnitude, pose="matched")  # "a bit more than the left one": from there
            if action is None and cl.verb is None and cl.action_part is None and np.action_part is None and not cl.how:
                factor *= self.cfg.conf_no_verb
            d.action = action
            d.direction = direction
            d.magnitude = magnitude
            if action is None and cl.lemma in _KEEP_VERBS and d.complement is None and amount is None \
                    and direction is None and not _matches(np):
                d.negated = True  # "leave the drawer as it is", "and leave the rest": nothing to do to it
                self.kept.append(d)
            d.actionable = not d.negated
            d.verb = " ".join(cl.verb_words) if cl.verb_words else None
            d.complement = np.action_part or cl.action_part
            # "is the left door open?", "is the button pressed?": a state asked about, with no verb said
            d.asks = cl.asks and not cl.verb_words and (d.complement is not None or cl.verb is not None) or cl.how
            if d.asks and d.some:
                d.plural = True  # "is a door open?", "unless a door is open": asked of every door
            if cl.how:  # "how far is the door open?": the state alone is the answer
                d.action, d.direction, d.complement, d.magnitude = None, None, None, ENDPOINT
            d.confidence = round(min(1.0, max(0.0, d.confidence * factor * mfactor)), 4)
        return made

    def _action(self, cl: Clause, np: NounPhrase, head: str) -> tuple[Action | None, Direction | None, float]:
        """Canonical action and direction from the verb class, its particles and the head noun.

        An explicit complement decides first ("push the door open", "turn the tap off", "put the lid
        back"); then the verb: open/close/turn/press verbs are what they say, lift/raise open upwards,
        lower closes downwards; push/pull/move/flip read their direction (out → open, in → close, a
        side → move) and fall back to close/open/move/open with a lower confidence; "push"/"flip" on
        a button is press. Light verbs ("set", "put") move when given an amount or a side.
        Returns (action, direction, confidence factor).
        """
        c = self.cfg
        part = np.action_part or cl.action_part
        d = np.direction or cl.direction
        verb = cl.verb
        noun = head.rsplit(" ", 1)[-1]
        button = noun in lx.BUTTON_HEADS
        rel = np.rel_particle  # off / onto a landmark: a particle only with a verb that takes a cover off or puts it on
        if np.action_part is None and rel is not None and cl.lemma in (_OFF_OPENS if rel == "off" else _ON_CLOSES):
            part = rel
        factor = 1.0
        if verb == "press" or (verb in ("push", "flip") and button and part not in ("open", "close")):
            act: Action | None = Action.PRESS
        elif part == "on" and cl.lemma in _ON_CLOSES and noun in _COVERS:
            act = Action.CLOSE  # "put the lid back on", "put the cap on the bottle"
        elif part in ("open", "ajar", "on"):
            act = Action.OPEN
        elif part in ("close", "off"):
            # "take the lid off", "pry the cover off": off the object, so open; "turn it off": close
            act = Action.OPEN if part == "off" and cl.lemma in _OFF_OPENS else Action.CLOSE
        elif part == "back" and (cl.lemma in _TILT_VERBS or verb == "push" and noun in _TIPPED_BACK) and d is None:
            act, d = Action.MOVE, "in"  # "tilt the screen back", "push the seat back": towards the back
        elif part == "back" and verb == "open":
            act = Action.OPEN  # "open the drawer back up", "open it back": open it again
            d = None if d == "up" else d
        elif part == "back":
            act = Action.CLOSE
            if verb == "push" and d is None:
                d = "in"
        elif cl.lemma == "fold" and d == "out":
            act = Action.OPEN  # "fold the blade out", "fold out the leaf": unfold
        elif verb in _VERB_ACTION:
            act = _VERB_ACTION[verb]
            if verb == "pop" and d is None:
                factor = c.conf_ambiguous_verb
        elif verb in ("push", "pull", "move", "flip"):
            tipped = verb == "push" and noun in _TIPPED_BACK and not _BACK_FORTH.isdisjoint(self.reader.w[cl.a:cl.b])
            if (cl.lemma in _TILT_VERBS or tipped) and d in ("in", "out"):
                act = Action.MOVE  # "tilt the screen forward": a direction of motion, not "open"
            elif d == "out":
                act = Action.OPEN
            elif d == "in":
                act = Action.CLOSE
            elif d in ("left", "right"):
                act = Action.MOVE
            elif d == "up":
                act = Action.OPEN if verb == "flip" else Action.MOVE
            elif d == "down":
                act = Action.CLOSE if verb == "flip" else Action.MOVE
            else:
                act = {"push": Action.CLOSE, "pull": Action.OPEN, "move": Action.MOVE, "flip": Action.OPEN}[verb]
                if not (verb == "move" and (np.amount or cl.pre_amount or cl.lemma == "reset" or cl.lemma in _RESTORE_VERBS)):
                    factor = c.conf_ambiguous_verb
        elif verb == "light":
            # "set the door to 30 degrees", "put the slider to the left", "set it like the other one";
            # else only a complement helps.
            act = Action.MOVE if d is not None or np.amount or cl.pre_amount or _matches(np) else None
            if act is None:
                factor = c.conf_no_verb
        elif verb is None and part is None and d is None and sets_to(np.amount or cl.pre_amount):
            act = Action.MOVE  # "left door 30°", "drawer 10 cm": set to that amount
        else:
            act = None  # unknown verb (already penalised) or no verb
        if verb == "unknown" and part is not None:
            factor *= c.conf_ambiguous_verb
        direction = _DIRECTIONS.get(d) if d else _VERB_DIRECTION.get(verb) if act is not None else None  # type: ignore[arg-type]
        return act, direction, factor

    def _magnitude(self, amt: Amount | None, action: Action | None) -> tuple[Magnitude, float]:
        """Typed magnitude of Eq. typed_target from an amount and the resolved action."""
        if amt is None or amt.kind == "endpoint" or (amt.times and action not in (Action.TURN, Action.MOVE)):
            return ENDPOINT, 1.0  # "press the button twice" presses it
        if amt.kind == "pose":  # "until it is upright": an angle the part's geometry gives
            return Magnitude(MagnitudeType.ABSOLUTE_METRIC, None, None, pose=amt.unit, setting=amt.name), 1.0
        c = self.cfg
        factor = (c.conf_vague if amt.vague else 1.0) * (c.conf_bare_number if amt.bare else 1.0)
        value = float(amt.value)  # type: ignore[arg-type]
        if amt.kind == "fraction":
            rel, closing = amt.rel, False
            if rel is None:
                if action in (Action.TURN, Action.MOVE) or (action == Action.CLOSE and amt.vague and not amt.extent):
                    rel = True  # "close it a little": a step
                elif action == Action.CLOSE:
                    value = 1.0 - value  # "close it three quarters / most of the way" → openness 0.25
                    rel, closing = False, True
                else:
                    rel = False
            t = MagnitudeType.RELATIVE_FRACTION if rel else MagnitudeType.ABSOLUTE_FRACTION
            return Magnitude(t, _clean(value), UNIT_FRACTION, amt.vague, closing=closing), factor
        rel = amt.rel
        if rel is None:
            rel = action in (Action.CLOSE, Action.TURN, Action.MOVE)
        t = MagnitudeType.RELATIVE_METRIC if rel else MagnitudeType.ABSOLUTE_METRIC
        return Magnitude(t, _clean(value), amt.unit, amt.vague), factor

    # ------------------------------------------------------------------------------------------

    def _make(self, np: NounPhrase, cl: Clause, stage: int, conf: float, *, landmark: bool,
              frame_hint: Frame | None = None, floor: int | None = None,
              source_head: str | None = None) -> list[Directive]:
        """Directives for one noun phrase (several for "them"), then its landmarks and edges."""
        c = self.cfg
        if np.disjunct:
            conf *= c.conf_disjunction
        text = self._text(np)
        made: list[Directive] = []
        limit = len(self.directives) if floor is None else floor
        if np.pron is not None:
            refs = self._referents(np.pron, limit, landmark)
            if not refs:
                d = self._new(text, GENERIC_HEAD, stage, conf * c.conf_unresolved, np, cl, frame_hint)
                d.plural, d.count = np.plural, np.count  # "both of them" with nothing before: two parts
                made.append(d)
            for r in refs:
                d = self._new(text or r.text, r.head, stage, conf, np, cl, frame_hint)
                d.modifiers, d.superlative, d.attributes = list(r.modifiers), r.superlative, list(r.attributes)
                d.ordinal, d.owner, d.count, d.frame = r.ordinal, r.owner, r.count, r.frame
                d.plural = r.plural or (np.pron == "them" and len(refs) == 1 and np.quant is not None)
                d.exclude = list(r.exclude)
                d.refers_to = r.refers_to if r.refers_to is not None else r.id
                made.append(d)
        else:
            head = " ".join(np.head)
            if not head and landmark and source_head is not None:
                head = source_head  # "the drawer next to the top one": one = drawer
            if not head and np.quant in ("all", "everything") and not (np.mods or np.ord_index or np.attrs):
                head = GENERIC_HEAD  # "open everything": every part, said on purpose
            if not head:
                src = self._recent(limit)
                if src is not None:
                    head = src.head
                else:
                    head = GENERIC_HEAD
                    conf *= c.conf_generic_head
            d = self._new(text, head, stage, conf, np, cl, frame_hint)
            d.modifiers = _dedupe(np.mods)
            d.superlative = np.sup
            d.attributes = list(np.attrs)
            d.owner = np.owner
            d.count = np.count
            d.plural = np.plural
            d.some = np.quant in _SOME or text.split(" ", 1)[0].lower() in _SOME
            d.stride = np.stride
            d.stride_from = np.ord_from if np.stride is not None and np.ord_index is None else None
            if np.ord_index is not None:
                d.ordinal = _ordinal(np, head)
            if np.other and head == GENERIC_HEAD:  # "the rest", "everything else": what was said before
                d.exclude = [x.id for x in self.directives[:limit] if x.refers_to is None and (x.actionable or x.negated)]
            elif np.other:
                d.exclude = [x.id for x in self.directives[:limit] if x.head == head and x.refers_to is None]
                if not d.exclude and limit > 0:
                    d.exclude = [self.directives[limit - 1].id]
            made.append(d)
        for d in made:
            if landmark:
                d.action, d.direction, d.magnitude, d.actionable = None, None, ENDPOINT, False
            elif d.plural and not d.negated:
                d.in_turn = cl.in_turn  # "open the drawers one by one", "close them from left to right"
        top = made[0]
        if np.step is not None and not landmark:
            step = self._step(np, limit)
            if step is None and np.step == 0 and np.step_rel in (RelationType.LEFT_OF, RelationType.RIGHT_OF):
                for d in made:  # "the one to its right" with nothing said before: the object's
                    d.modifiers.append("left" if np.step_rel == RelationType.LEFT_OF else "right")
                    d.frame = Frame.OBJECT
            if step is not None:
                np.rels.append(step)
                self.steps.update((d.id, step[0]) for d in made)
        for rel, lm, fr in np.rels:
            lms = self._make(lm, cl, stage, conf, landmark=True, floor=top.id,
                             source_head=top.head if top.head != GENERIC_HEAD else None)
            if lm.neg and lm.landmark:  # "the drawer without a handle": not a relation but what it lacks
                for s in made:
                    s.lacks += [t.id for t in lms]
                continue
            n_between = sum(1 for r in np.rels if r[0] == RelationType.BETWEEN)
            if rel == RelationType.BETWEEN and n_between == 1 and len(lms) == 1 and lms[0].plural:
                # "between the two doors": two landmarks, the second not the first.
                first = lms[0]
                first.plural, first.count = False, None
                second = self._new(first.text, first.head, stage, first.confidence, lm, cl, None)
                second.modifiers, second.attributes = list(first.modifiers), list(first.attributes)
                second.owner = first.owner
                second.frame, second.exclude = first.frame, [first.id]
                second.action, second.magnitude, second.actionable = None, ENDPOINT, False
                lms = [first, second]
            frame = fr or cl.frame or Frame.CAMERA
            for t in lms:
                for s in made:
                    self.relations.append(Relation(s.id, t.id, rel, frame))
        return made

    def _step(self, np: NounPhrase, limit: int) -> tuple[RelationType, NounPhrase, Frame | None] | None:
        """"The next one (down)", "the previous drawer", "the one after it": a part beside the one said
        last, on the side said, else on the side away from where that one was placed ("the top drawer,
        then the next one": below it), else on either side."""
        refs = self._referents("it", limit, True)
        if not refs:
            return None
        rel, r = np.step_rel, refs[0]
        if rel is None:
            if r.id in self.steps:  # "the next drawer, then the next one": on the same way
                rel = self.steps[r.id]
            else:
                sides = ([r.ordinal.from_.value] if r.ordinal is not None else []) + list(r.modifiers)
                rel = next((_AWAY_FROM[s] for s in sides if s in _AWAY_FROM), RelationType.NEXT_TO)
            if np.step < 0:  # "the previous one": the other way
                rel = _BACK.get(rel, rel)
        lm = NounPhrase(np.start)
        lm.pron, lm.landmark = "it", True
        return rel, lm, None

    def _new(self, text: str, head: str, stage: int, conf: float, np: NounPhrase, cl: Clause,
             frame_hint: Frame | None) -> Directive:
        frame = np.frame or frame_hint or cl.frame or Frame.CAMERA
        d = Directive(
            id=len(self.directives),
            text=text,
            head=head,
            frame=frame,
            stage=stage,
            confidence=round(min(1.0, max(0.0, conf)), 4),
            negated=np.neg,
        )
        self.directives.append(d)
        return d

    def _text(self, np: NounPhrase) -> str:
        end = np.end if np.text_end is None else np.text_end
        if end <= np.start:
            return ""
        t = self.toks
        return t.text[t.starts[np.start] : t.ends[end - 1]]

    def _recent(self, limit: int) -> Directive | None:
        for d in reversed(self.directives[:limit]):
            if d.head != GENERIC_HEAD:
                return d
        return None

    def _referents(self, pron: str, limit: int, landmark: bool) -> list[Directive]:
        """Antecedents of an anaphor among directives before ``limit``."""
        if pron in ("them", "implicit") and not landmark:
            group = [d for d in self.last_group if d.id < limit]
            if pron == "them" and len(group) == 1 and not group[0].plural:
                # "open the left door, then the right one, then close them": the parts said one by one
                said = [d for d in self.directives[:limit] if d.actionable and not d.negated and not d.plural
                        and d.refers_to is None]
                if len(said) > 1:
                    return said
            if group:
                return group if pron == "them" or len(group) > 1 else group[-1:]
        earlier = self.directives[:limit]
        for d in reversed(earlier):
            if d.actionable and not d.negated:
                if pron == "it" and d.plural and not landmark:
                    # "close all the drawers except the middle one, then open it": "it" is the one part
                    # the plural leaves out, not the plural ("them")
                    left_out = [x for x in earlier if x.id in d.exclude and x.id > d.id]
                    if len(left_out) == 1 and not left_out[0].plural:
                        return left_out
                return [d]
        return earlier[-1:] if earlier else []


_SOME = frozenset({"any", "either", "some", "a", "an"})
"""Words that make a phrase any one of its kind ("any door", "a door")."""
_AWAY_FROM = {"top": RelationType.BELOW, "bottom": RelationType.ABOVE, "left": RelationType.RIGHT_OF,
              "right": RelationType.LEFT_OF}
"""The way a step goes from a part placed on a side: on from the top drawer is down."""
_BACK = {RelationType.BELOW: RelationType.ABOVE, RelationType.ABOVE: RelationType.BELOW,
         RelationType.RIGHT_OF: RelationType.LEFT_OF, RelationType.LEFT_OF: RelationType.RIGHT_OF}

MATCHED = Magnitude(MagnitudeType.ABSOLUTE_METRIC, None, None, pose="matched")
"""The magnitude of an order said to go where another part stands ("as far as the left door")."""
REST = Magnitude(MagnitudeType.ABSOLUTE_METRIC, None, None, pose="rest")
"""The magnitude of "reset": back to where the part stands at rest."""
BEFORE = Magnitude(MagnitudeType.ABSOLUTE_METRIC, None, None, pose="before")
"""The magnitude of "undo that", "put it back where it was": where the part stood when the command began."""
_RESTORE_VERBS = frozenset({"undo", "restore", "revert"})


def _matches(np: NounPhrase) -> bool:
    return any(rel == RelationType.MATCHES for rel, _, _ in np.rels)


def _instruments(clauses: list[Clause], w: list[str]) -> None:
    """"Use the handle to open the door", "open the door using the handle": the used part is how the
    order is done, so it becomes a landmark the order's object is attached to ("the door with the
    handle") and its clause says nothing of its own."""
    for k, cl in enumerate(clauses):
        if cl.lemma != "use" or not cl.nps or cl.nps[0].pron is not None:
            continue
        nxt = clauses[k + 1] if k + 1 < len(clauses) else None
        prv = clauses[k - 1] if k > 0 else None
        if nxt is not None and nxt.key == cl.key and w[nxt.a - 1] == "to":
            host = nxt  # "use the handle to open the door"
        elif prv is not None and prv.key == cl.key and w[cl.a] == "using":
            host = prv  # "open the door using the handle"
        else:
            continue
        target = host.nps[0] if host.nps and host.verb is not None else None
        if target is None:
            continue
        if target.pron is None:
            target.rels.extend((RelationType.ATTACHED_TO, np, None) for np in cl.nps)
        elif not any(c.nps for c in clauses[:k]):  # "use the left knob to turn it on": it is the knob
            _stand_in(host, cl.nps)
        _says_nothing(cl)


_GRASP_LEMMAS = frozenset({"grab", "grasp"})
_HOLD_LEMMAS = frozenset({"hold", "take", "get"})
"""Light verbs that grasp when they say nothing else ("hold the handle and pull", "take hold of it")."""


def _grasps(clauses: list[Clause]) -> None:
    """"Grab the handle and pull it", "grasp the top handle and open the door", "hold the knob, then turn
    it": taking hold of a part is how the next order is done, not an order of its own. The grasped part
    becomes that order's object where it says "it" or nothing, else a landmark its object is attached
    to ("the door with the top handle"). A grasp with no order after it still asks what to do."""
    for k, cl in enumerate(clauses[:-1]):
        if not cl.nps or cl.nps[0].pron is not None or not _only_grasps(cl):
            continue
        host = clauses[k + 1]
        if host.verb in (None, "unknown") or host.corrects:
            continue
        target = host.nps[0] if host.nps else None
        if target is None or target.pron in ("it", "them"):
            _stand_in(host, cl.nps)
        elif target.pron is None and target.head != cl.nps[0].head:
            target.rels.extend((RelationType.ATTACHED_TO, np, None) for np in cl.nps)
        _says_nothing(cl)


def _says_nothing(cl: Clause) -> None:
    """A clause whose parts went to another ("use the handle", "grab the handle"): no order of its own."""
    cl.nps, cl.verb, cl.lemma, cl.verb_words = [], None, None, []
    cl.action_part = cl.direction = cl.pre_amount = None


def _stand_in(host: Clause, nps: list[NounPhrase]) -> None:
    """The named parts take the place of the host clause's pronoun ("turn it 90 degrees", "pull it
    out"), with what the pronoun carried: its amount, direction and particle."""
    if host.nps:
        said = host.nps[0]
        for np in nps:
            for attr in ("amount", "direction", "dir_frame", "action_part"):
                if getattr(np, attr) is None:
                    setattr(np, attr, getattr(said, attr))
    host.nps[:1] = nps


def _only_grasps(cl: Clause) -> bool:
    """Whether a clause takes hold of its object and says no motion ("hold the door open" moves it)."""
    if cl.lemma in _GRASP_LEMMAS:
        return True
    said = cl.action_part or cl.direction or cl.pre_amount or cl.neg
    return cl.lemma in _HOLD_LEMMAS and not said and not any(
        np.action_part or np.direction or np.amount for np in cl.nps
    )


def _ordinal(np: NounPhrase, head: str) -> Ordinal:
    last_word = head.split()[-1] if head else ""
    default = "top" if last_word in lx.STACKED_HEADS else "left"
    side = np.ord_from
    explicit = side is not None
    if side is None:
        side = default
    if np.ord_last:
        side = _OPPOSITE.get(side, side)
    return Ordinal(np.ord_index or 1, _SIDES[side], explicit)


def _dedupe(mods: list[str]) -> list[str]:
    out: list[str] = []
    for m in mods:
        if m not in out:
            out.append(m)
    return out


def _clean(v: float) -> float:
    """Round away float noise (0.1 * 3) so JSON stays readable; 12 significant digits are kept."""
    r = round(v, 12)
    return 0.0 if r == 0 else r
