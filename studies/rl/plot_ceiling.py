"""The figure beside a ceiling reading of studies/rl/rl_ceiling.py --out FILE.json: each episode's final distance
from its goal against its start distance, the success radius drawn (fixed starts: one colour a start), titled
with the rate, its Wilson interval and what made it.

    python studies/rl/plot_ceiling.py FILE.json [FILE.json ...]   # writes FILE.png beside each"""

from __future__ import annotations

import json
import sys
from pathlib import Path

SUCCESS_RADIUS_M = 0.05  # the push tasks' (RlParameters' task sizing)


def plot(path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    record = json.loads(path.read_text())
    start = np.asarray(record["start_distance_m"])
    final = np.asarray(record["final_distance_m"])
    figure, axes = plt.subplots(figsize=(6.4, 4.4))
    seeds = record.get("start_bank_seeds")
    if record.get("fixed_start") and seeds:
        per = len(start) // len(seeds)
        for k, seed in enumerate(seeds):
            rows = slice(k * per, (k + 1) * per)
            axes.scatter(start[rows], final[rows], s=10, alpha=0.7,
                         label=f"start {seed}: {record['rate_per_start'][str(seed)]:.2f}")
        axes.legend(fontsize=7, ncol=2)
    else:
        axes.scatter(start, final, s=12, alpha=0.7)
    axes.axhline(SUCCESS_RADIUS_M, color="k", linestyle="--", linewidth=0.8)
    axes.set_yscale("log")
    axes.set_xlabel("start distance, object to goal (m)")
    axes.set_ylabel("final distance (m, log)")
    software = record.get("software")
    # Readings before 0.15 recorded only the version, no software block.
    made = (f"scpcore {software['scpcore']} at {software.get('scpcore_commit', '?')[:7]} "
            f"({software.get('scpcore_tree', '?')}), {software.get('cpu', '?')}" if software else
            f"scpcore {record.get('scpcore', '?')} (commit, tree and CPU not recorded)")
    low, high = record["wilson95"]
    axes.set_title(f"{record['task']} ceiling: {record['rate']:.2f} [{low:.2f}, {high:.2f}] of {len(start)}\n"
                   f"{made}, solver {record['solver']}", fontsize=8)
    figure.tight_layout()
    out = path.with_suffix(".png")
    figure.savefig(out, dpi=110)
    plt.close(figure)
    return out


def main() -> int:
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    for name in sys.argv[1:]:
        print(plot(Path(name)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
