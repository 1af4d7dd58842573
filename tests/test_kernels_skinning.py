"""Batched FK skinning kernel against its float64 NumPy twin (Eqs. forward_kinematics, point_kinematic_map)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
import warp as wp

from artlang_warp.errors import KernelError
from artlang_warp.kernels import part_transforms, skin, skinning
from artlang_warp.kernels._warp import cuda_devices
from artlang_warp.kernels.reference import (
    part_transforms_reference,
    skin_reference,
    skin_torch,
    twist_exp_reference,
)

HAS_CUDA = bool(cuda_devices())
DEVICES = [
    "cpu",
    pytest.param("cuda:0", marks=[pytest.mark.cuda, pytest.mark.skipif(not HAS_CUDA, reason="no CUDA device")]),
]

SKIN_ATOL = 2e-5
"""Absolute tolerance (metres) of float32 kernels against float64, for coordinates of order 1 m."""
EXP_ATOL = 1e-6
"""Tolerance of the float64 twist exponential against scipy's expm."""


def _rigid(rng) -> np.ndarray:
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    q *= np.sign(np.linalg.det(q))
    m = np.eye(4)
    m[:3, :3] = q
    m[:3, 3] = rng.uniform(-0.5, 0.5, 3)
    return m


def random_chain(rng, K: int, B: int):
    """A random tree with revolute, prismatic, helical (non-unit ω), fixed joints and a fixed root."""
    parents = np.array([-1] + [int(rng.integers(-1, k)) if k > 1 else 0 for k in range(1, K)], dtype=np.int32)
    twists = np.zeros((K, 6))
    for k in range(1, K):
        kind = rng.integers(4)
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        point = rng.uniform(-0.3, 0.3, 3)
        if kind == 0:  # revolute about an axis through `point`
            twists[k] = np.r_[-np.cross(axis, point), axis]
        elif kind == 1:  # prismatic
            twists[k] = np.r_[axis, 0, 0, 0]
        elif kind == 2:  # screw with |ω| != 1
            twists[k] = np.r_[rng.normal(size=3) * 0.2, axis * rng.uniform(0.2, 2.5)]
        # kind 3: fixed joint, zero twist
    J0 = np.stack([_rigid(rng) for _ in range(K)])
    q0 = rng.uniform(-0.5, 0.5, K)
    q = rng.uniform(-2.0, 2.0, (B, K))
    q[:, ::3] = q0[::3] + rng.choice([0.0, 1e-7, -3e-4], size=(B, len(q0[::3])))  # small angles
    return parents, twists, J0, q0, q


