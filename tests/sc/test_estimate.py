"""The estimator and its interval, against values worked out by hand."""

from __future__ import annotations

import pytest
from scpcore.sc.estimate import SWEEP_FRACTIONS, calibrated_thresholds, estimate, wilson_interval
from scpcore.sc.experiment import ExperimentRecord


def record(dof: int, distance: float, *, moved: bool = False, base: bool = False, limit: bool = False,
           robot: bool = False) -> ExperimentRecord:
    return ExperimentRecord(trial=0, dof=dof, dof_name=f"j{dof}", sequence=[0.1, 0.2], permutation=[1, 0],
                            identical_images=distance == 0.0, moved_objects=["cup"] if moved else [],
                            base_moved=base, robot_differs=robot, reached_limit=limit, distance=distance)


@pytest.mark.parametrize("successes, trials, low, high", [
    (8, 10, 0.4902, 0.9433),   # p = 0.8: centre 0.71674, half-width 0.22658
    (5, 10, 0.2366, 0.7634),
    (0, 4, 0.0, 0.4899),
    (4, 4, 0.5101, 1.0),
    (30, 30, 0.8865, 1.0),
])
def test_wilson_interval_matches_hand_computed_values(successes: int, trials: int, low: float, high: float) -> None:
    assert wilson_interval(successes, trials) == pytest.approx((low, high), abs=1e-4)


def test_wilson_interval_rejects_impossible_counts() -> None:
    with pytest.raises(ValueError):
        wilson_interval(5, 4)


def test_estimate_counts_commuting_experiments_per_dof_and_across_the_sweep() -> None:
    records = [record(0, 0.0), record(0, 0.5), record(0, 2.0, base=True), record(0, 3.0, moved=True, base=True),
               record(1, 0.0), record(1, 0.0), record(1, 0.2, robot=True), record(1, 1.5, limit=True, robot=True)]
    first, second = estimate(records, ["j0", "j1"], threshold=1.0, sweep=[0.1, 1.0, 10.0])
    assert (first.trials, first.commuting, first.scp) == (4, 2, 0.5)
    assert first.interval == pytest.approx(wilson_interval(2, 4))
    assert first.sweep == [0.25, 0.5, 1.0]
    assert first.causes == {"base moved": 1, "moved object": 1}
    assert first.state_scp == 0.5
    assert (second.commuting, second.sweep) == (3, [0.5, 0.75, 1.0])
    assert second.causes == {"joint limit": 1} and second.main_cause == "joint limit"
    assert second.state_scp == 0.5


def test_a_distance_equal_to_the_threshold_commutes() -> None:
    (only,) = estimate([record(0, 1.0)], ["j0"], threshold=1.0, sweep=[1.0, 2.0])
    assert only.scp == 1.0


def test_thresholds_scale_with_the_calibration_and_span_a_hundred_times() -> None:
    default, sweep = calibrated_thresholds(10.0)
    assert default == pytest.approx(0.5)
    assert sweep == pytest.approx([10.0 * f for f in SWEEP_FRACTIONS])
    assert sweep[-1] / sweep[0] == pytest.approx(100.0)
    assert sweep[0] < default < sweep[-1]


def test_the_interval_always_contains_the_estimate_and_reaches_the_ends_exactly() -> None:
    for trials in range(1, 120):
        assert wilson_interval(trials, trials)[1] == 1.0 and wilson_interval(0, trials)[0] == 0.0
        for successes in range(trials + 1):
            low, high = wilson_interval(successes, trials)
            assert low <= successes / trials <= high
