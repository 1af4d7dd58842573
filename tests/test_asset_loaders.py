"""URDF loader (primitives, mesh paths, hostile XML, joint conventions), PartNet-Mobility, labels.

FK is checked against yourdfpy on random configurations for every PartNet-Mobility object in
../shared (skipped when absent) and on generated chains with rotated joint origins.
"""

from __future__ import annotations

import math
import os
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

from artlang_warp.asset import load_asset, load_labels, normalize_label, sanitize_name
from artlang_warp.asset.graph import JointType
from artlang_warp.asset.partnet import load_partnet, read_semantics
from artlang_warp.asset.se3 import exp_se3, make_transform, rpy_to_matrix
from artlang_warp.asset.urdf_loader import load_urdf
from artlang_warp.errors import AssetError

from conftest import partnet_ids

FK_TOL = 1e-12
"""Our float64 FK against yourdfpy's (both compose 4×4 matrices; differences are rounding)."""

LIMIT = '<limit lower="{lo}" upper="{hi}" effort="1" velocity="1"/>'


# ---------------------------------------------------------------------------------------- helpers
def _link(name: str, geometry: str | None = '<box size="0.1 0.2 0.3"/>', *, origin: str = "",
          kind: str = "visual") -> str:
    if geometry is None:
        return f'<link name="{name}"/>\n'
    return f'<link name="{name}"><{kind}>{origin}<geometry>{geometry}</geometry></{kind}></link>\n'


def _joint(name: str, parent: str, child: str, kind: str = "revolute", *, xyz: str = "0 0 0",
           rpy: str = "0 0 0", axis: str | None = "0 0 1", limit: str | None = LIMIT.format(lo=-1, hi=1)) -> str:
    ax = "" if axis is None else f'<axis xyz="{axis}"/>'
    lim = "" if limit is None else limit
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{xyz}" rpy="{rpy}"/>{ax}{lim}</joint>\n')


def _robot(body: str, *, name: str = "r", prolog: str = '<?xml version="1.0"?>\n') -> str:
    return f'{prolog}<robot name="{name}">\n{body}</robot>\n'


def _write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def _write_obj(path: Path, vertices, faces) -> Path:
    lines = [f"v {float(x)!r} {float(y)!r} {float(z)!r}" for x, y, z in np.asarray(vertices, float)]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in np.asarray(faces, int)]
    return _write(path, "\n".join(lines) + "\n")


TETRA_V = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]) * 0.1
TETRA_F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])


def _load(path: Path, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)  # a clean file loads without our warnings
        return load_urdf(path, **kw)[0]


def _yourdfpy(path: Path, *, load_meshes: bool = False):
    import yourdfpy

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = yourdfpy.URDF.load(str(path), build_scene_graph=True, load_meshes=load_meshes)
    # The URDF spec asks for unit axes; like Newton and MuJoCo we normalise, yourdfpy does not
    # (it translates a prismatic joint by q·axis), so compare against a normalised yourdfpy model.
    for j in u.robot.joints:
        if j.axis is not None and np.linalg.norm(j.axis) > 0:
            j.axis = np.asarray(j.axis, float) / np.linalg.norm(j.axis)
    return u


def _random_cfg(graph, rng) -> dict[str, float]:
    q = {}
    for j in graph.movable_joints:
        lo, hi = (j.lower, j.upper) if j.lower is not None else (-math.pi, math.pi)
        q[j.name] = float(rng.uniform(lo, hi))
    return q


def _assert_fk_matches_yourdfpy(graph, u, q):
    u.update_cfg(q)
    tf = graph.fk(q)
    for link in graph.parts:
        np.testing.assert_allclose(tf[link], u.get_transform(frame_to=link, frame_from=u.base_link),
                                   atol=FK_TOL, rtol=0, err_msg=f"link {link} at {q}")


