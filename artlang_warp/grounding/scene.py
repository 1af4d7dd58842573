"""Per-asset grounding context: part geometry at rest, anchors, endpoints; computed once and cached."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..actuation.endpoint import EndpointDecision, classify_endpoints, static_parts
from ..asset.model import Asset
from ..asset.sampling import triangle_areas
from ..encoders.text import TextEncoder

__all__ = ["Scene", "scene_for", "anchor_text", "moves_with", "moving_kinds", "carries"]


def anchor_text(label: str | None) -> str:
    """The anchor phrase of a part label: the label without spatial words ("left door" → "door").

    Spatial words are handled by the spatial score from geometry; keeping them in the anchor would
    let a stale label override the geometry.
    """
    if not label:
        return "part"
    from ..errors import ParseError
    from ..language import RelationType, parse

    try:
        g = parse(label)
    except ParseError:
        return label
    ds = g.directives
    if len(ds) == 2 and not ds[1].actionable and ds[0].query_text and ds[1].query_text and any(
            r.source == 0 and r.target == 1 and r.relation is RelationType.ATTACHED_TO for r in g.relations):
        return f"{ds[1].query_text} {ds[0].query_text}"  # "top drawer handle" → "drawer handle"
    if len(ds) != 1:
        return label
    return ds[0].query_text or label


@dataclass
class Scene:
    """Everything grounding needs about one asset, as arrays over its candidate parts."""

    names: list[str]
    """Candidate parts (parts with geometry), in graph order."""
    centroids: np.ndarray
    """(K, 3) area-weighted surface centroids at rest, base frame, metres."""
    lo: np.ndarray
    """(K, 3) bounding-box minima at rest."""
    hi: np.ndarray
    """(K, 3) bounding-box maxima at rest."""
    movable: np.ndarray
    """(K,) bool: the part has a driving joint."""
    joints: list[str | None]
    """(K,) driving joint name per part (None for static parts)."""
    anchors: np.ndarray
    """(K, d) anchor embeddings a_k."""
    anchor_texts: list[str]
    """(K,) the anchor phrases."""
    endpoints: dict[str, EndpointDecision]
    """Endpoint decision per movable joint."""
    graph_distance: np.ndarray
    """(K, K) joint count on the tree path between parts."""
    lineal: np.ndarray
    """(K, K) bool: one part lies on the other's path to the root (a part is lineal to itself)."""
    size: float
    """Diagonal of the whole asset's box at rest (m): the scale of spatial normalisations."""
    field_pool: object | None = None
    """Dense-field pooling data (features, weights, part ids) when the asset has a distilled field."""
    inner: list[tuple[str, ...] | None] = field(default_factory=list)
    """(K,) the components modelled inside each part's own mesh ("handle" for a PartNet door), or None
    where the asset does not say (``inner_components``)."""
    components: tuple[np.ndarray, np.ndarray] | None = None
    """(embeddings (M, d), part index (M,)) of the components modelled inside parts' own meshes (a
    handle in a door's link: "handle", "door handle"), or None when no part has one."""
    extras: dict = field(default_factory=dict)


def moves_with(scene: "Scene") -> np.ndarray:
    """(K, K) bool: the two parts are driven by one joint (a drawer and the handle fixed to it), so
    one cannot stand beside, above or between the other."""
    cached = scene.extras.get("moves_with")
    if cached is None or cached.shape[0] != len(scene.joints):
        ids = {name: i for i, name in enumerate(dict.fromkeys(x for x in scene.joints if x is not None))}
        j = np.array([ids.get(x, -1) for x in scene.joints])
        cached = scene.extras["moves_with"] = (j[:, None] == j[None, :]) & (j[:, None] >= 0)
    return cached


def moving_kinds(scene: "Scene") -> frozenset[str]:
    """The kinds of moving part on the asset: the last words of movable parts' anchors ("door")."""
    cached = scene.extras.get("moving_kinds")
    if cached is None:
        cached = scene.extras["moving_kinds"] = frozenset(
            t.split()[-1] for t, m in zip(scene.anchor_texts, scene.movable) if m and t)
    return cached


def _geometry(asset: Asset, names: list[str]):
    g = asset.graph
    posed = g.posed_vertices(g.rest_configuration())
    cents, los, his = [], [], []
    for n in names:
        v, f = posed[n], g.parts[n].faces
        a = triangle_areas(v, f)
        c = v[f].mean(axis=1)
        cents.append((a[:, None] * c).sum(0) / a.sum() if a.sum() > 0 else v.mean(0))
        los.append(v.min(0))
        his.append(v.max(0))
    return np.array(cents).reshape(-1, 3), np.array(los).reshape(-1, 3), np.array(his).reshape(-1, 3)


