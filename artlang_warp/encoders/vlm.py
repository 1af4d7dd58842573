"""Vision-language models behind one interface: dense features and part proposals in a text space.

A VLM answers two questions about an image (Sec. "Open-Vocabulary Part Binding"):

* ``encode_dense(image) -> (H, W, d)``: one unit feature per pixel in the text space of its
  ``text_encoder`` (zero where it sees nothing), the targets F_c of Eq. field_distillation;
* ``propose(image) -> [Proposal]``: named boxes, the b_j and phrases of Eq. proposal_cost.

:class:`SimulatedVLM` is the offline default for assets whose parts carry ground-truth labels
(procedural assets, PartNet-Mobility). It stands in for the seed's FG-CLIP2 dense features and its
proposal VLM on machines without model weights: it renders the view with the Warp rasterizer and
answers from the labels, degraded by a seeded noise model (:class:`NoiseConfig`). Its numbers measure
the binding and distillation machinery, not a real VLM's perception.
:class:`~artlang_warp.encoders.clip_adapter.HFCLIPDenseVLM` is the adapter for real CLIP-family
checkpoints; any detector can supply proposals through the JSON format of :func:`read_proposals`.
"""

from __future__ import annotations

import math
import re
import zlib
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Protocol, Sequence, runtime_checkable

import numpy as np

from ..config import LIMITS
from ..errors import ArtLangError
from ..io import read_json_file
from .text import TextEncoder, default_text_encoder

if TYPE_CHECKING:  # pragma: no cover
    from ..asset.model import Asset
    from ..kernels.raster import Camera, RasterResult

__all__ = [
    "Proposal",
    "ViewImage",
    "VisionLanguageModel",
    "NoiseConfig",
    "NOISE_LEVELS",
    "noise_config",
    "PartTerms",
    "part_terms",
    "head_noun",
    "category_words",
    "CONFUSABLE_NOUNS",
    "GENERIC_LABEL",
    "SimulatedVLM",
    "ProposalSet",
    "read_proposals",
    "proposals_from_json",
    "write_proposals",
    "camera_to_json",
    "camera_from_json",
]

GENERIC_LABEL = "part"
"""Label of a part that no proposal named: generic, never a guessed noun."""

CONFUSABLE_NOUNS: dict[str, tuple[str, ...]] = {
    "door": ("drawer", "lid"),
    "drawer": ("door", "tray"),
    "lid": ("door", "cover"),
    "seat": ("lid",),
    "knob": ("button", "dial"),
    "button": ("knob", "switch"),
    "dial": ("knob", "button"),
    "handle": ("knob", "lever"),
    "lever": ("handle", "switch"),
    "switch": ("button", "lever"),
    "rack": ("drawer", "shelf"),
    "shelf": ("rack", "drawer"),
    "wheel": ("knob",),
    "leg": ("handle",),
    "blade": ("lid",),
    "lens": ("knob", "button"),
    "pedal": ("lever",),
}
"""Nouns a proposal VLM mistakes for each other (door↔drawer, lid↔door, knob↔button...)."""

_SPURIOUS_NOUNS = ("panel", "frame", "hinge", "shadow", "edge", "corner")

_HEAD_SPLIT = re.compile(r"\b(?:with|of|for|and|on|in|from|that|featuring|showing)\b")


def head_noun(phrase: str) -> str:
    """The head noun of a part phrase: last word before its first preposition, singular.

    "white freezer door with a bar handle" → "door", "handle of the second drawer" → "handle",
    "black metal knob-style handle" → "handle", "" → "".
    """
    from ..language.lexicon import singular

    seg = _HEAD_SPLIT.split(str(phrase).lower(), maxsplit=1)[0]
    words = re.findall(r"[a-z]+", seg)
    if not words:
        return ""
    return singular(words[-1])[0]


