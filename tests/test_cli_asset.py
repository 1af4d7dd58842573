"""``artlang info`` / ``pose`` / ``export``: outputs, and one clear error line with exit code 2 on bad input."""

from __future__ import annotations

import json
import math
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

from artlang_warp.asset import load_asset
from artlang_warp.asset.urdf_loader import load_urdf
from artlang_warp.cli.main import main

from conftest import partnet_ids

PARTNET = partnet_ids()

LIMIT = '<limit lower="{lo}" upper="{hi}" effort="1" velocity="1"/>'


def _link(name, geometry='<box size="0.4 0.1 0.8"/>'):
    return f'<link name="{name}"><visual><geometry>{geometry}</geometry></visual></link>\n'


def _joint(name, parent, child, kind="revolute", *, xyz="0.2 0 0", axis="0 0 1", limit=LIMIT.format(lo=0, hi=1.5)):
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{xyz}" rpy="0 0 0"/><axis xyz="{axis}"/>{limit}</joint>\n')


def _robot(body: str) -> str:
    return f'<?xml version="1.0"?>\n<robot name="cab">\n{body}</robot>\n'


GOOD = _robot(_link("base", '<box size="1 0.6 1"/>') + _link("door") + _link("drawer")
              + _joint("hinge", "base", "door")
              + _joint("slide", "base", "drawer", "prismatic", xyz="0 0 -0.3", axis="-1 0 0",
                       limit=LIMIT.format(lo=0, hi=0.4)))

BAD_URDFS = {
    "malformed_xml": '<?xml version="1.0"?>\n<robot name="r"><link name="a"></robot>\n',
    "missing_mesh": _robot(_link("base", '<mesh filename="meshes/gone.obj"/>')),
    "duplicate_link": _robot(_link("base") + _link("door") + _link("door") + _joint("hinge", "base", "door")),
    "joint_cycle": _robot(_link("base") + _link("a") + _link("b") + _joint("j1", "a", "b") + _joint("j2", "b", "a")),
    "nan_origin": _robot(_link("base") + _link("door") + _joint("hinge", "base", "door", xyz="0.2 nan 0")),
    "zero_axis": _robot(_link("base") + _link("door") + _joint("hinge", "base", "door", axis="0 0 0")),
    "xxe": ('<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY x SYSTEM "file:///etc/passwd">]>\n'
            '<robot name="&x;"><link name="base"/></robot>\n'),
}


@pytest.fixture
def good_urdf(tmp_path) -> Path:
    p = tmp_path / "cab.urdf"
    p.write_text(GOOD, encoding="utf-8")
    return p


def _run(capsys, argv):
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def assert_one_line_error(rc, err, *, command, match=None):
    assert rc == 2, err
    assert err.strip().count("\n") == 0, err
    assert "Traceback" not in err
    assert err.startswith(f"artlang {command}: error: "), err
    if match is not None:
        assert match in err, err


# --------------------------------------------------------------------------------------- info
def test_info_json_shape(capsys, good_urdf):
    rc, out, err = _run(capsys, ["info", good_urdf, "--json"])
    assert rc == 0 and err == ""
    doc = json.loads(out)
    assert doc["frame"] == {"up": "+z", "front": "+x"}
    assert [p["name"] for p in doc["parts"]] == ["base", "door", "drawer"]
    for p in doc["parts"]:
        assert {"name", "label", "movable"} <= set(p)
        assert isinstance(p["movable"], bool)
    assert [p["movable"] for p in doc["parts"]] == [False, True, True]
    joints = {j["name"]: j for j in doc["joints"]}
    for j in joints.values():
        assert {"name", "type", "parent", "child", "axis", "pivot", "lower", "upper"} <= set(j)
        assert len(j["axis"]) == 3 and all(isinstance(c, float) for c in j["axis"])
    hinge, slide = joints["hinge"], joints["slide"]
    assert (hinge["type"], hinge["parent"], hinge["child"]) == ("revolute", "base", "door")
    np.testing.assert_allclose(hinge["axis"], [0, 0, 1])
    np.testing.assert_allclose(hinge["pivot"], [0.2, 0, 0], atol=1e-12)
    assert (hinge["lower"], hinge["upper"]) == (0.0, 1.5)
    assert slide["type"] == "prismatic" and slide["pivot"] is None
    np.testing.assert_allclose(slide["axis"], [-1, 0, 0])
    assert (slide["lower"], slide["upper"]) == (0.0, 0.4)


