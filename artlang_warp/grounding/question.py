"""Clarifying questions that name the qualifier separating competing candidates."""

from __future__ import annotations

import numpy as np

from ..language.graph import Frame
from .scene import Scene
from .scores import frame_axes

__all__ = ["qualifiers", "clarifying_question", "part_phrases"]

_WORDS = {"right": ("left", "right"), "up": ("bottom", "top"), "front": ("back", "front")}
_ORD = ["first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth", "tenth"]


def _levels(proj: np.ndarray, tol: float) -> tuple[np.ndarray, int]:
    """0-based level of each position from the lowest, equal positions (within ``tol``) sharing one."""
    order = np.argsort(proj, kind="stable")
    levels = np.zeros(len(proj), dtype=np.int64)
    level, last = -1, None
    for i in order:
        if last is None or proj[i] - last > tol:
            level += 1
            last = proj[i]
        levels[i] = level
    return levels, level + 1


def _word(level: int, n: int, low: str, high: str) -> str:
    if n < 2:
        return ""
    if n == 2:
        return (low, high)[level]
    if n == 3:
        return (low, "middle", high)[level]
    return f"{_ORD[min(level, 9)]} from the {low}"


def _grid_words(words: dict[str, str]) -> str | None:
    """"top" + "left" → "top left"; "second from the bottom" + "left" → "second left from the bottom";
    None for two ordinals."""
    ordered = [words[a] for a in ("up", "right", "front") if words.get(a)]
    counted = [w for w in ordered if " from the " in w]
    if len(counted) > 1:
        return None
    if not counted:
        return " ".join(ordered)
    first, rest = counted[0].split(" from the ", 1)
    others = " ".join(w for w in ordered if w is not counted[0])
    return f"{first} {others} from the {rest}"


def qualifiers(indices: list[int], scene: Scene, frame_obj, frame: Frame = Frame.CAMERA) -> list[str]:
    """A spatial qualifier per candidate ("left", "right", "middle", "second from the left") that tells
    them apart along the axis where they are most spread out; for a grid that one axis cannot tell
    apart, a row and a column word ("top left", "middle right", "second left from the bottom")."""
    return _qualify(indices, scene, frame_obj, frame)[0]


def _qualify(indices: list[int], scene: Scene, frame_obj, frame: Frame) -> tuple[list[str], bool]:
    """(qualifiers, whether they name grid cells)."""
    if len(indices) < 2:
        return [""] * len(indices), False
    axes = frame_axes(frame_obj, frame)
    pts = scene.centroids[indices]
    spreads = {n: float(np.ptp(pts @ axes[n])) for n in ("right", "up", "front")}
    names = sorted(spreads, key=spreads.get, reverse=True)
    n = len(indices)
    tol = 0.05 * max(spreads.values()) + 1e-9
    first, n_first = _levels(pts @ axes[names[0]], tol)
    if n_first < n:
        second, n_second = _levels(pts @ axes[names[1]], tol)
        if n_second > 1 and len(set(zip(first.tolist(), second.tolist()))) == n:
            out = [_grid_words({names[0]: _word(int(a), n_first, *_WORDS[names[0]]),
                                names[1]: _word(int(b), n_second, *_WORDS[names[1]])}) for a, b in zip(first, second)]
            if all(out):
                return out, True
    proj = pts @ axes[names[0]]
    low, high = _WORDS[names[0]]
    out = [""] * n
    for rank, i in enumerate(np.argsort(proj, kind="stable")):
        out[i] = _word(rank, n, low, high)
    return out, False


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
                opts += [_describe(text, quals[i]) for i in _rows_first(group, scene, frame_obj, frame)]
                continue
        opts += _phrases(text, group, scene, frame_obj, frame)
    return opts


def _rows_first(indices: list[int], scene: Scene, frame_obj, frame: Frame) -> list[int]:
    """``indices`` in reading order: rows from the top, each from the left (positions within 5 % of
    the spread count as one row or column)."""
    if len(indices) < 2:
        return list(indices)
    axes = frame_axes(frame_obj, frame)
    pts = scene.centroids[indices]
    tol = 0.05 * max(float(np.ptp(pts @ axes[n])) for n in ("right", "up")) + 1e-9
    across, _ = _levels(pts @ axes["right"], tol)
    down, _ = _levels(-(pts @ axes["up"]), tol)
    return [indices[i] for i in np.lexsort((across, down))]


def _phrases(noun: str, indices: list[int], scene: Scene, frame_obj, frame: Frame) -> list[str]:
    """"the left door", "the right door": the candidates of one kind, in reading order (a grid by
    rows from the top, each row from the left)."""
    quals, grid = _qualify(indices, scene, frame_obj, frame)
    if grid:
        at = {i: q for i, q in zip(indices, quals)}
        return [_describe(noun, at[i]) for i in _rows_first(indices, scene, frame_obj, frame)]
    # List the options in reading order along the separating axis ("the left door or the right door").
    rank = {q: i for i, q in enumerate(["left", "bottom", "back", "middle", "right", "top", "front"])}

    def reading_order(q: str):
        first = q.split(" ", 1)[0]
        return (rank.get(q, 3), _ORD.index(first) if first in _ORD else 0, q)

    return [_describe(noun, q) for q in sorted(quals, key=reading_order)]
