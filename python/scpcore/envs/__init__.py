"""Reinforcement-learning environments on the engine: the vector environment (EnvBatch, one C call for N
environments) and, with gymnasium installed, its gymnasium classes (scpcore.envs.gym: flat ScpEnv/ScpVectorEnv and
goal-conditioned ScpGoalEnv/ScpGoalVectorEnv) and stable-baselines3's VecEnv (scpcore.envs.sb3)."""

from __future__ import annotations

import warnings
from typing import Any

from .batch import EnvBatch, StepResult

__all__ = ["EnvBatch", "StepResult"]


def __getattr__(name: str) -> Any:
    if name == "EnvPool":  # the name before 0.9, which sail-sg/envpool's users know for another API
        warnings.warn("scpcore.envs.EnvPool is now scpcore.envs.EnvBatch", DeprecationWarning, stacklevel=2)
        return EnvBatch
    raise AttributeError(f"module 'scpcore.envs' has no attribute {name!r}")
