"""Run outputs: scp.json, scp.csv, the bar chart (scp.png) and the threshold sweep (sweep.png), and the
plain-text table printed at the end of a run."""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path
from typing import Any, Sequence

from .control import format_decomposition
from .estimate import DofEstimate
from ..runs.files import stored_settings
from .names import name_width, short_name

CAUSE_ORDER = ("moved object", "blocked by static", "self-collision", "joint limit", "effort saturation",
               "base moved", "none found")


def format_table(estimates: Sequence[DofEstimate], threshold: float,
                 agreement: dict[str, Any] | None = None) -> str:
    w = name_width([e.name for e in estimates])
    lines = [f"SCP at threshold t = {threshold:.4g} (95 % Wilson interval); state SCP: no object, base or joint "
             "ended differently in the simulator; contact: experiments in which the robot touched the scene",
             f"{'DOF':<{w}} {'SCP':>6} {'95% interval':>15} {'state SCP':>10} {'contact':>8}  {'n':>4}  main cause"]
    for e in estimates:
        low, high = e.interval
        lines.append(f"{short_name(e.name):<{w}} {e.scp:>6.3f} {f'[{low:.3f}, {high:.3f}]':>15} {e.state_scp:>10.3f} "
                     f"{e.contact_fraction:>8.3f}  {e.trials:>4}  {e.main_cause}")
    lines.append("")
    lines.append("causes of the experiments that did not commute (ExperimentRecord.cause, in this precedence)")
    lines.append(f"{'DOF':<{w}} " + " ".join(f"{c:>{max(len(c), 5)}}" for c in CAUSE_ORDER))
    for e in estimates:
        lines.append(f"{short_name(e.name):<{w}} " + " ".join(f"{e.causes.get(c, 0):>{max(len(c), 5)}}"
                                                              for c in CAUSE_ORDER))
    if agreement is not None:
        tau, (low, high) = agreement["tau"], agreement["ci95"]
        shown = "undefined (a ranking is all ties)" if tau is None else f"{tau:+.3f}" + (
            f", 95 % bootstrap interval [{low:+.3f}, {high:+.3f}] over trials" if low is not None else "")
        lines.append("")
        lines.append(f"Kendall tau-b, SCP vs fraction of experiments without contact with the scene: {shown}")
    return "\n".join(lines)


def format_control(control: dict[str, Any]) -> str:
    """The decomposition against the control, the claims for the SCP and for its environmental part, and the
    environmental rate's agreement with contact, as printed under the table."""
    lines = [format_decomposition(control["dofs"], control["control"])]
    intrinsic = [f"{short_name(row['dof'])}: " + ", ".join(f"{cause} {n}" for cause, n in row["control_causes"].items())
                 for row in control["dofs"] if row["control_causes"]]
    lines.append("causes of the control's non-commuting experiments: " + ("; ".join(intrinsic) or "none, all commuted"))
    claims = control["claims"]
    for kind, label in (("scp", "SCP"), ("environmental", "environmental part")):
        for result in claims[kind]:
            verdict = "holds" if result["holds"] else "not shown"
            lines.append(f"{result['claim']}, {label}: largest Holm-adjusted p = {result['max_p_holm']:.2g} "
                         f"({result['test']}): {verdict}")
    for result in claims["always_commutes"]:
        verdicts = ["holds" if result[key] else "no" for key in ("holds_scp", "holds_environmental")]
        lines.append(f"{result['claim']}: SCP {result['scp']['rate']:.2f} ({verdicts[0]}), environmental rate "
                     f"{result['environmental']['rate']:.2f} ({verdicts[1]})")
    agreement = control["environmental_vs_contact"]
    for part in ("all", "arm"):
        entry = agreement[part]
        if entry is None:
            continue
        tau, (low, high) = entry["tau"], entry["ci95"]
        shown = "undefined (a ranking is all ties)" if tau is None else f"{tau:+.3f}" + (
            f" [{low:+.3f}, {high:+.3f}]" if low is not None else "")
        lines.append(f"Kendall tau-b, environmental rate vs contact fraction, {part} DOFs ({entry['dofs']}): {shown}")
    for claim, per_threshold in control["sweep"]["claims"].items():
        held = sum(entry["holds"] for entry in per_threshold)
        lines.append(f"  {claim}, environmental part: holds at {held} of {len(per_threshold)} sweep thresholds")
    return "\n".join(lines)


