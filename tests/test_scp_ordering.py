"""The paper's result on Fetch in the apartment, from the physics: torso lift always commutes, the wheels least,
and arm joints near the shoulder less than those near the hand, at every threshold of the sweep."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from scpcore.scp import RunParameters, ScpRun

SHOULDER = ("shoulder_pan_joint", "shoulder_lift_joint", "upperarm_roll_joint")
HAND = ("forearm_roll_joint", "wrist_flex_joint", "wrist_roll_joint")


@pytest.mark.slow
def test_fetch_in_the_apartment_reproduces_the_scp_hierarchy(tmp_path: Path) -> None:
    result = ScpRun(tmp_path / "fetch", RunParameters(trials=40, seed=2026), progress=False).run()
    names = [e.name for e in result.estimates]
    sweep = np.array([e.sweep for e in result.estimates])  # (dofs, thresholds)
    for column, threshold in enumerate(result.sweep):
        scp = dict(zip(names, sweep[:, column]))
        assert scp["torso_lift_joint"] >= 0.95, (threshold, scp)
        others = [v for name, v in scp.items() if name not in ("r_wheel_joint", "l_wheel_joint")]
        assert max(scp["r_wheel_joint"], scp["l_wheel_joint"]) < min(others), (threshold, scp)
        assert np.mean([scp[n] for n in SHOULDER]) < np.mean([scp[n] for n in HAND]), (threshold, scp)
