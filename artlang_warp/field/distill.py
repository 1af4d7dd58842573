"""Dense feature distillation through the differentiable rasterizer (Eq. field_distillation).

The field f_θ assigns every surface sample x (:mod:`artlang_warp.field.samples`) a feature in the
VLM's text space. K orbit views c of the asset at rest are rasterized once (visibility is fixed); the
rendered feature of pixel u is F̂_c(u) = norm(Σ_x w_cux f_θ(x)) with the rasterizer's barycentric
weights w, and θ minimises the cosine loss against the VLM's dense maps F_c,

    L(θ) = (1 / |U|) Σ_c Σ_{u∈U_c} (1 − ⟨F̂_c(u), F_c(u)⟩),

over U_c, the pixels where both the asset and a VLM feature are present. Adam (lr 1e-3 by default,
``FieldConfig.lr``) runs until the loss plateaus: it stops when the mean loss of the last
``window`` steps improves on the window before by less than ``tol`` (relative), or at
``FieldConfig.max_steps``. The stored features are the unit rows of θ (Eq. factorized_field).

Two renderers compute the same F̂: ``"warp"`` runs the Warp feature-rendering kernels every step
(:func:`artlang_warp.kernels.render_features_torch`), whose cost grows with H·W·d for every view;
``"sparse"`` builds the same weights w_cux once, from the rasterizer's face ids and barycentrics, as a
sparse matrix over the masked pixels only and renders by sparse products (scipy on the CPU, torch on
CUDA), which is what a 2-core CPU can afford. ``"auto"`` takes Warp on CUDA and sparse on the CPU;
the tests check that both give the same loss and gradient.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..asset.model import Asset
from ..config import DEFAULT_FIELD, FieldConfig
from ..encoders.vlm import ViewImage, VisionLanguageModel
from ..errors import ArtLangError
from .prototypes import fill_unseen, field_prototypes, sample_visibility
from .samples import FieldSamples, field_samples, view_cameras

__all__ = ["RENDERERS", "DistillResult", "distill_field", "field_arrays", "ViewTargets", "view_targets"]

RENDERERS = ("auto", "warp", "sparse")

_EPS = 1e-8  # the rasterizer's norm ε (FEATURE_EPS)


@dataclass
class ViewTargets:
    """One distillation view: the sample mesh's visibility and the VLM's targets on its pixels."""

    raster: object
    """RasterResult of the sample mesh."""
    mask: np.ndarray
    """(H, W) bool: pixels in U_c (asset visible and a VLM feature present)."""
    targets: np.ndarray
    """(|U_c|, d) float32 unit VLM features F_c(u) of the masked pixels, row-major order."""


@dataclass
class DistillResult:
    """A distilled field and how it was obtained."""

    samples: FieldSamples
    """The samples the field lives on."""
    features: np.ndarray
    """(N, d) float32 unit features (unseen samples filled with their part's prototype)."""
    weights: np.ndarray
    """(N,) float32 area weights a_x (zero for parts no view saw)."""
    visibility: np.ndarray
    """(N,) float32 fraction of views in which each sample received a target."""
    prototypes: np.ndarray
    """(P, d) float32 part prototypes (Eq. part_prototype), rows in ``samples.part_names`` order."""
    losses: list[float] = field(repr=False)
    """Loss L(θ) per step."""
    steps: int = 0
    """Steps taken."""
    converged: bool = False
    """True when the plateau rule stopped it (False: the step budget did)."""
    seconds: float = 0.0
    """Wall time of the optimisation (rendering targets excluded), seconds."""
    setup_seconds: float = 0.0
    """Wall time of sampling, rasterizing and querying the VLM, seconds."""
    renderer: str = "sparse"
    """Renderer that ran ("warp" or "sparse")."""
    device: str = "cpu"
    """Device it ran on."""
    views: int = 0
    """Number of views K."""

    def summary(self) -> dict:
        return {"samples": self.samples.count, "views": self.views, "steps": self.steps,
                "converged": self.converged, "loss_first": self.losses[0] if self.losses else None,
                "loss_final": self.losses[-1] if self.losses else None, "seconds": round(self.seconds, 3),
                "setup_seconds": round(self.setup_seconds, 3), "renderer": self.renderer, "device": self.device}


def view_targets(asset: Asset, samples: FieldSamples, vlm: VisionLanguageModel, cameras, *, device=None,
                 state=None) -> list[ViewTargets]:
    """Rasterize the sample mesh in every camera and ask the VLM for the dense targets."""
    from ..kernels import rasterize

    pts = samples.posed(asset, state)
    out = []
    for cam in cameras:
        raster = rasterize(pts, samples.faces, cam, face_part_ids=samples.face_part_ids, device=device)
        dense = np.asarray(vlm.encode_dense(ViewImage(camera=cam, asset=asset, state=state, device=device)))
        if dense.shape[:2] != (cam.height, cam.width) or dense.ndim != 3:
            raise ArtLangError(f"{vlm.name}: encode_dense gave shape {dense.shape}, expected "
                               f"({cam.height}, {cam.width}, d)")
        norms = np.linalg.norm(dense, axis=-1)
        mask = raster.coverage & (norms > 1e-6)
        t = dense[mask] / norms[mask][:, None]
        out.append(ViewTargets(raster=raster, mask=mask, targets=t.astype(np.float32)))
    return out


def _sparse_weights(views: list[ViewTargets], faces: np.ndarray, count: int):
    """The weights w_cux of every masked pixel of every view as one scipy CSR matrix (Σ|U_c|, N)."""
    import scipy.sparse as sp

    rows, cols, vals, off = [], [], [], 0
    for v in views:
        fid = v.raster.face_id[v.mask]
        bary = v.raster.bary[v.mask]
        m = len(fid)
        rows.append(np.repeat(np.arange(off, off + m), 3))
        cols.append(np.asarray(faces)[fid].reshape(-1))
        vals.append(bary.reshape(-1))
        off += m
    if not rows:
        return sp.csr_matrix((0, count), dtype=np.float32)
    return sp.csr_matrix((np.concatenate(vals).astype(np.float32), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(off, count), dtype=np.float32)


def _sparse_cosine_loss(W, targets: np.ndarray, torch):
    """θ ↦ L(θ) on the CPU with the weights as a scipy CSR matrix and a hand-written backward.

    With r = Wθ, f̂ = r / max(‖r‖, ε) and L = 1 − Σ⟨f̂, t⟩ / |U|:
    ∂L/∂r = −(t − f̂⟨f̂, t⟩) / (max(‖r‖, ε) |U|) (for ‖r‖ > ε; the clamped branch gives −t / (ε|U|)),
    and ∂L/∂θ = Wᵀ ∂L/∂r.
    """
    WT = W.T.tocsr()
    total = max(len(targets), 1)

    class _Loss(torch.autograd.Function):
        @staticmethod
        def forward(ctx, theta):
            r = W @ theta.detach().numpy()
            sq = np.einsum("ij,ij->i", r, r)
            clamped = sq < _EPS * _EPS
            n = np.sqrt(np.maximum(sq, _EPS * _EPS))[:, None].astype(np.float32)
            f = r
            f /= n
            dots = np.einsum("ij,ij->i", f, targets)
            ctx.saved = (f, n, dots, clamped)
            return torch.tensor(1.0 - float(dots.sum()) / total, dtype=torch.float32)

        @staticmethod
        def backward(ctx, g):
            f, n, dots, clamped = ctx.saved
            gr = f
            gr *= -dots[:, None]  # f is not needed after this backward: reuse its memory
            gr += targets
            if clamped.any():
                gr[clamped] = targets[clamped]
            gr *= (np.float32(-float(g) / total) / n)
            ctx.saved = None
            return torch.from_numpy(WT @ gr)

    return _Loss.apply


def _loss_fn(views: list[ViewTargets], faces: np.ndarray, count: int, renderer: str, torch, tdev):
    """θ ↦ L(θ) for the chosen renderer."""
    targets_np = np.ascontiguousarray(np.concatenate([v.targets for v in views]), dtype=np.float32)
    total = max(len(targets_np), 1)
    if renderer == "sparse":
        W = _sparse_weights(views, faces, count)
        if tdev.type == "cpu":
            return _sparse_cosine_loss(W, targets_np, torch)
        Wt = torch.sparse_csr_tensor(torch.from_numpy(W.indptr.astype(np.int64)),
                                     torch.from_numpy(W.indices.astype(np.int64)),
                                     torch.from_numpy(W.data), size=W.shape).to(tdev)
        targets = torch.from_numpy(targets_np).to(tdev)

        def loss(theta):
            raw = Wt @ theta
            feat = raw / torch.sqrt(torch.clamp((raw * raw).sum(1, keepdim=True), min=_EPS * _EPS))
            return 1.0 - (feat * targets).sum() / total

        return loss
    from ..kernels import render_features_torch

    targets = torch.from_numpy(targets_np).to(tdev)
    faces_ro = np.ascontiguousarray(faces, dtype=np.int32)
    faces_ro.setflags(write=False)  # lets the renderer keep its uploaded copy between steps
    masks = [torch.from_numpy(v.mask).to(tdev) for v in views]

    def loss(theta):
        feat = torch.cat([render_features_torch(v.raster, faces_ro, theta)[m] for v, m in zip(views, masks)])
        return 1.0 - (feat * targets).sum() / total

    return loss


def distill_field(asset: Asset, vlm: VisionLanguageModel, *, views: int | None = None,
                  samples: FieldSamples | None = None, sample_count: int = 4096, image_size: int | None = None,
                  steps: int | None = None, config: FieldConfig = DEFAULT_FIELD, device=None, renderer: str = "auto",
                  window: int = 25, tol: float = 1e-3, seed: int = 0,
                  progress: Callable[[int, float], None] | bool | None = None) -> DistillResult:
    """Distill the VLM's dense features into a field over the asset's surface samples (see the module docstring).

    Args:
        asset: the asset (rendered at rest).
        vlm: the dense VLM; its ``text_encoder`` is the field's text space.
        views: orbit views K (default ``config.views``).
        samples: the samples (default ``field_samples(asset, count=sample_count)``).
        image_size: side of the square renders (default ``config.image_size``).
        steps: exact number of Adam steps; None runs until the loss plateaus (at most ``config.max_steps``).
        device: "cpu" (default) or "cuda[:N]"; the optimisation and rendering run there.
        renderer: "auto", "warp" or "sparse" (see the module docstring).
        window, tol: the plateau rule.
        seed: seeds the initial θ.
        progress: True for a tqdm bar, or a callable ``(step, loss)``.
    """
    import torch

    from ..kernels import resolve_device

    if renderer not in RENDERERS:
        raise ArtLangError(f"renderer must be one of {RENDERERS}, got {renderer!r}")
    if steps is not None and steps < 1:
        raise ArtLangError(f"steps must be >= 1, got {steps}")
    wdev = resolve_device(device)
    tdev = torch.device("cpu") if wdev.is_cpu else torch.device(f"cuda:{wdev.ordinal}")
    if renderer == "auto":
        renderer = "sparse" if wdev.is_cpu else "warp"
    t0 = time.perf_counter()
    K = int(views or config.views)
    size = int(image_size or config.image_size)
    if samples is None:
        samples = field_samples(asset, count=sample_count)
    cams = view_cameras(asset, K, size=size)
    vt = view_targets(asset, samples, vlm, cams, device=wdev)
    N, d = samples.count, int(vlm.dim)
    setup = time.perf_counter() - t0

    gen = torch.Generator().manual_seed(int(seed))
    theta = (0.01 * torch.randn(N, d, generator=gen)).to(tdev).requires_grad_(True)
    opt = torch.optim.Adam([theta], lr=config.lr)
    loss_fn = _loss_fn(vt, samples.faces, N, renderer, torch, tdev)
    budget = int(steps) if steps is not None else int(config.max_steps)
    bar = None
    if progress is True:
        from tqdm.auto import tqdm

        bar = tqdm(total=budget, desc="distill", unit="step", leave=False)
    losses: list[float] = []
    converged = False
    t1 = time.perf_counter()
    has_targets = sum(len(v.targets) for v in vt) > 0
    for step in range(budget if has_targets else 0):
        opt.zero_grad(set_to_none=True)
        loss = loss_fn(theta)
        loss.backward()
        opt.step()
        value = float(loss.detach())
        losses.append(value)
        if bar is not None:
            bar.update(1)
            if step % 10 == 0:
                bar.set_postfix(loss=f"{value:.4f}")
        elif callable(progress):
            progress(step, value)
        n = len(losses)
        if steps is None and n >= 2 * window and n % window == 0:
            prev, cur = np.mean(losses[-2 * window:-window]), np.mean(losses[-window:])
            if prev - cur < tol * max(prev, 1e-12):
                converged = True
                break
    if tdev.type == "cuda":
        torch.cuda.synchronize(tdev)
    seconds = time.perf_counter() - t1
    if bar is not None:
        bar.close()

    feats = theta.detach().cpu().numpy()
    feats /= np.maximum(np.linalg.norm(feats, axis=1, keepdims=True), 1e-12)
    vis = sample_visibility([v.raster for v in vt], samples.faces, [v.mask for v in vt], N)
    feats = np.where((vis > 0)[:, None], feats, 0.0).astype(np.float32)
    P = len(samples.part_names)
    protos = field_prototypes(feats, samples.areas, samples.part_ids, P, visibility=vis, device=wdev)
    feats, weights = fill_unseen(feats, samples.areas.astype(np.float32), samples.part_ids, vis, protos)
    return DistillResult(samples=samples, features=feats, weights=weights, visibility=vis, prototypes=protos,
                         losses=losses, steps=len(losses), converged=converged, seconds=seconds,
                         setup_seconds=setup, renderer=renderer, device=str(wdev), views=K)


def field_arrays(result: DistillResult, *, dtype=np.float16) -> dict[str, np.ndarray]:
    """The persistent arrays of a field, under the keys the grounder reads.

    ``field/features`` (N, d) ``dtype``, ``field/weights`` (N,), ``field/part_ids`` (N,) int32,
    ``field/part_names`` (P,) str, ``field/prototypes`` (P, d) float32, plus ``field/points`` (N, 3)
    link-frame positions and ``field/visibility`` (N,).
    """
    s = result.samples
    return {
        "field/features": result.features.astype(dtype),
        "field/weights": result.weights.astype(np.float32),
        "field/part_ids": s.part_ids.astype(np.int32),
        "field/part_names": np.array(s.part_names, dtype=str),
        "field/prototypes": result.prototypes.astype(np.float32),
        "field/points": s.points.astype(np.float32),
        "field/visibility": result.visibility.astype(np.float32),
    }