def _write_csv(path: Path, estimates: Sequence[DofEstimate], sweep: Sequence[float],
               control: dict[str, Any] | None) -> None:
    causes = sorted({cause for e in estimates for cause in e.causes})
    parts = ("scp_control", "environmental", "reverse", "intrinsic")
    control_columns = [f"{part}_{column}" for part in parts for column in ("rate", "ci95_low", "ci95_high")]
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["dof", "trials", "commuting", "scp", "ci95_low", "ci95_high", "state_scp", "contact_fraction",
                         "main_cause"]
                        + [f"causes_{c.replace(' ', '_')}" for c in causes] + [f"scp_t={t:.6g}" for t in sweep]
                        + (["control"] + control_columns + ["mcnemar_p"] if control else []))
        for d, e in enumerate(estimates):
            row = [e.name, e.trials, e.commuting, f"{e.scp:.6f}", f"{e.interval[0]:.6f}", f"{e.interval[1]:.6f}",
                   f"{e.state_scp:.6f}", f"{e.contact_fraction:.6f}", e.main_cause] + \
                  [e.causes.get(c, 0) for c in causes] + [f"{s:.6f}" for s in e.sweep]
            if control:
                decomposition = control["dofs"][d]
                row += [control["control"]] + [f"{v:.6f}" for part in parts for v in
                                               [decomposition[part]["rate"], *decomposition[part]["ci95"]]]
                row.append(f"{decomposition['mcnemar']['p']:.6g}")
            writer.writerow(row)


def _plots(directory: Path, summary: dict[str, Any], estimates: Sequence[DofEstimate], threshold: float,
           sweep: Sequence[float]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [short_name(e.name) for e in estimates]
    weights = summary["weights"]["kind"]
    robot = Path(stored_settings(summary["parameters"])["robot"]).stem
    scene = Path(stored_settings(summary["parameters"])["scene"]).stem
    subtitle = f"{robot} in {scene}, n = {estimates[0].trials} per DOF, {summary['distance']['features']}" + \
               (f" ({weights} weights)" if summary["distance"]["features"] == "vgg16" else "")

    figure, axes = plt.subplots(figsize=(max(6.0, 0.7 * len(names) + 2), 4.2))
    values = [e.scp for e in estimates]
    errors = [[max(0.0, e.scp - e.interval[0]) for e in estimates], [max(0.0, e.interval[1] - e.scp) for e in estimates]]
    axes.bar(range(len(names)), values, yerr=errors, capsize=3, color="#4a78b5")
    axes.set_xticks(range(len(names)), names, rotation=45, ha="right")
    axes.set_ylim(0, 1.05)
    axes.set_ylabel("SCP")
    axes.set_title(f"Sensory commutativity probability per DOF (t = {threshold:.3g})\n{subtitle}", fontsize=10)
    figure.tight_layout()
    figure.savefig(directory / "scp.png", dpi=120)
    plt.close(figure)

    figure, axes = plt.subplots(figsize=(7, 4.5))
    # DOFs at equal SCPs (all at 1.0 at high thresholds) draw over each other: each gets its own line style and
    # a hollow marker, larger for the earlier DOFs, so that every one stays visible underneath the others.
    markers, styles = "osD^vP*Xh<>p", ("-", "--", "-.", ":")
    for index, (e, name) in enumerate(zip(estimates, names)):
        axes.plot(sweep, e.sweep, marker=markers[index % len(markers)], linestyle=styles[index % len(styles)],
                  markersize=max(3.0, 9.0 - 0.5 * index), markerfacecolor="none", linewidth=1.2, label=name)
    axes.axvline(threshold, color="0.35", linewidth=1.0, linestyle=(0, (4, 3)))
    axes.annotate(f"default t = {threshold:.3g}", (threshold, 0.02), xytext=(4, 0), textcoords="offset points",
                  fontsize=7, color="0.25", rotation=90, va="bottom")
    axes.set_xscale("log")
    axes.set_xlabel("threshold t")
    axes.set_ylabel("SCP")
    axes.set_ylim(-0.02, 1.02)
    axes.set_title(f"SCP against threshold\n{subtitle}", fontsize=10)
    axes.legend(fontsize=7, ncol=2, loc="lower right")
    figure.tight_layout()
    figure.savefig(directory / "sweep.png", dpi=120)
    plt.close(figure)


def redraw_figures(directory: Path) -> list[Path]:
    """scp.png and sweep.png drawn again from a finished run's scp.json alone (a run committed before its figures
    were, or whose figures were lost): each DOF's estimate as the run recorded it, no experiment recomputed."""
    summary = json.loads((Path(directory) / "scp.json").read_text())
    estimates = [DofEstimate(name=d["name"], trials=d["trials"], commuting=d["commuting"], scp=d["scp"],
                             interval=(d["ci95"][0], d["ci95"][1]), state_scp=d["state_scp"], causes=d["causes"],
                             sweep=d["sweep_scp"], contact_fraction=d.get("contact_fraction", float("nan")))
                 for d in summary["dofs"]]
    _plots(Path(directory), summary, estimates, summary["threshold"], summary["sweep"])
    return [Path(directory) / "scp.png", Path(directory) / "sweep.png"]


def write_reports(directory: Path, summary: dict[str, Any], estimates: Sequence[DofEstimate], threshold: float,
                  sweep: Sequence[float]) -> None:
    temporary = directory / "scp.json.tmp"
    temporary.write_text(json.dumps(summary, indent=1))
    os.replace(temporary, directory / "scp.json")
    _write_csv(directory / "scp.csv", estimates, sweep, summary.get("control"))
    _plots(directory, summary, estimates, threshold, sweep)