# ------------------------------------------------------------------------------------ data types
@dataclass(frozen=True)
class Proposal:
    """One named box from a proposal model, in the pixel coordinates of its image."""

    phrase: str
    """What the model called the region ("oak cabinet door with a bar handle")."""
    box_xyxy: tuple[float, float, float, float]
    """(x0, y0, x1, y1) pixels, x right, y down; pixel centres at integers (OpenCV), so the box of
    columns c0..c1 is (c0 − 0.5, ·, c1 + 0.5, ·)."""
    score: float
    """Confidence in [0, 1]."""

    @property
    def center(self) -> np.ndarray:
        """(2,) box centre (x, y), pixels: the b_j of Eq. proposal_cost."""
        x0, y0, x1, y1 = self.box_xyxy
        return np.array([(x0 + x1) / 2.0, (y0 + y1) / 2.0])

    @property
    def diagonal(self) -> float:
        """Box diagonal, pixels."""
        x0, y0, x1, y1 = self.box_xyxy
        return float(math.hypot(x1 - x0, y1 - y0))

    @property
    def noun(self) -> str:
        return head_noun(self.phrase)

    def to_json(self) -> dict:
        return {"phrase": self.phrase, "box_xyxy": [float(v) for v in self.box_xyxy], "score": float(self.score)}


@dataclass
class ViewImage:
    """An image of an asset together with the camera that took it.

    Real VLMs look at ``rgb`` only; the simulated one uses ``camera`` and ``state`` to render the
    asset it was built for. ``pixels()`` renders the RGB picture on first use when none was given.
    """

    camera: "Camera"
    """The camera (OpenCV convention), in the asset's base frame."""
    asset: "Asset | None" = None
    """The asset in view, needed to render ``rgb`` lazily and by the simulated VLM."""
    state: dict[str, float] | None = None
    """Joint configuration of the asset (None: rest)."""
    rgb: np.ndarray | None = None
    """(H, W, 3) uint8 picture, or None until ``pixels()`` renders it."""
    device: Any = None
    """Warp device used for lazy rendering."""
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) pixels."""
        return self.camera.width, self.camera.height

    def posed_mesh(self):
        """(vertices, faces int32, face part index) of the asset at ``state``, cached."""
        if "mesh" not in self._cache:
            if self.asset is None:
                raise ArtLangError("this view has no asset to render")
            v, f, ids = self.asset.graph.posed_mesh(self.state)
            self._cache["mesh"] = (v, np.ascontiguousarray(f, dtype=np.int32), ids.astype(np.int32))
        return self._cache["mesh"]

    def raster(self) -> "RasterResult":
        """Visibility buffers of the asset in this view (part ids index ``asset.graph.part_names``)."""
        if "raster" not in self._cache:
            from ..kernels import rasterize

            v, f, ids = self.posed_mesh()
            self._cache["raster"] = rasterize(v, f, self.camera, face_part_ids=ids, device=self.device)
        return self._cache["raster"]

    def pixels(self) -> np.ndarray:
        """(H, W, 3) uint8 RGB picture (rendered with ``render_rgb`` when none was given)."""
        if self.rgb is None:
            from ..kernels import render_rgb

            v, f, ids = self.posed_mesh()
            self.rgb = render_rgb(v, f, self.camera, face_part_ids=ids, device=self.device, raster=self.raster())
        return self.rgb


@runtime_checkable
class VisionLanguageModel(Protocol):
    """Dense features and proposals in the text space of ``text_encoder``."""

    name: str
    dim: int
    text_encoder: TextEncoder

    def encode_dense(self, image) -> np.ndarray:
        """(H, W, dim) float32 unit features per pixel of ``image`` (zero rows where it sees nothing)."""
        ...

    def propose(self, image) -> list[Proposal]:
        """Named boxes in ``image``'s pixel coordinates."""
        ...


