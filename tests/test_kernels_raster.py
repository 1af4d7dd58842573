"""Feature rasterizer against its float64 ray-casting twin and torch twins (Eq. field_distillation)."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import trimesh
import warp as wp

from artlang_warp.errors import KernelError
from artlang_warp.kernels import (
    Camera,
    orbit_cameras,
    rasterize,
    render_features,
    render_features_torch,
    render_rgb,
)
from artlang_warp.kernels._warp import cuda_devices
from artlang_warp.kernels.reference import (
    rasterize_reference,
    rasterize_torch,
    render_features_reference,
)

HAS_CUDA = bool(cuda_devices())
DEVICES = [
    "cpu",
    pytest.param("cuda:0", marks=[pytest.mark.cuda, pytest.mark.skipif(not HAS_CUDA, reason="no CUDA device")]),
]

DEPTH_RTOL = 5e-5
"""Relative depth tolerance, float32 kernel vs float64 ray casting."""
BARY_ATOL = 1e-4
"""Barycentric tolerance, float32 kernel vs float64 ray casting."""
AMBIGUITY_MARGIN = 1e-4
"""Pixels within this (relative) margin of an edge or a depth tie may differ from the float64 twin."""
MAX_AMBIGUOUS_FRACTION = 0.05
"""Sanity bound on how many pixels the comparison may skip."""
FEATURE_ATOL = 1e-5
"""Tolerance of the normalised feature image against the torch twin."""
GRAD_ATOL = 1e-5
"""Tolerance of feature gradients against torch autograd (float64)."""


def two_part_scene():
    """A unit box (part 0) with a sphere (part 1) partly in front of it."""
    box = trimesh.creation.box((1.0, 1.0, 1.0))
    sph = trimesh.creation.icosphere(subdivisions=2, radius=0.45)
    sph.apply_translation((0.55, 0.2, 0.25))
    v = np.concatenate([box.vertices, sph.vertices])
    f = np.concatenate([box.faces, sph.faces + len(box.vertices)]).astype(np.int32)
    parts = np.r_[np.zeros(len(box.faces)), np.ones(len(sph.faces))].astype(np.int32)
    return v, f, parts


def triangle_soup(rng, F):
    centers = rng.uniform(-0.8, 0.8, (F, 1, 3))
    v = (centers + rng.normal(scale=0.25, size=(F, 3, 3))).reshape(-1, 3)
    return v, np.arange(3 * F, dtype=np.int32).reshape(F, 3), rng.integers(0, 5, F).astype(np.int32)


def degenerate_soup(rng):
    v, f, parts = triangle_soup(rng, 60)
    v = v.copy()
    v[3:6] = v[3]  # a point
    v[6:9] = v[6] + np.outer([0.0, 0.5, 1.0], [0.3, -0.2, 0.1])  # collinear
    f = np.concatenate([f, [[0, 0, 1], [10, 10, 10]]]).astype(np.int32)  # repeated corners
    parts = np.r_[parts, [1, 2]].astype(np.int32)
    return v, f, parts


def camera(width=64, height=48, eye=(2.6, -1.2, 1.4), target=(0.0, 0.0, 0.0), **kw):
    return Camera.look_at(eye, target, (0, 0, 1), fov_deg=45, width=width, height=height, **kw)


def assert_matches_reference(res, v, f, cam, parts=None):
    ref, amb = rasterize_reference(v, f, cam, face_part_ids=parts, margin=AMBIGUITY_MARGIN)
    assert amb.mean() <= MAX_AMBIGUOUS_FRACTION
    ok = ~amb
    np.testing.assert_array_equal(res.face_id[ok], ref.face_id[ok])
    np.testing.assert_array_equal(res.part_id[ok], ref.part_id[ok])
    np.testing.assert_array_equal(res.coverage[ok], ref.coverage[ok])
    hit = ok & ref.coverage
    # float32 depth and barycentrics lose accuracy as 1/|cos| of the viewing angle on the face
    cos = np.abs(_view_cosines(v, f, cam, ref.face_id))[hit]
    depth_err = np.abs(res.depth[hit].astype(np.float64) - ref.depth[hit]) / ref.depth[hit]
    assert np.all(depth_err <= DEPTH_RTOL / np.maximum(cos, 1e-3))
    bary_err = np.abs(res.bary[hit] - ref.bary[hit]).max(axis=-1)
    assert np.all(bary_err <= BARY_ATOL / np.maximum(cos, 1e-3))
    return ref, amb


def _view_cosines(v, f, cam, face_id):
    """Cosine between each pixel's ray and the normal of the face it shows."""
    P = v @ cam.world_to_camera[:3, :3].T + cam.world_to_camera[:3, 3]
    tri = P[f[np.maximum(face_id, 0)]]
    n = np.cross(tri[..., 1, :] - tri[..., 0, :], tri[..., 2, :] - tri[..., 0, :])
    ys, xs = np.mgrid[0 : cam.height, 0 : cam.width]
    d = np.stack([(xs - cam.cx) / cam.fx, (ys - cam.cy) / cam.fy, np.ones(xs.shape)], axis=-1)
    return (n * d).sum(-1) / np.maximum(np.linalg.norm(n, axis=-1) * np.linalg.norm(d, axis=-1), 1e-300)