# ---------------------------------------------------------------------------------- primitives
def test_box_cylinder_sphere_primitives(tmp_path):
    body = (_link("base", '<box size="0.2 0.4 0.6"/>')
            + _link("can", '<cylinder radius="0.05" length="0.3"/>',
                    origin='<origin xyz="1 2 3" rpy="0 0 0"/>')
            + _link("ball", '<sphere radius="0.25"/>', kind="collision")  # collision when no visual
            + _joint("j_can", "base", "can", "fixed", axis=None, limit=None)
            + _joint("j_ball", "base", "ball", "fixed", axis=None, limit=None))
    g = _load(_write(tmp_path / "prims.urdf", _robot(body)))
    base, can, ball = g.parts["base"], g.parts["can"], g.parts["ball"]
    np.testing.assert_allclose(base.vertices.min(0), [-0.1, -0.2, -0.3], atol=1e-12)
    np.testing.assert_allclose(base.vertices.max(0), [0.1, 0.2, 0.3], atol=1e-12)
    assert len(base.faces) == 12
    c = can.vertices - [1, 2, 3]  # the visual origin is applied
    np.testing.assert_allclose([c[:, 2].min(), c[:, 2].max()], [-0.15, 0.15], atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(c[:, :2], axis=1).max(), 0.05, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(ball.vertices, axis=1), 0.25, atol=1e-12)
    assert all(p.has_geometry for p in g.parts.values())


def test_link_without_geometry_is_an_empty_part(tmp_path):
    g = _load(_write(tmp_path / "r.urdf", _robot(_link("base", None) + _link("a") +
                                                  _joint("j", "base", "a", "fixed", axis=None, limit=None))))
    assert not g.parts["base"].has_geometry and g.parts["a"].has_geometry


def test_visual_origin_rotation_is_applied(tmp_path):
    body = _link("base", '<box size="1 0.1 0.1"/>', origin='<origin xyz="0 0 0" rpy="0 0 1.5707963267948966"/>')
    g = _load(_write(tmp_path / "r.urdf", _robot(body)))
    ext = g.parts["base"].vertices.max(0) - g.parts["base"].vertices.min(0)
    np.testing.assert_allclose(ext, [0.1, 1.0, 0.1], atol=1e-12)


# ---------------------------------------------------------------------------------- mesh paths
def test_relative_mesh_path_and_scale(tmp_path):
    _write_obj(tmp_path / "meshes" / "t.obj", TETRA_V, TETRA_F)
    body = _link("base", '<mesh filename="meshes/t.obj" scale="2 3 4"/>')
    g = _load(_write(tmp_path / "r.urdf", _robot(body)))
    np.testing.assert_array_equal(g.parts["base"].vertices, TETRA_V * [2, 3, 4])
    np.testing.assert_array_equal(g.parts["base"].faces, TETRA_F)


def test_package_uri_with_and_without_package_map(tmp_path):
    pkg = tmp_path / "my_pkg"
    _write_obj(pkg / "meshes" / "t.obj", TETRA_V, TETRA_F)
    urdf = _write(tmp_path / "robot" / "r.urdf", _robot(_link("base", '<mesh filename="package://my_pkg/meshes/t.obj"/>')))
    g = _load(urdf, package_map={"my_pkg": pkg})
    np.testing.assert_array_equal(g.parts["base"].vertices, TETRA_V)
    with pytest.raises(AssetError, match=r"package 'my_pkg'.*package map \(--package my_pkg=DIR\)"):
        load_urdf(urdf)
    with pytest.raises(AssetError, match="package 'my_pkg'"):
        load_urdf(urdf, package_map={"other": pkg})
    # load_asset passes the map through
    asset = load_asset(urdf, package_map={"my_pkg": str(pkg)})
    np.testing.assert_array_equal(asset.graph.parts["base"].vertices, TETRA_V)


def test_package_uri_cannot_escape_its_package(tmp_path):
    pkg = tmp_path / "my_pkg"
    pkg.mkdir()
    _write_obj(tmp_path / "secret.obj", TETRA_V, TETRA_F)
    urdf = _write(tmp_path / "r.urdf", _robot(_link("base", '<mesh filename="package://my_pkg/../secret.obj"/>')))
    with pytest.raises(AssetError, match="escapes"):
        load_urdf(urdf, package_map={"my_pkg": pkg})