def scene_for(asset: Asset, encoder: TextEncoder) -> Scene:
    """The cached Scene of an asset for an encoder (recomputed when labels or the encoder change)."""
    g = asset.graph
    parts = tuple((n, p.label, p.attributes.get("visual_parts")) for n, p in g.parts.items())
    key = (encoder.name, parts, g.frame.to_json()["up"], g.frame.to_json()["front"],
           id(asset.arrays.get("field/features")))
    cache = getattr(asset, "_scene_cache", None)
    if cache is not None and cache[0] == key:
        return cache[1]
    names = [n for n, p in g.parts.items() if p.has_geometry]
    cents, lo, hi = _geometry(asset, names)
    joints = [None if g.driving_joint(n) is None else g.driving_joint(n).name for n in names]
    texts = [anchor_text(g.parts[n].label) for n in names]
    inner = [inner_components(g.parts[n], t) for n, t in zip(names, texts)]
    anchors = encoder.encode(texts) if names else np.zeros((0, encoder.dim), np.float32)
    dist = np.array([[g.graph_distance(a, b) for b in names] for a in names], dtype=np.float64).reshape(len(names), -1)
    paths = [set(g.path_to_root(n)) for n in names]
    lineal = np.array([[a in pb or b in pa for b, pb in zip(names, paths)] for a, pa in zip(names, paths)],
                      dtype=bool).reshape(len(names), -1)
    allv = np.concatenate([lo, hi]) if len(names) else np.zeros((2, 3))
    size = float(np.linalg.norm(allv.max(0) - allv.min(0))) or 1.0
    scene = Scene(names=names, centroids=cents, lo=lo, hi=hi, movable=np.array([j is not None for j in joints]),
                  joints=joints, anchors=np.asarray(anchors, np.float32), anchor_texts=texts,
                  endpoints=classify_endpoints(g), graph_distance=dist, lineal=lineal, size=size,
                  field_pool=_field_pool(asset, names, encoder),
                  inner=inner, components=_components(inner, texts, encoder))
    scene.extras["static"] = static_parts(g)
    object.__setattr__(asset, "_scene_cache", (key, scene))
    return scene


def inner_components(part, anchor: str) -> tuple[str, ...] | None:
    """The components a part's own mesh carries: its ``visual_parts`` whose last word is a component
    noun ("handle", "knob"), other than what the part itself is; None where the asset does not list
    the pieces of its meshes."""
    from ..language.lexicon import COMPONENT_NOUNS

    listed = part.attributes.get("visual_parts")
    if not isinstance(listed, str):
        return None
    own = anchor.split()[-1] if anchor else ""
    names = (n.strip() for n in listed.split(","))
    return tuple(n for n in names if n and n.split()[-1] in COMPONENT_NOUNS and n.split()[-1] != own)


def carries(scene: "Scene", k: int, noun: str | None) -> bool | None:
    """Whether part k's own mesh carries a component of this noun ("handle" on a PartNet door); None
    where the asset does not list the pieces of its meshes."""
    comps = scene.inner[k] if scene.inner else None
    if comps is None:
        return None
    return bool(noun) and any(c.split()[-1] == noun for c in comps)


def _components(inner: list[tuple[str, ...] | None], texts: list[str], encoder: TextEncoder):
    """Embeddings of each inner component as itself ("handle") and on its host ("door handle"), and
    of the kind of a part named as a component on a host ("drawer handle" is a handle: the encoder
    puts "handle" nearer "door handle" than "drawer handle", which would split the handles' kind)."""
    from ..language.lexicon import COMPONENT_NOUNS

    phrases, owner = [], []
    for k, (comps, anchor) in enumerate(zip(inner, texts)):
        words = anchor.split()
        own = [words[-1]] if len(words) > 1 and words[-1] in COMPONENT_NOUNS else []
        for c in comps or ():
            own += [c, f"{anchor} {c}"] if anchor != "part" else [c]
        phrases += own
        owner += [k] * len(own)
    if not phrases:
        return None
    return np.asarray(encoder.encode(phrases), np.float32), np.array(owner, dtype=np.int64)


def _field_pool(asset: Asset, names: list[str], encoder: TextEncoder):
    """(features (N, d), weights (N,), part index into ``names`` (N,)) of a distilled field, if any.

    A field distilled in another encoder's text space is not comparable with this encoder's queries:
    it is ignored (with a warning) rather than mixed in.
    """
    a = asset.arrays
    if "field/features" not in a or "field/part_names" not in a:
        return None
    feats = np.asarray(a["field/features"])
    made_with = (asset.meta.get("field") or {}).get("encoder")
    if (made_with is not None and made_with != encoder.name) or feats.ndim != 2 or feats.shape[1] != encoder.dim:
        import warnings

        warnings.warn(f"the asset's field was distilled with encoder {made_with!r} ({feats.shape[-1]}-d); grounding "
                      f"with {encoder.name!r} ({encoder.dim}-d) uses the part anchors only", stacklevel=3)
        return None
    weights = np.asarray(a.get("field/weights", np.ones(len(feats))), np.float32)
    part_names = [str(x) for x in np.asarray(a["field/part_names"])]
    sample_part = np.asarray(a["field/part_ids"], np.int64)
    index = {n: i for i, n in enumerate(names)}
    remap = np.array([index.get(n, -1) for n in part_names], dtype=np.int64)
    ids = remap[sample_part]
    keep = ids >= 0
    return feats[keep], weights[keep], ids[keep].astype(np.int32)
