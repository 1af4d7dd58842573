"""Field and binding tables of the evaluation: naming accuracy of the binding costs (Table
supp_binding_variants) and the anchor / field / combined probes (Table supp_anchor_field).

* :func:`naming_variants`: naming accuracy of the binding (Eqs. proposal_cost, partial_matching) for
  the method's cost and the ablation costs, on the given assets at the noise levels none / default /
  heavy of the simulated VLM. Movable parts with a ground-truth noun are scored named-correct,
  named-wrong or unnamed (generic label).
* :func:`anchor_field_probes`: grounding accuracy of the semantic score with the field only, the
  anchor only and both (Eq. semantic_score) on constructed probes over distilled fields:
  "anchor-decisive" same-noun siblings (identical bound anchors; only the field tells the queried
  sibling), "field-decisive" probes where a distractor's field matches the query (only the anchor is
  right), and "consistent" probes where both are right.
"""

from __future__ import annotations

import time

import numpy as np

from ..encoders.vlm import CONFUSABLE_NOUNS, NoiseConfig, PartTerms, SimulatedVLM, part_terms
from ..field import (
    NamingScore,
    bind_parts,
    choose_reference_view,
    distill_field,
    field_arrays,
    label_asset,
    naming_accuracy,
    view_cameras,
)
from .alignment import load_quietly

__all__ = ["LEVELS", "VARIANTS", "SEED_TABLE", "naming_variants", "anchor_field_probes", "PROBE_SIBLINGS",
           "PROBE_UNIQUE"]

LEVELS = ("none", "default", "heavy")
VARIANTS = {  # name → (cost, size_weight)
    "centroid (Eq. proposal_cost + size term)": ("centroid", None),
    "centroid, bare Eq. proposal_cost": ("centroid", 0.0),
    "mask IoU": ("mask_iou", None),
    "feature similarity": ("feature", None),
}
SEED_TABLE = {"anchor-decisive": (1.000, 0.520, 0.760), "field-decisive": (0.000, 1.000, 0.500),
              "consistent": (1.000, 1.000, 1.000)}
"""The seed's Table supp_anchor_field as (field-only, anchor-only, combined) per probe set, in the order the
issue lists them; the third row is read as the set where both cues agree."""



# ------------------------------------------------------------------------------------ naming
def naming_variants(encoder, datasets: dict[str, list[tuple[str, int]]], *, levels=LEVELS) -> dict:
    """Naming accuracy per binding cost and noise level; ``datasets`` maps a name to (asset, seed) pairs."""
    out: dict = {}
    for dname, items in datasets.items():
        if not items:
            continue
        scores = {v: {lvl: NamingScore(0, 0, 0, 0) for lvl in levels} for v in VARIANTS}
        t0 = time.perf_counter()
        for src, seed in items:
            asset = load_quietly(src)
            truth = {n: t.noun for n, t in part_terms(asset).items()}
            ref, views = choose_reference_view(asset, view_cameras(asset, 8, size=256))
            view = views[ref]
            for lvl in levels:
                vlm = SimulatedVLM(asset, encoder=encoder, noise=lvl, seed=seed)
                props = vlm.propose(view)
                dense = vlm.encode_dense(view)
                for vname, (cost, sw) in VARIANTS.items():
                    kw = {} if sw is None else {"size_weight": sw}
                    res = bind_parts(asset, props, view, cost=cost, dense=dense, encoder=encoder, **kw)
                    scores[vname][lvl] = scores[vname][lvl] + naming_accuracy(res, truth)
        out[dname] = {"runs": len(items), "seconds": time.perf_counter() - t0,
                      "variants": {v: {lvl: {k: val for k, val in s.to_json().items() if k != "wrong"}
                                       for lvl, s in d.items()} for v, d in scores.items()}}
    return out


# ------------------------------------------------------------------------------------ probes
ATTRS = ("glass", "wicker", "mirrored", "red", "louvred", "metal")
PROBE_SIBLINGS = ["procedural:cabinet:3", "procedural:wardrobe:7", "procedural:dresser:1", "procedural:oven:5",
                  "procedural:filing_cabinet:8"]
PROBE_UNIQUE = ["procedural:microwave:4", "procedural:nightstand:3", "procedural:washing_machine:10",
                "procedural:safe:15", "procedural:toilet:13", "procedural:oven:2"]


def _oracle_bind(src: str, encoder):
    asset = load_quietly(src)
    label_asset(asset, encoder=encoder, noise="none", distill=False, progress=False)
    return asset


