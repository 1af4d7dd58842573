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
from dataclasses import replace
from typing import Mapping, Sequence

import numpy as np

from ..asset.model import Asset
from ..config import DEFAULT_ACTUATION, DEFAULT_GROUNDING, ActuationConfig, GroundingConfig
from ..encoders.text import TextEncoder, default_text_encoder
from ..errors import GroundingError
from ..language.graph import Action, DirectiveGraph, RelationType
from ..language.lexicon import COMPONENT_NOUNS
from ..language.which import WHICH
from .conditions import condition_gate, mark_conditions, quantified_gate
from .either import settle_alternatives
from .groups import group_relation_features
from .nodes import Node, apart_pairs, build_nodes, goes_to_an_end, on_the_object, root_of
from .outcome import (PRONOUN_TEXTS, actuate_part, null_result, one_per_joint, part_name, rejected_name, result,
                      sole_mover)
from .part_names import regions_as_parts
from .plural import (expand_plural, group_landmarks, group_results, landmark_of_members, plural_members,
                     relation_filter, unnamed_exception)
from .question import clarifying_question, part_phrases, spoken_list
from .result import DirectiveResult, GroundingResult, Status
from .scene import carries, scene_for
from .scores import relation_scores
from .sequence import in_turn_steps
from .solver import Problem, solve
from .states import not_there, state_word
from .verify import enforce_arrangements

__all__ = ["ground", "actuate", "ground_many", "MODES"]

NEG = -math.inf
MODES = ("global", "independent", "norelation")
"""``global``: the full structured assignment; ``independent``: per-directive argmax with its null node,
no pairwise terms (the ablation "Independent argmax"); ``norelation``: global without relation edges."""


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
    graph = regions_as_parts(graph, asset, scene)  # "the bottom compartment": the part that closes it
    res = _ground_settled(asset, graph, scene, encoder, config, actuation, solver, mode, semantic_mode, initial)
    repointed = _repointed(graph, res)
    if repointed is not None:  # "take out the milk, then close it": it is the fridge
        res = _ground_settled(asset, repointed, scene, encoder, config, actuation, solver, mode, semantic_mode,
                              initial)
        res.parsed = graph
    return res


def _ground_settled(asset: Asset, graph: DirectiveGraph, scene, encoder: TextEncoder, config: GroundingConfig,
                    actuation: ActuationConfig, solver: str, mode: str, semantic_mode: str,
                    initial: dict) -> GroundingResult:
    """Ground ``graph`` until the stage starts its later stages read stop changing (see below)."""
    # A state word or a direction of motion in a later stage ("open the left door, then close the open
    # doors", "lift the seat, then put it down") is read in the configuration the earlier stages leave;
    # that depends on their grounding, so ground again with the stage starts the last pass produced
    # until they stop changing. (An open / close all the way that the assignment leaves tied is settled
    # when its stage starts, in the same pass: ``_away_from_the_end``.)
    later = {d.stage for d in graph.directives if state_word(d) is not None or d.direction is not None} - \
        {min(d.stage for d in graph.directives)} if graph.directives else set()
    stage_states: dict[int, dict] = {st: initial for st in later}
    previous = None  # (the last pass's nodes, the stages whose start it got wrong)
    for _ in range(STATE_PASSES):
        res, nodes, starts = _ground_pass(asset, graph, scene, encoder, config, actuation, solver, mode,
                                          semantic_mode, initial, stage_states, previous)
        found = {st: starts[st] for st in later}
        if found == stage_states:
            break
        previous = (nodes, {st for st in later if found[st] != stage_states[st]})  # rebuild only those stages
        stage_states = found
    return res


_NOT_FOUND = "nothing on this asset matches"


def _repointed(graph: DirectiveGraph, res: GroundingResult) -> DirectiveGraph | None:
    """The graph with each bare pronoun whose antecedent names nothing on the asset pointed at the
    order before that antecedent ("open the fridge, take out the milk, then close it": the milk is not
    part of the fridge, so "it" is the fridge); None when there is none to repoint. Only an antecedent
    said in an earlier clause than the pronoun, and only to an order that found a part or asked which."""
    by_id = {r.id: r for r in res.directives}
    ds = graph.directives
    changed = []
    for d in ds:
        if d.refers_to is None or d.text.lower() not in PRONOUN_TEXTS:
            continue
        ante = by_id.get(d.refers_to)
        if ante is None or not (ante.reason or "").startswith(_NOT_FOUND) or ds[d.refers_to].stage >= d.stage:
            continue
        earlier = [e for e in ds[: d.refers_to] if e.actionable and e.refers_to is None
                   and e.stage < ds[d.refers_to].stage and not (by_id[e.id].reason or "").startswith(_NOT_FOUND)]
        if earlier:
            changed.append((d.id, earlier[-1].id))
    if not changed:
        return None
    new = {i: e for i, e in changed}
    return replace(graph, directives=[replace(d, refers_to=new[d.id], head=ds[new[d.id]].head) if d.id in new else d
                                      for d in ds])


