"""Warp kernels of the feature rasterizer; the wrappers and the documentation live in ``raster.py``.

Visibility is a per-triangle scan with a 64-bit z-buffer: each covered pixel receives
``atomic_min((depth_bits << 32) | face)``. Camera-space depths are positive floats, whose IEEE bit
patterns order like the values, so one atomic both z-tests and breaks exact depth ties toward the
smaller face id; the result does not depend on the launch order.

Coverage uses homogeneous edge functions in camera space: for camera-space corners P0, P1, P2 and the
ray d(u) = ((x − cx)/fx, (y − cy)/fy, 1) of a pixel, b_i = d · (P_j × P_k) with (i, j, k) cyclic. The
pixel is inside when the three share the sign of Σ b_i; λ_i = b_i / Σ b are the perspective-correct
barycentrics and z = det(P0, P1, P2) / Σ b the depth along +z. No perspective division of the corners
happens before the test, so triangles that cross the near plane need no clipping for the coverage
test itself; the near plane only bounds the screen rectangle that is scanned and rejects hits with
z < near. A shared edge gives exactly opposite edge functions in its two triangles (cross products of
swapped operands), so meshes render without cracks or double coverage.
"""

# Kernel locals that loops update are declared as float(0.0) / int(-1): Warp treats a bare
# literal as a constant, which a loop cannot reassign.
# ruff: noqa: UP018

from __future__ import annotations

import warp as wp

__all__: list[str] = []

EMPTY_KEY = wp.constant(wp.uint64(0xFFFFFFFFFFFFFFFF))
_LOW32 = wp.constant(wp.uint64(0xFFFFFFFF))
_SHIFT = wp.constant(wp.uint64(32))


@wp.func
def _bbox_point(p: wp.vec3, fx: float, fy: float, cx: float, cy: float) -> wp.vec2:
    return wp.vec2(fx * p[0] / p[2] + cx, fy * p[1] / p[2] + cy)


@wp.func
def _edge_crossing(a: wp.vec3, b: wp.vec3, near: float) -> wp.vec3:
    t = (near - a[2]) / (b[2] - a[2])
    p = a + t * (b - a)
    return wp.vec3(p[0], p[1], near)


@wp.kernel
def _camera_vertices_kernel(
    # inputs
    vertices: wp.array(dtype=wp.vec3),
    world_to_camera: wp.mat44,
    # outputs
    cam_vertices_out: wp.array(dtype=wp.vec3),
):
    i = wp.tid()
    cam_vertices_out[i] = wp.transform_point(world_to_camera, vertices[i])


@wp.kernel
def _rasterize_faces_kernel(
    # inputs
    cam_vertices: wp.array(dtype=wp.vec3),
    faces: wp.array(dtype=wp.vec3i),
    fx: float,
    fy: float,
    cx: float,
    cy: float,
    near: float,
    width: int,
    height: int,
    row_stride: int,
    # outputs
    zbuffer_out: wp.array2d(dtype=wp.uint64),
):
    # (face, row phase): a face's screen rectangle is split over ``row_stride`` threads by row, so a
    # few large triangles do not serialise on one GPU thread.
    f, phase = wp.tid()
    tri = faces[f]
    p0 = cam_vertices[tri[0]]
    p1 = cam_vertices[tri[1]]
    p2 = cam_vertices[tri[2]]
    c0 = wp.cross(p1, p2)
    c1 = wp.cross(p2, p0)
    c2 = wp.cross(p0, p1)
    n = c0 + c1 + c2
    area2 = wp.length_sq(n)
    if not (area2 > 0.0 and area2 < 1.0e30):
        return  # degenerate (zero area) or non-finite triangle
    det = wp.dot(p0, c0)

    # screen rectangle of the part of the triangle in front of the near plane
    lo = wp.vec2(1.0e30, 1.0e30)
    hi = wp.vec2(-1.0e30, -1.0e30)
    front = int(0)
    if p0[2] >= near:
        q = _bbox_point(p0, fx, fy, cx, cy)
        lo = wp.min(lo, q)
        hi = wp.max(hi, q)
        front += 1
    if p1[2] >= near:
        q = _bbox_point(p1, fx, fy, cx, cy)
        lo = wp.min(lo, q)
        hi = wp.max(hi, q)
        front += 1
    if p2[2] >= near:
        q = _bbox_point(p2, fx, fy, cx, cy)
        lo = wp.min(lo, q)
        hi = wp.max(hi, q)
        front += 1
    if front == 0:
        return  # entirely behind the near plane
    if front < 3:
        if (p0[2] - near) * (p1[2] - near) < 0.0:
            q = _bbox_point(_edge_crossing(p0, p1, near), fx, fy, cx, cy)
            lo = wp.min(lo, q)
            hi = wp.max(hi, q)
        if (p1[2] - near) * (p2[2] - near) < 0.0:
            q = _bbox_point(_edge_crossing(p1, p2, near), fx, fy, cx, cy)
            lo = wp.min(lo, q)
            hi = wp.max(hi, q)
        if (p2[2] - near) * (p0[2] - near) < 0.0:
            q = _bbox_point(_edge_crossing(p2, p0, near), fx, fy, cx, cy)
            lo = wp.min(lo, q)
            hi = wp.max(hi, q)
    # pixel (row y, column x) samples image point (x, y): OpenCV's integer pixel centres
    x0 = int(wp.ceil(wp.max(lo[0], -1.0)))
    x1 = int(wp.floor(wp.min(hi[0], float(width))))
    y0 = int(wp.ceil(wp.max(lo[1], -1.0)))
    y1 = int(wp.floor(wp.min(hi[1], float(height))))
    x0 = wp.max(x0, 0)
    y0 = wp.max(y0, 0)
    x1 = wp.min(x1, width - 1)
    y1 = wp.min(y1, height - 1)
    for y in range(y0 + phase, y1 + 1, row_stride):
        dy = (float(y) - cy) / fy
        for x in range(x0, x1 + 1):
            dx = (float(x) - cx) / fx
            b0 = c0[0] * dx + c0[1] * dy + c0[2]
            b1 = c1[0] * dx + c1[1] * dy + c1[2]
            b2 = c2[0] * dx + c2[1] * dy + c2[2]
            s = b0 + b1 + b2
            inside = (b0 >= 0.0 and b1 >= 0.0 and b2 >= 0.0 and s > 0.0) or (
                b0 <= 0.0 and b1 <= 0.0 and b2 <= 0.0 and s < 0.0
            )
            if inside:
                depth = det / s
                if depth >= near and depth < 1.0e30:
                    key = (wp.uint64(wp.cast(depth, wp.uint32)) << _SHIFT) | wp.uint64(f)
                    wp.atomic_min(zbuffer_out, y, x, key)


