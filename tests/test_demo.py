"""`artlang demo --quick` runs the whole pipeline and shows every capability it promises."""

from __future__ import annotations

import json

import pytest

from artlang_warp.cli.main import main
from artlang_warp.demo import DEMO_COMMANDS


@pytest.mark.slow
def test_demo_quick_end_to_end(tmp_path, capsys):
    out = tmp_path / "demo"
    assert main(["demo", "--quick", "--no-progress", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "status" in printed and "pictures and exports in" in printed
    doc = json.loads((out / "summary.json").read_text())
    rows = doc["rows"]
    by_cmd = {}
    for r in rows:
        by_cmd.setdefault(r["command"], []).append(r)
    assert set(by_cmd) == {c for _, c, _ in DEMO_COMMANDS}
    # The recovered, bound parts are acted on by geometry and names, not by their file names.
    assert all(r["part"] is None or r["part"].startswith("part_") for r in rows)
    assert by_cmd["open the left door"][0]["truth"] == "left door"
    assert by_cmd["pull out the top drawer"][0]["truth"] == "top drawer"
    assert by_cmd["open the second drawer from the top halfway"][0]["truth"] == "middle drawer"
    assert by_cmd["open the drawer above the bottom drawer"][0]["truth"] == "middle drawer"
    assert sorted(r["truth"] for r in by_cmd["open both doors"]) == ["left door", "right door"]
    amb = by_cmd["open the door"][0]
    assert amb["status"] == "abstained" and "left" in amb["question"] and "right" in amb["question"]
    rej = by_cmd["open the left door by 200 degrees"][0]
    assert rej["status"] == "rejected" and "200°" in rej["reason"]
    for r in rows:
        if r["status"] == "executed":
            assert r["reached"] == pytest.approx(r["target"], abs=0.02)
    for name in ("demo_cabinet.urdf", "demo_cabinet.usda", "index.html", "contact_sheet.png",
                 "00_reference_view.png", "90_sweep.png", "summary.txt"):
        assert (out / name).is_file(), name
    assert any(p.name.endswith("_abstention.png") for p in out.iterdir())
    assert (out / "asset" / "asset.json").is_file()
