"""End-to-end training: dataset → structural SVM per C → γ on validation → endpoint classifier →
the versioned weights file (``python -m artlang_warp.train``)."""

from __future__ import annotations

import argparse
import time
from dataclasses import replace
from pathlib import Path
from typing import Sequence

from ..config import SEED_ACTUATION, SEED_GROUNDING
from .energy import WEIGHT_NAMES, config_from_weights
from .svm import (
    WEIGHTS_PATH,
    build_examples,
    endpoint_dataset,
    endpoint_report,
    save_weights,
    train_endpoint,
    train_ssvm,
)

__all__ = ["train_all", "main"]


def train_all(*, seed: int = 0, C_grid: Sequence[float] = (10.0, 100.0, 1000.0, 3000.0, 10000.0), out=WEIGHTS_PATH,
              n_objects: int = 100, n_commands: int = 9000, max_iter: int = 150, rounds: int = 2,
              records: list[dict] | None = None, encoder=None, progress: bool = True, log=print) -> dict:
    """Train every learned weight on the dataset of ``seed`` and write them to ``out``.

    For each C the SSVM is trained on the train split and γ calibrated on the validation split; the C
    with the best calibrated validation accuracy is kept. Returns the training summary written into
    the file's ``training`` field.
    """
    from ..data.commands import generate, split_records
    from ..encoders.text import default_text_encoder
    from ..eval.protocol import AssetCache, abstention_rates, accuracy, calibrate_gamma, evaluate_records

    t0 = time.perf_counter()
    encoder = encoder or default_text_encoder()
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm
    records = records if records is not None else generate(seed, n_objects=n_objects, n_commands=n_commands)
    train, val = split_records(records, "train"), split_records(records, "val")
    assets = AssetCache()
    examples = build_examples(train, encoder=encoder, assets=assets, progress=(lambda x: bar(x, desc="features"))
                              if bar else None)
    log(f"{len(examples)} training examples from {len(train)} train commands")
    runs = []
    for C in C_grid:
        res = train_ssvm(examples, C=C, max_iter=max_iter, rounds=rounds, progress=bar)
        cfg = config_from_weights(res.w)
        gamma, rows = calibrate_gamma(val, encoder=encoder, config=cfg, assets=assets)
        best = next(r for r in rows if r["gamma"] == gamma)
        log(f"C={C:g}: {len(res.history)} cutting-plane iterations, {res.seconds:.0f} s; val accuracy "
            f"{best['accuracy']:.4f} at γ={gamma:g} (false abstention {best['false_abstention']:.3f})")
        runs.append({"C": C, "w": res.w, "gamma": gamma, "val": best, "calibration": rows,
                     "iterations": len(res.history), "seconds": res.seconds, "final": res.history[-1]})
    best_run = max(runs, key=lambda r: (round(r["val"]["accuracy"], 6), -r["C"]))
    grounding = config_from_weights(best_run["w"], SEED_GROUNDING, gamma=best_run["gamma"])
    seed_val = evaluate_records(val, encoder=encoder, assets=assets, config=SEED_GROUNDING)

    train_objs = sorted({r["object"] for r in train})
    test_objs = sorted({r["object"] for r in split_records(records, "test")})
    X, y = endpoint_dataset([assets(s) for s in train_objs])
    w_end, fit = train_endpoint(X, y)
    Xt, yt = endpoint_dataset([assets(s) for s in test_objs])
    actuation = replace(SEED_ACTUATION, endpoint_weights=tuple(float(v) for v in w_end))
    summary = {
        "dataset_seed": seed, "objects": n_objects, "commands": len(records), "train_commands": len(train),
        "examples": len(examples), "C": best_run["C"], "gamma": best_run["gamma"],
        "runs": [{"C": r["C"], "gamma": r["gamma"], "val_accuracy": r["val"]["accuracy"],
                  "val_false_abstention": r["val"]["false_abstention"], "iterations": r["iterations"],
                  "seconds": round(r["seconds"], 1), "weights": dict(zip(WEIGHT_NAMES, map(float, r["w"])))}
                 for r in runs],
        "calibration": best_run["calibration"],
        "val_accuracy_seed_weights": accuracy(seed_val),
        "val_false_abstention_seed_weights": abstention_rates(seed_val)["false_abstention"],
        "endpoint": {"train": fit, "test": endpoint_report(Xt, yt, w_end),
                     "test_seed_weights": endpoint_report(Xt, yt, SEED_ACTUATION.endpoint_weights)},
        "seconds": round(time.perf_counter() - t0, 1),
    }
    summary["summary"] = (
        f"Trained on {len(examples)} train commands (dataset seed {seed}) by the 1-slack cutting-plane SSVM "
        f"with C = {best_run['C']:g} (chosen from {list(C_grid)} on validation); γ = {best_run['gamma']:g} "
        f"calibrated on validation (accuracy {best_run['val']['accuracy']:.3f} vs {accuracy(seed_val):.3f} with "
        f"the seed's weights). Endpoint classifier: test accuracy {summary['endpoint']['test']['accuracy']:.3f} "
        f"on {summary['endpoint']['test']['joints']} joints.")
    if out is not None:
        save_weights(out, grounding, actuation, training=summary)
        log(f"wrote {out}")
    return summary


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m artlang_warp.train", description=__doc__)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default=str(WEIGHTS_PATH))
    p.add_argument("--C", type=float, nargs="+", default=[10.0, 100.0, 1000.0, 3000.0, 10000.0])
    p.add_argument("--objects", type=int, default=100)
    p.add_argument("--commands", type=int, default=9000)
    args = p.parse_args(argv)
    train_all(seed=args.seed, C_grid=args.C, out=Path(args.out), n_objects=args.objects, n_commands=args.commands)
    return 0
