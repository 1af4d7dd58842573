"""Procedural articulated assets: determinism, closed meshes, spatial labels, kinematics, two states."""

from __future__ import annotations

import json
import math
import time

import numpy as np
import pytest
import trimesh

from artlang_warp.asset.graph import JointType
from artlang_warp.data import CATEGORIES, ProceduralAsset, generate, random_asset
from artlang_warp.data import meshgen as mg
from artlang_warp.errors import AssetError

SEEDS = range(10)
DEEP_MM = 3.0  # a sample deeper than this inside another part counts as interpenetration


@pytest.fixture(scope="module")
def assets() -> dict[tuple[str, int], ProceduralAsset]:
    return {(c, s): generate(c, s) for c in CATEGORIES for s in SEEDS}


def _centroids(meshes: dict[str, trimesh.Trimesh]) -> dict[str, np.ndarray]:
    return {n: m.vertices.mean(axis=0) for n, m in meshes.items()}


def _winding(mesh: trimesh.Trimesh, pts: np.ndarray) -> np.ndarray:
    """Generalised winding number of closed ``mesh`` at each point (1 inside, 0 outside)."""
    tri = mesh.triangles
    out = np.empty(len(pts))
    for i in range(0, len(pts), 512):
        p = pts[i : i + 512, None, None, :]
        a, b, c = tri[None, :, 0] - p[:, :, 0], tri[None, :, 1] - p[:, :, 0], tri[None, :, 2] - p[:, :, 0]
        la, lb, lc = (np.linalg.norm(x, axis=-1) for x in (a, b, c))
        det = np.einsum("ijk,ijk->ij", a, np.cross(b, c))
        dot = lambda u, v: np.einsum("ijk,ijk->ij", u, v)  # noqa: E731
        den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la
        out[i : i + 512] = 2.0 * np.arctan2(det, den).sum(axis=1) / (4.0 * np.pi)
    return out


def _deep_inside(mesh: trimesh.Trimesh, pts: np.ndarray, depth: float) -> np.ndarray:
    """Points that are inside ``mesh`` and stay inside when moved ``depth`` along any axis."""
    out = np.zeros(len(pts), dtype=bool)
    lo, hi = mesh.bounds
    idx = np.flatnonzero(np.all((pts > lo + depth) & (pts < hi - depth), axis=1))
    if len(idx):
        idx = idx[_winding(mesh, pts[idx]) > 0.5]
    if len(idx):
        offs = np.concatenate([depth * np.eye(3), -depth * np.eye(3)])
        q = (pts[idx, None, :] + offs[None]).reshape(-1, 3)
        out[idx] = np.all(_winding(mesh, q).reshape(len(idx), 6) > 0.5, axis=1)
    return out


def _surface_points(mesh: trimesh.Trimesh, n: int) -> np.ndarray:
    pts, _ = trimesh.sample.sample_surface(mesh, n, seed=0)
    return np.concatenate([pts, mesh.vertices])


# ----------------------------------------------------------------------------- API surface
def test_categories_cover_the_household_set():
    assert len(CATEGORIES) >= 12
    assert len(set(CATEGORIES)) == len(CATEGORIES)
    for c in ("cabinet", "dresser", "wardrobe", "fridge", "microwave", "oven", "laptop", "box", "dishwasher",
              "toilet", "washing_machine", "desk", "trash_can"):
        assert c in CATEGORIES
    assert all(c == c.lower() and " " not in c for c in CATEGORIES)


def test_unknown_category_and_option_are_asset_errors():
    with pytest.raises(AssetError, match="cabinet"):
        generate("spaceship", 0)
    with pytest.raises(AssetError, match="door_count"):
        generate("cabinet", 0, colour="red")
    with pytest.raises(AssetError):
        generate("cabinet", 0, door_count=9)
    with pytest.raises(AssetError):
        generate("fridge", 0, variant="upside_down")
    with pytest.raises(AssetError, match="seed"):
        generate("box", -1)


def test_same_seed_same_arrays_different_seed_different_asset():
    for c in CATEGORIES:
        a, b = generate(c, 3), generate(c, 3)
        assert a.labels == b.labels and a.fine_labels == b.fine_labels and a.open_state == b.open_state
        for n, p in a.graph.parts.items():
            np.testing.assert_array_equal(p.vertices, b.graph.parts[n].vertices)
            np.testing.assert_array_equal(p.faces, b.graph.parts[n].faces)
        for ja, jb in zip(a.graph.joints, b.graph.joints):
            assert (ja.name, ja.q1, ja.lower, ja.upper) == (jb.name, jb.q1, jb.lower, jb.upper)
            np.testing.assert_array_equal(ja.twist, jb.twist)
            np.testing.assert_array_equal(ja.J0, jb.J0)
        c_body = generate(c, 4).graph.parts["body"].vertices
        assert c_body.shape != a.graph.parts["body"].vertices.shape or not np.allclose(
            c_body, a.graph.parts["body"].vertices
        )