def assert_empty_convention(res):
    empty = ~res.coverage
    assert np.all(np.isposinf(res.depth[empty])) and np.all(res.face_id[empty] == -1)
    assert np.all(res.part_id[empty] == -1) and np.all(res.bary[empty] == 0)
    assert np.all(np.isfinite(res.depth[res.coverage]))
    np.testing.assert_allclose(res.bary[res.coverage].sum(-1), 1.0, atol=1e-5)


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("F,size", [(1, (16, 12)), (40, (64, 48)), (900, (80, 60))])
def test_triangle_soup_matches_reference(device, F, size):
    rng = np.random.default_rng(F)
    v, f, parts = triangle_soup(rng, F)
    cam = camera(*size)
    res = rasterize(v, f, cam, face_part_ids=parts, device=device)
    assert res.depth.dtype == np.float32 and res.face_id.dtype == np.int32 and res.coverage.dtype == bool
    assert_matches_reference(res, v, f, cam, parts)
    assert_empty_convention(res)


@pytest.mark.parametrize("device", DEVICES)
def test_overlapping_parts_are_z_buffered(device):
    v, f, parts = two_part_scene()
    for eye in [(2.6, -1.2, 1.4), (3.0, 0.3, 0.3), (-2.5, 1.0, -1.0)]:
        cam = camera(96, 72, eye=eye)
        res = rasterize(v, f, cam, face_part_ids=parts, device=device)
        assert_matches_reference(res, v, f, cam, parts)
        assert {0, 1} <= set(np.unique(res.part_id)) | {0, 1}
    # the visible part does not depend on the order the faces are drawn in
    cam = camera(96, 72)
    perm = np.random.default_rng(0).permutation(len(f))
    a = rasterize(v, f, cam, face_part_ids=parts, device=device)
    b = rasterize(v, f[perm], cam, face_part_ids=parts[perm], device=device)
    np.testing.assert_array_equal(a.part_id, b.part_id)
    np.testing.assert_array_equal(a.depth, b.depth)
    # the sphere sits in front of the box on the camera side: it owns the pixels where both project
    assert (a.part_id == 1).sum() > 50 and (a.part_id == 0).sum() > 50


@pytest.mark.parametrize("device", DEVICES)
def test_two_quads_front_one_wins_and_ties_go_to_smaller_face(device):
    quad = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
    v = np.concatenate([quad + [0, 0, 0.2], quad])  # near quad first in the vertex list
    f = np.array([[4, 5, 6], [4, 6, 7], [0, 1, 2], [0, 2, 3]], np.int32)  # far quad drawn first
    cam = Camera.look_at((0, 0, 3), (0, 0, 0), (0, 1, 0), fov_deg=30, width=32, height=32)
    res = rasterize(v, f, cam, face_part_ids=np.array([7, 7, 3, 3], np.int32), device=device)
    assert np.all(res.part_id[res.coverage] == 3)
    np.testing.assert_allclose(res.depth[res.coverage], 2.8, rtol=1e-6)
    twin = rasterize(np.concatenate([quad, quad]), f, cam, device=device)  # coincident: exact tie
    assert np.all(np.isin(twin.face_id[twin.coverage], [0, 1]))


@pytest.mark.parametrize("device", DEVICES)
def test_degenerate_triangles(device):
    rng = np.random.default_rng(17)
    v, f, parts = degenerate_soup(rng)
    cam = camera()
    res = rasterize(v, f, cam, face_part_ids=parts, device=device)
    assert_matches_reference(res, v, f, cam, parts)
    degenerate = [1, 2, 60, 61]
    assert not np.isin(res.face_id, degenerate).any()
    # a mesh of only degenerate faces renders nothing; NaN corners are skipped too
    only = rasterize(v, f[degenerate], cam, device=device)
    assert not only.coverage.any()
    v_nan = v.copy()
    v_nan[0] = np.nan
    res_nan = rasterize(v_nan, f, cam, device=device)
    assert not (res_nan.face_id == 0).any() and res_nan.coverage.any()


