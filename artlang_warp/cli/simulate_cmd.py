"""``artlang simulate ASSET "COMMAND"``: ground, drive the targets in Newton, report reached against target.

The ground JSON (``--json``) gains, per executed directive, "reached" and "error" (reached − target,
in the joint's unit: rad or m) and a "simulation" section (per-joint reports, solver, timing).
``--usd`` writes the simulated motion as time-sampled transforms of the language-annotated
articulation with the commanded configuration as drive targets; ``--urdf`` records the commanded
configuration. Both exports are loaded back into Newton before they are written.
"""

from __future__ import annotations

import argparse
import dataclasses

from ..errors import ArtLangError
from .common import add_asset_arguments, add_state_argument, asset_from_args, print_json, read_state
from .ground_cmd import (add_grounding_options, add_picture_option, check_picture_path, grounding_options,
                         print_result_table, write_picture)

__all__ = ["add_arguments", "run", "simulation_document"]

_SOLVERS = ["mujoco_cpu", "mujoco_warp", "featherstone", "xpbd"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_asset_arguments(p)
    p.add_argument("command_text", metavar="COMMAND", help='the command, e.g. "open the left door by 60 degrees"')
    add_state_argument(p)
    add_grounding_options(p)
    p.add_argument("--seconds", metavar="S", type=float, default=1.0, help="seconds per stage of the motion clip")
    p.add_argument("--hold", metavar="S", type=float, default=1.0, help="seconds simulated after the last stage")
    p.add_argument("--physics", choices=_SOLVERS, default=None,
                   help="physics solver (default: mujoco_cpu on the CPU, mujoco_warp on CUDA)")
    p.add_argument("--model-from", choices=["direct", "urdf", "usd"], default="direct",
                   help="build the Newton model directly, or from the asset's URDF / USD export")
    p.add_argument("--device", default=None, help="Warp device: cpu (default) or cuda[:N]")
    p.add_argument("--usd", metavar="OUT.usda", help="write the animated, language-annotated USD")
    p.add_argument("--urdf", metavar="OUT.urdf", help="write a URDF recording the commanded configuration")
    add_picture_option(p)
    p.add_argument("--no-verify", action="store_true", help="skip loading the exports back into Newton")
    p.add_argument("--json", action="store_true", help="print the ground JSON with reached values")


def simulation_document(res, sim) -> dict:
    """The ground JSON plus "reached"/"error" per executed directive and the simulation report."""
    doc = res.to_json()
    for rep in sim.directives:
        entry = doc["directives"][rep["index"]]
        entry["reached"] = rep["reached"]
        entry["error"] = rep["error"]
    report = sim.to_json()
    report.pop("directives", None)
    doc["simulation"] = report
    return doc


def _fmt(x: float, unit: str) -> str:
    import math

    return f"{math.degrees(x):.2f}°" if unit == "rad" else f"{x * 1000:.1f} mm"


def run(args) -> int:
    from ..sim import SimConfig, export_outcome, simulate

    if not args.seconds > 0:
        raise ArtLangError(f"--seconds must be positive, got {args.seconds}")
    if not args.hold >= 0:
        raise ArtLangError(f"--hold must be ≥ 0, got {args.hold}")
    check_picture_path(args.picture)
    asset = asset_from_args(args)
    state = read_state(args.state)
    res = asset.ground(args.command_text, state=state, **grounding_options(args))
    config = dataclasses.replace(SimConfig(), hold_seconds=args.hold, solver=args.physics)
    sim = simulate(asset, res, seconds_per_stage=args.seconds, config=config, device=args.device,
                   source=args.model_from)
    written = {}
    if args.usd or args.urdf:
        written = export_outcome(asset, sim, configuration=res.configuration, urdf=args.urdf, usd=args.usd,
                                 verify=not args.no_verify)
    if args.picture:
        written["picture"] = write_picture(asset, res, args.picture)
    if args.json:
        doc = simulation_document(res, sim)
        doc["written"] = written
        print_json(doc)
        return 0
    extra = {}
    for rep in sim.directives:
        d = res.directives[rep["index"]]
        extra[(d.id, d.part)] = f"reached {_fmt(rep['reached'], rep['unit'])} (error {_fmt(rep['error'], rep['unit'])})"
    print_result_table(res, extra)
    print(f"simulated {sim.seconds:.2f} s ({sim.steps} steps, {sim.solver} on {sim.device}, {sim.source} model) "
          f"in {sim.wall_seconds:.2f} s" + ("" if sim.finite else "; NaN/inf appeared"))
    for kind, path in written.items():
        if kind == "picture":
            print(f"wrote picture: {path}")
        else:
            print(f"wrote {kind.upper()}: {path}" + ("" if args.no_verify else " (loaded back into Newton: ok)"))
    return 0
