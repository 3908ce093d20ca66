"""Object discovery with the bundled Fetch in the apartment, read from its committed reference run
(results/reference/fetch_apartment_discovery_seed2026): the scores recomputed from the records with the current
code, the claim checked on them, and (in CI) a fixed sample of its trials replayed byte for byte."""

from __future__ import annotations

import pytest
from claim_checks import check_discovery_tells_movable_from_immovable
from references import reference
from scpcore.objects.replay import check_verdicts, replay
from scpcore.runs.reference import SAMPLE_MINIMUM

NAME = "fetch_apartment_discovery_seed2026"


def test_fetch_in_the_apartment_tells_movable_from_immovable_on_what_it_touched() -> None:
    """Bundled Fetch, reach starts, run seed 2026, 120 trials. Measured with 0.6.0 (SC method, touched objects):
    movable F1 0.75 [0.53, 0.91], immovable precision 1.00 (13 predicted), with 22 movable objects (14 moved, 8
    touched and never moved) and 16 immovable ones touched. Asserted with margin; the scene must offer at least 10
    touchable objects of each kind. The pinned scores and objects are recomputed from the records first."""
    check_discovery_tells_movable_from_immovable(check_verdicts(reference(NAME)))


@pytest.mark.slow  # 12 trials' simulation, about 20 s
def test_a_sample_of_the_discovery_references_trials_replays_to_its_logged_records() -> None:
    findings = replay(reference(NAME))
    assert findings.units_replayed >= max(SAMPLE_MINIMUM, 0.1 * findings.units_total)
    assert not findings.mismatches
