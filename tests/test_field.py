"""Field: surface samples, distillation renderers (Warp vs sparse twin), prototypes, label_asset, CLI."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from artlang_warp.asset import load_asset, load_asset_dir
from artlang_warp.config import DEFAULT_FIELD
from artlang_warp.encoders import HashingTextEncoder
from artlang_warp.encoders.vlm import SimulatedVLM, part_terms
from artlang_warp.field import distill_field, field_samples, label_asset, view_cameras
from artlang_warp.field import distill as distill_mod
from artlang_warp.field.prototypes import fill_unseen

ENC = HashingTextEncoder(32)
RENDER_RTOL = 1e-4
"""Tolerance between the Warp and the sparse renderer (float32 sums in different orders)."""


@pytest.fixture(scope="module")
def box():
    return load_asset("procedural:box:1")


def test_samples_cover_every_part(box):
    s = field_samples(box, count=1500)
    assert 1000 < s.count < 3000
    for k, name in enumerate(s.part_names):
        part = box.graph.parts[name]
        assert s.areas[s.part_ids == k].sum() == pytest.approx(part.surface_area, rel=1e-9)
    tri = s.points[s.faces]
    refined = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1).sum()
    assert refined == pytest.approx(sum(p.surface_area for p in box.graph.parts.values()), rel=1e-9)
    assert np.all(s.face_part_ids == s.part_ids[s.faces[:, 0]])
    assert field_samples(box, count=1500).points.tobytes() == s.points.tobytes()  # deterministic


def test_samples_follow_the_joints(box):
    s = field_samples(box, count=500)
    j = box.graph.movable_joints[0]
    lid = s.part_ids == s.part_names.index(j.child)
    rest, opened = s.posed(box), s.posed(box, {j.name: j.q1})
    assert np.allclose(rest[~lid], opened[~lid]) and not np.allclose(rest[lid], opened[lid])
    tf = box.graph.fk({j.name: j.q1})[j.child]
    np.testing.assert_allclose(opened[lid], s.points[lid] @ tf[:3, :3].T + tf[:3, 3])


def test_view_cameras_frame_the_asset(box):
    cams = view_cameras(box, 4, size=64)
    v, _, _ = box.graph.posed_mesh()
    center = 0.5 * (v.min(0) + v.max(0))
    d = cams[0].eye - center
    assert np.dot(d / np.linalg.norm(d), box.graph.frame.front) > 0.8  # the first camera stands in front
    for cam in cams:
        pc = v @ cam.world_to_camera[:3, :3].T + cam.world_to_camera[:3, 3]
        x, y = cam.fx * pc[:, 0] / pc[:, 2] + cam.cx, cam.fy * pc[:, 1] / pc[:, 2] + cam.cy
        assert x.min() >= 0 and x.max() <= 63 and y.min() >= 0 and y.max() <= 63


def _views(asset, samples, size=32, count=2):
    vlm = SimulatedVLM(asset, encoder=ENC, noise="default", seed=1)
    return distill_mod.view_targets(asset, samples, vlm, view_cameras(asset, count, size=size))


def test_sparse_renderer_matches_the_warp_kernels(box):
    torch = pytest.importorskip("torch")
    s = field_samples(box, count=300)
    views = _views(box, s)
    theta0 = torch.randn(s.count, ENC.dim, generator=torch.Generator().manual_seed(0))
    out = {}
    for renderer in ("warp", "sparse"):
        theta = theta0.clone().requires_grad_(True)
        loss = distill_mod._loss_fn(views, s.faces, s.count, renderer, torch, torch.device("cpu"))(theta)
        loss.backward()
        out[renderer] = (float(loss.detach()), theta.grad.numpy().copy())
    assert out["warp"][0] == pytest.approx(out["sparse"][0], rel=RENDER_RTOL)
    np.testing.assert_allclose(out["warp"][1], out["sparse"][1], rtol=RENDER_RTOL, atol=1e-7)


def test_sparse_backward_matches_autograd(box):
    torch = pytest.importorskip("torch")
    s = field_samples(box, count=300)
    views = _views(box, s)
    W = distill_mod._sparse_weights(views, s.faces, s.count)
    targets = np.concatenate([v.targets for v in views])
    theta = torch.randn(s.count, ENC.dim, generator=torch.Generator().manual_seed(1), requires_grad=True)
    loss = distill_mod._sparse_cosine_loss(W, targets, torch)(theta)
    loss.backward()
    Wd = torch.from_numpy(W.toarray())
    ref_theta = theta.detach().clone().requires_grad_(True)
    raw = Wd @ ref_theta
    ref = 1 - (torch.nn.functional.normalize(raw, dim=1, eps=1e-8) * torch.from_numpy(targets)).sum() / len(targets)
    ref.backward()
    assert float(loss.detach()) == pytest.approx(float(ref.detach()), rel=1e-5)
    np.testing.assert_allclose(theta.grad.numpy(), ref_theta.grad.numpy(), rtol=1e-4, atol=1e-7)


def test_distillation_recovers_part_phrases(box):
    vlm = SimulatedVLM(box, encoder=ENC, noise="none")
    res = distill_field(box, vlm, views=4, image_size=48, sample_count=800, steps=120)
    assert res.losses[-1] < 0.3 * res.losses[0]
    terms = part_terms(box)
    names = res.samples.part_names
    phrases = ENC.encode([terms[n].phrase for n in names])
    sim = res.prototypes @ phrases.T
    assert np.all(np.argmax(sim, axis=1) == np.arange(len(names)))  # each prototype is nearest its own phrase
    assert np.all(np.diag(sim) > 0.9)
    np.testing.assert_allclose(np.linalg.norm(res.features[res.weights > 0], axis=1), 1.0, atol=1e-5)


def test_distillation_stops_on_plateau(box):
    vlm = SimulatedVLM(box, encoder=ENC, noise="none")
    cfg = dataclasses.replace(DEFAULT_FIELD, max_steps=400, lr=1e-2)
    res = distill_field(box, vlm, views=2, image_size=32, sample_count=300, config=cfg, window=10, tol=1e-2)
    assert res.converged and res.steps < 400


def test_unseen_parts_get_no_weight():
    feats = np.eye(4, dtype=np.float32)[[0, 1, 2, 3]]
    part_ids = np.array([0, 0, 1, 1])
    vis = np.array([1.0, 0.0, 0.0, 0.0], np.float32)
    protos = np.array([[1, 0, 0, 0], [0, 0, 0, 0]], np.float32)
    f, w = fill_unseen(feats, np.ones(4, np.float32), part_ids, vis, protos)
    np.testing.assert_array_equal(f[1], protos[0])  # an unseen sample of a seen part takes the prototype
    np.testing.assert_array_equal(w, [1, 1, 0, 0])  # a part nobody saw gets no weight


def test_label_asset_caches_the_field(tmp_path):
    asset = load_asset("procedural:cabinet:3")
    rep = label_asset(asset, encoder=ENC, views=3, steps=15, image_size=32, sample_count=600, progress=False,
                      noise="none")
    a = asset.arrays
    N, P = len(a["field/features"]), asset.graph.part_count
    assert a["field/features"].shape == (N, ENC.dim) and a["field/features"].dtype == np.float16
    assert a["field/weights"].shape == (N,) and a["field/part_ids"].shape == (N,)
    assert list(a["field/part_names"]) == asset.graph.part_names and a["field/prototypes"].shape == (P, ENC.dim)
    assert asset.meta["field"]["encoder"] == ENC.name and asset.meta["binding"]["naming"]["named_wrong"] == 0
    assert rep.naming.named_correct == rep.naming.total and rep.matches["left_door"].endswith("handle")
    assert asset.graph.parts["left_door"].label == "door"
    asset.save(tmp_path / "labelled")
    back = load_asset_dir(tmp_path / "labelled")
    for k, v in a.items():
        np.testing.assert_array_equal(back.arrays[k], v)
    from artlang_warp.grounding import scene_for
    from artlang_warp.grounding.scores import semantic_scores
    from artlang_warp.config import DEFAULT_GROUNDING

    scene = scene_for(back, ENC)
    assert scene.field_pool is not None
    q = ENC.encode(["door"])
    assert not np.allclose(semantic_scores(q, scene, DEFAULT_GROUNDING, mode="field"),
                           semantic_scores(q, scene, DEFAULT_GROUNDING, mode="anchor"))


def test_label_asset_with_clip_and_a_proposals_file(tmp_path):
    pytest.importorskip("transformers")
    from test_vlm import make_tiny_clip

    from artlang_warp.encoders.clip_adapter import HFCLIPDenseVLM
    from artlang_warp.encoders.vlm import ViewImage, write_proposals

    clip_dir = make_tiny_clip(tmp_path / "clip")
    asset = load_asset("procedural:box:1")
    cam = view_cameras(asset, 1, size=48)[0]
    props = SimulatedVLM(asset, encoder=ENC, noise="none").propose(ViewImage(camera=cam, asset=asset))
    path = write_proposals(tmp_path / "p.json", props, cam)
    vlm = HFCLIPDenseVLM(clip_dir, proposals=path)
    rep = label_asset(asset, vlm=vlm, proposals=path, views=2, steps=3, image_size=32, sample_count=300,
                      progress=False)
    assert rep.reference_view is None and rep.binding.parts["lid"].noun == "lid"
    assert asset.arrays["field/features"].shape[1] == vlm.dim and asset.meta["field"]["encoder"] == vlm.name


def test_cli_label(tmp_path, capsys):
    from artlang_warp.cli.main import main

    out = tmp_path / "box_labelled"
    rc = main(["label", "procedural:box:1", "--views", "2", "--steps", "5", "--image-size", "32", "--encoder",
               "hashing", "--noise", "none", "--out", str(out), "--quiet"])
    assert rc == 0
    assert (out / "binding.png").is_file() and load_asset_dir(out).arrays["field/features"].shape[0] > 0
    assert "wrote" in capsys.readouterr().out
    (tmp_path / "bad.json").write_text("[]")
    rc = main(["label", "procedural:box:1", "--proposals", str(tmp_path / "bad.json"), "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "proposals file" in err
    assert not (tmp_path / "x").exists()


@pytest.mark.cuda
def test_distillation_on_cuda(box):
    from artlang_warp.kernels._warp import cuda_devices

    if not cuda_devices():
        pytest.skip("no CUDA device")
    vlm = SimulatedVLM(box, encoder=ENC, noise="none")
    cpu = distill_field(box, vlm, views=2, image_size=32, sample_count=300, steps=20, renderer="sparse")
    gpu = distill_field(box, vlm, views=2, image_size=32, sample_count=300, steps=20, device="cuda:0")
    assert gpu.renderer == "warp"
    np.testing.assert_allclose(gpu.losses, cpu.losses, rtol=1e-3, atol=1e-4)
