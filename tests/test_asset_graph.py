"""Joint maths (Eq. joint_transform, linear_fraction), graph validation and forward kinematics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from artlang_warp.asset import ArticulationGraph, Frame, Joint, JointType, Part, axis_name, parse_axis
from artlang_warp.asset.se3 import exp_se3, make_transform, prismatic_twist, revolute_twist, rpy_to_matrix
from artlang_warp.errors import AssetError

TOL = 1e-12


def _box_part(name: str, size=(0.1, 0.1, 0.1), offset=(0.0, 0.0, 0.0), label=None) -> Part:
    import trimesh

    m = trimesh.creation.box(extents=size)
    return Part(name=name, vertices=np.asarray(m.vertices) + offset, faces=m.faces, label=label)


def _cabinet() -> ArticulationGraph:
    """base → door (revolute, hinge at x=0.5 along z) → handle (fixed); base → drawer (prismatic along −x)."""
    parts = [
        _box_part("base", (1.0, 0.6, 1.0), label="body"),
        _box_part("door", (0.5, 0.02, 0.9), (0.25, 0.0, 0.0), label="door"),
        _box_part("handle", (0.02, 0.05, 0.2), label="handle"),
        _box_part("drawer", (0.4, 0.5, 0.1), label="drawer"),
    ]
    hinge_p = np.array([0.5, -0.3, 0.0])
    door = Joint("hinge", JointType.REVOLUTE, "base", "door", twist=revolute_twist([0, 0, 1], hinge_p),
                 J0=make_transform(translation=hinge_p), q0=0.0, q1=1.5, lower=0.0, upper=1.5)
    handle = Joint("handle_fix", JointType.FIXED, "door", "handle", twist=np.zeros(6),
                   J0=make_transform(translation=[0.45, -0.02, 0.0]))
    drawer = Joint("slide", JointType.PRISMATIC, "base", "drawer", twist=prismatic_twist([-1, 0, 0]),
                   J0=make_transform(translation=[0.0, 0.0, -0.3]), q0=0.0, q1=0.4, lower=0.0, upper=0.4)
    return ArticulationGraph(parts, [door, handle, drawer], frame=Frame(up="+z", front="-x"))


# ------------------------------------------------------------------------------------------ Joint
def test_joint_transform_is_exp_of_offset_twist_times_j0():
    rng = np.random.default_rng(0)
    for _ in range(20):
        u = rng.normal(size=3)
        xi = revolute_twist(u, rng.normal(size=3)) if rng.random() < 0.5 else prismatic_twist(u)
        j0 = exp_se3(rng.normal(size=6))
        q0 = rng.uniform(-1, 1)
        j = Joint("j", JointType.REVOLUTE if np.any(xi[3:]) else JointType.PRISMATIC, "a", "b",
                  twist=xi, J0=j0, q0=q0, q1=q0 + 1.0)
        for q in rng.uniform(-3, 3, size=4):
            np.testing.assert_allclose(j.transform(q), exp_se3(xi, q - q0) @ j0, atol=TOL)
        np.testing.assert_allclose(j.transform(q0), j0, atol=TOL)


def test_revolute_joint_moves_child_about_its_hinge_line():
    g = _cabinet()
    j = g.joint("hinge")
    t = j.transform(math.pi / 2)
    # The hinge line (x=0.5, y=-0.3) is fixed; a door point at +x from the hinge swings to +y.
    hinge = np.array([0.5, -0.3, 0.2])
    np.testing.assert_allclose(exp_se3(j.twist, math.pi / 2)[:3, :3] @ hinge + exp_se3(j.twist, math.pi / 2)[:3, 3],
                               hinge, atol=TOL)
    np.testing.assert_allclose(t[:3, :3] @ [0.5, 0, 0] + t[:3, 3], [0.5, 0.2, 0.0], atol=TOL)


def test_fixed_joint_ignores_q_and_returns_a_copy():
    j0 = make_transform(rpy_to_matrix([0.1, 0.2, 0.3]), [1, 2, 3])
    j = Joint("f", "fixed", "a", "b", twist=np.ones(6), J0=j0)
    np.testing.assert_array_equal(j.twist, np.zeros(6))
    out = j.transform(5.0)
    np.testing.assert_array_equal(out, j0)
    out[0, 0] = 99.0
    assert j.J0[0, 0] != 99.0
    assert not j.movable and j.unit is None


def test_normalized_and_from_normalized_are_inverse():
    j = Joint("j", "revolute", "a", "b", twist=revolute_twist([0, 0, 1], [0, 0, 0]), J0=np.eye(4),
              q0=0.3, q1=-1.2, lower=-1.2, upper=0.3)
    assert j.normalized(0.3) == 0.0
    assert j.normalized(-1.2) == 1.0
    assert j.from_normalized(0.0) == 0.3
    assert j.from_normalized(1.0) == pytest.approx(-1.2, abs=1e-15)
    for s in (-1.0, -0.5, 0.25, 0.5, 2.0):
        assert j.normalized(j.from_normalized(s)) == pytest.approx(s, abs=1e-12)
    for q in (-2.0, 0.0, 1.0):
        assert j.from_normalized(j.normalized(q)) == pytest.approx(q, abs=1e-12)
    assert j.magnitude == pytest.approx(1.5)
    flat = Joint("k", "prismatic", "a", "b", twist=prismatic_twist([1, 0, 0]), J0=np.eye(4), q0=0.2, q1=0.2)
    assert flat.normalized(0.7) == 0.0  # no observed motion: no normalized coordinate to speak of


def test_contains_respects_limits_and_unlimited_joints():
    j = Joint("j", "prismatic", "a", "b", twist=prismatic_twist([1, 0, 0]), J0=np.eye(4), lower=0.0, upper=0.4)
    assert j.contains(0.0) and j.contains(0.4) and j.contains(0.2)
    assert not j.contains(-0.01) and not j.contains(0.41)
    c = Joint("c", "continuous", "a", "b", twist=revolute_twist([0, 0, 1], [0, 0, 0]), J0=np.eye(4))
    assert c.contains(1e6) and c.contains(-1e6)


def test_joint_type_units():
    assert JointType.REVOLUTE.unit == "rad" and JointType.CONTINUOUS.unit == "rad"
    assert JointType.PRISMATIC.unit == "m" and JointType.FIXED.unit is None
    assert JointType("continuous").is_rotational and not JointType.PRISMATIC.is_rotational


# ------------------------------------------------------------------------------------ axis, Frame
@pytest.mark.parametrize("text,vec", [("+x", (1, 0, 0)), ("-y", (0, -1, 0)), ("z", (0, 0, 1)),
                                      ("\u2212z", (0, 0, -1)), (" +Y ", (0, 1, 0))])
def test_parse_axis_names(text, vec):
    np.testing.assert_array_equal(parse_axis(text), vec)
    assert axis_name(parse_axis(text)) == ("+" if sum(vec) > 0 else "-") + "xyz"[int(np.argmax(np.abs(vec)))]


@pytest.mark.parametrize("bad", ["up", "+w", "", [0, 0, 0], [1, 0], [np.nan, 0, 1], [np.inf, 0, 0]])
def test_parse_axis_rejects(bad):
    with pytest.raises(AssetError):
        parse_axis(bad)


def test_parse_axis_normalises_vectors_and_axis_name_of_oblique():
    np.testing.assert_allclose(parse_axis([0, 3, 4]), [0, 0.6, 0.8])
    assert axis_name(np.array([0, 0.6, 0.8])) == "0,0.6,0.8"


def test_frame_must_be_perpendicular_and_gives_left_right():
    with pytest.raises(AssetError, match="perpendicular"):
        Frame(up="+z", front="+z")
    f = Frame(up="+z", front="-x")
    # The viewer in front of the object looks along +x (front is −x); their right is up × front.
    np.testing.assert_array_equal(f.viewer_right, [0.0, -1.0, 0.0])  # looking along +X with Z up: right is −Y
    np.testing.assert_array_equal(f.object_right, -f.viewer_right)
    assert f.to_json() == {"up": "+z", "front": "-x"}


# ---------------------------------------------------------------------------------- graph errors
def _j(name, parent, child, kind="revolute"):
    return Joint(name, kind, parent, child, twist=revolute_twist([0, 0, 1], [0, 0, 0]), J0=np.eye(4),
                 lower=-1.0, upper=1.0, q0=-1.0, q1=1.0)


FRAME = Frame(up="+z", front="+x")


def test_graph_rejects_a_cycle():
    # With one parent per part, a cycle is always detached from the root.
    parts = [Part("base"), Part("a"), Part("b")]
    with pytest.raises(AssetError, match="cycle"):
        ArticulationGraph(parts, [_j("j1", "a", "b"), _j("j2", "b", "a")], frame=FRAME)
    # a pure cycle has no root at all
    with pytest.raises(AssetError, match="root"):
        ArticulationGraph([Part("a"), Part("b")], [_j("j1", "a", "b"), _j("j2", "b", "a")], frame=FRAME)


def test_graph_rejects_two_parents():
    parts = [Part("base"), Part("a"), Part("b")]
    with pytest.raises(AssetError, match="two parent"):
        ArticulationGraph(parts, [_j("j0", "base", "a"), _j("j1", "base", "b"), _j("j2", "a", "b")], frame=FRAME)


def test_graph_rejects_unknown_part():
    with pytest.raises(AssetError, match="unknown part 'ghost'"):
        ArticulationGraph([Part("base"), Part("a")], [_j("j0", "base", "a"), _j("j1", "a", "ghost")], frame=FRAME)
    with pytest.raises(AssetError, match="unknown part 'ghost'"):
        ArticulationGraph([Part("base"), Part("a")], [_j("j0", "ghost", "a")], frame=FRAME)


def test_graph_rejects_disconnected_parts():
    with pytest.raises(AssetError, match="root"):
        ArticulationGraph([Part("base"), Part("a"), Part("island")], [_j("j0", "base", "a")], frame=FRAME)
    # explicit root: the others must still hang from it
    with pytest.raises(AssetError):
        ArticulationGraph([Part("base"), Part("a"), Part("island")], [_j("j0", "base", "a")], frame=FRAME,
                          root="base")


def test_graph_rejects_duplicates_and_non_finite():
    with pytest.raises(AssetError, match="duplicate part"):
        ArticulationGraph([Part("a"), Part("a")], [], frame=FRAME)
    with pytest.raises(AssetError, match="duplicate joint"):
        ArticulationGraph([Part("base"), Part("a"), Part("b")], [_j("j", "base", "a"), _j("j", "base", "b")],
                          frame=FRAME)
    bad = _j("j0", "base", "a")
    bad.J0[0, 3] = np.nan
    with pytest.raises(AssetError, match="non-finite"):
        ArticulationGraph([Part("base"), Part("a")], [bad], frame=FRAME)


def test_single_part_graph():
    g = ArticulationGraph([_box_part("only")], [], frame=FRAME)
    assert g.root == "only" and g.movable_joints == [] and g.rest_configuration() == {}
    np.testing.assert_array_equal(g.fk()["only"], np.eye(4))


# ------------------------------------------------------------------------------ queries and FK
def test_topological_order_and_queries():
    g = _cabinet()
    assert g.root == "base"
    order = [j.name for j in g.joints]
    assert order.index("hinge") < order.index("handle_fix")
    assert [j.name for j in g.movable_joints] == [n for n in order if n != "handle_fix"]
    assert g.driving_joint("handle").name == "hinge"
    assert g.driving_joint("base") is None
    assert g.is_movable("handle") and not g.is_movable("base")
    assert g.path_to_root("handle") == ["handle", "door", "base"]
    assert g.graph_distance("handle", "drawer") == 3
    assert g.graph_distance("door", "door") == 0
    assert g.parent_joint("base") is None and g.parent_joint("drawer").name == "slide"
    assert g.part_count == 4
    with pytest.raises(AssetError, match="no joint named"):
        g.joint("nope")


def test_configuration_validates():
    g = _cabinet()
    assert g.configuration() == {"hinge": 0.0, "slide": 0.0}
    assert g.configuration({"slide": 0.3}) == {"hinge": 0.0, "slide": 0.3}
    with pytest.raises(AssetError, match="no joint named"):
        g.configuration({"nope": 1.0})
    with pytest.raises(AssetError, match="fixed"):
        g.configuration({"handle_fix": 1.0})
    for bad in (np.nan, np.inf):
        with pytest.raises(AssetError, match="finite"):
            g.configuration({"hinge": bad})


def test_fk_composes_joint_transforms_down_the_tree():
    g = _cabinet()
    rng = np.random.default_rng(1)
    for _ in range(10):
        q = {"hinge": rng.uniform(0, 1.5), "slide": rng.uniform(0, 0.4)}
        tf = g.fk(q)
        np.testing.assert_array_equal(tf["base"], np.eye(4))
        door = g.joint("hinge").transform(q["hinge"])
        np.testing.assert_allclose(tf["door"], door, atol=TOL)
        np.testing.assert_allclose(tf["handle"], door @ g.joint("handle_fix").J0, atol=TOL)
        np.testing.assert_allclose(tf["drawer"][:3, 3], [-q["slide"], 0.0, -0.3], atol=TOL)
        posed = g.posed_vertices(q)
        for n, p in g.parts.items():
            np.testing.assert_allclose(posed[n], p.vertices @ tf[n][:3, :3].T + tf[n][:3, 3], atol=TOL)


def test_posed_mesh_concatenates_parts_in_order():
    g = _cabinet()
    v, f, ids = g.posed_mesh({"hinge": 1.0})
    assert len(v) == sum(len(p.vertices) for p in g.parts.values())
    assert len(f) == len(ids) == sum(len(p.faces) for p in g.parts.values())
    assert f.max() == len(v) - 1
    assert list(np.unique(ids)) == [0, 1, 2, 3]
    posed = g.posed_vertices({"hinge": 1.0})
    np.testing.assert_array_equal(v[: len(posed["base"])], posed["base"])


def test_joint_world_axis_and_pivot():
    g = _cabinet()
    axis, pivot = g.joint_world("hinge")
    np.testing.assert_allclose(axis, [0, 0, 1], atol=TOL)
    assert abs(pivot[0] - 0.5) < TOL and abs(pivot[1] + 0.3) < TOL
    axis, pivot = g.joint_world("slide")
    np.testing.assert_allclose(axis, [-1, 0, 0], atol=TOL)
    assert pivot is None


def test_kinematic_arrays_follow_topological_order():
    g = _cabinet()
    k = g.kinematic_arrays()
    assert k["order"][0] == "base" and k["parents"][0] == -1 and k["joints"][0] == ""
    for i, name in enumerate(k["order"][1:], 1):
        j = g.parent_joint(name)
        assert k["joints"][i] == j.name
        assert k["order"][k["parents"][i]] == j.parent
        assert k["parents"][i] < i
        np.testing.assert_array_equal(k["twists"][i], j.twist)
        np.testing.assert_array_equal(k["J0"][i], j.J0)


def test_part_properties():
    p = _box_part("b", (1.0, 2.0, 3.0))
    assert p.surface_area == pytest.approx(2 * (2 + 3 + 6))
    assert p.vertices.dtype == np.float64 and p.faces.dtype == np.int64
    assert p.has_geometry and not Part("empty").has_geometry and Part("empty").surface_area == 0.0
