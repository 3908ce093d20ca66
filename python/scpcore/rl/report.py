"""Outputs of the RL experiment: per condition the evaluation success at each checkpoint (mean over seeds, 95 % t
interval), the AUC (mean success over the checkpoints) and the final success; the gate (condition "all" reaching
gate_success); per contrast the paired AUC difference by seed with its 95 % t interval, a paired t test and an exact
Wilcoxon signed-rank test (each Holm-corrected over the contrasts) and a TOST equivalence test at
+-equivalence_margin; rl.json, rl.csv, rl.png and the printed table."""

from __future__ import annotations

import csv
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from ..runs.files import stored_settings
from ..stats import holm, paired_t_p, t_interval, tost_p, wilcoxon_p
from .parameters import CONDITIONS, CONTRASTS, RlParameters


def contrast(per_run: dict[str, dict[int, dict[str, Any]]], condition: str, reference: str,
             margin: float) -> dict[str, Any]:
    seeds = sorted(set(per_run[condition]) & set(per_run[reference]))
    differences = np.array([per_run[condition][s]["auc"] - per_run[reference][s]["auc"] for s in seeds])
    entry: dict[str, Any] = {"seeds": seeds, "auc_differences": differences.tolist(),
                             "mean": float(differences.mean()) if seeds else None,
                             "ci95": t_interval(differences), "t_p": paired_t_p(differences),
                             "wilcoxon_p": wilcoxon_p(differences), "tost_p": tost_p(differences, margin)}
    return entry


def summarise(parameters: RlParameters, conditions: dict[str, Any], runs: list[dict[str, Any]]) -> dict[str, Any]:
    p = parameters
    per_run: dict[str, dict[int, dict[str, Any]]] = {c: {} for c in CONDITIONS}
    for run in runs:
        per_run[run["condition"]][int(run["seed"])] = run
    table: dict[str, Any] = {}
    checkpoints: list[int] = []
    for condition in CONDITIONS:
        results = [per_run[condition][s] for s in sorted(per_run[condition])]
        entry: dict[str, Any] = {"runs": len(results)}
        if results:
            checkpoints = results[0]["checkpoints"]
            curves = np.array([r["eval_success"] for r in results])
            auc = curves.mean(axis=1)
            final = curves[:, -1]
            low, high = zip(*(t_interval(curves[:, c]) for c in range(curves.shape[1])))
            entry.update({"auc": float(auc.mean()), "auc_ci95": t_interval(auc), "final_success": float(final.mean()),
                          "final_success_ci95": t_interval(final),
                          "success_curve": {"mean": curves.mean(axis=0).tolist(), "low": list(low),
                                            "high": list(high)}})
        table[condition] = entry
    contrasts = {f"{a} - {b}": contrast(per_run, a, b, p.equivalence_margin) for a, b in CONTRASTS}
    for test in ("t_p", "wilcoxon_p"):
        for entry, adjusted in zip(contrasts.values(), holm([c[test] for c in contrasts.values()])):
            entry[f"{test}_holm"] = adjusted
    gate_value = table["all"].get("final_success")
    gate = {"condition": "all", "final_success": gate_value, "required": p.gate_success,
            "passed": gate_value is not None and gate_value >= p.gate_success}
    # The model as run: the task's options where the parameters leave it to the task.
    parameters = {**asdict(p), "model": asdict(p.model_spec), "net_arch": list(p.net_arch)}
    return {"parameters": parameters, "conditions": conditions, "gate": gate,
            "checkpoints": checkpoints, "table": table, "contrasts": contrasts,
            "runs": {c: per_run[c] for c in CONDITIONS},
            "verdicts": verdicts(gate, contrasts),
            "definitions": {
                "eval_success": (f"deterministic policy, one episode for each of {p.eval_starts} held-out seeds "
                                 f"({p.eval_seed} + j): "
                                 + ("from the run's own fixed start (its seed's), each with a held-out goal"
                                    if p.fixed_start else "fresh starts")
                                 + ", success at the episode's last step"),
                "auc": "mean of eval_success over the checkpoints",
                "final_success": "eval_success at the last checkpoint",
                "gate": f"condition 'all' must reach a mean final success of {p.gate_success}; below it the "
                        "experiment cannot answer and no contrast is read",
                "contrasts": "paired by seed: AUC differences, mean and 95 % t interval; two-sided paired t test and "
                             "exact Wilcoxon signed-rank test, each Holm-corrected over the contrasts; TOST "
                             f"equivalence at +-{p.equivalence_margin} AUC (equivalent when its p < 0.05)"}}