STATE_PASSES = 3
"""Groundings at most per command while later stages' state words and directions settle; each stage
reads the configuration its predecessors left, so stage s settles by pass s."""


def _ground_pass(asset: Asset, graph: DirectiveGraph, scene, encoder: TextEncoder, config: GroundingConfig,
                 actuation: ActuationConfig, solver: str, mode: str, semantic_mode: str, initial: dict,
                 stage_states: dict[int, dict], previous=None) -> tuple[GroundingResult, list[Node], dict[int, dict]]:
    """One grounding of the whole command, reading state words and directions at ``stage_states`` (see
    ``build_nodes``); ``previous`` is (the last pass's nodes, the stages whose start changed), whose
    other nodes are kept. Returns the result, the nodes and the configuration each parsed stage
    started from."""
    nodes = build_nodes(asset, graph, scene, encoder, config, initial, semantic_mode, stage_states=stage_states,
                        endpoint_margin=actuation.endpoint_margin, reuse=previous)
    n_dir = len(nodes)
    k = len(scene.names)
    root = [root_of(graph, i) for i in range(n_dir)]
    plural = {i for i in range(n_dir) if nodes[root[i]].d.plural and nodes[i].d.actionable}
    groups = group_landmarks(graph, nodes, root) if mode == "global" else {}
    variables = [i for i in range(n_dir) if root[i] == i and i not in plural and i not in groups]
    var_of = {i: v for v, i in enumerate(variables)}

    # Unary terms; tied anaphora add their action compatibility to the referent's variable.
    unary = []
    for i in variables:
        u = nodes[i].unary.copy() if nodes[i].d.actionable else nodes[i].unary_without_action.copy()
        for t in range(n_dir):
            if t != i and root[t] == i and t not in plural and nodes[t].d.actionable:
                # An action the part cannot do does not hide it: "open the drawer, then turn it" is
                # the drawer, and "turn it" is rejected with the reason.
                u = u + config.lambda_act * np.where(np.isfinite(nodes[t].act), nodes[t].act, 0.0)
        unary.append(np.append(u, nodes[i].null))
    pairwise: list[tuple[int, int, np.ndarray]] = []
    if mode != "independent":
        def stage_users(i):
            return {(nodes[t].d.stage) for t in range(n_dir) if root[t] == i and nodes[t].d.actionable}

        apart = apart_pairs(graph, root)  # "between A and B": A and B are two parts
        for a in range(len(variables)):
            for b in range(a + 1, len(variables)):
                ia, ib = variables[a], variables[b]
                conflict = bool(stage_users(ia) & stage_users(ib)) or frozenset((ia, ib)) in apart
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
                    phi, allowed = group_relation_features(scene, groups[t], r, asset.graph.frame, rel.frame)
                    p = (phi @ np.asarray(config.g_r, dtype=np.float64)) * config.lambda_rel
                    unary[var_of[s]][:k] += np.where(allowed, p, NEG)
                    continue
                if s not in var_of or t not in var_of or s == t:
                    continue
                if on_the_object(nodes[t], r):
                    continue  # "the handle on the fridge" is "the handle"; "right of the desk" a side word
                own = r is RelationType.ATTACHED_TO and (nodes[s].d.head in COMPONENT_NOUNS or
                                                         nodes[t].d.head in COMPONENT_NOUNS)
                p = relation_scores(scene, r, asset.graph.frame, rel.frame, config, allow_self=own) * config.lambda_rel
                if own:
                    noun = nodes[s].d.head if nodes[s].d.head in COMPONENT_NOUNS else nodes[t].d.head
                    # a part is its own component unless its mesh is listed without one (no knob on a door)
                    without = np.array([carries(scene, o, noun) is False for o in range(k)], dtype=bool)
                    p[np.diag_indices(k)] = np.where(without, NEG, np.diag(p))
                m = np.zeros((k + 1, k + 1))
                m[:k, :k] = p
                pairwise.append((var_of[s], var_of[t], m))
    sol = solve(Problem(unary, pairwise), method=solver)

    chosen: dict[int, int | None] = {}
    by_dir: dict[int, DirectiveResult] = {}
    tied: dict[int, tuple[list[int], list[int]]] = {}  # open / close all the way: (tied parts, listed parts)
    for v, i in enumerate(variables):
        node = nodes[i]
        opt = sol.assignment[v]
        margin = sol.margin(v)
        marg = sol.marginals[v]
        d = node.d
        blocked = _blocked_referent(node, opt, k)
        if blocked is not None:
            chosen[i] = None
            r = result(d, Status.REJECTED, scene, asset, blocked, margin)
            r.joint = scene.joints[blocked]
            r.reason = f"{rejected_name(node, asset, scene, blocked)}: {node.act_reasons[blocked]}"
            by_dir[i] = r
        elif opt < k and margin >= config.gamma:
            chosen[i] = opt
            by_dir[i] = result(d, Status.EXECUTED, scene, asset, opt, margin)
        elif opt < k:
            chosen[i] = None
            band = max(10 * config.gamma, 0.05)
            beside = _with_settled_neighbours(v, unary, pairwise, sol, config.gamma)
            ranked = [int(o) for o in np.argsort(-marg[:k], kind="stable")
                      if np.isfinite(marg[o]) and marg[o] >= sol.energy - band
                      and beside[o] >= beside[opt] - band][:6]
            if len(ranked) < 2:
                ranked = [int(o) for o in np.argsort(-marg[:k], kind="stable") if np.isfinite(marg[o])][:2]
            if node.state is None and goes_to_an_end(d):  # settled at its stage's start ("close the door")
                tied[i] = ([o for o in range(k) if np.isfinite(marg[o]) and marg[o] >= sol.energy - config.gamma],
                           ranked)
            by_dir[i] = _ambiguous(d, ranked, margin, scene, asset)
        else:
            lone = None if any(i in (root[r.source], root[r.target]) for r in graph.relations) else \
                sole_mover(node, scene, asset)
            chosen[i] = None if lone is None else lone[0]
            by_dir[i] = (null_result(node, scene, asset, margin) if lone is None else
                         result(d, Status.EXECUTED, scene, asset, lone[0], lone[1]))
    if mode == "global" and math.isfinite(config.gamma):  # γ = −∞ is a forced choice: nothing abstains
        enforce_arrangements(graph, nodes, root, var_of, groups, unary, sol.assignment, chosen, by_dir, scene,
                             asset, config, encoder)
    # Tied directives copy their referent's outcome (with their own action and stage).
    for t in range(n_dir):
        if t in by_dir or t in plural or root[t] not in by_dir:
            continue
        base = by_dir[root[t]]
        d = nodes[t].d
        opt = chosen.get(root[t])
        if opt is not None and not np.isfinite(nodes[t].act[opt]):
            r = result(d, Status.REJECTED, scene, asset, opt, base.margin)
            r.reason = f"{part_name(asset, scene, opt)}: {nodes[t].act_reasons[opt]}"
        else:
            r = result(d, base.status, scene, asset, opt, base.margin)
            r.candidates, r.question, r.reason = list(base.candidates), base.question, base.reason
        by_dir[t] = r
        chosen[t] = opt if r.status is Status.EXECUTED else None
    settle_alternatives(nodes, by_dir, chosen, scene, asset)  # "the left door or the right door": one of them
    # A plural landmark that means any one of its members ("the door next to the drawers") is not
    # asked about when the assignment could not settle it: the question is which door, not which drawer.
    listed = {i: plural_members(nodes[i], set()) for i in variables
              if nodes[i].d.plural and not nodes[i].d.actionable and by_dir[i].status is Status.ABSTAINED
              and by_dir[i].question is not None and not any(root[t] == i and t != i for t in range(n_dir))}
    # Actuation, stage by stage from the configuration the previous stage left.
    config_now = dict(initial)
    stage_cfgs = []
    starts: dict[int, dict] = {}
    in_turn = {nd.d.id for nd in nodes if nd.d.in_turn}
    final_results: list[DirectiveResult] = []
    for stage in sorted({nd.d.stage for nd in nodes}) or [1]:
        start = dict(config_now)
        starts[stage] = start
        first = len(final_results)
        used_joints: set[str] = set()
        taken = {chosen[i] for i in range(n_dir) if chosen.get(i) is not None and nodes[i].d.stage == stage
                 and nodes[i].d.actionable}
        for i in range(n_dir):
            node = nodes[i]
            if node.d.stage != stage:
                continue
            gate = _gate(i, nodes, root, chosen, by_dir, asset, scene, start, actuation)
            if gate is not None:  # "… only if the drawer is closed", and it is not
                final_results.append(gate)
                continue
            if root[i] in groups or root[i] in listed or i not in by_dir and i not in plural:
                # a plural landmark, or a reference back to a plural order ("the door next to them")
                members = groups.get(root[i]) or listed.get(root[i]) or plural_members(nodes[root[i]], set())
                final_results += group_results(node, members, scene, asset)
                continue
            if i in plural:
                excl: set[int] | None = set()
                unnamed = None
                for x in nodes[root[i]].d.exclude + node.d.exclude:
                    if not 0 <= x < n_dir:
                        continue
                    if unnamed_exception(nodes[x].d):
                        excl, unnamed = None, nodes[x]
                        continue
                    got = set(groups.get(root[x], [])) | ({chosen.get(root[x])} - {None})
                    if not got and x < i:  # "the top two drawers halfway and the rest fully": what it acted on
                        got = {scene.names.index(r.part) for r in final_results
                               if r.id == x and r.part in scene.names and r.status is not Status.ABSTAINED}
                    excl = None if not got or excl is None else excl | got  # "except the top one"
                keep = relation_filter(root[i], graph, nodes, root, groups, chosen, by_dir)
                final_results += expand_plural(node, nodes[root[i]], asset, scene, start, config_now,
                                               used_joints, taken, excl, keep, actuation, unnamed,
                                               _matched(i, graph, nodes, root, chosen), initial)
                continue
            r = by_dir[i]
            lm = None if r.status is Status.EXECUTED else \
                landmark_of_members(i, graph, nodes, root, final_results, scene, asset)
            if lm is not None:  # "the handles on the doors": each handle's door
                final_results += lm
                continue
            if i in tied:  # "close the door" with one of two doors open at this stage's start: the open one
                r = by_dir[i] = _away_from_the_end(node, *tied[i], start, scene, asset, actuation, r)
                chosen[i] = None if r.status is not Status.EXECUTED else scene.names.index(r.part)
            if r.status is Status.EXECUTED and node.d.actionable:
                actuate_part(r, node, chosen[i], asset, scene, start, config_now, used_joints, actuation,
                             _matched(i, graph, nodes, root, chosen), initial)
            elif r.status is Status.ABSTAINED and unnamed_exception(node.d):
                r.reason, r.question = f"'{node.d.text}' says how many to leave out, not which", None  # the order asks
            final_results.append(r)
        stage_cfgs += in_turn_steps(final_results[first:], in_turn, start, config_now, len(stage_cfgs) + 1)
    final_results.sort(key=lambda r: r.id)
    mark_conditions(final_results, graph.directives)
    res = GroundingResult(graph.command, final_results, initial, stage_cfgs, parsed=graph, solver=sol.solver)
    return res, nodes, starts


