"""artlang_warp: natural-language control of articulated 3D assets.

Public API (imported lazily so that ``import artlang_warp`` stays fast and does not pull in Warp,
Newton or torch until they are needed)::

    asset = artlang_warp.load_asset("mobility.urdf", labels={"link_1": "left door"})
    graph = artlang_warp.parse("open the left door halfway, then pull the drawer out by 10 cm")
    result = asset.ground("open the left door halfway")
    artlang_warp.export_urdf(asset, "out/cabinet.urdf", state=result.configuration)
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

_EXPORTS = {
    "Asset": "artlang_warp.asset",
    "ArticulationGraph": "artlang_warp.asset",
    "Part": "artlang_warp.asset",
    "Joint": "artlang_warp.asset",
    "JointType": "artlang_warp.asset",
    "Frame": "artlang_warp.asset",
    "load_asset": "artlang_warp.asset",
    "save_asset": "artlang_warp.asset",
    "procedural_asset": "artlang_warp.asset",
    "parse": "artlang_warp.language",
    "DirectiveGraph": "artlang_warp.language",
    "ground": "artlang_warp.grounding",
    "actuate": "artlang_warp.grounding",
    "GroundingResult": "artlang_warp.grounding",
    "export_urdf": "artlang_warp.exporters",
    "export_usd": "artlang_warp.exporters",
    "simulate": "artlang_warp.sim",
    "recover_articulation": "artlang_warp.asset.recover",
    "ArtLangError": "artlang_warp.errors",
    "AssetError": "artlang_warp.errors",
    "ParseError": "artlang_warp.errors",
    "GroundingError": "artlang_warp.errors",
    "ExportError": "artlang_warp.errors",
}

__all__ = sorted(_EXPORTS) + ["__version__"]


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'artlang_warp' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__():
    return __all__
