"""`make bench`'s driver (benchmarks/run_all.py): which scripts it runs, with which arguments."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))

import run_all  # noqa: E402


def test_every_listed_benchmark_exists() -> None:
    for name in run_all.SCRIPTS:
        assert (run_all.ROOT / "benchmarks" / f"bench_{name}.py").is_file(), name


def test_commands_pass_the_device_and_the_smoke_sizes() -> None:
    kernels = run_all.command("kernels", "cuda:0", quick=True)
    assert kernels[1].endswith("bench_kernels.py") and kernels[2:] == ["--device", "cuda:0", "--quick"]
    assert "--device" not in run_all.command("parser", "cuda:0", quick=False)
    assert run_all.command("binding", "cpu", quick=True)[-1] == "--no-results"  # quick numbers stay out of RESULTS
    assert "--quick" not in run_all.command("sim", "cpu", quick=True)  # it has no such flag: fewer worlds instead


def test_unknown_benchmark_is_one_clear_error(capsys) -> None:
    with pytest.raises(SystemExit) as exc:
        run_all.parse_args(["--only", "kernels,rasterizer"])
    assert exc.value.code == 2 and "unknown benchmark 'rasterizer'" in capsys.readouterr().err
