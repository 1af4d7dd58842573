"""``artlang parse "COMMAND" [--json]``: the typed directive graph of a command, as a table or JSON."""

from __future__ import annotations

import argparse
import json
import math

__all__ = ["add_arguments", "run", "format_table"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("command_text", metavar="COMMAND", nargs="+",
                   help='the command, e.g. "open the left door halfway" (several words are joined)')
    p.add_argument("--json", action="store_true", help="print the directive graph as JSON")


def _magnitude(m) -> str:
    if m.setting is not None:
        return f"{m.type.value} (setting {m.setting!r})"
    if m.pose is not None:
        return f"{m.type.value} ({m.pose})"
    if m.value is None:
        return m.type.value
    if m.unit == "rad":
        shown = f"{math.degrees(m.value):.4g}°"
    elif m.unit == "m":
        shown = f"{m.value * 100:.4g} cm"
    elif m.unit == "s":
        shown = f"{m.value:.4g} s"
    elif m.unit == "degC":
        shown = f"{m.value:.4g} °C"
    elif m.unit == "deg":
        shown = f"{m.value:.4g} degrees of heat"
    else:
        shown = f"{m.value * 100:.4g}%"
    return f"{m.type.value} {shown}{' (vague)' if m.vague else ''}"


def format_table(graph) -> str:
    """A short human-readable table of a ``DirectiveGraph``."""
    lines = [f"command: {graph.command}"]
    if not graph.directives:
        lines.append("(no directives)")
        return "\n".join(lines)
    lines.append(f"{'#':>2} {'stage':>5} {'action':<6} {'dir':<5} {'frame':<6} {'conf':>4}  referent / magnitude")
    for d in graph.directives:
        ref = " ".join([*d.modifiers, d.query_text])
        if d.ordinal is not None:
            ref += f" [#{d.ordinal.index} from {d.ordinal.from_.value}]"
        notes = []
        if d.plural:
            notes.append("plural" if d.count is None else f"plural×{d.count}")
        if d.refers_to is not None:
            notes.append(f"= #{d.refers_to}")
        if d.exclude:
            notes.append("not " + ",".join(f"#{i}" for i in d.exclude))
        if d.lacks:
            notes.append("without " + ",".join(f"#{i}" for i in d.lacks))
        if not d.actionable:
            notes.append("negated" if d.negated else "landmark")
        if d.asks:
            notes.append("asks")
        if d.condition is not None:
            notes.append(f"{'unless' if d.unless else 'if'} #{d.condition}")
        tail = f"  ({'; '.join(notes)})" if notes else ""
        action = d.action.value if d.action is not None else "-"
        direction = d.direction.value if d.direction is not None else "-"
        mag = _magnitude(d.magnitude) if d.actionable else ""
        lines.append(f"{d.id:>2} {d.stage:>5} {action:<6} {direction:<5} {d.frame.value:<6} {d.confidence:>4.2f}  "
                     f"{ref}{' / ' + mag if mag else ''}{tail}")
    for r in graph.relations:
        frame = "" if r.frame.value == "camera" else f" ({r.frame.value} frame)"
        lines.append(f"   #{r.source} {r.relation.value} #{r.target}{frame}")
    return "\n".join(lines)


def run(args) -> int:
    from ..language import parse

    graph = parse(" ".join(args.command_text))
    if args.json:
        print(json.dumps(graph.to_json(), indent=2))
    else:
        print(format_table(graph))
    return 0
