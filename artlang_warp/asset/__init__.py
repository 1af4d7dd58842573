"""Articulation graph, SE(3) maths, loaders, persistent format and mesh-input joint recovery."""

from .graph import ArticulationGraph, Frame, Joint, JointType, Part, axis_name, parse_axis
from .labels import load_labels, normalize_label, sanitize_name
from .load import load_asset, procedural_asset
from .model import Asset
from .store import FORMAT_VERSION, load_asset_dir, save_asset

__all__ = [
    "ArticulationGraph",
    "Asset",
    "Frame",
    "Joint",
    "JointType",
    "Part",
    "axis_name",
    "parse_axis",
    "load_asset",
    "load_asset_dir",
    "load_labels",
    "normalize_label",
    "procedural_asset",
    "sanitize_name",
    "save_asset",
    "FORMAT_VERSION",
]
