"""Batched forward kinematics and rigid skinning (Eqs. forward_kinematics and point_kinematic_map).

Conventions (the array-level contract other stages code against):

* ``parents`` (K,) int32 lists each link's parent in topological order (``parents[k] < k``), with -1 for
  a root, which hangs from the world frame (identity).
* ``twists`` (K, 6) are ξ_k = (v, ω): linear part first, angular second, expressed in the PARENT link
  frame. A zero twist marks a fixed joint or the root; its coordinate is ignored.
* ``J0`` (K, 4, 4) is the parent-to-child transform at the first observed coordinate ``q0``.
* Eq. forward_kinematics: J_k(q) = exp((q_k − q0_k) ξ̂_k) J_k(0) and T_k = T_parent(k) J_k, so a
  link's world transform T_k maps its LOCAL frame to the world.
* Eq. point_kinematic_map: a vertex x of part k (given in part k's local frame) moves to T_k x; its
  normal n to R_k n (rigid transforms need no inverse transpose).

The exponential handles any |ω| (unit for revolute, zero for prismatic, anything in between) through
the closed form R = I + A[w]× + B[w]×², t = (I + B[w]× + C[w]×²) u with w = θω, u = θv, φ = |w|,
A = sin φ/φ, B = (1 − cos φ)/φ², C = (φ − sin φ)/φ³, switching to their Taylor series below φ = 0.3 so
small angles keep full float32 accuracy. For |ω| = 1 this is exactly Rodrigues with
t = (I − R)(ω × v) + ω ωᵀ v θ; for ω = 0 it gives R = I, t = vθ.
"""

# Kernel locals that loops update are declared as float(0.0) / int(-1): Warp treats a bare
# literal as a constant, which a loop cannot reassign.
# ruff: noqa: UP018

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import warp as wp

from artlang_warp.errors import KernelError
from artlang_warp.kernels._warp import (
    check_index_range,
    is_torch_tensor,
    out_of_range,
    output_array,
    resolve_device,
    to_warp,
)

__all__ = ["SkinResult", "skin", "part_transforms"]


@wp.func
def _twist_exp(v: wp.vec3, w: wp.vec3, theta: float) -> wp.mat44:
    wt = w * theta
    ut = v * theta
    phi2 = wp.dot(wt, wt)
    phi = wp.sqrt(phi2)
    a = float(0.0)
    b = float(0.0)
    c = float(0.0)
    if phi < 0.3:
        a = 1.0 - phi2 / 6.0 * (1.0 - phi2 / 20.0 * (1.0 - phi2 / 42.0))
        b = 0.5 * (1.0 - phi2 / 12.0 * (1.0 - phi2 / 30.0 * (1.0 - phi2 / 56.0)))
        c = (1.0 / 6.0) * (1.0 - phi2 / 20.0 * (1.0 - phi2 / 42.0 * (1.0 - phi2 / 72.0)))
    else:
        s = wp.sin(phi)
        h = wp.sin(0.5 * phi)
        a = s / phi
        # 1 − cos φ = 2 sin²(φ/2) avoids the cancellation of the direct form
        b = 2.0 * h * h / phi2
        c = (phi - s) / (phi2 * phi)
    W = wp.skew(wt)
    W2 = W * W
    eye = wp.identity(n=3, dtype=float)
    R = eye + a * W + b * W2
    t = (eye + b * W + c * W2) * ut
    return wp.mat44(
        R[0, 0], R[0, 1], R[0, 2], t[0],
        R[1, 0], R[1, 1], R[1, 2], t[1],
        R[2, 0], R[2, 1], R[2, 2], t[2],
        0.0, 0.0, 0.0, 1.0,
    )  # fmt: skip