def _twist_matrix(xi):
    v, w = xi[:3], xi[3:]
    m = np.zeros((4, 4))
    m[:3, :3] = [[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]
    m[:3, 3] = v
    return m


@pytest.mark.parametrize(
    "xi,theta",
    [
        ([0.1, -0.2, 0.3, 0, 0, 1], 0.7),
        ([0.1, -0.2, 0.3, 0.6, 0.0, 0.8], -2.9),
        ([0.5, 0.1, -0.2, 0, 0, 0], 1.3),
        ([0.1, 0.2, 0.3, 1e-5, -2e-5, 1e-5], 3.0),
        ([0.3, 0.0, -0.1, 0.0, 2.5, 0.0], 0.05),
        ([0.2, 0.2, 0.2, 0.0, 0.0, 1.0], 1e-9),
    ],
)
def test_twist_exponential_matches_expm(xi, theta):
    xi = np.asarray(xi, dtype=np.float64)
    expected = scipy.linalg.expm(_twist_matrix(xi) * theta)
    np.testing.assert_allclose(twist_exp_reference(xi, theta), expected, atol=EXP_ATOL)
    # the kernel: a single link hanging from the world with J(0) = I
    T = part_transforms([-1], xi[None], np.eye(4)[None], [0.0], [[theta]])
    np.testing.assert_allclose(T[0, 0], expected, atol=SKIN_ATOL)


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("K,B", [(1, 1), (7, 4), (24, 33)])
@pytest.mark.parametrize("tree", [None, True, False], ids=["default", "tree", "ordered"])
def test_part_transforms_match_reference(device, K, B, tree, monkeypatch):
    # both kernels on every device: one thread per (configuration, link) walking to the root (the
    # CUDA default) and one per configuration walking the links in order (the CPU default)
    monkeypatch.setattr(skinning, "TRANSFORMS_TREE", tree)
    rng = np.random.default_rng(K * 100 + B)
    chain = random_chain(rng, K, B)
    got = part_transforms(*chain, device=device)
    assert got.shape == (B, K, 4, 4) and got.dtype == np.float32
    np.testing.assert_allclose(got, part_transforms_reference(*chain), atol=SKIN_ATOL)


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("tree", [True, False], ids=["tree", "ordered"])
def test_deep_serial_chain_matches_reference(device, tree, monkeypatch):
    # a 40-link chain, each link hanging from the one before: the tree kernel walks 40 ancestors
    monkeypatch.setattr(skinning, "TRANSFORMS_TREE", tree)
    rng = np.random.default_rng(40)
    parents, twists, J0, q0, q = random_chain(rng, 40, 5)
    parents = np.arange(-1, 39, dtype=np.int32)
    J0[:, :3, :3] = np.eye(3)  # short offsets, so the chain stays near metre scale
    J0[:, :3, 3] *= 0.1
    chain = parents, twists, J0, q0, q
    got = part_transforms(*chain, device=device)
    np.testing.assert_allclose(got, part_transforms_reference(*chain), atol=10 * SKIN_ATOL)


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("K,B,V", [(1, 1, 1), (5, 3, 257), (6, 13, 500), (12, 16, 4000)])
def test_skin_matches_reference(device, K, B, V):
    rng = np.random.default_rng(V)
    chain = random_chain(rng, K, B)
    ids = rng.integers(0, max(K - 1, 1), V).astype(np.int32)  # part K-1 stays empty when K > 1
    verts = rng.uniform(-1, 1, (V, 3))
    normals = rng.normal(size=(V, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    got = skin(*chain, verts, ids, normals, device=device)
    T, v_ref, n_ref = skin_reference(*chain, verts, ids, normals)
    assert got.vertices.shape == (B, V, 3) and got.normals.shape == (B, V, 3)
    np.testing.assert_allclose(got.transforms, T, atol=SKIN_ATOL)
    np.testing.assert_allclose(got.vertices, v_ref, atol=SKIN_ATOL)
    np.testing.assert_allclose(got.normals, n_ref, atol=SKIN_ATOL)
    np.testing.assert_allclose(np.linalg.norm(got.normals, axis=-1), 1.0, atol=SKIN_ATOL)


@pytest.mark.parametrize("device", DEVICES)
def test_skin_without_normals_and_empty_inputs(device):
    rng = np.random.default_rng(3)
    chain = random_chain(rng, 4, 2)
    res = skin(*chain, rng.uniform(size=(10, 3)), np.zeros(10, np.int32), device=device)
    assert res.normals is None and res.vertices.shape == (2, 10, 3)
    empty_v = skin(*chain, np.zeros((0, 3)), np.zeros(0, np.int32), device=device)
    assert empty_v.vertices.shape == (2, 0, 3)
    parents, twists, J0, q0, _ = chain
    empty_b = skin(parents, twists, J0, q0, np.zeros((0, 4)), rng.uniform(size=(5, 3)), np.zeros(5, np.int32), device=device)
    assert empty_b.vertices.shape == (0, 5, 3) and empty_b.transforms.shape == (0, 4, 4, 4)


@pytest.mark.parametrize("device", DEVICES)
def test_fixed_joints_ignore_their_coordinate(device):
    rng = np.random.default_rng(5)
    parents, twists, J0, q0, q = random_chain(rng, 6, 3)
    twists[2] = 0.0
    q_nan = q.copy()
    q_nan[:, 2] = np.nan
    q_nan[:, 0] = np.inf  # the root has a zero twist too
    np.testing.assert_allclose(
        part_transforms(parents, twists, J0, q0, q_nan, device=device),
        part_transforms(parents, twists, J0, q0, q, device=device),
    )


@pytest.mark.parametrize("device", DEVICES)
def test_warp_arrays_in_and_out(device):
    rng = np.random.default_rng(8)
    chain = random_chain(rng, 5, 4)
    verts = rng.uniform(-1, 1, (50, 3)).astype(np.float32)
    ids = rng.integers(0, 5, 50).astype(np.int32)
    as_warp = [wp.array(np.asarray(a, dtype=np.int32 if i == 0 else np.float32), device=device) for i, a in enumerate(chain)]
    res = skin(*as_warp, wp.array(verts, dtype=wp.vec3, device=device), wp.array(ids, device=device), device=device, return_warp=True)
    assert isinstance(res.vertices, wp.array) and res.vertices.dtype == wp.vec3 and res.vertices.shape == (4, 50)
    assert res.transforms.dtype == wp.mat44
    np.testing.assert_allclose(res.vertices.numpy(), skin_reference(*chain, verts, ids)[1], atol=SKIN_ATOL)


def test_torch_twin_matches_reference():
    torch = pytest.importorskip("torch")
    rng = np.random.default_rng(11)
    chain = random_chain(rng, 9, 5)
    V = 300
    verts = rng.uniform(-1, 1, (V, 3))
    normals = rng.normal(size=(V, 3))
    T_ref, v_ref, n_ref = skin_reference(*chain, verts, np.sort(rng.integers(0, 9, V)), normals)
    for ids in (np.sort(rng.integers(0, 9, V)), rng.integers(0, 9, V)):
        T_ref, v_ref, n_ref = skin_reference(*chain, verts, ids, normals)
        t = [torch.tensor(np.asarray(a)) for a in chain]
        T, v, n = skin_torch(*t, torch.tensor(verts), torch.tensor(ids), torch.tensor(normals))
        np.testing.assert_allclose(T.numpy(), T_ref, atol=1e-9)
        np.testing.assert_allclose(v.numpy(), v_ref, atol=1e-9)
        np.testing.assert_allclose(n.numpy(), n_ref, atol=1e-9)


@pytest.mark.parametrize("device", DEVICES)
def test_part_ids_checked_on_device(device):
    rng = np.random.default_rng(2)
    chain = random_chain(rng, 4, 2)
    with pytest.raises(KernelError, match="part_ids"):
        skin(*chain, rng.uniform(size=(6, 3)), wp.array(np.full(6, 4, np.int32), device=device), device=device)


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("tree", [None, True], ids=["default", "tree"])
def test_device_parents_out_of_order_raise(device, tree, monkeypatch):
    """Parents already on the device are checked by the transform kernel (no read-back before it); a
    cycle (links 1 and 2 each other's parent) must raise, naming the first bad link, not hang."""
    monkeypatch.setattr(skinning, "TRANSFORMS_TREE", tree)
    rng = np.random.default_rng(5)
    _, twists, J0, q0, q = random_chain(rng, 4, 3)
    host = (np.array([-1, 2, 1, 0], np.int32), *(np.asarray(a, np.float32) for a in (twists, J0, q0, q)))
    chain = [wp.array(a, device=device) for a in host]
    with pytest.raises(KernelError, match=r"topological.*parents\[1\] = 2"):
        part_transforms(*chain, device=device)
    verts, ids = rng.uniform(size=(6, 3)), wp.array(np.zeros(6, np.int32), device=device)
    with pytest.raises(KernelError, match=r"parents\[1\] = 2"):
        skin(*chain, verts, ids, device=device, return_warp=True)
    chain[0] = wp.array(np.array([-1, 0, 1, 1], np.int32), device=device)
    with pytest.raises(KernelError, match=r"part_ids must lie in \[0, 4\); 2 entries outside"):
        skin(*chain, verts, wp.array(np.array([0, -1, 3, 4, 1, 2], np.int32), device=device), device=device)


def test_invalid_inputs_raise_kernel_error():
    rng = np.random.default_rng(2)
    parents, twists, J0, q0, q = random_chain(rng, 4, 2)
    verts, ids = rng.uniform(size=(6, 3)), np.zeros(6, np.int32)
    with pytest.raises(KernelError, match="topological"):
        part_transforms([-1, 2, 0, 1], twists, J0, q0, q)
    with pytest.raises(KernelError, match="twists"):
        part_transforms(parents, twists[:, :5], J0, q0, q)
    with pytest.raises(KernelError, match="q"):
        part_transforms(parents, twists, J0, q0, q[:, :3])
    with pytest.raises(KernelError, match="part_ids"):
        skin(parents, twists, J0, q0, q, verts, np.full(6, 4, np.int32))
    with pytest.raises(KernelError, match="normals"):
        skin(parents, twists, J0, q0, q, verts, ids, np.zeros((5, 3)))
    with pytest.raises(KernelError, match="part_ids"):
        skin(parents, twists, J0, q0, q, verts, np.zeros(6) + 0.5)
    with pytest.raises(ValueError):  # KernelError is a ValueError
        skin(parents, twists, J0, q0, q, verts[:, :2], ids)
    if not HAS_CUDA:
        with pytest.raises(KernelError, match="CUDA"):
            part_transforms(parents, twists, J0, q0, q, device="cuda:0")


@pytest.mark.parametrize("device", DEVICES)
def test_skin_writes_into_out_buffers(device):
    rng = np.random.default_rng(11)
    chain = random_chain(rng, 5, 3)
    verts = rng.uniform(-1, 1, (40, 3))
    ids = rng.integers(0, 5, 40).astype(np.int32)
    normals = rng.normal(size=(40, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    first = skin(*chain, verts, ids, normals, device=device, return_warp=True)
    _, v_ref, n_ref = skin_reference(*chain, verts, ids, normals)
    first.vertices.fill_(wp.vec3(np.nan, np.nan, np.nan))  # every element must be written again
    again = skin(*chain, verts, ids, normals, device=device, out=first)
    assert again.vertices is first.vertices and again.normals is first.normals
    np.testing.assert_allclose(again.vertices.numpy(), v_ref, atol=SKIN_ATOL)
    np.testing.assert_allclose(again.normals.numpy(), n_ref, atol=SKIN_ATOL)
    smaller = skin(*chain[:4], chain[4][:2], verts, ids, normals, device=device, return_warp=True)
    with pytest.raises(KernelError, match=r"out\.transforms.*shape \(3, 5\)"):
        skin(*chain, verts, ids, normals, device=device, out=smaller)
    with pytest.raises(KernelError, match=r"out\.normals"):
        skin(*chain, verts, ids, normals, device=device, out=skin(*chain, verts, ids, device=device, return_warp=True))
