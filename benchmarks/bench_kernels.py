"""Benchmark of the three Warp kernels against the best torch implementation of the same function.

    python benchmarks/bench_kernels.py --device cpu [--quick] [--out benchmarks/out/kernels_cpu.json]
    python benchmarks/bench_kernels.py --device cuda:0

Measures, in one run: the machine's ceilings (a large device copy, counting bytes read + written,
and a large float32 matmul), then for each kernel the median wall time of the Warp path and of the
torch path on device-resident inputs (``wp.synchronize_device`` / ``torch.cuda.synchronize`` around
every timed call), the ratio torch/warp, and the achieved GB/s (the fewest bytes the function must
move: every input read once, every output written once) and GFLOP/s beside the ceilings. Prints a
Markdown table and writes it as JSON (and .md) under ``--out``. Sizes: the issue's, unless ``--quick``.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("WARP_CACHE_PATH", str(ROOT / ".cache" / "warp"))

import numpy as np


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cpu", help="cpu or cuda:0")
    p.add_argument("--quick", action="store_true", help="smaller sizes and fewer repeats (smoke test)")
    p.add_argument("--out", default=None, help="JSON path (default benchmarks/out/kernels_<device>.json)")
    p.add_argument("--repeats", type=int, default=None, help="timed repeats per measurement")
    p.add_argument("--only", default="ceilings,pooling,skinning,raster,distill", help="comma-separated sections")
    p.add_argument("--tile-sweep", action="store_true", help="on CUDA, also time the pooling under several tile shapes")
    return p.parse_args(argv)


class Bench:
    def __init__(self, device: str, repeats: int):
        import torch
        import warp as wp

        from artlang_warp.kernels import resolve_device

        self.wp, self.torch = wp, torch
        self.dev = resolve_device(device)
        self.tdev = torch.device("cpu" if self.dev.is_cpu else str(self.dev))
        self.repeats = repeats
        self.tile_sweep = False
        self.rows: list[dict] = []
        self.ceilings: dict = {}
        self.extra: dict = {}

    def sync(self):
        self.wp.synchronize_device(self.dev)
        if self.tdev.type == "cuda":
            self.torch.cuda.synchronize(self.tdev)

    def time(self, fn, repeats=None, warmup=1) -> float:
        """Median seconds of ``fn()`` over ``repeats`` synchronised calls, after ``warmup`` calls."""
        for _ in range(warmup):
            fn()
        self.sync()
        ts = []
        for _ in range(repeats or self.repeats):
            self.sync()
            t0 = time.perf_counter()
            fn()
            self.sync()
            ts.append(time.perf_counter() - t0)
        return statistics.median(ts)

    def kernel_times(self, fn) -> dict | None:
        """Device time per Warp kernel (ms, summed by name) over one synchronised call of ``fn``;
        None on the CPU, where Warp records no activity."""
        if self.dev.is_cpu:
            return None
        wp = self.wp
        self.sync()
        wp.timing_begin(cuda_filter=wp.TIMING_KERNEL | wp.TIMING_MEMCPY | wp.TIMING_MEMSET)
        fn()
        self.sync()
        per: dict[str, float] = {}
        for r in wp.timing_end():
            name = r.name.removeprefix("forward kernel ")
            per[name] = per.get(name, 0.0) + r.elapsed
        return {"total_ms": sum(per.values()), "kernels_ms": dict(sorted(per.items(), key=lambda kv: -kv[1]))}

    def torch_threads(self, n):
        torch = self.torch

        class _Threads:
            def __enter__(s):
                s.old = torch.get_num_threads()
                torch.set_num_threads(n)

            def __exit__(s, *exc):
                torch.set_num_threads(s.old)

        return _Threads()

    def add(self, name, size, warp_s, torch_s, *, bytes_=None, flops=None, torch_1t_s=None, note="", check=None,
            kernels=None):
        torch_default_s = torch_s
        if torch_1t_s is not None:
            # the best torch: on a small shared CPU one thread can beat the default thread count
            torch_s = min(torch_s, torch_1t_s)
        row = {
            "kernel": name,
            "size": size,
            "warp_ms": warp_s * 1e3 if warp_s is not None else None,
            "torch_ms": torch_s * 1e3 if torch_s is not None else None,
            "torch_over_warp": (torch_s / warp_s) if (warp_s and torch_s) else None,
            "warp_GBps": bytes_ / warp_s / 1e9 if (bytes_ and warp_s) else None,
            "warp_GFLOPps": flops / warp_s / 1e9 if (flops and warp_s) else None,
            "torch_GBps": bytes_ / torch_s / 1e9 if (bytes_ and torch_s) else None,
            "bytes": bytes_,
            "flops": flops,
            "note": note,
            "max_abs_diff": check,
        }
        if kernels:
            # Warp device time alone (no host work, allocation or validation): what bounds the kernels
            row["warp_kernels_ms"] = kernels["total_ms"]
            row["warp_kernels"] = kernels["kernels_ms"]
            if bytes_:
                row["warp_kernels_GBps"] = bytes_ / (kernels["total_ms"] * 1e-3) / 1e9
        if torch_1t_s is not None:
            row["torch_1thread_ms"] = torch_1t_s * 1e3
            row["torch_default_threads_ms"] = torch_default_s * 1e3
        if row["warp_GBps"] and self.ceilings.get("copy_GBps"):
            row["warp_pct_copy"] = 100 * row["warp_GBps"] / self.ceilings["copy_GBps"]
            if row.get("warp_kernels_GBps"):
                row["warp_kernels_pct_copy"] = 100 * row["warp_kernels_GBps"] / self.ceilings["copy_GBps"]
        if row["warp_GFLOPps"] and self.ceilings.get("matmul_GFLOPps"):
            row["warp_pct_matmul"] = 100 * row["warp_GFLOPps"] / self.ceilings["matmul_GFLOPps"]
        self.rows.append(row)
        print(_row_line(row), flush=True)
        return row


# ---- ceilings -------------------------------------------------------------------------------------


def bench_ceilings(b: Bench, quick: bool):
    torch = b.torch
    cpu = b.tdev.type == "cpu"
    n = (64 if quick else 256) * 2**20 if cpu else (256 if quick else 1024) * 2**20  # floats
    src = torch.rand(n, device=b.tdev)
    dst = torch.empty_like(src)
    t = b.time(lambda: dst.copy_(src), repeats=max(5, b.repeats))
    b.ceilings["copy_GBps"] = 2 * src.numel() * 4 / t / 1e9
    b.ceilings["copy_bytes"] = 2 * src.numel() * 4
    m = (1024 if quick else 2048) if cpu else 8192
    if not cpu:
        torch.backends.cuda.matmul.allow_tf32 = False  # the kernels run plain float32 FMA
    a = torch.randn(m, m, device=b.tdev)
    c = torch.randn(m, m, device=b.tdev)
    t = b.time(lambda: a @ c, repeats=max(5, b.repeats))
    b.ceilings["matmul_GFLOPps"] = 2 * m**3 / t / 1e9
    b.ceilings["matmul_size"] = m
    if cpu:
        with b.torch_threads(1):
            b.ceilings["copy_1thread_GBps"] = 2 * src.numel() * 4 / b.time(lambda: dst.copy_(src)) / 1e9
            b.ceilings["matmul_1thread_GFLOPps"] = 2 * m**3 / b.time(lambda: a @ c) / 1e9
        b.ceilings["torch_threads"] = torch.get_num_threads()
    if b.tdev.type == "cuda":
        torch.backends.cuda.matmul.allow_tf32 = True
        b.ceilings["matmul_tf32_GFLOPps"] = 2 * m**3 / b.time(lambda: a @ c, repeats=max(5, b.repeats)) / 1e9
        torch.backends.cuda.matmul.allow_tf32 = False
    print("ceilings:", json.dumps({k: round(v, 1) if isinstance(v, float) else v for k, v in b.ceilings.items()}))


# ---- pooling --------------------------------------------------------------------------------------


def bench_pooling(b: Bench, quick: bool):
    torch = b.torch
    from artlang_warp.kernels.reference import segment_logsumexp_torch

    N, D, Q, K, tau = (200_000 if quick else 1_000_000), 512, 8, 32, 0.1
    g = torch.Generator(device="cpu").manual_seed(0)
    feats = torch.nn.functional.normalize(torch.randn(N, D, generator=g), dim=1).to(b.tdev)
    queries = torch.nn.functional.normalize(torch.randn(Q, D, generator=g), dim=1).to(b.tdev)
    weights = torch.rand(N, generator=g).to(b.tdev) + 0.1
    # samples stored part by part (sorted ids), as the field stores them; a shuffled run follows
    ids = torch.sort(torch.randint(0, K, (N,), generator=g))[0].int().to(b.tdev)

    def torch_pool(q, f, w, i):
        logits = (f @ q.to(f.dtype).T).float() / tau  # cuBLAS / MKL (float16 tensor cores for half)
        return segment_logsumexp_torch(logits, w, i, K, tau=tau)

    for dtype, label in ((torch.float32, "f32"), (torch.float16, "f16")):
        _bench_pool_dtype(b, feats.to(dtype).contiguous(), queries, weights, ids, K, tau, label, torch_pool, g)


def _bench_pool_dtype(b: Bench, f, queries, weights, ids, K, tau, label, torch_pool, g):
    torch, wp = b.torch, b.wp
    from artlang_warp.kernels import pool_logsumexp, pool_logsumexp_torch

    (N, D), Q = f.shape, queries.shape[0]
    fw, qw, ww, iw = (wp.from_torch(x) for x in (f, queries, weights, ids))
    ref = torch_pool(queries, f, weights, ids)
    out = wp.to_torch(pool_logsumexp(qw, fw, ww, iw, K, tau=tau, device=b.dev, return_warp=True))
    diff = float((out - ref).abs().max())
    warp_fwd = lambda: pool_logsumexp(qw, fw, ww, iw, K, tau=tau, device=b.dev, return_warp=True)  # noqa: E731
    tw = b.time(warp_fwd)
    tt = b.time(lambda: torch_pool(queries, f, weights, ids))
    t1 = None
    if b.tdev.type == "cpu":
        with b.torch_threads(1):
            t1 = b.time(lambda: torch_pool(queries, f, weights, ids))
    nbytes = N * D * f.element_size() + N * 8 + Q * D * 4 + Q * K * 4
    size = f"N={N} D={D} Q={Q} K={K}"
    b.add(f"pool_logsumexp fwd {label}", size, tw, tt, bytes_=nbytes, flops=2 * N * D * Q, torch_1t_s=t1, check=diff,
          kernels=b.kernel_times(warp_fwd))  # fmt: skip
    if not b.dev.is_cpu:
        for settings, other in _other_pooling_paths():
            with settings:
                # the product kernels of the other plans (all tiles / one thread per row), side by side
                b.add(f"pool_logsumexp fwd {label}, {other}", size, b.time(warp_fwd), tt, bytes_=nbytes,
                      flops=2 * N * D * Q, kernels=b.kernel_times(warp_fwd))  # fmt: skip
    if label != "f32":
        return
    perm = torch.randperm(N, generator=g).to(b.tdev)
    fs, ws, is_ = f[perm].contiguous(), weights[perm].contiguous(), ids[perm].contiguous()
    fsw, wsw, isw = (wp.from_torch(x) for x in (fs, ws, is_))
    warp_shuffled = lambda: pool_logsumexp(qw, fsw, wsw, isw, K, tau=tau, device=b.dev, return_warp=True)  # noqa: E731
    tw_s = b.time(warp_shuffled)
    tt_s = b.time(lambda: torch_pool(queries, fs, ws, is_))
    t1_s = None
    if b.tdev.type == "cpu":
        with b.torch_threads(1):
            t1_s = b.time(lambda: torch_pool(queries, fs, ws, is_))
    b.add("pool_logsumexp fwd f32, shuffled ids", size, tw_s, tt_s, bytes_=nbytes, flops=2 * N * D * Q, torch_1t_s=t1_s,
          kernels=b.kernel_times(warp_shuffled))  # fmt: skip

    # forward + backward w.r.t. queries and features through the torch bridges
    def warp_fb():
        qq = queries.clone().requires_grad_()
        ff = f.detach().requires_grad_()
        pool_logsumexp_torch(qq, ff, weights, ids, K, tau=tau).sum().backward()

    def torch_fb():
        qq = queries.clone().requires_grad_()
        ff = f.detach().requires_grad_()
        torch_pool(qq, ff, weights, ids).sum().backward()

    twb, ttb = b.time(warp_fb), b.time(torch_fb)
    t1b = None
    if b.tdev.type == "cpu":
        with b.torch_threads(1):
            t1b = b.time(torch_fb)
    fb_bytes = 3 * N * D * 4 + 2 * N * 8
    b.add("pool_logsumexp fwd+bwd f32 (grad q, f)", size, twb, ttb, bytes_=fb_bytes,
          flops=6 * N * D * Q, torch_1t_s=t1b, kernels=b.kernel_times(warp_fb))  # fmt: skip
    if not b.dev.is_cpu:
        for settings, other in _other_pooling_paths():
            with settings:
                b.add(f"pool_logsumexp fwd+bwd f32, {other}", size, b.time(warp_fb), ttb, bytes_=fb_bytes,
                      flops=6 * N * D * Q, kernels=b.kernel_times(warp_fb))  # fmt: skip
        if b.tile_sweep:
            _tile_sweep(b, warp_fwd, warp_fb, size, nbytes, fb_bytes, ttb, tt)


@contextlib.contextmanager
def _pooling_settings(**values):
    """Set module settings of ``artlang_warp.kernels.pooling`` (TILED, TILE_SHAPE) for a block."""
    from artlang_warp.kernels import pooling

    old = {k: getattr(pooling, k) for k in values}
    for k, v in values.items():
        setattr(pooling, k, v)
    try:
        yield
    finally:
        for k, v in old.items():
            setattr(pooling, k, v)


def _other_pooling_paths():
    """The pooling plans beside the default one (``pooling.TILED`` None: per product), as (settings,
    row label): every product one thread per row, every product a tile kernel, and the default plan
    with the lane kernel's shuffle sum and both gradients in one pass (the forms a GPU run decides on)."""
    from dataclasses import replace

    from artlang_warp.kernels import pooling

    shuffle = replace(pooling.LANE_SHAPE, lane_sum="shuffle")
    one_pass = lambda dev: replace(pooling._default_plan(bool(dev.is_cuda)), grad_both=True)  # noqa: E731
    return [(_pooling_settings(TILED=False), "one thread per row"), (_pooling_settings(TILED=True), "tile kernels"),
            (_pooling_settings(LANE_SHAPE=shuffle, _plan=one_pass), "shuffle lane sum, gradients in one pass")]