@wp.func
def _joint_transform(
    k: int,
    b: int,
    twists: wp.array2d(dtype=float),
    joint_zero: wp.array(dtype=wp.mat44),
    q_zero: wp.array(dtype=float),
    q: wp.array2d(dtype=float),
) -> wp.mat44:
    """J_k(q_b) = exp((q_bk − q0_k) ξ̂_k) J_k(0), link k's parent-to-child transform (Eq. forward_kinematics)."""
    v = wp.vec3(twists[k, 0], twists[k, 1], twists[k, 2])
    w = wp.vec3(twists[k, 3], twists[k, 4], twists[k, 5])
    joint = joint_zero[k]
    if wp.dot(v, v) + wp.dot(w, w) > 0.0:
        joint = _twist_exp(v, w, q[b, k] - q_zero[k]) * joint
    return joint


@wp.kernel
def _part_transforms_kernel(
    # inputs
    parents: wp.array(dtype=wp.int32),
    twists: wp.array2d(dtype=float),
    joint_zero: wp.array(dtype=wp.mat44),
    q_zero: wp.array(dtype=float),
    q: wp.array2d(dtype=float),
    # outputs
    transforms_out: wp.array2d(dtype=wp.mat44),
    bad_out: wp.array(dtype=wp.int32),
):
    # (the caller checks the parents' order on the host before this launch; ``bad_out`` is unused)
    # One thread per configuration walks the links in topological order, so a parent's world
    # transform is always written (by this same thread) before its children read it: each joint
    # transform is computed once (the CPU form, where a launch runs on one thread).
    b = wp.tid()
    for k in range(parents.shape[0]):
        joint = _joint_transform(k, b, twists, joint_zero, q_zero, q)
        p = parents[k]
        if p >= 0:
            joint = transforms_out[b, p] * joint
        transforms_out[b, k] = joint


@wp.kernel
def _part_transforms_tree_kernel(
    # inputs
    parents: wp.array(dtype=wp.int32),
    twists: wp.array2d(dtype=float),
    joint_zero: wp.array(dtype=wp.mat44),
    q_zero: wp.array(dtype=float),
    q: wp.array2d(dtype=float),
    # outputs
    transforms_out: wp.array2d(dtype=wp.mat44),
    bad_out: wp.array(dtype=wp.int32),
):
    # One thread per (configuration, link) multiplies its link's joint transforms up to the root,
    # computing each ancestor's again (the GPU form: B × K threads where one per configuration left
    # most of the GPU idle behind a K-long chain of dependent loads; links are few deep).
    # The configuration-0 threads also count links whose parent breaks the topological order
    # (bad_out[0]; bad_out[2] = K − the first such link), and the walk stops at such a parent, so a
    # cycle never hangs the kernel before the caller reads the counts.
    b, k = wp.tid()
    world = _joint_transform(k, b, twists, joint_zero, q_zero, q)
    p = parents[k]
    if b == 0 and (p < -1 or p >= k):
        wp.atomic_add(bad_out, 0, 1)
        wp.atomic_max(bad_out, 2, parents.shape[0] - k)
    link = k
    while p >= 0 and p < link:
        world = _joint_transform(p, b, twists, joint_zero, q_zero, q) * world
        link = p
        p = parents[p]
    transforms_out[b, k] = world


@wp.kernel
def _skin_vertices_kernel(
    # inputs
    transforms: wp.array2d(dtype=wp.mat44),
    vertices: wp.array(dtype=wp.vec3),
    part_ids: wp.array(dtype=wp.int32),
    normals: wp.array(dtype=wp.vec3),
    with_normals: int,
    batch_chunk: int,
    # outputs
    vertices_out: wp.array2d(dtype=wp.vec3),
    normals_out: wp.array2d(dtype=wp.vec3),
    bad_out: wp.array(dtype=wp.int32),
):
    # One thread moves vertex v for the configurations [c·batch_chunk, (c+1)·batch_chunk): the
    # vertex, its normal and its part id are read once for all of them. (Unrolling this loop and
    # reading the transforms with 16-byte loads was timed slower on an H100: 0.955 against 0.910 ms.)
    # The c = 0 threads count part ids outside [0, K) (bad_out[1]); such vertices are left unwritten.
    c, v = wp.tid()
    k = part_ids[v]
    if k < 0 or k >= transforms.shape[1]:
        if c == 0:
            wp.atomic_add(bad_out, 1, 1)
        return
    x = vertices[v]
    n = wp.vec3()
    if with_normals != 0:
        n = normals[v]
    for j in range(batch_chunk):
        b = c * batch_chunk + j
        if b < transforms.shape[0]:
            T = transforms[b, k]
            vertices_out[b, v] = wp.transform_point(T, x)
            if with_normals != 0:
                normals_out[b, v] = wp.transform_vector(T, n)


