"""scpcore.stats against SciPy's and statsmodels' own functions where they have the same one, and against the
definitions by hand where they do not."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy import stats as scipy_stats

import scpcore
from scpcore import stats

statsmodels = pytest.importorskip("statsmodels")
from statsmodels.stats.contingency_tables import mcnemar as statsmodels_mcnemar  # noqa: E402
from statsmodels.stats.multitest import multipletests  # noqa: E402
from statsmodels.stats.proportion import proportion_confint  # noqa: E402
from statsmodels.stats.weightstats import ttost_paired  # noqa: E402

RNG = np.random.default_rng(20261223)


def test_wilson_matches_statsmodels_and_keeps_the_estimate_inside_at_the_edges() -> None:
    for successes, trials in ((0, 10), (3, 10), (10, 10), (1, 200), (117, 200), (793, 800)):
        low, high = stats.wilson_interval(successes, trials)
        expected = proportion_confint(successes, trials, alpha=0.05, method="wilson")
        assert (low, high) == pytest.approx(expected, abs=1e-12)
    assert stats.wilson_interval(0, 0) == (0.0, 1.0)
    assert stats.wilson_interval(0, 5)[0] == 0.0 and stats.wilson_interval(5, 5)[1] == 1.0
    with pytest.raises(scpcore.InvalidArgumentError, match="wilson_interval: need 0 <= successes <= trials"):
        stats.wilson_interval(6, 5)


def test_holm_matches_statsmodels_and_leaves_missing_tests_out() -> None:
    for p_values in ([0.01, 0.04, 0.03], [0.5], [0.001, 0.2, 0.2, 0.04, 0.9], RNG.uniform(0, 0.2, 7).tolist()):
        expected = multipletests(p_values, alpha=0.05, method="holm")[1]
        assert stats.holm(p_values) == pytest.approx(expected.tolist(), abs=1e-15)
    # A test that could not be made neither counts nor gets an adjusted value.
    assert stats.holm([0.01, 0.04, None, 0.03]) == pytest.approx([0.03, 0.06, None, 0.06])


def test_the_sign_test_is_the_binomial_tail_of_the_pairs_that_differ() -> None:
    assert stats.sign_test(0, 0) == 1.0 and stats.sign_test(0, 0, "greater") == 1.0
    assert stats.sign_test(5, 0, "greater") == pytest.approx(0.5 ** 5)
    assert stats.sign_test(8, 2, "greater") == pytest.approx(sum(math.comb(10, k) for k in range(8, 11)) / 2 ** 10)
    assert stats.sign_test(2, 8, "greater") > 0.9
    assert stats.sign_test(8, 0) == pytest.approx(2 * 0.5 ** 8) and stats.sign_test(0, 8) == stats.sign_test(8, 0)
    with pytest.raises(scpcore.InvalidArgumentError, match="sign_test: counts must be >= 0"):
        stats.sign_test(-1, 3)
    with pytest.raises(scpcore.InvalidArgumentError, match="alternative must be"):
        stats.sign_test(1, 3, "bigger")


def test_exact_mcnemar_matches_statsmodels_on_paired_booleans() -> None:
    for _ in range(20):
        first, second = RNG.random(40) < 0.6, RNG.random(40) < 0.4
        result = stats.mcnemar_exact(first, second)
        table = [[np.sum(first & second), np.sum(first & ~second)], [np.sum(~first & second), np.sum(~first & ~second)]]
        assert (result["only_first_right"], result["only_second_right"]) == (table[0][1], table[1][0])
        assert result["p"] == pytest.approx(min(1.0, statsmodels_mcnemar(table, exact=True).pvalue), abs=1e-12)
    same = np.array([True, False, True])
    assert stats.mcnemar_exact(same, same)["p"] == 1.0
    with pytest.raises(scpcore.InvalidArgumentError, match="mcnemar_exact: expected paired arrays of one shape"):
        stats.mcnemar_exact(same, same[:2])


def test_paired_t_and_its_interval_match_scipys_related_samples_test() -> None:
    first, second = RNG.normal(0.5, 0.1, 8), RNG.normal(0.45, 0.1, 8)
    differences = first - second
    result = scipy_stats.ttest_rel(first, second)
    assert stats.paired_t_p(differences) == pytest.approx(result.pvalue, rel=1e-12)
    interval = result.confidence_interval(0.95)
    assert stats.t_interval(differences) == pytest.approx([interval.low, interval.high], rel=1e-12)
    assert stats.t_interval(np.array([0.3])) == [None, None]
    assert stats.paired_t_p(np.full(3, 0.25)) is None  # no variance: no test


def test_wilcoxon_is_exact_over_every_sign_assignment() -> None:
    differences = RNG.normal(0.02, 0.05, 8)
    # The exact two-sided p by enumeration: of the 2^8 sign flips, how many give a statistic at least as extreme.
    ranks = scipy_stats.rankdata(np.abs(differences))
    observed = ranks[differences > 0].sum()
    centre = ranks.sum() / 2
    extreme = sum(abs(sum(r for r, s in zip(ranks, signs) if s) - centre) >= abs(observed - centre) - 1e-12
                  for signs in itertools.product((False, True), repeat=8))
    assert stats.wilcoxon_p(differences) == pytest.approx(extreme / 2 ** 8, rel=1e-12)
    assert stats.wilcoxon_p(np.full(8, 0.1)) == pytest.approx(2 / 2 ** 8)  # all one way: 2 of 256 as extreme
    assert stats.wilcoxon_p(np.zeros(5)) is None and stats.wilcoxon_p(np.array([0.2])) is None


def test_tost_matches_statsmodels_paired_equivalence_test() -> None:
    for shift in (0.0, 0.03, 0.2):
        first = RNG.normal(0.5, 0.02, 8)
        second = first - shift - RNG.normal(0.0, 0.01, 8)
        expected = ttost_paired(first, second, -0.05, 0.05)[0]
        assert stats.tost_p(first - second, 0.05) == pytest.approx(expected, rel=1e-9)
    assert stats.tost_p(RNG.normal(0.0, 0.01, 8), 0.05) < 0.05
    assert stats.tost_p(np.full(4, 0.01), 0.05) == 0.0 and stats.tost_p(np.full(4, 0.2), 0.05) == 1.0
    assert stats.tost_p(np.array([0.0]), 0.05) is None


def test_the_percentile_bootstrap_agrees_with_scipys_and_drops_undefined_resamples() -> None:
    values = RNG.normal(1.0, 0.3, 60)
    rng = np.random.default_rng(0)
    means = np.array([values[rng.integers(0, 60, 60)].mean() for _ in range(4000)])
    (low, high), defined = stats.percentile_interval(means, 0.95)
    expected = scipy_stats.bootstrap((values,), np.mean, n_resamples=4000, method="percentile",
                                     random_state=1).confidence_interval
    width = expected.high - expected.low
    assert defined == 4000 and abs(low - expected.low) < 0.1 * width and abs(high - expected.high) < 0.1 * width
    (low, high), defined = stats.percentile_interval(np.array([np.nan, 1.0, 2.0, np.nan, 3.0]), 0.5)
    assert defined == 3 and (low, high) == (1.5, 2.5)
    (low, high), defined = stats.percentile_interval(np.array([np.nan]), 0.95)
    assert defined == 0 and math.isnan(low) and math.isnan(high)


def test_cluster_bootstrap_weights_draw_whole_clusters_and_repeat_by_seed() -> None:
    weights = stats.cluster_bootstrap_weights(5, seed=3, resamples=1000)
    assert weights.shape == (1000, 5) and np.all(weights.sum(axis=1) == 5) and weights.min() >= 0
    assert np.array_equal(weights, stats.cluster_bootstrap_weights(5, seed=3, resamples=1000))
    # Each cluster drawn once per resample on average: 5 draws of 1 in 5.
    assert weights.mean() == pytest.approx(1.0, abs=0.05)
    with pytest.raises(scpcore.InvalidArgumentError, match="need clusters and resamples >= 1"):
        stats.cluster_bootstrap_weights(0, 0, 10)


def test_kendall_tau_b_is_the_pair_count_with_ties_and_nan_for_a_constant_ranking() -> None:
    first, second = [1, 2, 2, 3, 5, 4], [2, 1, 3, 3, 6, 5]
    pairs = list(itertools.combinations(range(6), 2))
    signs = [np.sign(first[i] - first[j]) * np.sign(second[i] - second[j]) for i, j in pairs]
    untied_first = sum(first[i] != first[j] for i, j in pairs)
    untied_second = sum(second[i] != second[j] for i, j in pairs)
    assert stats.kendall_tau(first, second) == pytest.approx(sum(signs) / math.sqrt(untied_first * untied_second))
    assert math.isnan(stats.kendall_tau([1, 1, 1], [1, 2, 3]))
    with pytest.raises(scpcore.InvalidArgumentError, match="kendall_tau: rankings differ in length"):
        stats.kendall_tau([1, 2], [1, 2, 3])


def test_bootstrap_tau_intervals_cover_their_estimate_and_repeat_by_seed() -> None:
    first = (RNG.random((50, 6)) < np.linspace(0.1, 0.9, 6)).astype(float)
    second = (RNG.random((50, 6)) < np.linspace(0.2, 0.8, 6)).astype(float)
    for function in (stats.bootstrap_tau, stats.bootstrap_tau_independent):
        tau, (low, high), defined = function(first, second, resamples=300, seed=1)
        assert low <= tau <= high and defined == 300
        assert function(first, second, resamples=300, seed=1)[1] == (low, high)
    with pytest.raises(scpcore.InvalidArgumentError, match="bootstrap_tau: expected two"):
        stats.bootstrap_tau(first, second[:, :3])
    with pytest.raises(scpcore.InvalidArgumentError, match="need resamples >= 1"):
        stats.bootstrap_tau_independent(first, second, resamples=0)
