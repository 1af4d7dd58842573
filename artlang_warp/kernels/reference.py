"""Pure NumPy / torch twins of the three Warp kernels, for tests and benchmarks.

Each twin computes the same function as its kernel by an independent route where that is practical
(float64 ray-triangle intersection instead of edge functions; Rodrigues with a unit axis instead of
the series-switched closed form) and differentiably in torch where the kernel has a gradient. The
``*_torch`` functions are also the benchmarks' torch baselines, so they are written for speed in
float32 as well as for float64 checking.
"""

from __future__ import annotations

import numpy as np

from artlang_warp.kernels.raster import FEATURE_EPS, Camera, RasterResult

__all__ = [
    "twist_exp_reference",
    "part_transforms_reference",
    "skin_reference",
    "skin_torch",
    "pool_logsumexp_reference",
    "segment_logsumexp_torch",
    "part_prototypes_reference",
    "rasterize_reference",
    "rasterize_torch",
    "render_features_reference",
]


# ---- skinning (Eqs. forward_kinematics, point_kinematic_map) -------------------------------------


def twist_exp_reference(xi: np.ndarray, theta: float) -> np.ndarray:
    """4×4 exp(θ ξ̂) for ξ = (v, ω), float64: Rodrigues on the unit axis ω/|ω|, or a translation."""
    xi = np.asarray(xi, dtype=np.float64)
    v, w = xi[:3], xi[3:]
    m = np.eye(4)
    nw = np.linalg.norm(w)
    if nw == 0.0:
        m[:3, 3] = v * theta
        return m
    axis, angle, v = w / nw, theta * nw, v / nw
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    R = np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K
    m[:3, :3] = R
    m[:3, 3] = (np.eye(3) - R) @ np.cross(axis, v) + axis * (axis @ v) * angle
    return m


def part_transforms_reference(parents, twists, J0, q0, q) -> np.ndarray:
    """(B, K, 4, 4) float64 world transforms, T_k = T_parent(k) exp((q_k − q0_k) ξ̂_k) J_k(0)."""
    parents = np.asarray(parents, dtype=np.int64)
    twists = np.asarray(twists, dtype=np.float64)
    J0 = np.asarray(J0, dtype=np.float64)
    q0 = np.asarray(q0, dtype=np.float64)
    q = np.asarray(q, dtype=np.float64)
    B, K = q.shape
    out = np.empty((B, K, 4, 4))
    for b in range(B):
        for k in range(K):
            J = J0[k]
            if np.any(twists[k] != 0):
                J = twist_exp_reference(twists[k], q[b, k] - q0[k]) @ J
            out[b, k] = J if parents[k] < 0 else out[b, parents[k]] @ J
    return out


def skin_reference(parents, twists, J0, q0, q, vertices, part_ids, normals=None):
    """(transforms (B,K,4,4), vertices (B,V,3), normals (B,V,3) | None), float64."""
    T = part_transforms_reference(parents, twists, J0, q0, q)
    ids = np.asarray(part_ids, dtype=np.int64)
    v = np.asarray(vertices, dtype=np.float64)
    Tv = T[:, ids]
    R, t = Tv[..., :3, :3], Tv[..., :3, 3]
    verts = np.einsum("bvij,vj->bvi", R, v) + t
    norms = None if normals is None else np.einsum("bvij,vj->bvi", R, np.asarray(normals, dtype=np.float64))
    return T, verts, norms


