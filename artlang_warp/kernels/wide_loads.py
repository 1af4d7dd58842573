"""Aligned wide loads for the CUDA kernels: one 16-byte (or 8-byte) load per vector element.

Warp's vector and matrix types carry the alignment of their scalar (4 bytes for ``wp.vec4``), so a
kernel that reads ``a[i, j]`` of a ``wp.vec4`` array gets four 4-byte loads: four instructions and
four passes over each cache line a warp touches, where one 16-byte load would do. The functions
here are Warp native functions that, on CUDA, load (or store) the element through an aligned
``float4`` (``float2`` for the 8-byte ``wp.vec4h``), so the compiler emits one wide access; on the
CPU they are the plain load and store.

The caller must hand them arrays whose every element is aligned to its size: a contiguous array
whose base address is a multiple of 16 (``wp.vec4``, ``wp.mat44``) or 8 (``wp.vec4h``). Warp and
torch allocations are; :func:`aligned` copies an array that is not (a view at an odd offset).
"""

from __future__ import annotations

import warp as wp

__all__ = [
    "load_vec4", "load_vec4h", "load_vec4_stream", "load_vec4h_stream", "load_mat44", "store_vec4", "aligned",
    "ALIGNMENT",
]

ALIGNMENT = {wp.vec4: 16, wp.vec4h: 8, wp.mat44: 16}
"""Bytes each element type must be aligned to for the wide loads."""

_LOAD_VEC4 = """
#if defined(__CUDA_ARCH__)
    const float4 v = *reinterpret_cast<const float4*>(wp::address(a, i, j));
    return wp::vec4(v.x, v.y, v.z, v.w);
#else
    return *wp::address(a, i, j);
#endif
"""

_LOAD_VEC4H = """
#if defined(__CUDA_ARCH__)
    const float2 raw = *reinterpret_cast<const float2*>(wp::address(a, i, j));
    return *reinterpret_cast<const wp::vec4h*>(&raw);
#else
    return *wp::address(a, i, j);
#endif
"""

_LOAD_VEC4_STREAM = """
#if defined(__CUDA_ARCH__)
    const float4 v = __ldcs(reinterpret_cast<const float4*>(wp::address(a, i, j)));
    return wp::vec4(v.x, v.y, v.z, v.w);
#else
    return *wp::address(a, i, j);
#endif
"""

_LOAD_VEC4H_STREAM = """
#if defined(__CUDA_ARCH__)
    const float2 raw = __ldcs(reinterpret_cast<const float2*>(wp::address(a, i, j)));
    return *reinterpret_cast<const wp::vec4h*>(&raw);
#else
    return *wp::address(a, i, j);
#endif
"""

_LOAD_MAT44 = """
#if defined(__CUDA_ARCH__)
    const float4* p = reinterpret_cast<const float4*>(wp::address(a, i, j));
    const float4 r0 = p[0], r1 = p[1], r2 = p[2], r3 = p[3];
    return wp::mat44(r0.x, r0.y, r0.z, r0.w, r1.x, r1.y, r1.z, r1.w,
                     r2.x, r2.y, r2.z, r2.w, r3.x, r3.y, r3.z, r3.w);
#else
    return *wp::address(a, i, j);
#endif
"""


_STORE_VEC4 = """
#if defined(__CUDA_ARCH__)
    float4 v;
    v.x = value[0];
    v.y = value[1];
    v.z = value[2];
    v.w = value[3];
    *reinterpret_cast<float4*>(wp::address(a, i, j)) = v;
#else
    *wp::address(a, i, j) = value;
#endif
"""


@wp.func_native(_LOAD_VEC4)
def load_vec4(a: wp.array2d(dtype=wp.vec4), i: int, j: int) -> wp.vec4:
    """a[i, j] as one 16-byte load on CUDA."""
    ...


@wp.func_native(_LOAD_VEC4H)
def load_vec4h(a: wp.array2d(dtype=wp.vec4h), i: int, j: int) -> wp.vec4h:
    """a[i, j] as one 8-byte load on CUDA."""
    ...


@wp.func_native(_LOAD_VEC4_STREAM)
def load_vec4_stream(a: wp.array2d(dtype=wp.vec4), i: int, j: int) -> wp.vec4:
    """a[i, j] as one 16-byte streaming load on CUDA (``__ldcs``: cached to be evicted first)."""
    ...


@wp.func_native(_LOAD_VEC4H_STREAM)
def load_vec4h_stream(a: wp.array2d(dtype=wp.vec4h), i: int, j: int) -> wp.vec4h:
    """a[i, j] as one 8-byte streaming load on CUDA."""
    ...


@wp.func_native(_LOAD_MAT44)
def load_mat44(a: wp.array2d(dtype=wp.mat44), i: int, j: int) -> wp.mat44:
    """a[i, j] as four 16-byte loads on CUDA."""
    ...


@wp.func_native(_STORE_VEC4)
def store_vec4(a: wp.array2d(dtype=wp.vec4), i: int, j: int, value: wp.vec4):
    """a[i, j] = value as one 16-byte store on CUDA."""
    ...


def aligned(arr: wp.array, need: int | None = None) -> wp.array:
    """``arr`` itself when it starts at a multiple of ``need`` bytes (default: what its element type
    needs for the wide loads) and is contiguous, else an aligned copy."""
    need = ALIGNMENT.get(arr.dtype, 1) if need is None else need
    if arr.ptr % need == 0 and arr.is_contiguous:
        return arr
    return wp.clone(arr)
