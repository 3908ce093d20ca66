"""The statistics the studies' decision rules use, written once: the Wilson interval of a proportion, Holm's
step-down adjustment, exact sign and McNemar tests, the paired t test and its interval, the exact Wilcoxon
signed-rank test, TOST equivalence, percentile and cluster bootstraps, and Kendall's tau-b with a bootstrap
interval. Each is SciPy's where SciPy has it (tests/test_stats.py checks them against SciPy and statsmodels); what
is here is the conventions the studies share: None or nan where a statistic is undefined, 1.0 for a test with
nothing to test, fixed seeds."""

from __future__ import annotations

import math
from typing import Any, Callable, Sequence

import numpy as np
from scipy import stats as scipy_stats

from .errors import InvalidArgumentError

Z_95 = 1.959963984540054  # two-sided 95 % normal quantile

__all__ = ["Z_95", "wilson_interval", "holm", "sign_test", "mcnemar_exact", "t_interval", "paired_t_p",
           "wilcoxon_p", "tost_p", "percentile_interval", "cluster_bootstrap_weights", "kendall_tau",
           "bootstrap_tau", "bootstrap_tau_independent"]


def wilson_interval(successes: int, trials: int, z: float = Z_95) -> tuple[float, float]:
    """Wilson score interval for a binomial proportion; (0, 1) when there are no trials."""
    if trials < 0 or not 0 <= successes <= trials:
        raise InvalidArgumentError(f"wilson_interval: need 0 <= successes <= trials, got {successes}/{trials}")
    if trials == 0:
        return 0.0, 1.0
    p = successes / trials
    z2 = z * z
    centre = (p + z2 / (2 * trials)) / (1 + z2 / trials)
    half = z / (1 + z2 / trials) * math.sqrt(p * (1 - p) / trials + z2 / (4 * trials * trials))
    # At p = 0 or 1 the bound is exactly 0 or 1; rounding must not put the estimate outside its interval.
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == trials else min(1.0, centre + half)
    return min(low, p), max(high, p)


def holm(p_values: Sequence[float | None]) -> list[Any]:
    """Holm-Bonferroni adjusted p-values, in the input order; a None (a test that could not be made) stays None
    and does not count among the tests."""
    present = sorted((float(p), i) for i, p in enumerate(p_values) if p is not None)
    adjusted: list[Any] = [None] * len(p_values)
    running = 0.0
    for rank, (p, i) in enumerate(present):
        running = max(running, min(1.0, (len(present) - rank) * p))
        adjusted[i] = running
    return adjusted


def sign_test(positive: int, negative: int, alternative: str = "two-sided") -> float:
    """Exact sign test from the pairs that differ: `positive` of them one way, `negative` the other, against a
    fair coin ("greater": more positive than chance). 1.0 when no pair differs."""
    if positive < 0 or negative < 0:
        raise InvalidArgumentError(f"sign_test: counts must be >= 0, got {positive}, {negative}")
    if alternative not in ("two-sided", "greater", "less"):
        raise InvalidArgumentError(f"sign_test: alternative must be two-sided, greater or less, got {alternative!r}")
    if positive + negative == 0:
        return 1.0
    return float(scipy_stats.binomtest(positive, positive + negative, 0.5, alternative=alternative).pvalue)


def mcnemar_exact(first_right: np.ndarray, second_right: np.ndarray) -> dict[str, Any]:
    """Exact (binomial) McNemar test on paired booleans: only the pairs where one is true and the other false
    count; p two-sided, 1.0 when there are none."""
    first, second = np.asarray(first_right, dtype=bool), np.asarray(second_right, dtype=bool)
    if first.shape != second.shape:
        raise InvalidArgumentError(f"mcnemar_exact: expected paired arrays of one shape, got {first.shape} and "
                                   f"{second.shape}")
    only_first, only_second = int(np.sum(first & ~second)), int(np.sum(~first & second))
    return {"only_first_right": only_first, "only_second_right": only_second,
            "p": sign_test(only_first, only_second)}


def t_interval(values: np.ndarray, level: float = 0.95) -> list[float | None]:
    """The t interval of the mean of values ([None, None] for fewer than 2)."""
    values = np.asarray(values, dtype=np.float64)
    if values.size < 2:
        return [None, None]
    half = float(scipy_stats.t.ppf(0.5 + level / 2, values.size - 1) * values.std(ddof=1) / np.sqrt(values.size))
    return [float(values.mean()) - half, float(values.mean()) + half]


def paired_t_p(differences: np.ndarray) -> float | None:
    """Two-sided paired t test of the differences against 0; None for fewer than 2 or no variance."""
    differences = np.asarray(differences, dtype=np.float64)
    if differences.size < 2 or differences.std(ddof=1) == 0:
        return None
    return float(scipy_stats.ttest_1samp(differences, 0.0).pvalue)


def wilcoxon_p(differences: np.ndarray) -> float | None:
    """Two-sided Wilcoxon signed-rank test of the differences against 0, exact where no difference is 0 (SciPy's
    choice otherwise); None for fewer than 2 or all 0."""
    differences = np.asarray(differences, dtype=np.float64)
    if differences.size < 2 or not np.any(differences != 0):
        return None
    method = "exact" if np.all(differences != 0) else "auto"
    return float(scipy_stats.wilcoxon(differences, method=method).pvalue)


