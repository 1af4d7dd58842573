"""Dense log-sum-exp pooling and part prototypes (the dense terms of Eqs. semantic_score and part_prototype).

For a query embedding t and part k with samples x ∈ k (features f_x, area weights a_x ≥ 0,
A_k = Σ_{x∈k} a_x), Eq. semantic_score's dense term is

    LSE_k(t) = τ · log[(1/A_k) Σ_{x∈k} a_x exp(⟨t, f_x⟩ / τ)],

a smooth maximum of the similarities over the part, evaluated with a per-(query, part) max shift
M = max_{x∈k, a_x>0} ⟨t, f_x⟩/τ, so logits far beyond exp's float32 range (|⟨t, f⟩/τ| ≫ 88) are exact.
A part with no samples, or whose weights are all zero, gets −inf.

Eq. part_prototype: p_k = normalize(Σ_{x∈k} a_x v_x f_x) with visibility v_x ∈ [0, 1] (1 when not
given); the weighting sets the direction only, since the sum is L2-normalised. Empty parts (or parts
of zero total weight) get the zero row.

Layout: features are stored float32 or float16, D padded to a multiple of 4 with zeros (which
changes no dot product). On the CPU, where a launch runs on one thread, the matrix products run
four sample rows per thread with 8-wide accumulators (8 queries for the logits, 8 components for the
feature gradient when D is a multiple of 8, so that each update is one AVX multiply-add). On a GPU,
where one thread per row would make neighbouring threads load addresses a whole row apart, the
logits run as a lane kernel (8 threads split each row, :func:`~artlang_warp.kernels.pooling_tiles.lane_logits_kernel`,
with 16-byte loads from :mod:`~artlang_warp.kernels.wide_loads`)
and the feature gradient as a block-cooperative tile kernel (:mod:`artlang_warp.kernels.pooling_tiles`);
``TILED`` says which. Segment reductions accumulate runs of equal part id in registers and flush them
with atomics into a few replicas, so part ids need not be sorted (sorted ids are fastest); on a GPU
the first of them also validates the part ids and weights.
"""

# Kernel locals that loops update are declared as float(0.0) / int(-1): Warp treats a bare
# literal as a constant, which a loop cannot reassign.
# ruff: noqa: UP018

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import warp as wp

from artlang_warp.config import DEFAULT_GROUNDING
from artlang_warp.errors import KernelError
from artlang_warp.kernels import pooling_tiles as _tiles
from artlang_warp.kernels import wide_loads
from artlang_warp.kernels._warp import (
    check_index_range,
    check_nonnegative,
    is_torch_tensor,
    out_of_range,
    output_array,
    resolve_device,
    to_warp,
)

__all__ = ["pool_logsumexp", "part_prototypes"]

QUERY_BLOCK = 8
"""Queries handled per thread: each feature row is loaded once per block of this many queries."""
TILED: bool | None = None
"""Which kernels compute the matrix products: False = one thread per row on every device (on a GPU
the feature gradient as the column kernel); True = tile-matmul kernels on every device; None (the
default) = per product, the fastest measured on a GPU (``benchmarks/RESULTS.md``, N = 1M, D = 512,
Q = 8): on CUDA the logits by the lane kernel (0.74 ms on an H200 against 1.39 ms one thread per row
and 4.45 ms as a tile matmul), the feature gradient as a tile kernel (0.84 against 0.97 ms for the
column kernel), the query gradient one thread per (query block, chunk, column) (0.94 against 1.02 ms
as a tile kernel); on the CPU one thread per row throughout."""
TILE_SHAPE = _tiles.DEFAULT_TILE_SHAPE
"""Tile extents of the CUDA path (see :class:`artlang_warp.kernels.pooling_tiles.TileShape`)."""
LANE_SHAPE = _tiles.DEFAULT_LANE_SHAPE
"""Extents of the lane logits kernel of the CUDA path (see :class:`artlang_warp.kernels.pooling_tiles.LaneShape`)."""
_vec4h = wp.vec4h
_vec8 = wp.types.vector(length=QUERY_BLOCK, dtype=wp.float32)
_NEG_INF = wp.constant(-wp.inf)


@wp.func
def _as_float4(v: wp.vec4) -> wp.vec4:
    return v


@wp.func
def _as_float4(v: _vec4h) -> wp.vec4:
    return wp.vec4(float(v[0]), float(v[1]), float(v[2]), float(v[3]))


@wp.func
def _load_float4(a: wp.array2d(dtype=wp.vec4), i: int, j: int) -> wp.vec4:
    # one 16-byte load on CUDA (see wide_loads; the feature rows are aligned by _feature_rows)
    return wide_loads.load_vec4(a, i, j)


@wp.func
def _load_float4(a: wp.array2d(dtype=_vec4h), i: int, j: int) -> wp.vec4:
    return _as_float4(wide_loads.load_vec4h(a, i, j))


@wp.kernel
def _pool_logits_kernel(
    # inputs
    features: wp.array2d(dtype=Any),
    query_blocks: wp.array2d(dtype=wp.mat44),
    inv_tau: float,
    # outputs
    logits_out: wp.array2d(dtype=float),
):
    # query_blocks[g, c] holds queries 4g..4g+3 (rows) × components 4c..4c+3 (columns), so one
    # feature vector load feeds 8 dot products through two 4×4 matrix-vector products
    qb, n = wp.tid()
    ga = 2 * qb
    acc_a = wp.vec4(0.0)
    acc_b = wp.vec4(0.0)
    for c in range(features.shape[1]):
        f = _load_float4(features, n, c)
        acc_a += query_blocks[ga, c] * f
        acc_b += query_blocks[ga + 1, c] * f
    q0 = 4 * ga
    for j in range(wp.static(4)):
        logits_out[q0 + j, n] = acc_a[j] * inv_tau
        logits_out[q0 + 4 + j, n] = acc_b[j] * inv_tau


