"""The full reruns of the studies behind the reference runs (results/reference/; marked study: SCPCORE_TESTS=all
runs them, CI reads the references instead, tests/sc/test_reference_claims.py). The paper's result, from the
physics, on three seeds: on Fetch in the apartment torso lift always commutes and
the wheels commute less than every other DOF, shown by exact paired tests on the shared start states; the arm
joints near the shoulder are never significantly above those near the hand (the claim that they are below is
shown on some seeds only, see each test); JackRabbot alike; Fetch ranks its DOFs alike in a second layout."""

from __future__ import annotations

from pathlib import Path

import pytest
from scpcore.sc.claims import exact_one_sided
from scpcore.sc.ranks import kendall_tau
from scpcore.sc.run import RunParameters, ScpRun

SEEDS = (2026, 0, 1)  # fixed before any of them was run with the paired tests


def claim(result, name: str) -> dict:
    return next(c for c in result.summary["paired_tests"] if c["claim"] == name)


def not_reversed(group_claim: dict) -> bool:
    """No significant evidence (one-sided exact test at the claim's alpha) of the opposite ordering."""
    pair = group_claim["pairs"][0]
    return exact_one_sided(pair["trials_lower_only"], pair["trials_higher_only"]) >= group_claim["alpha"]


@pytest.mark.study
@pytest.mark.parametrize("seed", SEEDS)
def test_fetch_in_the_apartment_reproduces_the_scp_hierarchy(tmp_path: Path, seed: int) -> None:
    """Torso lift always commutes; the wheels commute less than every other DOF (exact McNemar on the shared
    start states, Holm-adjusted); the shoulder group is never significantly above the hand group. Measured with
    0.6.0 (and 0.5.0): the group claim itself holds at 0.05 on seeds 2026 and 0 (p = 0.031) and not on seed 1
    (p = 0.5)."""
    result = ScpRun(tmp_path / "fetch", RunParameters(trials=40, seed=seed, control="none"), progress=False).run()
    scp = {e.name: e.scp for e in result.estimates}
    assert scp["torso_lift_joint"] >= 0.95, scp
    wheels = claim(result, "wheels below every other DOF")
    assert wheels["holds"], wheels
    assert not_reversed(claim(result, "shoulder group below hand group"))


# The paper's simulator drove JackRabbot's wheels and five arm joints and held its head still.
PAPER_JACKRABBOT_DOFS = ["left_wheel", "right_wheel"] + [f"m1n6s200_joint_{i}" for i in range(1, 6)]


@pytest.mark.study
@pytest.mark.parametrize("seed", SEEDS)
def test_jackrabbot_in_the_apartment_reaches_the_same_conclusions(tmp_path: Path, seed: int) -> None:
    """As for Fetch. Measured with 0.6.0: the group claim holds at 0.05 on seeds 1 (p = 0.0078) and 0
    (p = 0.020), not on seed 2026 (p = 0.11; 0.5.0's scenes: 0.0078, 0.062 and 0.062)."""
    parameters = RunParameters(robot="jackrabbot", trials=40, seed=seed, control="none", dofs=PAPER_JACKRABBOT_DOFS)
    result = ScpRun(tmp_path / "jackrabbot", parameters, progress=False).run()
    wheels = claim(result, "wheels below every other DOF")
    assert wheels["holds"], wheels
    assert not_reversed(claim(result, "shoulder group below hand group"))


@pytest.mark.study
def test_fetch_ranks_its_dofs_alike_in_the_apartment_and_the_office(tmp_path: Path) -> None:
    vectors = {}
    for scene in ("apartment", "office"):
        parameters = RunParameters(scene=scene, trials=30, seed=2026, control="none")
        result = ScpRun(tmp_path / scene, parameters, progress=False).run()
        vectors[scene] = [e.scp for e in result.estimates]
    tau = kendall_tau(vectors["apartment"], vectors["office"])
    assert tau >= 0.6, (tau, vectors)
