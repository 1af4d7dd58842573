"""Launch forms of the skinning kernel (Eq. point_kinematic_map), side by side in one run.

    python benchmarks/bench_skin_forms.py --device cuda:0 [--quick] [--out benchmarks/out/skin_forms_cuda0.json]

Sizes: B = 1024 configurations, V = 100k vertices, K = 32 parts (``--quick``: B = 16, V = 5,000).
Each row is the median of synchronised calls that write into preallocated outputs (``skin(out=)``), so
allocation stays out of the numbers; GB/s counts the bytes written (posed vertices and normals, 24
bytes per (configuration, vertex)), the traffic that bounds the kernel. Rows:

* ``skin()`` allocating its outputs, and ``skin(out=)`` at the device's default batch chunk;
* ``skin(out=)`` with each thread posing one vertex for c = 1, 2, 4, 8, 16 configurations (the
  vertex, its normal and its part id loaded once for all of them);
* vertices only (no normals);
* the write roofline: a kernel that only stores the same (B, V) vec3 outputs, and one that stores
  the same bytes as a flat vec4 array;
* the per-part transforms alone (Eq. forward_kinematics, B × K chain products), one thread per
  configuration walking the links in order and one thread per (configuration, link) walking its
  chain to the root.

Every variant's vertices are checked against the default path's. Writes JSON with the rows and the
device's name.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))
os.environ.setdefault("WARP_CACHE_PATH", str(ROOT / ".cache" / "warp"))

import numpy as np  # noqa: E402


def parse_args(argv=None):
    from forms import form_args

    p = form_args(__doc__, "skin_forms")
    return p.parse_args(argv)


def main(argv=None) -> int:
    args = parse_args(argv)
    import warp as wp

    from artlang_warp.kernels import skinning
    from bench_kernels import Bench, _random_chain
    from forms import FormRows

    wp.config.quiet = True
    bench = Bench(args.device, args.repeats)
    dev, timed = bench.dev, bench.time
    B, V, K = (16, 5000, 32) if args.quick else (1024, 100_000, 32)
    rng = np.random.default_rng(0)
    parents, twists, J0, q0, q = _random_chain(rng, K, B)
    verts = rng.uniform(-0.5, 0.5, (V, 3)).astype(np.float32)
    normals = rng.normal(size=(V, 3)).astype(np.float32)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    ids = np.sort(rng.integers(0, K, V)).astype(np.int32)
    chain = [wp.array(a, device=dev) for a in (parents, twists, J0, q0)]
    qw = wp.array(q, device=dev)
    vw, nw = wp.array(verts, dtype=wp.vec3, device=dev), wp.array(normals, dtype=wp.vec3, device=dev)
    iw = wp.array(ids, device=dev)
    written = 2 * B * V * 12

    table = FormRows()

    def add(label, seconds, nbytes=written, max_diff=None):
        table.add(label, seconds, nbytes, max_diff)

    ref = skinning.skin(*chain, qw, vw, iw, nw, device=dev, return_warp=True)
    ref_v = ref.vertices.numpy().copy()
    out = skinning.SkinResult(wp.empty_like(ref.transforms), wp.empty_like(ref.vertices), wp.empty_like(ref.normals))

    def into(result=out, normals_in=nw):
        return skinning.skin(*chain, qw, vw, iw, normals_in, device=dev, out=result)

    def diff(result=out) -> float:
        return float(np.abs(result.vertices.numpy() - ref_v).max())

    add("skin(), allocating", timed(lambda: skinning.skin(*chain, qw, vw, iw, nw, device=dev, return_warp=True)))
    add(f"skin(out=), default chunk {skinning._batch_chunk(dev, B)}", timed(into), max_diff=diff())
    default_chunk = skinning._batch_chunk
    try:
        for c in (1, 2, 4, 8, 16):
            skinning._batch_chunk = lambda device, b, c=c: c
            add(f"skin(out=), {c} configuration(s) per thread", timed(into), max_diff=diff())
    finally:
        skinning._batch_chunk = default_chunk
    no_normals = skinning.SkinResult(out.transforms, out.vertices, None)
    add("skin(out=), vertices only", timed(lambda: into(no_normals, None)), written // 2, max_diff=diff(no_normals))
    chain_w, checked = skinning._prepare_chain(*chain, qw, dev)
    bad = wp.zeros(3, dtype=wp.int32, device=dev)
    tree = skinning.TRANSFORMS_TREE
    try:
        for form, label in ((False, "one thread per configuration"), (True, "one per (configuration, link)")):
            skinning.TRANSFORMS_TREE = form
            add(f"part transforms only, {label}",
                timed(lambda: skinning._launch_transforms(chain_w, checked, out.transforms, bad, dev)), B * K * 64,
                max_diff=float(np.abs(out.transforms.numpy() - ref.transforms.numpy()).max()))  # fmt: skip
    finally:
        skinning.TRANSFORMS_TREE = tree

    @wp.kernel
    def store_vec3(vertices_out: wp.array2d(dtype=wp.vec3), normals_out: wp.array2d(dtype=wp.vec3)):
        b, v = wp.tid()
        vertices_out[b, v] = wp.vec3(1.0, 2.0, 3.0)
        normals_out[b, v] = wp.vec3(0.0, 0.0, 1.0)

    @wp.kernel
    def store_vec4(flat: wp.array(dtype=wp.vec4)):
        flat[wp.tid()] = wp.vec4(1.0, 2.0, 3.0, 4.0)

    scratch = skinning.SkinResult(None, wp.empty_like(ref.vertices), wp.empty_like(ref.normals))
    add("write roofline: store-only (B, V) vec3 × 2",
        timed(lambda: wp.launch(store_vec3, dim=(B, V), outputs=[scratch.vertices, scratch.normals], device=dev)))
    flat = wp.empty(written // 16, dtype=wp.vec4, device=dev)
    add("write roofline: store-only flat vec4", timed(lambda: wp.launch(store_vec4, dim=flat.shape[0], outputs=[flat],
                                                                        device=dev)))
    table.write(dev, args.out, "skin_forms", B=B, V=V, K=K, repeats=args.repeats)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
