"""Language labels: normalisation of dataset labels and user labels files."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Mapping

from ..errors import AssetError
from ..io import read_json_file

__all__ = ["normalize_label", "load_labels", "sanitize_name"]

# Words in dataset labels that describe the motion or the dataset's taxonomy, not the part.
_DROP = {"rotation", "translation", "furniture", "hinge", "slider", "static", "heavy", "free"}


def normalize_label(raw: str | None) -> str | None:
    """A dataset label made fit for language: "rotation_door" → "door", "furniture_body" → "body"."""
    if raw is None:
        return None
    words = [w for w in re.split(r"[\s_\-]+", raw.strip().lower()) if w]
    kept = [w for w in words if w not in _DROP]
    out = " ".join(kept or words)
    return out or None


def sanitize_name(text: str) -> str:
    """A URDF/USD-safe identifier from a phrase: "left door" → "left_door"."""
    s = re.sub(r"[^0-9a-zA-Z_]+", "_", text.strip().lower()).strip("_")
    if not s:
        s = "part"
    if s[0].isdigit():
        s = "p_" + s
    return s


def load_labels(labels: Mapping[str, str] | str | Path | None) -> dict[str, str]:
    """A labels mapping ``{link_name: phrase}`` from a dict or the path of a JSON file."""
    if labels is None:
        return {}
    if isinstance(labels, (str, Path)):
        data = read_json_file(labels, "labels", AssetError)
    else:
        data = labels
    if not isinstance(data, Mapping):
        raise AssetError("labels must be a JSON object {link_name: phrase}")
    out = {}
    for k, v in data.items():
        if not isinstance(k, str) or not isinstance(v, str) or not v.strip():
            raise AssetError(f"labels entry {k!r}: expected a non-empty string phrase, got {v!r}")
        out[k] = " ".join(v.strip().split())
    return out
