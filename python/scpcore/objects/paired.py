"""Two discovery methods scored on the same objects: the paired difference in movable F1 with a cluster bootstrap
over scene seeds (objects of one scene are not independent: they share its layout and its trials), and McNemar's
exact test on per-object correctness. Truth and predictions come in as labels; nothing here reads the engine."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from ..errors import InvalidArgumentError
from ..stats import cluster_bootstrap_weights, mcnemar_exact, percentile_interval
from .scoring import SCORED_CLASSES

BOOTSTRAP_RESAMPLES = 4000


@dataclass(frozen=True)
class PairedObject:
    """One object of one scene as both methods called it ("unknown" where a method made no call)."""
    cluster: str      # the scene seed (and layout) it belongs to
    truth: str        # "movable" or "immovable"
    first: str        # method A's prediction
    second: str       # method B's prediction


def _check(objects: Sequence[PairedObject], resamples: int) -> None:
    if not objects:
        raise InvalidArgumentError("paired comparison: no objects to compare")
    bad = [o for o in objects if o.truth not in SCORED_CLASSES]
    if bad:
        raise InvalidArgumentError(f"paired comparison: truth must be one of {', '.join(SCORED_CLASSES)}, got "
                                   f"{bad[0].truth!r} (cluster {bad[0].cluster})")
    if resamples < 100:
        raise InvalidArgumentError(f"resamples: expected at least 100, got {resamples}")


def _cluster_index(objects: Sequence[PairedObject]) -> np.ndarray:
    names = sorted({o.cluster for o in objects})
    position = {c: i for i, c in enumerate(names)}
    return np.array([position[o.cluster] for o in objects])


def cluster_weights(objects: Sequence[PairedObject], seed: int, resamples: int) -> np.ndarray:
    """(resamples, clusters): how often each cluster is drawn in each cluster-bootstrap resample (clusters drawn
    with replacement, every object of a drawn cluster kept). The same seed gives the same resamples, so every
    statistic computed on them is paired."""
    return cluster_bootstrap_weights(int(_cluster_index(objects).max()) + 1, seed, resamples)


def _class_counts(objects: Sequence[PairedObject], method: str, label: str) -> np.ndarray:
    """(3, clusters): per cluster, the objects of the class called right, the calls of it, and its members."""
    clusters = _cluster_index(objects)
    truth = np.array([o.truth == label for o in objects])
    called = np.array([getattr(o, method) == label for o in objects])
    size = int(clusters.max()) + 1
    return np.stack([np.bincount(clusters, weights=w.astype(float), minlength=size)
                     for w in (truth & called, called, truth)])


def _metric(counts: np.ndarray, metric: str) -> np.ndarray:
    """Precision, recall or F1 from summed (right, called, members) counts (the scores' definitions; nan where
    a denominator is 0). counts: (3, ...)."""
    right, called, members = counts
    numerator, denominator = {"precision": (right, called), "recall": (right, members),
                              "f1": (2 * right, called + members)}[metric]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(denominator > 0, numerator / np.where(denominator > 0, denominator, 1), np.nan)


def _interval(values: np.ndarray) -> list[float | None]:
    """The 95 % percentile interval of the defined values, None where none is."""
    (low, high), defined = percentile_interval(np.asarray(values, float), 0.95)
    return [low, high] if defined else [None, None]


def _pooled_and_resampled(objects: Sequence[PairedObject], method: str, label: str, metric: str,
                          weights: np.ndarray) -> tuple[float, np.ndarray]:
    counts = _class_counts(objects, method, label)
    return float(_metric(counts.sum(axis=1), metric)), _metric(counts @ weights.T, metric)


def class_metric(objects: Sequence[PairedObject], method: str, label: str, metric: str, seed: int = 0,
                 resamples: int = BOOTSTRAP_RESAMPLES) -> dict[str, Any]:
    """Precision, recall or F1 of one method's ("first" or "second") calls of one class, pooled over the objects,
    with its 95 % cluster-bootstrap interval."""
    _check(objects, resamples)
    value, samples = _pooled_and_resampled(objects, method, label, metric, cluster_weights(objects, seed, resamples))
    return {"value": value, "ci95": _interval(samples),
            "resamples_undefined": int(np.isnan(samples).sum())}


def paired_metric_difference(objects: Sequence[PairedObject], label: str, metric: str, seed: int = 0,
                             resamples: int = BOOTSTRAP_RESAMPLES) -> dict[str, Any]:
    """first minus second in precision, recall or F1 of one class, on the same objects, with the 95 % cluster-
    bootstrap interval of the difference (the pairs may be two methods, or one method under two conditions)."""
    _check(objects, resamples)
    weights = cluster_weights(objects, seed, resamples)
    first, first_samples = _pooled_and_resampled(objects, "first", label, metric, weights)
    second, second_samples = _pooled_and_resampled(objects, "second", label, metric, weights)
    samples = first_samples - second_samples
    return {"value": first - second, "ci95": _interval(samples),
            "resamples_undefined": int(np.isnan(samples).sum())}


def paired_comparison(objects: Sequence[PairedObject], seed: int = 0,
                      resamples: int = BOOTSTRAP_RESAMPLES) -> dict[str, Any]:
    """Movable F1 of each method, their difference (first minus second) with a 95 % percentile cluster-bootstrap
    interval (clusters drawn with replacement, every object of a drawn cluster kept, F1 pooled), and McNemar's
    exact test. Resamples where either F1 is undefined are left out of the interval and counted; an undefined
    point F1 (no movable call and no movable object) is None, as an undefined interval is."""
    _check(objects, resamples)
    truth = np.array([o.truth for o in objects], dtype=object)
    first = np.array([o.first for o in objects], dtype=object)
    second = np.array([o.second for o in objects], dtype=object)
    weights = cluster_weights(objects, seed, resamples)
    point_first, firsts = _pooled_and_resampled(objects, "first", "movable", "f1", weights)
    point_second, seconds = _pooled_and_resampled(objects, "second", "movable", "f1", weights)
    differences = firsts - seconds
    defined = lambda value: None if np.isnan(value) else value  # noqa: E731
    return {"objects": len(objects), "clusters": weights.shape[1],
            "f1_first": defined(point_first), "f1_first_ci95": _interval(firsts),
            "f1_second": defined(point_second), "f1_second_ci95": _interval(seconds),
            "f1_difference": defined(point_first - point_second), "f1_difference_ci95": _interval(differences),
            "resamples": resamples, "resamples_undefined": int(np.isnan(differences).sum()),
            "mcnemar": mcnemar_exact(first == truth, second == truth)}


def paired_objects(records: Sequence[dict[str, Any]], cluster: str | None, subset: str = "touched", *,
                   first: str = "sc", second: str = "baseline") -> list[PairedObject]:
    """The scored objects of one discovery (its `objects()` records, or objects.json's "objects") as two of its
    methods called them: those the arm touched ("touched") or every one seen ("seen"), truth movable or immovable
    (a movable object the arm never moved and the floor are left out, as the scores leave them out). cluster: the
    scene they all belong to, or None for each object its own cluster (a bootstrap over the objects of one
    scene)."""
    if subset not in ("touched", "seen"):
        raise InvalidArgumentError(f"subset: expected 'touched' or 'seen', got {subset!r}")
    for name, method in (("first", first), ("second", second)):
        if not records or method not in records[0]:
            raise InvalidArgumentError(f"{name}: the records hold no method {method!r}")
    return [PairedObject(cluster if cluster is not None else f"object {r['segment_id']}", r["truth"],
                         r[first]["predicted"], r[second]["predicted"]) for r in records
            if r.get("truth") in SCORED_CLASSES and r[subset]]


def interval_excludes_zero(comparison: dict[str, Any]) -> bool:
    """The pre-registered decision rule: the paired F1 difference's interval lies wholly on one side of 0."""
    low, high = comparison["f1_difference_ci95"]
    return low is not None and (low > 0.0 or high < 0.0)
