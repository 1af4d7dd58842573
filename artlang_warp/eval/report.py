"""The evaluation report: one markdown file, one JSON file with every table, and PNG plots.

``write_report(results, out_dir)`` renders what ``protocol.run_protocol`` returns; each table puts
the seed's number beside ours where the issue quotes it ("—" where the seed's value is not known).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

__all__ = ["write_report", "render_markdown"]


def _f(x, digits: int = 3) -> str:
    if x is None:
        return "—"
    if isinstance(x, str):
        return x
    if isinstance(x, float) and not math.isfinite(x):
        return "—" if math.isnan(x) else ("∞" if x > 0 else "−∞")
    if isinstance(x, int):
        return str(x)
    return f"{x:.{digits}f}"


def _table(header: list[str], rows: list[list]) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(_f(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def _goal(value, goal, *, at_most=False) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "not measured"
    ok = value <= goal if at_most else value >= goal
    return ("met" if ok else "missed") + f" ({'≤' if at_most else '≥'} {goal})"


def render_markdown(res: dict, plots: dict[str, str]) -> str:
    """The report's markdown text."""
    seed = res["seed_numbers"]
    goals = res["goals"]
    L = []
    L.append("# Grounding evaluation report\n")
    L.append(f"Dataset seed {res['seed']}{' (quick run)' if res['quick'] else ''}; test split of the procedural "
             f"command dataset unless stated; \"Ours\" = {res['ours']}; run time {res['seconds']:.0f} s on the "
             "machine that wrote it. Seed numbers are those quoted by the issue; \"—\" where the seed's value is not "
             "known. Definitions: `artlang_warp/eval/protocol.py`.\n")
    ds = res["dataset"]
    L.append("## Dataset (Table supp_dataset_stats)\n")
    L.append(_table(["", "ours", "seed"], [
        ["objects (train/val/test)", f"{ds['objects']} ({ds['object_split']['train']}/{ds['object_split']['val']}/"
                                     f"{ds['object_split']['test']})", "100 (70/15/15)"],
        ["commands (train/val/test)", f"{ds['commands']} ({ds['commands_by_split']['train']}/"
                                      f"{ds['commands_by_split']['val']}/{ds['commands_by_split']['test']})", "≈ 9,000"],
        ["null (absent referent)", ds["null_fraction"], "≈ 0.04"],
        ["with repeated parts", ds["repeated_parts_fraction"], "≈ 0.65"],
        ["multi-directive", ds["multi_directive_fraction"], "—"],
        ["relational", ds["relational_fraction"], "—"],
        ["hard", ds["hard_fraction"], "—"],
        ["compositions (train/val/test)", f"{ds['compositions']} ({ds['compositions_by_split']['train']}/"
                                          f"{ds['compositions_by_split']['val']}/{ds['compositions_by_split']['test']})", "—"],
    ]))
    L.append("\nKinds: " + ", ".join(f"{k} {v}" for k, v in ds["kinds"].items()) + ".  Magnitude types: "
             + ", ".join(f"{k} {v}" for k, v in ds["magnitude_types"].items()) + ".  Frames: "
             + ", ".join(f"{k} {v}" for k, v in ds["frames"].items()) + ".\n")

    w = res.get("weights")
    if w:
        L.append("## Learned weights (Sec. Learning and Inference)\n")
        g = w["grounding"]
        sw = seed["weights"]
        rows = [["λ_sem", g["lambda_sem"], sw["lambda_sem"]], ["λ_sp", g["lambda_sp"], sw["lambda_sp"]],
                ["λ_act", g["lambda_act"], sw["lambda_act"]], ["λ_R", g["lambda_rel"], 1.0]]
        rows += [[f"g_r[{i}]", g["g_r"][i], sw["g_r"][i]] for i in range(6)]
        rows += [["b_null", g["b_null"], sw["b_null"]], ["w_ent", g["w_ent"], "—"], ["w_conf", g["w_conf"], "—"],
                 ["γ", f"{g['gamma']:g}", "—"]]
        rows += [[f"endpoint w[{i}]", v, "—"] for i, v in enumerate(w["actuation"]["endpoint_weights"])]
        L.append(_table(["weight", "learned", "seed"], rows))
        tr = w.get("training", {})
        if tr:
            L.append(f"\n{tr.get('summary', '')}\n")
            if tr.get("runs"):
                L.append(_table(["C", "cutting-plane iterations", "seconds", "γ (val)", "val accuracy",
                                 "val false abstention"],
                                [[f"{r['C']:g}", r["iterations"], f"{r['seconds']:.0f}", f"{r['gamma']:g}", r["val_accuracy"],
                                  r["val_false_abstention"]] for r in tr["runs"]]))
            if tr.get("calibration"):
                L.append("\nγ calibration on the validation split (chosen C):\n")
                L.append(_table(["γ", "accuracy", "correct abstention", "false abstention"],
                                [[f"{r['gamma']:g}", r["accuracy"], r["correct_abstention"], r["false_abstention"]]
                                 for r in tr["calibration"]]))
            ep = tr.get("endpoint")
            if ep:
                L.append("\nEndpoint classifier (two-way cross-entropy): "
                         f"train {ep['train']['joints']} joints, accuracy {_f(ep['train']['accuracy'])}; test "
                         f"{ep['test']['joints']} joints, accuracy {_f(ep['test']['accuracy'])} (decisive "
                         f"{_f(ep['test']['decisive'])}); seed weights on test: accuracy "
                         f"{_f(ep['test_seed_weights']['accuracy'])}.\n")
        L.append("")

    L.append("## Grounding ablations (Table supp_grounding_ablations)\n")
    L.append("Accuracy over actionable ground-truth directives (status right, and part right for executed ones).\n")
    rows = []
    for name, cols in res["grounding_ablations"].items():
        rows.append([name] + [cols[c]["accuracy"] for c in ("All", "Multi-directive", "Relational", "Hard")])
    rows.append(["Global (seed paper)", seed["grounding_global_all"], "—", "—", seed["grounding_global_hard"]])
    L.append(_table(["method", "All", "Multi-directive", "Relational", "Hard"], rows))
    n = next(iter(res["grounding_ablations"].values()))
    L.append("\nDirectives: " + ", ".join(f"{k} {v['directives']}" for k, v in n.items()) + ".\n")

    L.append("## Oracle parser (Table supp_oracle_parser)\n")
    L.append(_table(["parse", "accuracy (All)", "accuracy (Hard)", "complete command"],
                    [[k, v["accuracy_all"], v["accuracy_hard"], v["complete_command"]] for k, v in res["oracle_parser"].items()]))

    L.append("\n## Command breakdown (Table supp_command_breakdown)\n")
    keys = ["parse_count_agreement", "entity_to_part", "verb", "magnitude_type", "complete_command",
            "correct_abstention", "false_abstention"]
    rows = [[k] + [res["command_breakdown"][w][k] for w in ("ours", "seed weights")]
            + [seed["complete_command"] if k == "complete_command" else (seed["correct_abstention"] if k == "correct_abstention" else "—")]
            for k in keys]
    L.append(_table(["metric", "ours", "seed weights", "seed paper"], rows))
    L.append("\nBy kind (ours): " + "; ".join(f"{k} {v['commands']}: acc {v['accuracy']:.3f}, complete "
                                              f"{v['complete_command']:.3f}" for k, v in res["by_kind"].items()) + ".\n")

    L.append("## Per-object dispersion (Table supp_command_dispersion)\n")
    rows = []
    for who, d in res["command_dispersion"].items():
        for metric, v in d.items():
            rows.append([who, metric, v["objects"], v["mean"], v["std"], f"[{v['ci95_low']:.3f}, {v['ci95_high']:.3f}]",
                         v["min"], v["max"]])
    L.append(_table(["weights", "metric", "objects", "mean", "std", "95% t interval", "min", "max"], rows))

    L.append("\n## Ambiguity stress test (Table supp_ambiguity)\n")
    amb = res["ambiguity"]
    any_row = next(iter(amb.values()))
    L.append(f"Single-directive test commands on objects with sibling parts, {any_row['should_abstain_fraction']:.0%} "
             f"of {any_row['directives']} directives should abstain (ambiguous bare nouns and partial names).\n")
    L.append(_table(["policy", "accuracy", "abstention gain", "correct abstention", "false abstention"],
                    [[k, v["accuracy"], v["abstention_gain"], v["correct_abstention"], v["false_abstention"]]
                     for k, v in amb.items()]))

    L.append("\n## Risk-coverage (structured margin)\n")
    rc = res["risk_coverage"]
    L.append(_table(["weights", "directives", "AURC", "risk at full coverage"],
                    [[k, v["n"], v["aurc"], v.get("full_coverage_risk")] for k, v in rc.items()]))
    if "risk_coverage" in plots:
        L.append(f"\n![risk-coverage]({plots['risk_coverage']})\n")

    L += _field_sections(res, seed)

    L.append("\n## Paraphrase normalisation (Table supp_nl_normalize)\n")
    L.append(_table(["commands", "count", "normalised to the canonical meaning", "grounding accuracy", "complete command"],
                    [[k, v["commands"], v["normalised"], v["grounding_accuracy"], v["complete_command"]]
                     for k, v in res["nl_normalize"].items()]))

    cs = res["composition_split"]
    L.append("\n## Held-out compositions\n")
    L.append(f"Test split of the composition split ({cs['commands']} commands, {cs['compositions']} compositions "
             f"never seen in its training split): accuracy {_f(cs['accuracy'])}, complete command "
             f"{_f(cs['complete_command'])}.\n")

    rt = res["runtime"]
    L.append("## Runtime (Table supp_runtime)\n")
    L.append(_table(["stage", "median ms (this machine)", "seed"],
                    [["parse", rt["parse_ms"], "—"], ["ground", rt["ground_ms"], seed["ground_ms"]],
                     ["ground, ≤ 16 parts and ≤ 3 directives", rt["ground_ms_small"], "—"],
                     ["actuate (FK of the final configuration)", rt["actuate_ms"], "—"]]))
    L.append(f"\n{rt['samples']} timed groundings with warm caches; see `benchmarks/RESULTS_grounding.md` for the "
             "benchmark with the solver comparison.\n")

    pn = res["partnet"]
    L.append("## PartNet-Mobility objects\n")
    if "not_run" in pn:
        L.append(f"Not run: {pn['not_run']}.\n")
    else:
        L.append(f"{pn['commands']} generated commands on {pn['objects']} objects (names from geometry, see "
                 "`data/commands_templates.geometric_labels`).\n")
        L.append(_table(["weights", "All", "Multi-directive", "Relational", "Hard"],
                        [[k] + [v.get(c) for c in ("All", "Multi-directive", "Relational", "Hard")]
                         for k, v in pn["grounding"].items()]))
        L.append("")
        L.append(_table(["metric", "ours", "seed weights"],
                        [[k, pn["command_breakdown"]["ours"][k], pn["command_breakdown"]["seed weights"][k]]
                         for k in pn["command_breakdown"]["ours"]]))
        L.append("")
        L.append(_table(["object", "commands", "accuracy", "complete command"],
                        [[k, v["commands"], v["accuracy"], v["complete_command"]] for k, v in pn["per_object"].items()]))

    ep = res.get("endpoint") or {}
    if ep:
        L.append("\n## Endpoint classifier (Eq. endpoint_classifier)\n")
        rows = []
        for where, d in ep.items():
            for who, v in d.items():
                rows.append([where, who, v["joints"], v["accuracy"], v["decisive"]])
        L.append(_table(["objects", "weights", "joints", "accuracy", "decisive (margin ≥ 0.1)"], rows))

    L.append("\n## Goals\n")
    abl = res["grounding_ablations"]
    glob = next(v for k, v in abl.items() if k.startswith("Global [ours"))
    br = res["command_breakdown"]["ours"]
    amb_ours = res["ambiguity"]["margin abstention (ours)"]
    L.append(_table(["goal", "value", "status"], [
        ["Global accuracy, All", glob["All"]["accuracy"], _goal(glob["All"]["accuracy"], goals["grounding_global_all"])],
        ["Global accuracy, Hard", glob["Hard"]["accuracy"], _goal(glob["Hard"]["accuracy"], goals["grounding_global_hard"])],
        ["complete command", br["complete_command"], _goal(br["complete_command"], goals["complete_command"])],
        ["correct abstention (stress set)", amb_ours["correct_abstention"],
         _goal(amb_ours["correct_abstention"], goals["correct_abstention"])],
        ["false abstention (stress set)", amb_ours["false_abstention"],
         _goal(amb_ours["false_abstention"], goals["false_abstention_max"], at_most=True)],
        *_alignment_goals(res, goals),
        ["ground latency, ≤ 16 parts, ≤ 3 directives (ms)", rt["ground_ms_small"],
         _goal(rt["ground_ms_small"], goals["ground_ms_max"], at_most=True)],
    ]))
    notes = res.get("notes") or []
    if notes:
        L.append("\n## Known limitations\n")
        L += [f"- {n}" for n in notes]
    return "\n".join(L) + "\n"


