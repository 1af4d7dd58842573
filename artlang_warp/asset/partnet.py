"""PartNet-Mobility folders: ``mobility.urdf`` plus ``semantics.txt`` labels and ``meta.json``.

In the base link frame (after mobility.urdf's root rotation) up is +Z and the front faces −X.

Labels come from semantics.txt. A link it does not list (some releases add ``handle_link_k`` links
fixed to doors) takes the PartNet part name of its visuals (``<visual name="handle-17">`` → "handle")
when all its visuals carry the same one. Every link keeps the names of its visuals in the attribute
``visual_parts`` ("cabinet door surface,handle"): most PartNet doors and drawers carry their handle in
their own link.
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


def visual_part_names(urdf_path: Path) -> dict[str, list[str]]:
    """``{link: PartNet part names of its visuals}``, sorted and without the ``-k`` instance suffix
    (``cabinet_door_surface-5`` and ``handle-6`` → ["cabinet_door_surface", "handle"]); links with no
    named visual are left out."""
    import defusedxml.ElementTree as dET

    root = dET.fromstring(read_urdf_safely(urdf_path))
    out = {}
    for link in root.iter("link"):
        names = {re.sub(r"-\d+$", "", v.get("name", "")) for v in link.iter("visual")}
        names.discard("")
        if names and link.get("name"):
            out[link.get("name")] = sorted(names)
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
    for link, raws in visual_part_names(path / "mobility.urdf").items():
        part = graph.parts.get(link)
        if part is None:
            continue
        # the pieces its mesh is made of ("cabinet door surface,handle"): a handle modelled inside a
        # door's link is still "the handle" (``grounding.scene`` reads it)
        part.attributes["visual_parts"] = ",".join(dict.fromkeys(normalize_label(r) for r in raws))
        if len(raws) > 1 or link in semantics or part.label:
            continue
        part.raw_label = raws[0]
        part.label = normalize_label(raws[0])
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