def _tile_sweep(b: Bench, warp_fwd, warp_fb, size, nbytes, fb_bytes, tt_fwd, tt_fb):
    """Forward and forward+backward under a few tile shapes (each compiles its own kernels)."""
    from artlang_warp.kernels.pooling_tiles import TileShape

    shapes = [TileShape(64, 64, 256), TileShape(128, 32, 128), TileShape(32, 128, 128), TileShape(128, 64, 256)]
    for shape in shapes:
        with _pooling_settings(TILED=True, TILE_SHAPE=shape):
            tag = f"tiles {shape.rows}×{shape.columns}, {shape.block_dim} threads"
            b.add(f"pool_logsumexp fwd f32, {tag}", size, b.time(warp_fwd), tt_fwd, bytes_=nbytes,
                  kernels=b.kernel_times(warp_fwd))  # fmt: skip
            b.add(f"pool_logsumexp fwd+bwd f32, {tag}", size, b.time(warp_fb), tt_fb, bytes_=fb_bytes,
                  kernels=b.kernel_times(warp_fb))  # fmt: skip


# ---- skinning -------------------------------------------------------------------------------------


def _random_chain(rng, K, B):
    parents = np.array([-1] + [int(rng.integers(0, k)) for k in range(1, K)], dtype=np.int32)
    twists = np.zeros((K, 6), np.float32)
    for k in range(1, K):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        if k % 3 == 1:
            twists[k] = np.r_[axis, 0, 0, 0]  # prismatic
        elif k % 3 == 2:
            twists[k] = np.r_[-np.cross(axis, rng.uniform(-0.3, 0.3, 3)), axis]  # revolute
    J0 = np.tile(np.eye(4, dtype=np.float32), (K, 1, 1))
    J0[:, :3, 3] = rng.uniform(-0.2, 0.2, (K, 3))
    q0 = np.zeros(K, np.float32)
    q = rng.uniform(-1, 1, (B, K)).astype(np.float32)
    return parents, twists, J0, q0, q


