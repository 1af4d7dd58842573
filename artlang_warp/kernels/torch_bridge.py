"""``torch.autograd.Function`` bridges so torch optimizers can drive the Warp kernels.

The kernels run on the tensors' device without copies (``wp.from_torch`` / ``wp.to_torch``) and, on
CUDA, on torch's current stream, so they order correctly with the surrounding torch work.
"""

from __future__ import annotations

import contextlib

import torch
import warp as wp

from artlang_warp.config import DEFAULT_GROUNDING
from artlang_warp.errors import KernelError
from artlang_warp.kernels import pooling as _pooling
from artlang_warp.kernels._warp import resolve_device
from artlang_warp.kernels.raster import FEATURE_EPS, RasterResult, render_features

__all__ = ["render_features_torch", "pool_logsumexp_torch"]


def _device_of(t: torch.Tensor):
    if not isinstance(t, torch.Tensor):
        raise KernelError(f"expected a torch.Tensor, got {type(t).__name__}")
    return resolve_device("cpu" if t.device.type == "cpu" else f"cuda:{t.device.index or 0}")


def _on_torch_stream(t: torch.Tensor):
    if t.is_cuda:
        return wp.ScopedStream(wp.stream_from_torch(t.device))
    return contextlib.nullcontext()


class _RenderFeaturesFunction(torch.autograd.Function):
    @staticmethod
    def forward(ctx, vertex_features, raster, faces, eps):
        dev = _device_of(vertex_features)
        with _on_torch_stream(vertex_features):
            feats = vertex_features.detach().to(torch.float32).contiguous()
            feats_w = wp.from_torch(feats, requires_grad=True)
            tape = wp.Tape()
            with tape:
                out = render_features(raster, faces, feats_w, device=dev, eps=eps)
            result = wp.to_torch(out).clone()
        ctx.warp = (tape, feats_w, out, vertex_features.dtype)
        return result

    @staticmethod
    def backward(ctx, grad_out):
        tape, feats_w, out, dtype = ctx.warp
        with _on_torch_stream(grad_out):
            # copy_ rather than aliasing: torch may hand over stride-0 or non-contiguous gradients
            wp.to_torch(out.grad).copy_(grad_out)
            tape.backward()
            grad = wp.to_torch(feats_w.grad).clone()
            tape.zero()
        return grad.to(dtype), None, None, None


def render_features_torch(raster: RasterResult, faces, vertex_features: torch.Tensor, *, eps: float = FEATURE_EPS):
    """Torch-differentiable :func:`~artlang_warp.kernels.render_features` (Eq. field_distillation).

    Args:
        raster: visibility of the view (:func:`~artlang_warp.kernels.rasterize`).
        faces: (F, 3) int32 faces (numpy, or a Warp array on the tensor's device).
        vertex_features: (V, D) tensor on the CPU or a CUDA device; the gradient flows back to it.

    Returns:
        (H, W, D) float32 tensor of unit feature vectors (zero at empty pixels).
    """
    return _RenderFeaturesFunction.apply(vertex_features, raster, faces, float(eps))


class _PoolLogSumExpFunction(torch.autograd.Function):
    @staticmethod
    def forward(ctx, queries, features, weights, part_ids, part_count, tau):
        dev = _device_of(queries)
        if not isinstance(features, torch.Tensor) or features.device != queries.device:
            raise KernelError("features must be a torch.Tensor on the same device as queries")
        with _on_torch_stream(queries):
            state = _pooling._pool_forward(queries.detach(), features.detach(), weights, part_ids, part_count, tau, dev)
            result = wp.to_torch(state.pooled).clone()
        ctx.state = state
        ctx.dtypes = (queries.dtype, features.dtype)
        return result

    @staticmethod
    def backward(ctx, grad_out):
        state = ctx.state
        need_q, need_f = ctx.needs_input_grad[0], ctx.needs_input_grad[1]
        Q, D = state.query_count, state.feature_dim
        with _on_torch_stream(grad_out):
            g = wp.from_torch(grad_out.detach().to(torch.float32).contiguous())
            gq, gf = _pooling._pool_backward(state, g, need_q, need_f)
            # slices of torch-owned buffers: the (N, D) feature gradient is not copied
            if gq is not None:
                gq = gq[:Q, :D].to(ctx.dtypes[0])
            if gf is not None:
                gf = gf[:, :D].to(ctx.dtypes[1])
        return gq, gf, None, None, None, None


def pool_logsumexp_torch(
    queries: torch.Tensor,
    features: torch.Tensor,
    weights,
    part_ids,
    part_count: int,
    *,
    tau: float = DEFAULT_GROUNDING.tau_f,
) -> torch.Tensor:
    """Torch-differentiable :func:`~artlang_warp.kernels.pool_logsumexp` (Eq. semantic_score).

    Gradients flow to ``queries`` (Q, D) and ``features`` (N, D, float32 or float16); the kernels run
    on the device of ``queries``. ``weights`` and ``part_ids`` are constants (tensors on that device
    or numpy arrays). Returns a (Q, K) float32 tensor, −inf for empty parts (zero gradient there).
    """
    return _PoolLogSumExpFunction.apply(queries, features, weights, part_ids, int(part_count), float(tau))
