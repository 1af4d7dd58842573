"""``ground``: a command on an asset → parts, joint targets, abstentions (Sec. "Directive Graph and
Structured Grounding" and "Calibrated Language-to-Joint Actuation").

The unary energy of directive i on part k is U(i, k) = λ_sem s_sem + λ_sp s_sp + λ_act s_act, the
null node scores ν_i (Eq. null_score), relation edges add λ_R P (Eq. relation_score), and the exact
assignment maximises the total under the assignment constraints (Eqs. structured_assignment,
assignment_constraints). A directive executes only when its structured margin Δ_i ≥ γ
(Eq. structured_margin); its target follows Eq. typed_target and must lie in the supported interval.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

from ..actuation.targets import convert_target
from ..asset.model import Asset
from ..config import DEFAULT_ACTUATION, DEFAULT_GROUNDING, ActuationConfig, GroundingConfig
from ..encoders.text import TextEncoder, default_text_encoder
from ..errors import GroundingError
from ..language.graph import GENERIC_HEAD, Action, Directive, DirectiveGraph, RelationType
from ..language.lexicon import COMPONENT_NOUNS
from .arrangement import DIRECTIONAL, RELATION_WORDS, describe, landmark_parts, lies_between, relation_holds
from .groups import with_group
from .question import clarifying_question, part_phrases
from .result import DirectiveResult, GroundingResult, Status, Target
from .scene import Scene, scene_for
from .scores import action_scores, null_score, relation_scores, semantic_scores, spatial_scores
from .solver import Problem, solve
from .whole import names_object, opening_parts, without_object_words

__all__ = ["ground", "actuate", "ground_many", "MODES"]

NEG = -math.inf
MODES = ("global", "independent", "norelation")
"""``global``: the full structured assignment; ``independent``: per-directive argmax with its null node,
no pairwise terms (the ablation "Independent argmax"); ``norelation``: global without relation edges."""


@dataclass
class _Node:
    """Scores of one directive over the scene's parts."""

    d: Directive
    sem: np.ndarray
    sp: np.ndarray
    act: np.ndarray
    act_reasons: list
    sense: np.ndarray
    null: float
    cfg: GroundingConfig

    @property
    def unary(self) -> np.ndarray:
        c = self.cfg
        return c.lambda_sem * self.sem + c.lambda_sp * self.sp + c.lambda_act * self.act

    @property
    def unary_without_action(self) -> np.ndarray:
        c = self.cfg
        return c.lambda_sem * self.sem + c.lambda_sp * self.sp


def _nodes(asset: Asset, graph: DirectiveGraph, scene: Scene, encoder: TextEncoder, cfg: GroundingConfig,
           state: dict[str, float], semantic_mode: str) -> list[_Node]:
    texts = [without_object_words(d.query_text, asset, scene, encoder, cfg.object_match) for d in graph.directives]
    queries = encoder.encode(texts) if texts else np.zeros((0, encoder.dim), np.float32)
    sem_all = semantic_scores(np.asarray(queries, np.float32), scene, cfg, mode=semantic_mode, texts=texts)
    k = len(scene.names)
    allowed = np.ones(k, dtype=bool)
    nodes = []
    openings = opening_parts(scene)
    for i, d in enumerate(graph.directives):
        sem = sem_all[i]
        if d.actionable and d.action in (Action.OPEN, Action.CLOSE) and not d.plural and d.refers_to is None \
                and openings.any() and names_object(texts[i], queries[i], asset, scene, encoder, cfg.object_match):
            sem = _opening_scores(scene, openings, encoder, cfg, semantic_mode, float(sem.min()))
        sp = spatial_scores(d, sem, scene, asset.graph.frame, cfg, allowed)
        if d.actionable:
            act, reasons, sense = action_scores(d, asset, scene, state)
        else:
            act, reasons, sense = np.zeros(k), [None] * k, np.ones(k)
        nodes.append(_Node(d, sem, sp, act, reasons, sense, null_score(sem, d.confidence, cfg), cfg))
    return nodes


def _opening_scores(scene: Scene, openings: np.ndarray, encoder: TextEncoder, cfg: GroundingConfig,
                    semantic_mode: str, floor: float) -> np.ndarray:
    """Semantic scores of a phrase that names the whole object: each opening scores as its own anchor
    phrase would ("door" on a door), every other part the phrase's lowest score (see ``whole``)."""
    nouns = sorted({scene.anchor_texts[o] for o in np.flatnonzero(openings)})
    by_noun = semantic_scores(np.asarray(encoder.encode(nouns), np.float32), scene, cfg, mode=semantic_mode, texts=nouns)
    return np.where(openings, by_noun.max(axis=0), floor)