def test_absolute_and_parent_mesh_paths_refused_unless_allowed(tmp_path):
    outside = _write_obj(tmp_path / "outside" / "t.obj", TETRA_V, TETRA_F)
    asset_dir = tmp_path / "asset"
    cases = {"abs": str(outside), "parent": "../outside/t.obj", "file_uri": f"file://{outside}"}
    for name, filename in cases.items():
        urdf = _write(asset_dir / f"{name}.urdf", _robot(_link("base", f'<mesh filename="{filename}"/>')))
        with pytest.raises(AssetError, match="refused"):
            load_urdf(urdf)
        with pytest.raises(AssetError, match="refused"):
            load_asset(urdf)
        g = _load(urdf, allow_outside=True)
        np.testing.assert_array_equal(g.parts["base"].vertices, TETRA_V)
        assert load_asset(urdf, allow_outside=True).graph.parts["base"].has_geometry


def test_symlink_escaping_the_folder_is_refused(tmp_path):
    outside = _write_obj(tmp_path / "outside" / "t.obj", TETRA_V, TETRA_F)
    asset_dir = tmp_path / "asset"
    (asset_dir / "meshes").mkdir(parents=True)
    try:
        os.symlink(outside, asset_dir / "meshes" / "t.obj")
    except (OSError, NotImplementedError):
        pytest.skip("symlinks not available")
    urdf = _write(asset_dir / "r.urdf", _robot(_link("base", '<mesh filename="meshes/t.obj"/>')))
    with pytest.raises(AssetError, match="escapes"):
        load_urdf(urdf)


