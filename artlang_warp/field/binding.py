"""Open-vocabulary part binding: named proposals of one reference view matched to parts.

Sec. "Open-Vocabulary Part Binding". The reference view is the view that sees the most movable-part
area. Each part k with geometry projects its area-weighted centroid to q_k; proposal j has box
centre b_j and diagonal d_j, and costs (Eq. proposal_cost)

    C_kj = ‖q_k − b_j‖² / d_j²  (+ λ_s [ln²(w_k / w_j) + ln²(h_k / h_j)]).

The bracketed size term, with (w_k, h_k) the width and height of the part's visible pixels'
bounding box, (w_j, h_j) the proposal box's and λ_s = ``SIZE_WEIGHT`` (0.05), is our addition: a
handle centred on a drawer front projects to the drawer box's centre as well as to its own, so the
centroid term alone ties them and the Hungarian solution may swap their names; the size term breaks
such ties while adding under 0.05 for boxes within a factor 2 of the part's size. It compares each
side, not the diagonal: a fridge's long bar handle (110 × 4 px) has about the diagonal of the door
it is on (100 × 100 px), and a door whose own box the detector missed would take the handle's
(ln² 25 ≈ 10 for the heights). ``size_weight=0`` gives the bare Eq. proposal_cost.

The static base is pinned to the base candidate (of the proposals that name a body, the one that fits
it best): it can match only that one, and no other part can; without a base candidate it stays
unmatched. Every part has a
private dummy at cost τ_dummy (Eq. partial_matching), so the Hungarian assignment
(``scipy.optimize.linear_sum_assignment``) over [C | diag(τ_dummy)] matches a part only at a cost
below τ_dummy, leaves proposals free to stay unused, and never forces a part onto a wrong box. A
matched part adopts the proposal's phrase and its head noun n̂_k, whose embedding is the part's
anchor a_k = ψ(n̂_k) (Eq. part_anchor); an unmatched part gets the generic label "part", never a
guessed noun. Parts not visible in the reference view can match nothing.

The cost variants of Table supp_binding_variants are here for the ablation: ``"mask_iou"``
C_kj = 1 − IoU(M_k, B_j) of the part's visible mask and the box, and ``"feature"``
C_kj = 1 − ⟨ψ(phrase_j), f̄_k⟩ with f̄_k the normalised mean dense VLM feature over M_k.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Mapping, Sequence

import numpy as np

from ..asset.model import Asset
from ..asset.sampling import triangle_areas
from ..config import DEFAULT_BINDING, BindingConfig
from ..encoders.vlm import GENERIC_LABEL, Proposal, ViewImage, category_words, head_noun
from ..errors import ArtLangError

if TYPE_CHECKING:  # pragma: no cover
    from ..encoders.text import TextEncoder
    from ..kernels.raster import Camera

__all__ = [
    "BINDING_COSTS",
    "BASE_NOUNS",
    "OBJECT_NOUNS",
    "SIZE_WEIGHT",
    "PartBinding",
    "BindingResult",
    "NamingScore",
    "static_base",
    "choose_reference_view",
    "base_candidate",
    "binding_costs",
    "bind_parts",
    "match_with_dummies",
    "apply_binding",
    "naming_accuracy",
]

BINDING_COSTS = ("centroid", "mask_iou", "feature")
"""Cost variants: Eq. proposal_cost (the method) and the two of Table supp_binding_variants."""

BASE_NOUNS = frozenset({"body", "base", "frame", "housing", "casing", "carcass", "chassis", "cabinet", "case"})
"""Head nouns that name a static base."""
OBJECT_NOUNS = frozenset({"cupboard", "fridge", "refrigerator", "freezer", "oven", "microwave", "dishwasher", "washer",
                          "dryer", "machine", "wardrobe", "closet", "dresser", "desk", "table", "chest", "box", "bin",
                          "can", "laptop", "computer", "safe", "toilet", "nightstand", "stove", "range", "locker",
                          "suitcase", "stapler"})  # fmt: skip
"""Head nouns that name a whole object ("a beech desk"): a proposal naming the object is the base's,
also when the asset does not know its own category (a mesh-input asset)."""

SIZE_WEIGHT = 0.05
"""λ_s of the size term added to Eq. proposal_cost (see the module docstring)."""

_FORBIDDEN = 1e6


@dataclass
class PartBinding:
    """The binding of one part."""

    part: str
    """Part name."""
    proposal: int | None
    """Index of the matched proposal, or None."""
    phrase: str | None
    """The matched proposal's phrase, or None."""
    noun: str | None
    """The bound noun n̂_k (the phrase's head noun), or None when unmatched."""
    cost: float | None
    """C_kj of the match, or None."""
    visible_pixels: int
    """Pixels of the part in the reference view."""
    movable: bool
    """Whether the part has a driving joint."""

    @property
    def matched(self) -> bool:
        return self.proposal is not None

    @property
    def label(self) -> str:
        """The label the part gets: the bound noun, or the generic label."""
        return self.noun if self.noun else GENERIC_LABEL

    def to_json(self) -> dict:
        return {"part": self.part, "proposal": self.proposal, "phrase": self.phrase, "noun": self.noun,
                "cost": self.cost, "visible_pixels": self.visible_pixels, "movable": self.movable}