@wp.kernel
def _pool_logits_rows4_kernel(
    # inputs
    features: wp.array2d(dtype=Any),
    query_columns: wp.array2d(dtype=_vec8),
    inv_tau: float,
    # outputs
    logits_out: wp.array2d(dtype=float),
):
    # CPU variant: four rows per thread share each load of 8 queries' component d, and the
    # accumulators are 8-wide (8 queries of a row), so each scalar-times-vector update is one AVX
    # multiply-add; one row per thread would load 8 query floats per 8 multiply-adds
    qb, t = wp.tid()
    last = features.shape[0] - 1
    n0 = 4 * t
    n1 = wp.min(n0 + 1, last)
    n2 = wp.min(n0 + 2, last)
    n3 = wp.min(n0 + 3, last)
    a0 = _vec8(0.0)
    a1 = _vec8(0.0)
    a2 = _vec8(0.0)
    a3 = _vec8(0.0)
    for c in range(features.shape[1]):
        f0 = _as_float4(features[n0, c])
        f1 = _as_float4(features[n1, c])
        f2 = _as_float4(features[n2, c])
        f3 = _as_float4(features[n3, c])
        for j in range(wp.static(4)):
            w = query_columns[qb, 4 * c + j]
            a0 += f0[j] * w
            a1 += f1[j] * w
            a2 += f2[j] * w
            a3 += f3[j] * w
    q0 = QUERY_BLOCK * qb
    for j in range(wp.static(QUERY_BLOCK)):
        logits_out[q0 + j, n0] = a0[j] * inv_tau
        # clamped rows past the end recompute the last row; writing it again is harmless
        logits_out[q0 + j, n1] = a1[j] * inv_tau
        logits_out[q0 + j, n2] = a2[j] * inv_tau
        logits_out[q0 + j, n3] = a3[j] * inv_tau


@wp.kernel
def _segment_max_kernel(
    # inputs
    logits: wp.array2d(dtype=float),
    weights: wp.array(dtype=float),
    part_ids: wp.array(dtype=wp.int32),
    chunk: int,
    exclusive: int,
    # outputs
    max_out: wp.array3d(dtype=float),
    bad_out: wp.array(dtype=wp.int32),
):
    # exclusive != 0: this thread is the only writer of its replica (one chunk per replica, as on
    # the CPU), so plain read-modify-writes replace the atomics that unsorted part ids make costly.
    # The query-0 threads also count part ids outside [0, K) (bad_out[0]) and weights that are
    # negative or not finite (bad_out[1]); samples with such ids are skipped, so a bad id never
    # indexes out of bounds before the caller reads the counts.
    q, c = wp.tid()
    r = c % max_out.shape[0]
    part_count = max_out.shape[2]
    start = c * chunk
    end = wp.min(start + chunk, part_ids.shape[0])
    run_part = int(-1)
    run_max = float(_NEG_INF)
    for n in range(start, end):
        a = weights[n]
        k = part_ids[n]
        known = k >= 0 and k < part_count
        if q == 0:
            if not known:
                wp.atomic_add(bad_out, 0, 1)
            if not (a >= 0.0 and a < wp.inf):
                wp.atomic_add(bad_out, 1, 1)
        if a > 0.0 and known:
            if k != run_part:
                if run_part >= 0:
                    if exclusive != 0:
                        max_out[r, q, run_part] = wp.max(max_out[r, q, run_part], run_max)
                    else:
                        wp.atomic_max(max_out, r, q, run_part, run_max)
                run_part = k
                run_max = logits[q, n]
            else:
                run_max = wp.max(run_max, logits[q, n])
    if run_part >= 0:
        if exclusive != 0:
            max_out[r, q, run_part] = wp.max(max_out[r, q, run_part], run_max)
        else:
            wp.atomic_max(max_out, r, q, run_part, run_max)


@wp.kernel
def _reduce_max_replicas_kernel(
    # inputs
    max_replicas: wp.array3d(dtype=float),
    # outputs
    max_out: wp.array2d(dtype=float),
):
    q, k = wp.tid()
    m = float(_NEG_INF)
    for r in range(max_replicas.shape[0]):
        m = wp.max(m, max_replicas[r, q, k])
    max_out[q, k] = m


@wp.func
def _flush_sum(
    sum_out: wp.array3d(dtype=float),
    area_out: wp.array2d(dtype=float),
    r: int,
    q: int,
    k: int,
    run_sum: float,
    run_area: float,
    exclusive: int,
):
    # area is accumulated once, by the query-0 threads (threads of other queries see the same samples)
    if exclusive != 0:
        sum_out[r, q, k] = sum_out[r, q, k] + run_sum
        if q == 0:
            area_out[r, k] = area_out[r, k] + run_area
    else:
        wp.atomic_add(sum_out, r, q, k, run_sum)
        if q == 0:
            wp.atomic_add(area_out, r, k, run_area)


@wp.kernel
def _segment_expsum_kernel(
    # inputs
    logits: wp.array2d(dtype=float),
    weights: wp.array(dtype=float),
    part_ids: wp.array(dtype=wp.int32),
    seg_max: wp.array2d(dtype=float),
    chunk: int,
    exclusive: int,
    # outputs
    sum_out: wp.array3d(dtype=float),
    area_out: wp.array2d(dtype=float),
):
    q, c = wp.tid()
    r = c % sum_out.shape[0]
    start = c * chunk
    end = wp.min(start + chunk, part_ids.shape[0])
    run_part = int(-1)
    run_sum = float(0.0)
    run_area = float(0.0)
    for n in range(start, end):
        a = weights[n]
        k = part_ids[n]
        if a > 0.0 and k >= 0 and k < seg_max.shape[1]:
            if k != run_part:
                if run_part >= 0:
                    _flush_sum(sum_out, area_out, r, q, run_part, run_sum, run_area, exclusive)
                run_part = k
                run_sum = float(0.0)
                run_area = float(0.0)
            run_sum += a * wp.exp(logits[q, n] - seg_max[q, k])
            run_area += a
    if run_part >= 0:
        _flush_sum(sum_out, area_out, r, q, run_part, run_sum, run_area, exclusive)