def test_info_json_matches_asset_info_for_partnet(capsys, partnet_dir):
    pid = "44781" if "44781" in PARTNET else PARTNET[0]
    rc, out, err = _run(capsys, ["info", partnet_dir / pid, "--json"])
    assert rc == 0
    doc = json.loads(out)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        want = load_asset(partnet_dir / pid).info()
    assert doc == json.loads(json.dumps(want))
    assert doc["frame"] == {"up": "+z", "front": "-x"}
    assert any(p["label"] == "door" for p in doc["parts"]) or pid != "44781"
    if pid == "44781":  # the handle in the door's own mesh, in the JSON and in the table
        door = next(p for p in doc["parts"] if p["name"] == "link_0")
        assert door["visual_parts"] == ["cabinet door surface", "handle"]
        rc, out, _ = _run(capsys, ["info", partnet_dir / pid])
        assert rc == 0 and re.search(r"^link_0 +door \(\+ handle\) +yes", out, re.M)


def test_info_text_and_overrides(capsys, good_urdf, tmp_path):
    labels = tmp_path / "labels.json"
    labels.write_text('{"door": "left door"}', encoding="utf-8")
    rc, out, err = _run(capsys, ["info", good_urdf, "--labels", labels, "--up", "+y", "--front=-z"])
    assert rc == 0 and err == ""
    assert "frame: up +y, front -z" in out and "left door" in out and "hinge" in out
    rc, out, _ = _run(capsys, ["info", good_urdf, "--labels", labels, "--json", "--front=-x"])
    doc = json.loads(out)
    assert doc["frame"] == {"up": "+z", "front": "-x"}
    assert {p["name"]: p["label"] for p in doc["parts"]}["door"] == "left door"


@pytest.mark.filterwarnings("always::UserWarning")  # the suite may silence this loader warning
def test_info_warning_is_one_line_and_still_succeeds(capsys, tmp_path):
    p = tmp_path / "w.urdf"
    p.write_text(_robot(_link("base") + _link("door") + _joint("hinge", "base", "door", axis="0 0 3")), encoding="utf-8")
    rc, out, err = _run(capsys, ["info", p, "--json"])
    assert rc == 0
    assert err.strip().count("\n") == 0 and err.startswith("artlang: warning: ") and "not unit length" in err
    np.testing.assert_allclose(json.loads(out)["joints"][0]["axis"], [0, 0, 1])


# --------------------------------------------------------------------------------------- pose
@pytest.mark.parametrize("suffix", ["obj", "ply", "stl", "glb"])
def test_pose_writes_a_mesh(capsys, good_urdf, tmp_path, suffix):
    import trimesh

    out_file = tmp_path / f"posed.{suffix}"
    rc, out, err = _run(capsys, ["pose", good_urdf, "--set", "hinge=45deg", "--set", "slide=20cm", "--out", out_file])
    assert rc == 0 and err == "" and f"wrote {out_file}" in out
    mesh = trimesh.load(str(out_file), force="mesh")
    want = load_asset(good_urdf).posed_mesh({"hinge": math.pi / 4, "slide": 0.2})
    assert len(mesh.faces) == len(want.faces)
    np.testing.assert_allclose(mesh.bounds, want.bounds, atol=1e-6)
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_pose_reads_a_state_file_and_set_overrides_it(capsys, good_urdf, tmp_path):
    import trimesh

    state = tmp_path / "state.json"
    state.write_text('{"hinge": 1.0, "slide": 0.1}', encoding="utf-8")
    out_file = tmp_path / "p.obj"
    rc, _, err = _run(capsys, ["pose", good_urdf, "--state", state, "--set", "slide=0.3", "--out", out_file])
    assert rc == 0 and err == ""
    want = load_asset(good_urdf).posed_mesh({"hinge": 1.0, "slide": 0.3})
    got = trimesh.load(str(out_file), force="mesh", process=False)
    np.testing.assert_allclose(got.bounds, want.bounds, atol=1e-6)


