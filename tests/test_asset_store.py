"""The persistent asset format: exact save → load, versioning, malformed folders, atomic replace."""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest

from artlang_warp.asset import (
    FORMAT_VERSION,
    ArticulationGraph,
    Asset,
    Frame,
    Joint,
    JointType,
    Part,
    load_asset,
    load_asset_dir,
    save_asset,
)
from artlang_warp.asset import store as store_mod
from artlang_warp.asset.se3 import exp_se3, make_transform, prismatic_twist, revolute_twist, rpy_to_matrix
from artlang_warp.errors import AssetError

from conftest import partnet_ids


def _asset() -> Asset:
    """An asset exercising every field the format stores, with awkward float values."""
    rng = np.random.default_rng(0)
    parts = [
        Part("base", rng.normal(size=(40, 3)), rng.integers(0, 40, size=(30, 3)), label="body",
             raw_label="furniture_body", attributes={"colour": "white", "n": 3, "nested": {"a": [1, 2.5]}}),
        Part("door", rng.normal(size=(8, 3)) * 1e-7, [[0, 1, 2], [2, 3, 4]], label="left door"),
        Part("knob"),  # no geometry
        Part("drawer", np.array([[0.1 + 0.2, 1 / 3, -0.0], [1e-300, 5e-324, 1e300], [math.pi, math.e, 2.0 ** 0.5]]),
             [[0, 1, 2]], label="drawer", raw_label="slider_drawer"),
        Part("wheel", rng.normal(size=(5, 3)), [[0, 1, 2]], label="wheel"),
    ]
    joints = [
        Joint("hinge", JointType.REVOLUTE, "base", "door", twist=revolute_twist(rng.normal(size=3), rng.normal(size=3)),
              J0=exp_se3(rng.normal(size=6)), q0=0.1 + 0.2, q1=1 / 3 * 4, lower=-0.0, upper=1.6, rest=0.3,
              effort=12.5, velocity=None, confidence=0.87, attributes={"open_state": 1, "low_confidence": False}),
        Joint("knob_fix", JointType.FIXED, "door", "knob", twist=np.zeros(6),
              J0=make_transform(rpy_to_matrix([0.1, 0.2, 0.3]), [0.45, -0.02, 1e-17])),
        Joint("slide", JointType.PRISMATIC, "base", "drawer", twist=prismatic_twist([1.0, 2.0, 2.0]),
              J0=exp_se3(rng.normal(size=6)), q0=0.0, q1=0.4, lower=0.0, upper=0.4, rest=0.0, effort=None,
              velocity=0.25),
        Joint("spin", JointType.CONTINUOUS, "base", "wheel", twist=revolute_twist([0, 0, 1], [0.2, 0, 0]),
              J0=np.eye(4), q0=0.0, q1=2 * math.pi),
    ]
    graph = ArticulationGraph(parts, joints, frame=Frame(up="+y", front="-z"))
    meta = {"category": "cabinet", "seed": 7, "ratio": 0.1 + 0.2, "labels": {"door": "left door"},
            "list": [1, "two", None, True], "empty": {}}
    arrays = {"anchors": rng.normal(size=(5, 16)).astype(np.float32), "field/points": rng.normal(size=(100, 3)),
              "ids": np.arange(12, dtype=np.int32).reshape(3, 4), "mask": rng.random(7) > 0.5,
              "scalar": np.array(3.5)}
    return Asset(graph=graph, name="test cabinet", source="/some/where.urdf", meta=meta, arrays=arrays)


JOINT_FIELDS = ("name", "type", "parent", "child", "q0", "q1", "lower", "upper", "rest", "effort", "velocity",
                "confidence", "attributes")


def assert_assets_identical(a: Asset, b: Asset) -> None:
    ga, gb = a.graph, b.graph
    assert list(ga.parts) == list(gb.parts)
    for n in ga.parts:
        pa, pb = ga.parts[n], gb.parts[n]
        assert np.array_equal(pa.vertices, pb.vertices) and pa.vertices.dtype == pb.vertices.dtype == np.float64
        assert np.array_equal(pa.faces, pb.faces) and pa.faces.dtype == pb.faces.dtype == np.int64
        # -0.0 and other sign bits survive too
        assert np.array_equal(np.signbit(pa.vertices), np.signbit(pb.vertices))
        assert (pa.label, pa.raw_label, pa.attributes) == (pb.label, pb.raw_label, pb.attributes)
    assert [j.name for j in ga.joints] == [j.name for j in gb.joints]
    for ja, jb in zip(ga.joints, gb.joints):
        for f in JOINT_FIELDS:
            va, vb = getattr(ja, f), getattr(jb, f)
            assert va == vb and type(va) is type(vb), (ja.name, f, va, vb)
        assert np.array_equal(ja.twist, jb.twist) and np.array_equal(ja.J0, jb.J0)
    assert ga.root == gb.root
    assert np.array_equal(ga.frame.up, gb.frame.up) and np.array_equal(ga.frame.front, gb.frame.front)
    assert (a.name, a.source, a.meta) == (b.name, b.source, b.meta)
    assert sorted(a.arrays) == sorted(b.arrays)
    for k in a.arrays:
        assert np.array_equal(a.arrays[k], b.arrays[k]) and a.arrays[k].dtype == b.arrays[k].dtype, k
        assert a.arrays[k].shape == b.arrays[k].shape


