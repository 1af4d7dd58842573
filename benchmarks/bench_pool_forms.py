"""Kernel forms of the pooling logits L = F Tᵀ / τ (Eq. semantic_score's dense term), side by side in one run.

    python benchmarks/bench_pool_forms.py --device cuda:0 [--quick] [--out benchmarks/out/pool_forms_cuda0.json]

Sizes: N = 1M samples, D = 512, Q = 8 queries (``--quick``: N = 20,000). The logits product reads the
N × D feature matrix once and writes Q × N logits; it is most of the forward pass's traffic. Each row is
the median of synchronised launches into a preallocated logits buffer; GB/s counts the features read
and the logits written. Rows:

* the read roofline: torch's ``features.sum()`` over the same matrix, and torch's product
  ``features @ queries.T`` (cuBLAS, TF32 off);
* the logits kernels: one thread per row (as shipped), the lane kernel
  (:func:`artlang_warp.kernels.pooling_tiles.lane_logits_kernel`, the CUDA default) in its forms
  (the lanes' sums through a shared tile, the default, or by register shuffles; wide or streaming
  loads) and at other extents; with ``--slow-forms`` also the forms measured slower before (each compiles for a while):
  one thread per row loading four vec4 per step, the tile-matmul kernel at the shipped tile shape,
  and a staged kernel (rows staged through shared memory, one column of padding; defined here, not
  shipped), CUDA only;
* float16 feature storage through the same kernels;
* the query gradient Gᵀ F by its kernels: one thread per (query block, column) (shipped), and with
  ``--slow-forms`` the tile kernel;
* the feature gradient G T by its CUDA kernels: the tile kernel and the column kernel (wide loads
  and stores, four rows per thread); both gradients in one pass at several chunk lengths;
* with ``--segment-sweep``, the whole forward at N = 1M under several chunk lengths and replica
  counts of the segment reductions (sorted and shuffled part ids), CUDA only;
* the whole ``pool_logsumexp`` forward at N = 4,096 (the wrapper's cost beyond the kernels) with and
  without its input checks; with ``--profile``, the host profiles of that call and of the full-size
  forward and forward + backward.

Every kernel's logits are checked against torch's product. Writes JSON with the rows and the device's name.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))
os.environ.setdefault("WARP_CACHE_PATH", str(ROOT / ".cache" / "warp"))

STAGED_SHAPES = [(128, 2, 32), (128, 1, 32), (128, 2, 16), (256, 2, 16)]
"""(block_dim, rows per thread, columns) of the staged kernel rows."""


def _lane_shapes(label: str):
    """The lane kernel's forms timed: the shipped default (the lanes' sums added through a shared
    tile), the shuffle sum alone and with streaming loads, and the shuffle sum at other extents
    (float32)."""
    from artlang_warp.kernels.pooling_tiles import LaneShape

    forms = [LaneShape(64, 8, lane_sum="spread"), LaneShape(64, 8, lane_sum="shuffle"),
             LaneShape(64, 8, lane_sum="shuffle", stream_loads=True)]  # fmt: skip
    if label == "f32":
        forms += [LaneShape(b, lanes, rows=r, lane_sum="shuffle")
                  for b, lanes, r in ((128, 8, 4), (256, 8, 4), (32, 8, 4), (64, 8, 8), (64, 16, 4), (64, 4, 4),
                                      (64, 8, 2))]  # fmt: skip
    return forms


def _lane_label(shape) -> str:
    loads = ("streaming wide loads" if shape.stream_loads else "wide loads") if shape.wide_loads else "4-byte loads"
    return f"lanes {shape.block_dim}×{shape.lanes}, {shape.rows} rows, {loads}, {shape.lane_sum} sum"


def _staged_kernel(block_dim: int, rows_per_thread: int, columns: int):
    """Logits with the feature rows staged through shared memory: a block loads a (rows × columns)
    tile of F together (coalesced), then each thread multiplies its own rows of the tile with the 8
    queries, one column at a time (the queries a broadcast load per warp). The tile is one column
    wider than used, so row r's column c sits in bank (r + c) mod 32 and a warp's reads do not
    conflict. CUDA only (on the CPU a block is one thread)."""
    import warp as wp

    B, RPT, TD = block_dim, rows_per_thread, columns
    TR, TW = B * RPT, TD + 1
    vec8 = wp.types.vector(length=8, dtype=wp.float32)

    @wp.kernel(module="unique")
    def pool_logits_staged(
        features: wp.array2d(dtype=Any),
        query_columns: wp.array2d(dtype=vec8),
        inv_tau: float,
        column_tiles: int,
        logits_out: wp.array2d(dtype=float),
    ):
        qb, rb, lane = wp.tid()
        N = features.shape[0]
        last = features.shape[1] - 1
        row0 = rb * TR
        a0 = vec8(0.0)
        a1 = vec8(0.0)
        for ct in range(column_tiles):
            f = wp.tile_load(features, shape=(TR, TW), offset=(row0, ct * TD), storage="shared")
            for j in range(wp.static(TD)):
                w = query_columns[qb, wp.min(ct * TD + j, last)]
                a0 += float(wp.tile_extract(f, lane, j)) * w
                if wp.static(RPT > 1):
                    a1 += float(wp.tile_extract(f, lane + B, j)) * w
        for s in range(wp.static(RPT)):
            n = row0 + lane + s * B
            if n < N:
                acc = a0
                if wp.static(s == 1):
                    acc = a1
                for j in range(wp.static(8)):
                    logits_out[8 * qb + j, n] = acc[j] * inv_tau

    return pool_logits_staged


def _rows_unrolled_kernel():
    """One thread per row, four vec4 columns (64 bytes) loaded per step before their products."""
    import warp as wp

    @wp.kernel(module="unique")
    def pool_logits_rows_unrolled(
        features: wp.array2d(dtype=wp.vec4),
        query_blocks: wp.array2d(dtype=wp.mat44),
        inv_tau: float,
        logits_out: wp.array2d(dtype=float),
    ):
        qb, n = wp.tid()
        ga = 2 * qb
        acc_a = wp.vec4(0.0)
        acc_b = wp.vec4(0.0)
        for c4 in range(features.shape[1] // 4):
            c = 4 * c4
            f0 = features[n, c]
            f1 = features[n, c + 1]
            f2 = features[n, c + 2]
            f3 = features[n, c + 3]
            acc_a += query_blocks[ga, c] * f0 + query_blocks[ga, c + 1] * f1
            acc_a += query_blocks[ga, c + 2] * f2 + query_blocks[ga, c + 3] * f3
            acc_b += query_blocks[ga + 1, c] * f0 + query_blocks[ga + 1, c + 1] * f1
            acc_b += query_blocks[ga + 1, c + 2] * f2 + query_blocks[ga + 1, c + 3] * f3
        for j in range(wp.static(4)):
            logits_out[4 * ga + j, n] = acc_a[j] * inv_tau
            logits_out[4 * ga + 4 + j, n] = acc_b[j] * inv_tau

    return pool_logits_rows_unrolled


def _grad_query_rows(add, timed, pooling, tiles, feats, queries, dev, g, with_tiles: bool):
    """The query gradient Gᵀ F (reads the features once more) by its kernels, float32 features."""
    import torch
    import warp as wp

    N, D = feats.shape
    Qp = 8 * -(-queries.shape[0] // 8)
    grad = torch.rand(N, Qp, generator=g).to(feats.device) / N
    ref = grad.T @ feats
    rows_w, grad_w = wp.from_torch(feats), wp.from_torch(grad)
    G, D4 = Qp // 4, D // 4
    chunk = pooling._chunk_for(N, G // 2 * D4, dev, 64, 4096, cpu_chunk=64)
    blocks = wp.zeros((G, D4), dtype=wp.mat44, device=dev)
    gdots = grad_w.reshape((N, G, 4)).view(wp.vec4)
    moved = N * D * 4 + N * Qp * 4

    def by(kernel):
        blocks.zero_()
        wp.launch(kernel, dim=(G // 2, -(-N // chunk), D4), inputs=[pooling._as_vec4(rows_w), gdots, chunk],
                  outputs=[blocks], device=dev)  # fmt: skip

    def diff() -> float:
        got = wp.to_torch(blocks).transpose(1, 2).reshape(Qp, D)
        return float((got - ref).abs().max())

    add("f32 grad queries: one thread per (block, column)", timed(lambda: by(pooling._pool_grad_queries_kernel)),
        moved, diff())
    _grad_feature_rows(add, timed, pooling, tiles, N, D, Qp, queries, grad, grad_w, dev, rows_w, ref)
    if not with_tiles:
        return
    out = wp.zeros((Qp, D), dtype=float, device=dev)

    def tiled():
        out.zero_()
        tiles.launch_grad_queries(rows_w, grad_w, out, pooling.TILE_SHAPE, dev)

    add("f32 grad queries: tile kernel", timed(tiled), moved, float((wp.to_torch(out) - ref).abs().max()))


def _grad_feature_rows(add, timed, pooling, tiles, N, D, Qp, queries, grad, grad_w, dev, rows_w, ref_queries):
    """The feature gradient G T (writes an N × D float32 matrix) by its CUDA kernels: the tile kernel
    and the column kernel (wide loads and stores, four rows per thread)."""
    import torch
    import warp as wp

    if dev.is_cpu:
        return
    qpad, _ = pooling._query_rows(queries, D)
    layouts = pooling._QueryLayouts(qpad, dev)
    ref = grad @ qpad
    out = torch.empty(N, D, device=grad.device)
    out_w = wp.from_torch(out)
    moved = N * D * 4 + N * Qp * 4
    G, D4 = Qp // 4, D // 4

    def diff() -> float:
        return float((out - ref).abs().max())

    shape = pooling.TILE_SHAPE
    tiled = lambda: tiles.launch_grad_features(grad_w, layouts.rows(), out_w, shape, dev)  # noqa: E731
    add(f"f32 grad features: tile kernel {shape.rows}×{shape.columns}, {shape.block_dim} threads", timed(tiled),
        moved, diff())
    columns = lambda: wp.launch(pooling._pool_grad_features_columns_kernel, dim=(-(-N // 4), D4),  # noqa: E731
                                inputs=[layouts.blocks(), grad_w.reshape((N, G, 4)).view(wp.vec4)],
                                outputs=[out_w.reshape((N, D4, 4)).view(wp.vec4)], device=dev)
    add("f32 grad features: column kernel, 4 rows per thread, wide loads and stores", timed(columns), moved, diff())
    _grad_both_rows(add, timed, pooling, layouts, rows_w, grad_w, dev, ref, ref_queries, out)


BOTH_CHUNKS = [None, 128, 256, 1024, 2048]
"""Rows per thread of the both-gradients kernel rows (None: the shipped choice)."""


def _grad_both_rows(add, timed, pooling, layouts, rows_w, grad_w, dev, ref_features, ref_queries, out):
    """Both gradients in one pass (:func:`pooling._pool_grad_both_kernel`, the CUDA default when both
    are needed) at several chunk lengths; GB/s counts the features read, their gradient written and
    the softmax weights read; the difference shown is the larger of the two gradients'."""
    import warp as wp

    (N, D), Qp = rows_w.shape, ref_queries.shape[0]
    G, D4 = Qp // 4, D // 4
    blocks, features = layouts.blocks(), pooling._as_vec4(rows_w)
    grad_blocks = wp.zeros((G, D4), dtype=wp.mat44, device=dev)
    grad_dots = grad_w.reshape((N, G, 4)).view(wp.vec4)
    grad_features = wp.from_torch(out.view(N, D4, 4), dtype=wp.vec4)
    moved = 2 * N * D * 4 + N * Qp * 4

    def diff() -> float:
        got_q = wp.to_torch(grad_blocks).transpose(1, 2).reshape(Qp, D)
        return max(float((out - ref_features).abs().max()), float((got_q - ref_queries).abs().max()))

    for chunk in BOTH_CHUNKS:
        rows = chunk or pooling._chunk_for(N, D4, dev, 64, 4096)

        def both(rows=rows):
            grad_blocks.zero_()
            for pair in range(G // 2):
                wp.launch(pooling._pool_grad_both_kernel, dim=(-(-N // rows), D4),
                          inputs=[features, grad_dots, blocks, pair, int(pair > 0), rows],
                          outputs=[grad_blocks, grad_features], device=dev)  # fmt: skip

        label = f"{rows} rows per thread" + (" (shipped)" if chunk is None else "")
        add(f"f32 grad queries + features in one pass, {label}", timed(both), moved, diff())


def parse_args(argv=None):
    from forms import form_args

    p = form_args(__doc__, "pool_forms")
    p.add_argument("--profile", action="store_true",
                   help="print the host profiles of the small forward and the full-size forward and forward + backward")
    p.add_argument("--slow-forms", action="store_true",
                   help="also time the forms measured slower before (tile matmuls, staged, unrolled rows)")
    p.add_argument("--segment-sweep", action="store_true", help="also time the segment-chunk sweep (CUDA)")
    return p.parse_args(argv)


SEGMENT_SHAPES = [(8, 32), (None, None), (32, 32), (16, 128), (16, 512), (32, 512), (64, 512)]
"""(samples per thread, replicas) of the segment reductions for the sweep rows (None: the shipped choice)."""


def _segment_sweep(bench, add, pool_logsumexp, pooling, feats, queries, tau, g):
    """The whole forward at N = 1M, K = 32 under several segment-reduction chunks, sorted and shuffled
    part ids; each row notes the two segment kernels' device time."""
    import torch
    import warp as wp

    N, K = feats.shape[0], 32
    weights = torch.rand(N, generator=g).to(bench.tdev) + 0.1
    ids = torch.sort(torch.randint(0, K, (N,), generator=g))[0].int().to(bench.tdev)
    perm = torch.randperm(N, generator=g).to(bench.tdev)
    cases = {"sorted": (feats, weights, ids), "shuffled": (feats[perm].contiguous(), weights[perm], ids[perm])}
    shipped = pooling._launch_shape
    for order, tensors in cases.items():
        args = [wp.from_torch(x) for x in (queries, *tensors)]
        call = lambda a=args: pool_logsumexp(*a, K, tau=tau, device=bench.dev, return_warp=True)  # noqa: E731
        ref = wp.to_torch(call()).clone()
        for chunk, replicas in SEGMENT_SHAPES:
            if chunk is not None:
                pooling._launch_shape = lambda n, dev, c=chunk, r=replicas: (c, -(-n // c), r)
            try:
                used, _, copies = shipped(N, bench.dev) if chunk is None else (chunk, 0, replicas)
                label = f"chunk {used}, {copies} replicas" + (" (shipped)" if chunk is None else "")
                kernels = bench.kernel_times(call)["kernels_ms"]
                seg = sum(v for k, v in kernels.items() if "segment" in k)
                diff = float((wp.to_torch(call()) - ref).abs().max())
                add(f"fwd f32, {order} ids, segment {label}; segment kernels {seg:.3f} ms", bench.time(call),
                    N * feats.shape[1] * 4, diff)  # fmt: skip
            finally:
                pooling._launch_shape = shipped


def _host_profiles(bench, small_call, feats, queries, tau, g) -> None:
    """Print the host profile (cProfile, by own time) of the small forward, the whole forward and the
    forward + backward at full size: where a call's time beyond its kernels goes (the time spent
    waiting for the device shows under the read-back that synchronises)."""
    import cProfile
    import pstats

    import torch

    from artlang_warp.kernels import pool_logsumexp_torch

    N, K = feats.shape[0], 32
    weights = torch.rand(N, generator=g).to(bench.tdev) + 0.1
    ids = torch.sort(torch.randint(0, K, (N,), generator=g))[0].int().to(bench.tdev)

    def forward():
        pool_logsumexp_torch(queries, feats, weights, ids, K, tau=tau)

    def forward_backward():
        qq, ff = queries.clone().requires_grad_(), feats.detach().requires_grad_()
        pool_logsumexp_torch(qq, ff, weights, ids, K, tau=tau).sum().backward()

    for label, fn, calls in (("forward, N = 4096", small_call, 50), (f"forward, N = {N}", forward, 20),
                             (f"forward + backward, N = {N}", forward_backward, 20)):  # fmt: skip
        fn()
        bench.sync()
        profile = cProfile.Profile()
        profile.runcall(lambda f=fn, n=calls: [f() for _ in range(n)] and bench.sync())
        print(f"--- host profile: {label}, {calls} calls", flush=True)
        pstats.Stats(profile).sort_stats("tottime").print_stats(14)


def main(argv=None) -> int:
    args = parse_args(argv)
    import torch
    import warp as wp

    from artlang_warp.kernels import pool_logsumexp, pooling
    from artlang_warp.kernels import pooling_tiles as tiles
    from bench_kernels import Bench
    from forms import FormRows

    wp.config.quiet = True
    bench = Bench(args.device, args.repeats)
    dev, timed = bench.dev, bench.time
    torch.backends.cuda.matmul.allow_tf32 = False
    N, D, Q, tau = (20_000 if args.quick else 1_000_000), 512, 8, 0.1
    g = torch.Generator(device="cpu").manual_seed(0)
    feats32 = torch.nn.functional.normalize(torch.randn(N, D, generator=g), dim=1).to(bench.tdev)
    queries = torch.nn.functional.normalize(torch.randn(Q, D, generator=g), dim=1).to(bench.tdev)
    table = FormRows()
    add = table.add

    for feats, label in ((feats32, "f32"), (feats32.half(), "f16")):
        moved = N * D * feats.element_size() + Q * N * 4
        ref = (feats.float() @ queries.T).T / tau
        read = N * D * feats.element_size()
        add(f"{label} read roofline: torch features.sum()", timed(lambda f=feats: f.sum()), read)
        add(f"{label} torch features @ queries.T", timed(lambda f=feats: f @ queries.to(f.dtype).T), moved)
        rows_w = wp.from_torch(feats)
        qpad, _ = pooling._query_rows(queries, D)
        layouts = pooling._QueryLayouts(qpad, dev)
        blocks, qrows, qcols = layouts.blocks(), layouts.rows(), layouts.columns()
        logits = wp.empty((qpad.shape[0], N), dtype=float, device=dev)

        def diff() -> float:
            return float((wp.to_torch(logits)[:Q] - ref).abs().max())

        simt = lambda: wp.launch(pooling._pool_logits_kernel, dim=(qpad.shape[0] // 8, N),  # noqa: E731
                                 inputs=[pooling._as_vec4(rows_w), blocks, 1.0 / tau], outputs=[logits], device=dev)
        add(f"{label} logits: one thread per row", timed(simt), moved, diff())
        if label == "f32" and args.slow_forms:
            unrolled = _rows_unrolled_kernel()
            add("f32 logits: one thread per row, 4 vec4 per step", timed(lambda: wp.launch(
                unrolled, dim=(qpad.shape[0] // 8, N), inputs=[pooling._as_vec4(rows_w), blocks, 1.0 / tau],
                outputs=[logits], device=dev)), moved, diff())  # fmt: skip
        shape = pooling.TILE_SHAPE
        if args.slow_forms:
            add(f"{label} logits: tile matmul {shape.rows}×{shape.columns}, {shape.block_dim} threads",
                timed(lambda: tiles.launch_logits(rows_w, qrows, 1.0 / tau, logits, shape, dev)), moved, diff())
        features_v4 = pooling._as_vec4(rows_w)
        for lane_shape in [tiles.LaneShape(1, 1)] if dev.is_cpu else _lane_shapes(label):

            def lanes_call(s=lane_shape):
                tiles.launch_logits_lanes(features_v4, blocks, 1.0 / tau, logits, s, dev)

            add(f"{label} logits: {_lane_label(lane_shape)}", timed(lanes_call), moved, diff())
        # CUDA only: on the CPU a block is one thread
        for block, per_thread, columns in STAGED_SHAPES if args.slow_forms and not dev.is_cpu else []:

            def staged_call(k=_staged_kernel(block, per_thread, columns), b=block, r=block * per_thread, c=columns):
                wp.launch_tiled(k, dim=(qcols.shape[0], -(-N // r)), inputs=[rows_w, qcols, 1.0 / tau, -(-D // c)],
                                outputs=[logits], block_dim=b, device=dev)  # fmt: skip

            add(f"{label} logits: staged {block} threads × {per_thread} rows, {columns} columns", timed(staged_call),
                moved, diff())  # fmt: skip

    _grad_query_rows(add, timed, pooling, tiles, feats32, queries, dev, g, args.slow_forms)
    if args.segment_sweep and not dev.is_cpu:
        _segment_sweep(bench, add, pool_logsumexp, pooling, feats32, queries, tau, g)

    small = 4096
    fs, ws = feats32[:small].contiguous(), torch.rand(small, generator=g).to(bench.tdev) + 0.1
    ids = torch.sort(torch.randint(0, 32, (small,), generator=g))[0].int().to(bench.tdev)
    args_small = [wp.from_torch(x) for x in (queries, fs, ws, ids)]
    call = lambda: pool_logsumexp(*args_small, 32, tau=tau, device=dev, return_warp=True)  # noqa: E731
    add(f"pool_logsumexp fwd, N = {small} (wrapper + launches)", timed(call), small * D * 4)
    if args.profile:
        _host_profiles(bench, call, feats32, queries, tau, g)
    checks = pooling.check_index_range, pooling.check_nonnegative, pooling._checks_on_device
    try:
        pooling.check_index_range = lambda *a, **k: None
        pooling.check_nonnegative = lambda *a, **k: None
        pooling._checks_on_device = lambda device: False
        add(f"pool_logsumexp fwd, N = {small}, input checks off", timed(call), small * D * 4)
    finally:
        pooling.check_index_range, pooling.check_nonnegative, pooling._checks_on_device = checks

    table.write(dev, args.out, "pool_forms", N=N, D=D, Q=Q, repeats=args.repeats)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
