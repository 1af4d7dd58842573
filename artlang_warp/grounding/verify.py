"""After the exact assignment: every relation whose source acts is checked as a fact of the asset's
geometry and tree (see ``arrangement``); where the arrangement is not on the asset the directive
abstains with a question instead of acting on the nearest fit."""

from __future__ import annotations

import numpy as np

from ..asset.model import Asset
from ..config import GroundingConfig
from ..encoders.text import TextEncoder
from ..language.graph import DirectiveGraph, RelationType
from ..language.lexicon import COMPONENT_NOUNS
from .arrangement import RELATION_WORDS, describe, landmark_parts, lies_between, relation_holds
from .groups import with_group
from .nodes import Node, on_the_object
from .outcome import null_result, result
from .question import part_phrases
from .result import Status
from .scene import Scene, moves_with
from .whole import names_object

__all__ = ["enforce_arrangements"]


def enforce_arrangements(graph: DirectiveGraph, nodes: list[Node], root: list[int], var_of: dict[int, int],
                          groups: dict[int, list[int]], unary: list[np.ndarray], assignment, chosen: dict,
                          by_dir: dict, scene: Scene, asset: Asset, cfg: GroundingConfig, encoder: TextEncoder) -> None:
    """Abstain where the arrangement a relation describes is not on the asset (see ``arrangement``)."""
    k = len(scene.names)
    hosts: dict[int, list[int]] = {}  # landmarks of compounds: the part each is attached to
    for rel in graph.relations:
        s, t = root[rel.source], root[rel.target]
        if rel.relation is RelationType.ATTACHED_TO and not nodes[s].d.actionable and chosen.get(t) is not None:
            hosts.setdefault(s, []).append(chosen[t])
    settled: set[int] = set()  # sources an arrangement check has already answered for
    gone: set[int] = set()  # landmarks the checks found not on the asset
    for rel in graph.relations:
        s, t = root[rel.source], root[rel.target]
        group = groups.get(t)
        if s not in var_of or (t not in var_of and not group) or s == t or s in settled or \
                on_the_object(nodes[t], rel.relation):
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
        lifts = rel.relation is not RelationType.ATTACHED_TO or head not in COMPONENT_NOUNS
        if lifts and assignment[var_of[s]] < k and sources and \
                all(u_s[a] < u_s[k] and scene.anchor_texts[a].split()[-1:] != [head] for a in sources):
            # The relation chose parts the words do not fit ("the drawer below the knobs" on an oven
            # without drawers picked its door; "the chest of drawers" a drawer's handle): nothing on
            # the asset matches. (Attachment may lift a component: in "the right drawer handle" it is
            # what makes "handle" the drawer's handle.)
            by_dir[s], chosen[s] = null_result(node, scene, asset, base.margin), None
            settled.add(s)
            if not node.d.actionable:
                gone.add(s)
            continue
        r = rel.relation
        src, mark = nodes[s].d, nodes[t].d
        words = f"{src.head} {RELATION_WORDS[r]} {_named(t, nodes, hosts)}"
        repoint = []  # (landmark, its unary, the parts its own words pick)
        if group:
            u_t, marks, where = None, [], with_group(scene, group)
            holds = any(relation_holds(where, r, asset.graph.frame, rel.frame, a, k) for a in sources)
        else:
            u_t, marks = _marks(t, unary[var_of[t]], nodes, chosen, k, cfg, scene, hosts)
            if u_t is None:  # the landmark's words match no part
                if chosen.get(t) is not None and not mark.actionable and not _kind_present(mark, scene) and \
                        not names_object(mark.query_text, None, asset, scene, encoder, cfg.object_match):
                    _no_landmark(s, t, nodes, sources, by_dir, chosen, scene, asset)
                    settled.add(s)
                    gone.add(t)
                continue
            repoint.append((t, u_t, marks))
            if r is not RelationType.BETWEEN:
                holds = any(relation_holds(scene, r, asset.graph.frame, rel.frame, a, b) for a in sources for b in marks)
            else:  # two edges from one source: check the pair once
                other = next((root[q.target] for q in graph.relations if q.relation is RelationType.BETWEEN
                              and root[q.source] == s and root[q.target] != t and root[q.target] in var_of), None)
                if other is None or other < t:
                    continue
                u_o, marks_o = _marks(other, unary[var_of[other]], nodes, chosen, k, cfg, scene, hosts)
                if u_o is None:
                    if chosen.get(other) is not None and not nodes[other].d.actionable and \
                            not _kind_present(nodes[other].d, scene):
                        _no_landmark(s, other, nodes, sources, by_dir, chosen, scene, asset)
                        settled.add(s)
                        gone.add(other)
                    continue
                pairs = [(b, c) for b in marks for c in marks_o if b != c]
                # Both landmarks on one part (a misread "centre drawer"): nothing to test, the score ranked.
                same = chosen.get(t) is not None and chosen.get(t) == chosen.get(other)
                holds = same or not pairs or any(lies_between(scene, asset.graph.frame, rel.frame, a, b, c)
                                                 for a in sources for b, c in pairs)
                words = f"{src.head} between {_named(t, nodes, hosts)} and {_named(other, nodes, hosts)}"
                repoint.append((other, u_o, marks_o))
        if holds:
            continue
        named_marks = {m for _, _, ms in repoint for m in ms}
        together = moves_with(scene)
        options = [o for o in sources if o not in named_marks and not any(together[o, m] for m in named_marks)][:2]
        if r is RelationType.ATTACHED_TO and src.head in COMPONENT_NOUNS and len(marks) == 1 \
                and np.isfinite(nodes[s].act[marks[0]]):
            options.insert(0, marks[0])  # "open the right door handle" on a door without one: the door
        options = list(dict.fromkeys(options))
        out = result(src, Status.ABSTAINED, scene, asset, None, base.margin)
        out.candidates = [scene.names[o] for o in options]
        out.reason = f"no {words} on this asset"
        named = part_phrases(options, scene, asset.graph.frame, src.frame, names=_labels(scene, asset), among_all=True)
        out.question = (f"I found no {words}. Did you mean {' or '.join(named)}?" if named else
                        f"I found no {words}. Which {src.head} do you mean?")
        by_dir[s], chosen[s] = out, None
        settled.add(s)
        if not src.actionable:
            gone.add(s)  # "the middle door handle" as a landmark, on a door without one
        for lt, u_l, ms in repoint:  # each landmark on what its own words pick
            lm_d = nodes[lt].d
            if lm_d.actionable or not ms:
                continue
            if len(ms) == 1:
                gap = float(u_l[ms[0]] - np.max(np.delete(u_l, ms[0])))
                by_dir[lt], chosen[lt] = result(lm_d, Status.EXECUTED, scene, asset, ms[0], gap), ms[0]
            elif chosen.get(lt) not in ms:
                lm = result(lm_d, Status.ABSTAINED, scene, asset, None, by_dir[lt].margin)
                lm.candidates = [scene.names[o] for o in ms]
                lm.reason, lm.question = out.reason, out.question
                by_dir[lt], chosen[lt] = lm, None
                gone.add(lt)
    _follow_landmarks(graph, nodes, root, var_of, assignment, chosen, by_dir, scene, asset, gone)


