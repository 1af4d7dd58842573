"""Block-cooperative (tile) kernels of the dense pooling's matrix products, the CUDA path.

The dense term of Eq. semantic_score needs the logits L = F Tᵀ / τ (N samples × Q queries) and, for
its gradient, ∂/∂T = Gᵀ F and ∂/∂F = G T with G the (N, Q) softmax weights. All three are tall-skinny
matrix products whose cost is reading (or writing) the N × D feature matrix once. One thread per
sample row, as the CPU kernels in :mod:`artlang_warp.kernels.pooling` do, makes neighbouring GPU
threads load addresses a whole row apart (2 KB at D = 512), so the loads do not coalesce and the
kernel is bound by latency, not bandwidth. Here a block of threads instead loads a (rows × columns)
tile of F together — consecutive threads, consecutive addresses — into shared memory and multiplies
it with the matching query tile (``wp.tile_matmul``, cuBLASDx where Warp has it):

* logits:      block (query block, row tile)      L[q, n] = Σ_d T[q, d] F[n, d] / τ
* grad queries: block (query block, column tile, row range) Σ_n G[n, q] F[n, d], one atomic add of
  an (8 × column) tile per block
* grad features: block (row tile, column tile)     Σ_q G[n, q] T[q, d], written once

Tile shapes are compile-time constants, so the kernels come from a factory keyed by
(:class:`TileShape`, feature dtype). They run on the CPU too (a block is one thread there), which
is how the test suite checks them on machines without a GPU.
"""


# no `from __future__ import annotations`: Warp evaluates the kernel annotations, which name
# closure variables of the factory
import dataclasses
import functools
from dataclasses import dataclass

import warp as wp

from artlang_warp.kernels import lane_sums, wide_loads

__all__ = ["TileShape", "DEFAULT_TILE_SHAPE", "tile_kernels", "LaneShape", "DEFAULT_LANE_SHAPE", "lane_logits_kernel"]

QUERIES_PER_TILE = 8
"""Queries per tile; the query dimension is zero padded to a multiple of this."""


@dataclass(frozen=True)
class TileShape:
    """Tile extents of the pooling products (compile-time constants of their kernels)."""

    rows: int = 64
    """Feature rows (samples) per tile."""
    columns: int = 64
    """Feature columns per tile; D need not be a multiple (loads past D read zero)."""
    block_dim: int = 128
    """Threads per block."""
    row_tiles_per_block: int = 16
    """Row tiles that one block of the query-gradient kernel accumulates before its atomic add."""


DEFAULT_TILE_SHAPE = TileShape()


@dataclass(frozen=True)
class TileKernels:
    logits: wp.Kernel
    grad_queries: wp.Kernel
    grad_features: wp.Kernel
    shape: TileShape


@functools.cache
def tile_kernels(shape: TileShape, feature_dtype) -> TileKernels:
    """The three tile kernels for ``shape`` and float32 / float16 feature storage (built once)."""
    TR, TD, QB = shape.rows, shape.columns, QUERIES_PER_TILE

    @wp.kernel(module="unique")
    def pool_logits_tiled(
        # inputs
        features: wp.array2d(dtype=feature_dtype),
        queries: wp.array2d(dtype=float),
        inv_tau: float,
        column_tiles: int,
        # outputs
        logits_out: wp.array2d(dtype=float),
    ):
        qb, rb = wp.tid()
        acc = wp.tile_zeros(shape=(TR, QB), dtype=float)
        for c in range(column_tiles):
            f = wp.tile_load(features, shape=(TR, TD), offset=(rb * TR, c * TD), storage="shared")
            t = wp.tile_load(queries, shape=(QB, TD), offset=(qb * QB, c * TD), storage="shared")
            wp.tile_matmul(f, wp.tile_transpose(t), acc, alpha=inv_tau)
        wp.tile_store(logits_out, wp.tile_transpose(acc), offset=(qb * QB, rb * TR))

    @wp.kernel(module="unique")
    def pool_grad_queries_tiled(
        # inputs
        features: wp.array2d(dtype=feature_dtype),
        grad_dots: wp.array2d(dtype=float),
        row_tiles: int,
        # outputs
        grad_queries_out: wp.array2d(dtype=float),
    ):
        qb, c, sb = wp.tid()
        acc = wp.tile_zeros(shape=(QB, TD), dtype=float)
        for r in range(row_tiles):
            row0 = (sb * row_tiles + r) * TR
            f = wp.tile_load(features, shape=(TR, TD), offset=(row0, c * TD), storage="shared")
            g = wp.tile_load(grad_dots, shape=(TR, QB), offset=(row0, qb * QB), storage="shared")
            wp.tile_matmul(wp.tile_transpose(g), f, acc)
        wp.tile_atomic_add(grad_queries_out, acc, offset=(qb * QB, c * TD))

    @wp.kernel(module="unique")
    def pool_grad_features_tiled(
        # inputs
        grad_dots: wp.array2d(dtype=float),
        queries: wp.array2d(dtype=float),
        query_tiles: int,
        # outputs
        grad_features_out: wp.array2d(dtype=float),
    ):
        rb, c = wp.tid()
        acc = wp.tile_zeros(shape=(TR, TD), dtype=float)
        for qb in range(query_tiles):
            g = wp.tile_load(grad_dots, shape=(TR, QB), offset=(rb * TR, qb * QB), storage="shared")
            t = wp.tile_load(queries, shape=(QB, TD), offset=(qb * QB, c * TD), storage="shared")
            wp.tile_matmul(g, t, acc)
        wp.tile_store(grad_features_out, acc, offset=(rb * TR, c * TD))

    return TileKernels(pool_logits_tiled, pool_grad_queries_tiled, pool_grad_features_tiled, shape)


