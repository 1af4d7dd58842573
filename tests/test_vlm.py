"""Vision-language interface: simulated VLM and its noise model, proposals JSON, CLIP adapter."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from artlang_warp.asset import load_asset
from artlang_warp.config import Limits
from artlang_warp.encoders import HashingTextEncoder
from artlang_warp.encoders import vlm as vlm_mod
from artlang_warp.encoders.vlm import (
    CONFUSABLE_NOUNS,
    NOISE_LEVELS,
    NoiseConfig,
    Proposal,
    SimulatedVLM,
    ViewImage,
    VisionLanguageModel,
    head_noun,
    noise_config,
    part_terms,
    read_proposals,
    write_proposals,
)
from artlang_warp.errors import ArtLangError
from artlang_warp.field import view_cameras

ENC = HashingTextEncoder(64)
COS_TOL = 0.03
"""Tolerance of the noise calibration check (mean cosine over a few thousand pixels)."""


@pytest.fixture(scope="module")
def cabinet():
    return load_asset("procedural:cabinet:3")


@pytest.fixture(scope="module")
def front_view(cabinet):
    return ViewImage(camera=view_cameras(cabinet, 4, size=64)[0], asset=cabinet)


def test_head_noun():
    assert head_noun("white freezer door with a bar handle") == "door"
    assert head_noun("handle of the second drawer from the top") == "handle"
    assert head_noun("black metal knob-style handle") == "handle"
    assert head_noun("two drawers") == "drawer"
    assert head_noun("") == ""


def test_noise_levels_and_validation():
    assert noise_config("none") == NoiseConfig()
    assert noise_config(None) is NOISE_LEVELS["default"]
    assert NOISE_LEVELS["heavy"].miss_rate > NOISE_LEVELS["default"].miss_rate > 0
    with pytest.raises(ArtLangError):
        noise_config("extreme")
    with pytest.raises(ArtLangError):
        NoiseConfig(miss_rate=1.5)
    with pytest.raises(ArtLangError):
        NoiseConfig(box_jitter=float("nan"))


def test_part_terms_procedural_and_partnet(cabinet, partnet_dir):
    terms = part_terms(cabinet)
    assert terms["left_door"].noun == "door" and "door" in terms["left_door"].phrase
    fridge = load_asset(partnet_dir / "12036")
    t = part_terms(fridge)
    assert t["link_0"].noun == "door" and t["link_0"].phrase == "refrigerator door"
    # not in semantics.txt: labelled by its URDF visuals' PartNet part name ("handle-17")
    assert t["handle_link_0"].noun == "handle"


def test_simulated_vlm_is_a_vlm(cabinet):
    assert isinstance(SimulatedVLM(cabinet, encoder=ENC), VisionLanguageModel)


def test_oracle_proposals_one_per_visible_part(cabinet, front_view):
    vlm = SimulatedVLM(cabinet, encoder=ENC, noise="none")
    props = vlm.propose(front_view)
    ids = front_view.raster().part_id
    names = cabinet.graph.part_names
    terms = part_terms(cabinet)
    visible = {names[k] for k in np.unique(ids[ids >= 0]) if np.sum(ids == k) >= NoiseConfig().min_pixels}
    assert sorted(p.phrase for p in props) == sorted(terms[n].phrase for n in visible)
    for n in visible:  # every visible part's pixels lie inside the box of a proposal with its phrase
        rows, cols = np.nonzero(ids == names.index(n))
        assert any(p.phrase == terms[n].phrase and p.box_xyxy[0] <= cols.min() and p.box_xyxy[2] >= cols.max()
                   and p.box_xyxy[1] <= rows.min() and p.box_xyxy[3] >= rows.max() for p in props)


def test_oracle_dense_features(cabinet, front_view):
    vlm = SimulatedVLM(cabinet, encoder=ENC, noise="none")
    f = vlm.encode_dense(front_view)
    ids = front_view.raster().part_id
    assert f.shape == (64, 64, ENC.dim) and f.dtype == np.float32
    assert np.all(f[ids < 0] == 0)
    k = cabinet.graph.part_names.index("left_door")
    expect = ENC.encode([part_terms(cabinet)["left_door"].phrase])[0]
    np.testing.assert_allclose(f[ids == k], np.broadcast_to(expect, f[ids == k].shape), atol=1e-6)


def test_feature_noise_is_calibrated(cabinet):
    sigma = 0.5
    view = ViewImage(camera=view_cameras(cabinet, 1, size=96)[0], asset=cabinet)
    clean = SimulatedVLM(cabinet, encoder=HashingTextEncoder(256), noise="none").encode_dense(view)
    noisy = SimulatedVLM(cabinet, encoder=HashingTextEncoder(256), noise=NoiseConfig(feature_noise=sigma)).encode_dense(view)
    m = np.linalg.norm(clean, axis=-1) > 0
    cos = (clean[m] * noisy[m]).sum(-1)
    assert abs(cos.mean() - 1 / np.sqrt(1 + sigma**2)) < COS_TOL
    np.testing.assert_allclose(np.linalg.norm(noisy[m], axis=-1), 1.0, atol=1e-5)


def test_noise_is_seeded(cabinet, front_view):
    a = SimulatedVLM(cabinet, encoder=ENC, noise="heavy", seed=3).propose(front_view)
    b = SimulatedVLM(cabinet, encoder=ENC, noise="heavy", seed=3).propose(front_view)
    c = SimulatedVLM(cabinet, encoder=ENC, noise="heavy", seed=4).propose(front_view)
    assert a == b and a != c


def test_noise_knobs(cabinet, front_view):
    terms = part_terms(cabinet)
    oracle = SimulatedVLM(cabinet, encoder=ENC, noise="none").propose(front_view)
    assert SimulatedVLM(cabinet, encoder=ENC, noise=NoiseConfig(miss_rate=1.0)).propose(front_view) == []
    wrong = SimulatedVLM(cabinet, encoder=ENC, noise=NoiseConfig(mislabel_rate=1.0)).propose(front_view)
    nouns = {t.noun for t in terms.values()}
    for p in wrong:
        true = next(n for n in nouns if any(p.box_xyxy == o.box_xyxy and o.noun == n for o in oracle))
        assert p.noun in CONFUSABLE_NOUNS.get(true, (true,))
    dup = SimulatedVLM(cabinet, encoder=ENC, noise=NoiseConfig(duplicate_rate=1.0)).propose(front_view)
    with_sibling = sum(sum(q.noun == p.noun for q in oracle) > 1 for p in oracle)
    assert with_sibling >= 3 and len(dup) == len(oracle) + with_sibling  # parts with visible siblings doubled
    spur = SimulatedVLM(cabinet, encoder=ENC, noise=NoiseConfig(spurious_rate=5.0), seed=1).propose(front_view)
    assert len(spur) > len(oracle)
    jit = SimulatedVLM(cabinet, encoder=ENC, noise=NoiseConfig(box_jitter=0.2)).propose(front_view)
    assert sorted(p.phrase for p in jit) == sorted(p.phrase for p in oracle)
    assert {p.box_xyxy for p in jit} != {p.box_xyxy for p in oracle}


def test_simulated_vlm_needs_a_view(cabinet):
    vlm = SimulatedVLM(cabinet, encoder=ENC)
    with pytest.raises(ArtLangError, match="ViewImage"):
        vlm.encode_dense(np.zeros((8, 8, 3), np.uint8))
    other = load_asset("procedural:box:1")
    with pytest.raises(ArtLangError, match="another asset"):
        vlm.propose(ViewImage(camera=view_cameras(other, 1, size=16)[0], asset=other))


# ------------------------------------------------------------------------------------ proposals JSON
def _props():
    return [Proposal("oak door", (1.0, 2.0, 30.5, 40.0), 0.9), Proposal("drawer", (5.0, 5.0, 9.0, 9.0), 0.25)]


def test_proposals_round_trip(tmp_path, cabinet):
    cam = view_cameras(cabinet, 1, size=48)[0]
    path = write_proposals(tmp_path / "p.json", _props(), cam, state={"left_door_joint": 0.1})
    ps = read_proposals(path)
    assert ps.proposals == _props() and ps.state == {"left_door_joint": 0.1}
    np.testing.assert_allclose(ps.camera.world_to_camera, cam.world_to_camera)
    assert (ps.camera.fx, ps.camera.cx, ps.camera.width, ps.camera.height) == (cam.fx, cam.cx, 48, 48)
    doc = json.loads(path.read_text())
    doc["camera"] = {"K": [[cam.fx, 0, cam.cx], [0, cam.fy, cam.cy], [0, 0, 1]],
                     "camera_to_world": np.linalg.inv(cam.world_to_camera).tolist()}
    (tmp_path / "q.json").write_text(json.dumps(doc))
    np.testing.assert_allclose(read_proposals(tmp_path / "q.json").camera.world_to_camera, cam.world_to_camera,
                               atol=1e-12)


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda d: d.pop("camera"), "camera"),
        (lambda d: d["camera"].update(world_to_camera=[[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]),
         "rigid"),
        (lambda d: d.update(image_size=[0, 10]), "image_size"),
        (lambda d: d["proposals"][0].update(box_xyxy=[10, 0, 5, 5]), "x1 > x0"),
        (lambda d: d["proposals"][0].update(box_xyxy=[0, 0, float("inf"), 5]), "finite"),
        (lambda d: d["proposals"][0].update(score=1.5), "score"),
        (lambda d: d["proposals"][0].update(phrase="x" * 201), "phrase"),
        (lambda d: d["proposals"][0].update(phrase=""), "phrase"),
        (lambda d: d.update(proposals={"a": 1}), "list"),
    ],
)
def test_bad_proposal_files(tmp_path, cabinet, edit, message):
    cam = view_cameras(cabinet, 1, size=48)[0]
    doc = json.loads(write_proposals(tmp_path / "p.json", _props(), cam).read_text())
    edit(doc)
    (tmp_path / "bad.json").write_text(json.dumps(doc))
    with pytest.raises(ArtLangError, match=message):
        read_proposals(tmp_path / "bad.json")


def test_proposal_file_errors(tmp_path, monkeypatch, cabinet):
    with pytest.raises(ArtLangError, match="not found"):
        read_proposals(tmp_path / "missing.json")
    (tmp_path / "x.json").write_text("{not json")
    with pytest.raises(ArtLangError, match="not valid JSON"):
        read_proposals(tmp_path / "x.json")
    monkeypatch.setattr(vlm_mod, "LIMITS", dataclasses.replace(Limits(), max_proposals=1))
    write_proposals(tmp_path / "p.json", _props(), view_cameras(cabinet, 1, size=48)[0])
    with pytest.raises(ArtLangError, match="limit"):
        read_proposals(tmp_path / "p.json")


# ------------------------------------------------------------------------------------ CLIP adapter
def _bytes_to_unicode() -> list[str]:
    bs = list(range(ord("!"), ord("~") + 1)) + list(range(ord("¡"), ord("¬") + 1)) + list(range(ord("®"), ord("ÿ") + 1))
    cs, n = bs[:], 0
    for b in range(256):
        if b not in bs:
            bs.append(b)
            cs.append(256 + n)
            n += 1
    return [chr(c) for c in cs]


def make_tiny_clip(d):
    """Save a randomly initialised tiny CLIP checkpoint with a character-level tokenizer in ``d``."""
    import torch
    import transformers as tf

    chars = _bytes_to_unicode()
    vocab = {c: i for i, c in enumerate(chars)}
    vocab.update({c + "</w>": len(chars) + i for i, c in enumerate(chars)})
    vocab["<|startoftext|>"] = len(vocab)
    vocab["<|endoftext|>"] = len(vocab)
    eos, bos = vocab["<|endoftext|>"], vocab["<|startoftext|>"]
    torch.manual_seed(0)
    cfg = tf.CLIPConfig(
        text_config=dict(vocab_size=len(vocab), hidden_size=32, intermediate_size=37, num_hidden_layers=2,
                         num_attention_heads=2, max_position_embeddings=32, eos_token_id=eos, bos_token_id=bos,
                         pad_token_id=eos),
        vision_config=dict(hidden_size=32, intermediate_size=37, num_hidden_layers=2, num_attention_heads=2,
                           image_size=32, patch_size=8),
        projection_dim=16,
    )
    tf.CLIPModel(cfg).save_pretrained(d)
    tf.CLIPTokenizer(vocab=vocab, merges=[]).save_pretrained(d)
    return d


@pytest.fixture(scope="module")
def tiny_clip(tmp_path_factory):
    pytest.importorskip("transformers")
    return make_tiny_clip(tmp_path_factory.mktemp("tiny_clip"))


def test_clip_adapter_text_and_dense(tiny_clip):
    import torch

    from artlang_warp.encoders.clip_adapter import HFCLIPDenseVLM

    vlm = HFCLIPDenseVLM(tiny_clip)
    assert isinstance(vlm, VisionLanguageModel) and vlm.dim == 16
    t = vlm.text_encoder.encode(["door", "a drawer", "door"])
    assert t.shape == (3, 16)
    np.testing.assert_allclose(np.linalg.norm(t, axis=1), 1.0, atol=1e-5)
    np.testing.assert_allclose(t[0], t[2])
    img = (np.random.default_rng(0).random((40, 48, 3)) * 255).astype(np.uint8)
    f = vlm.encode_dense(img)
    assert f.shape == (40, 48, 16)
    np.testing.assert_allclose(np.linalg.norm(f, axis=-1), 1.0, atol=1e-5)
    # MaskCLIP: the last block's value path on the input the block actually receives
    m = vlm._model
    seen = {}

    def grab(module, args, kwargs):
        seen["h"] = args[0] if args else kwargs["hidden_states"]

    hook = m.vision_model.encoder.layers[-1].register_forward_pre_hook(grab, with_kwargs=True)
    try:
        patches = vlm.patch_features(img)
    finally:
        hook.remove()
    last = m.vision_model.encoder.layers[-1]
    with torch.no_grad():
        h = seen["h"]
        v = last.self_attn.out_proj(last.self_attn.v_proj(last.layer_norm1(h)))
        ref = torch.nn.functional.normalize(m.visual_projection(m.vision_model.post_layernorm(v))[0, 1:], dim=-1)
    np.testing.assert_allclose(patches.reshape(-1, 16), ref.numpy(), atol=1e-5)


def test_clip_adapter_proposals_and_errors(tiny_clip, tmp_path, cabinet):
    from artlang_warp.encoders.clip_adapter import HFCLIPDenseVLM

    with pytest.raises(ArtLangError, match="config.json"):
        HFCLIPDenseVLM(tmp_path / "nothing")
    img = np.zeros((48, 48, 3), np.uint8)
    with pytest.raises(ArtLangError, match="proposal"):
        HFCLIPDenseVLM(tiny_clip).propose(img)
    path = write_proposals(tmp_path / "p.json", _props(), view_cameras(cabinet, 1, size=48)[0])
    vlm = HFCLIPDenseVLM(tiny_clip, proposals=path)
    assert vlm.propose(img) == _props()
    with pytest.raises(ArtLangError, match="image"):
        vlm.propose(np.zeros((20, 20, 3), np.uint8))
