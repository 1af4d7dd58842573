"""Language-alignment metrics L-Sem, L-Spat and L-M of the seed's Table ablation (Sec.
"Language-Alignment Metrics"), in the mesh-input setting.

Each object is given as two observed states (per-part meshes in one frame, no vertex correspondence,
part names replaced by neutral ``part_0``, ``part_1``, ... so no name leaks a label). Its articulation
is recovered (:func:`~artlang_warp.asset.recover.recover_articulation`), its parts bound and its field
distilled from the simulated VLM at the default noise (:func:`~artlang_warp.field.label_asset`), and
then it is scored against the ground truth:

* **L-Sem**: name-bucket mask IoU over held-out rendered views. The buckets are the head nouns of
  the object's ground-truth part phrases ("door", "drawer", "handle"; a base is named as its phrase
  names it: "body", "desk", "toilet"); in each held-out view the true mask of a
  bucket is the pixels of the parts with that noun, the predicted mask the pixels the method gives
  that noun. IoU = |P ∩ T| / |P ∪ T| for every (view, bucket) with a non-empty union, averaged per
  object, then over objects.
* **L-Spat**: the same with the ground-truth spatial names as buckets ("left door", "second drawer
  from the top", "top drawer handle"), each resolved as a referring expression. Only for objects
  whose ground truth has spatial names (the procedural ones).
* **L-M**: trajectory Chamfer distance in millimetres. The moving parts' surface samples (10,000, on
  the state-0 meshes) are posed by the method's motion model and by the true joints at each
  normalized coordinate s ∈ {−1, −0.5, 0, 0.5, 1} (0: the first observed state, 1: the second; s < 0
  extrapolates past the first state, as the protocol's trajectory does), and the symmetric Chamfer
  distance ½ (mean NN a→b + mean NN b→a) is averaged over s. Both poses start from the same samples,
  so s = 0 scores 0 and the number measures motion alone.

Variants (Table ablation):

* **Ours**: bound anchors and the distilled field (Eq. semantic_score), spatial names resolved by the
  grounder's semantic and spatial terms (Eqs. semantic_center, spatial_score), the recovered screw
  joints as the motion model.
* **NaiveCLIP**: no 3D lifting: each held-out pixel takes the bucket whose text embedding is most
  similar to the VLM's dense feature at that pixel (a spatial name is embedded whole).
* **NoSpatial**: Ours without the spatial term (λ_sp = 0): a spatial name is resolved by its semantic
  score and relations alone; same-noun siblings tie, and the solver's choice among them is arbitrary
  (the parts are numbered in a seeded random order).
* **NaiveWarp**: Ours for L-Sem / L-Spat; the motion is a correspondence-free per-point warp instead
  of a joint: each state-0 sample moves by s times the offset to its nearest state-1 sample of the
  same part (no rigidity, no screw axis).
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Callable, Mapping, Sequence

import numpy as np
from scipy.spatial import cKDTree

from ..asset.graph import ArticulationGraph, JointType
from ..asset.model import Asset
from ..asset.registration import sample_geometry
from ..asset.se3 import transform_inverse
from ..config import DEFAULT_ALIGNMENT, DEFAULT_GROUNDING, AlignmentConfig, GroundingConfig
from ..encoders.text import TextEncoder
from ..encoders.vlm import PartTerms, SimulatedVLM, _unit_rows
from .metrics import chamfer_points

__all__ = ["VARIANTS", "AlignmentCase", "MeshInput", "case_for", "mesh_input", "heldout_cameras",
           "bucket_ious", "semantic_alignment", "trajectory_chamfer", "ablation_table"]

VARIANTS = ("Ours", "NaiveCLIP", "NoSpatial", "NaiveWarp")


# ----------------------------------------------------------------------------- the objects
@dataclass
class AlignmentCase:
    """One object with its ground truth: the true graph, its two observed states and its names."""

    name: str
    graph: ArticulationGraph
    q0: dict[str, float]
    """True joint coordinates of the first observed state."""
    q1: dict[str, float]
    """True joint coordinates of the second observed state."""
    state0: dict
    """Part name → trimesh at the first state (base frame)."""
    state1: dict
    """Part name → trimesh at the second state, tessellated independently where the source allows."""
    terms: dict[str, PartTerms]
    """Part name → true noun and fine-grained phrase."""
    spatial: dict[str, str] | None = None
    """Part name → true spatial name ("left door"), when the source has them."""


def load_quietly(src):
    """``load_asset(src)`` with its warnings silenced; ``partnet:ID`` resolves through ``data.commands.partnet_path``."""
    from ..asset import load_asset
    from ..data.commands import partnet_path

    if isinstance(src, str) and src.startswith("partnet:"):
        src = partnet_path(src)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_asset(src)


def procedural_case(category: str, seed: int) -> AlignmentCase:
    """A procedural object: states at its closed and open configurations, state 1 re-tessellated."""
    from ..data.procedural import generate
    from ..encoders.vlm import part_terms

    pa = generate(category, seed)
    s0, s1 = pa.states(independent=True)
    q0, q1 = pa.state_configurations
    asset = load_quietly(f"procedural:{category}:{seed}")
    return AlignmentCase(f"procedural:{category}:{seed}", pa.graph, q0, q1, s0, s1, part_terms(asset),
                         dict(pa.labels))


def partnet_case(path: str | Path) -> AlignmentCase:
    """A PartNet-Mobility object posed at its two limits (a limitless continuous joint at 0 and π/2)."""
    import trimesh

    from ..encoders.vlm import part_terms

    asset = load_quietly(Path(path))
    g = asset.graph
    q0, q1 = {}, {}
    for j in g.movable_joints:
        if j.type is JointType.CONTINUOUS and (j.lower is None or j.upper is None):
            q0[j.name], q1[j.name] = 0.0, math.pi / 2
        else:
            q0[j.name], q1[j.name] = j.q0, j.q1
    v0, v1 = g.posed_vertices(q0), g.posed_vertices(q1)
    keep = [n for n, p in g.parts.items() if p.has_geometry]
    s0 = {n: trimesh.Trimesh(v0[n], g.parts[n].faces, process=False) for n in keep}
    s1 = {n: trimesh.Trimesh(v1[n], g.parts[n].faces, process=False) for n in keep}
    return AlignmentCase(f"partnet:{Path(path).name}", g, q0, q1, s0, s1, part_terms(asset), None)


def case_for(spec: str, partnet_dir: str | Path | None = None) -> AlignmentCase:
    """``procedural:CATEGORY:SEED``, ``partnet:ID`` (under ``partnet_dir``, default
    ``data.commands.partnet_root()``) or a PartNet folder path."""
    from ..data.commands import partnet_path

    if spec.startswith("procedural:"):
        _, cat, seed = spec.split(":")
        return procedural_case(cat, int(seed))
    return partnet_case(partnet_path(spec, partnet_dir) if spec.startswith("partnet:") else spec)


@dataclass
class MeshInput:
    """The object as the mesh-input pipeline sees it: recovered, bound and distilled."""

    asset: Asset
    recovery: object
    """The :class:`~artlang_warp.asset.recover.RecoveryResult`."""
    true_name: dict[str, str]
    """Neutral part name → true part name."""
    terms: dict[str, PartTerms]
    """Neutral part name → true terms (what the simulated VLM sees)."""
    vlm: SimulatedVLM
    """The VLM the parts were bound and the field distilled with (its dense maps serve NaiveCLIP)."""
    label_seconds: float = 0.0
    recover_seconds: float = 0.0


def mesh_input(case: AlignmentCase, *, encoder: TextEncoder, seed: int = 0, cfg: AlignmentConfig = DEFAULT_ALIGNMENT,
               steps: int | None = None, device: str = "cpu") -> MeshInput:
    """Recover, bind and distill ``case`` from its two states under neutral part names."""
    from ..asset.recover import recover_articulation
    from ..field import label_asset

    order = list(case.state0)
    shuffled = [order[i] for i in np.random.default_rng([seed, 3]).permutation(len(order))]
    neutral = {n: f"part_{i}" for i, n in enumerate(shuffled)}  # no order to lean on when scores tie
    t0 = time.perf_counter()
    rec = recover_articulation({neutral[n]: case.state0[n] for n in order},
                               {neutral[n]: case.state1[n] for n in order}, frame=case.graph.frame, seed=seed)
    t1 = time.perf_counter()
    asset = Asset(graph=rec.graph, name=case.name, source=f"mesh-input:{case.name}")
    terms = {neutral[n]: t for n, t in case.terms.items() if n in neutral}
    vlm = SimulatedVLM(asset, encoder=encoder, noise=cfg.noise, seed=seed, terms=terms)
    label_asset(asset, vlm=vlm, views=cfg.distill_views, seed=seed, steps=steps, device=device, encoder=encoder,
                progress=False, image_size=cfg.distill_size, sample_count=cfg.distill_samples)
    t2 = time.perf_counter()
    return MeshInput(asset, rec, {v: k for k, v in neutral.items()}, terms, vlm, label_seconds=t2 - t1,
                     recover_seconds=t1 - t0)


# ----------------------------------------------------------------------------- L-Sem / L-Spat
def heldout_cameras(asset: Asset, cfg: AlignmentConfig = DEFAULT_ALIGNMENT) -> list:
    """Held-out views: the azimuths × elevations of ``cfg`` around the asset's up axis, from its front."""
    from ..field import view_cameras

    azs = cfg.heldout_azimuths_deg
    return [cam for el in cfg.heldout_elevations_deg
            for cam in view_cameras(asset, len(azs), size=cfg.heldout_size, elevation_deg=el, azimuths_deg=azs)]


