"""The evaluation protocol's scoring rules and ``artlang eval --quick``."""

from __future__ import annotations

import copy
import json
import math
from dataclasses import replace

import numpy as np
import pytest
from scipy import stats

from artlang_warp.cli.main import main
from artlang_warp.config import DEFAULT_GROUNDING
from artlang_warp.data.commands import generate_for_view, object_view
from artlang_warp.encoders import default_text_encoder
from artlang_warp.eval.protocol import (
    AssetCache,
    DirectiveEval,
    RecordEval,
    accuracy,
    dispersion,
    evaluate_record,
    risk_coverage,
)


@pytest.fixture(scope="module")
def cabinet_records():
    recs = generate_for_view(object_view("procedural:cabinet:0"), 60, seed=11)
    for i, r in enumerate(recs):
        r["id"] = f"r{i}"
    return recs


def _one(records, kind):
    return next(r for r in records if r["kind"] == kind)


def test_a_right_grounding_scores_correct_and_a_wrong_truth_does_not(cabinet_records):
    enc, assets = default_text_encoder(), AssetCache()
    rec = _one(cabinet_records, "single")
    ev = evaluate_record(assets(rec["object"]), rec, encoder=enc)
    assert ev.count_ok and ev.complete and all(d.correct and d.target_ok for d in ev.directives)
    wrong = copy.deepcopy(rec)
    others = [p for p in object_view(rec["object"]).parts if p != rec["outcomes"][0]["part"]]
    wrong["outcomes"][0]["part"] = others[0]
    ev = evaluate_record(assets(rec["object"]), wrong, encoder=enc)
    assert not ev.complete and not ev.directives[0].correct
    moved = copy.deepcopy(rec)
    moved["outcomes"][0]["targets"] = [t + 0.01 for t in rec["outcomes"][0]["targets"]]
    ev = evaluate_record(assets(rec["object"]), moved, encoder=enc)
    assert ev.directives[0].correct and not ev.directives[0].target_ok and not ev.complete


def test_should_abstain_directives_count_as_correct_only_when_abstaining(cabinet_records):
    enc, assets = default_text_encoder(), AssetCache()
    rec = _one(cabinet_records, "ambiguous")
    ev = evaluate_record(assets(rec["object"]), rec, encoder=enc)
    assert ev.directives[0].pred_status == "abstained" and ev.directives[0].correct
    forced = evaluate_record(assets(rec["object"]), rec, encoder=enc,
                             config=replace(DEFAULT_GROUNDING, gamma=-math.inf))
    assert forced.directives[0].pred_status == "executed" and not forced.directives[0].correct


def test_oracle_parse_grounds_the_ground_truth_graph(cabinet_records):
    enc, assets = default_text_encoder(), AssetCache()
    rec = _one(cabinet_records, "relational")
    ev = evaluate_record(assets(rec["object"]), rec, encoder=enc, oracle=True)
    assert ev.count_ok and len(ev.directives) == len(rec["outcomes"])
    assert any(not d.actionable for d in ev.directives)  # the landmark is scored on its part


def _rec(obj, oks, margins=None):
    ds = [DirectiveEval("executed", "executed", "p", "p" if ok else "q", True, ok, ok, True, True, True,
                        None if margins is None else margins[i], True) for i, ok in enumerate(oks)]
    return RecordEval("x", obj, "single", [], False, True, all(oks), ds, 0.0, 0.0)


def test_dispersion_is_the_student_t_interval_over_objects():
    evs = [_rec("a", [True, True]), _rec("b", [True, False]), _rec("c", [False, False]), _rec("d", [True, True])]
    d = dispersion(evs)
    vals = np.array([1.0, 0.5, 0.0, 1.0])
    half = stats.t.ppf(0.975, 3) * vals.std(ddof=1) / 2
    assert d["mean"] == pytest.approx(vals.mean()) and d["ci95_high"] == pytest.approx(vals.mean() + half)
    assert accuracy(evs) == pytest.approx(5 / 8)


def test_risk_coverage_rewards_margins_that_rank_errors_last():
    good = [_rec("a", [True, True, False], margins=[0.9, 0.8, 0.1])]
    bad = [_rec("a", [True, True, False], margins=[0.1, 0.2, 0.9])]
    g, b = risk_coverage(good), risk_coverage(bad)
    assert g["aurc"] < b["aurc"]
    assert g["full_coverage_risk"] == pytest.approx(1 / 3) == b["full_coverage_risk"]
    assert g["aurc"] == pytest.approx((0 + 0 + 1 / 3) / 3)


def test_artlang_eval_quick_writes_the_report(tmp_path, capsys):
    out = tmp_path / "rep"
    rc = main(["eval", "--quick", "--out", str(out), "--no-progress", "--no-partnet", "--weights", "seed"])
    assert rc == 0
    doc = json.loads((out / "report.json").read_text())
    for key in ("dataset", "grounding_ablations", "oracle_parser", "command_breakdown", "command_dispersion",
                "ambiguity", "risk_coverage", "anchor_field", "binding_variants", "ablation", "nl_normalize",
                "runtime", "composition_split"):
        assert key in doc, key
    acc = doc["grounding_ablations"]["Global [ours]"]["All"]["accuracy"]
    assert 0.0 <= acc <= 1.0
    md = (out / "report.md").read_text()
    assert "Table supp_grounding_ablations" in md and "0.842" in md
    assert (out / "risk_coverage.png").stat().st_size > 1000
    assert "grounding accuracy" in capsys.readouterr().out
