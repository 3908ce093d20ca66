"""The replication's figure: per condition, each method's movable F1 and movable / immovable precision with their
95 % cluster-bootstrap intervals (studies/objects/results/replication.json -> replication.png).

  python studies/objects/plot_objects_replication.py [studies/objects/results]
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METHODS = {"sc": ("SC", "#1b7837"), "baseline": ("single-sequence", "#b2182b"),
           "interaction": ("interaction", "#2166ac")}
PANELS = (("movable_f1", "movable F1"), ("movable_precision", "movable precision"),
          ("immovable_precision", "immovable precision"))


def main() -> int:
    directory = Path(sys.argv[1] if len(sys.argv) > 1 else "studies/objects/results")
    summary = json.loads((directory / "replication.json").read_text())
    conditions = list(summary["conditions"])
    figure, axes = plt.subplots(1, len(PANELS), figsize=(4.2 * len(PANELS), 3.6), sharey=True)
    for axis, (metric, title) in zip(axes, PANELS):
        for k, (method, (label, colour)) in enumerate(METHODS.items()):
            xs, ys, errors = [], [], [[], []]
            for c, condition in enumerate(conditions):
                entry = summary["conditions"][condition]["methods"][method][metric]
                low, high = entry["ci95"]
                if entry["value"] != entry["value"] or low is None:  # undefined (no calls)
                    continue
                xs.append(c + (k - 1) * 0.22)
                ys.append(entry["value"])
                errors[0].append(entry["value"] - low)
                errors[1].append(high - entry["value"])
            axis.errorbar(xs, ys, yerr=errors, fmt="o", color=colour, label=label, capsize=2, markersize=4)
        axis.set_xticks(range(len(conditions)), [c.replace("_", "\n", 1) for c in conditions], fontsize=7)
        axis.set_title(title, fontsize=9)
        axis.set_ylim(0, 1.05)
        axis.grid(axis="y", alpha=0.3)
    axes[0].legend(fontsize=7, loc="lower left")
    scenes = summary["scenes"]
    figure.suptitle(f"Object discovery, Fetch, {scenes} scenes x {summary['parameters']['trials']} trials "
                    "(touched objects; 95 % cluster bootstrap)", fontsize=9)
    figure.tight_layout()
    figure.savefig(directory / "replication.png", dpi=110)
    print(f"wrote {directory / 'replication.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