def bucket_ious(truth: np.ndarray, predicted: Sequence[np.ndarray]) -> list[float]:
    """IoU of bucket b's true mask (``truth == b``) and ``predicted[b]`` for every bucket whose union
    is not empty (the name-bucket mask IoU of Sec. "Language-Alignment Metrics")."""
    out = []
    for b, p in enumerate(predicted):
        t = truth == b
        union = int(np.count_nonzero(t | p))
        if union:
            out.append(int(np.count_nonzero(t & p)) / union)
    return out


def _pixel_buckets(feats: np.ndarray, texts: np.ndarray) -> np.ndarray:
    """(H, W) index of the most similar text per pixel, −1 where the VLM sees nothing."""
    sims = _unit_rows(feats) @ _unit_rows(texts).T
    lab = np.argmax(sims, axis=-1)
    return np.where(np.linalg.norm(feats, axis=-1) > 0, lab, -1)


def resolve_names(asset: Asset, phrases: Sequence[str], *, encoder: TextEncoder, spatial: bool = True,
                  config: GroundingConfig = DEFAULT_GROUNDING) -> list[str | None]:
    """The part each referring expression names, by the structured grounding of the phrase as a
    reference-only directive (Eq. structured_assignment without the action term, relations such as
    "the handle of the top drawer" included). A forced choice: no abstention and no null node, since
    every phrase names a part that exists. ``spatial=False`` drops the spatial term (λ_sp = 0)."""
    from ..errors import ArtLangError
    from ..grounding import ground
    from ..language import parse

    cfg = replace(config, gamma=-math.inf, b_null=-1e9, lambda_sp=config.lambda_sp if spatial else 0.0)
    out: list[str | None] = []
    for phrase in phrases:
        try:
            graph = parse(phrase)
        except ArtLangError:
            out.append(None)
            continue
        if not graph.directives:
            out.append(None)
            continue
        graph.directives[0].actionable = False
        res = ground(asset, graph, encoder=encoder, config=cfg)
        out.append(res.directives[0].part)
    return out


