"""PartNet-Mobility folders: ``mobility.urdf`` plus ``semantics.txt`` labels and ``meta.json``.

In the base link frame (after mobility.urdf's root rotation) up is +Z and the front faces −X.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..errors import AssetError
from .labels import normalize_label
from .model import Asset
from .urdf_loader import load_urdf

__all__ = ["load_partnet", "is_partnet_dir", "read_semantics"]


def is_partnet_dir(path: Path) -> bool:
    return path.is_dir() and (path / "mobility.urdf").is_file()


def read_semantics(path: Path) -> dict[str, tuple[str, str]]:
    """``{link: (joint kind, raw label)}`` from semantics.txt lines ``link_k <kind> <label>``."""
    out: dict[str, tuple[str, str]] = {}
    if not path.is_file():
        return out
    for n, line in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
        words = line.split()
        if not words:
            continue
        if len(words) < 3:
            raise AssetError(f"{path}:{n}: expected 'link kind label', got {line!r}")
        out[words[0]] = (words[1], "_".join(words[2:]))
    return out


def load_partnet(path, *, up=None, front=None, allow_outside: bool = False) -> Asset:
    """Load a PartNet-Mobility object folder with labels normalised for language."""
    path = Path(path)
    graph, robot = load_urdf(path / "mobility.urdf", up=up or "+z", front=front or "-x", allow_outside=allow_outside)
    semantics = read_semantics(path / "semantics.txt")
    for link, (kind, raw) in semantics.items():
        part = graph.parts.get(link)
        if part is None:
            continue
        part.raw_label = raw
        part.label = normalize_label(raw)
        part.attributes["motion_kind"] = kind
    meta = {"dataset": "partnet-mobility", "id": path.name}
    meta_file = path / "meta.json"
    if meta_file.is_file():
        try:
            m = json.loads(meta_file.read_text(encoding="utf-8"))
            meta["category"] = m.get("model_cat")
        except (OSError, json.JSONDecodeError):
            pass
    return Asset(graph=graph, name=f"partnet_{path.name}", source=str(path), meta=meta)
