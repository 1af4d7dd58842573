"""Dense LSE pooling and part prototypes against their torch / NumPy twins (Eqs. semantic_score, part_prototype)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import torch
import warp as wp

from artlang_warp.config import DEFAULT_GROUNDING
from artlang_warp.errors import KernelError
from artlang_warp.kernels import part_prototypes, pool_logsumexp, pool_logsumexp_torch
from artlang_warp.kernels import pooling as pooling_module
from artlang_warp.kernels._warp import cuda_devices
from artlang_warp.kernels.reference import (
    part_prototypes_reference,
    pool_logsumexp_reference,
)

HAS_CUDA = bool(cuda_devices())
DEVICES = [
    "cpu",
    pytest.param("cuda:0", marks=[pytest.mark.cuda, pytest.mark.skipif(not HAS_CUDA, reason="no CUDA device")]),
]

POOL_ATOL = 2e-5
"""Absolute tolerance of the pooled value (float32 kernel vs float64 twin, unit features, τ = 0.1)."""
POOL_RTOL = 1e-6
"""Relative tolerance of the pooled value, for the large-logit cases."""
GRAD_ATOL = 2e-5
"""Absolute tolerance of query / feature gradients against torch autograd in float64."""
FD_RTOL = 2e-2
"""Relative tolerance of the float32 kernel gradient against central finite differences of the kernel."""
PROTO_ATOL = 1e-5
"""Absolute tolerance of the unit prototypes."""


SMALL_TILES = pooling_module._tiles.TileShape(rows=16, columns=8, block_dim=32, row_tiles_per_block=3)
"""Tile extents for the 'tiled' launch mode on the test sizes."""
SMALL_LANES = pooling_module._tiles.LaneShape(block_dim=12, lanes=4)
"""Lane logits extents for the 'mixed' launch mode on the test sizes (12 rows per block, 4 lanes a row)."""


def make_case(rng, N, D, Q, K, *, single=True, dtype=np.float32):
    """Unit features; part K-1 left empty, part 0 a single sample (when K allows)."""
    f = rng.normal(size=(N, D))
    f /= np.linalg.norm(f, axis=1, keepdims=True)
    q = rng.normal(size=(Q, D))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w = rng.uniform(0.05, 1.0, N)
    hi = K - 1 if K > 2 else K
    ids = rng.integers(1 if (single and K > 2) else 0, hi, N)
    if single and K > 2 and N > 1:
        ids[rng.integers(N)] = 0
    return q.astype(np.float32), f.astype(dtype), w.astype(np.float32), ids.astype(np.int32)


def reference(q, f, w, ids, K, tau):
    t = lambda a: torch.tensor(np.asarray(a, dtype=np.float64))
    return pool_logsumexp_reference(t(q), t(f.astype(np.float64)), t(w), torch.tensor(ids), K, tau=tau).numpy()


@pytest.fixture(params=["serial", "chunked", "tiled", "mixed", "both-grads", "tiled-default"])
def launch_mode(request, monkeypatch):
    """'chunked' forces the GPU launch shapes of the segment reductions (many short chunks, replicas)
    and the GPU forms of the one-row-per-thread product kernels (the feature gradient as the column
    kernel) on every device; 'tiled' forces the tile kernels of the
    CUDA path, with small tiles so that even small cases span several partial row, column and query
    tiles; 'mixed' forces the default CUDA plan (lane logits, tile feature gradient, query gradient
    one thread per row) with small tiles; 'both-grads' the same with both gradients in one pass
    (``_pool_grad_both_kernel``, several query pairs). Together they run every kernel and combination of
    the GPU path on the CPU too. 'tiled-default' runs the tile kernels at the shipped tile shape, on
    CUDA devices only (the shape whose block size and shared memory only a GPU exercises); on CUDA
    'serial' runs the default plan at its shipped shapes."""
    if request.param in ("mixed", "both-grads"):
        both = request.param == "both-grads"
        plan = replace(pooling_module._default_plan(True), grad_both=both)
        monkeypatch.setattr(pooling_module, "_plan", lambda dev: plan)
        monkeypatch.setattr(pooling_module, "TILE_SHAPE", SMALL_TILES)
        monkeypatch.setattr(pooling_module, "LANE_SHAPE", SMALL_LANES)
        monkeypatch.setattr(wp.config, "enable_cpu_blocks", True)  # the lanes of a block, on the CPU too
    if request.param == "tiled-default":
        if not str(request.node.callspec.params.get("device", "cpu")).startswith("cuda"):
            pytest.skip("the shipped tile shape is checked on CUDA devices; 'tiled' covers the CPU")
        monkeypatch.setattr(pooling_module, "TILED", True)
    if request.param == "chunked":
        monkeypatch.setattr(pooling_module, "_chunk_for", lambda N, other, dev, lo, hi, cpu_chunk=None: 7)
        monkeypatch.setattr(pooling_module, "_launch_shape", lambda N, dev: (5, max(1, -(-N // 5)), 4))
        monkeypatch.setattr(pooling_module, "_rows_per_thread", lambda dev: 1)
        monkeypatch.setattr(pooling_module, "TILED", False)
    elif request.param == "tiled":
        monkeypatch.setattr(pooling_module, "TILED", True)
        monkeypatch.setattr(pooling_module, "TILE_SHAPE", SMALL_TILES)
    return request.param


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize(
    "N,D,Q,K", [(1, 1, 1, 1), (37, 13, 3, 5), (600, 64, 9, 12), (1500, 130, 8, 33), (64, 1024, 2, 4)]
)
@pytest.mark.parametrize("dtype", [np.float32, np.float16])
def test_pool_matches_reference(device, N, D, Q, K, dtype, launch_mode):
    rng = np.random.default_rng(N + D + Q + K)
    q, f, w, ids = make_case(rng, N, D, Q, K, dtype=dtype)
    tau = DEFAULT_GROUNDING.tau_f
    got = pool_logsumexp(q, f, w, ids, K, tau=tau, device=device)
    ref = reference(q, f, w, ids, K, tau)  # the twin sees the same float16-rounded features
    assert got.shape == (Q, K) and got.dtype == np.float32
    np.testing.assert_array_equal(np.isneginf(got), np.isneginf(ref))
    np.testing.assert_allclose(got[np.isfinite(ref)], ref[np.isfinite(ref)], atol=POOL_ATOL)
    if K > 2:
        assert np.all(np.isneginf(got[:, K - 1]))  # empty part


@pytest.mark.parametrize("device", DEVICES)
def test_pool_sorted_and_shuffled_ids_agree(device, launch_mode):
    rng = np.random.default_rng(4)
    q, f, w, ids = make_case(rng, 800, 20, 5, 7)
    order = np.argsort(ids, kind="stable")
    a = pool_logsumexp(q, f, w, ids, 7, device=device)
    b = pool_logsumexp(q, f[order], w[order], ids[order], 7, device=device)
    np.testing.assert_allclose(a, b, atol=POOL_ATOL)


@pytest.mark.parametrize("device", DEVICES)
def test_pool_large_logits_do_not_overflow(device, launch_mode):
    """Logits of ±2e4 overflow a naive exp (float32 exp overflows past 88); the shift keeps them exact."""
    rng = np.random.default_rng(9)
    q, f, w, ids = make_case(rng, 300, 16, 4, 6)
    f = f * 20.0
    q[1] *= -1.0  # one query mostly negative: segments far below any global max
    tau = 1e-3
    got = pool_logsumexp(q, f, w, ids, 6, tau=tau, device=device)
    ref = reference(q, f, w, ids, 6, tau)
    fin = np.isfinite(ref)
    assert np.all(np.isfinite(got[fin])) and np.abs(ref[fin]).max() * (1 / tau) > 1e4
    np.testing.assert_allclose(got[fin], ref[fin], rtol=POOL_RTOL, atol=POOL_ATOL * 20)
    # two far-apart segments: a global (not per-segment) shift would underflow one of them to -inf
    f2 = np.array([[1.0], [1.0], [-1.0], [-1.0]], np.float32) * 5.0
    out = pool_logsumexp(np.array([[1.0]], np.float32), f2, np.ones(4), np.array([0, 0, 1, 1], np.int32), 2, tau=0.01, device=device)
    np.testing.assert_allclose(out, [[5.0, -5.0]], atol=1e-5)


@pytest.mark.parametrize("device", DEVICES)
def test_pool_zero_weights(device, launch_mode):
    rng = np.random.default_rng(1)
    q, f, w, ids = make_case(rng, 200, 8, 3, 4, single=False)
    w[ids == 2] = 0.0  # a part whose samples all have zero weight counts as empty
    w[::7] = 0.0
    f[w == 0] *= 50.0  # zero-weight samples must not set the shift either
    got = pool_logsumexp(q, f, w, ids, 4, tau=0.05, device=device)
    ref = reference(q, f, w, ids, 4, 0.05)
    assert np.all(np.isneginf(got[:, 2]))
    np.testing.assert_allclose(got[np.isfinite(ref)], ref[np.isfinite(ref)], atol=POOL_ATOL)


def _grads(device, q, f, w, ids, K, tau, G, dtype=torch.float32):
    dev = torch.device(device)
    qt = torch.tensor(q, device=dev, requires_grad=True)
    ft = torch.tensor(f, device=dev, dtype=dtype, requires_grad=True)
    out = pool_logsumexp_torch(qt, ft, torch.tensor(w, device=dev), torch.tensor(ids, device=dev), K, tau=tau)
    loss = (torch.where(torch.isfinite(out), out, 0.0) * torch.tensor(G, device=dev)).sum()
    loss.backward()
    return out.detach().cpu().numpy(), qt.grad.cpu().numpy(), ft.grad.float().cpu().numpy()


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("N,D,Q,K", [(1, 3, 1, 1), (90, 13, 3, 5), (700, 64, 10, 9), (300, 20, 17, 4)])
def test_pool_gradients_match_torch_autograd(device, N, D, Q, K, launch_mode):
    rng = np.random.default_rng(N * 7 + D)
    q, f, w, ids = make_case(rng, N, D, Q, K)
    tau = 0.1
    G = rng.normal(size=(Q, K))
    _out, gq, gf = _grads(device, q, f, w, ids, K, tau, G)
    q64 = torch.tensor(q, dtype=torch.float64, requires_grad=True)
    f64 = torch.tensor(f, dtype=torch.float64, requires_grad=True)
    ref = pool_logsumexp_reference(q64, f64, torch.tensor(w, dtype=torch.float64), torch.tensor(ids), K, tau=tau)
    (torch.where(torch.isfinite(ref), ref, 0.0) * torch.tensor(G)).sum().backward()
    np.testing.assert_allclose(gq, q64.grad.numpy(), atol=GRAD_ATOL)
    np.testing.assert_allclose(gf, f64.grad.numpy(), atol=GRAD_ATOL)


def test_torch_twin_gradient_matches_finite_differences():
    """The float64 twin the kernel gradients are compared with is itself checked by gradcheck."""
    rng = np.random.default_rng(13)
    q, f, w, ids = make_case(rng, 25, 5, 2, 4)
    wt, it = torch.tensor(w, dtype=torch.float64), torch.tensor(ids)

    def finite_part(qq, ff):
        return pool_logsumexp_reference(qq, ff, wt, it, 4, tau=0.1)[:, :3]  # part 3 is empty (-inf)

    inputs = (torch.tensor(q, dtype=torch.float64, requires_grad=True), torch.tensor(f, dtype=torch.float64, requires_grad=True))
    assert torch.autograd.gradcheck(finite_part, inputs)


@pytest.mark.parametrize("device", DEVICES)
def test_pool_gradient_matches_finite_differences(device, launch_mode):
    rng = np.random.default_rng(21)
    q, f, w, ids = make_case(rng, 40, 6, 2, 3, single=False)
    tau = 0.2
    G = rng.normal(size=(2, 3))
    _, gq, gf = _grads(device, q, f, w, ids, 3, tau, G)

    def loss(qq, ff):
        out = pool_logsumexp(qq, ff, w, ids, 3, tau=tau, device=device).astype(np.float64)
        return float((np.where(np.isfinite(out), out, 0.0) * G).sum())

    h = 1e-2
    for idx in [(0, 0), (1, 3), (0, 5)]:
        dq = np.zeros_like(q)
        dq[idx] = h
        fd = (loss(q + dq, f) - loss(q - dq, f)) / (2 * h)
        assert fd == pytest.approx(gq[idx], rel=FD_RTOL, abs=1e-3)
    for idx in [(0, 0), (17, 2), (39, 5)]:
        df = np.zeros_like(f)
        df[idx] = h
        fd = (loss(q, f + df) - loss(q, f - df)) / (2 * h)
        assert fd == pytest.approx(gf[idx], rel=FD_RTOL, abs=1e-3)


@pytest.mark.parametrize("device", DEVICES)
def test_pool_float16_feature_gradients(device, launch_mode):
    rng = np.random.default_rng(6)
    q, f, w, ids = make_case(rng, 120, 10, 3, 4, dtype=np.float16)
    G = rng.normal(size=(3, 4))
    _out, gq, gf = _grads(device, q, f.astype(np.float32), w, ids, 4, 0.1, G, dtype=torch.float16)
    q64 = torch.tensor(q, dtype=torch.float64, requires_grad=True)
    f64 = torch.tensor(f.astype(np.float64), requires_grad=True)
    ref = pool_logsumexp_reference(q64, f64, torch.tensor(w, dtype=torch.float64), torch.tensor(ids), 4, tau=0.1)
    (torch.where(torch.isfinite(ref), ref, 0.0) * torch.tensor(G)).sum().backward()
    np.testing.assert_allclose(gq, q64.grad.numpy(), atol=GRAD_ATOL)
    np.testing.assert_allclose(gf, f64.grad.numpy(), atol=2e-3)  # gradient stored as float16


def test_pool_only_query_gradient_skips_features():
    rng = np.random.default_rng(2)
    q, f, w, ids = make_case(rng, 50, 8, 2, 3)
    qt = torch.tensor(q, requires_grad=True)
    out = pool_logsumexp_torch(qt, torch.tensor(f), torch.tensor(w), torch.tensor(ids), 3)
    out[torch.isfinite(out)].sum().backward()
    assert qt.grad is not None and torch.all(torch.isfinite(qt.grad))


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("N,D,K", [(1, 1, 1), (333, 13, 6), (2000, 64, 40)])
@pytest.mark.parametrize("dtype", [np.float32, np.float16])
def test_part_prototypes_match_reference(device, N, D, K, dtype, launch_mode):
    rng = np.random.default_rng(N + K)
    _, f, w, ids = make_case(rng, N, D, 1, K, dtype=dtype)
    vis = rng.uniform(0, 1, N).astype(np.float32)
    vis[::5] = 0.0
    for visibility in (None, vis):
        got = part_prototypes(f, w, ids, K, visibility=visibility, device=device)
        ref = part_prototypes_reference(f.astype(np.float64), w, ids, K, visibility=visibility)
        assert got.shape == (K, D)
        np.testing.assert_allclose(got, ref, atol=PROTO_ATOL)
    if K > 2:
        assert np.all(got[K - 1] == 0)  # empty part: zero row


@pytest.mark.parametrize("device", DEVICES)
def test_features_at_an_odd_offset(device):
    # the kernels read whole 16-byte feature columns; a tensor viewed 4 bytes into its storage is
    # copied to an aligned buffer, not read out of line, and pools (and back-propagates) the same
    rng = np.random.default_rng(5)
    q, f, w, ids = make_case(rng, 300, 64, 3, 6)
    dev = torch.device("cuda" if device.startswith("cuda") else "cpu")
    storage = torch.zeros(f.size + 1, device=dev)
    odd = storage[1:].view(f.shape)
    odd.copy_(torch.from_numpy(f))
    assert odd.data_ptr() % 16
    args = [torch.from_numpy(a).to(dev) for a in (q, w, ids)]
    got = pool_logsumexp(args[0], odd, args[1], args[2], 6, device=device)
    np.testing.assert_allclose(got, pool_logsumexp(q, f, w, ids, 6, device=device), rtol=0, atol=1e-6)


@pytest.mark.parametrize("device", DEVICES)
def test_warp_array_inputs(device):
    rng = np.random.default_rng(12)
    q, f, w, ids = make_case(rng, 100, 10, 3, 4)  # D = 10 exercises the padding of a Warp array
    args = [wp.array(a, device=device) for a in (q, f, w, ids)]
    got = pool_logsumexp(*args, 4, device=device, return_warp=True)
    assert isinstance(got, wp.array) and got.shape == (3, 4)
    np.testing.assert_allclose(got.numpy(), pool_logsumexp(q, f, w, ids, 4, device=device), atol=1e-6)
    protos = part_prototypes(args[1], args[2], args[3], 4, device=device, return_warp=True)
    np.testing.assert_allclose(protos.numpy(), part_prototypes(f, w, ids, 4, device=device), atol=1e-6)


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("checks", ["host", "device"])
def test_invalid_inputs_raise_kernel_error(device, checks, monkeypatch):
    """'device' validates ids and weights inside the segment pass (the GPU default) on every device."""
    monkeypatch.setattr(pooling_module, "_checks_on_device", lambda dev: checks == "device")
    rng = np.random.default_rng(0)
    q, f, w, ids = make_case(rng, 30, 8, 2, 3)
    kw = {"device": device}
    with pytest.raises(KernelError, match="queries"):
        pool_logsumexp(q[:, :7], f, w, ids, 3, **kw)
    with pytest.raises(KernelError, match="part_ids"):
        pool_logsumexp(q, f, w, np.full(30, 3, np.int32), 3, **kw)
    with pytest.raises(KernelError, match="part_ids"):  # checked on the device for device arrays
        pool_logsumexp(q, f, w, wp.array(np.full(30, -1, np.int32), device=device), 3, **kw)
    with pytest.raises(KernelError, match=r"part_ids must lie in \[0, 3\)"):
        pool_logsumexp(q, f, w, np.where(np.arange(30) == 7, 9, ids).astype(np.int32), 3, **kw)
    with pytest.raises(KernelError, match="weights"):
        pool_logsumexp(q, f, wp.array(-w, device=device), ids, 3, **kw)
    with pytest.raises(KernelError, match="weights"):
        pool_logsumexp(q, f, np.where(np.arange(30) == 3, np.nan, w), ids, 3, **kw)
    with pytest.raises(KernelError, match="weights"):
        pool_logsumexp(q, f, w[:10], ids, 3, **kw)
    with pytest.raises(KernelError, match="tau"):
        pool_logsumexp(q, f, w, ids, 3, tau=0.0, **kw)
    with pytest.raises(KernelError, match="features"):
        pool_logsumexp(q, f[None], w, ids, 3, **kw)
    with pytest.raises(KernelError, match="part_count"):
        part_prototypes(f, w, ids, -1, **kw)
    with pytest.raises(KernelError, match="visibility"):
        part_prototypes(f, w, ids, 3, visibility=-w, **kw)
    if not HAS_CUDA:
        with pytest.raises(KernelError, match="CUDA"):
            pool_logsumexp(q, f, w, ids, 3, device="cuda")
