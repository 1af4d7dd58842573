"""PartNet-Mobility folders: ``mobility.urdf`` plus ``semantics.txt`` labels and ``meta.json``.

In the base link frame (after mobility.urdf's root rotation) up is +Z and the front faces −X.

Labels come from semantics.txt. A link it does not list (some releases add ``handle_link_k`` links
fixed to doors) takes the PartNet part name of its visuals (``<visual name="handle-17">`` → "handle")
when all its visuals carry the same one.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from ..errors import AssetError
from .labels import normalize_label
from .model import Asset
from .urdf_loader import load_urdf, read_urdf_safely

__all__ = ["load_partnet", "is_partnet_dir", "read_semantics", "visual_part_names"]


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


def visual_part_names(urdf_path: Path) -> dict[str, str]:
    """``{link: PartNet part name}`` for links whose visuals all carry one part name (``door_frame-3``
    and ``door_frame-7`` → "door_frame"); links with none or with several names are left out."""
    import defusedxml.ElementTree as dET

    root = dET.fromstring(read_urdf_safely(urdf_path))
    out = {}
    for link in root.iter("link"):
        names = {re.sub(r"-\d+$", "", v.get("name", "")) for v in link.iter("visual")}
        names.discard("")
        if len(names) == 1 and link.get("name"):
            out[link.get("name")] = names.pop()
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
    for link, raw in visual_part_names(path / "mobility.urdf").items():
        part = graph.parts.get(link)
        if part is None or link in semantics or part.label:
            continue
        part.raw_label = raw
        part.label = normalize_label(raw)
        part.attributes["label_source"] = "urdf visual names"
    meta = {"dataset": "partnet-mobility", "id": path.name}
    meta_file = path / "meta.json"
    if meta_file.is_file():
        try:
            m = json.loads(meta_file.read_text(encoding="utf-8"))
            meta["category"] = m.get("model_cat")
        except (OSError, json.JSONDecodeError):
            pass
    return Asset(graph=graph, name=f"partnet_{path.name}", source=str(path), meta=meta)