def tost_p(differences: np.ndarray, margin: float) -> float | None:
    """Two one-sided paired t tests against -margin and +margin: the larger p (equivalence when below alpha).
    None for fewer than 2; with no variance, 0 inside the margin and 1 outside."""
    differences = np.asarray(differences, dtype=np.float64)
    if differences.size < 2 or differences.std(ddof=1) == 0:
        return None if differences.size < 2 else float(abs(differences.mean()) >= margin)
    lower = scipy_stats.ttest_1samp(differences, -margin, alternative="greater").pvalue
    upper = scipy_stats.ttest_1samp(differences, margin, alternative="less").pvalue
    return float(max(lower, upper))


def percentile_interval(values: np.ndarray, level: float) -> tuple[tuple[float, float], int]:
    """The percentile interval of the resampled values that are defined (nan left out), and how many were."""
    values = np.asarray(values, dtype=np.float64)
    values = values[~np.isnan(values)]
    if values.size == 0:
        return (math.nan, math.nan), 0
    tail = (1.0 - level) / 2.0
    low, high = np.quantile(values, [tail, 1.0 - tail])
    return (float(low), float(high)), int(values.size)


def cluster_bootstrap_weights(clusters: int, seed: int, resamples: int) -> np.ndarray:
    """(resamples, clusters): how often each cluster is drawn in each cluster-bootstrap resample (clusters drawn
    with replacement; a statistic keeps every member of a drawn cluster). The same seed gives the same resamples,
    so every statistic computed on them is paired."""
    if clusters < 1 or resamples < 1:
        raise InvalidArgumentError(f"cluster_bootstrap_weights: need clusters and resamples >= 1, got {clusters}, "
                                   f"{resamples}")
    draws = np.random.default_rng(seed).integers(0, clusters, (resamples, clusters))
    return np.stack([np.bincount(row, minlength=clusters) for row in draws])


def kendall_tau(first: Sequence[float], second: Sequence[float]) -> float:
    """Kendall's tau-b (ties in either ranking handled; scipy.stats.kendalltau); nan when one ranking is all
    ties."""
    if len(first) != len(second):
        raise InvalidArgumentError(f"kendall_tau: rankings differ in length ({len(first)} vs {len(second)})")
    first_array, second_array = np.asarray(first, dtype=float), np.asarray(second, dtype=float)
    if len(first_array) < 2 or np.all(first_array == first_array[0]) or np.all(second_array == second_array[0]):
        return math.nan
    return float(scipy_stats.kendalltau(first_array, second_array, variant="b").statistic)


def _check_resampling(name: str, resamples: int, level: float) -> None:
    if resamples < 1 or not 0 < level < 1:
        raise InvalidArgumentError(f"{name}: need resamples >= 1 and 0 < level < 1, got {resamples}, {level}")


def bootstrap_tau(first: np.ndarray, second: np.ndarray, *, resamples: int = 2000, seed: int = 0,
                  level: float = 0.95) -> tuple[float, tuple[float, float], int]:
    """Kendall's tau-b between the column means of two (trials, dofs) arrays, with a percentile bootstrap
    interval over trials (rows resampled with replacement, both arrays alike). Returns (tau, (low, high), the
    number of resamples whose tau was defined); the interval is (nan, nan) when none was."""
    first, second = np.asarray(first, dtype=np.float64), np.asarray(second, dtype=np.float64)
    if first.shape != second.shape or first.ndim != 2 or first.shape[0] < 1:
        raise InvalidArgumentError(f"bootstrap_tau: expected two (trials, dofs) arrays of one shape, got "
                                   f"{first.shape} and {second.shape}")
    _check_resampling("bootstrap_tau", resamples, level)
    statistic: Callable[[np.ndarray], float] = lambda rows: kendall_tau(first[rows].mean(axis=0),
                                                                        second[rows].mean(axis=0))
    trials = first.shape[0]
    tau = statistic(np.arange(trials))
    rng = np.random.default_rng(seed)
    values = np.array([statistic(rng.integers(0, trials, trials)) for _ in range(resamples)])
    return tau, *percentile_interval(values, level)


def bootstrap_tau_independent(first: np.ndarray, second: np.ndarray, *, resamples: int = 2000, seed: int = 0,
                              level: float = 0.95) -> tuple[float, tuple[float, float], int]:
    """As bootstrap_tau, for two runs sampled independently: (trials_1, dofs) and (trials_2, dofs) arrays of the
    same DOFs, each run's trials resampled on their own."""
    first, second = np.asarray(first, dtype=np.float64), np.asarray(second, dtype=np.float64)
    if first.ndim != 2 or second.ndim != 2 or first.shape[1] != second.shape[1] or min(len(first), len(second)) < 1:
        raise InvalidArgumentError(f"bootstrap_tau_independent: expected (trials, dofs) arrays over the same DOFs, "
                                   f"got {first.shape} and {second.shape}")
    _check_resampling("bootstrap_tau_independent", resamples, level)
    tau = kendall_tau(first.mean(axis=0), second.mean(axis=0))
    rng = np.random.default_rng(seed)
    values = np.array([kendall_tau(first[rng.integers(0, len(first), len(first))].mean(axis=0),
                                   second[rng.integers(0, len(second), len(second))].mean(axis=0))
                       for _ in range(resamples)])
    return tau, *percentile_interval(values, level)