def _gate(i: int, nodes: list[Node], root, chosen: dict, by_dir: dict, asset: Asset, scene, start: dict,
          actuation: ActuationConfig) -> DirectiveResult | None:
    """The result of order i when a condition it depends on does not hold (each of a chain: "if the
    drawer is closed and the left door is open"), else None."""
    d = nodes[i].d
    if d.asks or not d.actionable:
        return None
    link, seen = d, set()
    while link.condition is not None and 0 <= link.condition < len(nodes) and link.condition not in seen:
        c = link.condition
        seen.add(c)
        asked = nodes[c].d
        if nodes[root[c]].d.plural or asked.some:  # "only if both doors are closed", "unless a door is open"
            gate = quantified_gate(d, link.unless, asked, by_dir.get(c), plural_members(nodes[root[c]], set()),
                                   asset, scene, start, actuation.endpoint_margin, chosen.get(root[i]))
        else:
            gate = condition_gate(d, link.unless, asked, by_dir.get(c), chosen.get(root[c]), asset, scene, start,
                                  actuation.endpoint_margin, chosen.get(root[i]))
        if gate is not None:
            return gate
        link = nodes[c].d
    return None


def _with_settled_neighbours(v: int, unary: list[np.ndarray], pairwise: list, sol, gamma: float) -> np.ndarray:
    """Variable v's energy per option with each neighbour whose margin clears γ held at its part: the
    alternatives a question about v may list. "The drawer next to the middle drawer" asks about the two
    beside the middle drawer, not the middle one itself or the bottom one, whose max-marginals (0.65
    and 0.78 below the best on a chest of five) only moved the landmark too."""
    e = np.asarray(unary[v], dtype=np.float64).copy()
    for a, b, m in pairwise:
        if v not in (a, b):
            continue
        w = b if a == v else a
        if sol.margin(w) < gamma:
            return np.zeros_like(e)  # an unsettled neighbour: the max-marginals alone
        e += m[:, sol.assignment[w]] if a == v else m[sol.assignment[w], :]
    return e


