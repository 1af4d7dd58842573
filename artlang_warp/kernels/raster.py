"""Feature rasterization: the renderer of Eq. field_distillation, plus shaded pictures.

Camera convention (OpenCV): camera +x points right in the image, +y down, +z forward (the viewing
direction). ``world_to_camera`` maps world points to camera coordinates, X_c = R X_w + t. A camera
point projects to the image point (x, y) = (fx X/Z + cx, fy Y/Z + cy); integer image points are pixel
centres, so pixel ``[row, col]`` samples (x, y) = (col, row) and a centred principal point is
((W − 1)/2, (H − 1)/2).

Rendering weights. Rasterization is hard (one surface per pixel): pixel u of view c shows the nearest
face f covering the pixel centre, with perspective-correct barycentrics λ(u) = (λ0, λ1, λ2). The
weights of Eq. field_distillation are therefore w_cux = λ_i(u) if x is corner i of f, and 0 for every
other vertex and for empty pixels, so Σ_x w_cux f(x) = Σ_i λ_i f(v_i) and
F̂_c(u) = norm(Σ_x w_cux f(x)) with norm(y) = y / max(‖y‖, ε) (ε = 1e-8); empty pixels give the zero
vector. Gradients flow to the vertex features through λ (visibility itself is not differentiable).

Near plane: a triangle is never culled for crossing it; only the part of it at depth ≥ ``near`` is
drawn (an exact clip, done per pixel). Triangles wholly behind it, degenerate (zero-area) triangles
and triangles with non-finite corners draw nothing. Both sides of every face are drawn.

Empty pixels: depth +inf, face_id −1, part_id −1, barycentrics 0, coverage False.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import warp as wp

from artlang_warp.errors import KernelError
from artlang_warp.kernels import raster_kernels as _rk
from artlang_warp.kernels._warp import check_index_range, output_array, resolve_device, to_warp

__all__ = ["Camera", "RasterResult", "rasterize", "render_features", "render_rgb", "orbit_cameras"]

FEATURE_EPS = 1e-8
"""ε of norm(y) = y / max(‖y‖, ε) in the feature image (same as torch.nn.functional.normalize)."""

_MAX_FEATURE_DIM = 1024


@dataclass
class Camera:
    """A pinhole camera, OpenCV convention (+x right, +y down, +z forward); see the module docstring."""

    fx: float
    """Focal length along x, pixels."""
    fy: float
    """Focal length along y, pixels."""
    cx: float
    """Principal point x (column), pixels; integer values are pixel centres."""
    cy: float
    """Principal point y (row), pixels."""
    width: int
    """Image width W, pixels."""
    height: int
    """Image height H, pixels."""
    world_to_camera: np.ndarray
    """(4, 4) float64 rigid transform from world to camera coordinates, metres."""
    near: float = 1e-3
    """Near plane depth, metres: only surface at camera z ≥ near is drawn."""

    def __post_init__(self) -> None:
        m = np.asarray(self.world_to_camera, dtype=np.float64)
        if m.shape != (4, 4) or not np.all(np.isfinite(m)):
            raise KernelError(f"Camera.world_to_camera must be a finite (4, 4) matrix, got shape {m.shape}")
        self.world_to_camera = m
        self.width, self.height = int(self.width), int(self.height)
        if self.width <= 0 or self.height <= 0:
            raise KernelError(f"Camera size must be positive, got {self.width}x{self.height}")
        for name in ("fx", "fy", "cx", "cy", "near"):
            setattr(self, name, float(getattr(self, name)))
        if not (self.fx > 0 and self.fy > 0 and self.near > 0) or not all(
            math.isfinite(v) for v in (self.fx, self.fy, self.cx, self.cy, self.near)
        ):
            raise KernelError("Camera needs finite fx, fy, near > 0 and finite cx, cy")

    @property
    def intrinsics(self) -> np.ndarray:
        """(3, 3) intrinsic matrix K."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @property
    def eye(self) -> np.ndarray:
        """(3,) camera centre in world coordinates."""
        R, t = self.world_to_camera[:3, :3], self.world_to_camera[:3, 3]
        return -R.T @ t

    @property
    def forward(self) -> np.ndarray:
        """(3,) viewing direction (+z of the camera) in world coordinates."""
        return self.world_to_camera[2, :3].copy()

    @classmethod
    def look_at(
        cls,
        eye,
        target,
        up=(0.0, 0.0, 1.0),
        *,
        fov_deg: float = 40.0,
        width: int = 256,
        height: int = 256,
        near: float = 1e-3,
    ) -> Camera:
        """Camera at ``eye`` looking at ``target`` with ``up`` pointing up in the image.

        ``fov_deg`` is the vertical field of view; pixels are square and the principal point centred.
        """
        eye = np.asarray(eye, dtype=np.float64)
        fwd = np.asarray(target, dtype=np.float64) - eye
        if np.linalg.norm(fwd) == 0:
            raise KernelError("Camera.look_at: eye and target coincide")
        fwd /= np.linalg.norm(fwd)
        right = np.cross(fwd, np.asarray(up, dtype=np.float64))
        if np.linalg.norm(right) < 1e-9:
            raise KernelError("Camera.look_at: up is parallel to the viewing direction")
        right /= np.linalg.norm(right)
        down = np.cross(fwd, right)
        m = np.eye(4)
        m[:3, :3] = np.stack([right, down, fwd])
        m[:3, 3] = -m[:3, :3] @ eye
        if not 0 < fov_deg < 180:
            raise KernelError(f"fov_deg must lie in (0, 180), got {fov_deg}")
        f = 0.5 * height / math.tan(math.radians(fov_deg) / 2)
        return cls(f, f, (width - 1) / 2, (height - 1) / 2, width, height, m, near)