def _field_sections(res: dict, seed: dict) -> list[str]:
    """Tables supp_anchor_field, supp_binding_variants and ablation."""
    from .field_tables import SEED_TABLE

    L = ["\n## Anchor vs field (Table supp_anchor_field)\n"]
    af = res["anchor_field"]
    L.append("Grounding accuracy of the semantic score (Eq. semantic_score) with one term or both, on constructed "
             "probes over distilled fields: same-noun siblings told apart only by an attribute the field "
             "carries (anchor-decisive), a distractor whose field matches the query (field-decisive), and "
             f"probes where both cues agree; renders {af['image_size']}², default-noise dense maps.\n")
    acc = af["accuracy"]
    L.append(_table(["probe set", "probes", "field-only", "anchor-only", "combined", "seed (field / anchor / combined)"],
                    [[k, acc[k]["count"], acc[k]["field"], acc[k]["anchor"], acc[k]["combined"],
                      " / ".join(f"{x:.3f}" for x in SEED_TABLE[k])] for k in SEED_TABLE if k in acc]))
    L.append("\n## Binding variants (Table supp_binding_variants)\n")
    L.append("Naming accuracy of the binding (movable parts with a ground-truth noun named with it; a wrong "
             "noun and a generic label both count as not correct) per matching cost, at the simulated VLM's "
             "noise levels.\n")
    for where, d in res["binding_variants"].items():
        variants = d["variants"]
        levels = list(next(iter(variants.values())))
        L.append(f"\n{where} ({d['runs']} objects):\n")
        L.append(_table(["cost"] + [f"{lv} (wrong)" for lv in levels],
                        [[v] + [f"{_f(x[lv]['accuracy'])} ({x[lv]['named_wrong']})" for lv in levels]
                         for v, x in variants.items()]))
    L.append("\n## Language-alignment ablation (Table ablation: L-Sem, L-Spat, L-M)\n")
    ab = res["ablation"]
    first = next(iter(ab.values()))
    pr = first["protocol"]
    L.append("Mesh-input setting: each object given as two observed states (independent tessellations, neutral "
             "part names), articulation recovered, parts bound and field distilled from the simulated VLM at "
             f"noise '{pr['noise']}' (distillation: {pr['distill']['views']} views, {pr['distill']['size']}², "
             f"{pr['distill']['samples']} samples, {_steps(pr['distill']['steps'])}). L-Sem / L-Spat: name-bucket mask "
             f"IoU over {pr['heldout_views']} held-out views ({pr['heldout_size']}²) with the true nouns / "
             "spatial names as buckets; L-M: trajectory Chamfer (mm) of the moving parts at s ∈ "
             f"{{{', '.join(f'{x:g}' for x in pr['trajectory_s'])}}}, lower is better. "
             "See `artlang_warp/eval/alignment.py` for the exact definitions and the variants.\n")
    for where, d in ab.items():
        L.append(f"\n{where} ({d['objects']} objects):\n")
        rows = [[v, d["summary"][v]["l_sem"], d["summary"][v]["l_spat"], d["summary"][v]["l_m"]] for v in d["summary"]]
        if where.startswith("procedural"):
            rows.append(["seed (Ours, mesh input)", seed.get("l_sem_mesh"), seed.get("l_spat_mesh"), None])
        L.append(_table(["variant", "L-Sem ↑", "L-Spat ↑", "L-M (mm) ↓"], rows))
    return L


