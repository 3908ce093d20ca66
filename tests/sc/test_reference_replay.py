"""CI's replay of the committed SCP reference runs (results/reference/): a fixed sample of each run's
SC-experiments (every DOF, at least 10 % of them and at least 40) played again through the engine and the
distance must give the logged records byte for byte (end-state digests, contacts and impulses, causes, view
change) and distances within the bound that the run's recorded CPU explains (sc.replay.DISTANCE_BOUNDS)."""

from __future__ import annotations

import pytest
from references import reference, references
from scpcore.runs.reference import SAMPLE_MINIMUM
from scpcore.sc.replay import replay


@pytest.mark.slow  # 20-60 s each: the sample's simulation and VGG16 distances
@pytest.mark.parametrize("name", references("scp"))
def test_a_sample_of_each_references_experiments_replays_to_its_logged_records(name: str) -> None:
    findings = replay(reference(name))
    assert findings.units_replayed >= min(SAMPLE_MINIMUM, findings.units_total)
    assert findings.units_replayed >= 0.1 * findings.units_total
    assert not findings.mismatches
    assert findings.measures["largest_distance_difference"] <= findings.measures["distance_bound"]