def test_random_asset_is_deterministic_and_respects_categories():
    picks = [random_asset(s).category for s in range(40)]
    assert picks == [random_asset(s).category for s in range(40)]
    assert len(set(picks)) >= 6
    assert {random_asset(s, categories=["laptop", "box"]).category for s in range(20)} <= {"laptop", "box"}
    with pytest.raises(AssetError):
        random_asset(0, categories=[])


# ----------------------------------------------------------------------------- structure
def test_every_category_builds_a_labelled_graph(assets):
    for (c, s), a in assets.items():
        g = a.graph
        assert a.category == c and a.seed == s
        assert g.root == "body" and a.labels["body"] == "body"
        np.testing.assert_array_equal(g.frame.up, [0, 0, 1])
        np.testing.assert_array_equal(g.frame.front, [1, 0, 0])
        assert g.movable_joints, (c, s)
        assert set(a.labels) == set(a.fine_labels) == set(a.nouns) == set(g.parts)
        assert len(set(a.labels.values())) == len(a.labels), (c, s, a.labels)
        for n, p in g.parts.items():
            assert n == n.lower() and " " not in n
            assert p.label == a.labels[n] and p.label
            assert p.attributes["fine_label"] == a.fine_labels[n] and a.fine_labels[n]
            assert p.attributes["noun"] == a.nouns[n] and a.nouns[n] in p.label
            assert p.raw_label and p.has_geometry
            json.dumps(p.attributes)
        for j in g.joints:
            json.dumps(j.attributes)
            assert j.q0 == 0.0 and j.rest == 0.0
            if j.type is JointType.CONTINUOUS:
                assert j.lower is None and j.upper is None
            elif j.movable:
                assert j.lower == min(j.q0, j.q1) and j.upper == max(j.q0, j.q1)
                assert j.contains(j.q0) and j.contains(j.q1) and j.magnitude > 0
            if j.type is JointType.FIXED:
                assert a.nouns[j.child] in ("handle", "shelf", "rail")
        for jn, state in a.open_state.items():
            j = g.joint(jn)
            assert state == 1 and j.movable and j.attributes["open_state"] == 1
            assert a.nouns[j.child] in ("door", "drawer", "lid", "seat", "rack")


def test_revolute_link_frames_sit_on_their_axes(assets):
    for (c, s), a in assets.items():
        for j in a.graph.joints:
            if not j.type.is_rotational:
                continue
            axis, point = j.axis_in_parent()
            origin = j.J0[:3, 3]
            off = origin - point
            assert np.linalg.norm(off - np.dot(off, axis) * axis) < 1e-9, (c, s, j.name)
            np.testing.assert_allclose(j.transform(j.q0), j.J0, atol=1e-12)


def test_meshes_are_closed_and_outward_wound(assets):
    for (c, s), a in assets.items():
        s0, _ = a.states()
        for n, m in s0.items():
            assert m.is_watertight and m.is_winding_consistent, (c, s, n)
            assert m.volume > 0, (c, s, n)


def test_realistic_sizes():
    def extent(a):
        v = np.concatenate([m.vertices for m in a.states()[0].values()])
        return v.max(0) - v.min(0)  # (depth along front, width, height), metres

    for s in range(5):
        assert 1.7 <= extent(generate("fridge", s))[2] <= 1.95
        assert 0.44 <= extent(generate("microwave", s))[1] <= 0.62
        assert 0.29 <= extent(generate("laptop", s))[1] <= 0.37
        assert 0.49 <= extent(generate("cabinet", s))[1] <= 1.3
        assert 1.79 <= extent(generate("wardrobe", s))[2] <= 2.25
        assert 0.7 <= extent(generate("desk", s))[2] <= 0.77
        for c in CATEGORIES:
            e = extent(generate(c, s))
            assert np.all(e > 0.01) and np.all(e < 2.5), (c, s, e)


# ----------------------------------------------------------------------------- spatial ground truth
def _swap(label: str, a: str, b: str) -> str | None:
    words = label.split()
    if a not in words:
        return None
    return " ".join(b if w == a else w for w in words)