def skin_torch(parents, twists, J0, q0, q, vertices, part_ids, normals=None):
    """Batched torch implementation (benchmark baseline): vectorised exp, K-step chain of bmm, and
    per-part matmuls over the vertex ranges of each part (contiguous slices when ``part_ids`` is
    sorted, gathers otherwise). Inputs are torch tensors on one device; returns torch tensors."""
    import torch

    B, K = q.shape
    dt, dev = J0.dtype, J0.device
    theta = torch.where((twists != 0).any(dim=1)[None, :], q - q0[None, :], torch.zeros((), dtype=dt, device=dev))
    w = twists[None, :, 3:] * theta[..., None]  # (B, K, 3)
    u = twists[None, :, :3] * theta[..., None]
    phi2 = (w * w).sum(-1)
    phi = phi2.sqrt()
    small = phi < 0.3
    safe = torch.where(small, torch.ones_like(phi), phi)
    a = torch.where(small, 1 - phi2 / 6 * (1 - phi2 / 20 * (1 - phi2 / 42)), torch.sin(safe) / safe)
    b = torch.where(
        small, 0.5 * (1 - phi2 / 12 * (1 - phi2 / 30 * (1 - phi2 / 56))), 2 * torch.sin(safe / 2) ** 2 / safe**2
    )
    c = torch.where(
        small, (1 - phi2 / 20 * (1 - phi2 / 42 * (1 - phi2 / 72))) / 6, (safe - torch.sin(safe)) / safe**3
    )
    zero = torch.zeros_like(w[..., 0])
    Wm = torch.stack(
        [zero, -w[..., 2], w[..., 1], w[..., 2], zero, -w[..., 0], -w[..., 1], w[..., 0], zero], dim=-1
    ).reshape(B, K, 3, 3)
    W2 = Wm @ Wm
    eye = torch.eye(3, dtype=dt, device=dev)
    R = eye + a[..., None, None] * Wm + b[..., None, None] * W2
    t = ((eye + b[..., None, None] * Wm + c[..., None, None] * W2) @ u[..., None])[..., 0]
    E = torch.zeros(B, K, 4, 4, dtype=dt, device=dev)
    E[..., :3, :3] = R
    E[..., :3, 3] = t
    E[..., 3, 3] = 1
    local = E @ J0[None]
    par = parents.tolist()
    world = [None] * K
    for k in range(K):
        world[k] = local[:, k] if par[k] < 0 else torch.bmm(world[par[k]], local[:, k])
    T = torch.stack(world, dim=1) if K else local
    Rw, tw = T[..., :3, :3], T[..., :3, 3]
    V = vertices.shape[0]
    out_v = torch.empty(B, V, 3, dtype=dt, device=dev)
    out_n = None if normals is None else torch.empty(B, V, 3, dtype=dt, device=dev)
    ids = part_ids.long()
    sorted_ids = V == 0 or bool((ids[1:] >= ids[:-1]).all())
    if sorted_ids:
        counts = torch.bincount(ids, minlength=K).tolist()
        start = 0
        for k, n in enumerate(counts):
            if n:
                sl = slice(start, start + n)
                Rt = Rw[:, k].transpose(1, 2)
                torch.add(torch.matmul(vertices[sl], Rt), tw[:, k, None, :], out=out_v[:, sl])
                if normals is not None:
                    torch.matmul(normals[sl], Rt, out=out_n[:, sl])
                start += n
    else:
        for k in range(K):
            idx = torch.nonzero(ids == k).flatten()
            if len(idx):
                Rt = Rw[:, k].transpose(1, 2)
                out_v[:, idx] = torch.matmul(vertices[idx], Rt) + tw[:, k, None, :]
                if normals is not None:
                    out_n[:, idx] = torch.matmul(normals[idx], Rt)
    return T, out_v, out_n


# ---- pooling (Eqs. semantic_score, part_prototype) -----------------------------------------------


def pool_logsumexp_reference(queries, features, weights, part_ids, part_count: int, *, tau: float):
    """Differentiable torch twin of :func:`pool_logsumexp`: one matmul, then a segment logsumexp.

    Works in the dtype of ``queries`` (pass float64 tensors for checking, float32 for speed);
    features are upcast to it. Returns a (Q, K) tensor, −inf for parts of zero total weight.
    """
    logits = (features.to(queries.dtype) @ queries.T) / tau  # (N, Q)
    return segment_logsumexp_torch(logits, weights, part_ids, part_count, tau=tau)


def segment_logsumexp_torch(logits, weights, part_ids, part_count: int, *, tau: float):
    """τ·log[(1/A_k) Σ_{x∈k} a_x exp(L_xq)] for (N, Q) logits L = ⟨t_q, f_x⟩/τ; returns (Q, K).

    Stable through a per-(part, query) max shift (scatter_reduce amax over samples of positive
    weight); the shift is kept out of the autograd graph since it cancels exactly.
    """
    import torch

    L = logits
    dt = L.dtype
    N, Q = L.shape
    w = weights.to(dt)
    ids = part_ids.long()
    valid = w > 0
    neg_inf = torch.tensor(-float("inf"), dtype=dt, device=L.device)
    with torch.no_grad():
        masked = torch.where(valid[:, None], L, neg_inf)
        M = torch.full((part_count, Q), -float("inf"), dtype=dt, device=L.device)
        M = M.scatter_reduce(0, ids[:, None].expand(N, Q), masked, reduce="amax", include_self=True)
        M_safe = torch.where(torch.isfinite(M), M, torch.zeros_like(M))
    shift = M_safe[ids]
    E = w[:, None] * torch.exp(torch.where(valid[:, None], L, shift) - shift)
    S = torch.zeros(part_count, Q, dtype=dt, device=L.device).index_add(0, ids, E)
    A = torch.zeros(part_count, dtype=dt, device=L.device).index_add(0, ids, w)
    ok = (A > 0)[:, None] & (S > 0)
    out = tau * (M_safe + torch.log(torch.where(ok, S, torch.ones_like(S)) / torch.where(A > 0, A, 1)[:, None]))
    return torch.where(ok, out, neg_inf).T


