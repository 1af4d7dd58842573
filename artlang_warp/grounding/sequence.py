"""The order of a plural's parts in space: "every other drawer" (every second row of a column) and
"open the drawers one by one" (one motion step per part, in reading order or from a named side)."""

from __future__ import annotations

import numpy as np

from .question import reading_order, shared_noun
from .result import DirectiveResult, Status
from .scene import Scene
from .scores import frame_axes

__all__ = ["every_nth", "in_turn_order", "in_turn_steps"]


def _lines(scene: Scene, members: list[int], across: np.ndarray) -> list[int]:
    """Line label per member across ``across``: columns for the right axis, rows for up. Two parts
    share a line where one's centroid lies within the other's extent (``in_line``); the lines are the
    connected groups of that."""
    c = scene.centroids[members] @ across
    half = 0.5 * np.abs(scene.hi[members] - scene.lo[members]) @ np.abs(across)
    near = np.abs(c[:, None] - c[None, :]) <= np.maximum(half[:, None], half[None, :])
    label = [-1] * len(members)
    for k in range(len(members)):
        if label[k] >= 0:
            continue
        todo, line = [k], max(label) + 1
        while todo:
            a = todo.pop()
            if label[a] < 0:
                label[a] = line
                todo.extend(int(b) for b in np.flatnonzero(near[a]) if label[int(b)] < 0)
    return label


def every_nth(members: list[int], stride: int, scene: Scene, frame_obj, frame,
              start: str | None = None) -> tuple[list[int], tuple | None]:
    """"Every other drawer", "every third door": of members stacked in one column, those of every
    stride-th row from the top (two drawers side by side in a row go together), or from the bottom
    when ``start`` says so ("every other drawer starting from the bottom"); of members in one row,
    every stride-th column from the left (or the right). Members in a grid have no one order, so that
    is asked: (members kept, None) or (all members, (reason, question))."""
    axes = frame_axes(frame_obj, frame)
    if len(members) <= 1:
        return members, None
    columns, rows = _lines(scene, members, axes["right"]), _lines(scene, members, axes["up"])
    n_cols, n_rows = len(set(columns)), len(set(rows))
    if n_cols == 1 or n_rows == 1:
        lines, axis, sign = (rows, axes["up"], -1.0) if n_cols == 1 else (columns, axes["right"], 1.0)
        if start in (("bottom",) if n_cols == 1 else ("right",)):
            sign = -sign  # from the other end
        where = {ln: sign * float(np.mean([scene.centroids[m] @ axis for m, l in zip(members, lines) if l == ln]))
                 for ln in set(lines)}
        kept = set(sorted(where, key=where.get)[::stride])
        return [m for m, ln in zip(members, lines) if ln in kept], None
    every = "every other" if stride == 2 else f"every {_NTH.get(stride, f'{stride}th')}"
    noun = shared_noun(members, scene)
    grid = f"{n_rows} rows and {n_cols} columns"
    return members, (f"'{every}' needs one row or column; these stand in {grid}",
                     f"The {noun}s stand in {grid}. In which row or column should I take {every} {noun}?")


_NTH = {3: "third", 4: "fourth"}


_FROM_SIDE = {"left": ("right", 1.0), "right": ("right", -1.0), "top": ("up", -1.0), "bottom": ("up", 1.0)}
"""The side an order starts from → the axis it runs along and its sign."""


def in_turn_order(members: list[int], side: str, scene: Scene, frame_obj, frame) -> list[int]:
    """The order "one by one" moves a plural's parts in: from the named side ("from left to right",
    "starting at the bottom"), else the reading order questions list them in (``question.reading_order``:
    rows from the top, each from the left). Ties keep the parts' names in order."""
    by_name = sorted(members, key=lambda m: scene.names[m])
    if side not in _FROM_SIDE:
        return reading_order(by_name, scene, frame_obj, frame)
    name, sign = _FROM_SIDE[side]
    axis = frame_axes(frame_obj, frame)[name]
    return sorted(by_name, key=lambda m: sign * float(scene.centroids[m] @ axis))


def in_turn_steps(results: list[DirectiveResult], in_turn: set[int], start: dict, end: dict,
                  step: int) -> list[dict]:
    """The motion steps of one parsed stage, numbered from ``step``: one for the whole stage, or, where
    a plural moves in turn (ids ``in_turn``: "open the drawers one by one"), one per part it moves,
    the stage's other motions with the first. Each result's ``stage`` becomes its step; the steps'
    configurations (Eq. smooth_trajectory runs between them) end at ``end``, the stage's configuration."""
    seq = [r for r in results if r.id in in_turn and r.status is Status.EXECUTED and r.actionable
           and r.joint is not None and start.get(r.joint) != end.get(r.joint)]
    for r in results:
        r.stage = step
    if len(seq) < 2:
        return [dict(end)]
    cfg = {**end, **{r.joint: start[r.joint] for r in seq[1:]}}
    out = [dict(cfg)]
    for k, r in enumerate(seq[1:], 1):
        cfg[r.joint] = end[r.joint]
        r.stage = step + k
        out.append(dict(cfg))
    return out