@dataclass(frozen=True)
class LaneShape:
    """Extents and forms of the lane logits kernel (compile-time constants of it)."""

    block_dim: int = 64
    """Threads per block."""
    lanes: int = 8
    """Threads sharing each feature row; a block multiplies rows · block_dim / lanes rows."""
    rows: int = 4
    """Feature rows per thread: every load of the queries' components serves this many rows."""
    lane_sum: str = "spread"
    """How the lanes' partial sums are added: "shuffle" (register shuffles inside each warp,
    :mod:`artlang_warp.kernels.lane_sums`; CUDA only, the CPU uses "spread"; needs ``lanes`` a
    power of two dividing 32 and ``block_dim`` whole warps), "spread" (a (rows, 8, slots, lanes)
    shared-memory float tile, every thread adding some of the outputs) or "slot" (a (slots, lanes)
    tile of (rows × 8) matrices, which one thread per slot adds while the others wait)."""
    wide_loads: bool = True
    """Load features and query blocks with one 16-byte (float16: 8-byte) load per vec4
    (:mod:`artlang_warp.kernels.wide_loads`; the arrays must be aligned), else four 4-byte ones."""
    stream_loads: bool = False
    """With ``wide_loads``, load the features as streaming data (``__ldcs``: evict first, so they do
    not push the query blocks out of the caches)."""

    def on(self, device) -> "LaneShape":
        """This shape as it runs on ``device``: the CPU, which has no shuffles, adds by "spread"."""
        if self.lane_sum == "shuffle" and device.is_cpu:
            return dataclasses.replace(self, lane_sum="spread")
        return self


DEFAULT_LANE_SHAPE = LaneShape(lane_sum="spread")
"""The fastest of the forms timed (``benchmarks/bench_pool_forms.py``, float32 logits at N = 1M,
D = 512, Q = 8): 0.74 ms on an H200 (0.82 on an H100), against 1.08–1.17 ms for 4-byte loads and the
slot sum, 0.97 with wide loads alone, 0.88 with the spread sum alone, 0.77–0.79 at 8 rows per thread,
0.88–0.93 at 4 lanes and 1.16 at 128 threads × 2 rows; cuBLAS's product takes 0.92–1.06 ms."""


