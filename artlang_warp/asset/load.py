"""``load_asset``: one entry point for every kind of asset source."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Mapping

from ..errors import AssetError
from .graph import Frame
from .labels import load_labels
from .model import Asset
from .partnet import is_partnet_dir, load_partnet
from .store import is_asset_dir, load_asset_dir
from .urdf_loader import load_urdf

__all__ = ["load_asset", "procedural_asset"]


def procedural_asset(category: str, seed: int = 0) -> Asset:
    """A procedural asset with ground-truth labels as an ``Asset``."""
    from ..data.procedural import generate

    pa = generate(category, seed)
    meta = {"category": pa.category, "seed": pa.seed, "procedural": True,
            "labels": dict(pa.labels), "fine_labels": dict(pa.fine_labels), "nouns": dict(pa.nouns),
            "open_state": dict(pa.open_state)}
    return Asset(graph=pa.graph, name=f"{pa.category}_{pa.seed}", source=f"procedural:{pa.category}:{pa.seed}",
                 meta=meta)


def _parse_procedural(spec: str) -> tuple[str, int]:
    bits = spec.split(":")
    if len(bits) not in (2, 3) or not bits[1]:
        raise AssetError(f"procedural asset must be 'procedural:CATEGORY[:SEED]', got {spec!r}")
    seed = 0
    if len(bits) == 3:
        try:
            seed = int(bits[2])
        except ValueError:
            raise AssetError(f"procedural seed must be an integer, got {bits[2]!r}") from None
    return bits[1], seed


def load_asset(path: str | os.PathLike, labels: Mapping[str, str] | str | os.PathLike | None = None,
               up: str | None = None, front: str | None = None, *, package_map: Mapping[str, str] | None = None,
               allow_outside: bool = False) -> Asset:
    """Load an asset from a URDF file, a PartNet-Mobility folder (or its ``mobility.urdf``), a
    persistent asset folder, or ``procedural:CATEGORY[:SEED]``.

    ``labels`` names parts (``{link_name: phrase}`` or a JSON file of that); ``up``/``front`` override
    the canonical frame (one of +x −x +y −y +z −z). ``package_map`` resolves ``package://`` mesh URIs;
    mesh paths outside the asset's folder are refused unless ``allow_outside``.
    """
    spec = os.fspath(path)
    if spec.startswith("procedural:"):
        asset = procedural_asset(*_parse_procedural(spec))
    else:
        p = Path(spec)
        if is_asset_dir(p):
            asset = load_asset_dir(p)
        elif is_partnet_dir(p):
            asset = load_partnet(p, up=up, front=front, allow_outside=allow_outside)
        elif p.name == "mobility.urdf" and (p.parent / "semantics.txt").is_file():
            # a PartNet-Mobility object's own URDF: its folder's labels and frame come with it
            asset = load_partnet(p.parent, up=up, front=front, allow_outside=allow_outside)
        elif p.is_file() and p.suffix.lower() in (".urdf", ".xml"):
            graph, robot = load_urdf(p, up=up, front=front, package_map=package_map, allow_outside=allow_outside)
            asset = Asset(graph=graph, name=robot, source=str(p))
        elif p.is_dir():
            raise AssetError(f"{p} is a folder without asset.json or mobility.urdf")
        elif p.exists():
            raise AssetError(f"{p}: unsupported asset file (expected .urdf, a PartNet-Mobility folder or an asset folder)")
        else:
            raise AssetError(f"asset not found: {p}")
    if up is not None or front is not None:
        asset.graph.frame = Frame(up=up if up is not None else asset.graph.frame.up,
                                  front=front if front is not None else asset.graph.frame.front)
    names = load_labels(labels)
    if names:
        asset.set_labels(names)
    return asset