def bench_skinning(b: Bench, quick: bool):
    torch, wp = b.torch, b.wp
    from artlang_warp.kernels import skin
    from artlang_warp.kernels.reference import skin_torch

    B, V, K = (128 if quick else 1024), 100_000, 32
    rng = np.random.default_rng(0)
    parents, twists, J0, q0, q = _random_chain(rng, K, B)
    verts = rng.uniform(-0.5, 0.5, (V, 3)).astype(np.float32)
    normals = rng.normal(size=(V, 3)).astype(np.float32)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    ids = np.sort(rng.integers(0, K, V)).astype(np.int32)  # mesh stored part by part
    d = b.dev
    qw = wp.array(q, device=d)
    vw, nw, iw = wp.array(verts, dtype=wp.vec3, device=d), wp.array(normals, dtype=wp.vec3, device=d), wp.array(ids, device=d)
    tt_args = [torch.tensor(a, device=b.tdev) for a in (parents, twists, J0, q0, q, verts, ids, normals)]

    def run_warp():
        return skin(parents, twists, J0, q0, qw, vw, iw, nw, device=d, return_warp=True)

    res = run_warp()
    _T_t, v_t, _n_t = skin_torch(*tt_args)
    diff = float((wp.to_torch(res.vertices) - v_t).abs().max())
    tw = b.time(run_warp)
    tt = b.time(lambda: skin_torch(*tt_args))
    t1 = None
    if b.tdev.type == "cpu":
        with b.torch_threads(1):
            t1 = b.time(lambda: skin_torch(*tt_args))
    nbytes = 2 * B * V * 12 + V * 28 + B * K * (4 + 64) + K * (4 + 24 + 64 + 4)
    size = f"B={B} V={V} K={K}"
    b.add("skin (vertices+normals)", size, tw, tt, bytes_=nbytes, flops=B * V * 36, torch_1t_s=t1, check=diff,
          kernels=b.kernel_times(run_warp))  # fmt: skip
    # the batch-actuation loop: chain arrays on the device and outputs reused (skin(..., out=))
    chain = [wp.array(a, device=d) for a in (parents, twists, J0, q0)]

    def run_warp_into():
        return skin(*chain, qw, vw, iw, nw, device=d, out=res)

    b.add("skin (vertices+normals), device chain, out= buffers", size, b.time(run_warp_into), tt, bytes_=nbytes,
          flops=B * V * 36, kernels=b.kernel_times(run_warp_into))  # fmt: skip