def orbit_cameras(
    center,
    radius: float,
    count: int,
    *,
    elevation_deg: float = 20.0,
    up=(0.0, 0.0, 1.0),
    front=None,
    fov_deg: float = 40.0,
    width: int = 256,
    height: int = 256,
    near: float = 1e-3,
    azimuths_deg: Sequence[float] | None = None,
) -> list[Camera]:
    """``count`` cameras evenly spaced in azimuth around ``up`` through ``center``, all looking at it.

    The first camera stands on the ``front`` side (default: the world axis least aligned with
    ``up``, +X for a Z-up asset, matching REP-103's front), ``elevation_deg`` above the horizon.
    ``azimuths_deg`` (``count`` values, degrees from the front towards up × front) replaces the even
    spacing.
    """
    if count < 1:
        raise KernelError(f"orbit_cameras needs count >= 1, got {count}")
    if azimuths_deg is not None and len(azimuths_deg) != count:
        raise KernelError(f"orbit_cameras: {len(azimuths_deg)} azimuths for {count} cameras")
    center = np.asarray(center, dtype=np.float64)
    up = np.asarray(up, dtype=np.float64)
    up = up / np.linalg.norm(up)
    if front is None:
        front = np.eye(3)[int(np.argmin(np.abs(up)))]
    front = np.asarray(front, dtype=np.float64)
    front = front - up * (front @ up)
    if np.linalg.norm(front) < 1e-9:
        raise KernelError("orbit_cameras: front is parallel to up")
    front /= np.linalg.norm(front)
    side = np.cross(up, front)
    el = math.radians(elevation_deg)
    cams = []
    for i in range(count):
        az = 2 * math.pi * i / count if azimuths_deg is None else math.radians(azimuths_deg[i])
        direction = math.cos(el) * (math.cos(az) * front + math.sin(az) * side) + math.sin(el) * up
        cams.append(
            Camera.look_at(center + radius * direction, center, up, fov_deg=fov_deg, width=width, height=height, near=near)
        )
    return cams