def test_pose_out_of_range_allowed_with_flag(capsys, good_urdf, tmp_path):
    rc, _, err = _run(capsys, ["pose", good_urdf, "--set", "hinge=2.5", "--allow-out-of-range", "--out",
                               tmp_path / "p.obj"])
    assert rc == 0 and err == "" and (tmp_path / "p.obj").is_file()


# ------------------------------------------------------------------------------------- export
def test_export_writes_urdf_and_usd_that_load(capsys, good_urdf, tmp_path):
    from pxr import Usd, UsdPhysics

    urdf, usd = tmp_path / "out" / "cab.urdf", tmp_path / "out" / "cab.usda"
    rc, out, err = _run(capsys, ["export", good_urdf, "--urdf", urdf, "--usd", usd, "--json"])
    assert rc == 0 and err == ""
    assert json.loads(out) == {"written": {"urdf": str(urdf), "usd": str(usd)}, "verified": True}
    graph, _ = load_urdf(urdf)
    assert sorted(j.type.value for j in graph.movable_joints) == ["prismatic", "revolute"]
    assert (tmp_path / "out" / "cab.artlang.json").is_file() and (tmp_path / "out" / "cab_meshes").is_dir()
    stage = Usd.Stage.Open(str(usd))
    assert stage.GetDefaultPrim().HasAPI(UsdPhysics.ArticulationRootAPI)
    assert sum(p.IsA(UsdPhysics.RevoluteJoint) or p.IsA(UsdPhysics.PrismaticJoint) for p in stage.Traverse()) == 2


def test_export_text_output_state_and_keep_names(capsys, good_urdf, tmp_path):
    state = tmp_path / "state.json"
    state.write_text('{"hinge": 0.5}', encoding="utf-8")
    urdf = tmp_path / "k.urdf"
    rc, out, err = _run(capsys, ["export", good_urdf, "--urdf", urdf, "--keep-names", "--no-verify", "--state", state])
    assert rc == 0 and err == ""
    assert out.strip() == f"wrote URDF: {urdf}"
    graph, _ = load_urdf(urdf)
    assert sorted(graph.parts) == ["base", "door", "drawer"]
    assert graph.recorded_state == {"hinge": 0.5, "slide": 0.0}


def test_export_partnet(capsys, partnet_dir, tmp_path):
    pid = PARTNET[0]
    urdf, usd = tmp_path / "p.urdf", tmp_path / "p.usda"
    rc, out, err = _run(capsys, ["export", partnet_dir / pid, "--urdf", urdf, "--usd", usd])
    assert rc == 0, err
    assert "loaded back: ok" in out and urdf.is_file() and usd.is_file()


# ----------------------------------------------------------------------------------- errors
def _argv(command: str, asset, tmp_path: Path) -> list:
    if command == "info":
        return ["info", asset, "--json"]
    if command == "pose":
        return ["pose", asset, "--out", tmp_path / "posed.obj"]
    return ["export", asset, "--urdf", tmp_path / "ex.urdf", "--usd", tmp_path / "ex.usda"]


def _no_outputs(tmp_path: Path) -> bool:
    return not any(p.name.startswith(("posed", "ex", ".")) for p in tmp_path.iterdir())


@pytest.mark.parametrize("command", ["info", "pose", "export"])
@pytest.mark.parametrize("case", sorted(BAD_URDFS))
def test_bad_asset_is_one_error_line(capsys, tmp_path, command, case):
    path = tmp_path / f"{case}.urdf"
    path.write_text(BAD_URDFS[case], encoding="utf-8")
    rc, out, err = _run(capsys, _argv(command, path, tmp_path))
    expected = {"malformed_xml": "not well-formed XML", "missing_mesh": "mesh file not found",
                "duplicate_link": "duplicate link name 'door'", "joint_cycle": "cycle",
                "nan_origin": "non-finite", "zero_axis": "zero-length", "xxe": "entities"}[case]
    assert_one_line_error(rc, err, command=command, match=expected)
    assert out == ""
    assert _no_outputs(tmp_path)
    if case == "xxe":
        assert "root:" not in err


