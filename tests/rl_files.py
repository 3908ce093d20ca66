"""A hand-written scp.json for the RL experiment's tests, and the shortest experiment that passes every stage."""

from __future__ import annotations

import json
from pathlib import Path

import scpcore

SCP_VALUES = [0.1, 0.2, 1.0, 0.8, 0.9, 1.0, 0.95, 1.0, 1.0, 1.0]
# The fewest steps that still pass every stage of a run: learning starts after the first episode (50 steps), two
# checkpoints each evaluated on two held-out starts.
SHORTEST = dict(steps=120, checkpoints=2, learning_starts=60, eval_starts=2, kinematic_starts=2, batch_size=32)


def scp_file(directory: Path, model: scpcore.Model) -> tuple[Path, dict[str, float]]:
    """A hand-written scp.json."""
    scp_values = dict(zip(model.dof_names, SCP_VALUES))
    path = directory / "scp.json"
    path.write_text(json.dumps({"threshold": 0.1, "dofs": [{"name": n, "scp": v} for n, v in scp_values.items()]}))
    return path, scp_values
