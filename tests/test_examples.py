"""Every example runs headless in its quick mode, as a user would run it."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _load(name: str):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("name", ["ground_and_export", "batch_actuate", "simulate_language", "label_from_proposals"])
def test_example_runs_in_test_mode(name, tmp_path, capsys):
    args = ["--test"] if name == "batch_actuate" else ["--test", "--out", str(tmp_path / name)]
    assert _load(name).main(args) == 0
    out = capsys.readouterr().out
    assert out.startswith("=== artlang_warp")
    if name == "ground_and_export":
        assert (tmp_path / name / "asset.urdf").is_file() and (tmp_path / name / "asset.usda").is_file()
        assert "abstained" in out and "rejected" in out
    if name == "simulate_language":
        assert (tmp_path / name / "asset_motion.usda").is_file()
    if name == "label_from_proposals":
        assert (tmp_path / name / "labelled_asset" / "asset.json").is_file()
        assert "'open the left door' -> [('executed'" in out
