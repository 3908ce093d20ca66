"""Scoring against the scene's ground truth (its categories): per object the truth, what physics says the robot
did to it, and precision, recall and F1 for "movable" and "immovable" with percentile-bootstrap 95 % intervals
over objects. Only this module reads the truth, the contacts and the object poses."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Iterable, Sequence

import numpy as np

from ..engine.model import Model
from .classify import Prediction
from .rollouts import TrialRecord

BOOTSTRAP_RESAMPLES = 2000
# The truth of a movable object the robot touched and never moved (too heavy or too well held for this arm):
# its own case, left out of the two classes' scores and reported beside them.
NOT_MOVED = "movable, not moved"
SCORED_CLASSES = ("movable", "immovable")
FLOOR = "floor, not scored"


@dataclass
class ObjectTruth:
    body: int
    name: str
    category: str
    truth: str                 # "movable", "immovable", NOT_MOVED or FLOOR
    mass: float | None         # kg, movable objects only
    touched_experiments: int   # experiments in which the robot touched it (contact log)
    moved_experiments: int     # experiments in which it ended >= 1 cm or 5 degrees from its start pose


def object_truths(model: Model, trials: Iterable[TrialRecord]) -> dict[int, ObjectTruth]:
    """Every scene element with its truth; the floor's is FLOOR (the ground everything stands on is not an
    object, and is left out of the scores)."""
    touched: dict[int, int] = {}
    moved: dict[int, int] = {}
    for trial in trials:
        for experiment in trial.experiments:
            if "touched" not in experiment:
                raise ValueError("scoring data was withheld from these trials")
            for body in experiment["touched"]:
                touched[body] = touched.get(body, 0) + 1
            for body in experiment["moved"]:
                moved[body] = moved.get(body, 0) + 1
    truths = {}
    for body in range(model.robot_link_count + 1, model.body_count + 1):
        category = model.body_categories[body]
        movable = model.body_kinds[body] == "movable"
        t, m = touched.get(body, 0), moved.get(body, 0)
        truth = FLOOR if category == "floor" else ("movable" if m or not t else NOT_MOVED) if movable else "immovable"
        truths[body] = ObjectTruth(body, model.body_names[body], category, truth,
                                   model.body_masses[body] if movable else None, t, m)
    return truths


def precision_recall_f1(truth: np.ndarray, predicted: np.ndarray, label: str) -> tuple[float, float, float]:
    true_positive = float(np.sum((truth == label) & (predicted == label)))
    claimed, actual = float(np.sum(predicted == label)), float(np.sum(truth == label))
    precision = true_positive / claimed if claimed else math.nan
    recall = true_positive / actual if actual else math.nan
    f1 = 2 * true_positive / (claimed + actual) if claimed + actual else math.nan
    return precision, recall, f1


def _finite(value: float) -> float | None:
    return None if math.isnan(value) else round(float(value), 6)


def class_scores(truth: Sequence[str], predicted: Sequence[str], seed: int = 0) -> dict[str, Any]:
    """Precision, recall and F1 of each scored class, with 95 % percentile-bootstrap intervals (objects
    resampled with replacement; resamples where a value is undefined are left out of its interval)."""
    truth_array, predicted_array = np.asarray(truth, dtype=object), np.asarray(predicted, dtype=object)
    rng = np.random.default_rng(seed)
    samples = [rng.integers(0, len(truth_array), len(truth_array)) for _ in range(BOOTSTRAP_RESAMPLES)] \
        if len(truth_array) else []
    scores: dict[str, Any] = {"objects": len(truth_array)}
    for label in SCORED_CLASSES:
        point = precision_recall_f1(truth_array, predicted_array, label)
        resampled = np.array([precision_recall_f1(truth_array[s], predicted_array[s], label) for s in samples]) \
            if samples else np.empty((0, 3))
        entry: dict[str, Any] = {"support": int(np.sum(truth_array == label)),
                                 "predicted": int(np.sum(predicted_array == label))}
        for column, metric in enumerate(("precision", "recall", "f1")):
            values = resampled[:, column] if len(resampled) else np.empty(0)
            values = values[~np.isnan(values)]
            entry[metric] = _finite(point[column])
            entry[f"{metric}_ci95"] = [_finite(float(np.percentile(values, 2.5))),
                                       _finite(float(np.percentile(values, 97.5)))] if values.size else [None, None]
        scores[label] = entry
    return scores


def confusion(truth: Sequence[str], predicted: Sequence[str]) -> dict[str, dict[str, int]]:
    rows = ("movable", NOT_MOVED, "immovable")
    return {t: {p: int(sum(1 for a, b in zip(truth, predicted) if a == t and b == p))
                for p in ("movable", "immovable", "unknown")} for t in rows}


def score(truths: dict[int, ObjectTruth], predictions: dict[int, Prediction], seen: set[int]) -> dict[str, Any]:
    """Scores on the objects the robot touched and on all objects seen; not-moved movable objects apart."""
    out: dict[str, Any] = {}
    for subset, members in (("touched", [b for b, t in truths.items() if t.touched_experiments]),
                            ("seen", [b for b in truths if b in seen])):
        scored = [b for b in members if truths[b].truth in SCORED_CLASSES]
        truth = [truths[b].truth for b in scored]
        predicted = [predictions[b].predicted if b in predictions else "unknown" for b in scored]
        out[subset] = class_scores(truth, predicted)
        all_truth = [truths[b].truth for b in members]
        all_predicted = [predictions[b].predicted if b in predictions else "unknown" for b in members]
        out[subset]["confusion"] = confusion(all_truth, all_predicted)
        out[subset]["not_moved"] = {truths[b].name: predictions[b].predicted if b in predictions else "unknown"
                                    for b in members if truths[b].truth == NOT_MOVED}
    return out
