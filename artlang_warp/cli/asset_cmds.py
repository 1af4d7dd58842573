"""``artlang info``, ``artlang pose`` and ``artlang export``."""

from __future__ import annotations

import argparse
import math
import re

from ..errors import ArtLangError, ExportError
from ..io import atomic_path
from .common import add_asset_arguments, add_state_argument, asset_from_args, print_json, read_state

__all__ = ["add_info_arguments", "run_info", "add_pose_arguments", "run_pose", "add_export_arguments", "run_export"]


def add_info_arguments(p: argparse.ArgumentParser) -> None:
    add_asset_arguments(p)
    p.add_argument("--json", action="store_true", help="print the JSON document")


def _fmt(x, unit):
    if x is None:
        return "-"
    return f"{math.degrees(x):.1f}°" if unit == "rad" else f"{x:.3f} m"


def run_info(args) -> int:
    asset = asset_from_args(args)
    info = asset.info()
    if args.json:
        print_json(info)
        return 0
    print(f"{info['name']}  ({info['source']})")
    print(f"frame: up {info['frame']['up']}, front {info['frame']['front']}; root {info['root']}")
    print(f"{'part':<20} {'label':<28} {'movable':<8} faces")
    from ..grounding.scene import anchor_text, inner_components  # grounding loads only for this table

    for p in info["parts"]:
        label = str(p["label"] or "-")
        inner = inner_components(asset.graph.parts[p["name"]], anchor_text(p["label"]))
        if inner:  # a handle modelled in the door's own mesh
            label += f" (+ {', '.join(inner)})"
        print(f"{p['name']:<20} {label:<28} {'yes' if p['movable'] else 'no':<8} {p['faces']}")
    print(f"{'joint':<20} {'type':<11} {'child':<16} {'lower':>9} {'upper':>9}  axis")
    for j in info["joints"]:
        axis = "(" + ", ".join(f"{c:+.2f}" for c in j["axis"]) + ")"
        print(f"{j['name']:<20} {j['type']:<11} {j['child']:<16} {_fmt(j['lower'], j['unit']):>9} "
              f"{_fmt(j['upper'], j['unit']):>9}  {axis}")
    return 0


_VALUE = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(deg|°|rad|m|cm|mm)?\s*$")
_SCALE = {None: 1.0, "rad": 1.0, "m": 1.0, "deg": math.pi / 180.0, "°": math.pi / 180.0, "cm": 0.01, "mm": 0.001}


_KIND = {None: None, "rad": "rad", "deg": "rad", "°": "rad", "m": "m", "cm": "m", "mm": "m"}


def parse_assignment(text: str) -> tuple[str, float, str | None]:
    """``JOINT=VALUE`` with VALUE in rad/m, or with a unit suffix (deg, °, cm, mm); returns the unit
    kind the suffix implies ("rad", "m", or None without a suffix)."""
    name, sep, value = text.partition("=")
    m = _VALUE.match(value)
    if not sep or not name or m is None:
        raise ArtLangError(f"--set expects JOINT=VALUE (e.g. joint_0=0.5 or joint_0=30deg), got {text!r}")
    return name.strip(), float(m.group(1)) * _SCALE[m.group(2)], _KIND[m.group(2)]


def add_pose_arguments(p: argparse.ArgumentParser) -> None:
    add_asset_arguments(p)
    add_state_argument(p)
    p.add_argument("--set", metavar="JOINT=VALUE", action="append", default=[],
                   help="joint value in rad or m (or with deg/cm/mm suffix); repeatable")
    p.add_argument("--out", metavar="FILE", required=True, help="output mesh (.obj, .glb, .ply, .stl)")
    p.add_argument("--allow-out-of-range", action="store_true", help="pose joints outside their supported interval")


def run_pose(args) -> int:
    asset = asset_from_args(args)
    values = dict(read_state(args.state) or {})
    for item in args.set:
        name, value, kind = parse_assignment(item)
        unit = asset.graph.joint(name).unit
        if kind is not None and unit is not None and kind != unit:
            what = "an angle" if kind == "rad" else "a length"
            raise ArtLangError(f"--set {item}: joint {name!r} is {'rotational' if unit == 'rad' else 'prismatic'}, "
                               f"so {what} does not apply")
        values[name] = value
    cfg = asset.graph.configuration(values)
    if not args.allow_out_of_range:
        for name, v in values.items():
            j = asset.graph.joint(name)
            if not j.contains(v):
                raise ArtLangError(f"joint {name!r}: {v:g} {j.unit} is outside its range "
                                   f"[{j.lower:g}, {j.upper:g}] (use --allow-out-of-range)")
    suffix = args.out.rsplit(".", 1)[-1].lower() if "." in args.out else ""
    if suffix not in ("obj", "glb", "ply", "stl"):
        raise ArtLangError(f"--out must end in .obj, .glb, .ply or .stl, got {args.out!r}")
    mesh = asset.posed_mesh(cfg)
    if len(mesh.faces) == 0:
        raise ArtLangError("the asset has no geometry to write")
    with atomic_path(args.out) as tmp:
        mesh.export(str(tmp), file_type=suffix)
    print(f"wrote {args.out}: {len(mesh.vertices)} vertices, {len(mesh.faces)} faces")
    return 0


def add_export_arguments(p: argparse.ArgumentParser) -> None:
    add_asset_arguments(p)
    add_state_argument(p)
    p.add_argument("--urdf", metavar="OUT.urdf", help="write a language-annotated URDF (meshes beside it)")
    p.add_argument("--usd", metavar="OUT.usda", help="write a language-annotated physics USD")
    p.add_argument("--keep-names", action="store_true", help="keep the source link names instead of label-based ones")
    p.add_argument("--no-verify", action="store_true", help="skip loading the exports back (yourdfpy, pxr, Newton)")
    p.add_argument("--json", action="store_true", help="print a JSON summary")


def run_export(args) -> int:
    from ..exporters import export_urdf, export_usd

    if not args.urdf and not args.usd:
        raise ExportError("nothing to export: give --urdf OUT.urdf and/or --usd OUT.usda")
    asset = asset_from_args(args)
    state = read_state(args.state)
    verify = not args.no_verify
    written = {}
    if args.urdf:
        written["urdf"] = str(export_urdf(asset, args.urdf, state=state, rename=not args.keep_names,
                                          verify=verify, verify_newton=verify))
    if args.usd:
        written["usd"] = str(export_usd(asset, args.usd, state=state, verify=verify, verify_newton=verify))
    if args.json:
        print_json({"written": written, "verified": verify})
    else:
        for kind, path in written.items():
            print(f"wrote {kind.upper()}: {path}" + (" (loaded back: ok)" if verify else ""))
    return 0