# ------------------------------------------------------------------------------------ noise model
@dataclass(frozen=True)
class NoiseConfig:
    """Knobs of the simulated VLM's seeded noise model; every probability is per part per view."""

    miss_rate: float = 0.0
    """Probability that a visible labelled part gets no proposal."""
    spurious_rate: float = 0.0
    """Mean (Poisson) number of spurious proposals per view: a random box inside the object's image
    with a distractor noun (a confusable noun of a noun present, or panel/frame/hinge...)."""
    mislabel_rate: float = 0.0
    """Probability that a proposal's noun is replaced by a confusable one (``CONFUSABLE_NOUNS``)."""
    box_jitter: float = 0.0
    """Standard deviation of each box coordinate's offset, as a fraction of the box's width/height."""
    duplicate_rate: float = 0.0
    """Probability that a part with a visible same-noun sibling gets a second, more jittered copy of
    its proposal (score × 0.8), as detectors do on rows of identical drawers."""
    feature_noise: float = 0.0
    """σ of the white Gaussian noise added to each unit dense feature (norm ≈ σ), after which the
    feature is renormalised: a pixel's expected cosine to its clean feature is ≈ 1/√(1 + σ²)."""
    feature_confusion: float = 0.0
    """Probability that a part's dense features in a view carry a confusable noun's phrase."""
    boundary_blur: float = 0.0
    """σ, in pixels, of the Gaussian blur of the dense map (mixes features across part boundaries;
    the background stays empty)."""
    min_pixels: int = 4
    """Parts covering fewer pixels than this are not proposed (too small to detect)."""

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ArtLangError(f"NoiseConfig.{f.name} must be a finite number >= 0, got {v!r}")
        for name in ("miss_rate", "mislabel_rate", "duplicate_rate", "feature_confusion"):
            if getattr(self, name) > 1:
                raise ArtLangError(f"NoiseConfig.{name} is a probability, got {getattr(self, name)}")


NOISE_LEVELS: dict[str, NoiseConfig] = {
    "none": NoiseConfig(),
    "default": NoiseConfig(miss_rate=0.1, spurious_rate=0.5, mislabel_rate=0.1, box_jitter=0.05,
                           duplicate_rate=0.15, feature_noise=0.5, feature_confusion=0.05, boundary_blur=1.0),
    "heavy": NoiseConfig(miss_rate=0.25, spurious_rate=2.0, mislabel_rate=0.25, box_jitter=0.15,
                         duplicate_rate=0.4, feature_noise=1.0, feature_confusion=0.15, boundary_blur=2.0),
}
"""The three documented levels: "none" (perfect oracle), "default", "heavy"."""


def noise_config(noise: str | NoiseConfig | None) -> NoiseConfig:
    """A NoiseConfig from a level name ("none", "default", "heavy") or a config (None: default)."""
    if noise is None:
        return NOISE_LEVELS["default"]
    if isinstance(noise, NoiseConfig):
        return noise
    key = str(noise).strip().lower()
    if key not in NOISE_LEVELS:
        raise ArtLangError(f"noise level must be one of {', '.join(NOISE_LEVELS)}, got {noise!r}")
    return NOISE_LEVELS[key]


# ------------------------------------------------------------------------------------ ground truth
@dataclass(frozen=True)
class PartTerms:
    """Ground-truth language of one part, as the simulated VLM knows it."""

    noun: str
    """Bare noun ("door")."""
    phrase: str
    """Fine-grained phrase ("oak cabinet door with a bar handle")."""


def category_words(asset: "Asset") -> str:
    """The asset's category as lowercase words ("StorageFurniture" → "storage furniture")."""
    cat = str(asset.meta.get("category") or "")
    return " ".join(w.lower() for w in re.findall(r"[A-Z]?[a-z]+|[A-Z]+(?![a-z])", cat.replace("_", " ")))


def part_terms(asset: "Asset") -> dict[str, PartTerms]:
    """Ground-truth noun and phrase of every labelled part with geometry.

    Sources, first found: the procedural ``meta["nouns"]``/``meta["fine_labels"]``, the part's
    ``attributes["noun"]``/``["fine_label"]``, else its label (for a part already bound: the label it
    had before, or its normalised raw label) with the category in front ("refrigerator door").
    Unlabelled parts are absent.
    """
    g = asset.graph
    nouns = asset.meta.get("nouns") or {}
    fines = asset.meta.get("fine_labels") or {}
    cat = category_words(asset)
    out = {}
    from ..asset.labels import normalize_label

    for name, p in g.parts.items():
        if not p.has_geometry:
            continue
        label = p.label
        if "binding" in p.attributes:  # the label came from a binding: use what the source said
            label = p.attributes.get("label_before_binding") or (normalize_label(p.raw_label) if p.raw_label else None)
        noun = nouns.get(name) or p.attributes.get("noun") or (head_noun(label) if label else "")
        if not noun or noun == GENERIC_LABEL:
            continue
        phrase = fines.get(name) or p.attributes.get("fine_label")
        if not phrase:
            phrase = label or noun
            if cat and not any(w in phrase.split() for w in cat.split()):
                phrase = f"{cat} {phrase}"
        out[name] = PartTerms(noun=str(noun), phrase=str(phrase))
    return out


