"""The factorized semantic-kinematic field: surface samples, open-vocabulary part binding, dense
feature distillation through the Warp rasterizer, part prototypes (Sec. "Semantic-Kinematic Asset
Representation" and "Open-Vocabulary Part Binding").

:func:`label_asset` runs the whole stage on an asset: it binds names from a VLM's proposals on the
reference view, distills the VLM's dense features into a field over area-weighted surface samples,
computes part prototypes, and caches everything in ``asset.arrays`` (keys ``field/features``,
``field/weights``, ``field/part_ids``, ``field/part_names``, ``field/prototypes``) and
``asset.meta["binding"]`` / ``asset.meta["field"]``, so that grounding only loads them.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from .binding import (
    BINDING_COSTS,
    BindingResult,
    NamingScore,
    PartBinding,
    apply_binding,
    bind_parts,
    choose_reference_view,
    naming_accuracy,
    static_base,
)
from .distill import RENDERERS, DistillResult, distill_field, field_arrays
from .prototypes import field_prototypes, sample_visibility
from .samples import FieldSamples, field_samples, view_cameras

if TYPE_CHECKING:  # pragma: no cover
    from ..asset.model import Asset
    from ..encoders.text import TextEncoder
    from ..encoders.vlm import ProposalSet, VisionLanguageModel
    from ..kernels.raster import Camera

__all__ = [
    "BINDING_COSTS",
    "RENDERERS",
    "BindingResult",
    "DistillResult",
    "FieldSamples",
    "LabelReport",
    "NamingScore",
    "PartBinding",
    "apply_binding",
    "bind_parts",
    "choose_reference_view",
    "distill_field",
    "field_arrays",
    "field_prototypes",
    "field_samples",
    "label_asset",
    "naming_accuracy",
    "sample_visibility",
    "static_base",
    "view_cameras",
]


@dataclass
class LabelReport:
    """What :func:`label_asset` did."""

    binding: BindingResult
    """The matches (reference camera, proposals, per-part bindings)."""
    distill: DistillResult | None
    """The distillation, or None when it was skipped."""
    naming: NamingScore | None = None
    """Naming accuracy against the asset's ground-truth nouns, when it has any."""
    seconds: dict = field(default_factory=dict)
    """Wall time per stage ("binding", "distill"), seconds."""

    @property
    def camera(self) -> "Camera":
        """The reference view's camera."""
        return self.binding.camera

    @property
    def reference_view(self) -> int | None:
        return self.binding.reference_view

    @property
    def matches(self) -> dict[str, str]:
        """{part: phrase} of the matched parts."""
        return {n: b.phrase for n, b in self.binding.parts.items() if b.matched}

    @property
    def unmatched(self) -> list[str]:
        return self.binding.unmatched

    def to_json(self) -> dict:
        doc = {"binding": self.binding.to_json(), "seconds": {k: round(v, 3) for k, v in self.seconds.items()}}
        if self.naming is not None:
            doc["naming"] = self.naming.to_json()
        if self.distill is not None:
            doc["distill"] = self.distill.summary()
        return doc


def _proposal_set(proposals) -> "ProposalSet":
    from ..encoders.vlm import ProposalSet, read_proposals
    from ..errors import ArtLangError

    if isinstance(proposals, ProposalSet):
        return proposals
    if isinstance(proposals, (str, os.PathLike)):
        return read_proposals(proposals)
    raise ArtLangError("proposals must be a ProposalSet or the path of a proposals JSON file "
                       "(bare boxes need the camera that took them)")


def label_asset(asset: "Asset", *, vlm: "VisionLanguageModel | None" = None, proposals=None, views: int = 8,
                noise: str = "default", seed: int = 0, distill: bool = True, steps: int | None = None,
                device: str = "cpu", encoder: "TextEncoder | None" = None, progress: bool = True,
                cost: str = "centroid", image_size: int | None = None, binding_size: int = 256,
                sample_count: int = 4096, renderer: str = "auto") -> LabelReport:
    """Bind part names and distill the semantic field into ``asset`` (in place); returns the report.

    Args:
        asset: the asset; parts get ``label`` (bound noun or "part"), ``attributes["phrase"]`` and
            ``attributes["binding"]``; ``raw_label`` is kept.
        vlm: the vision-language model; default a :class:`~artlang_warp.encoders.vlm.SimulatedVLM`
            of the asset's ground-truth labels at noise level ``noise`` and ``seed``.
        proposals: a :class:`~artlang_warp.encoders.vlm.ProposalSet` or the path of a proposals JSON
            file; its camera is the reference view. Default: the VLM's proposals on the orbit view
            that sees the most movable-part area.
        views: orbit views K, for the reference-view choice and the distillation.
        noise, seed: the simulated VLM's noise level and seed (ignored when ``vlm`` is given).
        distill: also distill the dense field (Eq. field_distillation) and prototypes.
        steps: exact Adam steps; None runs until the loss plateaus.
        device: "cpu" or "cuda[:N]" for rasterization and distillation.
        encoder: the text encoder (default: the VLM's, else the default MiniLM); the grounder must use
            the same one, whose name is recorded in ``asset.meta["field"]["encoder"]``.
        progress: show a tqdm bar during distillation.
        cost: binding cost, one of ``BINDING_COSTS``.
        image_size: side of the distillation renders (default ``FieldConfig.image_size``).
        binding_size: side of the reference-view render the proposals are made on.
        sample_count: about how many surface samples carry the field.
        renderer: distillation renderer, one of ``RENDERERS``.
    """
    from ..encoders.text import default_text_encoder
    from ..encoders.vlm import SimulatedVLM, ViewImage, part_terms
    from ..errors import ArtLangError

    truth = {n: t.noun for n, t in part_terms(asset).items()}
    if vlm is None:
        vlm = SimulatedVLM(asset, encoder=encoder or default_text_encoder(), noise=noise, seed=seed)
    enc = encoder or vlm.text_encoder
    if enc.dim != vlm.dim:
        raise ArtLangError(f"encoder {enc.name} ({enc.dim}-d) does not share the VLM's {vlm.dim}-d text space")
    t0 = time.perf_counter()
    if proposals is None:
        cams = view_cameras(asset, views, size=binding_size)
        ref, all_views = choose_reference_view(asset, cams, device=device)
        view = all_views[ref]
        props = vlm.propose(view)
    else:
        ps = _proposal_set(proposals)
        ref, props = None, ps.proposals
        view = ViewImage(camera=ps.camera, asset=asset, state=ps.state, device=device)
    dense = vlm.encode_dense(view) if cost == "feature" else None
    result = bind_parts(asset, props, view, cost=cost, dense=dense, encoder=enc, reference_view=ref)
    apply_binding(asset, result)
    t1 = time.perf_counter()
    naming = naming_accuracy(result, truth) if truth else None
    dres = None
    if distill:
        dres = distill_field(asset, vlm, views=views, steps=steps, device=device, image_size=image_size,
                             sample_count=sample_count, seed=seed, renderer=renderer, progress=progress)
        asset.arrays.update(field_arrays(dres))
    t2 = time.perf_counter()
    report = LabelReport(binding=result, distill=dres, naming=naming,
                         seconds={"binding": t1 - t0, "distill": t2 - t1})
    meta = result.to_json()
    if naming is not None:
        meta["naming"] = naming.to_json()
    asset.meta["binding"] = meta
    if dres is not None:
        asset.meta["field"] = {"encoder": enc.name, "dim": int(vlm.dim), "vlm": vlm.name, **dres.summary()}
    asset.__dict__.pop("_scene_cache", None)
    return report
