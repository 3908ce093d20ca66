"""The convergence study's tables and plot from its results (results/convergence.json, results/accuracy.json).

Usage: python studies/convergence/figures.py

Writes results/convergence.md and results/convergence.png (p90 differences between successive steps against the
step, log-log, beside the first order the integrator promises), and results/accuracy.md when accuracy.json is
there. Every table names the commit, tree, CPU and version its JSON recorded.
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"
KEYS = {"base_mm": "base (mm)", "yaw_mrad": "yaw (mrad)", "joints_mrad_or_mm": "joints (mrad)",
        "objects_mm": "objects (mm)"}
GROUPS = ("all", "wheel experiments", "other experiments")


def made_by(data: dict) -> str:
    s = data["software"]
    return (f"Made by scpcore {s['scpcore']} at {s['scpcore_commit'][:10]} (tree {s['scpcore_tree']}), "
            f"{s['cpu']}, torch {s.get('torch', 'none')}, numpy {s['numpy']}.")


def convergence_table(data: dict) -> str:
    lines = [f"{made_by(data)} {data['experiments']} SC-experiments (seed {data['seed']}), each step solved to "
             f"convergence: {data['solve']}; 0.1 s actions; every other model option at its default "
             "(drives urdf). p90 of the end-state differences between successive steps, all / wheel / other "
             "experiments:", "",
             "| steps | " + " | ".join(KEYS.values()) + " | commute flips |",
             "| --- | " + " | ".join("---" for _ in KEYS) + " | --- |"]
    for pair, row in data["differences"].items():
        cells = [" / ".join(f"{row[g][k]:.3g}" for g in GROUPS) for k in KEYS]
        lines.append(f"| {pair} s | " + " | ".join(cells) + f" | {row['commute_flips']} of {data['experiments']} |")
    d = data["default_error"]
    lines.append(f"| default (50 warm iterations, 1/240 s) vs {data['steps'][-1]} s | " +
                 " | ".join(" / ".join(f"{d[g][k]:.3g}" for g in GROUPS) for k in KEYS) +
                 f" | {d['commute_flips']} of {data['experiments']} |")
    lines += ["", "| p90 (all experiments) | observed orders at 1/240, 1/480, 1/960 s | rule 1 |",
              "| --- | --- | --- |"]
    for k, label in KEYS.items():
        orders = ", ".join(f"{o:.2f}" for o in data["observed_orders"][k])
        lines.append(f"| {label} | {orders} | {'converges' if data['rule_1_converges'][k] else 'does not converge'} |")
    reference = data["rule_2_reference"] or f"none within {data['steps'][-1]} s"
    cost = ", ".join(f"{step} {c['wall_s']:.0f} s ({c['iterations_per_solve']:.0f} iterations per solve)"
                     for step, c in data["costs"].items())
    lines += ["", f"Rule 2, the converged reference: **{reference}**. Cost of each step's 60 experiments on 2 "
              f"threads: {cost}.", ""]
    return "\n".join(lines)


def convergence_plot(data: dict, path: Path) -> None:
    steps = [1.0 / int(p.split(" vs ")[0].split("/")[1]) for p in data["differences"]]
    figure, axes = plt.subplots(1, 4, figsize=(14, 3.4))
    for axis, (k, label) in zip(axes, KEYS.items()):
        for group, style in zip(GROUPS, ("o-", "s--", "^:")):
            values = [row[group][k] for row in data["differences"].values()]
            axis.loglog(steps, values, style, label=group)
        first = [data["differences"][next(iter(data["differences"]))]["all"][k] * s / steps[0] for s in steps]
        axis.loglog(steps, first, "k-", alpha=0.3, label="first order")
        axis.set_xticks(steps, [p.split(" vs ")[0] for p in data["differences"]])
        axis.minorticks_off()
        axis.set_xlabel("step h (s): h against h/2")
        axis.set_title(f"p90 {label}")
    axes[0].legend(fontsize=7)
    figure.suptitle(made_by(data), fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def accuracy_table(data: dict) -> str:
    floor = data.get("floor")
    lines = [f"{made_by(data)} Reference: sequential impulse solved to convergence at {data['reference']['step']} s "
             f"({'passes rule 2' if data['reference']['rule_2'] else 'no step passed rule 2: the finest'}); "
             f"{data['experiments']} plan experiments, replay samples of "
             f"{len(data['replay_samples'])} SCP reference runs. State p90s (all experiments) against the "
             "reference, flips, distance differences over the threshold (plan) and in the run's own distance "
             "(replays), physics time:", "",
             "| setting | " + " | ".join(KEYS.values()) + " | flips, plan | flips, replays | plan distance diff. "
             "p50/p90 (x threshold) | replay distance diff. p50/p90 | physics ms/experiment |",
             "| --- | " + " | ".join("---" for _ in KEYS) + " | --- | --- | --- | --- | --- |"]
    for name, row in data["settings"].items():
        s = row["state_p90"]["all"]
        dd, rd = row["distance_difference_over_threshold"], row["replay_distance_difference"]
        lines.append(f"| {name} | " + " | ".join(f"{s[k]:.3g}" for k in KEYS) +
                     f" | {row['plan_flips']} of {data['experiments']} | {row['replay_flips']} of "
                     f"{row['replay_decisions']} | {dd['median']:.3g} / {dd['p90']:.3g} | "
                     f"{rd['median']:.3g} / {rd['p90']:.3g} | {row['physics_ms_per_experiment']:.0f} |")
    m = data["mujoco_1_240_vs_1_3840"]["all"]
    lines.append("| MuJoCo (fair peer), 1/240 s against its own 1/3840 s | " +
                 " | ".join(f"{m[k]:.3g}" for k in KEYS) + " | - | - | - | - | - |")
    if floor:
        lines.append("| floor: converged 1/1920 s against 1/3840 s | " +
                     " | ".join(f"{floor['all'][k]:.3g}" for k in KEYS) + " | - | - | - | - | - |")
    lines += ["", f"No worse than the default by every figure of the rule: "
              f"{', '.join(data['no_worse_than_default']) or 'none'}. The rule's default: "
              f"**{data['rule_default'] or 'the default stays'}**.", ""]
    return "\n".join(lines)


def main() -> int:
    convergence = json.loads((RESULTS / "convergence.json").read_text())
    (RESULTS / "convergence.md").write_text(convergence_table(convergence))
    convergence_plot(convergence, RESULTS / "convergence.png")
    if (RESULTS / "accuracy.json").is_file():
        (RESULTS / "accuracy.md").write_text(accuracy_table(json.loads((RESULTS / "accuracy.json").read_text())))
    print(f"wrote {RESULTS}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