def part_prototypes_reference(features, weights, part_ids, part_count: int, *, visibility=None) -> np.ndarray:
    """(K, D) float64 normalize(Σ_{x∈k} a_x v_x f_x); zero rows for empty parts."""
    f = np.asarray(features, dtype=np.float64)
    w = np.asarray(weights, dtype=np.float64)
    if visibility is not None:
        w = w * np.asarray(visibility, dtype=np.float64)
    sums = np.zeros((part_count, f.shape[1]))
    np.add.at(sums, np.asarray(part_ids, dtype=np.int64), w[:, None] * f)
    norm = np.linalg.norm(sums, axis=1, keepdims=True)
    return np.where(norm > 0, sums / np.where(norm > 0, norm, 1), 0.0)


# ---- rasterization (Eq. field_distillation) ------------------------------------------------------


def _camera_points(vertices, camera: Camera) -> np.ndarray:
    v = np.asarray(vertices, dtype=np.float64)
    M = camera.world_to_camera
    return v @ M[:3, :3].T + M[:3, 3]


def _pixel_rays(camera: Camera) -> np.ndarray:
    ys, xs = np.mgrid[0 : camera.height, 0 : camera.width]
    d = np.stack([(xs - camera.cx) / camera.fx, (ys - camera.cy) / camera.fy, np.ones(xs.shape)], axis=-1)
    return d.reshape(-1, 3)


def rasterize_reference(vertices, faces, camera: Camera, *, face_part_ids=None, margin: float = 1e-4, chunk=256):
    """Brute-force float64 twin of :func:`rasterize` by Möller–Trumbore ray casting of every pixel.

    Returns ``(RasterResult, ambiguous)``: ``ambiguous`` (H, W) marks pixels whose answer could flip
    under float32 rounding (a barycentric within ``margin`` of 0 on a nearly-hit face, or two faces
    within a relative ``margin`` in depth); tests compare the remaining pixels exactly.
    """
    P = _camera_points(vertices, camera)
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    H, W = camera.height, camera.width
    d = _pixel_rays(camera)
    npx = len(d)
    best = np.full(npx, np.inf)
    second = np.full(npx, np.inf)
    best_face = np.full(npx, -1, dtype=np.int64)
    best_bary = np.zeros((npx, 3))
    edge_depth = np.full(npx, np.inf)  # nearest face whose coverage float32 rounding could flip
    for s in range(0, len(f), chunk):
        tri = P[f[s : s + chunk]]  # (C, 3, 3)
        p0, e1, e2 = tri[:, 0], tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
        pvec = np.cross(d[:, None, :], e2[None])  # (P, C, 3)
        det = np.einsum("cj,pcj->pc", e1, pvec)
        scale = np.linalg.norm(e1, axis=1) * np.linalg.norm(e2, axis=1)
        ok = (np.abs(det) > 1e-12 * np.maximum(scale, 1e-300)[None]) & (scale[None] > 0)
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        tvec = -p0  # ray origin is the camera centre
        u = np.einsum("cj,pcj->pc", tvec, pvec) * inv
        qvec = np.cross(tvec, e1)  # (C, 3)
        v = np.einsum("pj,cj->pc", d, qvec) * inv
        t = np.einsum("cj,cj->c", e2, qvec)[None] * inv  # depth, since d_z = 1
        l0 = 1.0 - u - v
        lmin = np.minimum(np.minimum(u, v), l0)
        hit = ok & (lmin >= 0) & (t >= camera.near)
        near_edge = ok & (np.abs(lmin) <= margin) & (t >= camera.near * (1 - margin))
        edge_depth = np.minimum(edge_depth, np.where(near_edge, t, np.inf).min(axis=1))
        depth = np.where(hit, t, np.inf)
        order = np.argsort(depth, axis=1, kind="stable")
        c_best = np.take_along_axis(depth, order[:, :1], axis=1)[:, 0]
        c_second = np.take_along_axis(depth, order[:, 1:2], axis=1)[:, 0] if depth.shape[1] > 1 else np.full(npx, np.inf)
        idx = order[:, 0]
        better = c_best < best
        new_second = np.where(better, np.minimum(best, c_second), np.minimum(second, c_best))
        second = new_second
        rows = np.nonzero(better)[0]
        best[rows] = c_best[rows]
        best_face[rows] = s + idx[rows]
        best_bary[rows] = np.stack([l0[rows, idx[rows]], u[rows, idx[rows]], v[rows, idx[rows]]], axis=1)
    finite = np.isfinite(second)  # implies a finite best
    tie = finite & (np.where(finite, second - np.where(finite, best, 0), np.inf) <= margin * np.abs(best))
    ambiguous = tie | (np.isfinite(edge_depth) & (edge_depth <= best * (1 + margin)))
    cov = best_face >= 0
    parts = np.zeros(len(f), dtype=np.int64) if face_part_ids is None else np.asarray(face_part_ids, dtype=np.int64)
    part = np.where(cov, parts[np.maximum(best_face, 0)] if len(f) else 0, -1)
    result = RasterResult(
        depth=best.reshape(H, W).astype(np.float32),
        face_id=best_face.reshape(H, W).astype(np.int32),
        part_id=part.reshape(H, W).astype(np.int32),
        bary=best_bary.reshape(H, W, 3).astype(np.float32),
        coverage=cov.reshape(H, W),
        camera=camera,
    )
    return result, ambiguous.reshape(H, W)