def _root(graph: DirectiveGraph, i: int) -> int:
    """Follow anaphora links to the directive that carries the referring expression."""
    seen = set()
    d = graph.directives[i]
    while d.refers_to is not None and d.refers_to not in seen and 0 <= d.refers_to < len(graph.directives):
        seen.add(d.id)
        d = graph.directives[d.refers_to]
    return d.id


def _plural_members(node: _Node, taken: set[int]) -> list[int]:
    ok = np.isfinite(node.act) & np.isfinite(node.sem)
    if not ok.any():
        return []
    best = float(node.sem[ok].max())
    members = ok & (node.sem >= best - 0.05)
    if node.d.modifiers or node.d.ordinal is not None:
        sp_best = float(node.sp[members].max())
        members &= node.sp >= sp_best - 0.5
    return [int(i) for i in np.flatnonzero(members) if int(i) not in taken]


def ground(asset: Asset, command: str | DirectiveGraph, state: Mapping[str, float] | None = None, *,
           encoder: TextEncoder | None = None, config: GroundingConfig = DEFAULT_GROUNDING,
           actuation: ActuationConfig = DEFAULT_ACTUATION, solver: str = "auto", mode: str = "global",
           semantic_mode: str = "combined") -> GroundingResult:
    """Ground a command on an asset; see the module docstring for the energy.

    ``state`` is the current configuration ``{joint_name: value}`` (omitted joints are at rest).
    ``solver`` is "auto", "enumerate" or "milp"; ``mode`` one of ``MODES``.
    """
    from ..language import parse

    if mode not in MODES:
        raise GroundingError(f"mode must be one of {MODES}, got {mode!r}")
    graph = command if isinstance(command, DirectiveGraph) else parse(command)
    encoder = encoder or default_text_encoder()
    try:
        initial = asset.graph.configuration(state)
    except Exception as exc:
        raise GroundingError(f"bad state: {exc}") from None
    scene = scene_for(asset, encoder)
    if not scene.names:
        raise GroundingError("the asset has no parts with geometry to ground on")
    nodes = _nodes(asset, graph, scene, encoder, config, initial, semantic_mode)
    n_dir = len(nodes)
    k = len(scene.names)
    root = [_root(graph, i) for i in range(n_dir)]
    plural = {i for i in range(n_dir) if nodes[root[i]].d.plural and nodes[i].d.actionable}
    groups = _group_landmarks(graph, nodes, root) if mode == "global" else {}
    variables = [i for i in range(n_dir) if root[i] == i and i not in plural and i not in groups]
    var_of = {i: v for v, i in enumerate(variables)}

    # Unary terms; tied anaphora add their action compatibility to the referent's variable.
    unary = []
    for i in variables:
        u = nodes[i].unary.copy() if nodes[i].d.actionable else nodes[i].unary_without_action.copy()
        for t in range(n_dir):
            if t != i and root[t] == i and t not in plural and nodes[t].d.actionable:
                u = u + config.lambda_act * nodes[t].act
        unary.append(np.append(u, nodes[i].null))
    pairwise: list[tuple[int, int, np.ndarray]] = []
    if mode != "independent":
        def stage_users(i):
            return {(nodes[t].d.stage) for t in range(n_dir) if root[t] == i and nodes[t].d.actionable}

        for a in range(len(variables)):
            for b in range(a + 1, len(variables)):
                ia, ib = variables[a], variables[b]
                conflict = bool(stage_users(ia) & stage_users(ib))
                excl = ib in nodes[ia].d.exclude or ia in nodes[ib].d.exclude or \
                    any(root[x] in (ia, ib) for x in nodes[ia].d.exclude + nodes[ib].d.exclude if 0 <= x < n_dir)
                if conflict or excl:
                    m = np.zeros((k + 1, k + 1))
                    m[np.arange(k), np.arange(k)] = NEG
                    pairwise.append((a, b, m))
        if mode == "global":
            for rel in graph.relations:
                s, t = root[rel.source], root[rel.target]
                r = rel.relation
                if r is RelationType.BETWEEN:
                    r = RelationType.NEXT_TO
                if s in var_of and groups.get(t):  # a plural landmark: one box, a unary term on the source
                    p = relation_scores(with_group(scene, groups[t]), r, asset.graph.frame, rel.frame, config)
                    p = p[:k, k] * config.lambda_rel
                    p[groups[t]] = NEG  # "the drawer left of the drawers" is not one of them
                    unary[var_of[s]][:k] += p
                    continue
                if s not in var_of or t not in var_of or s == t:
                    continue
                own = r is RelationType.ATTACHED_TO and nodes[s].d.head in COMPONENT_NOUNS
                p = relation_scores(scene, r, asset.graph.frame, rel.frame, config, allow_self=own) * config.lambda_rel
                m = np.zeros((k + 1, k + 1))
                m[:k, :k] = p
                pairwise.append((var_of[s], var_of[t], m))
    sol = solve(Problem(unary, pairwise), method=solver)

    chosen: dict[int, int | None] = {}
    by_dir: dict[int, DirectiveResult] = {}
    for v, i in enumerate(variables):
        node = nodes[i]
        opt = sol.assignment[v]
        margin = sol.margin(v)
        marg = sol.marginals[v]
        d = node.d
        blocked = _blocked_referent(node, opt, k)
        if blocked is not None:
            chosen[i] = None
            r = _result(d, Status.REJECTED, scene, asset, blocked, margin)
            r.joint = scene.joints[blocked]
            r.reason = f"{_what(asset, scene, blocked)}: {node.act_reasons[blocked]}"
            by_dir[i] = r
        elif opt < k and margin >= config.gamma:
            chosen[i] = opt
            by_dir[i] = _result(d, Status.EXECUTED, scene, asset, opt, margin)
        elif opt < k:
            chosen[i] = None
            ranked = [int(o) for o in np.argsort(-marg[:k], kind="stable")
                      if np.isfinite(marg[o]) and marg[o] >= sol.energy - max(10 * config.gamma, 0.05)][:6]
            if len(ranked) < 2:
                ranked = [int(o) for o in np.argsort(-marg[:k], kind="stable") if np.isfinite(marg[o])][:2]
            q = clarifying_question(d.head, ranked, scene, asset.graph.frame, d.frame)
            r = _result(d, Status.ABSTAINED, scene, asset, None, margin)
            r.candidates = [scene.names[o] for o in ranked]
            r.question = q
            r.reason = "ambiguous: several parts fit equally well"
            by_dir[i] = r
        else:
            chosen[i] = None
            by_dir[i] = _null_result(node, scene, asset, margin)
    if mode == "global" and math.isfinite(config.gamma):  # γ = −∞ is a forced choice: nothing abstains
        _enforce_arrangements(graph, nodes, root, var_of, groups, unary, sol.assignment, chosen, by_dir, scene,
                              asset, config)
    # Tied directives copy their referent's outcome (with their own action and stage).
    for t in range(n_dir):
        if t in by_dir or t in plural or root[t] not in by_dir:
            continue
        base = by_dir[root[t]]
        d = nodes[t].d
        opt = chosen.get(root[t])
        if opt is not None and not np.isfinite(nodes[t].act[opt]):
            r = _result(d, Status.REJECTED, scene, asset, opt, base.margin)
            r.reason = f"{_what(asset, scene, opt)}: {nodes[t].act_reasons[opt]}"
        else:
            r = _result(d, base.status, scene, asset, opt, base.margin)
            r.candidates, r.question, r.reason = list(base.candidates), base.question, base.reason
        by_dir[t] = r
        chosen[t] = opt if r.status is Status.EXECUTED else None
    # Actuation, stage by stage from the configuration the previous stage left.
    config_now = dict(initial)
    stage_cfgs = []
    final_results: list[DirectiveResult] = []
    for stage in sorted({nd.d.stage for nd in nodes}) or [1]:
        start = dict(config_now)
        used_joints: set[str] = set()
        taken = {chosen[i] for i in range(n_dir) if chosen.get(i) is not None and nodes[i].d.stage == stage
                 and nodes[i].d.actionable}
        for i in range(n_dir):
            node = nodes[i]
            if node.d.stage != stage:
                continue
            if root[i] in groups or i not in by_dir and i not in plural:
                # a plural landmark, or a reference back to a plural order ("the door next to them")
                members = groups.get(root[i]) or _plural_members(nodes[root[i]], set())
                final_results += _group_results(node, members, scene, asset)
                continue
            if i in plural:
                excl: set[int] | None = set()
                for x in nodes[root[i]].d.exclude + node.d.exclude:
                    if not 0 <= x < n_dir:
                        continue
                    got = set(groups.get(root[x], [])) | ({chosen.get(root[x])} - {None})
                    excl = None if not got or excl is None else excl | got  # "except the top one"
                related = any(root[r.source] == root[i] for r in graph.relations)
                final_results += _expand_plural(node, nodes[root[i]], asset, scene, start, config_now,
                                                used_joints, taken, excl, related, actuation)
                continue
            r = by_dir[i]
            if r.status is Status.EXECUTED and node.d.actionable:
                _actuate(r, node, chosen[i], asset, scene, start, config_now, used_joints, actuation)
            final_results.append(r)
        stage_cfgs.append(dict(config_now))
    final_results.sort(key=lambda r: r.id)
    return GroundingResult(graph.command, final_results, initial, stage_cfgs, parsed=graph, solver=sol.solver)