# ---- rasterization ----------------------------------------------------------------------------------


def uv_sphere(n_lat: int, n_lon: int, radius: float, center) -> tuple[np.ndarray, np.ndarray]:
    th = np.linspace(0, np.pi, n_lat + 1)
    ph = np.linspace(0, 2 * np.pi, n_lon, endpoint=False)
    T, P = np.meshgrid(th, ph, indexing="ij")
    v = np.stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)], -1).reshape(-1, 3) * radius + center
    i, j = np.meshgrid(np.arange(n_lat), np.arange(n_lon), indexing="ij")
    a = i * n_lon + j
    bb = i * n_lon + (j + 1) % n_lon
    c, dd = a + n_lon, bb + n_lon
    f = np.concatenate([np.stack([a, c, bb], -1).reshape(-1, 3), np.stack([bb, c, dd], -1).reshape(-1, 3)])
    return v.astype(np.float32), f.astype(np.int32)


def two_sphere_asset(faces_total: int):
    """Two overlapping UV spheres (parts 0 and 1) with about ``faces_total`` triangles in all."""
    n = round(np.sqrt(faces_total / 4 / 2))
    v0, f0 = uv_sphere(n, 2 * n, 0.5, (0.0, 0.0, 0.0))
    v1, f1 = uv_sphere(n, 2 * n, 0.35, (0.3, -0.35, 0.2))
    v = np.concatenate([v0, v1])
    f = np.concatenate([f0, f1 + len(v0)]).astype(np.int32)
    parts = np.r_[np.zeros(len(f0)), np.ones(len(f1))].astype(np.int32)
    return v, f, parts