@dataclass
class BindingResult:
    """Matches of one binding (Eqs. proposal_cost, partial_matching)."""

    camera: "Camera"
    """The reference view's camera."""
    proposals: list[Proposal]
    """The proposals that were matched against."""
    parts: dict[str, PartBinding]
    """Per part with geometry, in graph order."""
    base: str | None
    """The static base part that was pinned."""
    base_candidate: int | None
    """The proposal the base was pinned to, or None."""
    cost: str
    """Cost variant used."""
    cost_matrix: np.ndarray = field(repr=False)
    """(K, J) costs over ``parts`` × ``proposals`` (1e6 = forbidden)."""
    tau_dummy: float = DEFAULT_BINDING.tau_dummy
    """The dummy cost τ_dummy."""
    reference_view: int | None = None
    """Index of the reference view among the candidate views, when it was chosen."""

    @property
    def matched(self) -> list[str]:
        return [n for n, b in self.parts.items() if b.matched]

    @property
    def unmatched(self) -> list[str]:
        return [n for n, b in self.parts.items() if not b.matched]

    def labels(self) -> dict[str, str]:
        """{part: label}: the bound noun, or "part"."""
        return {n: b.label for n, b in self.parts.items()}

    def to_json(self) -> dict:
        from ..encoders.vlm import camera_to_json

        return {"cost": self.cost, "tau_dummy": self.tau_dummy, "reference_view": self.reference_view,
                "camera": camera_to_json(self.camera), "image_size": [self.camera.width, self.camera.height],
                "base": self.base, "base_candidate": self.base_candidate,
                "proposals": [p.to_json() for p in self.proposals],
                "parts": [b.to_json() for b in self.parts.values()],
                "matched": self.matched, "unmatched": self.unmatched}


# ------------------------------------------------------------------------------------ helpers
def static_base(asset: Asset) -> str | None:
    """The static base: the largest-area part with geometry and no driving joint (None if none)."""
    g = asset.graph
    static = [n for n, p in g.parts.items() if p.has_geometry and not g.is_movable(n)]
    if not static:
        return None
    return max(static, key=lambda n: g.parts[n].surface_area)


def choose_reference_view(asset: Asset, cameras: Sequence["Camera"], *, state: Mapping[str, float] | None = None,
                          device=None) -> tuple[int, list[ViewImage]]:
    """(index, views): the camera that sees the most movable-part pixels (the earliest on ties)."""
    if not cameras:
        raise ArtLangError("choose_reference_view needs at least one camera")
    g = asset.graph
    movable = np.array([g.is_movable(n) for n in g.part_names], dtype=bool)
    views, scores = [], []
    for cam in cameras:
        view = ViewImage(camera=cam, asset=asset, state=None if state is None else dict(state), device=device)
        ids = view.raster().part_id
        hit = ids[ids >= 0]
        scores.append(int(movable[hit].sum()) if hit.size else 0)
        views.append(view)
    return int(np.argmax(scores)), views