@pytest.mark.parametrize("command", ["info", "pose", "export"])
def test_missing_file_is_one_error_line(capsys, tmp_path, command):
    rc, out, err = _run(capsys, _argv(command, tmp_path / "nowhere.urdf", tmp_path))
    assert_one_line_error(rc, err, command=command, match="asset not found")
    assert out == ""


@pytest.mark.parametrize("setting,match", [
    ("hinge", "--set expects JOINT=VALUE"),
    ("hinge=", "--set expects JOINT=VALUE"),
    ("=0.5", "--set expects JOINT=VALUE"),
    ("hinge=abc", "--set expects JOINT=VALUE"),
    ("hinge=0.5furlongs", "--set expects JOINT=VALUE"),
    ("hinge=nan", "--set expects JOINT=VALUE"),
    ("ghost=0.5", "no joint named 'ghost'"),
    ("hinge=2.0", "outside its range"),
    ("hinge=-10deg", "outside its range"),
    ("slide=50cm", "outside its range"),
])
def test_bad_set_is_one_error_line(capsys, good_urdf, tmp_path, setting, match):
    rc, out, err = _run(capsys, ["pose", good_urdf, "--set", setting, "--out", tmp_path / "posed.obj"])
    assert_one_line_error(rc, err, command="pose", match=match)
    assert out == "" and not (tmp_path / "posed.obj").exists()


@pytest.mark.parametrize("argv_tail,match", [
    (["--labels", "MISSING"], "labels file not found"),
    (["--labels", "LABELS_BAD"], "unknown part 'ghost'"),
    (["--up", "sideways"], "axis must be one of"),
    (["--up", "+x", "--front", "+x"], "perpendicular"),
    (["--package", "nodir"], "--package expects NAME=DIR"),
    (["--state", "MISSING"], "state file not found"),
    (["--state", "STATE_BAD"], "must hold {joint_name: number}"),
])
def test_bad_options_are_one_error_line(capsys, good_urdf, tmp_path, argv_tail, match):
    (tmp_path / "labels_bad.json").write_text('{"ghost": "door"}', encoding="utf-8")
    (tmp_path / "state_bad.json").write_text('{"hinge": "open"}', encoding="utf-8")
    subst = {"MISSING": tmp_path / "missing.json", "LABELS_BAD": tmp_path / "labels_bad.json",
             "STATE_BAD": tmp_path / "state_bad.json"}
    tail = [subst.get(a, a) for a in argv_tail]
    rc, out, err = _run(capsys, ["pose", good_urdf, "--out", tmp_path / "posed.obj", *tail])
    assert_one_line_error(rc, err, command="pose", match=match)
    assert not (tmp_path / "posed.obj").exists()


def test_pose_bad_output_suffix(capsys, good_urdf, tmp_path):
    rc, _, err = _run(capsys, ["pose", good_urdf, "--out", tmp_path / "posed.xyz"])
    assert_one_line_error(rc, err, command="pose", match="--out must end in")


@pytest.mark.parametrize("argv_tail,match", [
    ([], "nothing to export"),
    (["--urdf", "OUT/x.xml"], "must end in .urdf"),
    (["--usd", "OUT/x.obj"], "must end in .usd, .usda or .usdc"),
])
def test_export_errors(capsys, good_urdf, tmp_path, argv_tail, match):
    tail = [str(a).replace("OUT", str(tmp_path)) for a in argv_tail]
    rc, out, err = _run(capsys, ["export", good_urdf, *tail])
    assert_one_line_error(rc, err, command="export", match=match)
    assert [p.name for p in tmp_path.iterdir()] == ["cab.urdf"]


def test_internal_error_is_one_line_with_exit_code_1(capsys, good_urdf, monkeypatch):
    from artlang_warp.cli import asset_cmds

    def broken(args):
        raise RuntimeError("surprise")

    monkeypatch.setattr(asset_cmds, "asset_from_args", broken)
    rc, _, err = _run(capsys, ["info", good_urdf])
    assert rc == 1 and err.strip().count("\n") == 0 and "Traceback" not in err
    assert "internal error: RuntimeError: surprise (rerun with --debug)" in err


def test_usage_error_exits_2(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["pose"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.strip().count("\n") == 0 and "Traceback" not in err
