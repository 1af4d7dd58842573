"""Warp start-up, device resolution and the array plumbing shared by the kernel wrappers.

Every wrapper funnels its inputs through :func:`to_warp` so that validation (shape, dtype, device)
happens in Python and raises :class:`~artlang_warp.errors.KernelError` before any launch.
"""

from __future__ import annotations

import os
import threading
from typing import Any

import numpy as np
import warp as wp

from artlang_warp.errors import KernelError

__all__ = [
    "init_warp",
    "resolve_device",
    "to_warp",
    "is_torch_tensor",
    "cuda_devices",
    "check_index_range",
    "check_nonnegative",
]

_init_lock = threading.Lock()
_initialised = False


def init_warp() -> None:
    """Initialise Warp once per process: quiet logging and the project kernel cache.

    ``WARP_CACHE_PATH`` (set by the Makefile and tests/conftest.py) is honoured: Warp reads it in
    ``wp.init()`` as long as ``wp.config.kernel_cache_dir`` is unset, so we only fill that in when the
    caller set neither. Safe to call from every wrapper; only the first call does work.
    """
    global _initialised
    if _initialised:
        return
    with _init_lock:
        if _initialised:
            return
        wp.config.log_level = wp.LOG_WARNING
        cache = os.environ.get("WARP_CACHE_PATH")
        if cache and wp.config.kernel_cache_dir is None:
            os.makedirs(cache, exist_ok=True)
        wp.init()
        _initialised = True


def cuda_devices() -> list[str]:
    """Names of the CUDA devices present (empty on a CPU-only machine)."""
    init_warp()
    return [str(d) for d in wp.get_cuda_devices()]


def resolve_device(device: Any = None) -> wp.Device:
    """Turn ``None``, ``"cpu"``, ``"cuda"``, ``"cuda:N"``, a ``wp.Device`` or a ``torch.device`` into a Warp device.

    ``None`` means the CPU: the package defaults to the device every machine has, and callers opt in
    to the GPU explicitly. Raises KernelError for an unknown or absent device.
    """
    init_warp()
    if device is None:
        return wp.get_device("cpu")
    if isinstance(device, wp.Device):
        return device
    name = str(device)
    if name == "cuda":
        name = "cuda:0"
    if name.startswith("cuda") and not wp.is_cuda_available():
        raise KernelError(f"device {name!r} requested but no CUDA device is available")
    try:
        return wp.get_device(name)
    except (RuntimeError, ValueError) as exc:
        raise KernelError(f"unknown device {device!r}: {exc}") from exc


def is_torch_tensor(x: Any) -> bool:
    mod = type(x).__module__
    return mod.startswith("torch") and hasattr(x, "detach")


def _np_dtype(wp_scalar: Any) -> np.dtype:
    return np.dtype(wp.dtype_to_numpy(wp_scalar))


HOST_NUMPY_MIN_BYTES = 16 << 20
"""Host outputs at least this large are allocated by NumPy (see :func:`output_array`)."""


def output_array(shape, dtype, device: wp.Device, *, zero: bool = False, requires_grad: bool = False) -> wp.array:
    """``wp.empty`` (or ``wp.zeros``) for a kernel output; large CPU buffers come from NumPy.

    NumPy asks Linux for transparent huge pages on large allocations (``madvise``), Warp's host
    allocator does not; a kernel writing a fresh 2 GB output then takes one page fault per 2 MiB
    instead of per 4 KiB. On this project's 2-core VM first-touching 2 GB costs 0.25 s that way and
    1.2–1.9 s from ``wp.empty``. The Warp array wraps the NumPy buffer (no copy) and keeps it alive.
    """
    if not device.is_cpu:
        return (wp.zeros if zero else wp.empty)(shape, dtype=dtype, device=device, requires_grad=requires_grad)
    shape = (shape,) if isinstance(shape, int) else tuple(shape)
    inner = tuple(getattr(dtype, "_shape_", ()))
    scalar = getattr(dtype, "_wp_scalar_type_", {float: wp.float32, int: wp.int32, bool: wp.bool}.get(dtype, dtype))
    np_dtype = _np_dtype(scalar)
    if int(np.prod(shape + inner)) * np_dtype.itemsize < HOST_NUMPY_MIN_BYTES:
        return (wp.zeros if zero else wp.empty)(shape, dtype=dtype, device=device, requires_grad=requires_grad)
    buf = (np.zeros if zero else np.empty)(shape + inner, np_dtype)
    return wp.array(buf, dtype=dtype, shape=shape, copy=False, device=device, requires_grad=requires_grad)