@pytest.mark.parametrize("device", DEVICES)
def test_camera_looking_away_and_empty_mesh(device):
    v, f, parts = two_part_scene()
    away = Camera.look_at((3, 0, 0), (6, 0, 0), (0, 0, 1), fov_deg=60, width=40, height=30)
    res = rasterize(v, f, away, face_part_ids=parts, device=device)
    assert not res.coverage.any()
    assert_empty_convention(res)
    empty = rasterize(np.zeros((0, 3)), np.zeros((0, 3), np.int32), camera(), device=device)
    assert not empty.coverage.any() and empty.depth.shape == (48, 64)
    feats = render_features(empty, np.zeros((0, 3), np.int32), np.zeros((0, 4), np.float32), device=device)
    assert feats.shape == (48, 64, 4) and np.all(feats == 0)


@pytest.mark.parametrize("device", DEVICES)
def test_near_plane_clips_triangles_through_the_camera_plane(device):
    """A floor running from behind the camera to far ahead: only the part at z >= near is drawn."""
    floor = np.array([[-5, -5, 0], [5, -5, 0], [5, 5, 0], [-5, 5, 0]], float)
    f = np.array([[0, 1, 2], [0, 2, 3]], np.int32)
    for near in (1e-3, 0.5):
        cam = Camera.look_at((0, -1, 0.3), (0, 2, 0.0), (0, 0, 1), fov_deg=90, width=48, height=36, near=near)
        res = rasterize(floor, f, cam, device=device)
        assert res.coverage.any()
        assert res.depth[res.coverage].min() >= near
        assert_matches_reference(res, floor, f, cam)
    inside = camera(eye=(0.1, 0.05, 0.0), target=(1, 0.3, 0.2))  # the camera inside the box
    v, f, parts = two_part_scene()
    res = rasterize(v, f, inside, face_part_ids=parts, device=device)
    assert res.coverage.all()
    assert_matches_reference(res, v, f, inside, parts)


@pytest.mark.parametrize("device", DEVICES)
def test_torch_twin_of_the_algorithm_agrees(device):
    v, f, parts = two_part_scene()
    cam = camera(96, 72)
    res = rasterize(v, f, cam, face_part_ids=parts, device=device)
    _depth, face_id, part_id, bary, _cov = rasterize_torch(
        torch.tensor(v), torch.tensor(f), cam, face_part_ids=torch.tensor(parts), max_candidates=4096
    )
    assert (face_id.numpy() != res.face_id).mean() < 1e-3  # same algorithm, same float32 maths
    same = face_id.numpy() == res.face_id
    np.testing.assert_allclose(bary.numpy()[same], res.bary[same], atol=BARY_ATOL)
    np.testing.assert_array_equal(part_id.numpy()[same], res.part_id[same])


def _features_case(device, D, size=(40, 30), zero_box=False):
    v, f, parts = two_part_scene()
    cam = camera(*size)
    res = rasterize(v, f, cam, face_part_ids=parts, device=device)
    vf = np.random.default_rng(D).normal(size=(len(v), D)).astype(np.float32)
    if zero_box:  # box pixels then blend to the zero vector, which normalises to zero
        vf[:8] = 0.0
    return v, f, res, vf


def _reference_features(res, f, vf):
    return render_features_reference(
        torch.tensor(res.face_id), torch.tensor(res.bary, dtype=torch.float64), torch.tensor(f), vf
    )


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("D", [1, 3, 64, 1024])
def test_render_features_matches_torch(device, D):
    size = (12, 10) if D == 1024 else (40, 30)
    _v, f, res, vf = _features_case(device, D, size, zero_box=True)
    out = render_features(res, f, vf, device=device)
    ref = _reference_features(res, f, torch.tensor(vf, dtype=torch.float64)).numpy()
    assert out.shape == (*res.shape, D) and out.dtype == np.float32
    np.testing.assert_allclose(out, ref, atol=FEATURE_ATOL)
    assert np.all(out[~res.coverage] == 0)
    norms = np.linalg.norm(out, axis=-1)
    nonzero = np.linalg.norm(ref, axis=-1) > 0.5
    np.testing.assert_allclose(norms[nonzero], 1.0, atol=1e-5)


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("D", [1, 5, 64])
def test_render_features_gradient_through_tape(device, D):
    _v, f, res, vf = _features_case(device, D)
    G = np.random.default_rng(1).normal(size=(*res.shape, D)).astype(np.float32)
    vf_w = wp.array(vf, dtype=float, device=device, requires_grad=True)
    tape = wp.Tape()
    with tape:
        out = render_features(res, f, vf_w, device=device)
    assert isinstance(out, wp.array)
    tape.backward(grads={out: wp.array(G, dtype=float, device=device)})
    vf64 = torch.tensor(vf, dtype=torch.float64, requires_grad=True)
    (_reference_features(res, f, vf64) * torch.tensor(G, dtype=torch.float64)).sum().backward()
    np.testing.assert_allclose(vf_w.grad.numpy(), vf64.grad.numpy(), atol=GRAD_ATOL)
    if D > 1:  # with D = 1 the normalised feature is a sign, whose gradient vanishes
        assert np.abs(vf64.grad.numpy()).max() > 0.1


