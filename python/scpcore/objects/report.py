"""Outputs of a discovery run: objects.json (everything), objects.csv (one row per object), objects.png (start
views with each object outlined in its predicted class's colour, and the two confusion matrices) and the printed
summary."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from ..engine.starts import sample_trial_starts
from ..runs import page
from ..runs.files import stored_settings, write_json
from .classify import METHODS
from .paired import paired_comparison, paired_objects
from .scoring import NOT_MOVED

if TYPE_CHECKING:
    from .result import Discovery
    from .rollouts import DiscoveryRollouts

CLASS_COLOURS = {"movable": (0.1, 0.75, 0.2), "immovable": (0.85, 0.15, 0.1), "unknown": (0.95, 0.85, 0.1)}
METHOD_NAMES = {"sc": "SC method", "baseline": "single-sequence baseline",
                "interaction": "interaction baseline"}


def start_views(rollouts: "DiscoveryRollouts", seed: int, trials: Sequence[int]) -> list[tuple[np.ndarray, np.ndarray]]:
    """The camera's RGB and segment ids at the start states of the given trials."""
    if not trials:
        return []
    states = sample_trial_starts(rollouts.pool, rollouts.sampler, seed, trials)
    return [(sensed.rgb, sensed.ids) for sensed in (rollouts.start_view(state)[0] for state in states)]


def _outlined(rgb: np.ndarray, ids: np.ndarray, predicted: dict[int, str]) -> np.ndarray:
    image = rgb.astype(float) / 255.0
    edge = np.zeros(ids.shape, bool)
    edge[:-1] |= ids[:-1] != ids[1:]
    edge[1:] |= ids[1:] != ids[:-1]
    edge[:, :-1] |= ids[:, :-1] != ids[:, 1:]
    edge[:, 1:] |= ids[:, 1:] != ids[:, :-1]
    for segment, label in predicted.items():
        image[edge & (ids == segment)] = CLASS_COLOURS[label]
    return image