def test_spatial_words_match_geometry(assets):
    checked = 0
    for (c, s), a in assets.items():
        g = a.graph
        right, up = g.frame.viewer_right, g.frame.up
        cen = _centroids(a.states()[0])
        by_label = {lab: n for n, lab in a.labels.items()}
        for n, lab in a.labels.items():
            for lo, hi, axis in (("left", "right", right), ("top", "bottom", -up)):
                other = _swap(lab, lo, hi)
                if other in by_label:
                    # the "left" part is less far along the viewer's right; the "top" part is higher
                    assert np.dot(cen[n] - cen[by_label[other]], axis) < -0.02, (c, s, lab, other)
                    checked += 1
        groups: dict = {}
        for n, p in g.parts.items():
            if "row" in p.attributes and a.nouns[n] != "handle":
                groups.setdefault(a.nouns[n], []).append(n)
        for members in groups.values():
            for x in members:
                for y in members:
                    ax, ay = g.parts[x].attributes, g.parts[y].attributes
                    same_col = (ax["column"], ax["column_count"]) == (ay["column"], ay["column_count"])
                    same_row = (ax["row"], ax["row_count"]) == (ay["row"], ay["row_count"])
                    if same_col and ax["row_count"] == ay["row_count"] and ax["row"] < ay["row"]:
                        assert np.dot(cen[x] - cen[y], up) > 0.02, (c, s, x, y)
                    if same_row and ax["column_count"] == ay["column_count"] and ax["column"] < ay["column"]:
                        assert np.dot(cen[x] - cen[y], right) < -0.02, (c, s, x, y)
    assert checked > 100


def test_grid_labels_and_ordinals():
    a = generate("filing_cabinet", 0, drawer_count=4)
    assert {"top drawer", "second drawer from the top", "second drawer from the bottom", "bottom drawer"} <= set(
        a.labels.values()
    )
    second = a.graph.parts["second_drawer_from_the_top"]
    assert "third drawer from the bottom" in second.attributes["ordinal_names"]
    assert second.attributes["row"] == 1 and second.attributes["row_count"] == 4
    d = generate("dresser", 1, rows=3, columns=2)
    drawers = [n for n, k in d.nouns.items() if k == "drawer"]
    assert len(drawers) in (6, 7)
    assert {"top left drawer", "middle right drawer", "bottom left drawer", "bottom right drawer"} <= set(
        d.labels.values()
    )
    f = generate("fridge", 0, variant="side_by_side")
    assert {"left door", "right door"} <= set(f.labels.values())
    for s in range(10):
        nouns = list(generate("cabinet", s, door_count=4).nouns.values())
        assert nouns.count("door") == 4
        nouns = list(generate("cabinet", s, drawer_count=2).nouns.values())
        assert nouns.count("drawer") == 2
    c = generate("cabinet", 2, variant="doors", door_count=1, handles=True)
    assert "door" in c.labels.values() and "door handle" in c.labels.values()


def test_handles_option_and_handle_parenting():
    with_h = generate("cabinet", 5, handles=True)
    fronts = [n for n, k in with_h.nouns.items() if k in ("door", "drawer")]
    handles = [n for n, k in with_h.nouns.items() if k == "handle"]
    assert len(handles) == len(fronts)
    for h in handles:
        j = with_h.graph.parent_joint(h)
        assert j.type is JointType.FIXED and with_h.nouns[j.parent] in ("door", "drawer")
        assert with_h.labels[h].endswith("handle") or with_h.labels[h].startswith("handle of")
        assert with_h.graph.driving_joint(h).child == j.parent
    assert not [k for k in generate("cabinet", 5, handles=False).nouns.values() if k == "handle"]


# ----------------------------------------------------------------------------- motion
def test_doors_drawers_and_lids_open_the_right_way(assets):
    for (c, s), a in assets.items():
        g = a.graph
        front, right, up = g.frame.front, g.frame.viewer_right, g.frame.up
        s0, s1 = a.states()
        c0, c1 = _centroids(s0), _centroids(s1)
        for j in g.movable_joints:
            n, kind = j.child, j.attributes["kind"]
            move = c1[n] - c0[n]
            if kind == "door":
                hinge = j.attributes["hinge"]
                pivot = g.joint_world(j, a.state_configurations[0])[1]
                if hinge in ("left", "right"):
                    side = np.dot(pivot - c0[n], right)
                    assert (side < 0) if hinge == "left" else (side > 0), (c, s, n, hinge)
                    assert np.dot(move, front) > 0.05, (c, s, n)
                else:
                    assert np.dot(move, front) > 0.05 and np.dot(move, up) < -0.05, (c, s, n)
            elif kind in ("drawer", "rack"):
                np.testing.assert_allclose(move, j.q1 * front, atol=1e-9)
                assert j.q1 > 0.1
            elif kind in ("lid", "seat"):
                assert np.dot(move, up) > 0.01, (c, s, n)
                assert math.radians(80) <= j.q1 <= math.radians(140)
            elif kind == "button":
                np.testing.assert_allclose(move, -j.q1 * front, atol=1e-9)
                assert 0.002 <= j.q1 <= 0.006
            elif kind in ("knob", "dial"):
                assert 0.4 * math.pi <= j.q1 <= 1.6 * math.pi  # never a full turn: both states must differ


