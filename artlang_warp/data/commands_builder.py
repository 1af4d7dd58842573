"""The command builder of the command dataset: one object view in, commands with ground truth out.

``CommandBuilder.make(kind)`` draws one command of a kind (``commands.KINDS``) on the object: its text,
its directives (expression, action, typed magnitude of Eq. typed_target, stage) and for each the
expected outcome (status, part, acceptable joint targets). Ground truth comes from the object view
(authored labels, joint endpoints, box geometry), never from the grounder.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..asset.graph import JointType
from ..language.graph import RelationType
from .commands_templates import (
    POLITE,
    RELATION_WORDS,
    VERBS,
    ObjectView,
    PartView,
    RefExpr,
    between_target,
    frame_expr,
    label_expr,
    ordinal_expr,
    paraphrase_expr,
    relation_target,
)

__all__ = ["CommandBuilder", "CommandSpec", "DirectiveSpec", "fraction_of_the_way", "percent"]

# ----------------------------------------------------------------------------- directive specs
@dataclass
class DirectiveSpec:
    """One directive of a command being built: its expression, action, magnitude and outcome."""

    re: RefExpr
    action: str | None
    direction: str | None = None
    mag: tuple[str, float | None, str | None, bool] = ("endpoint", None, None, False)
    stage: int = 1
    actionable: bool = True
    refers_to: int | None = None
    verb: str | None = None
    status: str = "executed"
    reason: str | None = None
    targets: list[float] = field(default_factory=list)


@dataclass
class CommandSpec:
    text: str
    dirs: list[DirectiveSpec]
    kind: str
    state: dict[str, float] = field(default_factory=dict)
    tags: set[str] = field(default_factory=set)


def percent(v: float) -> int:
    return int(round(v * 100))


def fraction_of_the_way(w: float) -> str:
    """A fraction of the way ("halfway", "a quarter of the way", "30% of the way")."""
    w = round(w, 4)
    return {0.5: "halfway", 0.25: "a quarter of the way", 0.75: "three quarters of the way"}.get(
        w, f"{percent(w)}% of the way")


def _deg(x: float) -> int:
    return int(round(math.degrees(x)))


class CommandBuilder:
    """Command builder for one object view."""

    def __init__(self, view: ObjectView, rng: np.random.Generator, *, allow_press: bool = True):
        self.v = view
        self.rng = rng
        self.allow_press = allow_press
        self.referents = [p for p in view.parts.values()
                          if p.movable and p.own_joint and p.noun not in ("handle", "body") and label_expr(p)]

    # -- helpers
    def choice(self, seq):
        return seq[int(self.rng.integers(len(seq)))]

    def siblings(self, p: PartView) -> list[PartView]:
        return [s for s in self.v.by_noun(p.noun) if s.name != p.name]

    def pick(self, pred=lambda p: True, prefer_repeated: float = 0.85, exclude=()) -> PartView | None:
        pool = [p for p in self.referents if pred(p) and p.name not in exclude]
        if not pool:
            return None
        rep = [p for p in pool if self.siblings(p)]
        if rep and self.rng.random() < prefer_repeated:
            pool = rep
        return self.choice(pool)

    def verb_class(self, p: PartView) -> str:
        if p.noun in ("lid", "seat") and p.jtype is JointType.REVOLUTE:
            return "lid"
        return "prismatic" if p.jtype is JointType.PRISMATIC else "revolute"

    def actions_for(self, p: PartView) -> list[str]:
        if p.openable:
            return ["open", "close"]
        if p.jtype in (JointType.REVOLUTE, JointType.CONTINUOUS):
            return ["turn"]
        if p.jtype is JointType.PRISMATIC and self.allow_press and p.noun in ("button", "key"):
            return ["press"]
        return []

    def verb(self, action: str, p: PartView, paraphrase: bool) -> tuple[str, str | None, str]:
        cls = self.verb_class(p) if action in ("open", "close") else "any"
        opts = VERBS[(action, cls)]
        return self.choice(opts[1:]) if paraphrase and len(opts) > 1 else opts[0]

    def state_open(self, cmd: CommandSpec, p: PartView, openness: float) -> float:
        q = p.q_closed + openness * (p.q_open - p.q_closed)
        cmd.state[p.joint] = round(float(q), 6)
        return cmd.state[p.joint]

    def q_now(self, cmd: CommandSpec, p: PartView) -> float:
        """The joint value the command starts from (its state, else rest)."""
        return cmd.state.get(p.joint, p.rest)

    # -- magnitudes (Eq. typed_target)
    def magnitude(self, cmd: CommandSpec, d: DirectiveSpec, p: PartView, mtype: str) -> str | None:
        """Fill ``d``'s magnitude and targets for ``mtype``; returns the phrase, None if impossible."""
        rng = self.rng
        a = d.action
        if a in ("open", "close"):
            qc, qo = p.q_closed, p.q_open
            span = qo - qc
            rng_abs = abs(span)
            u = 1.0 if span >= 0 else -1.0
            sigma = 1.0 if a == "open" else -1.0
            deg = p.unit == "rad"
            if mtype == "endpoint":
                if a == "close" and rng.random() < 0.7:
                    self.state_open(cmd, p, self.choice([0.5, 0.7, 1.0]))
                d.mag = ("endpoint", None, None, False)
                d.targets = [qo if a == "open" else qc]
                return self.choice(["", "", "fully", "all the way"]) if a == "open" else ""
            if mtype == "absolute_fraction":
                v = self.choice([0.5, 0.5, 0.25, 0.75, 0.3, 0.4, 0.6, 0.2, 0.8])
                d.mag = ("absolute_fraction", v, "fraction", False)
                d.targets = [qc + v * span]
                if a == "close":
                    # "close it a quarter of the way" says how far to close: target openness 0.75
                    self.state_open(cmd, p, self.choice([1.0, 0.9]))
                    return self.choice([f"to {percent(v)}%", fraction_of_the_way(1.0 - v)])
                return self.choice([f"to {percent(v)}%", fraction_of_the_way(v)])
            if mtype == "relative_fraction":
                v = self.choice([0.1, 0.2, 0.25, 0.3])
                o0 = self.choice([0.2, 0.3, 0.4, 0.5]) if a == "open" else self.choice([0.5, 0.6, 0.7, 0.8])
                q = self.state_open(cmd, p, o0)
                d.mag = ("relative_fraction", v, "fraction", False)
                d.targets = [q + sigma * v * span]
                return self.choice([f"{percent(v)}% more", f"by another {percent(v)}%", f"by {percent(v)}%"])
            if mtype == "absolute_metric":
                if deg:
                    top = math.degrees(rng_abs) * 0.85
                    if top < 10:
                        return None
                    val = int(rng.integers(2, int(top // 5) + 1)) * 5
                    amount, value = f"{val} degrees", math.radians(val)
                else:
                    top = rng_abs * 100 * 0.85
                    if top < 2:
                        return None
                    val = int(rng.integers(1, int(top) + 1))
                    amount, value = f"{val} cm", val / 100.0
                if a == "close":
                    o0 = 1.0
                    self.state_open(cmd, p, o0)
                    phrase = f"to {amount}"
                else:
                    phrase = self.choice([f"to {amount}", amount])
                d.mag = ("absolute_metric", value, p.unit, False)
                d.targets = [qc + u * value]
                return phrase
            if mtype == "relative_metric":
                o0 = self.choice([0.0, 0.2, 0.3, 0.4]) if a == "open" else self.choice([0.6, 0.8, 1.0])
                room = (1.0 - o0) if a == "open" else o0
                if deg:
                    top = math.degrees(rng_abs) * room * 0.85
                    if top < 5:
                        return None
                    val = int(rng.integers(1, int(top // 5) + 1)) * 5
                    amount, value = f"{val} degrees", math.radians(val)
                else:
                    top = rng_abs * 100 * room * 0.85
                    if top < 1:
                        return None
                    val = int(rng.integers(1, int(top) + 1))
                    amount, value = f"{val} cm", val / 100.0
                q = self.state_open(cmd, p, o0) if o0 > 0 else 0.0
                if o0 == 0:
                    cmd.state.pop(p.joint, None)
                    q = p.q_closed
                d.mag = ("relative_metric", value, p.unit, False)
                d.targets = [q + sigma * u * value]
                if a == "open":
                    return self.choice([f"by {amount}", f"another {amount}", f"{amount} further"])
                return self.choice([f"by {amount}", amount])
            return None
        if a == "turn":
            span = p.q1 - p.q0
            u = 1.0 if span >= 0 else -1.0
            if mtype == "relative_metric":
                val = self.choice([30, 45, 60, 90, 120, 180])
                value = math.radians(val)
                q = self.q_now(cmd, p)
                # without a stated direction either sense is a fair reading
                targets = [t for t in (q + u * value, q - u * value) if p.contains(t)]
                if not targets:
                    return None
                d.mag = ("relative_metric", value, "rad", False)
                d.targets = targets
                return self.choice([f"by {val} degrees", f"{val} degrees"])
            if mtype == "absolute_metric":
                if abs(p.rest - p.q0) > 1e-9:
                    return None  # "to 45 degrees" is read from the first observed state, here not the rest
                val = self.choice([30, 45, 60, 90])
                value = math.radians(val)
                targets = [p.q0 + u * value]
                if p.jtype is JointType.CONTINUOUS:
                    targets = [value, -value]
                if not any(p.contains(t) for t in targets):
                    return None
                d.mag = ("absolute_metric", value, "rad", False)
                d.targets = [t for t in targets if p.contains(t)]
                return f"to {val} degrees"
            return None
        if a == "press":
            if mtype != "endpoint":
                return None
            d.mag = ("endpoint", None, None, False)
            d.targets = [p.q1]
            return ""
        return None

    # -- clauses
    def clause(self, cmd: CommandSpec, re: RefExpr, p: PartView, action: str, mtype: str, *, stage: int = 1,
               paraphrase_verb: bool = False) -> tuple[str, DirectiveSpec] | None:
        d = DirectiveSpec(re=re, action=action, stage=stage)
        phrase = self.magnitude(cmd, d, p, mtype)
        if phrase is None:
            return None
        verb, direction, pattern = self.verb(action, p, paraphrase_verb and mtype in ("endpoint", "absolute_fraction"))
        if direction is not None and p.jtype is JointType.PRISMATIC and direction in ("out", "in") or direction in ("up", "down"):
            d.direction = direction
        d.verb = verb
        text = pattern.format(v=verb, re=re.text)
        if phrase:
            text = f"{text} {phrase}"
        if paraphrase_verb and verb != VERBS[(action, self.verb_class(p) if action in ("open", "close") else "any")][0][0]:
            cmd.tags.add("verb_paraphrase")
        return text, d

    def mtype_for(self, p: PartView, action: str, *, allow_endpoint=True) -> str:
        if action in ("open", "close"):
            types = ["absolute_fraction", "relative_fraction", "absolute_metric", "relative_metric"]
            return self.choice((["endpoint"] if allow_endpoint else []) + types)
        if action == "turn":
            return self.choice(["relative_metric", "absolute_metric"])
        return "endpoint"

    def simple(self, cmd: CommandSpec, style: str, *, stage=1, exclude=(), mtype: str | None = None,
               action: str | None = None) -> tuple[str, DirectiveSpec, PartView] | None:
        """A one-directive clause on a resolvable part, its expression drawn in ``style``."""
        for _ in range(8):
            p = self.pick(lambda q: bool(self.actions_for(q)), exclude=exclude)
            if p is None:
                return None
            re = self.expr(p, style)
            if re is None:
                continue
            act = action if action in self.actions_for(p) else self.choice(self.actions_for(p))
            mt = mtype or ("endpoint" if act in ("open", "close", "press") else self.mtype_for(p, act))
            if act == "turn" and mt == "endpoint":
                mt = self.mtype_for(p, act)
            out = self.clause(cmd, re, p, act, mt, stage=stage, paraphrase_verb=(style == "paraphrase"))
            if out is not None:
                return out[0], out[1], p
        return None

    def expr(self, p: PartView, style: str) -> RefExpr | None:
        if style == "paraphrase":
            return paraphrase_expr(self.v, p, self.rng) or label_expr(p)
        if style == "ordinal":
            return ordinal_expr(self.v, p, self.rng)
        if style == "frame":
            return frame_expr(self.v, p, self.rng)
        return label_expr(p)

    # -- relations
    def relational(self, depth: int) -> tuple[RefExpr, PartView] | None:
        """An expression "the <noun> <relation> <landmark>" (chains for depth 2) denoting one part."""
        rels = [RelationType.BELOW, RelationType.ABOVE, RelationType.LEFT_OF, RelationType.RIGHT_OF,
                RelationType.NEXT_TO, RelationType.ATTACHED_TO]
        for _ in range(30):
            rel = self.choice(rels)
            if rel is RelationType.ATTACHED_TO:
                if depth != 1:
                    continue
                handles = [h for h in self.v.parts.values() if h.noun == "handle" and h.parent in self.v.parts]
                if not handles:
                    continue
                h = self.choice(handles)
                lm = self.v.parts[h.parent]
                lre = label_expr(lm)
                if lre is None or len(self.v.by_noun("handle")) < 2:
                    continue
                tgt, _ = relation_target(self.v, "handle", rel, lm)
                if tgt is None or tgt.name != h.name:
                    continue
                word = self.choice(RELATION_WORDS[rel])
                re = RefExpr(text=f"the handle {word} {lre.text}", head="handle", part=h.name, candidates=[h.name],
                             relations=[(rel, lre)], tags={"relational"})
                return re, h
            landmark_pool = [p for p in self.v.parts.values() if p.label and p.noun not in ("body", "handle")]
            if not landmark_pool:
                return None
            lm = self.choice(landmark_pool)
            if depth == 1:
                lre = label_expr(lm)
                if lre is None:
                    continue
            else:
                inner = self.relational(depth - 1)
                if inner is None:
                    return None
                lre, lm = inner
                if lm.noun == "handle":
                    continue
            nouns = sorted({p.noun for p in self.referents if p.name != lm.name})
            if not nouns:
                return None
            rep = [n for n in nouns if len(self.v.by_noun(n)) >= 2]
            noun = self.choice(rep if rep and self.rng.random() < 0.9 else nouns)
            tgt, crowded = relation_target(self.v, noun, rel, lm)
            if tgt is None or tgt not in self.referents:
                continue
            word = self.choice(RELATION_WORDS[rel])
            re = RefExpr(text=f"the {noun} {word} {lre.text}", head=noun, part=tgt.name, candidates=[tgt.name],
                         relations=[(rel, lre)], tags={"relational"} | ({"adjacent"} if crowded else set())
                         | ({"chain"} if depth > 1 else set()))
            return re, tgt
        return None

    def between(self) -> tuple[RefExpr, PartView] | None:
        for _ in range(10):
            p = self.pick(lambda q: len(self.v.by_noun(q.noun)) >= 3, prefer_repeated=1.0)
            if p is None:
                return None
            sib = [s for s in self.v.by_noun(p.noun) if s.name != p.name and label_expr(s)]
            if len(sib) < 2:
                return None
            a, b = (sib[i] for i in self.rng.choice(len(sib), 2, replace=False))
            if between_target(self.v, p.noun, a, b) is not p:
                continue
            la, lb = label_expr(a), label_expr(b)
            re = RefExpr(text=f"the {p.noun} between {la.text} and {lb.text}", head=p.noun, part=p.name,
                         candidates=[p.name], relations=[(RelationType.BETWEEN, la), (RelationType.BETWEEN, lb)],
                         tags={"relational", "between"})
            return re, p
        return None

    # -- kinds
    def make(self, kind: str) -> CommandSpec | None:
        cmd = CommandSpec(text="", dirs=[], kind=kind)
        fn = getattr(self, f"_k_{kind}")
        out = fn(cmd)
        if out is None:
            return None
        return cmd

    def _finish(self, cmd: CommandSpec, text: str, dirs: list[DirectiveSpec]) -> bool:
        cmd.text, cmd.dirs = text, dirs
        return True

    def _k_single(self, cmd):
        out = self.simple(cmd, "label", mtype="endpoint")
        return out and self._finish(cmd, out[0], [out[1]])

    def _k_magnitude(self, cmd):
        p = self.pick(lambda q: bool(self.actions_for(q)) and self.actions_for(q) != ["press"])
        if p is None:
            return None
        act = self.choice(self.actions_for(p))
        mt = self.mtype_for(p, act, allow_endpoint=False)
        out = self.clause(cmd, label_expr(p), p, act, mt)
        return out and self._finish(cmd, out[0], [out[1]])

    def _k_paraphrase(self, cmd):
        out = self.simple(cmd, "paraphrase", mtype=self.choice(["endpoint", "endpoint", "absolute_fraction"]))
        if out is None:
            return None
        text = out[0]
        if self.rng.random() < 0.35 or "paraphrase" not in out[1].re.tags and "verb_paraphrase" not in cmd.tags:
            text = self.choice(POLITE).format(c=text)
            cmd.tags.add("polite")
        if "para_superlative" in out[1].re.tags:
            cmd.tags.add("superlative")
        return self._finish(cmd, text, [out[1]])

    def _k_ordinal(self, cmd):
        out = self.simple(cmd, "ordinal", mtype=self.choice(["endpoint", "endpoint", "absolute_fraction"]))
        return out and self._finish(cmd, out[0], [out[1]])

    def _k_frame(self, cmd):
        out = self.simple(cmd, "frame", mtype=self.choice(["endpoint", "endpoint", "absolute_fraction"]))
        return out and self._finish(cmd, out[0], [out[1]])

    def _k_relational(self, cmd):
        got = self.between() if self.rng.random() < 0.12 else None
        got = got or self.relational(1)
        if got is None:
            return None
        re, p = got
        owner = p if p.own_joint else self.v.parts[p.parent]
        acts = self.actions_for(owner)
        if not acts:
            return None
        if not p.own_joint:
            # a handle is pulled to open what it is mounted on
            if not owner.openable:
                return None
            d = DirectiveSpec(re=re, action="open", verb="pull", targets=[owner.q_open])
            return self._finish(cmd, f"pull {re.text}", [d])
        act = self.choice(acts)
        mt = self.choice(["endpoint", "endpoint", "absolute_fraction"]) if act != "turn" else self.mtype_for(p, act)
        out = self.clause(cmd, re, owner, act, mt)
        if out is None:
            return None
        text, d = out
        return self._finish(cmd, text, [d])

    def _k_chain(self, cmd):
        got = self.relational(2)
        if got is None:
            return None
        re, p = got
        acts = self.actions_for(p)
        if not acts:
            return None
        out = self.clause(cmd, re, p, self.choice(acts), "endpoint" if acts[0] != "turn" else "relative_metric")
        return out and self._finish(cmd, out[0], [out[1]])

    def _k_multi(self, cmd):
        n = 3 if self.rng.random() < 0.25 else 2
        sequential = self.rng.random() < 0.5
        stages = ([1, 2] if sequential else [1, 1]) if n == 2 else ([1, 1, 2] if sequential else [1, 1, 1])
        pieces, dirs = [], []
        for stage in stages:
            same_stage = tuple(d.re.part for d in dirs if d.stage == stage)
            style = self.choice(["label", "label", "paraphrase", "ordinal", "frame", "relational"])
            out = None
            if style == "relational":
                got = self.relational(1)
                if got is not None and got[1].name not in same_stage and got[1].own_joint:
                    re, p = got
                    acts = self.actions_for(p)
                    if acts:
                        act = self.choice(acts)
                        c = self.clause(cmd, re, p, act, "endpoint" if act != "turn" else "relative_metric",
                                        stage=stage)
                        out = None if c is None else (c[0], c[1], p)
                style = "label"
            if out is None:
                out = self.simple(cmd, style, stage=stage, exclude=same_stage, mtype=self.choice(["endpoint", "endpoint", None]))
            if out is None:
                out = self.simple(cmd, "label", stage=stage, exclude=same_stage, mtype="endpoint")
            if out is None:
                return None
            pieces.append(out[0])
            dirs.append(out[1])
        if n == 2:
            text = f"{pieces[0]}, then {pieces[1]}" if sequential else f"{pieces[0]} and {pieces[1]}"
        else:
            cmd.tags.add("three_directives")
            text = (f"{pieces[0]} and {pieces[1]}, then {pieces[2]}" if sequential
                    else f"{pieces[0]} and {pieces[1]} and {pieces[2]}")
        # one joint moves at most once per stage, and a later stage starts from the earlier one's end
        seen = set()
        for d in dirs:
            key = (d.stage, self.v.parts[d.re.part].joint)
            if key in seen:
                return None
            seen.add(key)
        if sequential and self.v.parts[dirs[-1].re.part].joint in {self.v.parts[d.re.part].joint for d in dirs[:-1]}:
            return None
        return self._finish(cmd, text, dirs)

    def _k_anaphora(self, cmd):
        p = self.pick(lambda q: q.openable)
        if p is None:
            return None
        first = self.clause(cmd, label_expr(p), p, "open", "endpoint")
        if first is None:
            return None
        text1, d1 = first
        mt = self.choice(["endpoint", "absolute_fraction"])
        d2 = DirectiveSpec(re=RefExpr(text="it", head=d1.re.head, modifiers=list(d1.re.modifiers), ordinal=d1.re.ordinal,
                             frame=d1.re.frame, part=p.name, candidates=[p.name]), action="close", stage=2,
                  refers_to=0)
        # the second clause starts from where the first leaves the joint
        saved = dict(cmd.state)
        cmd.state[p.joint] = p.q_open
        phrase = self.magnitude(cmd, d2, p, mt)
        cmd.state = saved
        if phrase is None:
            return None
        d2.verb = "close"
        text = f"{text1}, then close it" + (f" {phrase}" if phrase else "")
        cmd.tags.add("anaphora")
        return self._finish(cmd, text, [d1, d2])

    def _k_ambiguous(self, cmd):
        groups = [ps for ps in (self.v.by_noun(n) for n in sorted(self.v.nouns()))
                  if len(ps) >= 2 and ps[0].noun not in ("handle", "body") and all(p.movable and p.own_joint for p in ps)]
        if not groups:
            return None
        ps = self.choice(groups)
        p = ps[0]
        acts = self.actions_for(p)
        if not acts:
            return None
        act = self.choice(acts)
        re = None
        if self.rng.random() < 0.4:
            # a partial name: one of two spatial words ("the left drawer" in a grid of drawers)
            two = [q for q in ps if q.label and len((label_expr(q) or RefExpr("", "")).modifiers) == 2]
            if two:
                q = self.choice(two)
                keep = self.choice(label_expr(q).modifiers)
                fits = [s.name for s in ps if s.label and label_expr(s) and keep in label_expr(s).modifiers]
                if len(fits) >= 2 and self.v.by_label(f"{keep} {p.noun}") is None:
                    re = RefExpr(text=f"the {keep} {p.noun}", head=p.noun, modifiers=[keep], candidates=fits,
                                 tags={"partial_name"})
                    cmd.tags.add("partial_name")
        if re is None:
            re = RefExpr(text=f"the {p.noun}", head=p.noun, candidates=[s.name for s in ps])
        verb, direction, pattern = self.verb(act, p, self.rng.random() < 0.4)
        d = DirectiveSpec(re=re, action=act, status="abstained", reason="ambiguous", verb=verb)
        if direction is not None and (p.jtype is JointType.PRISMATIC or direction in ("up", "down")):
            d.direction = direction
        text = pattern.format(v=verb, re=re.text)
        if act == "turn":
            d.mag = ("relative_metric", math.radians(90), "rad", False)
            text += " by 90 degrees"
        elif act in ("open", "close") and self.rng.random() < 0.4:
            v = self.choice([0.25, 0.5, 0.75])
            d.mag = ("absolute_fraction", v if act == "open" else 1.0 - v, "fraction", False)
            text += " " + fraction_of_the_way(v)
        if self.rng.random() < 0.3:
            text = self.choice(POLITE).format(c=text)
            cmd.tags.add("polite")
        return self._finish(cmd, text, [d])

    def _k_null(self, cmd):
        absent = self.v.absent_nouns()
        if not absent:
            return None
        noun = self.choice(absent)
        act = {"knob": "turn", "dial": "turn", "wheel": "turn", "button": "press", "lever": "turn"}.get(noun, "open")
        verb = {"open": "open", "turn": "turn", "press": "press"}[act]
        re = RefExpr(text=f"the {noun}", head=noun, candidates=[])
        d = DirectiveSpec(re=re, action=act, status="abstained", reason="absent", verb=verb)
        text = f"{verb} the {noun}"
        if act == "turn":
            d.mag = ("relative_metric", math.radians(90), "rad", False)
            text += " by 90 degrees"
        if self.rng.random() < 0.3:
            text = self.choice(POLITE).format(c=text)
        return self._finish(cmd, text, [d])

    def _k_reject(self, cmd):
        options = []
        pris = [p for p in self.referents if p.jtype is JointType.PRISMATIC and p.noun not in ("button", "key")]
        cont = [p for p in self.referents if p.jtype is JointType.CONTINUOUS]
        opn = [p for p in self.referents if p.openable]
        fixed = [p for p in self.v.parts.values() if not p.movable and p.noun not in ("body",) and label_expr(p)]
        if pris:
            options.append("turn_prismatic")
        if cont:
            options.append("open_continuous")
        slides = [p for p in opn if p.unit == "m"]
        if slides:
            options.append("unit")  # an angle on a sliding part (a hinged part takes a distance at its edge)
        if opn:
            options.append("range")
        if fixed:
            options.append("fixed")
        if not options:
            return None
        what = self.choice(options)
        if what == "turn_prismatic":
            p = self.choice(pris)
            re = label_expr(p)
            d = DirectiveSpec(re=re, action="turn", status="rejected", reason="incompatible", verb="turn")
            return self._finish(cmd, f"{self.choice(['turn', 'rotate'])} {re.text}", [d])
        if what == "open_continuous":
            p = self.choice(cont)
            re = label_expr(p)
            act = self.choice(["open", "close"])
            d = DirectiveSpec(re=re, action=act, status="rejected", reason="incompatible", verb=act)
            return self._finish(cmd, f"{act} {re.text}", [d])
        if what == "fixed":
            p = self.choice(fixed)
            re = label_expr(p)
            verb = "pull out" if p.noun in ("shelf", "rack", "tray") else "open"
            d = DirectiveSpec(re=re, action="open", status="rejected", reason="fixed", verb=verb,
                     direction="out" if verb == "pull out" else None)
            return self._finish(cmd, f"{verb} {re.text}", [d])
        p = self.choice(slides if what == "unit" else opn)
        re = label_expr(p)
        span = abs(p.q_open - p.q_closed)
        if what == "unit":
            val = self.choice([30, 45, 90])
            mag, phrase = ("relative_metric", math.radians(val), "rad", False), f"by {val} degrees"
            d = DirectiveSpec(re=re, action="open", status="rejected", reason="unit", verb="open", mag=mag)
            return self._finish(cmd, f"open {re.text} {phrase}", [d])
        if p.unit == "rad":
            val = int(math.ceil((math.degrees(span) + 25) / 10.0) * 10)
            mag, phrase = ("absolute_metric", math.radians(val), "rad", False), f"to {val} degrees"
        else:
            val = int(math.ceil(span * 100 + 15))
            mag, phrase = ("absolute_metric", val / 100.0, "m", False), f"to {val} cm"
        d = DirectiveSpec(re=re, action="open", status="rejected", reason="out_of_range", verb="open", mag=mag)
        return self._finish(cmd, f"open {re.text} {phrase}", [d])

    def feasible(self) -> list[str]:
        kinds = ["single", "magnitude", "paraphrase", "null", "reject", "anaphora"]
        if any(len(self.v.by_noun(p.noun)) >= 3 for p in self.referents):
            kinds.append("ordinal")
        if any(any(w in (p.label or "").split() for w in ("left", "right")) for p in self.referents):
            kinds.append("frame")
        if len(self.referents) >= 2:
            kinds += ["relational", "multi", "chain"]
        if any(len(self.v.by_noun(p.noun)) >= 2 for p in self.referents):
            kinds.append("ambiguous")
        return kinds
