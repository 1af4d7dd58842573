"""Orders joined by "or" ("open the left door or the right door", "pull out the top drawer or the
bottom one"): one of them is wanted, not each. When exactly one of the named parts is there and can
do it, that one acts and the others stand aside; when several could, the command asks which instead
of moving them all."""

from __future__ import annotations

from ..asset.model import Asset
from .nodes import Node
from .outcome import PRONOUN_TEXTS
from .question import part_phrases, spoken_list
from .result import DirectiveResult, Status
from .scene import Scene

__all__ = ["settle_alternatives"]


def settle_alternatives(nodes: list[Node], by_dir: dict[int, DirectiveResult], chosen: dict[int, int | None],
                        scene: Scene, asset: Asset) -> None:
    """Rewrite ``by_dir`` / ``chosen`` for each "or" list (``Directive.either``) in place: one order of
    the list that found its part runs and the rest are set aside; two or more that found different
    parts all abstain, the first asking which one; none that found a part keep their own outcomes."""
    lists: dict[int, list[int]] = {}
    for i, nd in enumerate(nodes):
        if nd.d.either is not None and nd.d.actionable and i in by_dir:
            lists.setdefault(nd.d.either, []).append(i)
    for ids in lists.values():
        found = [i for i in ids if by_dir[i].status is Status.EXECUTED and chosen.get(i) is not None]
        if not found:
            continue
        parts = list(dict.fromkeys(chosen[i] for i in found))
        if len(parts) == 1:
            keep = found[0]
            for i in ids:
                if i != keep:
                    why = f"one of them was asked for (\"or\"), and '{by_dir[keep].text}' will do"
                    _set_aside(by_dir, chosen, i, why)
            continue
        first = nodes[ids[0]].d
        said = {chosen[i]: nodes[i].d.text for i in reversed(found)}  # the words said for each part
        named = part_phrases(parts, scene, asset.graph.frame, first.frame, among_all=True)
        names = [said[o] if said[o] and said[o].lower() not in PRONOUN_TEXTS else n for o, n in zip(parts, named)]
        if len(set(names)) < len(names) or any(" or " in n for n in names):
            names = named  # "the left or right door": one phrase for both
        verb = first.verb or (first.action.value if first.action is not None else "move")
        question = f"Which should I {verb}: {spoken_list(names)}?"
        for i in ids:
            _set_aside(by_dir, chosen, i, "one of several was asked for (\"or\"), and more than one is there")
            by_dir[i].candidates = [scene.names[o] for o in parts]
            by_dir[i].question = question if i == ids[0] else None


def _set_aside(by_dir: dict[int, DirectiveResult], chosen: dict[int, int | None], i: int, why: str) -> None:
    r = by_dir[i]
    r.status, r.target, r.joint, r.part, r.label = Status.ABSTAINED, None, None, None, None
    r.question, r.reason = None, why
    chosen[i] = None