def _part_nouns(asset: Asset, nouns: Sequence[str], encoder: TextEncoder, config: GroundingConfig) -> dict[str, int]:
    """Each candidate part's best noun bucket by the semantic score (Eq. semantic_score)."""
    from ..grounding import scene_for
    from ..grounding.scores import semantic_scores

    scene = scene_for(asset, encoder)
    s = semantic_scores(encoder.encode(list(nouns)).astype(np.float32), scene, config, texts=nouns)  # (B, K)
    return {n: int(np.argmax(s[:, k])) for k, n in enumerate(scene.names)}


def semantic_alignment(mi: MeshInput, *, encoder: TextEncoder, cfg: AlignmentConfig = DEFAULT_ALIGNMENT,
                       config: GroundingConfig = DEFAULT_GROUNDING, spatial_names: Mapping[str, str] | None = None) -> dict:
    """L-Sem (and L-Spat where ``spatial_names`` {true part: name} is given) of Ours, NaiveCLIP and
    NoSpatial on the held-out views of ``mi`` (see the module docstring)."""
    from ..encoders.vlm import ViewImage, head_noun

    asset, vlm = mi.asset, mi.vlm
    names = asset.graph.part_names
    true_noun = {n: head_noun(t.phrase) or t.noun for n, t in mi.terms.items()}
    nouns = sorted(set(true_noun.values()))
    noun_of = np.array([nouns.index(true_noun[n]) if n in true_noun else -1 for n in names] + [-1])
    ours_noun = _part_nouns(asset, nouns, encoder, config)
    ours_noun_of = np.array([ours_noun.get(n, -1) for n in names] + [-1])
    noun_vecs = encoder.encode(nouns)
    spat = None
    if spatial_names:  # a bare-noun label names the part as its phrase does ("body" of a desk → "desk")
        spatial_names = {t: (true_noun[n] if spatial_names[t] == mi.terms[n].noun else spatial_names[t])
                         for n, t in mi.true_name.items() if t in spatial_names and n in mi.terms}
        phrases = sorted({spatial_names[mi.true_name[n]] for n in names if mi.true_name.get(n) in spatial_names})
        spat_of = np.array([phrases.index(spatial_names[mi.true_name[n]]) if mi.true_name.get(n) in spatial_names
                            else -1 for n in names] + [-1])
        index = {n: i for i, n in enumerate(names)}
        picks = {}
        for variant, use_sp in (("Ours", True), ("NoSpatial", False)):
            got = resolve_names(asset, phrases, encoder=encoder, spatial=use_sp, config=config)
            picks[variant] = [-2 if g is None else index[g] for g in got]
        spat = (phrases, spat_of, picks, encoder.encode(phrases))
    ious: dict[str, dict[str, list[float]]] = {"l_sem": {v: [] for v in ("Ours", "NaiveCLIP")},
                                               "l_spat": {v: [] for v in ("Ours", "NaiveCLIP", "NoSpatial")}}
    for cam in heldout_cameras(asset, cfg):
        view = ViewImage(camera=cam, asset=asset)
        pid = view.raster().part_id  # −1 background → last row of the lookup tables
        feats = vlm.encode_dense(view)
        true_sem = noun_of[pid]
        ours = ours_noun_of[pid]
        naive = _pixel_buckets(feats, noun_vecs)
        ious["l_sem"]["Ours"] += bucket_ious(true_sem, [ours == b for b in range(len(nouns))])
        ious["l_sem"]["NaiveCLIP"] += bucket_ious(true_sem, [naive == b for b in range(len(nouns))])
        if spat is not None:
            phrases, spat_of, picks, vecs = spat
            true_sp = spat_of[pid]
            for variant in ("Ours", "NoSpatial"):
                ious["l_spat"][variant] += bucket_ious(true_sp, [pid == k for k in picks[variant]])
            naive_sp = _pixel_buckets(feats, vecs)
            ious["l_spat"]["NaiveCLIP"] += bucket_ious(true_sp, [naive_sp == b for b in range(len(phrases))])
    out = {"l_sem": {v: _mean(x) for v, x in ious["l_sem"].items()}}
    out["l_sem"]["NoSpatial"] = out["l_sem"]["Ours"]
    out["l_spat"] = {v: _mean(x) for v, x in ious["l_spat"].items()} if spat is not None else None
    out["views"] = len(cfg.heldout_azimuths_deg) * len(cfg.heldout_elevations_deg)
    out["noun_buckets"] = len(nouns)
    out["spatial_buckets"] = 0 if spat is None else len(spat[0])
    return out