def to_warp(
    x: Any,
    name: str,
    *,
    dtype: Any,
    shape: tuple[int | None, ...],
    device: wp.Device,
    allow: tuple[Any, ...] = (),
) -> wp.array:
    """Validate ``x`` and return it as a Warp array of scalar ``dtype`` on ``device``.

    ``shape`` lists the expected sizes, ``None`` for any. numpy / array-likes are copied (cast to
    ``dtype``); Warp arrays and torch tensors must already be on ``device`` and of ``dtype`` (or one of
    ``allow``), and are used without copying where possible.
    """
    accepted = (dtype, *allow)
    if isinstance(x, wp.array):
        if x.device != device:
            raise KernelError(f"{name}: Warp array is on {x.device}, kernel runs on {device}")
        scalar = getattr(x.dtype, "_wp_scalar_type_", x.dtype)
        comp = tuple(getattr(x.dtype, "_shape_", ()))
        full_shape = tuple(x.shape) + comp
        if scalar not in accepted:
            raise KernelError(f"{name}: dtype {wp.types.type_repr(x.dtype)} not in {[wp.types.type_repr(a) for a in accepted]}")
        arr = x.view(scalar) if comp else x
        _check_shape(name, full_shape, shape)
        if not arr.is_contiguous:
            arr = arr.contiguous()
        return arr
    if is_torch_tensor(x):
        import torch

        torch_dev = "cpu" if x.device.type == "cpu" else f"cuda:{x.device.index or 0}"
        if torch_dev != str(device):
            raise KernelError(f"{name}: tensor is on {x.device}, kernel runs on {device}")
        _check_shape(name, tuple(x.shape), shape)
        wanted = {wp.float32: torch.float32, wp.float16: torch.float16, wp.int32: torch.int32, wp.float64: torch.float64}
        allowed_torch = [wanted[a] for a in accepted if a in wanted]
        t = x.detach()
        if t.dtype not in allowed_torch:
            if t.dtype.is_floating_point != allowed_torch[0].is_floating_point:
                raise KernelError(f"{name}: tensor dtype {x.dtype} not accepted (want {allowed_torch[0]})")
            t = t.to(allowed_torch[0])
        t = t.contiguous()
        if t.is_cuda:
            _after_torch_stream(t, device)
        return wp.from_torch(t, requires_grad=False)
    try:
        a = np.asarray(x)
    except Exception as exc:  # noqa: BLE001 - any failure to convert is the caller's bad input
        raise KernelError(f"{name}: cannot convert {type(x).__name__} to an array") from exc
    if a.dtype == object:
        raise KernelError(f"{name}: not a numeric array")
    _check_shape(name, a.shape, shape)
    target = dtype
    if a.dtype in [_np_dtype(t) for t in allow]:
        target = next(t for t in allow if _np_dtype(t) == a.dtype)
    want = _np_dtype(target)
    if np.issubdtype(want, np.integer):
        if a.size and not np.issubdtype(a.dtype, np.integer):
            if not np.all(np.isfinite(a)) or not np.all(a == np.round(a)):
                raise KernelError(f"{name}: expected integers, got {a.dtype}")
    elif not (np.issubdtype(a.dtype, np.floating) or np.issubdtype(a.dtype, np.integer) or a.dtype == bool):
        raise KernelError(f"{name}: expected a floating-point array, got {a.dtype}")
    a = np.ascontiguousarray(a, dtype=want)
    return wp.array(a, dtype=target, device=device)


def _after_torch_stream(t, device: wp.Device) -> None:
    """Order Warp's current stream on ``device`` after torch's pending work on ``t``'s device (a
    device-side wait, not a host synchronisation; nothing to do when both use the same stream)."""
    torch_stream = wp.stream_from_torch(t.device)
    warp_stream = wp.get_stream(device)
    if torch_stream.cuda_stream != warp_stream.cuda_stream:
        warp_stream.wait_stream(torch_stream)


def _check_shape(name: str, got: tuple[int, ...], want: tuple[int | None, ...]) -> None:
    if len(got) != len(want) or any(w is not None and g != w for g, w in zip(got, want)):
        pretty = "(" + ", ".join("*" if w is None else str(w) for w in want) + ")"
        raise KernelError(f"{name}: expected shape {pretty}, got {tuple(got)}")


@wp.kernel
def _count_out_of_range_kernel(
    # inputs
    values: wp.array(dtype=wp.int32),
    lo: int,
    hi: int,
    # outputs
    bad_out: wp.array(dtype=wp.int32),
):
    i = wp.tid()
    v = values[i]
    if v < lo or v >= hi:
        wp.atomic_add(bad_out, 0, 1)


@wp.kernel
def _count_negative_kernel(
    # inputs
    values: wp.array(dtype=float),
    # outputs
    bad_out: wp.array(dtype=wp.int32),
):
    i = wp.tid()
    v = values[i]
    if not (v >= 0.0 and v < wp.inf):
        wp.atomic_add(bad_out, 0, 1)


def check_index_range(arr: wp.array, lo: int, hi: int, name: str) -> None:
    """Raise KernelError unless every int32 in ``arr`` lies in [lo, hi).

    On the CPU this reads the array in place; on a GPU a counting kernel runs there and only one
    integer comes back, so device-resident inputs are not copied to the host.
    """
    if arr.size == 0:
        return
    flat = arr.flatten() if arr.ndim > 1 else arr
    if arr.device.is_cpu:
        a = flat.numpy()
        if a.min() >= lo and a.max() < hi:
            return
        detail = f"got range [{a.min()}, {a.max()}]"
    else:
        bad = wp.zeros(1, dtype=wp.int32, device=arr.device)
        wp.launch(_count_out_of_range_kernel, dim=flat.size, inputs=[flat, lo, hi], outputs=[bad], device=arr.device)
        count = int(bad.numpy()[0])
        if count == 0:
            return
        detail = f"{count} entries outside"
    raise out_of_range(name, lo, hi, detail)


def out_of_range(name: str, lo: int, hi: int, detail: str) -> KernelError:
    """The error for indices of ``name`` outside [lo, hi) (``detail``: how many, or their range), the
    same whether a host check or a kernel's count found them."""
    return KernelError(f"{name} must lie in [{lo}, {hi}); {detail}")


def check_nonnegative(arr: wp.array, name: str) -> None:
    """Raise KernelError unless every float32 in ``arr`` is finite and ≥ 0 (see check_index_range)."""
    if arr.size == 0:
        return
    if arr.device.is_cpu:
        a = arr.numpy()
        ok = bool(np.all(np.isfinite(a)) and a.min() >= 0)
    else:
        bad = wp.zeros(1, dtype=wp.int32, device=arr.device)
        wp.launch(_count_negative_kernel, dim=arr.size, inputs=[arr], outputs=[bad], device=arr.device)
        ok = int(bad.numpy()[0]) == 0
    if not ok:
        raise KernelError(f"{name} must be finite and non-negative")