def _group_landmarks(graph: DirectiveGraph, nodes: list[_Node], root: list[int]) -> dict[int, list[int]]:
    """Reference-only plurals that name a group, and their members: landmarks of directional relations
    only ("right of the knobs": beyond the row) and exclusions ("all doors but the left ones").
    "On the handles", "next to the doors" mean any one member, so those stay one-part variables, as
    does a plural whose words match nothing clearly."""
    out = {}
    for i, node in enumerate(nodes):
        if root[i] != i or not node.d.plural or node.d.actionable or _means_everything(node.d) or any(
                root[t] == i and nodes[t].d.actionable for t in range(len(nodes))):
            continue
        rels = [r.relation for r in graph.relations if root[r.target] == i]
        excluded = any(i in (root[x] for x in nd.d.exclude if 0 <= x < len(nodes)) for nd in nodes)
        if not excluded and (not rels or not all(r in DIRECTIONAL for r in rels)):
            continue
        members = [m for m in _plural_members(node, set()) if np.isfinite(node.sem[m])]
        if len(members) > 1 and max(float(node.unary_without_action[m]) for m in members) >= node.null:
            out[i] = members
    return out


def _group_results(node: _Node, members: list[int], scene: Scene, asset: Asset) -> list[DirectiveResult]:
    """One executed reference per member of a plural landmark, or why nothing matched."""
    if not members:
        return [_null_result(node, scene, asset, None)]
    return [_result(node.d, Status.EXECUTED, scene, asset, m, None) for m in sorted(members, key=lambda m: scene.names[m])]