@wp.kernel
def _pool_finalize_kernel(
    # inputs
    seg_max: wp.array2d(dtype=float),
    sum_replicas: wp.array3d(dtype=float),
    area_replicas: wp.array2d(dtype=float),
    tau: float,
    # outputs
    seg_sum_out: wp.array2d(dtype=float),
    pooled_out: wp.array2d(dtype=float),
):
    q, k = wp.tid()
    s = float(0.0)
    a = float(0.0)
    for r in range(sum_replicas.shape[0]):
        s += sum_replicas[r, q, k]
        a += area_replicas[r, k]
    seg_sum_out[q, k] = s
    if a > 0.0 and s > 0.0:
        pooled_out[q, k] = tau * (seg_max[q, k] + wp.log(s / a))
    else:
        pooled_out[q, k] = _NEG_INF


# ---- backward (hand-written: the forward's carried sums would give a wrong automatic adjoint) ----


@wp.kernel
def _pool_grad_dots_kernel(
    # inputs
    logits: wp.array2d(dtype=float),
    weights: wp.array(dtype=float),
    part_ids: wp.array(dtype=wp.int32),
    seg_max: wp.array2d(dtype=float),
    seg_sum: wp.array2d(dtype=float),
    grad_pooled: wp.array2d(dtype=float),
    # outputs
    grad_dots_out: wp.array2d(dtype=float),
):
    # d LSE_k / d⟨t_q, f_x⟩ = a_x exp(L_qx − M_qk) / S_qk, the softmax weight of x inside its part;
    # stored sample-major (N, Qp) so the consumers load four queries' values as one vec4
    n, q = wp.tid()
    a = weights[n]
    g = float(0.0)
    if a > 0.0:
        k = part_ids[n]
        s = seg_sum[q, k]
        if s > 0.0:
            g = grad_pooled[q, k] * a * wp.exp(logits[q, n] - seg_max[q, k]) / s
    grad_dots_out[n, q] = g


@wp.kernel
def _pool_grad_queries_kernel(
    # inputs
    features: wp.array2d(dtype=Any),
    grad_dots: wp.array2d(dtype=wp.vec4),
    chunk: int,
    # outputs
    grad_blocks_out: wp.array2d(dtype=wp.mat44),
):
    # grad t_q = Σ_x g_qx f_x, accumulated as outer products per (4 queries × 4 components) block.
    # (Wide loads, or four rows a step, were timed no faster on an H200: 0.966 and 1.011 ms against
    # 0.963 and 0.878 ms in two runs.)
    qb, c, d4 = wp.tid()
    ga = 2 * qb
    start = c * chunk
    end = wp.min(start + chunk, features.shape[0])
    acc_a = wp.mat44(0.0)
    acc_b = wp.mat44(0.0)
    for n in range(start, end):
        f = _as_float4(features[n, d4])
        acc_a += wp.outer(grad_dots[n, ga], f)
        acc_b += wp.outer(grad_dots[n, ga + 1], f)
    wp.atomic_add(grad_blocks_out, ga, d4, acc_a)
    wp.atomic_add(grad_blocks_out, ga + 1, d4, acc_b)


@wp.kernel
def _pool_grad_both_kernel(
    # inputs
    features: wp.array2d(dtype=Any),
    grad_dots: wp.array2d(dtype=wp.vec4),
    query_blocks: wp.array2d(dtype=wp.mat44),
    pair: int,
    accumulate: int,
    chunk: int,
    # outputs
    grad_blocks_out: wp.array2d(dtype=wp.mat44),
    grad_features_out: wp.array2d(dtype=wp.vec4),
):
    # Both gradients in one pass over the rows, for queries 8·pair .. 8·pair + 7: grad t_q += Σ_x g_qx f_x
    # (outer products per 4 × 4 block, one atomic add per chunk) and grad f_x = Σ_q g_qx t_q (written, or
    # with ``accumulate`` added to the previous pairs' sum). Each row's column d4 is read once and its
    # gradient written once, so the pass moves the bytes of a copy where the two products read the
    # features and write their gradient in two passes. Neighbouring threads take neighbouring columns.
    c, d4 = wp.tid()
    ga = 2 * pair
    start = c * chunk
    end = wp.min(start + chunk, features.shape[0])
    block_a = wide_loads.load_mat44(query_blocks, ga, d4)
    block_b = wide_loads.load_mat44(query_blocks, ga + 1, d4)
    acc_a = wp.mat44(0.0)
    acc_b = wp.mat44(0.0)
    for n in range(start, end):
        f = _load_float4(features, n, d4)
        g_a = wide_loads.load_vec4(grad_dots, n, ga)
        g_b = wide_loads.load_vec4(grad_dots, n, ga + 1)
        acc_a += wp.outer(g_a, f)
        acc_b += wp.outer(g_b, f)
        d = g_a * block_a + g_b * block_b  # row vector × block = Σ_q g_q t_q
        if accumulate != 0:
            d += wide_loads.load_vec4(grad_features_out, n, d4)
        wide_loads.store_vec4(grad_features_out, n, d4, d)
    wp.atomic_add(grad_blocks_out, ga, d4, acc_a)
    wp.atomic_add(grad_blocks_out, ga + 1, d4, acc_b)


