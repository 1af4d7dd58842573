"""``artlang eval``: run the grounding evaluation protocol and write the report (markdown, JSON, PNG)."""

from __future__ import annotations

import argparse

__all__ = ["add_arguments", "run"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", default="reports/eval", help="report folder (default: reports/eval)")
    p.add_argument("--quick", action="store_true", help="a small dataset and sample: seconds instead of minutes")
    p.add_argument("--seed", type=int, default=0, help="dataset seed (default 0)")
    p.add_argument("--weights", default=None,
                   help="learned weights file (default: the package's artlang_warp/train/weights_v1.json; "
                        "'seed' evaluates the seed's defaults as ours)")
    p.add_argument("--no-partnet", action="store_true", help="skip the PartNet-Mobility objects")
    p.add_argument("--encoder", choices=["minilm", "hashing"], default="minilm", help="text encoder")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print the report's JSON instead of the summary")


def run(args) -> int:
    import json

    from ..config import DEFAULT_GROUNDING
    from ..encoders import HashingTextEncoder, default_text_encoder
    from ..errors import ArtLangError
    from ..eval.protocol import run_protocol
    from ..eval.report import _jsonable, write_report

    trained = None
    weights_doc = None
    if args.weights != "seed":
        from ..train.svm import load_trained_config, load_weights

        try:
            weights_doc = load_weights(args.weights)
            trained = load_trained_config(args.weights)
        except FileNotFoundError:
            if args.weights is not None:
                raise ArtLangError(f"weights file not found: {args.weights}") from None
        except ValueError as exc:
            raise ArtLangError(str(exc)) from None
    encoder = HashingTextEncoder() if args.encoder == "hashing" else default_text_encoder()
    res = run_protocol(seed=args.seed, quick=args.quick, trained=trained or DEFAULT_GROUNDING,
                       partnet_ids=[] if args.no_partnet else None, encoder=encoder,
                       progress=not args.no_progress)
    if trained is None:
        res["ours"] = "Ours (seed defaults)"
    res["weights"] = weights_doc
    res["notes"] = _notes(res)
    paths = write_report(res, args.out)
    if args.json:
        print(json.dumps(_jsonable(res), indent=1, sort_keys=True))
    else:
        glob = next(v for k, v in res["grounding_ablations"].items() if k.startswith("Global [ours"))
        print(f"grounding accuracy: All {glob['All']['accuracy']:.3f}, Hard {glob['Hard']['accuracy']:.3f}; "
              f"complete command {res['command_breakdown']['ours']['complete_command']:.3f}")
        for k, p in paths.items():
            print(f"{k}: {p}")
    return 0


def _notes(res: dict) -> list[str]:
    """Known limitations that explain missed numbers, computed from the run."""
    notes = []
    kinds = res.get("by_kind", {})
    press = res.get("press_targets")  # computed by the protocol
    if press:
        notes.append(press)
    pn = res.get("partnet", {}).get("per_object", {})
    low = [k for k, v in pn.items() if v["accuracy"] < 0.8]
    if low:
        notes.append(f"PartNet objects {', '.join(low)} ground below 0.8 of their commands (the per-object table); "
                     "their failures are not explained here.")
    if kinds.get("relational", {}).get("accuracy", 1.0) < 0.9:
        notes.append("Relational directives ground below 0.9 (the by-kind table): the main residual error.")
    return notes