def _enforce_arrangements(graph: DirectiveGraph, nodes: list[_Node], root: list[int], var_of: dict[int, int],
                          groups: dict[int, list[int]], unary: list[np.ndarray], assignment, chosen: dict,
                          by_dir: dict, scene: Scene, asset: Asset, cfg: GroundingConfig) -> None:
    """Abstain where the arrangement a relation describes is not on the asset (see ``arrangement``)."""
    k = len(scene.names)
    for rel in graph.relations:
        s, t = root[rel.source], root[rel.target]
        group = groups.get(t)
        if s not in var_of or (t not in var_of and not group) or s == t:
            continue
        node = nodes[s]  # its words alone: a plural landmark's relation term is in the solver's unary
        base, u_s = by_dir[s], np.append(node.unary if node.d.actionable else node.unary_without_action, node.null)
        if base.status is Status.EXECUTED:
            sources = [chosen[s]]
        elif base.status is Status.ABSTAINED and assignment[var_of[s]] < k:
            sources = [scene.names.index(c) for c in base.candidates]
        elif base.status is Status.ABSTAINED and u_s[:k].max() > u_s[k]:
            sources = landmark_parts(u_s[:k], cfg.gamma)  # its null won, yet its words fit parts
        else:
            continue
        head = node.d.head.split()[-1] if node.d.head else ""
        if rel.relation is not RelationType.ATTACHED_TO and assignment[var_of[s]] < k and \
                all(u_s[a] < u_s[k] and scene.anchor_texts[a].split()[-1:] != [head] for a in sources):
            # The relation chose parts the words do not fit ("the drawer below the knobs" on an oven
            # without drawers picked its door): nothing on the asset matches. (Attachment may: in
            # "the right drawer handle" it is what makes "handle" the drawer's handle.)
            by_dir[s], chosen[s] = _null_result(node, scene, asset, base.margin), None
            continue
        r = rel.relation
        src, mark = nodes[s].d, nodes[t].d
        words = f"{src.head} {RELATION_WORDS[r]} {describe(mark)}"
        if group:
            u_t, marks, where = None, [], with_group(scene, group)
            holds = any(relation_holds(where, r, asset.graph.frame, rel.frame, a, k) for a in sources)
        else:
            u_t, marks = _marks(t, unary[var_of[t]], nodes, chosen, k, cfg)
            if u_t is None:
                continue  # the landmark's words match no part: its own result says so
            if r is not RelationType.BETWEEN:
                holds = any(relation_holds(scene, r, asset.graph.frame, rel.frame, a, b) for a in sources for b in marks)
            else:  # two edges from one source: check the pair once
                other = next((root[q.target] for q in graph.relations if q.relation is RelationType.BETWEEN
                              and root[q.source] == s and root[q.target] != t and root[q.target] in var_of), None)
                if other is None or other < t:
                    continue
                u_o, marks_o = _marks(other, unary[var_of[other]], nodes, chosen, k, cfg)
                if u_o is None:
                    continue
                pairs = [(b, c) for b in marks for c in marks_o if b != c]
                # Both landmarks on one part (a misread "centre drawer"): nothing to test, the score ranked.
                same = chosen.get(t) is not None and chosen.get(t) == chosen.get(other)
                holds = same or not pairs or any(lies_between(scene, asset.graph.frame, rel.frame, a, b, c)
                                                 for a in sources for b, c in pairs)
                words = f"{src.head} between {describe(mark)} and {describe(nodes[other].d)}"
                marks = []  # two landmarks: neither is re-pointed below
        if holds:
            continue
        options = list(sources[:2])
        if r is RelationType.ATTACHED_TO and src.head in COMPONENT_NOUNS and len(marks) == 1 \
                and np.isfinite(nodes[s].act[marks[0]]):
            options.insert(0, marks[0])  # "open the right door handle" on a door without one: the door
        options = list(dict.fromkeys(options))
        out = _result(src, Status.ABSTAINED, scene, asset, None, base.margin)
        out.candidates = [scene.names[o] for o in options]
        out.reason = f"no {words} on this asset"
        labels = [asset.graph.parts[n].label or a for n, a in zip(scene.names, scene.anchor_texts)]
        named = part_phrases(options, scene, asset.graph.frame, src.frame, names=labels, among_all=True)
        out.question = f"I found no {words}. Did you mean {' or '.join(named)}?"
        by_dir[s], chosen[s] = out, None
        if not mark.actionable and not group and marks:
            if len(marks) == 1:
                gap = float(u_t[marks[0]] - np.max(np.delete(u_t, marks[0])))
                by_dir[t], chosen[t] = _result(mark, Status.EXECUTED, scene, asset, marks[0], gap), marks[0]
            elif chosen.get(t) not in marks:
                lm = _result(mark, Status.ABSTAINED, scene, asset, None, by_dir[t].margin)
                lm.candidates = [scene.names[o] for o in marks]
                lm.reason, lm.question = out.reason, out.question
                by_dir[t], chosen[t] = lm, None


