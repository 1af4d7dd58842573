"""The lane logits kernel (the CUDA default of the pooling's logits, Eq. semantic_score) in its forms, against NumPy."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest
import warp as wp

from artlang_warp.kernels import pooling
from artlang_warp.kernels import pooling_tiles as tiles
from artlang_warp.kernels._warp import cuda_devices, resolve_device

DEVICES = [
    "cpu",
    pytest.param("cuda:0", marks=[pytest.mark.cuda, pytest.mark.skipif(not cuda_devices(), reason="no CUDA device")]),
]

LOGIT_ATOL = 2e-4
"""Absolute tolerance of a logit (unit rows, τ = 0.1: |L| ≤ 10) against the float64 product."""

FORMS = [
    tiles.LaneShape(lane_sum="shuffle"),
    tiles.LaneShape(block_dim=32, lanes=4, rows=2, lane_sum="shuffle", stream_loads=True),
    tiles.LaneShape(block_dim=64, lanes=16, rows=2, lane_sum="shuffle"),
    tiles.LaneShape(lane_sum="slot", wide_loads=False),
]
"""The default, small, wide and four-byte-load forms; on the CPU the shuffle forms add by "spread"."""


@pytest.fixture(autouse=True)
def _cpu_blocks(monkeypatch):
    monkeypatch.setattr(wp.config, "enable_cpu_blocks", True)  # the lanes of a block, on the CPU too


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("shape", FORMS, ids=lambda s: f"{s.block_dim}x{s.lanes}x{s.rows}-{s.lane_sum}")
@pytest.mark.parametrize("dtype", [np.float32, np.float16])
def test_lane_logits_match_numpy(device, shape, dtype):
    """Partial row blocks (N not a multiple of the rows per block), columns not a multiple of the
    lanes (D = 36: 9 vec4 columns) and two query blocks (Q = 11, padded to 16)."""
    rng = np.random.default_rng(shape.block_dim + shape.lanes)
    N, D, Q, tau = 1001, 36, 11, 0.1
    f = rng.normal(size=(N, D))
    f = (f / np.linalg.norm(f, axis=1, keepdims=True)).astype(dtype)
    q = rng.normal(size=(Q, D))
    q = (q / np.linalg.norm(q, axis=1, keepdims=True)).astype(np.float32)
    dev = resolve_device(device)
    rows, _, _ = pooling._feature_rows(f, dev)
    padded, _ = pooling._query_rows(q, D)
    blocks = pooling._QueryLayouts(padded, dev).blocks()
    logits = wp.full((padded.shape[0], N), value=np.nan, dtype=float, device=dev)
    tiles.launch_logits_lanes(pooling._as_vec4(rows), blocks, 1.0 / tau, logits, shape, dev)
    got = logits.numpy()
    want = q.astype(np.float64) @ f.astype(np.float64).T / tau
    np.testing.assert_allclose(got[:Q], want, atol=LOGIT_ATOL)
    # padded queries are zero rows: their logits are written, and zero
    np.testing.assert_array_equal(got[Q:], 0.0)


def test_shuffle_sum_needs_whole_warps():
    with pytest.raises(ValueError, match="whole warps"):
        tiles.lane_logits_kernel(tiles.LaneShape(block_dim=12, lanes=4, lane_sum="shuffle"), wp.vec4)
    with pytest.raises(ValueError, match="lane_sum"):
        tiles.lane_logits_kernel(tiles.LaneShape(lane_sum="tree"), wp.vec4)


def test_shuffle_sum_does_not_compile_for_the_cpu(monkeypatch):
    """A shuffle form built for the CPU directly (not through launch_logits_lanes, which adds by
    "spread" there) fails to compile instead of returning unsummed lanes."""
    kernel = tiles.lane_logits_kernel(tiles.LaneShape(block_dim=32, lanes=4, rows=1, lane_sum="shuffle"), wp.vec4)
    features = wp.zeros((4, 2), dtype=wp.vec4, device="cpu")
    blocks = wp.zeros((2, 2), dtype=wp.mat44, device="cpu")
    logits = wp.zeros((8, 4), dtype=float, device="cpu")
    try:
        with pytest.raises(Exception, match="build failed"):
            wp.launch_tiled(kernel, dim=(1, 1), inputs=[features, blocks, 1.0], outputs=[logits], block_dim=32,
                            device="cpu")  # fmt: skip
    finally:
        # the failed build leaves its staging folder in the kernel cache
        for staging in Path(wp.config.kernel_cache_dir).glob(f"*_p{os.getpid()}_t*"):
            shutil.rmtree(staging, ignore_errors=True)
