"""Test-suite setup: project-local caches, offline model hub, shared fixtures."""

from __future__ import annotations

import os
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("WARP_CACHE_PATH", str(ROOT / ".cache" / "warp"))
os.environ.setdefault("ARTLANG_CACHE_DIR", str(ROOT / ".cache" / "artlang"))
os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")

import pytest  # noqa: E402

PARTNET_DIR = ROOT.parent / "shared" / "data" / "partnet_mobility"


def partnet_ids() -> list[str]:
    """Ids of the PartNet-Mobility objects in ../shared, empty when ../shared is absent."""
    if not PARTNET_DIR.is_dir():
        return []
    return sorted(p.name for p in PARTNET_DIR.iterdir() if (p / "mobility.urdf").is_file())


@pytest.fixture(scope="session")
def partnet_dir() -> Path:
    if not PARTNET_DIR.is_dir():
        pytest.skip("../shared/data/partnet_mobility is not present")
    return PARTNET_DIR


from hypothesis import settings as _hyp_settings  # noqa: E402

# CI runs derandomized so a clean checkout gives the same examples every time; local runs explore.
_hyp_settings.register_profile("ci", derandomize=True, database=None)
if os.environ.get("CI"):
    _hyp_settings.load_profile("ci")