def _mean(xs: Sequence[float]) -> float:
    return float(np.mean(xs)) if len(xs) else float("nan")


# ----------------------------------------------------------------------------- L-M
def _moving_samples(case: AlignmentCase, count: int, seed: int) -> dict[str, np.ndarray]:
    """State-0 surface samples of the parts the true joints move, ``count`` in all, by area."""
    from ..asset.sampling import sample_surface

    f0, f1 = case.graph.fk(case.q0), case.graph.fk(case.q1)
    moving = [n for n in case.state0 if n in f0 and np.abs(f1[n] @ transform_inverse(f0[n]) - np.eye(4)).max() > 1e-9]
    areas = np.array([float(case.state0[n].area) for n in moving])
    if not moving or areas.sum() <= 0:
        return {}
    counts = np.maximum(1, np.round(count * areas / areas.sum()).astype(int))
    out = {}
    for i, (n, c) in enumerate(zip(moving, counts)):
        m = case.state0[n]
        out[n] = sample_surface(np.asarray(m.vertices), np.asarray(m.faces), int(c), seed=seed + i)
    return out


def _at(q0: Mapping[str, float], q1: Mapping[str, float], s: float) -> dict[str, float]:
    return {j: q0[j] + s * (q1[j] - q0[j]) for j in q0}