def _steps(steps) -> str:
    return f"{steps} Adam steps" if isinstance(steps, int) else str(steps)


def _alignment_goals(res: dict, goals: dict) -> list[list]:
    ours = res["ablation"]["procedural test objects"]["summary"]["Ours"]
    return [["L-Sem (mesh input, default noise)", ours["l_sem"], _goal(ours["l_sem"], goals["l_sem_mesh"])],
            ["L-Spat (mesh input, default noise)", ours["l_spat"], _goal(ours["l_spat"], goals["l_spat_mesh"])]]


def _plots(res: dict, out: Path) -> dict[str, str]:
    from .plots import bar_plot, line_plot

    plots = {}
    try:
        rc = res["risk_coverage"]
        line_plot(out / "risk_coverage.png", {k: (v["coverage"], v["risk"]) for k, v in rc.items() if v["n"]},
                  title="Risk-coverage of the structured margin", xlabel="coverage", ylabel="risk",
                  xlim=(0.0, 1.0))
        plots["risk_coverage"] = "risk_coverage.png"
        abl = res["grounding_ablations"]
        names = [k for k in abl]
        bar_plot(out / "grounding_ablations.png", [n.split(" [")[0][:18] + (" *" if "seed" in n else "") for n in names],
                 [abl[n]["All"]["accuracy"] for n in names], title="Grounding accuracy (All); * = seed weights",
                 ylabel="accuracy")
        plots["grounding_ablations"] = "grounding_ablations.png"
    except ImportError:  # pragma: no cover - PIL is a dependency
        pass
    return plots


def write_report(res: dict, out_dir) -> dict[str, Path]:
    """Write report.md, report.json and the PNG plots into ``out_dir``; returns their paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    plots = _plots(res, out)
    md = render_markdown(res, plots)
    (out / "report.md").write_text(md, encoding="utf-8")
    (out / "report.json").write_text(json.dumps(_jsonable(res), indent=1, sort_keys=True) + "\n", encoding="utf-8")
    paths = {"markdown": out / "report.md", "json": out / "report.json"}
    paths.update({k: out / v for k, v in plots.items()})
    return paths


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if hasattr(x, "item"):
        return _jsonable(x.item())
    return x
