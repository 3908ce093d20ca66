"""The solver's work: the rows it drops, and warm starting."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import scpcore
from scpcore.engine.assets import robot_path


def play_pan_sweep(model: scpcore.Model) -> tuple[bytes, scpcore.PhysicsCounters]:
    world = scpcore.World(model)
    world.sample_start(12)
    world.reset_physics_counters()
    actions = np.zeros(model.dof_count)
    for value in (1.0, -1.0, 0.5, 1.0, -0.4, 0.0):
        actions[model.dof_index("shoulder_pan_joint")] = value
        world.step(actions)
    return world.get_state(), world.physics_counters()


def test_dropping_the_frictionless_caster_rows_changes_no_bit_of_the_result(tmp_path: Path) -> None:
    # With a friction of 1e-300 the casters' friction rows are kept, yet their impulses (at most 1e-300 times
    # the normal impulse) are far below the last bit of any velocity: the results must be the same bytes.
    urdf = robot_path("fetch").read_text()
    assert urdf.count('<lateral_friction value="0.0"/>') == 4
    kept = tmp_path / "fetch_caster_rows_kept.urdf"
    kept.write_text(urdf.replace('<lateral_friction value="0.0"/>', '<lateral_friction value="1e-300"/>'))
    dropped_state, dropped = play_pan_sweep(scpcore.Model("fetch", "apartment"))
    kept_state, kept_counters = play_pan_sweep(scpcore.Model(kept, "apartment"))
    assert dropped.contact_rows == kept_counters.contact_rows
    assert dropped.friction_rows < kept_counters.friction_rows == 2 * kept_counters.contact_rows
    header = 24  # magic, version, model fingerprint (the URDF text differs), size
    assert dropped_state[header:] == kept_state[header:]
