"""Latency of the typed command parser on typical commands (warm), per command and overall.

    python benchmarks/bench_parser.py [--repeats 300] [--out benchmarks/out/parser.json] [--quick]

Every command is parsed once to warm the caches (typo corrections, token classes), then timed
``--repeats`` times, interleaved across commands so that no command runs in a hot loop of its own.
Prints a Markdown table (median and p90 per command, then over all samples) and writes it as JSON.
The issue's goal is a median of at most 0.1 ms per command.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from artlang_warp.language import parse  # noqa: E402

GOAL_MS = 0.1

COMMANDS = [
    "open the left door",
    "close the fridge door",
    "open the top drawer halfway",
    "pull out the second drawer from the top",
    "push the drawer in",
    "slide the glass door to the left",
    "lift the lid up",
    "open the microwave door to 45 degrees",
    "close the oven door by 20°",
    "open the drawer 5 cm more",
    "turn the knob 90 degrees clockwise",
    "press the power button",
    "open the drawer below the left door",
    "open the handle on the freezer door",
    "open the cabinet's left door a little",
    "open the door on my right",
    "open the left door and the top drawer",
    "open the left door, then close the drawer",
    "first open the oven, then the microwave",
    "open both doors, then close them",
    "could you please open the dishwasher",
    "open the drawer between the two doors",
    "open the third door from the left",
    "open all drawers",
    "open the left door and the other one",
    "opne the top drawr a bit",
    "move the slider all the way to the right",
    "open it by 20% more",
    "leave the door ajar",
    "open drawer 2 three quarters of the way",
]


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--repeats", type=int, default=300, help="timed parses per command")
    p.add_argument("--out", default=str(ROOT / "benchmarks" / "out" / "parser.json"), help="JSON path")
    p.add_argument("--quick", action="store_true", help="30 repeats (smoke test)")
    return p.parse_args(argv)


def _pct(xs: list[float], q: float) -> float:
    s = sorted(xs)
    return s[min(len(s) - 1, int(round(q * (len(s) - 1))))]


def main(argv=None) -> dict:
    args = parse_args(argv)
    repeats = 30 if args.quick else args.repeats
    for c in COMMANDS:
        parse(c)
    samples: dict[str, list[float]] = {c: [] for c in COMMANDS}
    clock = time.perf_counter_ns
    for _ in range(repeats):
        for c in COMMANDS:
            t0 = clock()
            parse(c)
            samples[c].append((clock() - t0) / 1e6)
    rows = [{"command": c, "median_ms": statistics.median(v), "p90_ms": _pct(v, 0.9),
             "directives": len(parse(c).directives)} for c, v in samples.items()]  # fmt: skip
    every = [x for v in samples.values() for x in v]
    result = {
        "benchmark": "parser",
        "python": platform.python_version(),
        "machine": platform.machine(),
        "processor": platform.processor() or platform.machine(),
        "commands": len(COMMANDS),
        "repeats": repeats,
        "median_ms": statistics.median(every),
        "p90_ms": _pct(every, 0.9),
        "mean_ms": statistics.fmean(every),
        "goal_median_ms": GOAL_MS,
        "meets_goal": statistics.median(every) <= GOAL_MS,
        "per_command": rows,
    }
    print("| command | directives | median ms | p90 ms |\n|---|---:|---:|---:|")
    for r in rows:
        print(f"| {r['command']} | {r['directives']} | {r['median_ms']:.4f} | {r['p90_ms']:.4f} |")
    print(f"| **all {len(every)} parses** | | **{result['median_ms']:.4f}** | **{result['p90_ms']:.4f}** |")
    verdict = "met" if result["meets_goal"] else "NOT met"
    print(f"\nmedian {result['median_ms']:.4f} ms (goal ≤ {GOAL_MS} ms: {verdict}), "
          f"p90 {result['p90_ms']:.4f} ms, Python {result['python']}")
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=2) + "\n")
    print(f"wrote {out}")
    return result


if __name__ == "__main__":
    main()
