"""The paper's result, read from committed reference runs (results/reference/) with the current code: every
verdict a reference pins is recomputed from its records, and each claim the study tests is checked on them
(tests/claim_checks.py, which the full reruns marked study check too).

On Fetch in the apartment torso lift always commutes and the wheels commute less than every other DOF, shown by
exact paired tests on the shared start states; the arm joints near the shoulder are never significantly above
those near the hand (the claim that they are below holds on some seeds only, see each test); JackRabbot alike;
Fetch ranks its DOFs alike in a second layout; without a world Fetch's wheels still fail and its torso never does.
The runs themselves are replayed by tests/sc/test_reference_replay.py."""

from __future__ import annotations

import pytest
from claim_checks import (
    check_fetch_hierarchy,
    check_jackrabbot_conclusions,
    check_ranks_alike,
    check_wheels_fail_without_a_world,
)
from references import recomputed, reference, references
from scpcore.runs.reference import read_reference, verdict_differences
from scpcore.sc.replay import recompute, verdicts

SEEDS = (2026, 0, 1)  # fixed before any of them was run with the paired tests


def test_the_references_cover_every_study_the_claims_come_from() -> None:
    assert references("scp") == sorted([f"fetch_apartment_seed{s}" for s in SEEDS] +
                                       [f"jackrabbot_apartment_seed{s}" for s in SEEDS] +
                                       ["fetch_office_seed2026", "fetch_wheels_empty_control"])


@pytest.mark.parametrize("name", references("scp"))
def test_each_reference_gives_its_pinned_verdicts_when_recomputed_from_its_records(name: str) -> None:
    result = recomputed(name)
    verdict_differences(name, read_reference(reference(name))["verdicts"], verdicts(result))  # raises naming each
    assert result.trials >= 20 and len(result.estimates) >= 3


@pytest.mark.parametrize("seed", SEEDS)
def test_fetch_in_the_apartment_reproduces_the_scp_hierarchy(seed: int) -> None:
    """The group claim itself holds at 0.05 on seeds 2026 and 0 (p = 0.031) and not on seed 1 (p = 0.5), in the
    references (0.12.0) as with 0.6.0."""
    check_fetch_hierarchy(recomputed(f"fetch_apartment_seed{seed}"))


@pytest.mark.parametrize("seed", SEEDS)
def test_jackrabbot_in_the_apartment_reaches_the_same_conclusions(seed: int) -> None:
    """The group claim holds on no seed in the references (0.12.0: p = 1.0, 1.0 and 0.5 for seeds 2026, 0 and 1):
    with Kinova's limits (0.10.0) the arm's SCPs are 0.97-1.00, so too few trials differ between the groups (with
    0.6.0's placeholder arm it held on seeds 1 and 0)."""
    check_jackrabbot_conclusions(recomputed(f"jackrabbot_apartment_seed{seed}"))


def test_fetch_ranks_its_dofs_alike_in_the_apartment_and_the_office() -> None:
    """30 trials in each layout, seed 2026 (the apartment's are the first 30 of its 40-trial reference: each
    experiment depends on the run seed, trial and DOF alone)."""
    check_ranks_alike(recompute(reference("fetch_apartment_seed2026"), trials=30), recomputed("fetch_office_seed2026"))


def test_fetchs_wheels_fail_to_commute_without_a_world_and_its_torso_never_does() -> None:
    """Measured with 0.7.0 (VGG16, 30 trials, four apartment runs): the wheels' intrinsic rate was 0.67-0.90,
    all of it effort saturation. Here with the pixel distance on 20 trials."""
    check_wheels_fail_without_a_world(recomputed("fetch_wheels_empty_control"))