@wp.kernel
def _resolve_pixels_kernel(
    # inputs
    zbuffer: wp.array2d(dtype=wp.uint64),
    cam_vertices: wp.array(dtype=wp.vec3),
    faces: wp.array(dtype=wp.vec3i),
    face_part_ids: wp.array(dtype=wp.int32),
    fx: float,
    fy: float,
    cx: float,
    cy: float,
    # outputs
    depth_out: wp.array2d(dtype=float),
    face_id_out: wp.array2d(dtype=wp.int32),
    part_id_out: wp.array2d(dtype=wp.int32),
    bary_out: wp.array2d(dtype=wp.vec3),
    coverage_out: wp.array2d(dtype=wp.bool),
):
    y, x = wp.tid()
    key = zbuffer[y, x]
    if key == EMPTY_KEY:
        depth_out[y, x] = wp.inf
        face_id_out[y, x] = -1
        part_id_out[y, x] = -1
        bary_out[y, x] = wp.vec3(0.0)
        coverage_out[y, x] = False
        return
    f = int(wp.uint32(key & _LOW32))
    tri = faces[f]
    p0 = cam_vertices[tri[0]]
    p1 = cam_vertices[tri[1]]
    p2 = cam_vertices[tri[2]]
    d = wp.vec3((float(x) - cx) / fx, (float(y) - cy) / fy, 1.0)
    b = wp.vec3(wp.dot(wp.cross(p1, p2), d), wp.dot(wp.cross(p2, p0), d), wp.dot(wp.cross(p0, p1), d))
    depth_out[y, x] = wp.cast(wp.uint32(key >> _SHIFT), float)
    face_id_out[y, x] = f
    part = int(0)
    if face_part_ids.shape[0] > 0:
        part = face_part_ids[f]
    part_id_out[y, x] = part
    bary_out[y, x] = b / (b[0] + b[1] + b[2])
    coverage_out[y, x] = True


# ---- differentiable feature image (Eq. field_distillation) -------------------------------------
# Three launches with no loop-carried accumulator, so Warp's generated adjoints are exact (a
# runtime-length loop with a carried sum would give a silently wrong gradient).


@wp.kernel
def _interpolate_features_kernel(
    # inputs
    face_id: wp.array2d(dtype=wp.int32),
    bary: wp.array2d(dtype=wp.vec3),
    faces: wp.array(dtype=wp.vec3i),
    vertex_features: wp.array2d(dtype=float),
    channel_stride: int,
    # outputs
    features_out: wp.array3d(dtype=float),
):
    # channels c0, c0 + stride, ...: one per thread on a GPU (stride = D), all of them on the CPU
    # (stride = 1), where per-thread overhead dominates; no iteration carries a value, so the
    # generated adjoint stays exact
    y, x, c0 = wp.tid()
    f = face_id[y, x]
    if f >= 0:
        tri = faces[f]
        w = bary[y, x]
        for d in range(c0, vertex_features.shape[1], channel_stride):
            features_out[y, x, d] = (
                w[0] * vertex_features[tri[0], d]
                + w[1] * vertex_features[tri[1], d]
                + w[2] * vertex_features[tri[2], d]
            )


@wp.kernel
def _sum_squares_kernel(
    # inputs
    features: wp.array3d(dtype=float),
    channel_stride: int,
    # outputs
    sum_squares_out: wp.array2d(dtype=float),
):
    y, x, c0 = wp.tid()
    for d in range(c0, features.shape[2], channel_stride):
        v = features[y, x, d]
        wp.atomic_add(sum_squares_out, y, x, v * v)


@wp.kernel
def _normalize_features_kernel(
    # inputs
    features: wp.array3d(dtype=float),
    sum_squares: wp.array2d(dtype=float),
    eps: float,
    channel_stride: int,
    # outputs
    features_out: wp.array3d(dtype=float),
):
    y, x, c0 = wp.tid()
    # clamping the squared norm (not the norm) keeps the adjoint finite at empty pixels
    inv_norm = 1.0 / wp.sqrt(wp.max(sum_squares[y, x], eps * eps))
    for d in range(c0, features.shape[2], channel_stride):
        features_out[y, x, d] = features[y, x, d] * inv_norm