def verdicts(gate: dict[str, Any], contrasts: dict[str, Any]) -> dict[str, str]:
    """The pre-registered reading of each contrast: a difference needs both Holm-corrected tests below 0.05, an
    equivalence the TOST below 0.05; neither is undecided. Nothing is read when the gate failed."""
    out = {}
    for name, entry in contrasts.items():
        if not gate["passed"]:
            out[name] = "inconclusive (the gate failed)"
        elif (entry["t_p_holm"] is not None and entry["t_p_holm"] < 0.05 and entry["wilcoxon_p_holm"] is not None
              and entry["wilcoxon_p_holm"] < 0.05):
            out[name] = "better" if entry["mean"] > 0 else "worse"
        elif entry["tost_p"] is not None and entry["tost_p"] < 0.05:
            out[name] = "equivalent"
        else:
            out[name] = "undecided"
    return out


def _format_p(value: float | None) -> str:
    return "-" if value is None else f"{value:.3g}"


def format_table(summary: dict[str, Any]) -> str:
    def interval(entry: dict[str, Any], metric: str) -> str:
        if metric not in entry:
            return "-"
        low, high = entry[f"{metric}_ci95"]
        return f"{entry[metric]:.2f}" + (f" [{low:.2f}, {high:.2f}]" if low is not None else "")

    lines = [f"{'condition':<10} {'DOFs':>4} {'runs':>4}  {'AUC':>20}  {'final success':>20}"]
    for condition in CONDITIONS:
        entry = summary["table"][condition]
        dofs = summary["conditions"][condition]
        count = len(dofs) if isinstance(dofs, list) else len(next(iter(dofs.values())))
        lines.append(f"{condition:<10} {count:>4} {entry['runs']:>4}  {interval(entry, 'auc'):>20}  "
                     f"{interval(entry, 'final_success'):>20}")
    gate = summary["gate"]
    value = "-" if gate["final_success"] is None else f"{gate['final_success']:.2f}"
    lines.append(f"gate: 'all' final success {value} (needs {gate['required']}): "
                 f"{'passed' if gate['passed'] else 'FAILED, the contrasts are not read'}")
    for name, entry in summary["contrasts"].items():
        if entry["mean"] is None:
            continue
        low, high = entry["ci95"]
        bounds = f" [{low:+.3f}, {high:+.3f}]" if low is not None else ""
        lines.append(f"AUC {name}: {entry['mean']:+.3f}{bounds} over {len(entry['seeds'])} seeds; t p (Holm) "
                     f"{_format_p(entry['t_p_holm'])}, Wilcoxon p (Holm) {_format_p(entry['wilcoxon_p_holm'])}, TOST "
                     f"p {_format_p(entry['tost_p'])}: {summary['verdicts'][name]}")
    return "\n".join(lines)


def write_outputs(directory: Path, summary: dict[str, Any]) -> None:
    from ..runs.files import write_json

    write_json(directory / "rl.json", summary)
    with open(directory / "rl.csv", "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["condition", "seed", "dofs", "auc", "final_success", *[f"success_at_{c}" for c in
                                                                                 summary["checkpoints"]], "seconds"])
        for condition in CONDITIONS:
            for seed, run in sorted(summary["runs"][condition].items()):
                writer.writerow([condition, seed, " ".join(run["dofs"]), run["auc"], run["eval_success"][-1],
                                 *run["eval_success"], run["seconds"]])
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axis = plt.subplots(figsize=(7, 4.2))
    steps = np.asarray(summary["checkpoints"])
    for condition in CONDITIONS:
        entry = summary["table"][condition]
        if "success_curve" not in entry:
            continue
        curve = entry["success_curve"]
        low = np.clip(np.asarray([np.nan if v is None else v for v in curve["low"]], float), 0.0, 1.0)
        high = np.clip(np.asarray([np.nan if v is None else v for v in curve["high"]], float), 0.0, 1.0)
        axis.plot(steps, curve["mean"], marker="o", label=f"{condition} ({entry['runs']} seeds)")
        axis.fill_between(steps, low, high, alpha=0.2)
    axis.set_xlabel("environment steps")
    axis.set_ylabel("evaluation success (held-out goals)")
    axis.set_ylim(-0.02, 1.02)
    axis.legend(fontsize=8)
    p = stored_settings(summary["parameters"])
    axis.set_title(f"SAC + HER, {p['robot']} {p['task']} ({p['reward_type']}), k = {p['k']} (95 % t bands)",
                   fontsize=10)
    figure.tight_layout()
    figure.savefig(directory / "rl.png", dpi=110)
    plt.close(figure)
    from ..runs import page

    p = stored_settings(summary["parameters"])
    page.write_page(directory, f"SCP-guided RL: {p['robot']} {p['task']} in {p['scene']}",
                    [("Result", page.preformatted(format_table(summary))),
                     ("Figure", page.figure("rl.png", "learning curves and final success per condition")),
                     ("Provenance", page.provenance(summary))])
