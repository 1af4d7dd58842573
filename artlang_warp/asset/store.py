"""The persistent asset format: a folder with a versioned ``asset.json`` and ``arrays.npz``.

Layout (format version 1)::

    ASSET_DIR/asset.json    {"format": "artlang-asset", "version": 1, "name", "source", "frame",
                             "root", "parts": [...], "joints": [...], "meta": {...}, "arrays": [names]}
    ASSET_DIR/arrays.npz    part meshes ("mesh/<i>/vertices", "mesh/<i>/faces", float64 / int64)
                            and the named arrays later stages cache (anchors, field, prototypes)

Floats are written with Python's shortest round-trip repr and meshes in their native dtype, so a
save → load round trip is exact. Writes go to a temporary folder that replaces the target whole.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..errors import AssetError
from ..io import atomic_dir, dumps_json
from .graph import ArticulationGraph, Frame, Joint, Part
from .model import Asset

__all__ = ["save_asset", "load_asset_dir", "FORMAT_NAME", "FORMAT_VERSION", "is_asset_dir"]

FORMAT_NAME = "artlang-asset"
FORMAT_VERSION = 1
_SUPPORTED = {1}


def is_asset_dir(path: Path) -> bool:
    return path.is_dir() and (path / "asset.json").is_file()


def _opt(x):
    return None if x is None else float(x)


def _jsonable(obj):
    """Meta/attribute values made JSON-safe (numpy scalars and arrays to Python)."""
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def save_asset(asset: Asset | ArticulationGraph, path, *, name: str | None = None) -> Path:
    """Save an asset (or a bare graph) as a persistent asset folder; returns the folder path."""
    if isinstance(asset, ArticulationGraph):
        asset = Asset(graph=asset, name=name or "asset")
    g = asset.graph
    arrays: dict[str, np.ndarray] = {}
    parts = []
    for i, p in enumerate(g.parts.values()):
        arrays[f"mesh/{i}/vertices"] = p.vertices
        arrays[f"mesh/{i}/faces"] = p.faces
        parts.append({"name": p.name, "label": p.label, "raw_label": p.raw_label,
                      "attributes": _jsonable(p.attributes), "mesh": i})
    joints = [
        {"name": j.name, "type": j.type.value, "parent": j.parent, "child": j.child,
         "twist": [float(x) for x in j.twist], "J0": [float(x) for x in j.J0.reshape(-1)],
         "q0": j.q0, "q1": j.q1, "lower": _opt(j.lower), "upper": _opt(j.upper), "rest": j.rest,
         "effort": _opt(j.effort), "velocity": _opt(j.velocity), "confidence": _opt(j.confidence),
         "attributes": _jsonable(j.attributes)}
        for j in g.joints
    ]
    for key, arr in asset.arrays.items():
        if key.startswith("mesh/"):
            raise AssetError(f"array name {key!r} is reserved")
        arrays[key] = np.asarray(arr)
    doc = {
        "format": FORMAT_NAME,
        "version": FORMAT_VERSION,
        "name": asset.name,
        "source": asset.source,
        "frame": {"up": [float(x) for x in g.frame.up], "front": [float(x) for x in g.frame.front]},
        "root": g.root,
        "parts": parts,
        "joints": joints,
        "meta": _jsonable(asset.meta),
        "arrays": sorted(asset.arrays),
    }
    text = dumps_json(doc)
    path = Path(path)
    with atomic_dir(path) as tmp:
        (tmp / "asset.json").write_text(text, encoding="utf-8")
        with open(tmp / "arrays.npz", "wb") as f:
            np.savez(f, **arrays)
    return path


def _migrate(doc: dict, path: Path) -> dict:
    version = doc.get("version")
    if doc.get("format") != FORMAT_NAME:
        raise AssetError(f"{path} is not an artlang asset (format {doc.get('format')!r})")
    if not isinstance(version, int):
        raise AssetError(f"{path}: asset.json has no integer version")
    if version > FORMAT_VERSION:
        raise AssetError(f"{path} was written by a newer artlang_warp (format version {version}; "
                         f"this one reads up to {FORMAT_VERSION}); upgrade artlang_warp")
    if version not in _SUPPORTED:
        raise AssetError(f"{path}: asset format version {version} is no longer supported")
    return doc


def load_asset_dir(path) -> Asset:
    """Load a persistent asset folder written by ``save_asset``."""
    path = Path(path)
    try:
        doc = json.loads((path / "asset.json").read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise AssetError(f"{path} has no asset.json") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise AssetError(f"{path}/asset.json is not valid JSON: {exc}") from None
    if not isinstance(doc, dict):
        raise AssetError(f"{path}/asset.json must hold a JSON object")
    doc = _migrate(doc, path)
    try:
        with np.load(path / "arrays.npz", allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except FileNotFoundError:
        raise AssetError(f"{path} has no arrays.npz") from None
    except Exception as exc:
        raise AssetError(f"{path}/arrays.npz cannot be read: {exc}") from None
    try:
        parts = [Part(name=p["name"], vertices=arrays[f"mesh/{p['mesh']}/vertices"],
                      faces=arrays[f"mesh/{p['mesh']}/faces"], label=p.get("label"),
                      raw_label=p.get("raw_label"), attributes=p.get("attributes") or {})
                 for p in doc["parts"]]
        joints = [Joint(name=j["name"], type=j["type"], parent=j["parent"], child=j["child"],
                        twist=np.array(j["twist"]), J0=np.array(j["J0"]).reshape(4, 4), q0=j["q0"], q1=j["q1"],
                        lower=j.get("lower"), upper=j.get("upper"), rest=j.get("rest", 0.0),
                        effort=j.get("effort"), velocity=j.get("velocity"), confidence=j.get("confidence"),
                        attributes=j.get("attributes") or {})
                  for j in doc["joints"]]
        frame = Frame(up=np.array(doc["frame"]["up"]), front=np.array(doc["frame"]["front"]))
        graph = ArticulationGraph(parts, joints, frame=frame, root=doc.get("root"))
    except AssetError:
        raise
    except (KeyError, TypeError, ValueError) as exc:
        raise AssetError(f"{path}/asset.json is malformed: {exc!r}") from None
    names, meta = doc.get("arrays", []), doc.get("meta") or {}
    if not isinstance(names, list) or not all(isinstance(k, str) for k in names):
        raise AssetError(f"{path}/asset.json is malformed: 'arrays' must be a list of array names")
    if not isinstance(meta, dict):
        raise AssetError(f"{path}/asset.json is malformed: 'meta' must be an object")
    missing = [k for k in names if k not in arrays]
    if missing:
        raise AssetError(f"{path}/arrays.npz lacks arrays that asset.json lists: {missing[:5]}")
    extra = {k: arrays[k] for k in names}
    return Asset(graph=graph, name=doc.get("name", path.name), source=doc.get("source"), meta=meta, arrays=extra)