def _follow_landmarks(graph: DirectiveGraph, nodes: list[Node], root: list[int], var_of: dict[int, int],
                      assignment, chosen: dict, by_dir: dict, scene: Scene, asset: Asset, gone: set[int]) -> None:
    """A directive placed by a landmark that found no part ("the door between the middle door handle
    and ..." where the middle door has no handle) does not act either: it asks what the landmark asks.
    Repeated along chains of landmarks. A landmark that is merely ambiguous (the solver placed it, by
    a margin under γ) leaves its source alone: the source's own margin already counts every placement."""
    changed = True
    while changed:
        changed = False
        for rel in graph.relations:
            s, t = root[rel.source], root[rel.target]
            if s == t or s not in var_of or t not in var_of or chosen.get(s) is None or nodes[t].d.actionable:
                continue
            mark = by_dir.get(t)
            if mark is None or mark.status is Status.EXECUTED or (t not in gone and assignment[var_of[t]] < len(scene.names)):
                continue
            out = result(nodes[s].d, Status.ABSTAINED, scene, asset, None, by_dir[s].margin)
            out.candidates = [scene.names[chosen[s]]]
            out.reason = f"its landmark '{nodes[t].d.text}' is not on this asset: {mark.reason}"
            out.question = mark.question
            by_dir[s], chosen[s] = out, None
            changed = True