def write_png(path: Path, discovery: "Discovery", views: list[tuple[np.ndarray, np.ndarray]]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    predicted = {s: p.predicted for s, p in discovery.predictions["sc"].items()}
    columns = max(len(views), len(METHODS))
    figure, axes = plt.subplots(2, columns, figsize=(3.2 * columns, 6.6), squeeze=False)
    for k in range(columns):
        axis = axes[0][k]
        axis.axis("off")
        if k < len(views):
            axis.imshow(_outlined(views[k][0], views[k][1], predicted), interpolation="nearest")
            axis.set_title(f"start of trial {k} (SC classes)", fontsize=8)
    for k in range(columns):
        axes[1][k].axis("off")
    rows = ("movable", NOT_MOVED, "immovable")
    for k, method in enumerate(METHODS):
        axis = axes[1][k]
        if discovery.scores is None:
            continue
        matrix = discovery.scores[method]["touched"]["confusion"]
        table = np.array([[matrix[r][c] for c in ("movable", "immovable", "unknown")] for r in rows])
        axis.axis("on")
        axis.imshow(table, cmap="Blues")
        for (i, j), value in np.ndenumerate(table):
            axis.text(j, i, str(value), ha="center", va="center", fontsize=10)
        axis.set_xticks(range(3), ["movable", "immovable", "unknown"], fontsize=7)
        axis.set_yticks(range(3), [r.replace(", ", ",\n") for r in rows], fontsize=7)
        axis.set_xlabel("predicted", fontsize=8)
        axis.set_ylabel("truth (touched objects)", fontsize=8)
        axis.set_title(METHOD_NAMES[method], fontsize=9)
    handles = [matplotlib.patches.Patch(color=c, label=l) for l, c in CLASS_COLOURS.items()]
    figure.legend(handles=handles, loc="upper right", fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


CSV_FIELDS = ["segment_id", "name", "category", "truth", "mass_kg", "touched", "touched_experiments",
              "moved_experiments", "seen"] + [f"{m}_{f}" for m in METHODS
                                                for f in ("predicted", "score", "evidence_experiments")]


def write_csv(path: Path, objects: list[dict[str, Any]]) -> None:
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=CSV_FIELDS)
        writer.writeheader()
        for record in objects:
            row = {k: record.get(k) for k in CSV_FIELDS if k in record}
            for method in METHODS:
                for key in ("predicted", "score", "evidence_experiments"):
                    row[f"{method}_{key}"] = record[method][key]
            writer.writerow(row)


def _interval(entry: dict[str, Any], metric: str) -> str:
    value, (low, high) = entry[metric], entry[f"{metric}_ci95"]
    if value is None:
        return f"{'-':>5} {'':>13}"
    bounds = f"[{low:.2f}, {high:.2f}]" if low is not None else "[-, -]"
    return f"{value:>5.2f} {bounds:>13}"


def format_summary(summary: dict[str, Any]) -> str:
    lines = []
    for subset, title in (("touched", "objects the robot touched (contact log)"), ("seen", "all objects seen")):
        lines.append(f"On {title}:")
        lines.append(f"  {'method':<26} {'class':<10} {'n':>3} {'pred':>4}  {'precision (95% CI)':>19}  "
                     f"{'recall (95% CI)':>19}  {'F1 (95% CI)':>19}")
        for method in METHODS:
            scores = summary["scores"][method][subset]
            for label in ("movable", "immovable"):
                entry = scores[label]
                lines.append(f"  {METHOD_NAMES[method]:<26} {label:<10} {entry['support']:>3} {entry['predicted']:>4}  "
                             f"{_interval(entry, 'precision'):>19}  {_interval(entry, 'recall'):>19}  "
                             f"{_interval(entry, 'f1'):>19}")
        for comparison in summary.get("comparisons", {}).get(subset, []):
            lines.append("  " + format_comparison(comparison))
        not_moved = summary["scores"]["sc"][subset]["not_moved"]
        if not_moved:
            calls = {m: summary["scores"][m][subset]["not_moved"] for m in METHODS}
            listed = ", ".join(f"{name} (" + ", ".join(f"{m} {calls[m][name]}" for m in METHODS) + ")"
                               for name in not_moved)
            lines.append(f"  movable in the file, touched and never moved (left out above): {listed}")
    return "\n".join(lines)


def comparisons(objects: list[dict[str, Any]]) -> dict[str, list[dict[str, Any]]]:
    """SC against each baseline on the same objects, per subset: movable F1 of both, their difference with a 95 %
    percentile bootstrap over objects, and McNemar's exact test on per-object correctness (objects.paired; the
    replication does the same over scenes)."""
    found: dict[str, list[dict[str, Any]]] = {}
    for subset in ("touched", "seen"):
        found[subset] = []
        for baseline in (m for m in METHODS if m != "sc"):
            paired = paired_objects(objects, None, subset, first="sc", second=baseline)
            if paired:
                found[subset].append({"first": "sc", "second": baseline, **paired_comparison(paired)})
    return found


def format_comparison(c: dict[str, Any]) -> str:
    def ci(values: list[float | None]) -> str:
        return "[-, -]" if values[0] is None else f"[{values[0]:+.2f}, {values[1]:+.2f}]"

    def value(v: float | None, sign: str = "") -> str:
        return "-" if v is None else f"{v:{sign}.2f}"

    m = c["mcnemar"]
    return (f"SC against the {METHOD_NAMES[c['second']]} on the same {c['objects']} objects: movable F1 "
            f"{value(c['f1_first'])} vs {value(c['f1_second'])}, difference {value(c['f1_difference'], '+')} "
            f"{ci(c['f1_difference_ci95'])} (bootstrap over objects); McNemar {m['only_first_right']} only SC right, "
            f"{m['only_second_right']} only the baseline, p = {m['p']:.2g}")


def write_outputs(directory: Path, discovery: "Discovery", views: list[tuple[np.ndarray, np.ndarray]],
                  header: dict[str, Any]) -> dict[str, Any]:
    objects = discovery.objects()
    summary = {**header, "trials": len(discovery.trials),
               "experiments": sum(len(t.experiments) for t in discovery.trials),
               "scores": discovery.scores, "objects": objects, "comparisons": comparisons(objects),
               "definitions": {
                   "movable": "some experiment showed the segment moving (outside the robot's own pixels)",
                   "immovable": "no experiment showed it moving, and some showed the arm held back against it",
                   "unknown": "seen, but no experiment gave evidence about it",
                   "score": "movable evidence / all evidence",
                   "truth": "the scene's categories: 'object' is movable, the rest static; 'movable, not moved': "
                            "touched and never moved 1 cm or 5 degrees, left out of both classes' scores, as is the floor",
                   "touched": "the robot touched it in some experiment (contact log, support left out)",
                   "intervals": "95 % percentile bootstrap over objects, 2000 resamples",
                   "comparisons": "SC minus each baseline on the same objects: movable F1 difference with a 95 % "
                                  "percentile bootstrap over objects (4000 resamples, seed 0), exact McNemar on "
                                  "per-object correctness",
                   "methods": {
                       "sc": "the two end views of an SC-experiment compared with each other",
                       "baseline": "each branch's end view against the start view, and the acting joint against "
                                   "its commanded motion",
                       "interaction": "each branch's views before and after every action compared, and the acting "
                                      "drive's effort saturation during an action where nothing changed"}}}
    write_json(directory / "objects.json", summary)
    write_csv(directory / "objects.csv", objects)
    write_png(directory / "objects.png", discovery, views)
    p = stored_settings(summary.get("parameters", {}))
    page.write_page(directory, f"Object discovery: {Path(str(p.get('robot', 'robot'))).stem} in "
                               f"{Path(str(p.get('scene', 'scene'))).stem}, {summary['trials']} trials",
                    [("Result", page.preformatted(format_summary(summary))),
                     ("Figure", page.figure("objects.png", "start views with each segment's call outlined")),
                     ("Provenance", page.provenance(summary))])
    return summary
