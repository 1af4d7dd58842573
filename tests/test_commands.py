"""The procedural command dataset: determinism, splits, schema, and that its ground truth is right."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from artlang_warp.data.commands import (
    KINDS,
    SCHEMA_VERSION,
    dataset_objects,
    dataset_stats,
    generate,
    generate_for_view,
    graph_from_json,
    object_view,
    paraphrase_set,
    read_jsonl,
    split_records,
    stress_subset,
    write_jsonl,
)
from artlang_warp.data.commands_templates import geometric_labels, label_structure
from artlang_warp.language import parse


@pytest.fixture(scope="module")
def small():
    return generate(3, n_objects=20, n_commands=900)


def test_deterministic_from_the_seed(small):
    again = generate(3, n_objects=20, n_commands=900)
    assert json.dumps(small, sort_keys=True) == json.dumps(again, sort_keys=True)
    other = generate(4, n_objects=20, n_commands=900)
    assert [r["command"] for r in other] != [r["command"] for r in small]


def test_object_split_is_70_15_15_and_disjoint():
    objs = dataset_objects(0, 100)
    counts = {s: sum(1 for o in objs if o[2] == s) for s in ("train", "val", "test")}
    assert counts == {"train": 70, "val": 15, "test": 15}
    assert len({o[0] for o in objs}) == 100
    assert len({o[1] for o in objs if o[2] == "test"}) >= 10  # test mixes categories


def test_splits_are_disjoint_by_object_and_by_composition(small):
    by_obj = {s: {r["object"] for r in split_records(small, s)} for s in ("train", "val", "test")}
    by_comp = {s: {r["composition"] for r in split_records(small, s, by="composition")} for s in ("train", "val", "test")}
    for sets in (by_obj, by_comp):
        assert not sets["train"] & sets["test"] and not sets["train"] & sets["val"] and not sets["val"] & sets["test"]
        assert all(sets.values())


def test_composition_covers_every_kind_type_and_frame(small):
    st = dataset_stats(small)
    assert set(k for k, n in st["kinds"].items() if n) == set(KINDS)
    assert set(st["magnitude_types"]) == {"endpoint", "absolute_fraction", "relative_fraction", "absolute_metric",
                                          "relative_metric"}
    assert {"camera", "object", "user"} <= set(st["frames"])
    assert 0.01 < st["null_fraction"] < 0.1
    assert 0.45 < st["repeated_parts_fraction"] < 0.85


def test_jsonl_round_trip_and_schema_check(small, tmp_path):
    path = write_jsonl(small[:50], tmp_path / "c.jsonl")
    back = read_jsonl(path)
    assert back == small[:50]
    rec = dict(small[0], schema=SCHEMA_VERSION + 1)
    write_jsonl([rec], tmp_path / "bad.jsonl")
    with pytest.raises(ValueError, match="schema"):
        read_jsonl(tmp_path / "bad.jsonl")


def test_graph_from_json_rebuilds_the_ground_truth_graph(small):
    for r in small[:200]:
        g = graph_from_json(r["graph"])
        js = g.to_json()
        assert len(js["directives"]) == len(r["outcomes"])
        for a, b in zip(js["directives"], r["graph"]["directives"]):
            for key in ("head", "modifiers", "action", "magnitude", "frame", "stage", "actionable", "refers_to"):
                assert a[key] == b[key], (r["command"], key)
        assert [x["relation"] for x in js["relations"]] == [x["relation"] for x in r["graph"]["relations"]]


def test_ground_truth_targets_follow_the_typed_target_and_ranges():
    view = object_view("procedural:cabinet:0")
    recs = generate_for_view(view, 120, seed=5)
    seen_types = set()
    for r in recs:
        for d, o in zip(r["graph"]["directives"], r["outcomes"]):
            if not d["actionable"] or o["status"] != "executed" or o["part"] is None:
                continue
            p = view.parts[o["part"]] if view.parts[o["part"]].own_joint else view.parts[view.parts[o["part"]].parent]
            m = d["magnitude"]
            seen_types.add(m["type"])
            q_now = r["state"].get(p.joint, 0.0) if d["refers_to"] is None else None
            for t in o["targets"]:
                assert p.contains(t), (r["command"], t)
            if q_now is None:
                continue
            qc, qo = p.q_closed, p.q_open
            sigma = 1 if d["action"] == "open" else -1
            want = {"endpoint": qo if sigma > 0 else qc,
                    "absolute_fraction": qc + (m["value"] or 0) * (qo - qc),
                    "relative_fraction": q_now + sigma * (m["value"] or 0) * (qo - qc),
                    "absolute_metric": qc + math.copysign(1, qo - qc) * (m["value"] or 0),
                    "relative_metric": q_now + sigma * math.copysign(1, qo - qc) * (m["value"] or 0)}[m["type"]]
            assert o["targets"][0] == pytest.approx(want), r["command"]
        if r["kind"] == "reject":
            assert r["outcomes"][0]["status"] == "rejected" and not r["outcomes"][0]["targets"]
    assert len(seen_types) == 5


def test_spatial_names_denote_the_right_part_in_every_frame():
    view = object_view("procedural:cabinet:0")  # viewer: left / middle / right door, left / right drawer
    recs = generate_for_view(view, 150, seed=2)
    checked = 0
    for r in recs:
        d, o = r["graph"]["directives"][0], r["outcomes"][0]
        if r["kind"] != "frame":
            continue
        label = view.parts[o["part"]].label
        side = next(m for m in d["modifiers"] if m in ("left", "right"))
        if d["frame"] == "object":
            assert side not in label  # its left door is the viewer's right door
        else:
            assert side in label
        checked += 1
    assert checked >= 5


def test_relations_hold_in_the_geometry(small):
    views = {}
    for r in small:
        for rel in r["graph"]["relations"]:
            if rel["relation"] not in ("above", "below", "left_of", "right_of"):
                continue
            view = views.setdefault(r["object"], object_view(r["object"]))
            src = view.parts[r["outcomes"][rel["source"]]["part"]]
            lm = view.parts[r["outcomes"][rel["target"]]["part"]]
            u = {"above": view.up, "below": -view.up, "left_of": -view.right, "right_of": view.right}[rel["relation"]]
            assert (src.centroid - lm.centroid) @ u > 0, r["command"]


def test_ambiguous_and_absent_referents_have_no_part(small):
    for r in small:
        if r["kind"] == "ambiguous":
            o = r["outcomes"][0]
            assert o["status"] == "abstained" and o["part"] is None and len(o["candidates"]) >= 2
        if r["kind"] == "null":
            o = r["outcomes"][0]
            assert o["status"] == "abstained" and o["candidates"] == [] and o["reason"] == "absent"
            head = r["graph"]["directives"][0]["head"]
            assert head not in object_view(r["object"]).nouns(), r["command"]


def test_the_parser_agrees_with_most_ground_truth_graphs(small):
    agree = sum(len(parse(r["command"]).directives) == len(r["graph"]["directives"]) for r in small)
    assert agree / len(small) > 0.95


def test_stress_subset_has_30_percent_should_abstain(small):
    sub = stress_subset(small, abstain_fraction=0.3)
    frac = np.mean([r["outcomes"][0]["status"] == "abstained" for r in sub])
    assert frac == pytest.approx(0.3, abs=0.03)


def test_paraphrase_groups_share_one_meaning():
    views = [object_view("procedural:dresser:1"), object_view("procedural:fridge:2")]
    recs = paraphrase_set(views, per_object=3, variants=3)
    groups = {}
    for r in recs:
        groups.setdefault(r["group"], []).append(r)
    assert len(groups) >= 4
    for g in groups.values():
        assert sum(r["canonical"] for r in g) == 1 and len(g) >= 2
        assert len({r["command"] for r in g}) == len(g)
        assert len({(r["outcomes"][0]["part"], tuple(r["outcomes"][0]["targets"])) for r in g}) == 1


def test_label_structure_reads_procedural_names():
    assert label_structure("second left drawer from the top") == ("drawer", ["left"], (2, "top", True))
    assert label_structure("top left drawer") == ("drawer", ["top", "left"], None)
    assert label_structure("handle of the second drawer from the top") is None


def test_geometric_names_on_partnet_cabinet(partnet_dir):
    view = object_view("partnet:44781")
    names = {p.name: p.label for p in view.parts.values() if p.label}
    # the viewer's left door is link_1 (tests/test_grounding.py)
    assert names["link_1"] == "left door" and names["link_0"] == "right door"
    assert geometric_labels([], view.right, view.up) == {}