def _labels(scene: Scene, asset: Asset) -> list[str]:
    """Each scene part's label, or its anchor phrase when it has none: how a question names it."""
    return [asset.graph.parts[n].label or a for n, a in zip(scene.names, scene.anchor_texts)]


def _named(t: int, nodes: list[Node], hosts: dict) -> str:
    """How a landmark reads in a question: its words, or the whole compound ("the middle door handle")."""
    return nodes[t].d.text if t in hosts and nodes[t].d.text else describe(nodes[t].d)


def _kind_present(d, scene: Scene) -> bool:
    """Some part's anchor ends in the directive's head noun: "the handle" among three drawer handles
    names a kind that is there, whatever its null node says on their tie."""
    head = d.head.split()[-1:] if d.head else []
    return bool(head) and any(t.split()[-1:] == head for t in scene.anchor_texts)


def _no_landmark(s: int, t: int, nodes: list[Node], sources: list[int], by_dir: dict, chosen: dict,
                 scene: Scene, asset: Asset) -> None:
    """Only the relation put landmark t on a part ("the right door handle" on a desk without doors
    put "door" on the desk's body): the landmark is not on the asset, and its source abstains."""
    mark, src = nodes[t].d, nodes[s].d
    lm = null_result(nodes[t], scene, asset, by_dir[t].margin)
    if lm.question and mark.text:  # "the right door handle" is the compound's text: name the door
        lm.question = lm.question.replace(f"find {mark.text}", f"find {describe(mark)}")
    by_dir[t], chosen[t] = lm, None
    out = result(src, Status.ABSTAINED, scene, asset, None, by_dir[s].margin)
    out.candidates = [scene.names[o] for o in sources[:2]]
    out.reason = f"nothing on this asset matches '{mark.text}'"
    named = part_phrases(sources[:2], scene, asset.graph.frame, src.frame, names=_labels(scene, asset), among_all=True)
    out.question = f"I could not find {describe(mark)}." + (f" Did you mean {' or '.join(named)}?" if named else "")
    by_dir[s], chosen[s] = out, None


def _marks(t: int, u_t: np.ndarray, nodes: list[Node], chosen: dict, k: int, cfg: GroundingConfig, scene: Scene,
           hosts: dict[int, list[int]]):
    """(unary, parts) a landmark's own words pick (see ``arrangement.landmark_parts``); (None, [])
    when they match no part. A bare noun names a kind, so the relation may pick its member."""
    if not u_t[:k].max() > u_t[k]:
        if chosen.get(t) is not None and _kind_present(nodes[t].d, scene):
            return u_t, [chosen[t]]  # "handle" ties across handles; its own attachment placed it
        return None, []
    marks = landmark_parts(u_t[:k], cfg.gamma)
    lm = nodes[t].d
    if chosen.get(t) is not None and not lm.modifiers and lm.ordinal is None:
        marks.append(chosen[t])
    if hosts.get(t):  # "the middle door handle": a handle on the middle door, not any handle
        marks = [m for m in marks if any(m == h or scene.lineal[m, h] for h in hosts[t])] or marks
    return u_t, marks
