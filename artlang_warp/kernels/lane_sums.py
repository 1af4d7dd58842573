"""Sums across the lanes of a CUDA warp, through register shuffles instead of shared memory.

A group of ``lanes`` consecutive threads (a power of two dividing 32, so the group lies inside one
warp) each hold a vector of P partial sums. :func:`halving_step` builds one step of a butterfly
"reduce-scatter": lanes ``offset`` apart swap half of their live values with one
``__shfl_xor_sync`` each and add the half they keep, so after log2(lanes) steps (offsets
lanes/2, lanes/4, …, 1) lane ``i`` of the group holds, in its first P / lanes entries, the sums
over the group of entries i·P/lanes … (i + 1)·P/lanes − 1. That is P − P/lanes shuffles per thread
and no barrier, where a shared-memory tile reduction writes every partial sum to shared memory and
waits for the block at a barrier twice.

Only CUDA has shuffles: a kernel that calls :func:`shuffle_xor` does not compile for the CPU, so
callers use another reduction there (the lane kernel of :mod:`artlang_warp.kernels.pooling_tiles`
falls back to its tile reduction). Every thread of the warp must reach each shuffle (the full mask is used): the
callers launch whole warps and call it outside divergent branches.
"""

# no `from __future__ import annotations`: Warp evaluates the annotations, which name closure
# variables of the factory
import functools

import warp as wp

__all__ = ["shuffle_xor", "halving_step", "reduce_scatter", "lane_count_ok"]

_SHUFFLE_XOR = """
#if defined(__CUDA_ARCH__)
    return __shfl_xor_sync(0xffffffffu, x, offset);
#else
    static_assert(sizeof(float) == 0, "shuffle_xor: register shuffles exist on CUDA devices only");
    return x;
#endif
"""


@wp.func_native(_SHUFFLE_XOR)
def shuffle_xor(x: float, offset: int) -> float:
    """The ``x`` of the lane whose index differs from this one's in the bits of ``offset`` (CUDA)."""
    ...


def lane_count_ok(lanes: int) -> bool:
    """Whether ``lanes`` threads can reduce by shuffles: a power of two dividing the warp's 32."""
    return lanes >= 1 and 32 % lanes == 0 and (lanes & (lanes - 1)) == 0


@functools.cache
def halving_step(vector_type, offset: int, half: int):
    """A Warp function ``(v, lane) -> v`` for one butterfly step at ``offset`` on the first 2·``half``
    live entries of ``v`` (a ``vector_type``): the lane whose ``offset`` bit is set keeps the upper
    half, the other the lower one, each adding its partner's copy; the result's first ``half``
    entries are live. ``lane`` is the thread's index within its group."""

    @wp.func
    def step(v: vector_type, lane: int):
        upper = (lane & offset) != 0
        out = v
        for i in range(wp.static(half)):
            send = wp.where(upper, v[i], v[i + half])
            keep = wp.where(upper, v[i + half], v[i])
            out[i] = keep + shuffle_xor(send, offset)
        return out

    return step


@functools.cache
def reduce_scatter(vector_type, lanes: int):
    """A Warp function ``(v, lane) -> v``: the whole butterfly over ``lanes`` lanes (offsets lanes/2,
    lanes/4, …, 1), after which lane i's first P / lanes entries hold the group's sums of entries
    i·P/lanes … (i + 1)·P/lanes − 1 (P the length of ``vector_type``); ``v`` itself for one lane."""
    size = vector_type._length_
    chained = _unchanged(vector_type)
    for k in range(lanes.bit_length() - 1):
        chained = _then(vector_type, chained, halving_step(vector_type, lanes >> (k + 1), size >> (k + 1)))
    return chained


def _unchanged(vector_type):
    @wp.func
    def unchanged(v: vector_type, lane: int):
        return v

    return unchanged


def _then(vector_type, first, second):
    @wp.func
    def both(v: vector_type, lane: int):
        return wp.static(second)(wp.static(first)(v, lane), lane)

    return both