@dataclass
class SkinResult:
    """Posed asset for B joint configurations (numpy arrays, or Warp arrays with ``return_warp=True``)."""

    transforms: Any
    """(B, K, 4, 4) float32: world transform T_k of every part's local frame (Eq. forward_kinematics)."""
    vertices: Any
    """(B, V, 3) float32: posed vertices in the world frame, metres (Eq. point_kinematic_map)."""
    normals: Any | None
    """(B, V, 3) float32 posed unit normals, or None when no normals were given."""


def _prepare_chain(parents, twists, J0, q0, q, device):
    """The chain arrays on ``device``, and whether the parents' order was checked here (it is where
    reading them costs no synchronisation: host inputs, or the CPU; else the transform kernel checks)."""
    parents_w = to_warp(parents, "parents", dtype=wp.int32, shape=(None,), device=device)
    K = parents_w.shape[0]
    twists_w = to_warp(twists, "twists", dtype=wp.float32, shape=(K, 6), device=device)
    j0_w = to_warp(J0, "J0", dtype=wp.float32, shape=(K, 4, 4), device=device)
    q0_w = to_warp(q0, "q0", dtype=wp.float32, shape=(K,), device=device)
    q_w = to_warp(q, "q", dtype=wp.float32, shape=(None, K), device=device)
    on_host = device.is_cpu or not (isinstance(parents, wp.array) or is_torch_tensor(parents))
    if on_host:
        _check_parent_order(parents_w.numpy() if device.is_cpu else np.asarray(parents))
    return (parents_w, twists_w, j0_w.view(wp.mat44), q0_w, q_w), on_host


def _check_parent_order(par: np.ndarray, bad: int | None = None) -> None:
    """Raise KernelError unless -1 <= par[k] < k for every link (``bad``: a link known to break it)."""
    if bad is None:
        out_of_order = np.nonzero((par < -1) | (par >= np.arange(len(par))))[0]
        if not len(out_of_order):
            return
        bad = int(out_of_order[0])
    raise KernelError(f"parents must be in topological order (-1 <= parents[k] < k); parents[{bad}] = {par[bad]}")


def _raise_bad_counts(bad: wp.array, parents_w: wp.array) -> None:
    """Raise KernelError if the kernels counted links out of order or part ids out of range
    (``bad`` = [links, part ids, K − first bad link]); one read-back, after the last launch."""
    links, ids, first = (int(v) for v in bad.numpy())
    K = parents_w.shape[0]
    if links:
        _check_parent_order(parents_w.numpy(), bad=K - first)
    if ids:
        raise out_of_range("part_ids", 0, K, f"{ids} entries outside")


def _check_out(out: SkinResult, B: int, K: int, V: int, with_normals: bool, device):
    want = [("transforms", out.transforms, (B, K), wp.mat44), ("vertices", out.vertices, (B, V), wp.vec3)]
    if with_normals:
        want.append(("normals", out.normals, (B, V), wp.vec3))
    for name, arr, shape, dtype in want:
        if not isinstance(arr, wp.array) or arr.dtype != dtype or tuple(arr.shape) != shape:
            got = f"{wp.types.type_repr(arr.dtype)} {tuple(arr.shape)}" if isinstance(arr, wp.array) else type(arr).__name__
            raise KernelError(f"out.{name}: expected a Warp {wp.types.type_repr(dtype)} array of shape {shape}, got {got}")
        if arr.device != device or not arr.is_contiguous:
            raise KernelError(f"out.{name}: must be a contiguous array on {device}")
    normals = out.normals if with_normals else wp.empty((0, 0), dtype=wp.vec3, device=device)
    return out.transforms, out.vertices, normals


