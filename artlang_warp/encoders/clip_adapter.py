"""Adapter for CLIP-family checkpoints on local disk (transformers): dense features and text space.

Dense patch features come from the MaskCLIP value-embedding trick: the image runs through the vision
transformer up to its last block; there the self-attention is replaced by its value path alone
(each patch attends only to itself), the block's residual branch and MLP are dropped, and the result
goes through the post-layernorm and the visual projection into the joint image-text space. The
patch grid is upsampled bilinearly to the image and every pixel normalised. Text features come from
the same checkpoint's text tower and projection, so ``text_encoder`` and the dense maps share one space.

CLIP has no proposal head: proposals come from a proposals JSON file (``read_proposals``) that any
detector or VLM can write, given at construction.

transformers is imported only when an adapter is built.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Sequence

import numpy as np

from ..errors import ArtLangError
from .vlm import Proposal, ProposalSet, ViewImage

__all__ = ["HFCLIPDenseVLM", "CLIPTextEncoder"]

_CLIP_MEAN = (0.48145466, 0.4578275, 0.40821073)
_CLIP_STD = (0.26862954, 0.26130258, 0.27577711)


def _transformers():
    try:
        import transformers
    except ImportError:
        raise ArtLangError("HFCLIPDenseVLM needs transformers (pip install transformers)") from None
    return transformers


class CLIPTextEncoder:
    """The text tower of a CLIP checkpoint as a :class:`~artlang_warp.encoders.text.TextEncoder`."""

    def __init__(self, model, tokenizer, *, name: str, device: str = "cpu"):
        self._model = model
        self._tokenizer = tokenizer
        self._device = device
        self.name = name
        self.dim = int(model.config.projection_dim)
        self._memo: dict[str, np.ndarray] = {}

    def encode(self, texts: Sequence[str]) -> np.ndarray:
        import torch

        texts = [str(t) for t in texts]
        missing = [t for t in dict.fromkeys(texts) if t not in self._memo]
        if missing:
            limit = int(getattr(self._model.config.text_config, "max_position_embeddings", 77))
            tok = self._tokenizer(missing, padding=True, truncation=True, max_length=limit, return_tensors="pt")
            with torch.inference_mode():
                out = self._model.text_model(input_ids=tok["input_ids"].to(self._device),
                                             attention_mask=tok["attention_mask"].to(self._device))
                pooled = out.pooler_output if hasattr(out, "pooler_output") else out[1]
                t = self._model.text_projection(pooled).float()
                t = torch.nn.functional.normalize(t, dim=-1).cpu().numpy()
            self._memo.update(zip(missing, t.astype(np.float32)))
        if not texts:
            return np.zeros((0, self.dim), np.float32)
        return np.stack([self._memo[t] for t in texts])


class HFCLIPDenseVLM:
    """A CLIP-family checkpoint as a dense VLM (see the module docstring).

    Args:
        model_path: folder with a transformers CLIP checkpoint (config.json, weights, tokenizer files,
            optionally preprocessor_config.json for the pixel mean and std); nothing is downloaded.
        device: torch device for the model.
        proposals: a ProposalSet or proposals JSON path that ``propose`` returns.
    """

    def __init__(self, model_path: str | os.PathLike, *, device: str = "cpu", proposals=None):
        tf = _transformers()
        path = Path(model_path)
        if not (path / "config.json").is_file():
            raise ArtLangError(f"no CLIP checkpoint at {path} (config.json missing)")
        try:
            model = tf.CLIPModel.from_pretrained(str(path), local_files_only=True)
            tokenizer = tf.AutoTokenizer.from_pretrained(str(path), local_files_only=True)
        except (OSError, ValueError) as exc:
            raise ArtLangError(f"cannot load the CLIP checkpoint at {path}: {exc}") from None
        mean, std = _CLIP_MEAN, _CLIP_STD
        pre = path / "preprocessor_config.json"
        if pre.is_file():
            try:
                cfg = json.loads(pre.read_text(encoding="utf-8"))
                mean, std = tuple(cfg.get("image_mean", mean)), tuple(cfg.get("image_std", std))
            except (OSError, json.JSONDecodeError):
                pass
        self._setup(model, tokenizer, name=f"clip:{path.name}", device=device, image_mean=mean, image_std=std,
                    proposals=proposals)

    @classmethod
    def from_model(cls, model, tokenizer, *, name: str = "clip", device: str = "cpu", image_mean=_CLIP_MEAN,
                   image_std=_CLIP_STD, proposals=None) -> "HFCLIPDenseVLM":
        """An adapter around an already built ``CLIPModel`` and its tokenizer."""
        self = cls.__new__(cls)
        self._setup(model, tokenizer, name=name, device=device, image_mean=image_mean, image_std=image_std,
                    proposals=proposals)
        return self

    def _setup(self, model, tokenizer, *, name, device, image_mean, image_std, proposals) -> None:
        import torch

        self._model = model.to(device).eval()
        self._device = device
        self.name = name
        self.text_encoder = CLIPTextEncoder(self._model, tokenizer, name=name, device=device)
        self.dim = self.text_encoder.dim
        self._mean = torch.tensor(image_mean, dtype=torch.float32).view(1, 3, 1, 1)
        self._std = torch.tensor(image_std, dtype=torch.float32).view(1, 3, 1, 1)
        self._size = int(model.config.vision_config.image_size)
        self._patch = int(model.config.vision_config.patch_size)
        if proposals is not None and not isinstance(proposals, ProposalSet):
            from .vlm import read_proposals

            proposals = read_proposals(proposals)
        self._proposals = proposals

    # ------------------------------------------------------------------ dense features
    @staticmethod
    def _pixels(image) -> np.ndarray:
        if isinstance(image, ViewImage):
            return image.pixels()
        if hasattr(image, "convert") and hasattr(image, "size"):  # a PIL image
            return np.asarray(image.convert("RGB"))
        a = np.asarray(image)
        if a.ndim != 3 or a.shape[2] not in (3, 4):
            raise ArtLangError(f"expected an (H, W, 3) RGB image, got shape {a.shape}")
        return a[..., :3]

    def patch_features(self, image) -> np.ndarray:
        """(g, g, d) float32 unit MaskCLIP features of the g × g patch grid."""
        import torch

        rgb = self._pixels(image)
        x = torch.from_numpy(np.ascontiguousarray(rgb)).float()
        if rgb.dtype == np.uint8 or x.max() > 1.5:
            x = x / 255.0
        x = x.permute(2, 0, 1)[None]
        x = torch.nn.functional.interpolate(x, size=(self._size, self._size), mode="bilinear", align_corners=False,
                                            antialias=True)
        x = ((x - self._mean) / self._std).to(self._device)
        vm = self._model.vision_model
        with torch.inference_mode():
            out = vm(pixel_values=x, output_hidden_states=True)
            h = out.hidden_states[-2]  # input of the last encoder block
            last = vm.encoder.layers[-1]
            v = last.self_attn.out_proj(last.self_attn.v_proj(last.layer_norm1(h)))
            f = self._model.visual_projection(vm.post_layernorm(v))[0, 1:]
            f = torch.nn.functional.normalize(f.float(), dim=-1)
        g = self._size // self._patch
        return f.reshape(g, g, -1).cpu().numpy()

    def encode_dense(self, image) -> np.ndarray:
        """(H, W, d) float32 unit features: the patch features upsampled bilinearly to the image."""
        import torch

        H, W = self._pixels(image).shape[:2]
        f = torch.from_numpy(self.patch_features(image)).permute(2, 0, 1)[None]
        up = torch.nn.functional.interpolate(f, size=(H, W), mode="bilinear", align_corners=False)[0]
        up = torch.nn.functional.normalize(up.permute(1, 2, 0), dim=-1)
        return np.ascontiguousarray(up.numpy(), dtype=np.float32)

    # ------------------------------------------------------------------ proposals
    def propose(self, image) -> list[Proposal]:
        """The proposals of the file given at construction (CLIP itself proposes nothing)."""
        if self._proposals is None:
            raise ArtLangError(f"{self.name} has no proposal head: give a proposals JSON file "
                               "(HFCLIPDenseVLM(..., proposals=FILE) or artlang label --proposals FILE)")
        size = self._pixels(image).shape[1::-1] if not isinstance(image, ViewImage) else image.size
        if tuple(size) != tuple(self._proposals.image_size):
            raise ArtLangError(f"the proposals are for a {self._proposals.image_size} image, this one is {tuple(size)}")
        return list(self._proposals.proposals)
