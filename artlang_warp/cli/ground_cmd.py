"""``artlang ground ASSET "COMMAND"``: parts, joint targets and abstentions, as a table or JSON."""

from __future__ import annotations

import argparse

from ..actuation.targets import format_value
from ..errors import ArtLangError
from .common import add_asset_arguments, add_state_argument, asset_from_args, print_json, read_state

__all__ = ["add_arguments", "run", "add_grounding_options", "grounding_options", "print_result_table",
           "add_picture_option", "check_picture_path", "write_picture"]


def add_grounding_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--encoder", choices=["minilm", "hashing"], default="minilm",
                   help="text encoder (default: the offline all-MiniLM-L6-v2)")
    p.add_argument("--solver", choices=["auto", "enumerate", "milp"], default="auto", help="exact assignment solver")


def grounding_options(args) -> dict:
    from ..encoders import HashingTextEncoder, default_text_encoder

    return {"encoder": HashingTextEncoder() if args.encoder == "hashing" else default_text_encoder(),
            "solver": args.solver}


def add_picture_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--picture", metavar="OUT.png",
                   help="write a picture: before and after, the acted-on parts highlighted, and the numbered "
                        "candidates of any question")


def check_picture_path(path: str | None) -> None:
    """Refuse a picture path that is not a .png before any work is done."""
    if path is not None and not path.lower().endswith(".png"):
        raise ArtLangError(f"--picture must end in .png, got {path!r}")


def write_picture(asset, res, path: str) -> str:
    from ..viz import command_picture

    return str(command_picture(asset, res, path))


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_asset_arguments(p)
    p.add_argument("command_text", metavar="COMMAND", help='the command, e.g. "open the left door halfway"')
    add_state_argument(p)
    add_grounding_options(p)
    add_picture_option(p)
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
        lacked = any(d.id in p.lacks for p in parsed)  # "the drawer without a handle": the handles
        kind = "not on it" if lacked else "excluded" if negated else "landmark"
        note = d.question or d.reason or (kind if not d.actionable else "")
        if extra and (d.id, d.part) in extra:
            note = (note + " " + extra[(d.id, d.part)]).strip()
        print(f"{d.id:>2} {d.stage:>5} {d.status.value:<10} {str(d.part or '-'):<{wp}} {str(d.joint or '-'):<{wj}} "
              f"{tgt:>10}  {note}")


def run(args) -> int:
    check_picture_path(args.picture)
    asset = asset_from_args(args)
    res = asset.ground(args.command_text, state=read_state(args.state), **grounding_options(args))
    written = {"picture": write_picture(asset, res, args.picture)} if args.picture else {}
    if args.json:
        doc = res.to_json()
        if written:
            doc["written"] = written
        print_json(doc)
    else:
        print_result_table(res)
        for kind, path in written.items():
            print(f"wrote {kind}: {path}")
    return 0