BATCH_CHUNK_CPU = 8
"""Configurations one CPU thread poses per vertex (the vertex, normal and part id are loaded once
for all of them): 1.5× faster than one per thread on the 2-core CPU (B = 1024, V = 100k)."""


BATCH_CHUNK_CUDA = 4
"""Configurations one CUDA thread poses per vertex: on an H200 (``bench_skin_forms.py``, B = 1024,
V = 100k, into preallocated outputs) 1.22 ms against 1.86 ms for one per thread, 1.73 for two, 1.37
for eight and 1.51 for sixteen; outputs identical to one per thread."""


def _batch_chunk(device, B: int) -> int:
    """Configurations per thread of the skinning launch: BATCH_CHUNK_CUDA on CUDA devices,
    BATCH_CHUNK_CPU on the CPU (never more than B)."""
    return max(1, min(BATCH_CHUNK_CUDA if device.is_cuda else BATCH_CHUNK_CPU, B))


TRANSFORMS_TREE = None
"""Which kernel computes the part transforms: True = one thread per (configuration, link) walking
its chain to the root (:func:`_part_transforms_tree_kernel`), False = one thread per configuration
walking the links in order, None (default) = the tree form on CUDA devices, the ordered one on the
CPU (where a launch runs on one thread and recomputing ancestors is pure extra work). A link d links
below its root computes d + 1 joint transforms in the tree form, so it suits shallow trees (articulated
assets are a few links deep; a 40-link chain is tested). On an H100
(B = 1024, K = 32, ``benchmarks/bench_skin_forms.py``): 0.056 ms as a tree against 0.239 ms in order."""


def _launch_transforms(chain, checked: bool, transforms, bad, device) -> wp.array:
    """Launch the part transforms of ``chain`` into ``transforms``; ``checked``: the parents' order
    was checked on the host (the ordered kernel needs that; the tree kernel counts into ``bad``)."""
    parents_w, _, _, _, q_w = chain
    B, K = q_w.shape
    tree = device.is_cuda if TRANSFORMS_TREE is None else TRANSFORMS_TREE
    if not (tree or checked):
        _check_parent_order(parents_w.numpy())
    if B and K:
        wp.launch(
            _part_transforms_tree_kernel if tree else _part_transforms_kernel,
            dim=(B, K) if tree else B,
            inputs=list(chain),
            outputs=[transforms, bad],
            device=device,
        )
    return transforms


def part_transforms(parents, twists, J0, q0, q, *, device=None, return_warp: bool = False):
    """World transforms of every part for B configurations (Eq. forward_kinematics).

    Args:
        parents: (K,) int32, topological order, -1 for a root.
        twists: (K, 6) ξ = (v, ω) in the parent link frame; zero for fixed joints and roots.
        J0: (K, 4, 4) parent-to-child transforms at ``q0``.
        q0: (K,) joint coordinates of the first observed state.
        q: (B, K) joint coordinates (metres or radians); entries of zero-twist links are ignored.
        device: Warp device ("cpu", "cuda:0", ...); numpy inputs are copied there, Warp arrays and
            torch tensors must already live there.
        return_warp: return a (B, K) ``wp.mat44`` array on ``device`` instead of numpy.

    Returns:
        (B, K, 4, 4) float32 numpy array T with T[b, k] mapping part k's local frame to the world.
    """
    dev = resolve_device(device)
    chain, checked = _prepare_chain(parents, twists, J0, q0, q, dev)
    B, K = chain[4].shape
    bad = wp.zeros(3, dtype=wp.int32, device=dev)
    transforms = _launch_transforms(chain, checked, output_array((B, K), wp.mat44, dev), bad, dev)
    if not checked:
        _raise_bad_counts(bad, chain[0])
    if return_warp:
        return transforms
    return transforms.numpy().reshape(*transforms.shape, 4, 4)


