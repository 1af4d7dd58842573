"""Clarifying questions that name the qualifier separating competing candidates."""

from __future__ import annotations

import numpy as np

from ..language.graph import Frame
from ..language.lexicon import COMPONENT_NOUNS
from .scene import Scene, carries, moves_with
from .scores import _ranks, frame_axes

__all__ = ["qualifiers", "clarifying_question", "part_phrases", "spoken_list", "reading_order", "shared_noun"]

_WORDS = {"right": ("left", "right"), "up": ("bottom", "top"), "front": ("back", "front")}
_ENDS = {"right": ("leftmost", "rightmost"), "up": ("bottom", "top"), "front": ("backmost", "frontmost")}
_ORD = ["first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth", "tenth"]


def _levels(proj: np.ndarray, tol: float) -> tuple[np.ndarray, int]:
    """0-based level of each position from the lowest, equal positions (within ``tol``) sharing one,
    and the level count (``scores._ranks`` counted from the other end)."""
    ranks = _ranks(-np.asarray(proj, dtype=np.float64), np.ones(len(proj), dtype=bool), tol)
    return ranks - 1, int(ranks.max(initial=0))


def _word(level: int, n: int, low: str, high: str) -> str:
    if n < 2:
        return ""
    if n == 2:
        return (low, high)[level]
    if n == 3:
        return (low, "middle", high)[level]
    return f"{_ORD[min(level, 9)]} from the {low}"


def _end_word(level: int, n: int, axis: str) -> str:
    """Like ``_word``, with the ends named ("bottom", "leftmost") and the others counted from the
    nearer end ("second from the top") however many levels there are."""
    low, high = _WORDS[axis]
    if n < 4:
        return _word(level, n, low, high)
    if level in (0, n - 1):
        return _ENDS[axis][0 if level == 0 else 1]
    down = n - 1 - level
    if level == down:
        return "middle"
    return f"{_ORD[min(level, 9)]} from the {low}" if level < down else f"{_ORD[min(down, 9)]} from the {high}"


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
    words = [first, *(w for w in ordered if w is not counted[0])]
    return f"{' '.join(words)} from the {rest}"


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
            # A row word for every cell ("top", "second from the bottom": the ends by name), a column
            # word only where the row has several ("the top left drawer" over a column of full-width ones).
            shared = np.bincount(first, minlength=n_first)
            out = [_grid_words({names[0]: _end_word(int(a), n_first, names[0]),
                                names[1]: _word(int(b), n_second, *_WORDS[names[1]]) if shared[a] > 1 else ""})
                   for a, b in zip(first, second)]
            if all(out) and len(set(out)) == n:
                return out, True
    proj = pts @ axes[names[0]]
    out = [""] * n
    for rank, i in enumerate(np.argsort(proj, kind="stable")):
        out[i] = _end_word(rank, n, names[0])
    return out, False


def spoken_list(phrases: list[str], conj: str = "or") -> str:
    """"the left door", "the left door or the right door", "the knob, the door or the lid" (``conj``
    "and": "the knob, the door and the lid")."""
    return phrases[0] if len(phrases) == 1 else f"{', '.join(phrases[:-1])} {conj} {phrases[-1]}"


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
    if noun in COMPONENT_NOUNS and indices and all(carries(scene, i, noun) for i in indices):
        # handles in their hosts' meshes: "the left door handle", which said back names that door
        opts = [f"{p} {noun}" for p in part_phrases(indices, scene, frame_obj, frame, among_all=True)]
        return f"Do you mean {opts[0]}?" if len(opts) == 1 else f"Which {noun}: {spoken_list(opts)}?"
    if len(set(texts)) > 1 and len(texts) > 1:
        opts = part_phrases(indices, scene, frame_obj, frame, among_all=True)
        return f"Which do you mean: {spoken_list(opts)}?"
    if texts and texts[0] != "part":
        noun = texts[0]  # name the candidates by what they are, not by what was asked
    # Qualified among every part of the kind, so an answer in the question's words names the same part.
    opts = part_phrases(indices, scene, frame_obj, frame, among_all=True)
    if len(opts) == 1:
        return f"Do you mean {opts[0]}?"
    return f"Which {noun or 'part'}: {spoken_list(opts)}?"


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
        by_host = _by_host(text, group, scene, frame_obj, frame)
        if by_host is not None:
            opts += by_host
            continue
        if among_all and len(every) > len(group):
            quals = dict(zip(every, qualifiers(every, scene, frame_obj, frame)))
            if len({quals[i] for i in group}) == len(group):
                opts += [_describe(text, quals[i]) for i in reading_order(group, scene, frame_obj, frame)]
                continue
        opts += _phrases(text, group, scene, frame_obj, frame)
    return opts


def _by_host(text: str, group: list[int], scene: Scene, frame_obj, frame: Frame) -> list[str] | None:
    """Components named by their host ("the middle door handle": the handle on the middle door), where
    each is the only one of its kind on a host of the kind its name says; None otherwise. A handle
    qualified among handles ("the left door handle" for the leftmost handle) would name the handle on
    the left door instead."""
    words = text.split()
    if len(words) < 2 or words[-1] not in COMPONENT_NOUNS or len(group) < 2:
        return None
    kind, host_kind = words[-1], " ".join(words[:-1])
    together = moves_with(scene)
    hosts = {}
    for i in group:
        on = [h for h in np.flatnonzero(together[i]) if h != i and scene.anchor_texts[h] == host_kind]
        if len(on) != 1:
            return None
        hosts[i] = int(on[0])
    if len(set(hosts.values())) != len(group):
        return None
    every_host = [h for h, t in enumerate(scene.anchor_texts) if t == host_kind]
    quals = dict(zip(every_host, qualifiers(every_host, scene, frame_obj, frame)))
    if len({quals[h] for h in hosts.values()}) != len(group):
        return None
    of = {h: i for i, h in hosts.items()}
    return [_describe(f"{host_kind} {kind}", quals[h]) for h in reading_order(list(of), scene, frame_obj, frame)]


def shared_noun(indices: list[int], scene: Scene) -> str:
    """The anchor phrase the parts share ("drawer"), else "part": the noun of a question about them."""
    texts = {scene.anchor_texts[i] for i in indices}
    return texts.pop() if len(texts) == 1 else "part"


def reading_order(indices: list[int], scene: Scene, frame_obj, frame: Frame) -> list[int]:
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
    at = dict(zip(indices, quals))
    if grid:
        return [_describe(noun, at[i]) for i in reading_order(indices, scene, frame_obj, frame)]
    # List the options in reading order along the separating axis ("the left door or the right door",
    # "the top drawer, the middle drawer or the bottom drawer").
    axes = frame_axes(frame_obj, frame)
    pts = scene.centroids[indices]
    name = max(("right", "up", "front"), key=lambda a: float(np.ptp(pts @ axes[a])))
    sign = -1.0 if name == "right" else 1.0  # left to right; top to bottom; front to back
    order = np.argsort(sign * -(pts @ axes[name]), kind="stable")
    return [_describe(noun, at[indices[i]]) for i in order]