def trajectory_chamfer(mi: MeshInput, case: AlignmentCase, *, cfg: AlignmentConfig = DEFAULT_ALIGNMENT,
                       seed: int = 0) -> dict:
    """L-M of Ours (recovered joints) and NaiveWarp (nearest-neighbour warp) on ``case``: mm per s and mean."""
    pts = _moving_samples(case, cfg.chamfer_samples, seed)
    if not pts:
        return {"Ours": float("nan"), "NaiveWarp": float("nan"), "per_s": {}, "moving_parts": 0}
    g = case.graph
    f0 = g.fk(case.q0)
    rg = mi.recovery.graph
    rq0 = {j.name: j.q0 for j in rg.movable_joints}
    rq1 = {j.name: j.q1 for j in rg.movable_joints}
    neutral = {v: k for k, v in mi.true_name.items()}
    rng = np.random.default_rng([seed, 5])
    offsets = {}
    for n, p in pts.items():  # NaiveWarp: offset to the nearest state-1 sample of the same part
        target = sample_geometry(case.state1[n], max(len(p), 2000), rng).points
        _, idx = cKDTree(target).query(p, workers=-1)
        offsets[n] = target[idx] - p
    per_s: dict[str, dict[str, float]] = {"Ours": {}, "NaiveWarp": {}}
    for s in cfg.trajectory_s:
        ft, fr = g.fk(_at(case.q0, case.q1, s)), rg.fk(_at(rq0, rq1, s))
        moved = {n: ft[n] @ transform_inverse(f0[n]) for n in pts}  # state 0 → s, true joints
        true = np.concatenate([p @ moved[n][:3, :3].T + moved[n][:3, 3] for n, p in pts.items()])
        ours = np.concatenate([p @ fr[neutral[n]][:3, :3].T + fr[neutral[n]][:3, 3] for n, p in pts.items()])
        warp = np.concatenate([p + s * offsets[n] for n, p in pts.items()])
        per_s["Ours"][f"{s:g}"] = chamfer_points(ours, true)
        per_s["NaiveWarp"][f"{s:g}"] = chamfer_points(warp, true)
    return {"Ours": float(np.mean(list(per_s["Ours"].values()))),
            "NaiveWarp": float(np.mean(list(per_s["NaiveWarp"].values()))),
            "per_s": per_s, "moving_parts": len(pts)}


# ----------------------------------------------------------------------------- the table
def ablation_table(specs: Sequence[str], *, encoder: TextEncoder, seed: int = 0,
                   cfg: AlignmentConfig = DEFAULT_ALIGNMENT, config: GroundingConfig = DEFAULT_GROUNDING,
                   steps: int | None = None, partnet_dir: str | Path | None = None,
                   progress: Callable[[str], None] | None = None) -> dict:
    """Table ablation over ``specs``: per object and mean L-Sem, L-Spat, L-M of each of ``VARIANTS``."""
    rows = []
    for i, spec in enumerate(specs):
        case = case_for(spec, partnet_dir)
        mi = mesh_input(case, encoder=encoder, seed=seed + i, cfg=cfg, steps=steps)
        sem = semantic_alignment(mi, encoder=encoder, cfg=cfg, config=config, spatial_names=case.spatial)
        lm = trajectory_chamfer(mi, case, cfg=cfg, seed=seed + i)
        # Each variant changes one stage; the others score as Ours.
        rows.append({"object": spec, "parts": len(case.state0),
                     "l_sem": {**sem["l_sem"], "NaiveWarp": sem["l_sem"]["Ours"]},
                     "l_spat": None if sem["l_spat"] is None else {**sem["l_spat"], "NaiveWarp": sem["l_spat"]["Ours"]},
                     "l_m": {"Ours": lm["Ours"], "NaiveCLIP": lm["Ours"], "NoSpatial": lm["Ours"],
                             "NaiveWarp": lm["NaiveWarp"]},
                     "l_m_per_s": lm["per_s"], "moving_parts": lm["moving_parts"],
                     "low_confidence_joints": len(mi.recovery.low_confidence),
                     "seconds": {"recover": mi.recover_seconds, "label": mi.label_seconds}})
        if progress is not None:
            progress(spec)

    def mean(metric: str, variant: str) -> float:
        vals = [r[metric][variant] for r in rows if r[metric] is not None and r[metric][variant] == r[metric][variant]]
        return float(np.mean(vals)) if vals else float("nan")

    summary = {v: {m: mean(m, v) for m in ("l_sem", "l_spat", "l_m")} for v in VARIANTS}
    return {"objects": len(rows), "summary": summary, "rows": rows,
            "protocol": {"trajectory_s": list(cfg.trajectory_s), "heldout_views": len(cfg.heldout_azimuths_deg)
                         * len(cfg.heldout_elevations_deg), "heldout_size": cfg.heldout_size, "noise": cfg.noise,
                         "distill": {"views": cfg.distill_views, "size": cfg.distill_size,
                                     "samples": cfg.distill_samples, "steps": steps or "until the loss plateaus"},
                         "chamfer_samples": cfg.chamfer_samples, "encoder": encoder.name}}


def quick_config(cfg: AlignmentConfig = DEFAULT_ALIGNMENT) -> AlignmentConfig:
    """Small renders and sample counts for smoke runs."""
    return replace(cfg, heldout_size=48, distill_size=32, distill_samples=600, chamfer_samples=2000,
                   heldout_azimuths_deg=(-22.5, 22.5), heldout_elevations_deg=(20.0,))