def test_state_one_moves_exactly_the_movable_parts():
    for c in CATEGORIES:
        a = generate(c, 1)
        s0, s1 = a.states()
        for n in a.graph.parts:
            d = np.abs(s1[n].vertices - s0[n].vertices).max()
            if a.graph.is_movable(n):
                assert d > 1e-3, (c, n)
            else:
                assert d == 0.0, (c, n)


def test_independent_tessellation_has_no_vertex_correspondence():
    for c in CATEGORIES:
        a = generate(c, 2)
        s0, s1 = a.states()
        _, t1 = a.states(independent=True)
        _, t1b = a.states(independent=True)
        _, t1c = a.states(independent=True, seed=123)
        for n in a.graph.parts:
            assert len(t1[n].vertices) != len(s0[n].vertices), (c, n)
            assert t1[n].is_watertight and t1[n].is_winding_consistent and t1[n].volume > 0, (c, n)
            np.testing.assert_array_equal(t1[n].vertices, t1b[n].vertices)
            assert len(t1c[n].vertices) != len(t1[n].vertices) or not np.array_equal(t1c[n].vertices, t1[n].vertices)
            # same surface at the same pose, up to the polygonisation of round parts
            assert abs(t1[n].area - s1[n].area) <= 0.06 * s1[n].area, (c, n)
            np.testing.assert_allclose(t1[n].bounds, s1[n].bounds, atol=0.01)


def test_retessellate_keeps_a_closed_surface():
    rng = np.random.default_rng(0)
    for prim in (mg.box([0, 0, 0], [1, 2, 3], pockets=[([0.2, 0.2, 0.2], [1, 1.8, 2.8])]),
                 mg.ring([0, 0, 0], [0.3, 0.2, 0.02], [0.2, 0.1]),
                 mg.cup([0, 0, 0], [0.2, 0.2, 0.3], wall=0.01, floor=0.02)):
        v, f = mg.build_mesh([prim])
        v2, f2 = mg.retessellate(v, f, rng)
        m, m2 = trimesh.Trimesh(v, f, process=False), trimesh.Trimesh(v2, f2, process=False)
        assert len(v2) > len(v) and m2.is_watertight and m2.is_winding_consistent
        assert m2.volume == pytest.approx(m.volume, rel=1e-9)
        assert m2.euler_number == m.euler_number


def test_interpenetration_probe_finds_a_drawer_pushed_into_the_body():
    a = generate("filing_cabinet", 0)
    g = a.graph
    j = next(j for j in g.movable_joints if j.attributes["kind"] == "drawer")
    pushed = g.posed_vertices({j.name: -0.05})  # 5 cm further in than closed: through the front panel
    drawer = trimesh.Trimesh(pushed[j.child], g.parts[j.child].faces, process=False)
    body = a.states()[0]["body"]
    assert _deep_inside(body, _surface_points(drawer, 120), DEEP_MM / 1000).any()
    assert not _deep_inside(body, _surface_points(a.states()[0][j.child], 120), DEEP_MM / 1000).any()


def test_no_deep_interpenetration_closed_or_open(assets):
    for (c, s), a in assets.items():
        if s >= 5:
            continue  # seeds 0-4 keep the suite quick
        g = a.graph
        for meshes in a.states():
            body = meshes["body"]
            for n, m in meshes.items():
                if n == "body":
                    continue
                if np.any(m.bounds[0] > body.bounds[1]) or np.any(body.bounds[0] > m.bounds[1]):
                    continue
                deep = _deep_inside(body, _surface_points(m, 120), DEEP_MM / 1000)
                assert not deep.any(), (c, s, n, int(deep.sum()))


def test_moving_parts_do_not_collide_with_each_other():
    for c, s in ((c, s) for c in CATEGORIES for s in range(3)):
        a = generate(c, s)
        g = a.graph
        for meshes in a.states():
            names = [n for n in meshes if g.is_movable(n)]
            for x in names:
                for y in names:
                    if x == y or g.driving_joint(x) is g.driving_joint(y):
                        continue
                    mx, my = meshes[x], meshes[y]
                    if np.any(mx.bounds[0] > my.bounds[1]) or np.any(my.bounds[0] > mx.bounds[1]):
                        continue
                    assert not _deep_inside(my, _surface_points(mx, 80), DEEP_MM / 1000).any(), (c, x, y)


def test_generation_is_fast():
    generate("dresser", 0)
    t = time.perf_counter()
    count = 0
    for s in range(4):
        for c in CATEGORIES:
            generate(c, 100 + s)
            count += 1
    assert (time.perf_counter() - t) / count < 0.05
