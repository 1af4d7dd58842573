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
import functools
from dataclasses import dataclass

import warp as wp

__all__ = ["TileShape", "DEFAULT_TILE_SHAPE", "tile_kernels"]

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