def rasterize_torch(vertices, faces, camera: Camera, *, face_part_ids=None, max_candidates: int = 1 << 23):
    """Torch implementation of the kernel's algorithm (benchmark baseline and cross-check).

    Per-triangle screen rectangles (near-plane aware), all (face, pixel) candidates expanded with
    ``repeat_interleave``, homogeneous edge functions, and a 64-bit ``scatter_reduce(amin)`` z-buffer
    on (depth bits << 32 | face). ``vertices`` / ``faces`` are torch tensors on one device; returns
    (depth, face_id, part_id, bary, coverage) tensors.
    """
    import torch

    dev = vertices.device
    M = torch.as_tensor(camera.world_to_camera, dtype=torch.float32, device=dev)
    P = vertices.float() @ M[:3, :3].T + M[:3, 3]
    f = faces.long()
    H, W = camera.height, camera.width
    fx, fy, cx, cy, near = camera.fx, camera.fy, camera.cx, camera.cy, camera.near
    p0, p1, p2 = P[f[:, 0]], P[f[:, 1]], P[f[:, 2]]
    c0, c1, c2 = torch.cross(p1, p2, dim=1), torch.cross(p2, p0, dim=1), torch.cross(p0, p1, dim=1)
    n = c0 + c1 + c2
    area2 = (n * n).sum(1)
    det = (p0 * c0).sum(1)
    # screen rectangle of the part in front of the near plane: corners and near-plane edge crossings
    pts, oks = [], []
    corners = (p0, p1, p2)
    for i in range(3):
        a = corners[i]
        pts.append(a)
        oks.append(a[:, 2] >= near)
        b = corners[(i + 1) % 3]
        crosses = (a[:, 2] - near) * (b[:, 2] - near) < 0
        t = torch.where(crosses, (near - a[:, 2]) / torch.where(crosses, b[:, 2] - a[:, 2], 1.0), 0.0)
        x = a + t[:, None] * (b - a)
        x = torch.cat([x[:, :2], torch.full_like(x[:, 2:], near)], dim=1)
        pts.append(x)
        oks.append(crosses)
    pts = torch.stack(pts, 1)
    oks = torch.stack(oks, 1)
    z = torch.where(oks, pts[..., 2], torch.ones_like(pts[..., 2]))
    u = fx * pts[..., 0] / z + cx
    v = fy * pts[..., 1] / z + cy
    big = torch.tensor(1e30, device=dev)
    umin = torch.where(oks, u, big).amin(1).clamp(min=-1.0)
    umax = torch.where(oks, u, -big).amax(1).clamp(max=float(W))
    vmin = torch.where(oks, v, big).amin(1).clamp(min=-1.0)
    vmax = torch.where(oks, v, -big).amax(1).clamp(max=float(H))
    x0 = torch.ceil(umin).long().clamp(min=0)
    x1 = torch.floor(umax).long().clamp(max=W - 1)
    y0 = torch.ceil(vmin).long().clamp(min=0)
    y1 = torch.floor(vmax).long().clamp(max=H - 1)
    live = oks.any(1) & (area2 > 0) & (area2 < 1e30)
    bw = (x1 - x0 + 1).clamp(min=0)
    bh = (y1 - y0 + 1).clamp(min=0)
    count = torch.where(live, bw * bh, torch.zeros_like(bw))
    empty_key = torch.iinfo(torch.int64).max
    zbuf = torch.full((H * W,), empty_key, dtype=torch.int64, device=dev)
    csum = torch.cumsum(count, 0)
    F = len(f)
    start = 0
    while start < F:
        base = csum[start - 1] if start else torch.zeros((), dtype=csum.dtype, device=dev)
        end = int(torch.searchsorted(csum, base + max_candidates, right=True))
        end = max(end, start + 1)
        sel = torch.arange(start, min(end, F), device=dev)
        cnt = count[sel]
        total = int(cnt.sum())
        start = min(end, F)
        if total == 0:
            continue
        face = torch.repeat_interleave(sel, cnt)
        offs = torch.arange(total, device=dev) - torch.repeat_interleave(torch.cumsum(cnt, 0) - cnt, cnt)
        px = x0[face] + offs % bw[face]
        py = y0[face] + torch.div(offs, bw[face], rounding_mode="floor")
        dx = (px.float() - cx) / fx
        dy = (py.float() - cy) / fy
        b0 = c0[face, 0] * dx + c0[face, 1] * dy + c0[face, 2]
        b1 = c1[face, 0] * dx + c1[face, 1] * dy + c1[face, 2]
        b2 = c2[face, 0] * dx + c2[face, 1] * dy + c2[face, 2]
        s = b0 + b1 + b2
        inside = ((b0 >= 0) & (b1 >= 0) & (b2 >= 0) & (s > 0)) | ((b0 <= 0) & (b1 <= 0) & (b2 <= 0) & (s < 0))
        depth = det[face] / torch.where(inside, s, torch.ones_like(s))
        inside &= (depth >= near) & (depth < 1e30)
        key = (depth.view(torch.int32).long() << 32) | face
        zbuf.scatter_reduce_(0, (py * W + px)[inside], key[inside], reduce="amin")
    cov = zbuf != empty_key
    face_id = torch.where(cov, zbuf & 0xFFFFFFFF, -1)
    depth = torch.where(cov, (zbuf >> 32).int().view(torch.float32), torch.tensor(float("inf"), device=dev))
    fid = face_id.clamp(min=0)
    ys, xs = torch.div(torch.arange(H * W, device=dev), W, rounding_mode="floor"), torch.arange(H * W, device=dev) % W
    d = torch.stack([(xs.float() - cx) / fx, (ys.float() - cy) / fy, torch.ones(H * W, device=dev)], 1)
    if F:
        bary = torch.stack([(c0[fid] * d).sum(1), (c1[fid] * d).sum(1), (c2[fid] * d).sum(1)], 1)
        bary = torch.where(cov[:, None], bary / bary.sum(1, keepdim=True), torch.zeros_like(bary))
    else:
        bary = torch.zeros(H * W, 3, device=dev)
    parts = torch.zeros(F, dtype=torch.int64, device=dev) if face_part_ids is None else face_part_ids.long()
    part_id = torch.where(cov, parts[fid] if F else torch.zeros_like(fid), -1)
    return (
        depth.reshape(H, W),
        face_id.int().reshape(H, W),
        part_id.int().reshape(H, W),
        bary.reshape(H, W, 3),
        cov.reshape(H, W),
    )


def render_features_reference(face_id, bary, faces, vertex_features, *, eps: float = FEATURE_EPS):
    """Differentiable torch twin of :func:`render_features`: gather three corners, blend, normalise.

    ``face_id`` (H, W) int, ``bary`` (H, W, 3), ``faces`` (F, 3) and ``vertex_features`` (V, D) are
    torch tensors on one device; returns (H, W, D).
    """
    import torch

    cov = face_id >= 0
    fid = face_id.long().clamp(min=0)
    corners = faces.long()[fid]  # (H, W, 3)
    b = bary.to(vertex_features.dtype) * cov[..., None]
    raw = (b[..., None] * vertex_features[corners]).sum(-2)
    return torch.nn.functional.normalize(raw, dim=-1, eps=eps)
