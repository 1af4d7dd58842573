"""Procedural data: seeded articulated household objects with ground-truth spatial labels, and the
procedural command dataset (``artlang_warp.data.commands``)."""

from __future__ import annotations

from .meshgen import Tessellation
from .procedural import CATEGORIES, ProceduralAsset, generate, random_asset

__all__ = ["CATEGORIES", "ProceduralAsset", "Tessellation", "generate", "random_asset"]