def _ambiguous(d, ranked: list[int], margin, scene, asset: Asset) -> DirectiveResult:
    if d.asks and d.complement == WHICH:  # "which drawer is the biggest?" of drawers alike: the answer
        r = result(d, Status.REJECTED, scene, asset, None, margin)
        r.candidates = [scene.names[o] for o in ranked]
        named = spoken_list(part_phrases(ranked, scene, asset.graph.frame, d.frame, among_all=True), "and")
        r.reason = f"a question, not an order: no one part is {d.text}; {named} are alike in that"
        return r
    r = result(d, Status.ABSTAINED, scene, asset, None, margin)
    r.candidates = [scene.names[o] for o in ranked]
    r.question = clarifying_question(d.head, ranked, scene, asset.graph.frame, d.frame)
    r.reason = "ambiguous: several parts fit equally well"
    return r


def _away_from_the_end(node: Node, tied: list[int], ranked: list[int], start: dict, scene, asset: Asset,
                       actuation: ActuationConfig, asked: DirectiveResult) -> DirectiveResult:
    """An open / close all the way the assignment could not settle, read at its stage's start: among
    the parts within γ of the best assignment, the one it would move when the others already stand at
    that end ("close the door" with one of two doors open; the result says so); else the question,
    listing only the parts it would move when there are several ("open the door" with one of three
    open asks about the other two)."""
    d = node.d
    away = not_there(d.action is Action.OPEN, asset, scene, start, actuation.endpoint_margin)
    moving = [o for o in tied if away[o]]
    if moving and len({scene.joints[o] for o in tied}) > 1 and len({scene.joints[o] for o in moving}) == 1:
        only = one_per_joint(moving, asset, scene)[0]  # the door, not its handle
        r = result(d, Status.EXECUTED, scene, asset, only, asked.margin)
        r.reason = f"the others are {'open' if d.action is Action.OPEN else 'closed'} already"
        return r
    listed = [o for o in ranked if away[o]]
    if len(ranked) > 2 and len(listed) >= 2 and len(listed) < len(ranked):
        return _ambiguous(d, listed, asked.margin, scene, asset)
    return asked


def _matched(i: int, graph: DirectiveGraph, nodes: list[Node], root: list[int],
             chosen: dict[int, int | None]) -> tuple[int | None, str] | None:
    """The landmark of directive i's ``matches`` relation ("as far as the left door"): its chosen part
    (None when it has none) and its words; None without such a relation."""
    for rel in graph.relations:
        if rel.relation is RelationType.MATCHES and root[rel.source] == root[i]:
            t = root[rel.target]
            return chosen.get(t), nodes[rel.target].d.text
    return None


def _blocked_referent(node: Node, opt: int, k: int) -> int | None:
    """The part the words name best, when only the action keeps it from winning ("turn the drawer").

    Executing on another kind of part instead would act on something the user did not name, so the
    directive is rejected with the reason the named part cannot do it.
    """
    if not node.d.actionable or node.d.action is None:  # an unknown verb: ask what to do, not why not
        return None
    named = int(np.argmax(node.unary_without_action))
    if np.isfinite(node.act[named]) or node.unary_without_action[named] <= node.null:
        return None
    if opt < k and node.sem[opt] >= node.sem[named] - 0.05:
        return None  # a part of the same kind can do it
    return named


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