def skin(
    parents,
    twists,
    J0,
    q0,
    q,
    vertices,
    part_ids,
    normals=None,
    *,
    device=None,
    return_warp: bool = False,
    out: SkinResult | None = None,
) -> SkinResult:
    """Pose V canonical vertices (and normals) for B configurations (Eqs. forward_kinematics, point_kinematic_map).

    The launch grid is (⌈B / c⌉, V), batch index first; each thread moves one vertex by its part's
    world transform for c consecutive configurations (``BATCH_CHUNK_CUDA`` on CUDA, ``BATCH_CHUNK_CPU`` on the CPU).
    See :func:`part_transforms` for the chain arguments.

    Args:
        vertices: (V, 3) vertices, each in its part's LOCAL link frame.
        part_ids: (V,) int32 part of each vertex, in [0, K).
        normals: (V, 3) unit normals in the same local frames, or None.
        return_warp: return Warp arrays (transforms (B, K) mat44, vertices/normals (B, V) vec3) on
            ``device`` for chaining into further kernels, instead of numpy.
        out: Warp buffers to write into instead of allocating (a previous ``return_warp=True``
            result of the same sizes, e.g. in a loop over command batches); the result then holds
            these same arrays. Implies ``return_warp``.

    Returns:
        SkinResult with transforms (B, K, 4, 4), vertices (B, V, 3) and normals (B, V, 3) or None.
    """
    dev = resolve_device(device)
    chain, checked = _prepare_chain(parents, twists, J0, q0, q, dev)
    K = chain[0].shape[0]
    verts_w = to_warp(vertices, "vertices", dtype=wp.float32, shape=(None, 3), device=dev)
    V = verts_w.shape[0]
    # the part ids (and, for device-resident parents, the links' order) are checked by the kernels,
    # read back once after the last launch: no synchronisation before the first
    ids_w = to_warp(part_ids, "part_ids", dtype=wp.int32, shape=(V,), device=dev)
    with_normals = normals is not None
    if with_normals:
        normals_w = to_warp(normals, "normals", dtype=wp.float32, shape=(V, 3), device=dev).view(wp.vec3)
    else:
        normals_w = wp.empty(0, dtype=wp.vec3, device=dev)

    B = chain[4].shape[0]
    if out is None:
        transforms = output_array((B, K), wp.mat44, dev)
        verts_out = output_array((B, V), wp.vec3, dev)
        normals_out = output_array((B, V) if with_normals else (0, 0), wp.vec3, dev)
    else:
        transforms, verts_out, normals_out = _check_out(out, B, K, V, with_normals, dev)
        return_warp = True
    bad = wp.zeros(3, dtype=wp.int32, device=dev)
    _launch_transforms(chain, checked, transforms, bad, dev)
    if B and V:
        chunk = _batch_chunk(dev, B)
        wp.launch(
            _skin_vertices_kernel,
            dim=(-(-B // chunk), V),
            inputs=[transforms, verts_w.view(wp.vec3), ids_w, normals_w, int(with_normals), chunk],
            outputs=[verts_out, normals_out, bad],
            device=dev,
        )
    elif V:
        check_index_range(ids_w, 0, K, "part_ids")  # nothing to launch: checked directly
    if B and V or not checked:
        _raise_bad_counts(bad, chain[0])
    if return_warp:
        return SkinResult(transforms, verts_out, normals_out if with_normals else None)
    return SkinResult(
        transforms=transforms.numpy().reshape(B, K, 4, 4),
        vertices=verts_out.numpy().reshape(B, V, 3),
        normals=normals_out.numpy().reshape(B, V, 3) if with_normals else None,
    )