def _marks(t: int, u_t: np.ndarray, nodes: list[_Node], chosen: dict, k: int, cfg: GroundingConfig):
    """(unary, parts) a landmark's own words pick (see ``arrangement.landmark_parts``); (None, [])
    when they match no part. A bare noun names a kind, so the relation may pick its member."""
    if not u_t[:k].max() > u_t[k]:
        return None, []
    marks = landmark_parts(u_t[:k], cfg.gamma)
    lm = nodes[t].d
    if chosen.get(t) is not None and not lm.modifiers and lm.ordinal is None:
        marks.append(chosen[t])
    return u_t, marks


def _blocked_referent(node: _Node, opt: int, k: int) -> int | None:
    """The part the words name best, when only the action keeps it from winning ("turn the drawer").

    Executing on another kind of part instead would act on something the user did not name, so the
    directive is rejected with the reason the named part cannot do it.
    """
    if not node.d.actionable:
        return None
    named = int(np.argmax(node.unary_without_action))
    if np.isfinite(node.act[named]) or node.unary_without_action[named] <= node.null:
        return None
    if opt < k and node.sem[opt] >= node.sem[named] - 0.05:
        return None  # a part of the same kind can do it
    return named


def _what(asset: Asset, scene: Scene, opt: int) -> str:
    label = asset.graph.parts[scene.names[opt]].label
    return f"the {label}" if label else f"part {scene.names[opt]}"


