"""scp-bench compare: Kendall's tau-b, run specifications, and a small comparison end to end."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scpcore import InvalidArgumentError
from scpcore.cli import main
from scpcore.sc.compare import Combination
from scpcore.stats import bootstrap_tau_independent, kendall_tau


def test_kendall_tau_b_of_identical_reversed_and_tied_rankings() -> None:
    assert kendall_tau([1, 2, 3, 4], [10, 20, 30, 40]) == 1.0
    assert kendall_tau([1, 2, 3, 4], [4, 3, 2, 1]) == -1.0
    # a = (1, 2, 2, 3), b = (1, 3, 2, 4): 5 concordant, 0 discordant, 1 pair tied in a only:
    # tau_b = 5 / sqrt((5 + 1) * 5)
    assert kendall_tau([1, 2, 2, 3], [1, 3, 2, 4]) == pytest.approx(5 / math.sqrt(30))
    assert math.isnan(kendall_tau([1, 1, 1], [1, 2, 3]))


def test_kendall_tau_refuses_rankings_of_different_lengths() -> None:
    with pytest.raises(InvalidArgumentError, match="differ in length"):
        kendall_tau([1, 2], [1, 2, 3])


def test_the_independent_bootstrap_interval_narrows_with_more_trials_and_holds_the_estimate() -> None:
    rng = np.random.default_rng(3)
    rates = np.linspace(0.1, 0.9, 6)
    intervals = []
    for trials in (20, 200):
        first = rng.random((trials, 6)) < rates
        second = rng.random((trials + 5, 6)) < rates
        tau, (low, high), defined = bootstrap_tau_independent(first, second, resamples=300, seed=1)
        assert defined > 0 and low <= tau <= high
        intervals.append(high - low)
    assert intervals[1] < intervals[0]


def test_run_specifications_parse_and_bad_ones_are_named() -> None:
    assert Combination.parse("fetch:office") == Combination("fetch", "office", 0)
    assert Combination.parse("robots/arm.urdf:room.json:7").label == "arm/room#7"
    for bad in ("fetch", "fetch:office:x", ":office"):
        with pytest.raises(InvalidArgumentError, match=f"run '{bad}'"):
            Combination.parse(bad)


@pytest.mark.slow  # four runs, 85 s
def test_compare_runs_each_combination_and_reports_rank_agreement(tmp_path: Path, capsys) -> None:
    out = tmp_path / "cmp"
    arguments = ["compare", "--runs", "fetch:apartment", "fetch:apartment:5", "jackrabbot:apartment",
                 "--trials", "3", "--features", "pixel", "--out", str(out)]
    assert main(arguments) == 0
    printed = capsys.readouterr().out
    assert "fetch/apartment vs fetch/apartment#5: tau =" in printed
    assert "fetch/apartment vs jackrabbot/apartment: - (no shared DOFs)" in printed
    summary = json.loads((out / "compare.json").read_text())
    assert [r["label"] for r in summary["runs"]] == ["fetch/apartment", "fetch/apartment#5", "jackrabbot/apartment"]
    assert len(summary["runs"][2]["scp"]) == 9 and summary["agreements"][0]["tau"] is not None  # JackRabbot's 9 DOFs
    low, high = summary["agreements"][0]["ci95"]
    assert low is None or low <= summary["agreements"][0]["tau"] <= high  # None: no resample was defined
    assert (out / "compare.png").stat().st_size > 10_000 and (out / "compare.csv").exists()
    # A second call reuses the finished runs; a different trial count for the same directory is refused.
    assert main(arguments) == 0
    assert main(arguments[:-4] + ["--trials", "4", "--features", "pixel", "--out", str(out)]) == 2
    assert "holds a run with other parameters (trials)" in capsys.readouterr().err
