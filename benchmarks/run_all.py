"""Run every benchmark script in turn (``make bench``), each in its own process.

    python benchmarks/run_all.py [--device cpu|cuda:0] [--quick] [--only kernels,parser,...]

Each script prints its own table and writes its JSON under ``benchmarks/out/``; this driver prints a
progress line per script, keeps going past a failure, and writes a summary (script, command, exit
status, seconds) to ``benchmarks/out/run_all_<device>.json``. ``--quick`` passes each script its
smoke-test sizes and keeps ``RESULTS_field.md`` as it is. The two forms benchmarks
(``bench_pool_forms.py``, ``bench_skin_forms.py``) compare kernel variants and run on CUDA devices
only. Exit status 1 when any script failed.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

SCRIPTS = ["parser", "grounding", "recover", "binding", "kernels", "sim", "pool_forms", "skin_forms"]
"""Benchmarks in the order they run (``bench_<name>.py``)."""
_TAKES_DEVICE = {"binding", "kernels", "sim", "pool_forms", "skin_forms"}
_CUDA_ONLY = {"pool_forms", "skin_forms"}


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cpu", help="cpu or cuda:0 (for the scripts that take a device)")
    p.add_argument("--quick", action="store_true", help="smoke-test sizes")
    p.add_argument("--only", default=",".join(SCRIPTS), help=f"comma-separated subset of {','.join(SCRIPTS)}")
    args = p.parse_args(argv)
    args.only = [s.strip() for s in args.only.split(",") if s.strip()]
    unknown = [s for s in args.only if s not in SCRIPTS]
    if unknown:
        p.error(f"unknown benchmark {unknown[0]!r}; choose from {', '.join(SCRIPTS)}")
    return args


def command(name: str, device: str, quick: bool) -> list[str]:
    """The command line that runs ``bench_<name>.py`` for ``device``."""
    cmd = [sys.executable, str(ROOT / "benchmarks" / f"bench_{name}.py")]
    if name in _TAKES_DEVICE:
        cmd += ["--device", device]
    if quick and name != "sim":
        cmd.append("--quick")
    if quick and name == "sim":
        cmd += ["--worlds", "16", "--seconds", "0.5"]
    if quick and name == "binding":
        cmd.append("--no-results")
    return cmd


def main(argv=None) -> int:
    args = parse_args(argv)
    names = [n for n in args.only if n not in _CUDA_ONLY or args.device.startswith("cuda")]
    runs = []
    for i, name in enumerate(names, 1):
        cmd = command(name, args.device, args.quick)
        print(f"[{i}/{len(names)}] bench_{name}.py ...", flush=True)
        t0 = time.perf_counter()
        rc = subprocess.call(cmd, cwd=ROOT)
        seconds = time.perf_counter() - t0
        print(f"[{i}/{len(names)}] bench_{name}.py {'done' if rc == 0 else f'FAILED (exit {rc})'} in {seconds:.0f} s",
              flush=True)  # fmt: skip
        runs.append({"script": f"bench_{name}.py", "command": cmd[1:], "exit": rc, "seconds": round(seconds, 1)})
    out = ROOT / "benchmarks" / "out" / f"run_all_{args.device.replace(':', '')}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".json.tmp")
    tmp.write_text(json.dumps({"device": args.device, "quick": args.quick, "runs": runs}, indent=2))
    tmp.replace(out)
    failed = [r["script"] for r in runs if r["exit"]]
    tail = f", failed: {', '.join(failed)}" if failed else ""
    print(f"wrote {out}; {len(runs) - len(failed)} of {len(runs)} succeeded{tail}")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