class RasterResult:
    """G-buffers of one view, row-major [row, col].

    The buffers stay on the device they were rendered on and become numpy arrays on first access,
    so a distillation loop that only feeds them back into :func:`render_features` never copies them
    to the host.
    """

    _FIELDS = ("depth", "face_id", "part_id", "bary", "coverage")

    def __init__(self, depth, face_id, part_id, bary, coverage, camera: Camera | None = None, face_count=None):
        self._buffers = dict(zip(self._FIELDS, (depth, face_id, part_id, bary, coverage)))
        self.camera = camera
        """The camera the buffers were rendered with."""
        self.face_count = face_count
        """Number of faces of the mesh that was rendered (checked by :func:`render_features`)."""
        self._device_buffers: dict = {}
        self._faces_cache: tuple | None = None

    def _host(self, name: str) -> np.ndarray:
        buf = self._buffers[name]
        if isinstance(buf, wp.array):
            host = buf.numpy()
            if name == "bary":
                host = host.reshape(*buf.shape, 3)
            self._buffers[name] = buf = host
        return buf

    @property
    def depth(self) -> np.ndarray:
        """(H, W) float32 camera-space depth z (metres, along +z); +inf where empty."""
        return self._host("depth")

    @property
    def face_id(self) -> np.ndarray:
        """(H, W) int32 index of the visible face; −1 where empty."""
        return self._host("face_id")

    @property
    def part_id(self) -> np.ndarray:
        """(H, W) int32 part of the visible face (0 when no face_part_ids were given); −1 where empty."""
        return self._host("part_id")

    @property
    def bary(self) -> np.ndarray:
        """(H, W, 3) float32 perspective-correct barycentrics of the visible face (sum 1); 0 where empty."""
        return self._host("bary")

    @property
    def coverage(self) -> np.ndarray:
        """(H, W) bool, True where a face is visible."""
        return self._host("coverage")

    @property
    def shape(self) -> tuple[int, int]:
        buf = self._buffers["face_id"]
        return tuple(buf.shape[:2])

    def __repr__(self) -> str:
        H, W = self.shape
        return f"RasterResult({H}x{W}, camera={self.camera!r})"

    def device_buffers(self, device: wp.Device) -> tuple[wp.array, wp.array]:
        """(face_id, bary) as Warp arrays on ``device``, uploaded once and cached."""
        key = str(device)
        if key not in self._device_buffers:
            face = wp.array(np.ascontiguousarray(self.face_id, dtype=np.int32), dtype=wp.int32, device=device)
            bary = wp.array(np.ascontiguousarray(self.bary, dtype=np.float32), dtype=wp.vec3, device=device)
            self._device_buffers[key] = (face, bary)
        return self._device_buffers[key]


def _faces_to_warp(faces, vertex_count: int, device) -> wp.array:
    faces_w = to_warp(faces, "faces", dtype=wp.int32, shape=(None, 3), device=device)
    check_index_range(faces_w, 0, vertex_count, "faces")
    return faces_w.view(wp.vec3i)