@wp.kernel
def _pool_grad_features_columns_kernel(
    # inputs
    query_blocks: wp.array2d(dtype=wp.mat44),
    grad_dots: wp.array2d(dtype=wp.vec4),
    # outputs
    grad_features_out: wp.array2d(dtype=wp.vec4),
):
    # grad f_x = Σ_q g_qx t_q for column c of rows 4t..4t+3: neighbouring threads write neighbouring
    # 16-byte columns of a row (one wide store each), and each query block loaded serves four rows
    t, c = wp.tid()
    last = grad_features_out.shape[0] - 1
    n0 = 4 * t
    g0 = wp.vec4(0.0)
    g1 = wp.vec4(0.0)
    g2 = wp.vec4(0.0)
    g3 = wp.vec4(0.0)
    for b in range(query_blocks.shape[0]):
        block = wide_loads.load_mat44(query_blocks, b, c)
        g0 += wide_loads.load_vec4(grad_dots, n0, b) * block  # row vector × block = Σ_q g_q t_q
        g1 += wide_loads.load_vec4(grad_dots, wp.min(n0 + 1, last), b) * block
        g2 += wide_loads.load_vec4(grad_dots, wp.min(n0 + 2, last), b) * block
        g3 += wide_loads.load_vec4(grad_dots, wp.min(n0 + 3, last), b) * block
    wide_loads.store_vec4(grad_features_out, n0, c, g0)
    # clamped rows past the end recompute the last row; writing it again is harmless
    wide_loads.store_vec4(grad_features_out, wp.min(n0 + 1, last), c, g1)
    wide_loads.store_vec4(grad_features_out, wp.min(n0 + 2, last), c, g2)
    wide_loads.store_vec4(grad_features_out, wp.min(n0 + 3, last), c, g3)


@wp.kernel
def _pool_grad_features_rows4_kernel(
    # inputs
    query_rows: wp.array2d(dtype=Any),
    grad_dots: wp.array2d(dtype=_vec8),
    # outputs
    grad_features_out: wp.array2d(dtype=Any),
):
    # CPU variant of _pool_grad_features_columns_kernel: four rows per thread share each load of a query's
    # components, W at a time (W = 8 when D is a multiple of 8, else 4; query_rows and the output are
    # (·, Dp/W) W-vectors), so each update is one W-wide multiply-add
    t = wp.tid()
    last = grad_features_out.shape[0] - 1
    n0 = 4 * t
    n1 = wp.min(n0 + 1, last)
    n2 = wp.min(n0 + 2, last)
    n3 = wp.min(n0 + 3, last)
    for c in range(grad_features_out.shape[1]):
        g0 = type(query_rows[0, c])(0.0)
        g1 = type(g0)(0.0)
        g2 = type(g0)(0.0)
        g3 = type(g0)(0.0)
        for b in range(grad_dots.shape[1]):
            d0 = grad_dots[n0, b]
            d1 = grad_dots[n1, b]
            d2 = grad_dots[n2, b]
            d3 = grad_dots[n3, b]
            for j in range(wp.static(QUERY_BLOCK)):
                w = query_rows[QUERY_BLOCK * b + j, c]
                g0 += d0[j] * w
                g1 += d1[j] * w
                g2 += d2[j] * w
                g3 += d3[j] * w
        grad_features_out[n0, c] = g0
        grad_features_out[n1, c] = g1
        grad_features_out[n2, c] = g2
        grad_features_out[n3, c] = g3


@wp.kernel
def _prototype_sums_kernel(
    # inputs
    features: wp.array2d(dtype=Any),
    weights: wp.array(dtype=float),
    visibility: wp.array(dtype=float),
    part_ids: wp.array(dtype=wp.int32),
    chunk: int,
    # outputs
    sums_out: wp.array2d(dtype=wp.vec4),
):
    c, d4 = wp.tid()
    start = c * chunk
    end = wp.min(start + chunk, features.shape[0])
    run_part = int(-1)
    run = wp.vec4(0.0)
    for n in range(start, end):
        w = weights[n] * visibility[n]
        if w != 0.0:
            k = part_ids[n]
            if k != run_part:
                if run_part >= 0:
                    wp.atomic_add(sums_out, run_part, d4, run)
                run_part = k
                run = wp.vec4(0.0)
            run += w * _load_float4(features, n, d4)
    if run_part >= 0:
        wp.atomic_add(sums_out, run_part, d4, run)


@wp.kernel
def _normalize_rows_kernel(
    # inputs
    rows: wp.array2d(dtype=wp.vec4),
    # outputs
    rows_out: wp.array2d(dtype=wp.vec4),
):
    k = wp.tid()
    ss = float(0.0)
    for c in range(rows.shape[1]):
        ss += wp.length_sq(rows[k, c])
    inv = float(0.0)
    if ss > 0.0:
        inv = 1.0 / wp.sqrt(ss)
    for c in range(rows.shape[1]):
        rows_out[k, c] = rows[k, c] * inv


for _kernel in (
    _pool_logits_kernel, _pool_logits_rows4_kernel, _pool_grad_queries_kernel, _pool_grad_both_kernel,
    _prototype_sums_kernel,
):
    # declare both storage types up front so the module compiles once, not once per new dtype
    for _dtype in (wp.vec4, _vec4h):
        wp.overload(_kernel, {"features": wp.array2d(dtype=_dtype)})


# ---- wrappers -------------------------------------------------------------------------------------


ALIGNMENT_OF_ROWS = {wp.float32: wide_loads.ALIGNMENT[wp.vec4], wp.float16: wide_loads.ALIGNMENT[_vec4h]}
"""Bytes the (N, Dp) feature rows must start at, so their vec4 / vec4h view is aligned."""


