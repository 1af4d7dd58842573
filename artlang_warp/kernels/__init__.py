"""Warp kernels of the three hot paths, each beside the thin wrapper that validates and launches it.

* :func:`rasterize`, :func:`render_features`, :func:`render_rgb` — feature rasterization
  (Eq. field_distillation) and shaded pictures; :class:`Camera` (OpenCV convention).
* :func:`pool_logsumexp`, :func:`part_prototypes` — dense log-sum-exp pooling and part prototypes
  (Eqs. semantic_score, part_prototype).
* :func:`skin`, :func:`part_transforms` — batched forward kinematics and skinning
  (Eqs. forward_kinematics, point_kinematic_map).
* :func:`render_features_torch`, :func:`pool_logsumexp_torch` — torch autograd bridges (imported on
  first use, so the kernels need not import torch).

Every wrapper takes ``device=`` ("cpu" by default, "cuda:0", ...) and raises
:class:`~artlang_warp.errors.KernelError` for bad shapes, dtypes or devices before launching.
Pure NumPy / torch twins live in :mod:`artlang_warp.kernels.reference`.
"""

from __future__ import annotations

from artlang_warp.kernels._warp import init_warp, resolve_device
from artlang_warp.kernels.pooling import part_prototypes, pool_logsumexp
from artlang_warp.kernels.raster import Camera, RasterResult, orbit_cameras, rasterize, render_features, render_rgb
from artlang_warp.kernels.skinning import SkinResult, part_transforms, skin

__all__ = [
    "Camera",
    "RasterResult",
    "SkinResult",
    "init_warp",
    "orbit_cameras",
    "part_prototypes",
    "part_transforms",
    "pool_logsumexp",
    "pool_logsumexp_torch",
    "rasterize",
    "render_features",
    "render_features_torch",
    "render_rgb",
    "resolve_device",
    "skin",
]


def __getattr__(name: str):
    if name in ("render_features_torch", "pool_logsumexp_torch"):
        from artlang_warp.kernels import torch_bridge

        return getattr(torch_bridge, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
