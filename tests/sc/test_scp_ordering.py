"""The full reruns of the studies behind the reference runs (marked study: SCPCORE_TESTS=all runs them; the test
command and CI read the references instead, tests/sc/test_reference_claims.py): each reruns its reference's
parameters from scratch and checks the same claims (tests/claim_checks.py) on what it recorded. The paper's
result, from the physics, on three seeds: Fetch in the apartment (torso lift always commutes, the wheels below
every other DOF, the shoulder group never significantly above the hand group), JackRabbot alike, Fetch's ranking
alike in a second layout."""

from __future__ import annotations

from pathlib import Path

import pytest
from claim_checks import check_fetch_hierarchy, check_jackrabbot_conclusions, check_ranks_alike
from scpcore.sc.replay import recompute
from scpcore.sc.run import RunParameters, ScpRun

SEEDS = (2026, 0, 1)  # fixed before any of them was run with the paired tests
# The paper's simulator drove JackRabbot's wheels and five arm joints and held its head still.
PAPER_JACKRABBOT_DOFS = ["left_wheel", "right_wheel"] + [f"m1n6s200_joint_{i}" for i in range(1, 6)]


def rerun(directory: Path, parameters: RunParameters):
    ScpRun(directory, parameters, progress=False).run()
    return recompute(directory)


@pytest.mark.study
@pytest.mark.parametrize("seed", SEEDS)
def test_fetch_in_the_apartment_reproduces_the_scp_hierarchy(tmp_path: Path, seed: int) -> None:
    check_fetch_hierarchy(rerun(tmp_path / "fetch", RunParameters.of(trials=40, seed=seed, control="none", drives="urdf")))


@pytest.mark.study
@pytest.mark.parametrize("seed", SEEDS)
def test_jackrabbot_in_the_apartment_reaches_the_same_conclusions(tmp_path: Path, seed: int) -> None:
    parameters = RunParameters.of(robot="jackrabbot", trials=40, seed=seed, control="none", dofs=PAPER_JACKRABBOT_DOFS,
                                  drives="urdf")
    check_jackrabbot_conclusions(rerun(tmp_path / "jackrabbot", parameters))


@pytest.mark.study
def test_fetch_ranks_its_dofs_alike_in_the_apartment_and_the_office(tmp_path: Path) -> None:
    apartment, office = (rerun(tmp_path / scene, RunParameters.of(scene=scene, trials=30, seed=2026, control="none",
                                                                       drives="urdf"))
                         for scene in ("apartment", "office"))
    check_ranks_alike(apartment, office)