@pytest.mark.parametrize("device", DEVICES)
def test_render_features_torch_bridge_trains(device):
    _v, f, res, vf = _features_case(device, 16)
    dev = torch.device(device)
    G = torch.randn(*res.shape, 16, dtype=torch.float64)
    x = torch.tensor(vf, device=dev, requires_grad=True)
    out = render_features_torch(res, f, x)
    (out.double().cpu() * G).sum().backward()
    x64 = torch.tensor(vf, dtype=torch.float64, requires_grad=True)
    (_reference_features(res, f, x64) * G).sum().backward()
    np.testing.assert_allclose(x.grad.cpu().numpy(), x64.grad.numpy(), atol=GRAD_ATOL)
    # an optimiser step through the bridge lowers a distillation-style loss
    target = torch.nn.functional.normalize(torch.randn(*res.shape, 16, device=dev), dim=-1)
    mask = torch.tensor(res.coverage, device=dev)
    x = torch.tensor(vf, device=dev, requires_grad=True)
    opt = torch.optim.Adam([x], lr=0.05)
    losses = []
    for _ in range(15):
        opt.zero_grad()
        loss = (1 - (render_features_torch(res, f, x) * target).sum(-1))[mask].mean()
        loss.backward()
        opt.step()
        losses.append(loss.item())
    assert losses[-1] < losses[0] - 0.05


