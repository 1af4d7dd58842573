"""Batch-actuate many commands on one asset and pose every result at once with the Warp skinning kernel.

    python examples/batch_actuate.py [--count N] [--device cpu|cuda:0] [--test]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import artlang_warp as aw
from artlang_warp.kernels import skin

TEMPLATES = ["open the {side} door {amount}", "pull the {row} drawer out {amount}", "close the {side} door",
             "open the {row} drawer {amount}, then close it", "open the door"]
SIDES, ROWS = ["left", "right"], ["top", "middle", "bottom", "second"]
AMOUNTS = ["halfway", "fully", "by 20 degrees", "by 5 cm", "a little", "to 30%", "by 200 degrees", ""]


def commands(count: int, seed: int = 0) -> list[str]:
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        t = TEMPLATES[rng.integers(len(TEMPLATES))]
        out.append(" ".join(t.format(side=SIDES[rng.integers(2)], row=ROWS[rng.integers(4)],
                                     amount=AMOUNTS[rng.integers(len(AMOUNTS))]).split()))
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--asset", default="procedural:cabinet:4")
    p.add_argument("--count", type=int, default=1000)
    p.add_argument("--device", default="cpu")
    p.add_argument("--test", action="store_true", help="quick headless run (100 commands)")
    args = p.parse_args(argv)
    count = 100 if args.test else args.count

    print("=== artlang_warp: batch actuation + skinning ===")
    asset = aw.load_asset(args.asset)
    cmds = commands(count)
    t = time.perf_counter()
    rows = asset.actuate(cmds)                       # (count, movable joints)
    t_ground = time.perf_counter() - t
    arrays = asset.graph.kinematic_arrays()
    order = arrays["order"]
    col = {n: i for i, n in enumerate(asset.movable_joint_names)}
    q = np.zeros((count, len(order)))                # per-part joint coordinate, topological order
    for k, jn in enumerate(arrays["joints"]):
        if jn in col:
            q[:, k] = rows[:, col[jn]]
    verts, ids = [], []
    for k, name in enumerate(order):
        part = asset.graph.parts[name]
        verts.append(part.vertices)
        ids.append(np.full(len(part.vertices), k, dtype=np.int32))
    t = time.perf_counter()
    res = skin(arrays["parents"], arrays["twists"], arrays["J0"], arrays["q0"], q, np.concatenate(verts),
               np.concatenate(ids), device=args.device)
    t_skin = time.perf_counter() - t
    moved = int(np.sum(np.any(rows != 0, axis=1)))
    print(f"{count} commands grounded in {t_ground:.2f} s ({1e3 * t_ground / count:.2f} ms each); "
          f"{moved} moved a joint")
    print(f"posed {res.vertices.shape[0]} × {res.vertices.shape[1]} vertices in {1e3 * t_skin:.1f} ms on {args.device}")
    # The kernel agrees with the float64 reference FK on a sample row.
    r = int(np.argmax(np.any(rows != 0, axis=1)))
    ref = asset.graph.posed_vertices(dict(zip(asset.movable_joint_names, rows[r])))
    err = max(float(np.abs(res.vertices[r][np.concatenate(ids) == k] - ref[n]).max())
              for k, n in enumerate(order) if len(ref[n]))
    print(f"max |kernel − reference FK| on row {r}: {err:.2e} m")
    assert err < 1e-4
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