def _result(d: Directive, status: Status, scene: Scene, asset: Asset, opt: int | None, margin) -> DirectiveResult:
    part = None if opt is None else scene.names[opt]
    joint = None if opt is None or not d.actionable else scene.joints[opt]
    return DirectiveResult(
        id=d.id, text=d.text, action=None if d.action is None else d.action.value, status=status, part=part,
        joint=joint, target=None, stage=d.stage, margin=None if margin is None or not math.isfinite(margin) else float(margin),
        candidates=[] if part is None else [part], actionable=d.actionable,
        label=None if part is None else asset.graph.parts[part].label)


def _null_result(node: _Node, scene: Scene, asset: Asset, margin) -> DirectiveResult:
    """A directive whose null node won: rejected when the part exists but cannot do the action, else
    abstained because nothing on the asset matches."""
    d = node.d
    u = node.unary_without_action
    best = int(np.argmax(u))
    if d.actionable and not np.isfinite(node.act[best]) and u[best] > node.null:
        r = _result(d, Status.REJECTED, scene, asset, best, margin)
        r.joint = scene.joints[best]
        r.reason = f"{_what(asset, scene, best)}: {node.act_reasons[best]}"
        return r
    r = _result(d, Status.ABSTAINED, scene, asset, None, margin)
    ranked = [int(o) for o in np.argsort(-node.sem, kind="stable")][:3]
    r.candidates = [scene.names[o] for o in ranked]
    names = list(dict.fromkeys(scene.anchor_texts[o] for o in ranked))
    if d.action is None and d.actionable:
        r.reason = f"I do not know how to '{d.verb or 'do that'}'"
        r.question = f"What should I do with {d.text}: open, close, turn or press it?"
    else:
        r.reason = f"nothing on this asset matches '{d.text}'"
        r.question = (f"I could not find {d.text}. Did you mean "
                      + (" or ".join(f"the {n}" for n in names[:3]) if names else "another part") + "?")
    return r


def _actuate(r: DirectiveResult, node: _Node, opt: int, asset: Asset, scene: Scene, start: dict,
             config_now: dict, used: set[str], act_cfg: ActuationConfig) -> None:
    d = node.d
    jn = scene.joints[opt]
    j = asset.graph.joint(jn)
    named = d.text and d.text.lower() not in ("it", "them", "that", "this") and not _means_everything(d)
    what = d.text if named else _what(asset, scene, opt)
    if d.action is None:
        r.status, r.reason = Status.ABSTAINED, f"I do not know how to '{d.verb or 'do that'}'"
        r.question = f"What should I do with {what}: open, close, turn or press it?"
        return
    if jn in used:
        r.status, r.reason = Status.REJECTED, f"{what} is already being moved in this stage"
        return
    dec = scene.endpoints.get(jn)
    known = dec is not None and dec.margin >= act_cfg.endpoint_margin
    if d.action in (Action.OPEN, Action.CLOSE) and not known:
        r.status = Status.ABSTAINED
        r.reason = f"cannot tell which way {what} opens (endpoint margin {0.0 if dec is None else dec.margin:.2f})"
        r.question = f"Which position of {what} is open?"
        return
    q_closed = dec.q_closed(j) if known else None
    q_open = dec.q_open(j) if known else None
    sense = int(node.sense[opt])
    if d.action is Action.PRESS and known:
        sense = -1  # pressing pushes towards the housed (closed) end; convert_target maps σ = −1 there
    out = convert_target(d, j, start[jn], q_closed=q_closed, q_open=q_open, sense=sense, what=what)
    if out.value is None:
        r.status, r.reason = Status.REJECTED, out.reason
        return
    r.target = Target(out.value, out.openness, j.unit)
    config_now[jn] = out.value
    used.add(jn)


_EVERYTHING_WORDS = frozenset({"everything", "all", "every", "each", "anything", "whole", "entire"})