def bench_raster(b: Bench, quick: bool):
    torch, wp = b.torch, b.wp
    from artlang_warp.kernels import Camera, rasterize, render_features
    from artlang_warp.kernels.reference import (
        rasterize_torch,
        render_features_reference,
    )

    size, F_target, D = (256 if quick else 512), (50_000 if quick else 200_000), 64
    v, f, parts = two_sphere_asset(F_target)
    F = len(f)
    cam = Camera.look_at((1.6, -1.2, 0.9), (0.05, -0.1, 0.05), (0, 0, 1), fov_deg=40, width=size, height=size)
    d = b.dev
    vw, fw, pw = wp.array(v, dtype=wp.vec3, device=d), wp.array(f, dtype=wp.vec3i, device=d), wp.array(parts, device=d)
    vt, ft, pt = (torch.tensor(a, device=b.tdev) for a in (v, f, parts))
    rng = np.random.default_rng(0)
    feats = rng.normal(size=(len(v), D)).astype(np.float32)

    res = rasterize(vw, fw, cam, face_part_ids=pw, device=d)
    _depth_t, face_t, _part_t, _bary_t, _cov_t = rasterize_torch(vt, ft, cam, face_part_ids=pt)
    mismatch = float((face_t.cpu().numpy() != res.face_id).mean())
    coverage = float(res.coverage.mean())
    tw = b.time(lambda: rasterize(vw, fw, cam, face_part_ids=pw, device=d))
    tt = b.time(lambda: rasterize_torch(vt, ft, cam, face_part_ids=pt))
    t1 = None
    if b.tdev.type == "cpu":
        with b.torch_threads(1):
            t1 = b.time(lambda: rasterize_torch(vt, ft, cam, face_part_ids=pt))
    b.add("rasterize (visibility)", f"{size}x{size} F={F}", tw, tt, torch_1t_s=t1,
          note=f"coverage {coverage:.0%}, face-id mismatch vs torch {mismatch:.2%}")  # fmt: skip

    # features: forward, and forward + backward (Warp through wp.Tape, torch through autograd)
    fwv = wp.array(feats, device=d, requires_grad=True)
    face_id_t = torch.tensor(res.face_id, device=b.tdev)
    bary_tt = torch.tensor(res.bary, device=b.tdev)
    ftt = torch.tensor(f, device=b.tdev)
    feats_t = torch.tensor(feats, device=b.tdev, requires_grad=True)
    G = wp.array(rng.normal(size=(size, size, D)).astype(np.float32), device=d)
    Gt = wp.to_torch(G)

    def warp_fwd():
        return render_features(res, fw, fwv, device=d)

    def warp_fwd_bwd():
        tape = wp.Tape()
        with tape:
            out = render_features(res, fw, fwv, device=d)
        tape.backward(grads={out: G})
        tape.zero()

    def torch_fwd():
        with torch.no_grad():
            return render_features_reference(face_id_t, bary_tt, ftt, feats_t)

    def torch_fwd_bwd():
        out = render_features_reference(face_id_t, bary_tt, ftt, feats_t)
        out.backward(Gt)
        feats_t.grad = None

    diff = float((wp.to_torch(warp_fwd()) - torch_fwd()).abs().max())
    P = size * size
    fbytes = P * D * 4 + len(v) * D * 4 + P * 16
    tw, tt = b.time(warp_fwd), b.time(torch_fwd)
    t1 = None
    if b.tdev.type == "cpu":
        with b.torch_threads(1):
            t1 = b.time(torch_fwd)
    b.add("render_features fwd", f"{size}x{size} D={D}", tw, tt, bytes_=fbytes, flops=P * D * 8, torch_1t_s=t1, check=diff)
    tw, tt = b.time(warp_fwd_bwd), b.time(torch_fwd_bwd)
    t1 = None
    if b.tdev.type == "cpu":
        with b.torch_threads(1):
            t1 = b.time(torch_fwd_bwd)
    b.add("render_features fwd+bwd", f"{size}x{size} D={D}", tw, tt, bytes_=3 * fbytes, flops=P * D * 24, torch_1t_s=t1)