def test_missing_and_bad_meshes(tmp_path):
    urdf = _write(tmp_path / "r.urdf", _robot(_link("base", '<mesh filename="meshes/none.obj"/>')))
    with pytest.raises(AssetError, match="mesh file not found"):
        load_urdf(urdf)
    _write(tmp_path / "meshes" / "nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    urdf = _write(tmp_path / "n.urdf", _robot(_link("base", '<mesh filename="meshes/nan.obj"/>')))
    with pytest.raises(AssetError, match="non-finite"):
        load_urdf(urdf)


# ------------------------------------------------------------------------------ hostile XML
def test_xxe_is_rejected_without_reading_the_file(tmp_path):
    secret = _write(tmp_path / "secret.txt", "TOP-SECRET-CONTENT")
    prolog = f'<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY xxe SYSTEM "file://{secret}">]>\n'
    urdf = _write(tmp_path / "xxe.urdf", _robot(_link("&xxe;"), prolog=prolog))
    with pytest.raises(AssetError, match="entities") as err:
        load_urdf(urdf)
    assert "TOP-SECRET" not in str(err.value)
    with pytest.raises(AssetError, match="entities"):
        load_asset(urdf)


def test_billion_laughs_is_rejected_before_expansion(tmp_path):
    ents = ['<!ENTITY lol0 "lol">'] + [f'<!ENTITY lol{i} "{("&lol" + str(i - 1) + ";") * 10}">' for i in range(1, 10)]
    prolog = '<?xml version="1.0"?>\n<!DOCTYPE robot [' + "".join(ents) + "]>\n"
    urdf = _write(tmp_path / "lol.urdf", _robot(_link("base") + "<!-- &lol9; -->" + _link("x&lol9;"), prolog=prolog))
    t = time.perf_counter()
    with pytest.raises(AssetError, match="entities"):
        load_urdf(urdf)
    assert time.perf_counter() - t < 2.0  # 10⁹ "lol"s would take far longer (and gigabytes)


def test_internal_entity_without_expansion_is_still_refused(tmp_path):
    prolog = '<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY n "base">]>\n'
    with pytest.raises(AssetError, match="entities"):
        load_urdf(_write(tmp_path / "e.urdf", _robot(_link("&n;"), prolog=prolog)))


@pytest.mark.parametrize("text", ['<?xml version="1.0"?>\n<robot name="r"><link name="a"></robot>',
                                  "", "not xml at all", '<?xml version="1.0"?>\n<robot name="r">'])
def test_malformed_xml(tmp_path, text):
    with pytest.raises(AssetError, match="not well-formed"):
        load_urdf(_write(tmp_path / "bad.urdf", text))


def test_missing_urdf_file(tmp_path):
    with pytest.raises(AssetError, match="not found"):
        load_urdf(tmp_path / "nope.urdf")
    with pytest.raises(AssetError, match="not found"):
        load_asset(tmp_path / "nope.urdf")


# ----------------------------------------------------------------------------- structure errors
@pytest.mark.parametrize("case,match", [
    ("dup_link", "duplicate link name 'a'"),
    ("dup_joint", "duplicate joint"),
    ("cycle", "cycle"),
    ("missing_parent", "missing parent link 'ghost'"),
    ("nan_origin", "non-finite"),
    ("nan_rpy", "non-finite"),
    ("zero_axis", "zero-length"),
    ("nan_axis", "zero-length or non-finite"),
    ("short_axis", "three components"),
    ("nan_limit", "not finite"),
    ("lower_above_upper", "above upper"),
    ("prismatic_no_limit", "prismatic joint needs"),
    ("floating", "not supported"),
    ("no_links", "no links"),
    ("two_parents", "two parent"),
])
def test_structural_errors(tmp_path, case, match):
    b, a = _link("base"), _link("a")
    bodies = {
        "dup_link": b + a + a + _joint("j", "base", "a"),
        "dup_joint": b + a + _link("c") + _joint("j", "base", "a") + _joint("j", "base", "c"),
        "cycle": b + a + _link("c") + _joint("j1", "a", "c") + _joint("j2", "c", "a"),
        "missing_parent": b + a + _joint("j", "ghost", "a"),
        "nan_origin": b + a + _joint("j", "base", "a", xyz="nan 0 0"),
        "nan_rpy": b + a + _joint("j", "base", "a", rpy="0 inf 0"),
        "zero_axis": b + a + _joint("j", "base", "a", axis="0 0 0"),
        "nan_axis": b + a + _joint("j", "base", "a", axis="0 nan 1"),
        "short_axis": b + a + _joint("j", "base", "a", "prismatic", axis="10 0"),
        "nan_limit": b + a + _joint("j", "base", "a", limit=LIMIT.format(lo="nan", hi=1)),
        "lower_above_upper": b + a + _joint("j", "base", "a", limit=LIMIT.format(lo=1, hi=-1)),
        "prismatic_no_limit": b + a + _joint("j", "base", "a", "prismatic", limit=None),
        "floating": b + a + _joint("j", "base", "a", "floating", limit=None),
        "no_links": "",
        "two_parents": b + a + _link("c") + _joint("j1", "base", "c") + _joint("j2", "a", "c") + _joint("j3", "base", "a"),
    }
    with pytest.raises(AssetError, match=match):
        load_urdf(_write(tmp_path / f"{case}.urdf", _robot(bodies[case])))


# ------------------------------------------------------------------------------- joint rules
def test_revolute_limits_give_observed_states_and_clamped_rest(tmp_path):
    body = (_link("base") + _link("a") + _link("b") + _link("c")
            + _joint("j_a", "base", "a", limit=LIMIT.format(lo=0.2, hi=1.0))
            + _joint("j_b", "base", "b", limit=LIMIT.format(lo=-1.0, hi=-0.5))
            + _joint("j_c", "base", "c", "prismatic", axis="1 0 0", limit=LIMIT.format(lo=-0.1, hi=0.3)))
    g = _load(_write(tmp_path / "r.urdf", _robot(body)))
    ja, jb, jc = g.joint("j_a"), g.joint("j_b"), g.joint("j_c")
    assert (ja.q0, ja.q1, ja.lower, ja.upper, ja.rest) == (0.2, 1.0, 0.2, 1.0, 0.2)
    assert (jb.q0, jb.q1, jb.rest) == (-1.0, -0.5, -0.5)
    assert (jc.type, jc.q0, jc.q1, jc.rest) == (JointType.PRISMATIC, -0.1, 0.3, 0.0)
    assert ja.effort == 1.0 and ja.velocity == 1.0
    # The URDF value q is the coordinate: J(0) is the joint origin whatever q0 is.
    for j in (ja, jb, jc):
        np.testing.assert_allclose(j.transform(0.0), np.eye(4), atol=1e-12)


def test_non_unit_axis_is_normalised_with_a_warning(tmp_path):
    body = (_link("base") + _link("a") + _link("b")
            + _joint("ja", "base", "a", axis="0 0 2.5", xyz="0.3 0 0")
            + _joint("jb", "base", "b", "prismatic", axis="0 0.1 0", limit=LIMIT.format(lo=0, hi=0.5)))
    path = _write(tmp_path / "r.urdf", _robot(body))
    with pytest.warns(UserWarning, match="not unit length; normalised") as rec:
        g, _ = load_urdf(path)
    assert len([w for w in rec if "not unit length" in str(w.message)]) == 2
    np.testing.assert_allclose(g.joint("ja").twist[3:], [0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(g.joint("jb").twist[:3], [0, 1, 0], atol=1e-15)
    tf = g.fk({"jb": 0.4, "ja": 0.5})
    np.testing.assert_allclose(tf["b"][:3, 3], [0, 0.4, 0], atol=1e-12)  # q metres along the unit axis
    np.testing.assert_allclose(tf["a"][:3, :3], rpy_to_matrix([0, 0, 0.5]), atol=1e-12)


@pytest.mark.parametrize("limit", [None, '<limit effort="5" velocity="1"/>'])
def test_revolute_without_limits_becomes_continuous_with_a_warning(tmp_path, limit):
    body = _link("base") + _link("a") + _joint("j", "base", "a", limit=limit)
    with pytest.warns(UserWarning, match="revolute without limits; treated as continuous"):
        g, _ = load_urdf(_write(tmp_path / "r.urdf", _robot(body)))
    j = g.joint("j")
    assert j.type is JointType.CONTINUOUS and j.lower is None and j.upper is None
    assert (j.q0, j.q1, j.rest) == (0.0, 2 * math.pi, 0.0)
    assert j.contains(100.0)


@pytest.mark.parametrize("kind,axis,value", [("revolute", "0 0 1", 0.7), ("revolute", "1 0 0", -0.4),
                                             ("prismatic", "0 1 0", 0.25)])
def test_zero_range_joint_becomes_fixed_at_its_value(tmp_path, kind, axis, value):
    body = (_link("base") + _link("a") + _link("b")
            + _joint("j", "base", "a", kind, axis=axis, xyz="0.1 0.2 0.3", rpy="0.3 0.2 0.1",
                     limit=LIMIT.format(lo=value, hi=value))
            + _joint("k", "a", "b", "fixed", xyz="0 0 0.5", axis=None, limit=None))
    path = _write(tmp_path / "r.urdf", _robot(body))
    with pytest.warns(UserWarning, match="zero-length range"):
        g, _ = load_urdf(path)
    assert g.joint("j").type is JointType.FIXED and g.movable_joints == []
    u = _yourdfpy(path)
    u.update_cfg({"j": value})
    for link in ("a", "b"):
        np.testing.assert_allclose(g.fk()[link], u.get_transform(link, "base"), atol=FK_TOL)


def test_continuous_joint_with_limits_keeps_them(tmp_path):
    body = _link("base") + _link("a") + _joint("j", "base", "a", "continuous", limit=LIMIT.format(lo=-0.5, hi=2.0))
    g = _load(_write(tmp_path / "r.urdf", _robot(body)))
    j = g.joint("j")
    assert j.type is JointType.CONTINUOUS and (j.lower, j.upper, j.q0, j.q1, j.rest) == (-0.5, 2.0, -0.5, 2.0, 0.0)


def test_fk_matches_yourdfpy_on_a_generated_chain(tmp_path):
    """Rotated origins, oblique axes, every joint kind, a branching tree."""
    rng = np.random.default_rng(0)
    kinds = ["revolute", "prismatic", "continuous", "fixed", "revolute", "prismatic", "revolute", "continuous"]
    parents = [0, 1, 2, 1, 4, 0, 6, 3]
    body = _link("l0")
    for i, (kind, par) in enumerate(zip(kinds, parents), 1):
        ax = rng.normal(size=3)
        ax /= np.linalg.norm(ax)
        lo, hi = sorted(rng.uniform(-2, 2, size=2))
        body += _link(f"l{i}")
        body += _joint(f"j{i}", f"l{par}", f"l{i}", kind,
                       xyz=" ".join(repr(float(x)) for x in rng.normal(size=3)),
                       rpy=" ".join(repr(float(x)) for x in rng.uniform(-3, 3, size=3)),
                       axis=" ".join(repr(float(x)) for x in ax),
                       limit=None if kind in ("fixed",) else LIMIT.format(lo=repr(float(lo)), hi=repr(float(hi))))
    path = _write(tmp_path / "chain.urdf", _robot(body))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # axes written with 17 digits may be off unit length by 1 ulp
        g, _ = load_urdf(path)
    u = _yourdfpy(path)
    for _ in range(10):
        _assert_fk_matches_yourdfpy(g, u, _random_cfg(g, rng))


def test_default_frame_and_overrides(tmp_path):
    path = _write(tmp_path / "r.urdf", _robot(_link("base")))
    assert load_asset(path).frame.to_json() == {"up": "+z", "front": "+x"}
    assert load_asset(path, up="+y", front="-z").frame.to_json() == {"up": "+y", "front": "-z"}
    assert load_asset(path, front="-y").frame.to_json() == {"up": "+z", "front": "-y"}
    with pytest.raises(AssetError, match="perpendicular"):
        load_asset(path, front="+z")
    with pytest.raises(AssetError, match="axis must be"):
        load_asset(path, up="upward")


def test_load_asset_dispatch_errors(tmp_path):
    (tmp_path / "empty").mkdir()
    with pytest.raises(AssetError, match="without asset.json or mobility.urdf"):
        load_asset(tmp_path / "empty")
    with pytest.raises(AssetError, match="unsupported asset file"):
        load_asset(_write(tmp_path / "x.txt", "hello"))
    with pytest.raises(AssetError, match="asset not found"):
        load_asset(tmp_path / "missing")
    with pytest.raises(AssetError, match="procedural"):
        load_asset("procedural:")
    with pytest.raises(AssetError, match="seed must be an integer"):
        load_asset("procedural:cabinet:x")


# ------------------------------------------------------------------------------------ labels
@pytest.mark.parametrize("raw,label", [
    ("rotation_door", "door"), ("translation_drawer", "drawer"), ("furniture_body", "body"),
    ("slider drawer", "drawer"), ("Left-Door", "left door"), ("pot_body", "pot body"),
    ("hinge", "hinge"), ("  lid  ", "lid"), (None, None), ("", None),
])
def test_normalize_label(raw, label):
    assert normalize_label(raw) == label


@pytest.mark.parametrize("text,name", [("left door", "left_door"), ("Top Drawer #2", "top_drawer_2"),
                                       ("3 knobs", "p_3_knobs"), ("!!!", "part"), ("door", "door")])
def test_sanitize_name(text, name):
    assert sanitize_name(text) == name


def _two_link_urdf(tmp_path) -> Path:
    body = _link("base") + _link("link_1") + _joint("joint_1", "base", "link_1")
    return _write(tmp_path / "r.urdf", _robot(body))


def test_labels_from_dict_and_json_file(tmp_path):
    urdf = _two_link_urdf(tmp_path)
    a = load_asset(urdf, labels={"link_1": "  left   door "})
    assert a.label("link_1") == "left door" and a.label("base") is None
    js = _write(tmp_path / "labels.json", '{"link_1": "lid", "base": "box body"}')
    for spec in (js, str(js)):
        a = load_asset(urdf, labels=spec)
        assert (a.label("link_1"), a.label("base")) == ("lid", "box body")
    assert load_labels(None) == {}


@pytest.mark.parametrize("content,match", [
    ('{"ghost": "door"}', "unknown part 'ghost'"),
    ("{not json", "not valid JSON"),
    ('["door"]', "JSON object"),
    ('{"link_1": ""}', "non-empty string"),
    ('{"link_1": 3}', "non-empty string"),
])
def test_labels_errors(tmp_path, content, match):
    urdf = _two_link_urdf(tmp_path)
    with pytest.raises(AssetError, match=match):
        load_asset(urdf, labels=_write(tmp_path / "labels.json", content))


def test_labels_file_missing_and_unknown_link_in_dict(tmp_path):
    urdf = _two_link_urdf(tmp_path)
    with pytest.raises(AssetError, match="labels file not found"):
        load_asset(urdf, labels=tmp_path / "nope.json")
    with pytest.raises(AssetError, match="unknown part 'link_9'"):
        load_asset(urdf, labels={"link_9": "door"})


# --------------------------------------------------------------------------- PartNet-Mobility
PARTNET = partnet_ids()


@pytest.fixture(scope="module")
def partnet_assets(partnet_dir):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return {i: load_asset(partnet_dir / i) for i in PARTNET}


@pytest.mark.parametrize("pid", PARTNET or [pytest.param("none", marks=pytest.mark.skip("no PartNet-Mobility data"))])
def test_partnet_fk_matches_yourdfpy_on_random_configurations(partnet_dir, partnet_assets, pid):
    asset = partnet_assets[pid]
    g = asset.graph
    u = _yourdfpy(partnet_dir / pid / "mobility.urdf", load_meshes=True)
    assert sorted(g.parts) == sorted(u.link_map) and g.root == u.base_link
    assert sorted(j.name for j in g.movable_joints) == sorted(u.actuated_joint_names)
    rng = np.random.default_rng(int(pid))
    for k in range(8):
        q = _random_cfg(g, rng)
        _assert_fk_matches_yourdfpy(g, u, q)
        if k < 2:  # the meshes land where yourdfpy's scene puts them
            np.testing.assert_allclose(asset.bounds(q), u.scene.bounds, atol=1e-9)


@pytest.mark.parametrize("pid", PARTNET or [pytest.param("none", marks=pytest.mark.skip("no PartNet-Mobility data"))])
def test_partnet_labels_frame_and_meta(partnet_dir, partnet_assets, pid):
    asset = partnet_assets[pid]
    sem = read_semantics(partnet_dir / pid / "semantics.txt")
    assert sem
    for link, (kind, raw) in sem.items():
        part = asset.graph.parts[link]
        assert part.raw_label == raw
        assert part.label == normalize_label(raw)
        assert part.attributes["motion_kind"] == kind
        assert not any(w in part.label.split() for w in ("rotation", "translation", "furniture"))
    assert asset.frame.to_json() == {"up": "+z", "front": "-x"}
    assert asset.meta["dataset"] == "partnet-mobility" and asset.meta["id"] == pid
    assert isinstance(asset.meta.get("category"), str)
    assert asset.name == f"partnet_{pid}" and asset.source == str(partnet_dir / pid)


def test_partnet_link_missing_from_semantics_takes_its_visual_part_name(tmp_path):
    """semantics.txt names the door; the handle fixed to it is named only by its visuals ("handle-17");
    a link whose visuals carry two part names stays unlabelled, and semantics.txt wins where both speak."""
    def link(name, *visuals):
        vis = "".join(f'<visual name="{v}"><geometry><box size="0.1 0.1 0.1"/></geometry></visual>' for v in visuals)
        return f'<link name="{name}">{vis}</link>\n'

    body = (link("base") + link("link_0", "door_frame-3", "door_frame-4") + link("handle_link_0", "handle-17", "handle-18")
            + link("link_1", "glass-2", "frame-5") + link("link_2", "handle-9")
            + _joint("j0", "base", "link_0") + _joint("jh", "link_0", "handle_link_0", "fixed", axis=None, limit=None)
            + _joint("j1", "base", "link_1", "fixed", axis=None, limit=None)
            + _joint("j2", "base", "link_2", "fixed", axis=None, limit=None))
    _write(tmp_path / "mobility.urdf", _robot(body))
    _write(tmp_path / "semantics.txt", "link_0 hinge door\nlink_2 static knob\n")
    urdf_before = (tmp_path / "mobility.urdf").read_bytes()
    parts = load_partnet(tmp_path).graph.parts
    assert parts["handle_link_0"].label == "handle" and parts["handle_link_0"].raw_label == "handle"
    assert parts["handle_link_0"].attributes["label_source"] == "urdf visual names"
    assert parts["link_0"].label == "door" and "label_source" not in parts["link_0"].attributes
    assert parts["link_1"].label is None  # two part names: no guess
    assert parts["link_2"].label == "knob"  # semantics.txt wins
    assert (tmp_path / "mobility.urdf").read_bytes() == urdf_before


def test_partnet_raw_labels_are_normalised(partnet_assets):
    pairs = {(p.raw_label, p.label) for a in partnet_assets.values() for p in a.graph.parts.values()}
    assert ("rotation_door", "door") in pairs
    assert ("furniture_body", "body") in pairs


def test_partnet_front_is_minus_x_and_up_is_plus_z(partnet_assets):
    """Doors and drawers open towards the front (−x); the oven's and dishwasher's doors drop (−z)."""
    checked = dropped = 0
    for pid, asset in partnet_assets.items():
        g = asset.graph
        for j in g.movable_joints:
            if g.parts[j.child].label not in ("door", "drawer"):
                continue
            rest = g.posed_vertices({j.name: j.lower})[j.child].mean(0)
            step = g.posed_vertices({j.name: j.lower + 0.05 * (j.upper - j.lower)})[j.child].mean(0) - rest
            step /= np.linalg.norm(step)
            assert float(np.dot(step, asset.frame.front)) > 0.9, (pid, j.name, step)
            if pid in ("12553", "101773") and j.type.is_rotational:  # dishwasher, oven: drop-down doors
                axis, _ = g.joint_world(j)
                assert abs(float(np.dot(axis, asset.frame.up))) < 1e-6
                far = g.posed_vertices({j.name: j.upper})[j.child].mean(0)
                assert float(np.dot(far - rest, asset.frame.up)) < -0.1, (pid, j.name)
                dropped += 1
            checked += 1
    assert checked >= 10
    assert dropped == sum(pid in partnet_assets for pid in ("12553", "101773"))


def test_partnet_folder_without_semantics_and_with_bad_semantics(tmp_path, partnet_dir):
    import shutil

    pid = PARTNET[0]
    dst = tmp_path / pid
    shutil.copytree(partnet_dir / pid, dst)
    (dst / "semantics.txt").unlink()
    (dst / "meta.json").write_text("{garbled", encoding="utf-8")
    a = load_partnet(dst)
    # no semantics.txt: the only labels are the visuals' PartNet part names
    assert all(p.label is None or p.attributes["label_source"] == "urdf visual names" for p in a.graph.parts.values())
    assert "category" not in a.meta
    (dst / "semantics.txt").write_text("link_0 hinge\n", encoding="utf-8")
    with pytest.raises(AssetError, match="expected 'link kind label'"):
        load_partnet(dst)


def test_partnet_frame_override(partnet_dir):
    pid = PARTNET[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        a = load_asset(partnet_dir / pid, up="+y", front="+x")
    assert a.frame.to_json() == {"up": "+y", "front": "+x"}


def test_partnet_labels_file_overrides(partnet_dir, tmp_path):
    pid = "44781" if "44781" in PARTNET else PARTNET[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        a = load_asset(partnet_dir / pid, labels={"link_0": "left door"})
        assert a.label("link_0") == "left door"
        with pytest.raises(AssetError, match="unknown part"):
            load_asset(partnet_dir / pid, labels={"link_99": "door"})


def test_a_partnet_objects_own_urdf_loads_as_its_folder(partnet_dir):
    """`artlang ground …/44781/mobility.urdf` reads the folder's labels and frame, as the folder does."""
    folder = load_asset(partnet_dir / "44781")
    urdf = load_asset(partnet_dir / "44781" / "mobility.urdf")
    assert {n: p.label for n, p in urdf.graph.parts.items()} == {n: p.label for n, p in folder.graph.parts.items()}
    assert urdf.graph.frame.to_json() == folder.graph.frame.to_json() == {"up": "+z", "front": "-x"}