def test_save_load_round_trip_is_exact(tmp_path):
    a = _asset()
    out = save_asset(a, tmp_path / "cab")
    assert out == tmp_path / "cab"
    b = load_asset_dir(out)
    assert_assets_identical(a, b)
    assert_assets_identical(a, load_asset(out))  # load_asset recognises the folder
    doc = json.loads((out / "asset.json").read_text(encoding="utf-8"))
    assert doc["format"] == "artlang-asset" and doc["version"] == FORMAT_VERSION == 1
    assert sorted(p.name for p in out.iterdir()) == ["arrays.npz", "asset.json"]
    # and the reloaded asset computes the same FK
    q = {"hinge": 0.9, "slide": 0.2, "spin": -2.0}
    for n, t in a.graph.fk(q).items():
        assert np.array_equal(t, b.graph.fk(q)[n])


def test_round_trip_twice_is_a_fixed_point(tmp_path):
    a = _asset()
    b = load_asset_dir(save_asset(a, tmp_path / "one"))
    c = load_asset_dir(save_asset(b, tmp_path / "two"))
    assert_assets_identical(a, c)
    assert (tmp_path / "one" / "asset.json").read_bytes() == (tmp_path / "two" / "asset.json").read_bytes()


def test_save_bare_graph_and_asset_save(tmp_path):
    a = _asset()
    save_asset(a.graph, tmp_path / "g", name="bare")
    b = load_asset_dir(tmp_path / "g")
    assert b.name == "bare" and b.meta == {} and b.arrays == {}
    a.save(tmp_path / "via_method")
    assert_assets_identical(a, load_asset_dir(tmp_path / "via_method"))


def test_numpy_meta_and_attributes_become_json(tmp_path):
    a = _asset()
    a.meta["np"] = {"f": np.float32(0.5), "i": np.int64(4), "v": np.arange(3)}
    a.graph.parts["base"].attributes["np"] = np.array([[1.0, 2.0]])
    b = load_asset_dir(save_asset(a, tmp_path / "x"))
    assert b.meta["np"] == {"f": 0.5, "i": 4, "v": [0, 1, 2]}
    assert b.graph.parts["base"].attributes["np"] == [[1.0, 2.0]]


def test_reserved_array_name_is_refused_and_nothing_written(tmp_path):
    a = _asset()
    a.arrays["mesh/0/vertices"] = np.zeros(3)
    with pytest.raises(AssetError, match="reserved"):
        save_asset(a, tmp_path / "x")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("pid", partnet_ids() or [pytest.param("none", marks=pytest.mark.skip("no PartNet-Mobility data"))])
def test_partnet_round_trip_is_exact(partnet_dir, tmp_path, pid):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        a = load_asset(partnet_dir / pid)
    b = load_asset(save_asset(a, tmp_path / pid))
    assert_assets_identical(a, b)


# ------------------------------------------------------------------------------ version & damage
def _edit_doc(folder: Path, **changes) -> None:
    doc = json.loads((folder / "asset.json").read_text(encoding="utf-8"))
    doc.update(changes)
    (folder / "asset.json").write_text(json.dumps(doc), encoding="utf-8")


@pytest.fixture
def saved(tmp_path) -> Path:
    return save_asset(_asset(), tmp_path / "asset")


def test_version_too_new_is_a_clear_error(saved):
    _edit_doc(saved, version=FORMAT_VERSION + 1)
    with pytest.raises(AssetError, match=rf"newer artlang_warp \(format version {FORMAT_VERSION + 1}; "
                                         rf"this one reads up to {FORMAT_VERSION}\); upgrade"):
        load_asset_dir(saved)
    with pytest.raises(AssetError, match="newer"):
        load_asset(saved)


@pytest.mark.parametrize("changes,match", [
    ({"version": 0}, "no longer supported"),
    ({"version": "1"}, "no integer version"),
    ({"version": None}, "no integer version"),
    ({"format": "something-else"}, "not an artlang asset"),
])
def test_bad_format_or_version(saved, changes, match):
    _edit_doc(saved, **changes)
    with pytest.raises(AssetError, match=match):
        load_asset_dir(saved)


def test_missing_asset_json(saved):
    (saved / "asset.json").unlink()
    with pytest.raises(AssetError, match="no asset.json"):
        load_asset_dir(saved)
    with pytest.raises(AssetError, match="without asset.json"):
        load_asset(saved)


