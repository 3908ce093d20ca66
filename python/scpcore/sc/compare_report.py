"""Outputs of scp-bench compare: compare.json, compare.csv, compare.png and the printed table."""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path

from ..runs import page
from .compare import Comparison
from .names import short_name


def _dof_groups(comparison: Comparison) -> list[tuple[list[str], list[int]]]:
    """Runs grouped by their DOF list (one group per robot, usually): (dofs, run indices)."""
    groups: list[tuple[list[str], list[int]]] = []
    for index, run in enumerate(comparison.runs):
        for dofs, members in groups:
            if dofs == run.dofs:
                members.append(index)
                break
        else:
            groups.append((run.dofs, [index]))
    return groups


def format_comparison(comparison: Comparison) -> str:
    lines = ["SCP per DOF (each run at its own threshold: 0.05 x its calibration scale unless set)"]
    for dofs, members in _dof_groups(comparison):
        labels = [comparison.runs[i].label for i in members]
        width = max(14, *(len(label) for label in labels))
        lines.append("")
        lines.append(f"{'DOF':<20}" + "".join(f"{label:>{width + 2}}" for label in labels))
        for d, dof in enumerate(dofs):
            lines.append(f"{short_name(dof):<20}" +
                         "".join(f"{comparison.runs[i].scp[d]:>{width + 2}.3f}" for i in members))
    lines.append("")
    lines.append("rank agreement (Kendall tau-b over the shared DOFs, 95 % bootstrap interval over each run's trials)")
    for agreement in comparison.agreements:
        if agreement.tau is None:
            why = "no shared DOFs" if not agreement.shared_dofs else f"{len(agreement.shared_dofs)} shared DOFs"
            lines.append(f"  {agreement.first} vs {agreement.second}: - ({why})")
        else:
            low, high = agreement.ci95
            interval = f" [{low:+.2f}, {high:+.2f}]" if low is not None and high is not None else ""
            lines.append(f"  {agreement.first} vs {agreement.second}: tau = {agreement.tau:+.3f}{interval} over "
                         f"{len(agreement.shared_dofs)} DOFs")
    return "\n".join(lines)


def _write_csv(path: Path, comparison: Comparison) -> None:
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["run", "dof", "scp", "threshold", "weights"])
        for run in comparison.runs:
            for dof, scp in zip(run.dofs, run.scp):
                writer.writerow([run.label, dof, f"{scp:.6f}", f"{run.threshold:.6g}", run.weights])


def _plot(path: Path, comparison: Comparison) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    groups = _dof_groups(comparison)
    widths = [max(4.0, 0.55 * len(dofs) + 1.5) for dofs, _ in groups] + [4.5]
    figure, axes = plt.subplots(1, len(groups) + 1, figsize=(sum(widths), 4.4),
                                gridspec_kw={"width_ratios": widths})
    for (dofs, members), ax in zip(groups, axes):
        bar = 0.8 / len(members)
        for k, index in enumerate(members):
            run = comparison.runs[index]
            ax.bar(np.arange(len(dofs)) + (k - (len(members) - 1) / 2) * bar, run.scp, bar, label=run.label)
        ax.set_xticks(range(len(dofs)), [short_name(d) for d in dofs], rotation=45, ha="right", fontsize=8)
        ax.set_ylim(0, 1.05)
        ax.set_ylabel("SCP")
        ax.legend(fontsize=7, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=len(members), frameon=False)
    labels = [run.label for run in comparison.runs]
    matrix = np.full((len(labels), len(labels)), np.nan)
    for agreement in comparison.agreements:
        i, j = labels.index(agreement.first), labels.index(agreement.second)
        if agreement.tau is not None:
            matrix[i, j] = matrix[j, i] = agreement.tau
    np.fill_diagonal(matrix, 1.0)
    ax = axes[-1]
    colours = plt.get_cmap("RdBu")
    image = ax.imshow(matrix, vmin=-1, vmax=1, cmap=colours)
    for i in range(len(labels)):
        for j in range(len(labels)):
            value = matrix[i, j]
            # Dark cells (tau near +-1) get white labels, light ones black, by the cell colour's luminance.
            red, green, blue, _ = colours(0.5 if np.isnan(value) else (value + 1) / 2)
            dark = 0.2126 * red + 0.7152 * green + 0.0722 * blue < 0.5
            ax.text(j, i, "-" if np.isnan(value) else f"{value:.2f}", ha="center", va="center", fontsize=8,
                    color="white" if dark else "black")
    ax.set_xticks(range(len(labels)), labels, rotation=45, ha="right", fontsize=7)
    ax.set_yticks(range(len(labels)), labels, fontsize=7)
    ax.set_title("Kendall tau-b of the SCP ranks", fontsize=9)
    figure.colorbar(image, ax=ax, fraction=0.046)
    figure.suptitle("SCP per DOF across robots, scenes and object placements", fontsize=10)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def write_comparison(directory: Path, comparison: Comparison) -> None:
    directory.mkdir(parents=True, exist_ok=True)
    temporary = directory / "compare.json.tmp"
    temporary.write_text(json.dumps(comparison.to_json(), indent=1))
    os.replace(temporary, directory / "compare.json")
    _write_csv(directory / "compare.csv", comparison)
    _plot(directory / "compare.png", comparison)
    page.write_page(directory, f"SCP across {len(comparison.runs)} runs",
                    [("Result", page.preformatted(format_comparison(comparison))),
                     ("Figure", page.figure("compare.png", "SCP per DOF per run, and the rank agreement of each pair")),
                     ("Runs", "".join(f'<p><a href="{page.escape(Path(run.directory).name)}/index.html">'
                                      f"{page.escape(run.label)}</a></p>" for run in comparison.runs))])
