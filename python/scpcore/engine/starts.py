"""The start-state distributions a run draws from, by name, the engine sampler's seed for a run's trial, and the
sampling of a run's trials (whose refusal names the trial, the run seed and the options that would help)."""

from __future__ import annotations

import dataclasses
from typing import Any, Sequence

import numpy as np

from ..errors import InvalidArgumentError
from .options import SamplerOptions

# docs/scp_run.md, "Start states".
START_DISTRIBUTIONS = {"furniture": SamplerOptions(), "reach": SamplerOptions(reach=True),
                       "anywhere": SamplerOptions(near_furniture=False),
                       # The gripper 5-15 cm from a movable object: FetchPush's start, push_clear's (issue 48).
                       "near_object": SamplerOptions(reach=True, reach_objects_only=True, reach_max_m=0.15)}

# The sampler's options a run may change, with the command-line option that sets each.
SAMPLER_OPTION_FLAGS = {"max_attempts": "--start-attempts", "joint_limit_margin_s": "--joint-limit-margin"}


class StartSamplingError(InvalidArgumentError):
    """No start state could be drawn for a trial; the message says why, for which trial and what would help."""


def start_seed(run_seed: int, trial: int) -> int:
    """The engine sampler's seed for a trial's start state."""
    return int(np.random.SeedSequence([run_seed, trial]).generate_state(1, np.uint64)[0])


def sampler_options(starts: str, *, start_attempts: int | None = None,
                    joint_limit_margin_s: float | None = None) -> SamplerOptions:
    """The named distribution with a run's changes (None: the distribution's own value)."""
    if starts not in START_DISTRIBUTIONS:
        raise InvalidArgumentError(f"starts (--starts): expected one of {', '.join(START_DISTRIBUTIONS)}, got "
                                   f"{starts!r}")
    if start_attempts is not None and not (isinstance(start_attempts, int) and 1 <= start_attempts <= 1_000_000):
        raise InvalidArgumentError(f"start_attempts (--start-attempts): expected an integer in [1, 1000000], got "
                                   f"{start_attempts!r}")
    if joint_limit_margin_s is not None and not (isinstance(joint_limit_margin_s, (int, float))
                                                 and 0 <= joint_limit_margin_s <= 10):
        raise InvalidArgumentError(f"joint_limit_margin_s (--joint-limit-margin): expected seconds in [0, 10], got "
                                   f"{joint_limit_margin_s!r}")
    changes: dict[str, Any] = {}
    if start_attempts is not None:
        changes["max_attempts"] = start_attempts
    if joint_limit_margin_s is not None:
        changes["joint_limit_margin_s"] = float(joint_limit_margin_s)
    return dataclasses.replace(START_DISTRIBUTIONS[starts], **changes)


def explain_sampling_failure(error: InvalidArgumentError, run_seed: int, trials: Sequence[int],
                             seeds: Sequence[int]) -> InvalidArgumentError:
    """The engine's refusal to draw a start, with the trial and run seed it was for and the command-line options
    that set the sampler options it names; other errors as they are."""
    message = str(error)
    if "no collision-free start state" not in message:
        return error
    trial = next((t for t, s in zip(trials, seeds) if f"(start seed {s})" in message), None)
    for option, flag in SAMPLER_OPTION_FLAGS.items():
        message = message.replace(f"more {option}", f"more {option} ({flag})").replace(
            f"{option} 0", f"{option} 0 ({flag} 0)")
    message = message.replace("fewer DOFs", "fewer DOFs (--dofs)")
    where = f"trial {trial} of run seed {run_seed}" if trial is not None else f"run seed {run_seed}"
    return StartSamplingError(f"{message} [{where}]")


def sample_trial_start(world: Any, sampler: SamplerOptions, run_seed: int, trial: int) -> bytes:
    """A run's trial's start state, drawn into the world."""
    seed = start_seed(run_seed, trial)
    try:
        return world.sample_start(seed, sampler)
    except InvalidArgumentError as error:
        raise explain_sampling_failure(error, run_seed, [trial], [seed]) from None


def sample_trial_starts(pool: Any, sampler: SamplerOptions, run_seed: int, trials: Sequence[int]) -> np.ndarray:
    """The start states of a run's trials, (len(trials), state_size) uint8, drawn by the engine pool in one call."""
    seeds = [start_seed(run_seed, t) for t in trials]
    try:
        return pool.sample_starts(seeds, sampler)
    except InvalidArgumentError as error:
        raise explain_sampling_failure(error, run_seed, trials, seeds) from None
