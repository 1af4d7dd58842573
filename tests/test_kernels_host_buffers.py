"""Kernel outputs in NumPy-allocated host buffers (``_warp.output_array``) give the same results.

Large CPU outputs (skinned vertices, pooling logits and feature gradients, rendered feature images)
come from NumPy, which asks for huge pages, instead of Warp's host allocator. The threshold is
lowered to zero here so that the small test cases take that path too.
"""

from __future__ import annotations

import numpy as np
import pytest
import torch
import warp as wp

from artlang_warp.kernels import _warp, pool_logsumexp_torch, rasterize, render_features, skin
from artlang_warp.kernels.reference import pool_logsumexp_reference, render_features_reference, skin_reference
from test_kernels_pooling import GRAD_ATOL, make_case
from test_kernels_raster import FEATURE_ATOL, camera, two_part_scene
from test_kernels_skinning import SKIN_ATOL, random_chain


@pytest.fixture
def numpy_buffers(monkeypatch):
    monkeypatch.setattr(_warp, "HOST_NUMPY_MIN_BYTES", 0)


@pytest.mark.parametrize("dtype,inner", [(wp.vec3, (3,)), (wp.mat44, (4, 4)), (float, ()), (wp.int32, ())])
def test_output_array_wraps_a_numpy_buffer(numpy_buffers, dtype, inner):
    dev = wp.get_device("cpu")
    a = _warp.output_array((5, 7), dtype, dev)
    assert a.shape == (5, 7) and a.dtype == (wp.float32 if dtype is float else dtype)
    assert a.is_contiguous and isinstance(a._ref, np.ndarray) and a._ref.shape == (5, 7, *inner)
    z = _warp.output_array((5, 7), dtype, dev, zero=True, requires_grad=True)
    assert not z.numpy().any() and z.grad is not None and z.grad.shape == (5, 7)
    a.numpy()[...] = 1  # the Warp array and the NumPy buffer are the same memory
    assert np.all(a._ref == 1)


def test_skin_into_numpy_buffers(numpy_buffers):
    rng = np.random.default_rng(3)
    chain = random_chain(rng, 6, 13)
    ids = rng.integers(0, 6, 500).astype(np.int32)
    verts, normals = rng.uniform(-1, 1, (500, 3)), rng.normal(size=(500, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    got = skin(*chain, verts, ids, normals, device="cpu")
    T, v_ref, n_ref = skin_reference(*chain, verts, ids, normals)
    np.testing.assert_allclose(got.transforms, T, atol=SKIN_ATOL)
    np.testing.assert_allclose(got.vertices, v_ref, atol=SKIN_ATOL)
    np.testing.assert_allclose(got.normals, n_ref, atol=SKIN_ATOL)


def test_pool_gradients_into_numpy_buffers(numpy_buffers):
    rng = np.random.default_rng(5)
    q, f, w, ids = make_case(rng, 700, 64, 10, 9)
    G = torch.tensor(rng.normal(size=(10, 9)))
    qt, ft = torch.tensor(q, requires_grad=True), torch.tensor(f, requires_grad=True)
    out = pool_logsumexp_torch(qt, ft, torch.tensor(w), torch.tensor(ids), 9, tau=0.1)
    (torch.where(torch.isfinite(out), out, 0.0) * G.float()).sum().backward()
    q64, f64 = torch.tensor(q, dtype=torch.float64, requires_grad=True), torch.tensor(f, dtype=torch.float64, requires_grad=True)
    ref = pool_logsumexp_reference(q64, f64, torch.tensor(w, dtype=torch.float64), torch.tensor(ids), 9, tau=0.1)
    (torch.where(torch.isfinite(ref), ref, 0.0) * G).sum().backward()
    np.testing.assert_allclose(qt.grad.numpy(), q64.grad.numpy(), atol=GRAD_ATOL)
    np.testing.assert_allclose(ft.grad.numpy(), f64.grad.numpy(), atol=GRAD_ATOL)


def test_render_features_into_numpy_buffers(numpy_buffers):
    v, f, parts = two_part_scene()
    res = rasterize(v, f, camera(40, 30), face_part_ids=parts, device="cpu")
    vf = np.random.default_rng(2).normal(size=(len(v), 5)).astype(np.float32)
    G = np.random.default_rng(4).normal(size=(*res.shape, 5))
    vf_w = wp.array(vf, dtype=float, device="cpu", requires_grad=True)
    tape = wp.Tape()
    with tape:
        out = render_features(res, f, vf_w, device="cpu")
    tape.backward(grads={out: wp.array(G.astype(np.float32), dtype=float, device="cpu")})
    vf64 = torch.tensor(vf, dtype=torch.float64, requires_grad=True)
    ref = render_features_reference(torch.tensor(res.face_id), torch.tensor(res.bary, dtype=torch.float64), torch.tensor(f), vf64)
    (ref * torch.tensor(G)).sum().backward()
    np.testing.assert_allclose(out.numpy(), ref.detach().numpy(), atol=FEATURE_ATOL)
    np.testing.assert_allclose(vf_w.grad.numpy(), vf64.grad.numpy(), atol=1e-4)