def _distill_with(asset, terms: dict, encoder, *, size: int, device: str, seed: int):
    dense_noise = NoiseConfig(feature_noise=0.5, boundary_blur=1.0)
    vlm = SimulatedVLM(asset, encoder=encoder, noise=dense_noise, seed=seed, terms=terms)
    res = distill_field(asset, vlm, views=8, image_size=size, device=device, seed=seed)
    asset.arrays.update(field_arrays(res))
    asset.__dict__.pop("_scene_cache", None)
    return res


def _pick(asset, command: str, encoder, mode: str, rng) -> str:
    from ..config import DEFAULT_GROUNDING
    from ..grounding import scene_for
    from ..grounding.scores import semantic_scores
    from ..language import parse

    scene = scene_for(asset, encoder)
    text = parse(command).directives[0].query_text
    s = semantic_scores(encoder.encode([text]), scene, DEFAULT_GROUNDING, mode=mode, texts=[text])[0]
    best = np.flatnonzero(s >= s.max() - 1e-6)
    return scene.names[int(rng.choice(best))]


def anchor_field_probes(encoder, *, size: int, device: str = "cpu", quick: bool = False) -> dict:
    """Table supp_anchor_field on the constructed probes (see the module docstring)."""
    rng = np.random.default_rng(0)
    modes = ("field", "anchor", "combined")
    probes: dict[str, list] = {"anchor-decisive": [], "field-decisive": [], "consistent": []}
    seconds = 0.0
    for src in PROBE_SIBLINGS[:2] if quick else PROBE_SIBLINGS:  # same-noun siblings: anchors tie, the field carries the attribute
        asset = _oracle_bind(src, encoder)
        terms = part_terms(asset)
        g = asset.graph
        groups: dict[str, list[str]] = {}
        for n, t in terms.items():
            if g.is_movable(n) and asset.graph.parts[n].label == t.noun:
                groups.setdefault(t.noun, []).append(n)
        noun, members = max(groups.items(), key=lambda kv: (len(kv[1]), kv[0]))
        members = members[: len(ATTRS)]
        new = dict(terms)
        for attr, n in zip(ATTRS, members):
            new[n] = PartTerms(noun, f"{attr} {terms[n].phrase}")
        seconds += _distill_with(asset, new, encoder, size=size, device=device, seed=1).seconds
        for attr, n in zip(ATTRS, members):
            cmd = f"open the {attr} {noun}"
            probes["anchor-decisive"].append({"asset": src, "command": cmd, "target": n, "siblings": len(members),
                                              **{m: _pick(asset, cmd, encoder, m, rng) == n for m in modes}})
    for src in PROBE_UNIQUE[:2] if quick else PROBE_UNIQUE:
        base = _oracle_bind(src, encoder)
        terms = part_terms(base)
        g = base.graph
        nouns = [terms[n].noun for n in terms if g.is_movable(n)]
        unique = [n for n in terms if g.is_movable(n) and nouns.count(terms[n].noun) == 1
                  and base.graph.parts[n].label == terms[n].noun]
        # consistent: anchors and field both right
        seconds += _distill_with(base, terms, encoder, size=size, device=device, seed=2).seconds
        for n in unique:
            cmd = f"open the {terms[n].noun}"
            probes["consistent"].append({"asset": src, "command": cmd, "target": n,
                                         **{m: _pick(base, cmd, encoder, m, rng) == n for m in modes}})
        # field-decisive: a distractor's field matches the query, the target's field is confused
        pair = None
        for t in unique:
            alts = CONFUSABLE_NOUNS.get(terms[t].noun)
            if not alts:
                continue
            others = [d for d in terms if g.is_movable(d) and d != t and terms[d].noun != terms[t].noun
                      and t not in g.path_to_root(d)]
            if others:
                pair = (t, others[0], alts[0])
                break
        if pair is None:
            continue
        t, d, alt = pair
        asset = _oracle_bind(src, encoder)
        new = dict(terms)
        new[d] = PartTerms(terms[t].noun, terms[t].phrase)
        new[t] = PartTerms(alt, terms[t].phrase.replace(terms[t].noun, alt))
        seconds += _distill_with(asset, new, encoder, size=size, device=device, seed=3).seconds
        cmd = f"open the {terms[t].noun}"
        probes["field-decisive"].append({"asset": src, "command": cmd, "target": t, "distractor": d,
                                         **{m: _pick(asset, cmd, encoder, m, rng) == t for m in modes}})
    acc = {k: {m: float(np.mean([p[m] for p in v])) if v else float("nan") for m in modes} | {"count": len(v)}
           for k, v in probes.items()}
    return {"accuracy": acc, "probes": probes, "distill_seconds": seconds, "image_size": size}