@pytest.mark.parametrize("text", ['{"format": "artlang-asset", "version": 1, "parts": [', "", "\x00\x01garbage",
                                  "[1, 2, 3]", '"a string"', "null"])
def test_garbled_asset_json_text(saved, text):
    (saved / "asset.json").write_text(text, encoding="utf-8")
    with pytest.raises(AssetError, match="asset.json"):
        load_asset_dir(saved)


def test_asset_json_not_utf8(saved):
    (saved / "asset.json").write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(AssetError, match="not valid JSON"):
        load_asset_dir(saved)


@pytest.mark.parametrize("field,value", [
    ("parts", None), ("parts", 3), ("parts", [{"name": "base"}]), ("parts", ["base"]),
    ("joints", [{"name": "j"}]), ("joints", 5), ("frame", {"up": [0, 0, 1]}), ("frame", {"up": [0, 0, 1], "front": [0, 0, 1]}),
    ("frame", None), ("root", "ghost"), ("arrays", 5), ("arrays", [7]), ("meta", [1, 2]),
])
def test_garbled_asset_json_structure(saved, field, value):
    _edit_doc(saved, **{field: value})
    with pytest.raises(AssetError):
        load_asset_dir(saved)


def test_garbled_joint_entries(saved):
    doc = json.loads((saved / "asset.json").read_text(encoding="utf-8"))
    for mutate in (lambda j: j.update(twist=[1.0, 2.0]), lambda j: j.update(J0="eye"),
                   lambda j: j.update(type="ball"), lambda j: j.update(q0="zero"),
                   lambda j: j.update(twist=[float("nan")] * 6), lambda j: j.pop("child")):
        bad = json.loads(json.dumps(doc))
        mutate(bad["joints"][0])
        (saved / "asset.json").write_text(json.dumps(bad), encoding="utf-8")
        with pytest.raises(AssetError):
            load_asset_dir(saved)


def test_missing_or_corrupt_arrays(saved):
    data = (saved / "arrays.npz").read_bytes()
    (saved / "arrays.npz").write_bytes(data[: len(data) // 2])
    with pytest.raises(AssetError, match="arrays.npz cannot be read"):
        load_asset_dir(saved)
    (saved / "arrays.npz").unlink()
    with pytest.raises(AssetError, match="no arrays.npz"):
        load_asset_dir(saved)
    np.savez(saved / "arrays.npz", other=np.zeros(3))  # readable, but the meshes are missing
    with pytest.raises(AssetError, match="malformed"):
        load_asset_dir(saved)


def test_pickled_arrays_are_not_loaded(saved):
    with open(saved / "arrays.npz", "wb") as f:
        np.savez(f, **{"mesh/0/vertices": np.array([object()], dtype=object)})
    with pytest.raises(AssetError):
        load_asset_dir(saved)


# ------------------------------------------------------------------------------------- atomicity
def _leftovers(parent: Path, keep: str) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if p.name != keep)


def test_failing_save_leaves_the_old_folder_intact(tmp_path, monkeypatch):
    a = _asset()
    target = save_asset(a, tmp_path / "asset")
    before = {p.name: p.read_bytes() for p in target.iterdir()}

    def boom(*args, **kwargs):
        raise OSError("disk full")

    b = _asset()
    b.graph.parts["base"].label = "changed"
    monkeypatch.setattr(store_mod.np, "savez", boom)
    with pytest.raises(OSError, match="disk full"):
        save_asset(b, target)
    monkeypatch.undo()
    assert {p.name: p.read_bytes() for p in target.iterdir()} == before
    assert _leftovers(tmp_path, "asset") == []
    assert_assets_identical(a, load_asset_dir(target))


def test_failing_first_save_leaves_nothing(tmp_path, monkeypatch):
    def boom(*args, **kwargs):
        raise RuntimeError("interrupted")

    monkeypatch.setattr(store_mod.np, "savez", boom)
    with pytest.raises(RuntimeError):
        save_asset(_asset(), tmp_path / "asset")
    assert list(tmp_path.iterdir()) == []


def test_successful_save_replaces_the_folder_whole(tmp_path):
    target = save_asset(_asset(), tmp_path / "asset")
    (target / "stale.txt").write_text("from an older save", encoding="utf-8")
    b = _asset()
    b.arrays = {"only": np.ones(2)}
    save_asset(b, target)
    assert sorted(p.name for p in target.iterdir()) == ["arrays.npz", "asset.json"]
    assert sorted(load_asset_dir(target).arrays) == ["only"]
    assert _leftovers(tmp_path, "asset") == []


def test_arrays_listed_in_asset_json_must_be_present(saved):
    with np.load(saved / "arrays.npz") as z:
        kept = {k: z[k] for k in z.files if k != "anchors"}
    with open(saved / "arrays.npz", "wb") as f:
        np.savez(f, **kept)
    with pytest.raises(AssetError, match=r"lacks arrays that asset.json lists: \['anchors'\]"):
        load_asset_dir(saved)