def _feature_rows(features, device) -> tuple[wp.array, int, int]:
    """(N, D) float32/float16 features as an (N, 4·ceil(D/4)) float32 / float16 array (zero padded)."""
    if is_torch_tensor(features):
        import torch

        if features.ndim != 2:
            raise KernelError(f"features: expected shape (N, D), got {tuple(features.shape)}")
        t = features.detach()
        if t.dtype not in (torch.float16, torch.float32):
            if not t.dtype.is_floating_point:
                raise KernelError(f"features: expected float32 or float16, got {t.dtype}")
            t = t.float()
        N, D = t.shape
        if D % 4:
            t = torch.nn.functional.pad(t, (0, 4 - D % 4))
        arr = to_warp(t, "features", dtype=wp.float32, allow=(wp.float16,), shape=(N, None), device=device)
    elif isinstance(features, wp.array):
        arr = to_warp(features, "features", dtype=wp.float32, allow=(wp.float16,), shape=(None, None), device=device)
        N, D = arr.shape
        if D % 4:
            import torch

            padded = torch.nn.functional.pad(wp.to_torch(arr), (0, 4 - D % 4))
            arr = to_warp(padded, "features", dtype=wp.float32, allow=(wp.float16,), shape=(N, None), device=device)
    else:
        a = np.asarray(features)
        if a.ndim != 2:
            raise KernelError(f"features: expected shape (N, D), got {a.shape}")
        if a.dtype != np.float16:
            a = a.astype(np.float32, copy=False)
        N, D = a.shape
        if D % 4:
            a = np.pad(a, ((0, 0), (0, 4 - D % 4)))
        arr = to_warp(a, "features", dtype=wp.float32, allow=(wp.float16,), shape=(N, None), device=device)
    if N and D == 0:
        raise KernelError("features: feature dimension must be at least 1")
    # the kernels load whole vec4 / vec4h columns; a view at an odd offset is copied
    arr = wide_loads.aligned(arr, ALIGNMENT_OF_ROWS[arr.dtype])
    return arr, N, D


