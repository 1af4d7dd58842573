"""Clarifying questions that name the qualifier separating competing candidates."""

from __future__ import annotations

import numpy as np

from ..language.graph import Frame
from .scene import Scene
from .scores import frame_axes

__all__ = ["qualifiers", "clarifying_question", "part_phrases"]

_WORDS = {"right": ("left", "right"), "up": ("bottom", "top"), "front": ("back", "front")}
_ORD = ["first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth", "tenth"]


def qualifiers(indices: list[int], scene: Scene, frame_obj, frame: Frame = Frame.CAMERA) -> list[str]:
    """A spatial qualifier per candidate ("left", "right", "middle", "second from the left") that tells
    them apart along the axis where they are most spread out."""
    if len(indices) < 2:
        return [""] * len(indices)
    axes = frame_axes(frame_obj, frame)
    pts = scene.centroids[indices]
    spreads = {n: float(np.ptp(pts @ axes[n])) for n in ("right", "up", "front")}
    name = max(spreads, key=spreads.get)
    proj = pts @ axes[name]
    order = list(np.argsort(proj, kind="stable"))
    low, high = _WORDS[name]
    out = [""] * len(indices)
    n = len(indices)
    for rank, i in enumerate(order):
        if n == 2:
            out[i] = low if rank == 0 else high
        elif n == 3:
            out[i] = (low, "middle", high)[rank]
        else:
            out[i] = f"{_ORD[min(rank, 9)]} from the {low}"
    return out


def _describe(noun: str, qual: str) -> str:
    if not qual:
        return f"the {noun}"
    if " from the " in qual:
        first, rest = qual.split(" from the ", 1)
        return f"the {first} {noun} from the {rest}"
    return f"the {qual} {noun}"


def clarifying_question(noun: str, indices: list[int], scene: Scene, frame_obj, frame: Frame = Frame.CAMERA) -> str:
    """E.g. "Which door: the left door or the right door?"; by name when the candidates differ in kind."""
    texts = [scene.anchor_texts[i] for i in indices]
    if len(set(texts)) > 1 and len(texts) > 1:
        opts = part_phrases(indices, scene, frame_obj, frame)
        return f"Which do you mean: {', '.join(opts[:-1])} or {opts[-1]}?"
    if texts and texts[0] != "part":
        noun = texts[0]  # name the candidates by what they are, not by what was asked
    opts = _phrases(noun or "part", indices, scene, frame_obj, frame)
    if len(opts) == 1:
        return f"Do you mean {opts[0]}?"
    return f"Which {noun or 'part'}: {', '.join(opts[:-1])} or {opts[-1]}?"


def part_phrases(indices: list[int], scene: Scene, frame_obj, frame: Frame = Frame.CAMERA,
                 names: list[str] | None = None, *, among_all: bool = False) -> list[str]:
    """How to name each of several parts so a person can tell them apart: by what it is (``names``,
    one per scene part, default the anchor phrases), with a qualifier among those of the same name
    ("the left door", "the right door", "the drawer"). ``among_all`` qualifies each part among all the
    scene's parts of its name ("the second button from the left" of five), where that tells the
    listed ones apart."""
    names = scene.anchor_texts if names is None else names
    texts = [names[i] for i in indices]
    opts = []
    for text in dict.fromkeys(texts):
        group = [i for i, t in zip(indices, texts) if t == text]
        every = [i for i, t in enumerate(names) if t == text]
        if among_all and len(every) > len(group):
            quals = dict(zip(every, qualifiers(every, scene, frame_obj, frame)))
            if len({quals[i] for i in group}) == len(group):
                opts += [_describe(text, quals[i]) for i in group]
                continue
        opts += _phrases(text, group, scene, frame_obj, frame)
    return opts


def _phrases(noun: str, indices: list[int], scene: Scene, frame_obj, frame: Frame) -> list[str]:
    """"the left door", "the right door": the candidates of one kind, in reading order."""
    quals = qualifiers(indices, scene, frame_obj, frame)
    # List the options in reading order along the separating axis ("the left door or the right door").
    rank = {q: i for i, q in enumerate(["left", "bottom", "back", "middle", "right", "top", "front"])}

    def reading_order(q: str):
        first = q.split(" ", 1)[0]
        return (rank.get(q, 3), _ORD.index(first) if first in _ORD else 0, q)

    return [_describe(noun, q) for q in sorted(quals, key=reading_order)]