def bench_distillation(b: Bench, quick: bool):
    """The issue's goal: 8 views × 2,000 distillation steps of a 100k-triangle asset at 256×256."""
    torch, wp = b.torch, b.wp
    from artlang_warp.kernels import orbit_cameras, rasterize, render_features_torch

    views, steps, size, D = 8, 2000, 256, 64
    v, f, _parts = two_sphere_asset(100_000)
    d = b.dev
    vw, fw = wp.array(v, dtype=wp.vec3, device=d), wp.array(f, dtype=wp.vec3i, device=d)
    cams = orbit_cameras((0.05, -0.1, 0.05), 2.0, views, elevation_deg=20, width=size, height=size)
    t_raster = b.time(lambda: [rasterize(vw, fw, c, device=d) for c in cams])
    rasters = [rasterize(vw, fw, c, device=d) for c in cams]
    g = torch.Generator(device="cpu").manual_seed(0)
    targets = [torch.nn.functional.normalize(torch.randn(size, size, D, generator=g), dim=-1).to(b.tdev) for _ in cams]
    masks = [torch.tensor(r.coverage, device=b.tdev) for r in rasters]
    x = torch.randn(len(v), D, generator=g).to(b.tdev).requires_grad_()
    opt = torch.optim.Adam([x], lr=1e-3)

    def step():
        opt.zero_grad(set_to_none=True)
        loss = 0.0
        for r, tgt, m in zip(rasters, targets, masks):
            img = render_features_torch(r, fw, x)
            loss = loss + (1.0 - (img * tgt).sum(-1))[m].mean()
        loss.backward()
        opt.step()

    t_step = b.time(step, repeats=max(3, b.repeats // 2))
    est = t_raster + steps * t_step
    b.extra["distillation"] = {
        "views": views,
        "steps": steps,
        "image": size,
        "faces": len(f),
        "feature_dim": D,
        "rasterize_all_views_s": t_raster,
        "step_s": t_step,
        "estimate_s": est,
        "estimate_rerasterize_every_step_s": steps * (t_raster + t_step),
        "goal_s": 60.0,
    }
    print(f"distillation estimate: {est:.1f} s ({steps} steps x {t_step * 1e3:.2f} ms + raster {t_raster * 1e3:.1f} ms)")


# ---- report -----------------------------------------------------------------------------------------


def _fmt(x, nd=2):
    if x is None:
        return "–"
    if isinstance(x, float):
        return f"{x:.{nd}f}" if abs(x) < 1e4 else f"{x:.3g}"
    return str(x)


HEADER = "| kernel | size | Warp ms | best torch ms | torch/Warp | Warp GB/s (% copy) | Warp GFLOP/s (% matmul) | notes |"


def _row_line(r):
    gb = "–" if r["warp_GBps"] is None else f"{r['warp_GBps']:.1f} ({r.get('warp_pct_copy', 0):.0f}%)"
    gf = "–" if r["warp_GFLOPps"] is None else f"{r['warp_GFLOPps']:.1f} ({r.get('warp_pct_matmul', 0):.1f}%)"
    notes = [r["note"]] if r["note"] else []
    if r.get("torch_1thread_ms"):
        notes.append(f"torch {r['torch_default_threads_ms']:.1f} ms with its default threads, {r['torch_1thread_ms']:.1f} ms with 1")
    if r.get("max_abs_diff") is not None:
        notes.append(f"max \\|Warp−torch\\| {r['max_abs_diff']:.1e}")
    if r.get("warp_kernels_ms"):
        top = ", ".join(f"{k.split('_cuda')[0]} {v:.3f}" for k, v in list(r["warp_kernels"].items())[:3])
        notes.append(f"Warp kernels alone {r['warp_kernels_ms']:.2f} ms = {r.get('warp_kernels_GBps') or 0:.0f} GB/s "
                     f"({r.get('warp_kernels_pct_copy', 0):.0f}% copy): {top}")
    return (
        f"| {r['kernel']} | {r['size']} | {_fmt(r['warp_ms'])} | {_fmt(r['torch_ms'])} | "
        f"{_fmt(r['torch_over_warp'])} | {gb} | {gf} | {'; '.join(notes)} |"
    )


def markdown(report: dict) -> str:
    c = report["ceilings"]
    lines = [
        (f"Device: {report['device_name']} (`--device {report['device']}`{', --quick' if report['quick'] else ''}); "
        f"warp {report['warp']}, torch {report['torch']}; {report['date']}; "
        f"1-min load average {_fmt(report['load_average_1min'][0], 1)} at start, {_fmt(report['load_average_1min'][1], 1)} at end"),
        "",
    ]
    if c:
        ceil = f"Ceilings (same run): copy {c['copy_GBps']:.1f} GB/s (read + write), float32 matmul {c['matmul_GFLOPps']:.1f} GFLOP/s ({c['matmul_size']}³)"
        if "copy_1thread_GBps" in c:
            ceil += f"; one thread: copy {c['copy_1thread_GBps']:.1f} GB/s, matmul {c['matmul_1thread_GFLOPps']:.1f} GFLOP/s; torch threads {c['torch_threads']}"
        if "matmul_tf32_GFLOPps" in c:
            ceil += f"; tf32 matmul {c['matmul_tf32_GFLOPps']:.0f} GFLOP/s"
        lines += [ceil + ".", ""]
    lines += [HEADER, "|---|---|---|---|---|---|---|---|"] + [_row_line(r) for r in report["rows"]]
    dist = report["extra"].get("distillation")
    if dist:
        lines += [
            "",
            (f"Distillation ({dist['views']} views × {dist['steps']} steps, {dist['faces']} triangles, "
            f"{dist['image']}², D = {dist['feature_dim']}, torch Adam through `render_features_torch`): "
            f"rasterize all views {dist['rasterize_all_views_s'] * 1e3:.1f} ms once, one step "
            f"{dist['step_s'] * 1e3:.2f} ms → **{dist['estimate_s']:.1f} s** estimated (goal < {dist['goal_s']:.0f} s on the H100; "
            f"{dist['estimate_rerasterize_every_step_s']:.1f} s if every step re-rasterized)."),
        ]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    args = parse_args(argv)
    import torch
    import warp as wp

    from artlang_warp.kernels import init_warp

    init_warp()
    repeats = args.repeats or ((2 if args.quick else 3) if args.device == "cpu" else (5 if args.quick else 20))
    b = Bench(args.device, repeats)
    b.tile_sweep = args.tile_sweep
    sections = set(args.only.split(","))
    load_start = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
    print(HEADER)
    t0 = time.perf_counter()
    failures = {}
    steps = [
        ("ceilings", bench_ceilings),
        ("pooling", bench_pooling),
        ("skinning", bench_skinning),
        ("raster", bench_raster),
        ("distill", bench_distillation),
    ]
    for name, fn in steps:
        if name not in sections:
            continue
        # one failing section must not cost the others' numbers in an unattended run
        try:
            fn(b, args.quick)
        except Exception as exc:  # noqa: BLE001
            import traceback

            traceback.print_exc()
            failures[name] = f"{type(exc).__name__}: {exc}"
        finally:
            if b.tdev.type == "cuda":
                torch.cuda.empty_cache()
    if b.dev.is_cpu:
        name = platform.processor() or platform.machine()
        try:
            for line in open("/proc/cpuinfo"):
                if line.startswith("model name"):
                    name = line.split(":", 1)[1].strip()
                    break
        except OSError:
            pass
        name = f"{name}, {os.cpu_count()} cores"
    else:
        name = torch.cuda.get_device_name(b.tdev)
    report = {
        "device": args.device,
        "device_name": name,
        "quick": args.quick,
        "repeats": repeats,
        "warp": wp.config.version,
        "torch": torch.__version__,
        "date": time.strftime("%Y-%m-%d"),
        "wall_s": time.perf_counter() - t0,
        "load_average_1min": [load_start, os.getloadavg()[0] if hasattr(os, "getloadavg") else None],
        "ceilings": b.ceilings,
        "rows": b.rows,
        "extra": b.extra,
        "failures": failures,
    }
    out = Path(args.out) if args.out else ROOT / "benchmarks" / "out" / f"kernels_{args.device.replace(':', '')}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(report, indent=2))
    out.with_suffix(".md").write_text(markdown(report))
    print()
    print(markdown(report))
    print(f"wrote {out} and {out.with_suffix('.md')} in {report['wall_s']:.0f} s")
    if failures:
        print("FAILED sections:", json.dumps(failures, indent=1))
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