def _as_vec4(rows: wp.array) -> wp.array:
    """An (N, 4·D4) float32 / float16 array viewed as (N, D4) vec4 / vec4h."""
    N, Dp = rows.shape
    return rows.reshape((N, Dp // 4, 4)).view(wp.vec4 if rows.dtype == wp.float32 else _vec4h)


def _query_rows(queries, D: int):
    """(Q, D) queries as a float32 (8·ceil(Q/8), 4·ceil(D/4)) torch tensor or numpy array, zero padded."""
    if isinstance(queries, wp.array) or is_torch_tensor(queries):
        import torch

        t = wp.to_torch(queries) if isinstance(queries, wp.array) else queries.detach()
        if t.ndim != 2 or t.shape[1] != D:
            raise KernelError(f"queries: expected shape (Q, {D}), got {tuple(t.shape)}")
        return torch.nn.functional.pad(t.float(), (0, (-D) % 4, 0, (-t.shape[0]) % QUERY_BLOCK)), t.shape[0]
    a = np.asarray(queries, dtype=np.float32)
    if a.ndim != 2 or a.shape[1] != D:
        raise KernelError(f"queries: expected shape (Q, {D}), got {a.shape}")
    return np.pad(a, ((0, (-a.shape[0]) % QUERY_BLOCK), (0, (-D) % 4))), a.shape[0]


def _permuted(x, shape, axes, out_shape):
    """``x`` (numpy or torch) reshaped to ``shape``, its axes permuted, made contiguous, reshaped."""
    y = x.reshape(shape)
    y = y.permute(*axes).contiguous() if hasattr(y, "permute") else np.ascontiguousarray(y.transpose(axes))
    return y.reshape(out_shape)


class _QueryLayouts:
    """The padded query rows (:func:`_query_rows`, Qp × Dp) in the layouts the product kernels read,
    each built on the device the first time a kernel of the plan asks for it:

    * ``rows()``: (Qp, Dp) float32, the tile kernels;
    * ``blocks()``: (Qp/4, Dp/4) 4×4 blocks, block [g, c] holding queries 4g..4g+3 (rows) ×
      components 4c..4c+3, the lane logits kernel and the one-thread-per-row GPU kernels;
    * ``columns()``: (Qp/8, Dp) 8-vectors, [b, d] = component d of queries 8b..8b+7, the CPU
      logits kernel;
    * ``row_vectors(width)``: (Qp, Dp/width) width-vectors, the CPU feature-gradient kernel.
    """

    def __init__(self, padded, device):
        self.padded, self.device, self._built = padded, device, {}
        self.count, self.dim = padded.shape

    def _get(self, key, build):
        if key not in self._built:
            self._built[key] = build()
        return self._built[key]

    def _warp(self, x, shape, dtype):
        return to_warp(x, "queries", dtype=wp.float32, shape=shape, device=self.device).view(dtype)

    def rows(self) -> wp.array:
        return self._get("rows", lambda: self._warp(self.padded, (None, None), wp.float32))

    def blocks(self) -> wp.array:
        G, D4 = self.count // 4, self.dim // 4
        blocks = lambda: _permuted(self.padded, (G, 4, D4, 4), (0, 2, 1, 3), (G, D4, 4, 4))  # noqa: E731
        return self._get("blocks", lambda: self._warp(blocks(), (None, None, 4, 4), wp.mat44))

    def columns(self) -> wp.array:
        Qp, Dp = self.count, self.dim
        cols = lambda: _permuted(self.padded, (Qp // 8, 8, Dp), (0, 2, 1), (Qp // 8, Dp, 8))  # noqa: E731
        return self._get("columns", lambda: self._warp(cols(), (None, None, QUERY_BLOCK), _vec8))

    def row_vectors(self, width: int) -> wp.array:
        vec = _vec8 if width == 8 else wp.vec4
        shape = (self.count, self.dim // width, width)
        return self._get(("rows", width), lambda: self._warp(self.padded.reshape(shape), (None, None, width), vec))


@dataclass(frozen=True)
class _Plan:
    """Which kernel computes each product of one pooling call (see ``TILED``)."""

    logits: str
    """"rows" (one thread per row), "tiles" (tile matmul) or "lanes" (:func:`_tiles.lane_logits_kernel`)."""
    grad_queries: bool
    """The query gradient as a tile kernel (else one thread per row)."""
    grad_features: bool
    """The feature gradient as a tile kernel (else one thread per row)."""
    grad_both: bool = False
    """When both gradients are asked for, both in one pass (:func:`_pool_grad_both_kernel`) instead
    of the two kernels above."""


def _plan(device) -> _Plan:
    """The kernel of each product on ``device`` (the same for float32 and float16 features)."""
    if TILED is not None:
        return _Plan("tiles" if TILED else "rows", bool(TILED), bool(TILED))
    return _default_plan(bool(device.is_cuda))


def _default_plan(cuda: bool) -> _Plan:
    """The default (``TILED`` None) kernel of each product on a GPU or the CPU."""
    if not cuda:
        return _Plan("rows", False, False)
    return _Plan("lanes", grad_queries=False, grad_features=True, grad_both=False)


def _segments(weights, part_ids, N: int, part_count: int, device, name="weights", check: bool = True):
    """Weights and part ids as device arrays; with ``check``, both validated now (else the caller
    validates them on the device, see :func:`_raise_bad_segments`)."""
    if not isinstance(part_count, (int, np.integer)) or part_count < 0:
        raise KernelError(f"part_count must be a non-negative int, got {part_count!r}")
    w = to_warp(weights, name, dtype=wp.float32, shape=(N,), device=device)
    ids = to_warp(part_ids, "part_ids", dtype=wp.int32, shape=(N,), device=device)
    if check:
        check_index_range(ids, 0, part_count, "part_ids")
        check_nonnegative(w, name)
    return w, ids


def _checks_on_device(device) -> bool:
    """Whether the pooling forward validates ids and weights inside its segment pass (GPUs: a host
    check there costs a synchronisation each) rather than before it (the CPU, where it is free)."""
    return bool(device.is_cuda)


def _raise_bad_segments(bad: wp.array, part_count: int) -> None:
    """Raise KernelError if the segment pass counted bad part ids or weights (``bad`` = [ids, weights])."""
    ids, weights = (int(v) for v in bad.numpy())
    if ids:
        raise out_of_range("part_ids", 0, part_count, f"{ids} entries outside")
    if weights:
        raise KernelError("weights must be finite and non-negative")


def _chunk_for(N: int, other_threads: int, device, lo: int, hi: int, cpu_chunk: int | None = None) -> int:
    """Samples per thread so that ``other_threads`` × ceil(N / chunk) threads fill a GPU (~256k).

    On the CPU, where launches run serially, ``cpu_chunk`` (default: all samples in one loop); the
    kernels that walk feature columns take short chunks there so the rows stay in cache.
    """
    if device.is_cpu:
        return max(cpu_chunk or N, 1)
    chunks = max(1, 262144 // max(other_threads, 1))
    return int(min(hi, max(lo, -(-N // chunks))))


def _rows_per_thread(device) -> int:
    """Feature rows per thread in the dot-product kernels: 4 on the CPU (register blocking for one
    scalar core), 1 on a GPU (more threads in flight, query loads are broadcasts there)."""
    return 4 if device.is_cpu else 1


SEGMENT_CHUNK_CUDA = 16
"""Samples per thread of the segment reductions on a GPU: the fastest of 4–128 timed side by side on
an H200 (``benchmarks/bench_pool_forms.py``, N = 1M, Q = 8, K = 32): both segment kernels 0.139 ms
with sorted part ids and 0.432 ms with shuffled ones, against 0.355 / 0.600 ms at 31 (the chunk
that made 256k threads) and 0.141 / 0.504 ms at 8."""


def _launch_shape(N: int, device) -> tuple[int, int, int]:
    """(chunk, chunk_count, replicas) of the segment reductions over N samples (each query a row of threads)."""
    chunk = max(1, N) if device.is_cpu else SEGMENT_CHUNK_CUDA
    # replicas spread the flush atomics of unsorted part ids over more addresses on a GPU
    replicas = 1 if device.is_cpu else 32
    return chunk, max(1, -(-N // chunk)), replicas


@dataclass
class _PoolState:
    """Device buffers of one pooling forward pass, kept by the torch bridge for the backward."""

    features: wp.array
    """(N, Dp) float32 / float16 feature rows, D zero padded to Dp = 4·ceil(D/4)."""
    queries: _QueryLayouts
    weights: wp.array
    part_ids: wp.array
    logits: wp.array
    seg_max: wp.array
    seg_sum: wp.array
    pooled: wp.array
    query_count: int
    feature_dim: int
    device: Any
    plan: _Plan


def _launch_logits(rows, queries: _QueryLayouts, logits, plan: _Plan, inv_tau: float, device) -> None:
    """logits (Qp, N) = T Fᵀ · inv_tau through the plan's kernel."""
    N = rows.shape[0]
    if plan.logits == "tiles":
        _tiles.launch_logits(rows, queries.rows(), inv_tau, logits, TILE_SHAPE, device)
    elif plan.logits == "lanes":
        _tiles.launch_logits_lanes(_as_vec4(rows), queries.blocks(), inv_tau, logits, LANE_SHAPE, device)
    else:
        if _rows_per_thread(device) == 4:
            kernel, threads, operand = _pool_logits_rows4_kernel, -(-N // 4), queries.columns()
        else:
            kernel, threads, operand = _pool_logits_kernel, N, queries.blocks()
        wp.launch(
            kernel,
            dim=(queries.count // QUERY_BLOCK, threads),
            inputs=[_as_vec4(rows), operand, inv_tau],
            outputs=[logits],
            device=device,
        )


def _pool_forward(queries, features, weights, part_ids, part_count: int, tau: float, device) -> _PoolState:
    if not (isinstance(tau, (float, int)) and np.isfinite(tau) and tau > 0):
        raise KernelError(f"tau must be a positive finite number, got {tau!r}")
    rows, N, D = _feature_rows(features, device)
    plan = _plan(device)
    qpad, Q = _query_rows(queries, D)
    layouts = _QueryLayouts(qpad, device)
    empty = Q == 0 or part_count == 0 or N == 0
    # on a GPU the segment pass validates the ids and weights on the device, so the one read-back of
    # its counts comes after every launch instead of two host synchronisations before the first
    fused = _checks_on_device(device) and not empty
    if not fused:
        w, ids = _segments(weights, part_ids, N, part_count, device)
    Qp, K = layouts.count, part_count
    logits = output_array((Qp, N), float, device)
    if not empty:
        # the big product first: a GPU reads the features while the host sets up the rest
        _launch_logits(rows, layouts, logits, plan, 1.0 / float(tau), device)
    if fused:
        w, ids = _segments(weights, part_ids, N, part_count, device, check=False)
    seg_max = wp.full((max(Q, 1), K), value=-np.inf, dtype=float, device=device)
    seg_sum = wp.zeros((max(Q, 1), K), dtype=float, device=device)
    pooled = wp.full((Q, K), value=-np.inf, dtype=float, device=device)
    state = _PoolState(rows, layouts, w, ids, logits, seg_max, seg_sum, pooled, Q, D, device, plan)
    if empty:
        return state
    chunk, chunks, replicas = _launch_shape(N, device)
    max_rep = wp.full((replicas, Q, K), value=-np.inf, dtype=float, device=device)
    exclusive = int(replicas >= chunks)
    bad = wp.zeros(2, dtype=wp.int32, device=device)
    wp.launch(
        _segment_max_kernel,
        dim=(Q, chunks),
        inputs=[logits, w, ids, chunk, exclusive],
        outputs=[max_rep, bad],
        device=device,
    )
    wp.launch(_reduce_max_replicas_kernel, dim=(Q, K), inputs=[max_rep], outputs=[seg_max], device=device)
    sum_rep = wp.zeros((replicas, Q, K), dtype=float, device=device)
    area_rep = wp.zeros((replicas, K), dtype=float, device=device)
    wp.launch(
        _segment_expsum_kernel,
        dim=(Q, chunks),
        inputs=[logits, w, ids, seg_max, chunk, exclusive],
        outputs=[sum_rep, area_rep],
        device=device,
    )
    wp.launch(
        _pool_finalize_kernel,
        dim=(Q, K),
        inputs=[seg_max, sum_rep, area_rep, float(tau)],
        outputs=[seg_sum, pooled],
        device=device,
    )
    if fused:
        _raise_bad_segments(bad, K)
    return state


def _pool_backward(state: _PoolState, grad_pooled: wp.array, need_queries: bool, need_features: bool):
    """Gradients w.r.t. the queries and the features, as zero-padded float32 torch tensors of shape
    (Qp, Dp) and (N, Dp) (None where not needed); the torch bridge slices them to (Q, D) and (N, D).

    Hand-written: the forward's carried sums would give a wrong automatic adjoint.
    """
    import torch

    dev = state.device
    tdev = wp.device_to_torch(dev)
    Q = state.query_count
    N, Dp = state.features.shape
    Qp = state.logits.shape[0]
    grad_dots = output_array((N, Qp), float, dev, zero=True)
    if Q and N and state.seg_max.shape[1]:
        wp.launch(
            _pool_grad_dots_kernel,
            dim=(N, Q),
            inputs=[state.logits, state.weights, state.part_ids, state.seg_max, state.seg_sum, grad_pooled],
            outputs=[grad_dots],
            device=dev,
        )
    gq = gf = None
    if need_queries:
        gq = torch.zeros((Qp, Dp), dtype=torch.float32, device=tdev)
    if need_features:
        # torch owns the buffer (its caching allocator; NumPy's huge-page one on the CPU, see
        # output_array), and the kernels write every row
        if dev.is_cpu:
            gf = torch.from_numpy(output_array((N, Dp), float, dev, zero=not Q).numpy())
        else:
            gf = (torch.empty if Q else torch.zeros)((N, Dp), dtype=torch.float32, device=tdev)
    if Q and N:
        if need_queries and need_features and state.plan.grad_both:
            _grad_both(state, grad_dots, gq, gf)
        else:
            if need_queries:
                _grad_queries(state, grad_dots, gq)
            if need_features:
                _grad_features(state, grad_dots, gf)
    return gq, gf


def _grad_both(state: _PoolState, grad_dots: wp.array, out_queries, out_features) -> None:
    """Both gradients in one pass per 8 queries (:func:`_pool_grad_both_kernel`): out_queries (Qp, Dp)
    += grad_dotsᵀ F and out_features (N, Dp) = grad_dots T."""
    dev = state.device
    N, Dp = state.features.shape
    blocks = state.queries.blocks()
    G, D4 = blocks.shape
    chunk = _chunk_for(N, D4, dev, 64, 4096, cpu_chunk=64)
    grad_blocks = wp.zeros((G, D4), dtype=wp.mat44, device=dev)
    grad_features = wp.from_torch(out_features.view(N, D4, 4), dtype=wp.vec4)
    for pair in range(G // 2):
        wp.launch(
            _pool_grad_both_kernel,
            dim=(-(-N // chunk), D4),
            inputs=[_as_vec4(state.features), grad_dots.reshape((N, G, 4)).view(wp.vec4), blocks, pair, int(pair > 0),
                    chunk],
            outputs=[grad_blocks, grad_features],
            device=dev,
        )  # fmt: skip
    _blocks_into_rows(grad_blocks, out_queries)


def _blocks_into_rows(blocks: wp.array, out) -> None:
    """Copy (Qp/4, Dp/4) 4×4 query blocks (block [g, c]: queries 4g..4g+3 × components 4c..4c+3)
    into the (Qp, Dp) torch tensor ``out``."""
    out.copy_(wp.to_torch(blocks).transpose(1, 2).reshape(out.shape))


def _grad_queries(state: _PoolState, grad_dots: wp.array, out) -> None:
    """out (Qp, Dp) += grad_dotsᵀ F: grad t_q = Σ_x g_qx f_x."""
    dev = state.device
    if state.plan.grad_queries:
        _tiles.launch_grad_queries(state.features, grad_dots, wp.from_torch(out), TILE_SHAPE, dev)
        return
    N, Dp = state.features.shape
    G, D4 = state.queries.blocks().shape
    chunk = _chunk_for(N, G // 2 * D4, dev, 64, 4096, cpu_chunk=64)
    blocks = wp.zeros((G, D4), dtype=wp.mat44, device=dev)
    wp.launch(
        _pool_grad_queries_kernel,
        dim=(G // 2, -(-N // chunk), D4),
        inputs=[_as_vec4(state.features), grad_dots.reshape((N, G, 4)).view(wp.vec4), chunk],
        outputs=[blocks],
        device=dev,
    )
    _blocks_into_rows(blocks, out)


def _grad_features(state: _PoolState, grad_dots: wp.array, out) -> None:
    """out (N, Dp) = grad_dots T: grad f_x = Σ_q g_qx t_q."""
    dev = state.device
    if state.plan.grad_features:
        _tiles.launch_grad_features(grad_dots, state.queries.rows(), wp.from_torch(out), TILE_SHAPE, dev)
        return
    N, Dp = out.shape
    G, D4 = state.queries.count // 4, Dp // 4
    if _rows_per_thread(dev) == 4:
        width, vec = (8, _vec8) if Dp % 8 == 0 else (4, wp.vec4)
        wp.launch(
            _pool_grad_features_rows4_kernel,
            dim=-(-N // 4),
            inputs=[state.queries.row_vectors(width), grad_dots.reshape((N, G // 2, 8)).view(_vec8)],
            outputs=[wp.from_torch(out.view(N, Dp // width, width), dtype=vec)],
            device=dev,
        )
    else:
        wp.launch(
            _pool_grad_features_columns_kernel,
            dim=(-(-N // 4), D4),
            inputs=[state.queries.blocks(), grad_dots.reshape((N, G, 4)).view(wp.vec4)],
            outputs=[wp.from_torch(out.view(N, D4, 4), dtype=wp.vec4)],
            device=dev,
        )


def pool_logsumexp(
    queries,
    features,
    weights,
    part_ids,
    part_count: int,
    *,
    tau: float = DEFAULT_GROUNDING.tau_f,
    device=None,
    return_warp: bool = False,
):
    """Dense LSE pooling of every query over every part (Eq. semantic_score's dense term).

    Args:
        queries: (Q, D) query embeddings t (float32; other float dtypes are cast).
        features: (N, D) per-sample features f_x, float32 or float16 storage (kept as stored; the
            arithmetic is float32).
        weights: (N,) non-negative area weights a_x.
        part_ids: (N,) int32 part of every sample, in [0, part_count); need not be sorted.
        part_count: K.
        tau: temperature τ (default τ_f of :data:`artlang_warp.config.DEFAULT_GROUNDING`).
        device: Warp device; numpy inputs are copied there, Warp arrays must live there.
        return_warp: return a (Q, K) Warp array on ``device`` instead of numpy.

    Returns:
        (Q, K) float32 τ·log[(1/A_k) Σ_{x∈k} a_x exp(⟨t, f_x⟩/τ)]; −inf for parts with no sample of
        positive weight. For gradients use :func:`artlang_warp.kernels.pool_logsumexp_torch`.
    """
    dev = resolve_device(device)
    state = _pool_forward(queries, features, weights, part_ids, part_count, tau, dev)
    return state.pooled if return_warp else state.pooled.numpy()


def part_prototypes(features, weights, part_ids, part_count: int, *, visibility=None, device=None, return_warp=False):
    """Area- and visibility-weighted, L2-normalised part prototypes (Eq. part_prototype).

    Args:
        features: (N, D) float32 or float16 per-sample features.
        weights: (N,) non-negative area weights a_x.
        part_ids: (N,) int32 in [0, part_count).
        part_count: K.
        visibility: (N,) visibility weights v_x ≥ 0 (e.g. the fraction of views that see x), or None.
        device: Warp device.
        return_warp: return a (K, D) Warp array instead of numpy.

    Returns:
        (K, D) float32 rows p_k = normalize(Σ_{x∈k} a_x v_x f_x); a zero row for parts with no
        sample of positive weight.
    """
    dev = resolve_device(device)
    rows, N, D = _feature_rows(features, dev)
    feats = _as_vec4(rows)
    w, ids = _segments(weights, part_ids, N, part_count, dev)
    if visibility is None:
        vis = wp.full(N, value=1.0, dtype=float, device=dev)
    else:
        vis = _segments(visibility, part_ids, N, part_count, dev, name="visibility")[0]
    K, D4 = part_count, feats.shape[1]
    sums = wp.zeros((K, D4), dtype=wp.vec4, device=dev)
    out = wp.zeros((K, D4), dtype=wp.vec4, device=dev)
    if N and K:
        chunk = _chunk_for(N, D4, dev, 32, 1024, cpu_chunk=64)
        wp.launch(
            _prototype_sums_kernel,
            dim=(-(-N // chunk), D4),
            inputs=[feats, w, vis, ids, chunk],
            outputs=[sums],
            device=dev,
        )
        wp.launch(_normalize_rows_kernel, dim=K, inputs=[sums], outputs=[out], device=dev)
    if return_warp:
        flat = out.view(float).reshape((K, 4 * D4))
        return flat if D == 4 * D4 else wp.clone(flat[:, :D])
    return np.ascontiguousarray(out.numpy().reshape(K, 4 * D4)[:, :D])
