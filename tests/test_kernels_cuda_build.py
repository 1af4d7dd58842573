"""The CUDA forms of the kernels compile for a GPU on machines without one (Warp's NVRTC, ahead of time),
so a CUDA-only path (register shuffles, wide loads) cannot break unseen where CI has no GPU."""

from __future__ import annotations

import re

import pytest
import warp as wp

from artlang_warp.kernels import pooling, pooling_tiles, skinning
from artlang_warp.kernels._warp import init_warp

ARCH = 90
"""The architecture compiled for: the H100 / H200 the GPU benchmarks run on."""


def _nvrtc_archs() -> set[int]:
    init_warp()
    return set(getattr(wp._src.context.runtime, "nvrtc_supported_archs", set()))


pytestmark = pytest.mark.skipif(ARCH not in _nvrtc_archs(), reason=f"this Warp build cannot compile for sm_{ARCH}")


def _ptx(module, out) -> str:
    paths = wp.compile_aot_module(module, arch=ARCH, module_dir=out, use_ptx=True)
    (ptx,) = [p for p in paths if str(p).endswith(".ptx")]
    return ptx.read_text()


@pytest.mark.parametrize("dtype", [wp.vec4, wp.vec4h], ids=["float32", "float16"])
def test_the_shuffle_lane_sum_compiles_to_shuffles_in_registers(dtype, tmp_path):
    """The default extents (64 threads, 8 lanes, 4 rows): 28 butterfly shuffles per thread, no barrier,
    no local memory (a spill of the 32 partial sums would show as .local)."""
    shape = pooling_tiles.LaneShape(lane_sum="shuffle")
    ptx = _ptx(pooling_tiles.lane_logits_kernel(shape, dtype).module, tmp_path)
    assert len(re.findall(r"shfl\.sync\.bfly", ptx)) == 28
    assert "bar.sync" not in ptx and ".local" not in ptx
    wide = r"ld\.global(\.\w+)*\.v4\.f32" if dtype == wp.vec4 else r"ld\.global(\.\w+)*\.v2\.(f32|b32)"
    assert len(re.findall(wide, ptx)) >= 4  # each row's vec4 in one load


def test_the_pooling_and_skinning_modules_compile_for_a_gpu(tmp_path):
    """Every kernel of the two modules, the one-pass gradients and the device-side checks included."""
    for module in (pooling._pool_grad_both_kernel.module, skinning._skin_vertices_kernel.module):
        assert ".entry" in _ptx(module, tmp_path / module.name)