def _means_everything(d: Directive) -> bool:
    """ "close everything", "open all of it": a plural without a noun, antecedent or qualifier."""
    return d.plural and d.head == GENERIC_HEAD and d.refers_to is None and not d.modifiers and \
        d.ordinal is None and bool(_EVERYTHING_WORDS & set(d.text.lower().split()))


def _one_per_joint(members: list[int], asset: Asset, scene: Scene) -> list[int]:
    """One part per driving joint, the joint's own child first (the door, not the handle fixed to it)."""
    def own(m):
        return asset.graph.joint(scene.joints[m]).child != scene.names[m]

    out, seen = [], set()
    for m in sorted(members, key=own):
        if scene.joints[m] not in seen:
            seen.add(scene.joints[m])
            out.append(m)
    return out


def _expand_plural(node: _Node, source: _Node, asset: Asset, scene: Scene, start: dict, config_now: dict,
                   used: set[str], taken: set[int], excluded: set[int] | None, related: bool,
                   act_cfg: ActuationConfig) -> list[DirectiveResult]:
    """A plural directive ("all drawers", "both doors", "them") acts on every matching part, except
    the parts it excludes ("except the top one") and the joints other directives of the stage move."""
    d = node.d
    if excluded is None:  # "everything except the left one" where nothing is the left one
        r = _result(d, Status.ABSTAINED, scene, asset, None, None)
        r.reason = f"cannot tell what '{d.text}' leaves out"
        r.question = "Which part should I leave out?"
        return [r]
    busy = {scene.joints[m] for m in taken}
    everything = _means_everything(source.d) and not related
    if everything and d.action not in (Action.OPEN, Action.CLOSE):
        r = _result(d, Status.ABSTAINED, scene, asset, None, None)
        r.reason = f"'{d.text}' is understood with open and close only"
        r.question = f"Which part should I {d.verb or (d.action.value if d.action else 'move')}?"
        return [r]
    if everything:  # everything that opens and closes: doors, lids, drawers with known ends
        known = {j for j, e in scene.endpoints.items() if e.margin >= act_cfg.endpoint_margin}
        openings = opening_parts(scene)
        members = [m for m in range(len(scene.names)) if openings[m] and scene.joints[m] in known]
    else:
        members = _plural_members(source, set())
    members = _one_per_joint([m for m in members if np.isfinite(node.act[m]) and scene.joints[m] not in busy],
                             asset, scene)
    best_u = max((float(source.unary_without_action[m]) for m in members), default=-math.inf)
    if not members or (best_u < source.null and not everything):
        r = _null_result(node, scene, asset, None)
        return [r]
    want = source.d.count  # "both drawers but the left one": both counts before the exception
    if want is not None and want != len(members):
        r = _result(d, Status.ABSTAINED, scene, asset, None, None)
        r.candidates = [scene.names[m] for m in members]
        r.reason = f"'{d.text}' asks for {want} parts but {len(members)} match"
        r.question = (f"There {'is' if len(members) == 1 else 'are'} {len(members)} matching "
                      f"part{'' if len(members) == 1 else 's'} ({', '.join(r.candidates)}); which {want} do you mean?")
        return [r]
    left_out = {scene.joints[m] for m in excluded}
    members = [m for m in members if scene.joints[m] not in left_out]
    if not members:
        return [_null_result(node, scene, asset, None)]
    out = []
    for m in sorted(members, key=lambda m: scene.names[m]):
        r = _result(d, Status.EXECUTED, scene, asset, m, None)
        _actuate(r, node, m, asset, scene, start, config_now, used, act_cfg)
        out.append(r)
    return out


def ground_many(asset: Asset, commands: Sequence[str], state: Mapping[str, float] | None = None,
                **options) -> list[GroundingResult]:
    """Ground many commands on one asset (the scene and embeddings are computed once)."""
    return [ground(asset, c, state=state, **options) for c in commands]


def actuate(asset: Asset, commands: Sequence[str], state: Mapping[str, float] | None = None,
            **options) -> np.ndarray:
    """Final configurations of a batch of commands: (len(commands), movable joints) float64, columns in
    ``asset.movable_joint_names`` order. Directives that abstain or are rejected leave joints unchanged."""
    names = asset.movable_joint_names
    out = np.zeros((len(commands), len(names)))
    for row, res in enumerate(ground_many(asset, commands, state=state, **options)):
        cfg = res.configuration
        out[row] = [cfg[n] for n in names]
    return out
