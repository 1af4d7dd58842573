"""Options shared by the subcommands that take an asset."""

from __future__ import annotations

import argparse
import sys

from ..asset import Asset, load_asset
from ..errors import ArtLangError, AssetError
from ..io import dumps_json, read_json_file

__all__ = ["add_asset_arguments", "asset_from_args", "read_state", "print_json", "add_state_argument"]

AXES = ["+x", "-x", "+y", "-y", "+z", "-z", "x", "y", "z"]


def add_asset_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("asset", metavar="ASSET",
                   help="URDF file, PartNet-Mobility folder, persistent asset folder, or procedural:CATEGORY[:SEED]")
    p.add_argument("--labels", metavar="FILE", help="JSON {link_name: phrase} naming the parts")
    p.add_argument("--up", metavar="AXIS", help="the asset's up axis (+x -x +y -y +z -z)")
    p.add_argument("--front", metavar="AXIS", help="the direction the asset's front faces (+x -x +y -y +z -z)")
    p.add_argument("--package", metavar="NAME=DIR", action="append", default=[],
                   help="resolve package://NAME/ mesh URIs in DIR (repeatable)")
    p.add_argument("--allow-outside-paths", action="store_true",
                   help="allow mesh paths outside the asset's folder (absolute paths, ../)")


def add_state_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument("--state", metavar="FILE", help="JSON {joint_name: value} current configuration (rad or m)")


def asset_from_args(args) -> Asset:
    pkg = {}
    for item in args.package:
        name, sep, d = item.partition("=")
        if not sep or not name or not d:
            raise AssetError(f"--package expects NAME=DIR, got {item!r}")
        pkg[name] = d
    return load_asset(args.asset, labels=args.labels, up=args.up, front=args.front, package_map=pkg or None,
                      allow_outside=args.allow_outside_paths)


def read_state(path: str | None) -> dict[str, float] | None:
    if path is None:
        return None
    data = read_json_file(path, "state")
    if not isinstance(data, dict) or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                             for v in data.values()):
        raise ArtLangError(f"state file {path} must hold {{joint_name: number}}")
    return {str(k): float(v) for k, v in data.items()}


def print_json(obj) -> None:
    sys.stdout.write(dumps_json(obj))
