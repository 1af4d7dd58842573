"""The ``artlang`` command line: subcommands, one clear error line, exit code 2 on bad input."""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import traceback
import warnings

from ..errors import ArtLangError

__all__ = ["main", "entry", "SUBCOMMANDS"]

# name → (module under artlang_warp.cli, one-line help). Each module has add_arguments(p) and run(args).
SUBCOMMANDS = {
    "info": ("asset_cmds", "describe an asset: parts, labels, joints, intervals, frame"),
    "pose": ("asset_cmds", "write the asset posed at a joint configuration as one mesh"),
    "export": ("asset_cmds", "export a language-annotated URDF and/or USD"),
    "parse": ("parse_cmd", "parse a command into its typed directive graph"),
    "ground": ("ground_cmd", "ground a command on an asset: parts, joint targets, abstentions"),
    "simulate": ("simulate_cmd", "ground a command and drive it in a Newton simulation"),
    "label": ("label_cmd", "bind part names from proposals and distill the semantic field"),
    "recover": ("recover_cmd", "recover joints from two observed states (meshes or point clouds)"),
    "eval": ("eval_cmd", "run the evaluation protocol and write the report"),
    "demo": ("demo_cmd", "run the whole pipeline on a built-in example"),
}


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors as one line and exit code 2."""

    def error(self, message: str):  # noqa: D401 - argparse API
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def _setup_environment() -> None:
    root = os.environ.get("ARTLANG_CACHE_DIR") or os.path.join(os.path.expanduser("~"), ".cache", "artlang_warp")
    os.environ.setdefault("WARP_CACHE_PATH", os.path.join(root, "warp"))
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    sys.stderr.write(f"artlang: warning: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="artlang", description="Natural-language control of articulated 3D assets.")
    parser.add_argument("--debug", action="store_true", help="show full tracebacks")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, (module, help_text) in SUBCOMMANDS.items():
        try:
            mod = importlib.import_module(f"artlang_warp.cli.{module}")
        except ModuleNotFoundError as exc:
            if exc.name == f"artlang_warp.cli.{module}":
                continue
            raise
        p = sub.add_parser(name, help=help_text, description=help_text)
        p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help="show full tracebacks")
        adder = getattr(mod, f"add_{name}_arguments", None) or mod.add_arguments
        adder(p)
        p.set_defaults(_run=getattr(mod, f"run_{name}", None) or mod.run)
    return parser


_AXIS_OPTIONS = ("--up", "--front")
_AXIS_VALUES = {"+x", "-x", "+y", "-y", "+z", "-z", "x", "y", "z"}


def _join_axis_values(argv: list[str]) -> list[str]:
    """``--front -x`` → ``--front=-x``: argparse would read ``-x`` as an option, not as the value."""
    out, i = [], 0
    while i < len(argv):
        tok = argv[i]
        if tok in _AXIS_OPTIONS and i + 1 < len(argv) and argv[i + 1].lower() in _AXIS_VALUES:
            out.append(f"{tok}={argv[i + 1]}")
            i += 2
            continue
        out.append(tok)
        i += 1
    return out


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; returns the exit code (0 ok, 2 bad input or refused request, 1 internal error)."""
    _setup_environment()
    parser = build_parser()
    args = parser.parse_args(_join_axis_values(list(sys.argv[1:] if argv is None else argv)))
    if getattr(args, "_run", None) is None:
        parser.print_help(sys.stderr)
        return 2
    debug = bool(getattr(args, "debug", False))
    old = warnings.showwarning
    if not debug:
        warnings.showwarning = _one_line_warning
    try:
        return int(args._run(args) or 0)
    except ArtLangError as exc:
        if debug:
            traceback.print_exc()
        sys.stderr.write(f"artlang {args.command}: error: {exc}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("artlang: interrupted\n")
        return 130
    except BrokenPipeError:
        return 0
    except Exception as exc:  # noqa: BLE001 - the one place that turns surprises into one line
        if debug:
            traceback.print_exc()
        sys.stderr.write(f"artlang {args.command}: internal error: {type(exc).__name__}: {exc} (rerun with --debug)\n")
        return 1
    finally:
        warnings.showwarning = old


def entry() -> None:
    """Console-script entry point."""
    raise SystemExit(main())