def _row_threads(device, face_count: int) -> int:
    """Threads per face, each scanning every n-th row of its rectangle: enough to fill a GPU even
    for a handful of large triangles; one on the CPU, where launches run serially."""
    return 1 if device.is_cpu else int(min(64, max(1, 65536 // face_count)))


def _channel_threads(device, channels: int) -> int:
    """Threads per pixel of the feature kernels: one per channel on a GPU, one for all on the CPU."""
    return 1 if device.is_cpu else channels


def rasterize(vertices, faces, camera: Camera, *, face_part_ids=None, device=None) -> RasterResult:
    """Visibility buffers of a triangle mesh seen by ``camera`` (z-buffered, both sides drawn).

    Args:
        vertices: (V, 3) world-space vertices, metres.
        faces: (F, 3) int32 vertex indices.
        camera: the :class:`Camera`.
        face_part_ids: (F,) int32 part of each face, or None (every face is part 0).
        device: Warp device the kernels run on.

    Returns:
        RasterResult; see the module docstring for empty pixels, the near plane and degenerate faces.
        The depth test is exact in float32 and breaks ties toward the smaller face id, so overlapping
        parts resolve the same way on every device and launch order.
    """
    if not isinstance(camera, Camera):
        raise KernelError(f"camera must be a Camera, got {type(camera).__name__}")
    dev = resolve_device(device)
    verts_w = to_warp(vertices, "vertices", dtype=wp.float32, shape=(None, 3), device=dev).view(wp.vec3)
    V = verts_w.shape[0]
    faces_w = _faces_to_warp(faces, V, dev)
    F = faces_w.shape[0]
    if F >= 2**31 - 1:
        raise KernelError("too many faces for 32-bit face ids")
    if face_part_ids is None:
        parts_w = wp.empty(0, dtype=wp.int32, device=dev)
    else:
        parts_w = to_warp(face_part_ids, "face_part_ids", dtype=wp.int32, shape=(F,), device=dev)
    H, W = camera.height, camera.width

    cam_verts = wp.empty(V, dtype=wp.vec3, device=dev)
    if V:
        wp.launch(
            _rk._camera_vertices_kernel,
            dim=V,
            inputs=[verts_w, wp.mat44(*camera.world_to_camera.astype(np.float32).ravel())],
            outputs=[cam_verts],
            device=dev,
        )
    zbuffer = wp.full((H, W), value=np.uint64(0xFFFFFFFFFFFFFFFF), dtype=wp.uint64, device=dev)
    if F:
        row_stride = _row_threads(dev, F)
        wp.launch(
            _rk._rasterize_faces_kernel,
            dim=(F, row_stride),
            inputs=[cam_verts, faces_w, camera.fx, camera.fy, camera.cx, camera.cy, camera.near, W, H, row_stride],
            outputs=[zbuffer],
            device=dev,
        )
    depth = wp.empty((H, W), dtype=float, device=dev)
    face_id = wp.empty((H, W), dtype=wp.int32, device=dev)
    part_id = wp.empty((H, W), dtype=wp.int32, device=dev)
    bary = wp.empty((H, W), dtype=wp.vec3, device=dev)
    coverage = wp.empty((H, W), dtype=wp.bool, device=dev)
    wp.launch(
        _rk._resolve_pixels_kernel,
        dim=(H, W),
        inputs=[zbuffer, cam_verts, faces_w, parts_w, camera.fx, camera.fy, camera.cx, camera.cy],
        outputs=[depth, face_id, part_id, bary, coverage],
        device=dev,
    )
    result = RasterResult(depth, face_id, part_id, bary, coverage, camera=camera, face_count=F)
    result._device_buffers[str(dev)] = (face_id, bary)
    return result


def render_features(raster: RasterResult, faces, vertex_features, *, device=None, eps: float = FEATURE_EPS):
    """Normalized feature image F̂_c(u) = norm(Σ_x w_cux f(x)) of Eq. field_distillation.

    Args:
        raster: visibility of the view (from :func:`rasterize`).
        faces: (F, 3) int32, the faces ``raster`` was rendered with. A Warp array (or a read-only
            numpy array) is uploaded and checked once per raster and reused by later calls, which is
            what a distillation loop wants; a writable numpy array is re-sent every call.
        vertex_features: (V, D) float32 per-vertex features, 1 ≤ D ≤ 1024; numpy, or a Warp array on
            ``device``. With a Warp array that has ``requires_grad``, the launches are recorded on the
            active ``wp.Tape`` and the gradient w.r.t. the features is exact (see the module docstring
            for the weights w).
        device: Warp device.

    Returns:
        (H, W, D) float32 unit vectors (zero at empty pixels): numpy for numpy input, a Warp array
        (``requires_grad`` like the input) for Warp input.
    """
    if not isinstance(raster, RasterResult):
        raise KernelError(f"raster must be a RasterResult, got {type(raster).__name__}")
    dev = resolve_device(device)
    as_warp = isinstance(vertex_features, wp.array)
    feats_w = to_warp(vertex_features, "vertex_features", dtype=wp.float32, shape=(None, None), device=dev)
    V, D = feats_w.shape
    if not 1 <= D <= _MAX_FEATURE_DIM:
        raise KernelError(f"vertex_features: feature dimension must lie in [1, {_MAX_FEATURE_DIM}], got {D}")
    cached = raster._faces_cache
    if cached is not None and cached[0] is faces and cached[1] == (V, str(dev)):
        faces_w = cached[2]  # same faces object as last call: already uploaded and checked
    else:
        faces_w = _faces_to_warp(faces, V, dev)
        if raster.face_count is not None and faces_w.shape[0] != raster.face_count:
            raise KernelError(f"faces has {faces_w.shape[0]} rows but the raster was rendered from {raster.face_count}")
        if not isinstance(faces, np.ndarray) or not faces.flags.writeable:
            raster._faces_cache = (faces, (V, str(dev)), faces_w)
    face_id, bary = raster.device_buffers(dev)
    H, W = face_id.shape
    requires_grad = as_warp and vertex_features.requires_grad
    if requires_grad:
        feats_w = vertex_features  # keep the caller's array so its .grad receives the gradient
    raw = output_array((H, W, D), float, dev, zero=True, requires_grad=requires_grad)
    sum_sq = wp.zeros((H, W), dtype=float, device=dev, requires_grad=requires_grad)
    out = output_array((H, W, D), float, dev, requires_grad=requires_grad)
    stride = _channel_threads(dev, D)
    dims = (H, W, stride)
    if H * W:
        wp.launch(
            _rk._interpolate_features_kernel,
            dim=dims,
            inputs=[face_id, bary, faces_w, feats_w, stride],
            outputs=[raw],
            device=dev,
        )
        wp.launch(_rk._sum_squares_kernel, dim=dims, inputs=[raw, stride], outputs=[sum_sq], device=dev)
        wp.launch(
            _rk._normalize_features_kernel,
            dim=dims,
            inputs=[raw, sum_sq, float(eps), stride],
            outputs=[out],
            device=dev,
        )
    if as_warp:
        return out
    return out.numpy()


_DEFAULT_PALETTE = np.array(
    [
        [0.90, 0.62, 0.30], [0.35, 0.60, 0.85], [0.55, 0.78, 0.40], [0.85, 0.40, 0.45],
        [0.65, 0.50, 0.80], [0.95, 0.80, 0.35], [0.40, 0.75, 0.75], [0.75, 0.55, 0.45],
    ]
)  # fmt: skip


def render_rgb(
    vertices,
    faces,
    camera: Camera,
    *,
    face_colors=None,
    face_part_ids=None,
    part_colors=None,
    light_dir=None,
    ambient: float = 0.3,
    highlight_mask=None,
    highlight_color=(1.0, 0.2, 0.1),
    background=(1.0, 1.0, 1.0),
    device=None,
    raster: RasterResult | None = None,
) -> np.ndarray:
    """Lambert-shaded picture of a mesh: (H, W, 3) uint8.

    Colour per face comes from ``face_colors`` (F, 3), else from ``part_colors[face_part_ids]``, else a
    default palette indexed by part id (colours in [0, 1], or uint8). Shading is two-sided
    ``ambient + (1 − ambient)|n · l|`` with ``light_dir`` pointing from the surface toward the light
    (default: from above-left behind the camera). Faces in ``highlight_mask`` (F,) bool are tinted
    toward ``highlight_color`` and outlined. ``raster`` is this mesh's ``rasterize`` by this camera where
    the caller has it already (its part-id buffer, say); else it is rasterized here.
    """
    if raster is None:
        raster = rasterize(vertices, faces, camera, face_part_ids=face_part_ids, device=device)
    elif raster.coverage.shape != (camera.height, camera.width):
        raise KernelError(f"raster: expected buffers of shape ({camera.height}, {camera.width}), "
                          f"got {raster.coverage.shape}")
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    F = len(f)
    colors = _face_colors(F, face_colors, face_part_ids, part_colors)
    if light_dir is None:
        light = camera.world_to_camera[:3, :3].T @ np.array([-0.35, -0.6, -1.0])
    else:
        light = np.asarray(light_dir, dtype=np.float64)
    light = light / max(np.linalg.norm(light), 1e-12)
    bg = _unit_color(np.asarray(background, dtype=np.float64).reshape(1, 3))[0]
    img = np.empty((camera.height, camera.width, 3))
    img[:] = bg
    cov = raster.coverage
    if F and cov.any():
        normals = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
        normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-20)
        fid = raster.face_id[cov]
        shade = ambient + (1.0 - ambient) * np.abs(normals[fid] @ light)
        col = colors[fid]
        if highlight_mask is not None:
            hm = np.asarray(highlight_mask, dtype=bool).reshape(-1)
            if hm.shape != (F,):
                raise KernelError(f"highlight_mask: expected shape ({F},), got {hm.shape}")
            hc = _unit_color(np.asarray(highlight_color, dtype=np.float64).reshape(1, 3))[0]
            lit = hm[fid]
            col = np.where(lit[:, None], 0.45 * col + 0.55 * hc, col)
        img[cov] = np.clip(col * shade[:, None], 0.0, 1.0)
        if highlight_mask is not None:
            mask = np.zeros(cov.shape, dtype=bool)
            mask[cov] = hm[fid]
            edge = mask & ~_eroded(mask)
            img[edge] = 0.6 * hc
    return (img * 255.0 + 0.5).astype(np.uint8)


def _unit_color(c: np.ndarray) -> np.ndarray:
    return c / 255.0 if c.size and c.max() > 1.0 else c


def _face_colors(F: int, face_colors, face_part_ids, part_colors) -> np.ndarray:
    if face_colors is not None:
        c = np.asarray(face_colors, dtype=np.float64)
        if c.shape != (F, 3):
            raise KernelError(f"face_colors: expected shape ({F}, 3), got {c.shape}")
        return _unit_color(c)
    parts = np.zeros(F, dtype=np.int64) if face_part_ids is None else np.asarray(face_part_ids, dtype=np.int64)
    if part_colors is not None:
        pc = _unit_color(np.asarray(part_colors, dtype=np.float64).reshape(-1, 3))
        if F and parts.max() >= len(pc):
            raise KernelError(f"part_colors has {len(pc)} rows but face_part_ids reaches {parts.max()}")
        return pc[parts]
    return _DEFAULT_PALETTE[parts % len(_DEFAULT_PALETTE)]


def _eroded(mask: np.ndarray) -> np.ndarray:
    """4-neighbour erosion (pixels outside the image count as background)."""
    m = np.pad(mask, 1, constant_values=False)
    return m[1:-1, 1:-1] & m[:-2, 1:-1] & m[2:, 1:-1] & m[1:-1, :-2] & m[1:-1, 2:]