def base_candidate(proposals: Sequence[Proposal], *, extra_nouns: Sequence[str] = (),
                   costs: np.ndarray | None = None) -> int | None:
    """The proposal the static base is pinned to, among those whose head noun names a base
    (``BASE_NOUNS`` or ``extra_nouns``, e.g. the category's noun): the one that fits the base best
    (lowest ``costs[j]``, the base's row of the cost matrix, when given), then the highest score.
    None when no proposal names a base.

    No fallback on box size: the largest box is often a door covering the front, and pinning the base
    to it would both misname the base and take the door's box away.
    """
    nouns = BASE_NOUNS | {n.lower() for n in extra_nouns}
    named = [j for j, p in enumerate(proposals) if p.noun in nouns]
    if not named:
        return None
    fit = (lambda j: float(costs[j])) if costs is not None else (lambda j: 0.0)
    return min(named, key=lambda j: (fit(j), -proposals[j].score, -_area(proposals[j].box_xyxy)))


def _area(b) -> float:
    return max(0.0, b[2] - b[0]) * max(0.0, b[3] - b[1])


def _centroids(asset: Asset, names: Sequence[str], state) -> np.ndarray:
    posed = asset.graph.posed_vertices(state)
    out = []
    for n in names:
        v, f = posed[n], asset.graph.parts[n].faces
        a = triangle_areas(v, f)
        c = v[f].mean(axis=1)
        out.append((a[:, None] * c).sum(0) / a.sum() if a.sum() > 0 else v.mean(0))
    return np.array(out).reshape(-1, 3)


