"""Error hierarchy. The CLI turns every ``ArtLangError`` into one line on stderr and exit code 2."""

from __future__ import annotations

__all__ = [
    "ArtLangError",
    "AssetError",
    "ParseError",
    "GroundingError",
    "ExportError",
    "SimulationError",
    "KernelError",
]


class ArtLangError(Exception):
    """Base class of every error artlang_warp raises on purpose (bad input, impossible request)."""


class AssetError(ArtLangError):
    """An asset could not be loaded, validated or saved (missing file, malformed URDF, bad mesh...)."""


class ParseError(ArtLangError):
    """A command could not be parsed (empty, too long, not text)."""


class GroundingError(ArtLangError):
    """Grounding was asked something it cannot answer (asset without movable parts, bad state...)."""


class ExportError(ArtLangError):
    """An export failed or did not load back; no partial file is left behind."""


class SimulationError(ArtLangError):
    """A simulation could not be built or diverged."""


class KernelError(ArtLangError, ValueError):
    """A kernel wrapper got arrays of the wrong shape, dtype or device."""
