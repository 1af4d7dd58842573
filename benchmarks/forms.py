"""Rows of a side-by-side "forms" benchmark (``bench_skin_forms.py``, ``bench_pool_forms.py``):
printed as they are measured and written as one JSON report."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def form_args(doc: str, stem: str) -> argparse.ArgumentParser:
    """The arguments both forms benchmarks take (``doc`` their docstring, ``stem`` their JSON name)."""
    p = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--device", default="cpu", help="cpu or cuda:0")
    p.add_argument("--quick", action="store_true", help="small sizes (smoke test)")
    p.add_argument("--repeats", type=int, default=10, help="timed calls per row")
    p.add_argument("--out", default=None, help=f"JSON path (default benchmarks/out/{stem}_<device>.json)")
    return p


class FormRows:
    """Timed rows of one run: ``add`` prints a row and keeps it, ``write`` writes the report."""

    def __init__(self):
        self.rows: list[dict] = []

    def add(self, label: str, seconds: float, nbytes: int, max_diff: float | None = None) -> None:
        """One row: ``seconds`` per call, ``nbytes`` the traffic that bounds it, ``max_diff`` its check."""
        gbps = nbytes / seconds / 1e9
        self.rows.append({"form": label, "ms": 1e3 * seconds, "gb_per_s": gbps, "max_abs_diff": max_diff})
        diff = "" if max_diff is None else f"  max |Δ| {max_diff:.1e}"
        print(f"{label:58s} {1e3 * seconds:9.3f} ms {gbps:8.1f} GB/s{diff}", flush=True)

    def write(self, dev, out: str | None, stem: str, **details) -> Path:
        """Write {device, device_name, warp, **details, rows} to ``out`` (default
        benchmarks/out/<stem>_<device>.json) atomically; returns the path."""
        import warp as wp

        name = str(dev) if dev.is_cpu else wp.get_device(dev).name
        report = {"device": str(dev), "device_name": name, "warp": wp.__version__, **details, "rows": self.rows}
        path = Path(out) if out else ROOT / "benchmarks" / "out" / f"{stem}_{str(dev).replace(':', '')}.json"
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(path.suffix + ".tmp")
        tmp.write_text(json.dumps(report, indent=2))
        tmp.replace(path)
        print(f"wrote {path}")
        return path