def _project(camera: "Camera", points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(M, 2) image points and (M,) bool in front of the near plane."""
    M = camera.world_to_camera
    pc = points @ M[:3, :3].T + M[:3, 3]
    z = pc[:, 2]
    ok = z > camera.near
    zs = np.where(ok, z, 1.0)
    return np.stack([camera.fx * pc[:, 0] / zs + camera.cx, camera.fy * pc[:, 1] / zs + camera.cy], axis=1), ok


def _box_pixel_range(box, W: int, H: int) -> tuple[int, int, int, int]:
    """Columns c0..c1 and rows r0..r1 (inclusive) of the pixels whose centres lie in the box."""
    x0, y0, x1, y1 = box
    c0, r0 = max(0, int(np.ceil(x0))), max(0, int(np.ceil(y0)))
    c1, r1 = min(W - 1, int(np.floor(x1))), min(H - 1, int(np.floor(y1)))
    return c0, c1, r0, r1


# ------------------------------------------------------------------------------------ costs
def binding_costs(asset: Asset, names: Sequence[str], proposals: Sequence[Proposal], view: ViewImage, *,
                  cost: str = "centroid", dense: np.ndarray | None = None, encoder: "TextEncoder | None" = None,
                  size_weight: float = SIZE_WEIGHT) -> tuple[np.ndarray, np.ndarray]:
    """((K, J) costs, (K,) visible pixel counts) of parts ``names`` against ``proposals``.

    Parts invisible in the view, and centroids behind the camera, get the forbidden cost 1e6.
    ``cost="feature"`` needs the view's dense map ``dense`` (H, W, d) and the encoder of its text space.
    """
    if cost not in BINDING_COSTS:
        raise ArtLangError(f"binding cost must be one of {BINDING_COSTS}, got {cost!r}")
    K, J = len(names), len(proposals)
    index = {n: i for i, n in enumerate(asset.graph.part_names)}
    ids = view.raster().part_id
    H, W = ids.shape
    gidx = np.array([index[n] for n in names], dtype=np.int64)
    counts = np.bincount(ids[ids >= 0].ravel(), minlength=len(index))[gidx] if K else np.zeros(0, np.int64)
    C = np.full((K, J), _FORBIDDEN)
    if K == 0 or J == 0:
        return C, counts
    if cost == "centroid":
        q, ok = _project(view.camera, _centroids(asset, names, view.state))
        b = np.array([p.center for p in proposals])
        d2 = np.maximum(np.array([p.diagonal for p in proposals]) ** 2, 1e-12)
        C = ((q[:, None, :] - b[None, :, :]) ** 2).sum(-1) / d2[None, :]
        if size_weight > 0:
            sk = np.ones((K, 2))  # the visible pixels' box: width, height
            for i, k in enumerate(gidx):
                rows, cols = np.nonzero(ids == k)
                if rows.size:
                    sk[i] = np.ptp(cols) + 1.0, np.ptp(rows) + 1.0
            xyxy = np.array([p.box_xyxy for p in proposals], dtype=float)
            box = np.maximum(xyxy[:, 2:] - xyxy[:, :2], 1.0)  # each proposal's width, height
            C = C + size_weight * (np.log(sk[:, None, :] / box[None, :, :]) ** 2).sum(-1)
        C[~ok] = _FORBIDDEN
    elif cost == "mask_iou":
        for i, k in enumerate(gidx):
            mask = ids == k
            m = int(mask.sum())
            if m == 0:
                continue
            sat = np.pad(mask.cumsum(0).cumsum(1), ((1, 0), (1, 0)))
            for j, p in enumerate(proposals):
                c0, c1, r0, r1 = _box_pixel_range(p.box_xyxy, W, H)
                if c1 < c0 or r1 < r0:
                    C[i, j] = 1.0
                    continue
                inter = sat[r1 + 1, c1 + 1] - sat[r0, c1 + 1] - sat[r1 + 1, c0] + sat[r0, c0]
                box = (c1 - c0 + 1) * (r1 - r0 + 1)
                C[i, j] = 1.0 - inter / float(m + box - inter)
    else:
        if dense is None or encoder is None:
            raise ArtLangError("the 'feature' binding cost needs the reference view's dense map and its text encoder")
        if dense.shape[:2] != (H, W):
            raise ArtLangError(f"dense map is {dense.shape[:2]}, the view is {(H, W)}")
        t = np.asarray(encoder.encode([p.phrase for p in proposals]), np.float32)
        for i, k in enumerate(gidx):
            mask = ids == k
            if not mask.any():
                continue
            f = dense[mask].mean(0)
            n = float(np.linalg.norm(f))
            if n > 1e-12:
                C[i] = 1.0 - t @ (f / n)
    C = np.where(np.isfinite(C), C, _FORBIDDEN)
    C[counts == 0] = _FORBIDDEN
    return C, counts


# ------------------------------------------------------------------------------------ matching
def match_with_dummies(C: np.ndarray, tau: float) -> list[int | None]:
    """Minimum-cost partial matching of rows (parts) to columns (proposals) with private dummies.

    Solves the Hungarian problem on [C | D], D = diag(τ) with every off-diagonal dummy forbidden
    (Eq. partial_matching): each row takes one column or its own dummy, each column serves at most
    one row. Returns, per row, the matched column or None (dummy). Entries ≥ 1e6 are forbidden.
    """
    from scipy.optimize import linear_sum_assignment

    C = np.asarray(C, dtype=np.float64)
    K, J = C.shape
    if K == 0:
        return []
    aug = np.full((K, J + K), _FORBIDDEN)
    aug[:, :J] = np.where(np.isfinite(C), np.minimum(C, _FORBIDDEN), _FORBIDDEN)
    aug[np.arange(K), J + np.arange(K)] = tau
    rows, cols = linear_sum_assignment(aug)
    out: list[int | None] = [None] * K
    for i, j in zip(rows.tolist(), cols.tolist()):
        if j < J and C[i, j] < _FORBIDDEN:
            out[i] = int(j)
    return out


def bind_parts(asset: Asset, proposals: Sequence[Proposal], view: ViewImage | "Camera", *, cost: str = "centroid",
               config: BindingConfig = DEFAULT_BINDING, dense: np.ndarray | None = None,
               encoder: "TextEncoder | None" = None, reference_view: int | None = None,
               size_weight: float = SIZE_WEIGHT) -> BindingResult:
    """Match proposals of one view to the asset's parts (Eqs. proposal_cost, partial_matching, part_anchor).

    ``view`` is the reference view (a ViewImage, or a bare Camera for the asset at rest). Returns the
    matches; :func:`apply_binding` writes them into the asset.
    """
    if not isinstance(view, ViewImage):
        view = ViewImage(camera=view, asset=asset)
    g = asset.graph
    names = [n for n, p in g.parts.items() if p.has_geometry]
    proposals = list(proposals)
    C, counts = binding_costs(asset, names, proposals, view, cost=cost, dense=dense, encoder=encoder,
                              size_weight=size_weight)
    base = static_base(asset)
    jb = None
    if base is not None:
        kb = names.index(base)
        jb = base_candidate(proposals, extra_nouns=(*OBJECT_NOUNS, *category_words(asset).split()[-1:]), costs=C[kb])
        C[kb, :] = _FORBIDDEN
        if jb is not None:
            C[:, jb] = _FORBIDDEN
            C[kb, jb] = 0.0
    tau = float(config.tau_dummy)
    choice = match_with_dummies(C, tau)
    parts = {}
    for i, n in enumerate(names):
        j = choice[i]
        movable = g.is_movable(n)
        if j is not None:
            p = proposals[j]
            parts[n] = PartBinding(n, int(j), p.phrase, head_noun(p.phrase) or None, float(C[i, j]),
                                   int(counts[i]), movable)
        else:
            parts[n] = PartBinding(n, None, None, None, None, int(counts[i]), movable)
    return BindingResult(camera=view.camera, proposals=proposals, parts=parts, base=base, base_candidate=jb,
                         cost=cost, cost_matrix=C, tau_dummy=tau, reference_view=reference_view)


def apply_binding(asset: Asset, result: BindingResult) -> None:
    """Write a binding into the asset: label = bound noun (or "part"), attributes["phrase"], provenance.

    ``raw_label`` is left as it was; the label a part had before is kept in
    ``attributes["label_before_binding"]``. The grounder's anchor for the part is ψ(label)
    (Eq. part_anchor).
    """
    for name, b in result.parts.items():
        part = asset.graph.parts[name]
        if "binding" not in part.attributes and part.label is not None:
            part.attributes["label_before_binding"] = part.label
        part.label = b.label
        if b.matched:
            part.attributes["phrase"] = b.phrase
            score = result.proposals[b.proposal].score
            part.attributes["binding"] = {"proposal": b.proposal, "cost": b.cost, "score": score}
        else:
            part.attributes.pop("phrase", None)
            part.attributes["binding"] = {"proposal": None}
    asset.__dict__.pop("_scene_cache", None)


# ------------------------------------------------------------------------------------ evaluation
@dataclass
class NamingScore:
    """Naming accuracy of a binding over movable parts with a ground-truth noun."""

    total: int
    named_correct: int
    named_wrong: int
    unnamed: int
    wrong: list[tuple[str, str, str]] = field(default_factory=list)
    """(part, bound noun, true noun) of every wrongly named part."""

    @property
    def accuracy(self) -> float:
        """named_correct / total (an unnamed part counts as not named, not as wrong)."""
        return self.named_correct / self.total if self.total else float("nan")

    def __add__(self, other: "NamingScore") -> "NamingScore":
        return NamingScore(self.total + other.total, self.named_correct + other.named_correct,
                           self.named_wrong + other.named_wrong, self.unnamed + other.unnamed,
                           self.wrong + other.wrong)

    def to_json(self) -> dict:
        return {"total": self.total, "named_correct": self.named_correct, "named_wrong": self.named_wrong,
                "unnamed": self.unnamed, "accuracy": self.accuracy,
                "wrong": [list(w) for w in self.wrong]}


def naming_accuracy(result: BindingResult, truth: Mapping[str, str], *, movable_only: bool = True) -> NamingScore:
    """Score bound nouns against ground-truth nouns ``{part: noun}`` (parts without truth are skipped)."""
    score = NamingScore(0, 0, 0, 0)
    for name, b in result.parts.items():
        if (movable_only and not b.movable) or name not in truth:
            continue
        score.total += 1
        if not b.matched:
            score.unnamed += 1
        elif b.noun == truth[name]:
            score.named_correct += 1
        else:
            score.named_wrong += 1
            score.wrong.append((name, str(b.noun), truth[name]))
    return score