@functools.cache
def lane_logits_kernel(shape: LaneShape, feature_dtype) -> wp.Kernel:
    """Logits L[q, n] = Σ_d T[q, d] F[n, d] / τ with ``lanes`` threads splitting each row of F.

    Lane j of a row multiplies the row's vec4 columns j, j + lanes, j + 2·lanes, …, so the lanes of
    a row read consecutive 16-byte words (8 lanes: one 128-byte line per row and load) where one
    thread per row would read addresses a whole row apart. Each thread does this for ``rows`` rows
    (rows slot, slot + S, slot + 2S, … of the block, S = block_dim / lanes), so every load of the
    8 queries' components (two 4×4 blocks) serves that many rows. The lanes' partial sums, a
    rows × 8 matrix per thread, are then added across the lanes of each row (``shape.lane_sum``:
    register shuffles, a tile reduction spread over every thread of the block, or one thread per
    slot), and the lanes write the rows' logits. ``feature_dtype`` is the vec4 or vec4h feature
    storage.
    """
    B, L, R = shape.block_dim, shape.lanes, shape.rows
    if B % L:
        raise ValueError(f"block_dim {B} must be a multiple of lanes {L}")
    if shape.lane_sum not in ("shuffle", "spread", "slot"):
        raise ValueError(f"lane_sum must be 'shuffle', 'spread' or 'slot', got {shape.lane_sum!r}")
    S, P = B // L, R * QUERIES_PER_TILE
    SUM = shape.lane_sum
    if SUM == "shuffle" and (not lane_sums.lane_count_ok(L) or B % 32 or P % L):
        raise ValueError(f"a shuffle sum needs lanes dividing 32 and rows · 8, and whole warps: got {shape}")
    WIDE = bool(shape.wide_loads)
    if feature_dtype == wp.vec4:
        load_row = wide_loads.load_vec4_stream if shape.stream_loads else wide_loads.load_vec4
    else:
        load_row = wide_loads.load_vec4h_stream if shape.stream_loads else wide_loads.load_vec4h
    acc_t = wp.types.matrix(shape=(R, 4), dtype=wp.float32)
    part_t = wp.types.matrix(shape=(R, QUERIES_PER_TILE), dtype=wp.float32)
    flat_t = wp.types.vector(length=P, dtype=wp.float32)
    scatter = lane_sums.reduce_scatter(flat_t, L) if SUM == "shuffle" else None
    KEPT = P // L  # entries each lane holds after the shuffle sum

    @wp.func
    def lane_step(
        features: wp.array2d(dtype=feature_dtype),
        query_blocks: wp.array2d(dtype=wp.mat44),
        ga: int,
        n0: int,
        c: int,
        acc_a: acc_t,
        acc_b: acc_t,
    ):
        last = features.shape[0] - 1
        if wp.static(WIDE):
            qa = wide_loads.load_mat44(query_blocks, ga, c)
            qc = wide_loads.load_mat44(query_blocks, ga + 1, c)
        else:
            qa = query_blocks[ga, c]
            qc = query_blocks[ga + 1, c]
        for r in range(wp.static(R)):
            # rows past the end repeat the last one (their sums are not written)
            n = wp.min(n0 + r * S, last)
            f = wp.vec4(0.0)
            if wp.static(WIDE):
                f = wp.vec4(load_row(features, n, c))
            else:
                f = wp.vec4(features[n, c])
            acc_a[r] = acc_a[r] + qa * f
            acc_b[r] = acc_b[r] + qc * f
        return acc_a, acc_b

    # the block size is fixed here (the tile reductions' shapes depend on it), and the shuffle sum's
    # static loops over rows · 8 entries unrolled
    @wp.kernel(module="unique", module_options={"block_dim": B, "max_unroll": max(16, P)}, enable_backward=False)
    def pool_logits_lanes(
        # inputs
        features: wp.array2d(dtype=feature_dtype),
        query_blocks: wp.array2d(dtype=wp.mat44),
        inv_tau: float,
        # outputs
        logits_out: wp.array2d(dtype=float),
    ):
        qb, rb, lane = wp.tid()
        slot = lane // L
        first = lane - slot * L
        N = features.shape[0]
        n0 = rb * R * S + slot
        ga = 2 * qb
        acc_a = acc_t(0.0)
        acc_b = acc_t(0.0)
        for c in range(first, features.shape[1], L):
            acc_a, acc_b = lane_step(features, query_blocks, ga, n0, c, acc_a, acc_b)
        if wp.static(SUM == "shuffle"):
            v = flat_t(0.0)
            for r in range(wp.static(R)):
                for j in range(wp.static(4)):
                    v[r * QUERIES_PER_TILE + j] = acc_a[r, j]
                    v[r * QUERIES_PER_TILE + 4 + j] = acc_b[r, j]
            v = wp.static(scatter)(v, first)
            # lane `first` now holds entries p = KEPT·first + i of the flattened (rows, 8) sums
            for i in range(wp.static(KEPT)):
                p = KEPT * first + i
                n = n0 + (p // QUERIES_PER_TILE) * S
                if n < N:
                    logits_out[QUERIES_PER_TILE * qb + p % QUERIES_PER_TILE, n] = v[i] * inv_tau
        else:
            partial = part_t(0.0)
            for r in range(wp.static(R)):
                for j in range(wp.static(4)):
                    partial[r, j] = acc_a[r, j]
                    partial[r, j + 4] = acc_b[r, j]
            if wp.static(SUM == "spread"):
                sums = wp.tile_sum(wp.tile_reshape(wp.tile(partial), shape=(R, QUERIES_PER_TILE, S, L)), axis=3)
                for s in range(first, R, L):
                    n = n0 + s * S
                    if n < N:
                        for j in range(wp.static(QUERIES_PER_TILE)):
                            logits_out[QUERIES_PER_TILE * qb + j, n] = wp.tile_extract(sums, s, j, slot) * inv_tau
            else:
                sums = wp.tile_sum(wp.tile_reshape(wp.tile(partial, preserve_type=True), shape=(S, L)), axis=1)
                total = wp.tile_extract(sums, slot)
                for s in range(first, R, L):
                    n = n0 + s * S
                    if n < N:
                        for j in range(wp.static(QUERIES_PER_TILE)):
                            logits_out[QUERIES_PER_TILE * qb + j, n] = total[s, j] * inv_tau

    return pool_logits_lanes


def launch_logits_lanes(features, query_blocks, inv_tau: float, logits_out, shape: LaneShape, device):
    """logits_out (Qp, N) = queries (as (Qp/4, Dp/4) 4×4 blocks) · features ((N, Dp/4) vec4 / vec4h)ᵀ · inv_tau.

    On the CPU the lanes of a block exist only with ``wp.config.enable_cpu_blocks`` (else a block is
    one thread and the kernel would skip columns), so the CPU path does not launch it otherwise.
    """
    if device.is_cpu and shape.block_dim > 1 and not wp.config.enable_cpu_blocks:
        raise ValueError("the lane logits kernel needs wp.config.enable_cpu_blocks on the CPU")
    if shape.wide_loads:
        features, query_blocks = wide_loads.aligned(features), wide_loads.aligned(query_blocks)
    shape = shape.on(device)
    kernel = lane_logits_kernel(shape, features.dtype)
    rows_per_block = shape.rows * (shape.block_dim // shape.lanes)
    wp.launch_tiled(
        kernel,
        dim=(query_blocks.shape[0] // 2, _tiles(features.shape[0], rows_per_block)),
        inputs=[features, query_blocks, float(inv_tau)],
        outputs=[logits_out],
        block_dim=shape.block_dim,
        device=device,
    )


def _tiles(n: int, size: int) -> int:
    return max(1, -(-n // size))


def launch_logits(features: wp.array, queries: wp.array, inv_tau: float, logits_out: wp.array, shape: TileShape, device):
    """logits_out (Qp, N) = queries (Qp, Dp) · features (N, Dp)ᵀ · inv_tau."""
    k = tile_kernels(shape, features.dtype)
    N, Dp = features.shape
    wp.launch_tiled(
        k.logits,
        dim=(queries.shape[0] // QUERIES_PER_TILE, _tiles(N, shape.rows)),
        inputs=[features, queries, float(inv_tau), _tiles(Dp, shape.columns)],
        outputs=[logits_out],
        block_dim=shape.block_dim,
        device=device,
    )


def launch_grad_queries(features: wp.array, grad_dots: wp.array, grad_out: wp.array, shape: TileShape, device):
    """grad_out (Qp, Dp) += grad_dots (N, Qp)ᵀ · features (N, Dp); ``grad_out`` must start at zero."""
    k = tile_kernels(shape, features.dtype)
    N, Dp = features.shape
    row_tiles = _tiles(N, shape.rows)
    per_block = min(shape.row_tiles_per_block, row_tiles)
    wp.launch_tiled(
        k.grad_queries,
        dim=(grad_dots.shape[1] // QUERIES_PER_TILE, _tiles(Dp, shape.columns), _tiles(row_tiles, per_block)),
        inputs=[features, grad_dots, per_block],
        outputs=[grad_out],
        block_dim=shape.block_dim,
        device=device,
    )


def launch_grad_features(grad_dots: wp.array, queries: wp.array, grad_out: wp.array, shape: TileShape, device):
    """grad_out (N, Dp) = grad_dots (N, Qp) · queries (Qp, Dp)."""
    k = tile_kernels(shape, wp.float32)
    N, Dp = grad_out.shape
    wp.launch_tiled(
        k.grad_features,
        dim=(_tiles(N, shape.rows), _tiles(Dp, shape.columns)),
        inputs=[grad_dots, queries, queries.shape[0] // QUERIES_PER_TILE],
        outputs=[grad_out],
        block_dim=shape.block_dim,
        device=device,
    )
