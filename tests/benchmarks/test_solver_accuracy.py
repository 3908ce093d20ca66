"""The accuracy reference on a small case: the reference is at zero distance from itself and decides every
commute as itself, a coarser time step lands measurably away from it, and the decision threshold follows the
pipeline's calibration rule."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import scpcore
from scpcore.engine.pool import Pool

from scpcore.bench import accuracy
from scpcore.bench.throughput import make_plan

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import solver_accuracy  # noqa: E402


@pytest.fixture(scope="module")
def small_case() -> dict:
    model = scpcore.Model("fetch", "apartment")
    full = make_plan(model, model.dof_count + 1, seed=7)
    chosen = [model.dof_index("shoulder_pan_joint"), model.dof_count]  # one experiment from each of two starts
    plan = {k: (v if k == "seeds" else v[chosen]) for k, v in full.items()}
    with Pool(model, num_threads=1) as pool:
        starts = pool.sample_starts(plan["seeds"])
    held = np.array([d.type != "continuous" for d in model.dofs])
    reference = accuracy.play(solver_accuracy.REFERENCE, starts, plan)
    return {"plan": plan, "starts": starts, "held": held, "reference": reference}


def test_the_reference_is_at_zero_distance_from_itself_and_flips_no_decision(small_case) -> None:
    reference, plan = small_case["reference"], small_case["plan"]
    figures = accuracy.distances(reference, reference, small_case["held"])
    assert all(np.all(values == 0.0) for values in figures.values())
    threshold = accuracy.commute_threshold(reference, plan["start_index"])
    assert threshold > 0
    assert len(accuracy.commutes(reference, threshold)) == len(plan["dofs"])


def test_a_coarser_time_step_lands_away_from_the_reference(small_case) -> None:
    coarse = accuracy.play({"physics_dt": 1 / 80, "steps_per_action": 8}, small_case["starts"],
                                  small_case["plan"])
    figures = accuracy.distances(coarse, small_case["reference"], small_case["held"])
    assert figures["joints_mrad_or_mm"].max() > 0.01  # mrad
    assert coarse["physics_ms_per_experiment"] > 0 and coarse["fallback_share"] == 0.0


def test_the_threshold_needs_experiments_from_two_starts(small_case) -> None:
    with pytest.raises(ValueError, match="two starts"):
        accuracy.commute_threshold(small_case["reference"], np.zeros(2, dtype=int))