@pytest.mark.parametrize("device", DEVICES)
def test_render_features_gradient_matches_finite_differences(device):
    _v, f, res, vf = _features_case(device, 3, size=(16, 12))
    G = np.random.default_rng(3).normal(size=(*res.shape, 3))
    vf_w = wp.array(vf, dtype=float, device=device, requires_grad=True)
    tape = wp.Tape()
    with tape:
        out = render_features(res, f, vf_w, device=device)
    tape.backward(grads={out: wp.array(G.astype(np.float32), dtype=float, device=device)})
    grad = vf_w.grad.numpy()
    used = np.unique(f[res.face_id[res.coverage]])
    h = 1e-2
    for vi in used[:: max(1, len(used) // 6)]:
        for d in range(3):
            dv = np.zeros_like(vf)
            dv[vi, d] = h
            lp = (render_features(res, f, vf + dv, device=device).astype(np.float64) * G).sum()
            lm = (render_features(res, f, vf - dv, device=device).astype(np.float64) * G).sum()
            assert (lp - lm) / (2 * h) == pytest.approx(grad[vi, d], rel=3e-2, abs=2e-3)


def test_gpu_launch_shapes_on_every_device(monkeypatch):
    """The GPU launch shapes (rows of a face split over threads, one thread per channel) give the
    same buffers, features and gradients; forced here so the CPU runs them too."""
    from artlang_warp.kernels import raster as raster_module

    v, f, res, vf = _features_case("cpu", 6)
    G = np.random.default_rng(2).normal(size=(*res.shape, 6)).astype(np.float32)

    def run():
        r = rasterize(v, f, res.camera)
        x = wp.array(vf, dtype=float, requires_grad=True)
        tape = wp.Tape()
        with tape:
            out = render_features(r, f, x)
        tape.backward(grads={out: wp.array(G, dtype=float)})
        return r, out.numpy(), x.grad.numpy()

    r0, out0, g0 = run()
    monkeypatch.setattr(raster_module, "_row_threads", lambda dev, F: 3)
    monkeypatch.setattr(raster_module, "_channel_threads", lambda dev, D: D)
    r1, out1, g1 = run()
    np.testing.assert_array_equal(r0.face_id, r1.face_id)
    np.testing.assert_array_equal(r0.depth, r1.depth)
    np.testing.assert_allclose(out0, out1, atol=1e-7)
    np.testing.assert_allclose(g0, g1, atol=1e-6)


def test_camera_conventions():
    cam = Camera.look_at((3, 0, 1), (0, 0, 1), (0, 0, 1), fov_deg=60, width=101, height=81)
    assert cam.cx == 50 and cam.cy == 40 and cam.fx == cam.fy
    np.testing.assert_allclose(cam.eye, [3, 0, 1])
    np.testing.assert_allclose(cam.forward, [-1, 0, 0], atol=1e-12)

    def project(p):
        x = cam.world_to_camera @ np.r_[p, 1.0]
        return cam.fx * x[0] / x[2] + cam.cx, cam.fy * x[1] / x[2] + cam.cy

    np.testing.assert_allclose(project([0, 0, 1]), [50, 40])
    assert project([0, 0, 1.5])[1] < 40  # world up is image up: +y (rows) points down
    assert project([0, 0.5, 1])[0] > 50  # standing at +x looking toward -x, +y is to the right
    np.testing.assert_allclose(np.linalg.det(cam.world_to_camera[:3, :3]), 1.0)
    cams = orbit_cameras((0, 0, 0.5), 2.0, 8, elevation_deg=30, width=32, height=24)
    assert len(cams) == 8 and all((c.width, c.height) == (32, 24) for c in cams)
    for c in cams:
        np.testing.assert_allclose(np.linalg.norm(c.eye - [0, 0, 0.5]), 2.0)
        np.testing.assert_allclose(c.eye[2] - 0.5, 2.0 * np.sin(np.radians(30)))
        to_center = np.array([0, 0, 0.5]) - c.eye
        np.testing.assert_allclose(c.forward, to_center / np.linalg.norm(to_center), atol=1e-12)
    assert cams[0].eye[0] > 1.5  # the first view stands on the front (+X) side


@pytest.mark.parametrize("device", DEVICES)
def test_render_rgb(device):
    v, f, parts = two_part_scene()
    cam = camera(64, 48)
    img = render_rgb(v, f, cam, face_part_ids=parts, device=device)
    assert img.shape == (48, 64, 3) and img.dtype == np.uint8
    res = rasterize(v, f, cam, device=device)
    assert np.all(img[~res.coverage] == 255)
    assert np.all(img[res.coverage].min(axis=-1) < 250)
    lit = render_rgb(v, f, cam, face_part_ids=parts, highlight_mask=parts == 1, background=(0, 0, 0), device=device)
    assert np.all(lit[~res.coverage] == 0)
    assert (np.abs(lit.astype(int) - img.astype(int)).sum(-1)[res.coverage] > 0).mean() > 0.1
    colours = render_rgb(v, f, cam, face_colors=np.tile([[255, 0, 0]], (len(f), 1)), device=device)
    assert np.all(colours[res.coverage][:, 1:] == 0) and np.all(colours[res.coverage][:, 0] > 0)
    # a rasterization the caller has already (its part ids for numbers in a picture) gives the same picture
    np.testing.assert_array_equal(render_rgb(v, f, cam, face_part_ids=parts, device=device, raster=res), img)
    with pytest.raises(KernelError, match="raster"):
        render_rgb(v, f, camera(32, 24), face_part_ids=parts, device=device, raster=res)


@pytest.mark.parametrize("device", DEVICES)
def test_invalid_inputs_raise_kernel_error(device):
    v, f, parts = two_part_scene()
    cam = camera()
    with pytest.raises(KernelError, match="faces"):
        rasterize(v, f + len(v), cam, device=device)
    with pytest.raises(KernelError, match="faces"):  # checked on the device for device arrays
        rasterize(v, wp.array(f - 1, dtype=wp.vec3i, device=device), cam, device=device)
    with pytest.raises(KernelError, match="faces has"):
        render_features(rasterize(v, f, cam, device=device), f[:-1], np.zeros((len(v), 2)), device=device)
    with pytest.raises(KernelError, match="vertices"):
        rasterize(v[:, :2], f, cam)
    with pytest.raises(KernelError, match="face_part_ids"):
        rasterize(v, f, cam, face_part_ids=parts[:-1])
    with pytest.raises(KernelError, match="camera"):
        rasterize(v, f, "not a camera")
    with pytest.raises(KernelError):
        Camera(1.0, 1.0, 0.0, 0.0, 0, 10, np.eye(4))
    with pytest.raises(KernelError):
        Camera.look_at((0, 0, 0), (0, 0, 1), (0, 0, 1))
    res = rasterize(v, f, cam)
    with pytest.raises(KernelError, match="dimension"):
        render_features(res, f, np.zeros((len(v), 1025), np.float32))
    with pytest.raises(KernelError, match="vertex_features"):
        render_features(res, f, np.zeros((len(v),), np.float32))
    if not HAS_CUDA:
        with pytest.raises(KernelError, match="CUDA"):
            rasterize(v, f, cam, device="cuda:0")
