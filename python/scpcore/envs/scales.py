"""Per-DOF action scales that bound how far one action moves the grip point, so that a full action is a step of a
few centimetres, as the field's reaching tasks take (FetchReach moves the gripper at most 5 cm per step).

The rule: scale_d = min(1, grip_step_m / s_d), where s_d is the median, over the start distribution's first
`starts` fresh starts (seeds 0, 1, ...: the registered bank's first entries), of the grip point's displacement
under one full action on DOF d alone (+1 or -1, whichever moves it farther; every other DOF held), measured after
the action and SETTLE_ACTIONS held actions more, so that an acceleration-limited drive's travel after its action
(its lag) counts. The grip point is compared in the episode's start frame (the base's planar pose and the
base-frame grip point), so that the wheels' share, through the base, counts; the engine measures it, so the
drives' dynamics count as they do in an episode.

The registered environments use the table `assets/rl/action_scales.json` (written by
`python scripts/rl_action_scales.py`); a model without an entry there is measured when its environment is made."""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from ..engine import assets
from ..engine.model import Model
from ..engine.options import SamplerOptions
from ..engine.starts import START_DISTRIBUTIONS
from ..errors import InvalidArgumentError
from .batch import EnvBatch

GRIP_STEP_M = 0.05   # the most a full action may move the grip point (the rule's bound)
SCALE_STARTS = 32    # bank entries the median runs over
SETTLE_ACTIONS = 5   # held actions after the probe (0.5 s): the robot file's drives have caught up by then
REFINE_TOLERANCE = 0.05  # a scaled median more than 5 % over grip_step_m is refined
REFINE_ROUNDS = 3
TABLE_VERSION = 1
# The start distribution every environment's "grip" scales are measured on, whatever starts its episodes draw
# (push_clear's near-object starts too): one definition of a full action's reach for the learners, the scripted
# ceilings and the registered ids.
SCALE_DISTRIBUTION = "reach"


def table_path() -> Path:
    return assets.assets_dir() / "rl" / "action_scales.json"


def table_key(model: Model, starts: str) -> str:
    """What a table entry is for: the robot file, the scene, the drives, the action interface, the solver and
    the start distribution (the scales depend on each)."""
    scene = model.scene_path.stem if model.scene_path is not None else "none"
    return f"{model.robot_path.stem}/{scene}/{model.drives}/{model.actions}/{model.solver}/{starts}"


def grip_displacements(model: Model, sampler: SamplerOptions, *, start_bank_seed: int = 0,
                       starts: int = SCALE_STARTS, threads: int = 1,
                       action_scales: Sequence[float] | None = None) -> np.ndarray:
    """(starts, dof_count): per start and DOF the grip point's displacement (m) under one full action on that DOF
    alone, the larger of +1 and -1 (action_scales: per DOF, to check a table's scales). Start j is the fresh start
    of seed start_bank_seed + j (drawn once, as a bank of one, and restored for every probe)."""
    names = list(model.dof_names)
    count = len(names)
    probes = np.concatenate([np.eye(count), -np.eye(count)])
    moved = np.empty((starts, count))
    for j in range(starts):
        batch = EnvBatch(model, 2 * count, task="reach", num_threads=threads, sampler=sampler,
                         max_steps=1 + SETTLE_ACTIONS, action_scales=action_scales, start_bank_size=1,
                         start_bank_seed=start_bank_seed + j)
        first, _ = batch.reset(list(range(2 * count)))
        after = batch.step(probes).observations
        for _ in range(SETTLE_ACTIONS):
            after = batch.step(np.zeros_like(probes)).observations
        distance = np.linalg.norm(batch.grip_in_start_frame(after) - batch.grip_in_start_frame(first), axis=1)
        moved[j] = np.maximum(distance[:count], distance[count:])
        batch.close()
    return moved


def grip_limited_scales(displacements: np.ndarray, grip_step_m: float = GRIP_STEP_M) -> np.ndarray:
    """The rule applied to grip_displacements' output: min(1, grip_step_m / median displacement) per DOF."""
    median = np.median(displacements, axis=0)
    return np.minimum(1.0, grip_step_m / np.maximum(median, 1e-12))


def measure_action_scales(model: Model, starts: str = "reach", *, start_bank_seed: int = 0,
                          scale_starts: int = SCALE_STARTS, grip_step_m: float = GRIP_STEP_M,
                          threads: int = 1) -> dict[str, Any]:
    """The rule measured, as the table keeps it: the scales, the unscaled and the scaled median displacements,
    the per-start unscaled displacements, and what they were measured with. A DOF whose travel is not
    proportional to its action (a wheel: the base slips and coasts) is refined: while its median displacement
    under its scale exceeds grip_step_m by more than REFINE_TOLERANCE, its scale is multiplied by grip_step_m /
    that median, at most REFINE_ROUNDS times."""
    if starts not in START_DISTRIBUTIONS:
        raise InvalidArgumentError(f"starts: expected one of {', '.join(START_DISTRIBUTIONS)}, got {starts!r}")
    sampler = START_DISTRIBUTIONS[starts]
    moved = grip_displacements(model, sampler, start_bank_seed=start_bank_seed, starts=scale_starts, threads=threads)
    scales = grip_limited_scales(moved, grip_step_m)
    rounds = 0
    while True:
        scaled = np.median(grip_displacements(model, sampler, start_bank_seed=start_bank_seed, starts=scale_starts,
                                              threads=threads, action_scales=list(scales)), axis=0)
        over = scaled > grip_step_m * (1 + REFINE_TOLERANCE)
        if not over.any() or rounds == REFINE_ROUNDS:
            break
        scales = np.where(over, scales * grip_step_m / np.maximum(scaled, 1e-12), scales)
        rounds += 1
    names = list(model.dof_names)
    return {"start_bank_seed": start_bank_seed, "scale_starts": scale_starts, "grip_step_m": grip_step_m,
            "refine_rounds": rounds, "grip_source": model.grip_source, "model_fingerprint": model.fingerprint,
            "scales": {n: float(v) for n, v in zip(names, scales)},
            "median_displacement_m": {n: float(v) for n, v in zip(names, np.median(moved, axis=0))},
            "scaled_median_displacement_m": {n: float(v) for n, v in zip(names, scaled)},
            "displacements_m": [[float(v) for v in row] for row in moved]}


@lru_cache(maxsize=1)
def _table() -> dict[str, Any]:
    path = table_path()
    return json.loads(path.read_text()) if path.is_file() else {"version": TABLE_VERSION, "entries": {}}


@lru_cache(maxsize=16)
def _measured(model: Model, starts: str) -> tuple[tuple[str, float], ...]:
    return tuple(measure_action_scales(model, starts)["scales"].items())


def action_scales_for(model: Model, dofs: Sequence[str] | None, starts: str = SCALE_DISTRIBUTION) -> list[float]:
    """The grip-limited scales of the acting DOFs, a property of the model and the start distribution they are
    measured on (whatever starts and bank an environment draws: every environment's "grip" scales are measured
    on SCALE_DISTRIBUTION): the table's entry when it has one, else measured now (once per process)."""
    entry = _table()["entries"].get(table_key(model, starts))
    if entry is not None and entry["start_bank_seed"] == 0:
        scales = entry["scales"]
    else:
        scales = dict(_measured(model, starts))
    names = list(dofs) if dofs is not None else list(model.dof_names)
    unknown = [n for n in names if n not in scales]
    if unknown:
        raise InvalidArgumentError(f"dofs: {', '.join(unknown)} not DOFs of the model ({', '.join(scales)})")
    return [float(scales[n]) for n in names]