def _swap_noun(phrase: str, old: str, new: str) -> str:
    """The phrase with its head noun ``old`` replaced by ``new`` (or ``new`` alone)."""
    head = _HEAD_SPLIT.split(phrase, maxsplit=1)[0]
    hits = list(re.finditer(rf"\b{re.escape(old)}s?\b", head, flags=re.IGNORECASE))
    if not hits:
        return new
    m = hits[-1]
    return phrase[: m.start()] + new + phrase[m.end():]


# ------------------------------------------------------------------------------------ simulated VLM
class SimulatedVLM:
    """Ground-truth stand-in for a dense VLM and a proposal VLM (see the module docstring).

    Dense features: pixel u showing part k gets ψ(phrase_k) (the text embedding of its fine-grained
    label), Gaussian-blurred across part boundaries and perturbed by calibrated noise; proposals:
    one per visible labelled part, its box the bounding box of the part's visible pixels, then
    degraded by :class:`NoiseConfig`. All randomness is drawn from ``seed`` and the camera, so the
    same view always gives the same answer.
    """

    def __init__(self, asset: "Asset", *, encoder: TextEncoder | None = None,
                 noise: str | NoiseConfig | None = "default", seed: int = 0,
                 terms: Mapping[str, PartTerms] | None = None):
        self.asset = asset
        self.text_encoder = encoder if encoder is not None else default_text_encoder()
        self.noise = noise_config(noise)
        self.seed = int(seed)
        self.terms = dict(part_terms(asset) if terms is None else terms)
        self.dim = int(self.text_encoder.dim)
        self.name = f"simulated-vlm[{self.text_encoder.name}]"
        self._names = asset.graph.part_names
        phrases = sorted({t.phrase for t in self.terms.values()}
                         | {self._confused_phrase(t, alt) for t in self.terms.values()
                            for alt in CONFUSABLE_NOUNS.get(t.noun, ())})
        vecs = self.text_encoder.encode(phrases) if phrases else np.zeros((0, self.dim), np.float32)
        self._vec = {p: np.asarray(v, np.float32) for p, v in zip(phrases, vecs)}

    @staticmethod
    def _confused_phrase(t: PartTerms, alt: str) -> str:
        return _swap_noun(t.phrase, t.noun, alt)

    # ------------------------------------------------------------------ views
    def view(self, camera: "Camera", *, state: Mapping[str, float] | None = None, device=None) -> ViewImage:
        """A :class:`ViewImage` of this VLM's asset."""
        return ViewImage(camera=camera, asset=self.asset, state=None if state is None else dict(state), device=device)

    def _check_view(self, image) -> ViewImage:
        if not isinstance(image, ViewImage) or image.camera is None:
            raise ArtLangError("SimulatedVLM answers from ground truth and needs a ViewImage with its camera, "
                               f"got {type(image).__name__}")
        if image.asset is None:
            image = replace(image, asset=self.asset, _cache={})
        elif image.asset is not self.asset:
            raise ArtLangError("this SimulatedVLM was built for another asset")
        return image

    def _rng(self, image: ViewImage, stream: int) -> np.random.Generator:
        key = zlib.crc32(np.ascontiguousarray(image.camera.world_to_camera, np.float64).tobytes())
        key = zlib.crc32(np.array([image.camera.width, image.camera.height, image.camera.fx], np.float64).tobytes(), key)
        return np.random.default_rng([self.seed, key, stream])

    def _visible(self, image: ViewImage) -> tuple[np.ndarray, np.ndarray]:
        """(part_id map (H, W), pixel count per part (P,))."""
        ids = image.raster().part_id
        counts = np.bincount(ids[ids >= 0].ravel(), minlength=len(self._names))
        return ids, counts

    # ------------------------------------------------------------------ dense features
    def encode_dense(self, image) -> np.ndarray:
        """(H, W, d) float32: per pixel the (noisy, blurred) embedding of the visible part's phrase."""
        image = self._check_view(image)
        nz = self.noise
        rng = self._rng(image, 1)
        ids, _ = self._visible(image)
        H, W = ids.shape
        table = np.zeros((len(self._names) + 1, self.dim), np.float32)  # last row: background
        for k, name in enumerate(self._names):
            t = self.terms.get(name)
            if t is None:
                continue
            phrase = t.phrase
            alts = CONFUSABLE_NOUNS.get(t.noun, ())
            if alts and nz.feature_confusion > 0 and rng.random() < nz.feature_confusion:
                phrase = self._confused_phrase(t, alts[int(rng.integers(len(alts)))])
            table[k] = self._vec[phrase]
        feats = table[np.where(ids >= 0, ids, len(self._names))]
        covered = np.linalg.norm(feats, axis=-1) > 0
        if nz.boundary_blur > 0 and covered.any():
            from scipy.ndimage import gaussian_filter

            feats = gaussian_filter(feats, sigma=(nz.boundary_blur, nz.boundary_blur, 0), mode="constant")
        feats[~covered] = 0.0
        feats = _unit_rows(feats)
        if nz.feature_noise > 0 and covered.any():
            noise = rng.standard_normal((H, W, self.dim)).astype(np.float32) * (nz.feature_noise / math.sqrt(self.dim))
            feats = np.where(covered[..., None], feats + noise, 0.0).astype(np.float32)
            feats = _unit_rows(feats)
        return feats

    # ------------------------------------------------------------------ proposals
    def propose(self, image) -> list[Proposal]:
        """One proposal per visible labelled part, degraded by the noise model, in shuffled order."""
        image = self._check_view(image)
        nz = self.noise
        rng = self._rng(image, 2)
        ids, counts = self._visible(image)
        H, W = ids.shape
        visible = [k for k, n in enumerate(self._names) if n in self.terms and counts[k] >= max(1, nz.min_pixels)]
        nouns = {k: self.terms[self._names[k]].noun for k in visible}
        out: list[Proposal] = []
        for k in visible:
            t = self.terms[self._names[k]]
            if nz.miss_rate > 0 and rng.random() < nz.miss_rate:
                continue
            phrase = t.phrase
            alts = CONFUSABLE_NOUNS.get(t.noun, ())
            if alts and nz.mislabel_rate > 0 and rng.random() < nz.mislabel_rate:
                phrase = self._confused_phrase(t, alts[int(rng.integers(len(alts)))])
            rows, cols = np.nonzero(ids == k)
            box = (cols.min() - 0.5, rows.min() - 0.5, cols.max() + 0.5, rows.max() + 0.5)
            score = float(np.clip(rng.normal(0.85, 0.08), 0.05, 1.0))
            out.append(Proposal(phrase, _jitter(box, nz.box_jitter, rng, W, H), score))
            siblings = [j for j in visible if j != k and nouns[j] == t.noun]
            if siblings and nz.duplicate_rate > 0 and rng.random() < nz.duplicate_rate:
                out.append(Proposal(phrase, _jitter(box, 2.0 * max(nz.box_jitter, 0.05), rng, W, H), 0.8 * score))
        n_spur = int(rng.poisson(nz.spurious_rate)) if nz.spurious_rate > 0 else 0
        if n_spur and (ids >= 0).any():
            rows, cols = np.nonzero(ids >= 0)
            ox0, oy0, ox1, oy1 = cols.min(), rows.min(), cols.max() + 1, rows.max() + 1
            pool = sorted({alt for n in nouns.values() for alt in CONFUSABLE_NOUNS.get(n, ())}) + list(_SPURIOUS_NOUNS)
            for _ in range(n_spur):
                bw = (ox1 - ox0) * rng.uniform(0.08, 0.35)
                bh = (oy1 - oy0) * rng.uniform(0.08, 0.35)
                x0 = rng.uniform(ox0, max(ox0, ox1 - bw))
                y0 = rng.uniform(oy0, max(oy0, oy1 - bh))
                noun = pool[int(rng.integers(len(pool)))]
                out.append(Proposal(noun, (float(x0), float(y0), float(x0 + bw), float(y0 + bh)),
                                    float(rng.uniform(0.2, 0.6))))
        order = rng.permutation(len(out)) if out else []
        return [out[i] for i in order]


