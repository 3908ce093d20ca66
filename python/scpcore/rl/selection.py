"""How each condition of the RL experiment chooses its k DOFs: by SCP (lowest, highest), by a kinematic heuristic
(the gripper's free-space speed per DOF) or at random. Ties break by one fixed random order of the DOFs (seed 0),
so that no condition inherits the model's DOF order."""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from ..engine.model import Model
from ..engine.starts import START_DISTRIBUTIONS
from ..envs.gym import engine_seed
from ..envs.batch import EnvBatch


def tie_order(names: Sequence[str]) -> list[int]:
    """A fixed random rank per DOF, the tie-break of every ranking here."""
    return [int(r) for r in np.random.default_rng(0).permutation(len(names))]


def ranked(values: dict[str, float], names: Sequence[str], k: int, lowest: bool) -> list[str]:
    """The k names with the lowest (or highest) values, ties broken by tie_order; in model order."""
    ties = tie_order(names)
    order = sorted(range(len(names)), key=lambda i: ((values[names[i]] if lowest else -values[names[i]]), ties[i]))
    chosen = set(order[:k])
    return [names[i] for i in range(len(names)) if i in chosen]


def random_subset(names: Sequence[str], k: int, seed: int) -> list[str]:
    rng = np.random.default_rng([seed, 7])
    return [names[i] for i in sorted(rng.choice(len(names), size=k, replace=False))]


def gripper_speeds(model: Model, starts: int, first_seed: int, threads: int = 1) -> dict[str, float]:
    """Per DOF, the gripper's mean speed (m/s) over one action of +1 on that DOF alone (the others held), from
    `starts` fresh reach_point starts: how far forward kinematics says the DOF carries the hand. Measured with the
    engine (one action, contacts included: reach starts keep the hand clear of the furniture it faces)."""
    names = list(model.dof_names)
    count = len(names)
    batch = EnvBatch(model, count * starts, task="reach_point", reward_type="dense", num_threads=threads,
                     sampler=START_DISTRIBUTIONS["reach"])
    seeds = [engine_seed(first_seed + s) for s in range(starts) for _ in range(count)]
    first, _ = batch.reset(seeds)
    actions = np.tile(np.eye(count), (starts, 1))
    after = batch.step(actions).observations
    moved = np.linalg.norm(after[:, batch.achieved_goal_slice] - first[:, batch.achieved_goal_slice], axis=1)
    speeds = moved.reshape(starts, count).mean(axis=0) / (model.physics_dt * model.steps_per_action)
    batch.close()
    return {name: float(v) for name, v in zip(names, speeds)}


def choose_conditions(names: Sequence[str], scp_values: dict[str, float], speeds: dict[str, float], k: int,
                      seeds: int) -> dict[str, Any]:
    return {"all": list(names),
            "scp_low": ranked(scp_values, names, k, lowest=True),
            "scp_high": ranked(scp_values, names, k, lowest=False),
            "kinematic": ranked(speeds, names, k, lowest=False),
            "random": {str(s): random_subset(names, k, s) for s in range(seeds)}}
