"""``artlang ground ASSET "COMMAND"``: parts, joint targets and abstentions, as a table or JSON."""

from __future__ import annotations

import argparse

from ..actuation.targets import format_value
from .common import add_asset_arguments, add_state_argument, asset_from_args, print_json, read_state

__all__ = ["add_arguments", "run", "add_grounding_options", "grounding_options", "print_result_table"]


def add_grounding_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--encoder", choices=["minilm", "hashing"], default="minilm",
                   help="text encoder (default: the offline all-MiniLM-L6-v2)")
    p.add_argument("--solver", choices=["auto", "enumerate", "milp"], default="auto", help="exact assignment solver")


def grounding_options(args) -> dict:
    from ..encoders import HashingTextEncoder, default_text_encoder

    return {"encoder": HashingTextEncoder() if args.encoder == "hashing" else default_text_encoder(),
            "solver": args.solver}


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_asset_arguments(p)
    p.add_argument("command_text", metavar="COMMAND", help='the command, e.g. "open the left door halfway"')
    add_state_argument(p)
    add_grounding_options(p)
    p.add_argument("--json", action="store_true", help="print the ground JSON")


def print_result_table(res, extra: dict | None = None) -> None:
    print(f"command: {res.command}")
    wp = max([14] + [len(str(d.part)) for d in res.directives])  # columns widen for long names
    wj = max([14] + [len(str(d.joint)) for d in res.directives])
    print(f"{'#':>2} {'stage':>5} {'status':<10} {'part':<{wp}} {'joint':<{wj}} {'target':>10}  note")
    parsed = res.parsed.directives if res.parsed is not None else []
    for d in res.directives:
        tgt = "-" if d.target is None else format_value(d.target.value, d.target.unit)
        negated = d.id < len(parsed) and parsed[d.id].negated
        note = d.question or d.reason or (("excluded" if negated else "landmark") if not d.actionable else "")
        if extra and (d.id, d.part) in extra:
            note = (note + " " + extra[(d.id, d.part)]).strip()
        print(f"{d.id:>2} {d.stage:>5} {d.status.value:<10} {str(d.part or '-'):<{wp}} {str(d.joint or '-'):<{wj}} "
              f"{tgt:>10}  {note}")


def run(args) -> int:
    asset = asset_from_args(args)
    res = asset.ground(args.command_text, state=read_state(args.state), **grounding_options(args))
    if args.json:
        print_json(res.to_json())
    else:
        print_result_table(res)
    return 0