def _unit_rows(x: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(x, axis=-1, keepdims=True)
    return np.where(n > 1e-12, x / np.maximum(n, 1e-12), 0.0).astype(np.float32)


def _jitter(box, frac: float, rng: np.random.Generator, W: int, H: int) -> tuple[float, float, float, float]:
    x0, y0, x1, y1 = (float(v) for v in box)
    if frac > 0:
        w, h = x1 - x0, y1 - y0
        d = rng.normal(0.0, frac, 4) * np.array([w, h, w, h])
        x0, y0, x1, y1 = x0 + d[0], y0 + d[1], x1 + d[2], y1 + d[3]
    x0, x1 = sorted((x0, x1))
    y0, y1 = sorted((y0, y1))
    x0, y0 = max(x0, -0.5), max(y0, -0.5)
    x1, y1 = min(max(x1, x0 + 1.0), W - 0.5), min(max(y1, y0 + 1.0), H - 0.5)
    return (float(x0), float(y0), float(x1), float(y1))


# ------------------------------------------------------------------------------------ proposals JSON
@dataclass
class ProposalSet:
    """Proposals of one image plus the camera that took it (the JSON document of ``read_proposals``)."""

    camera: "Camera"
    """Camera of the image, OpenCV convention, in the asset's base frame; its size is ``image_size``."""
    proposals: list[Proposal]
    """The named boxes."""
    state: dict[str, float] | None = None
    """Joint configuration the asset was in (None: rest)."""

    @property
    def image_size(self) -> tuple[int, int]:
        return self.camera.width, self.camera.height

    def to_json(self) -> dict:
        doc = {"camera": camera_to_json(self.camera), "image_size": [self.camera.width, self.camera.height],
               "proposals": [p.to_json() for p in self.proposals]}
        if self.state:
            doc["state"] = {k: float(v) for k, v in self.state.items()}
        return doc


def camera_to_json(camera: "Camera") -> dict:
    """The camera as JSON: OpenCV intrinsics and the world-to-camera pose (metres)."""
    return {"convention": "opencv", "fx": camera.fx, "fy": camera.fy, "cx": camera.cx, "cy": camera.cy,
            "world_to_camera": [[float(v) for v in row] for row in camera.world_to_camera]}


def _num(x, what: str) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(float(x)):
        raise ArtLangError(f"{what} must be a finite number, got {x!r}")
    return float(x)


def _matrix(x, shape: tuple[int, int], what: str) -> np.ndarray:
    if not isinstance(x, list) or len(x) != shape[0] or not all(isinstance(r, list) and len(r) == shape[1] for r in x):
        raise ArtLangError(f"{what} must be a {shape[0]}x{shape[1]} list of lists of numbers")
    return np.array([[_num(v, what) for v in r] for r in x], dtype=np.float64)


def camera_from_json(doc, image_size) -> "Camera":
    """A Camera from its JSON (``fx, fy, cx, cy`` or ``K``; ``world_to_camera`` or ``camera_to_world``)."""
    from ..kernels.raster import Camera

    if not isinstance(doc, dict):
        raise ArtLangError("'camera' must be an object")
    conv = doc.get("convention", "opencv")
    if conv != "opencv":
        raise ArtLangError(f"camera convention must be 'opencv' (+x right, +y down, +z forward), got {conv!r}")
    if "K" in doc:
        K = _matrix(doc["K"], (3, 3), "camera.K")
        fx, fy, cx, cy = K[0, 0], K[1, 1], K[0, 2], K[1, 2]
    else:
        try:
            fx, fy, cx, cy = (_num(doc[k], f"camera.{k}") for k in ("fx", "fy", "cx", "cy"))
        except KeyError as exc:
            raise ArtLangError(f"camera needs fx, fy, cx, cy (or K); missing {exc.args[0]!r}") from None
    if "world_to_camera" in doc:
        M = _matrix(doc["world_to_camera"], (4, 4), "camera.world_to_camera")
    elif "camera_to_world" in doc:
        M = _matrix(doc["camera_to_world"], (4, 4), "camera.camera_to_world")
        R, t = M[:3, :3], M[:3, 3]
        M = np.eye(4)
        M[:3, :3], M[:3, 3] = R.T, -R.T @ t
    else:
        raise ArtLangError("camera needs a 4x4 'world_to_camera' (or 'camera_to_world') pose")
    R = M[:3, :3]
    if not np.allclose(R @ R.T, np.eye(3), atol=1e-4) or np.linalg.det(R) < 0 or not np.allclose(M[3], [0, 0, 0, 1]):
        raise ArtLangError("camera pose must be a rigid transform (orthonormal rotation, det +1, last row 0 0 0 1)")
    w, h = image_size
    if fx <= 0 or fy <= 0:
        raise ArtLangError("camera focal lengths must be positive")
    return Camera(fx, fy, cx, cy, w, h, M)


def read_proposals(path: str | Path) -> ProposalSet:
    """Read and validate a proposals file (raises ``ArtLangError`` naming the problem).

    Format::

        {"camera": {"fx": 300, "fy": 300, "cx": 127.5, "cy": 127.5,
                    "world_to_camera": [[...], [...], [...], [0, 0, 0, 1]]},   # OpenCV, metres
         "image_size": [256, 256],                                              # [width, height]
         "state": {"joint": 0.0},                                               # optional
         "proposals": [{"phrase": "door", "box_xyxy": [10, 20, 90, 200], "score": 0.9}, ...]}

    The camera may give ``K`` (3×3) instead of fx/fy/cx/cy and ``camera_to_world`` instead of
    ``world_to_camera``. At most ``LIMITS.max_proposals`` proposals; phrases are non-empty strings of
    at most 200 characters; boxes finite with x1 > x0 and y1 > y0; scores in [0, 1].
    """
    path = Path(path)
    doc = read_json_file(path, "proposals", max_bytes=16_000_000)
    try:
        return proposals_from_json(doc)
    except ArtLangError as exc:
        raise ArtLangError(f"proposals file {path}: {exc}") from None


def proposals_from_json(doc) -> ProposalSet:
    """Validate a proposals document (see ``read_proposals``)."""
    if not isinstance(doc, dict):
        raise ArtLangError("the document must be a JSON object")
    size = doc.get("image_size")
    if not isinstance(size, list) or len(size) != 2 or not all(
        isinstance(v, int) and not isinstance(v, bool) and 0 < v <= 16384 for v in size
    ):
        raise ArtLangError("'image_size' must be [width, height], positive integers up to 16384")
    camera = camera_from_json(doc.get("camera"), (size[0], size[1]))
    items = doc.get("proposals")
    if not isinstance(items, list):
        raise ArtLangError("'proposals' must be a list")
    if len(items) > LIMITS.max_proposals:
        raise ArtLangError(f"{len(items)} proposals exceed the limit of {LIMITS.max_proposals}")
    props = []
    for i, it in enumerate(items):
        if not isinstance(it, dict):
            raise ArtLangError(f"proposal {i} must be an object")
        phrase = it.get("phrase")
        if not isinstance(phrase, str) or not phrase.strip() or len(phrase) > 200:
            raise ArtLangError(f"proposal {i}: 'phrase' must be a non-empty string of at most 200 characters")
        box = it.get("box_xyxy")
        if not isinstance(box, list) or len(box) != 4:
            raise ArtLangError(f"proposal {i}: 'box_xyxy' must be [x0, y0, x1, y1]")
        x0, y0, x1, y1 = (_num(v, f"proposal {i} box_xyxy") for v in box)
        if not (x1 > x0 and y1 > y0):
            raise ArtLangError(f"proposal {i}: box_xyxy needs x1 > x0 and y1 > y0, got {box}")
        score = _num(it.get("score", 1.0), f"proposal {i} score")
        if not 0.0 <= score <= 1.0:
            raise ArtLangError(f"proposal {i}: score must lie in [0, 1], got {score}")
        props.append(Proposal(" ".join(phrase.split()), (x0, y0, x1, y1), score))
    state = doc.get("state")
    if state is not None:
        if not isinstance(state, dict):
            raise ArtLangError("'state' must be an object {joint: value}")
        state = {str(k): _num(v, f"state[{k!r}]") for k, v in state.items()}
    return ProposalSet(camera=camera, proposals=props, state=state)


def write_proposals(path: str | Path, proposals: Sequence[Proposal], camera: "Camera", *,
                    state: Mapping[str, float] | None = None) -> Path:
    """Write proposals and their camera in the format ``read_proposals`` reads."""
    from ..io import atomic_write_text, dumps_json

    doc = ProposalSet(camera=camera, proposals=list(proposals), state=None if state is None else dict(state)).to_json()
    return atomic_write_text(path, dumps_json(doc))
