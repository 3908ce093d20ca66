"""Reinforcement-learning environments on the engine: the vector environment (EnvPool, one C call for N
environments) and, with gymnasium installed, its gymnasium Env and VectorEnv classes (scpcore.envs.gym)."""

from .pool import EnvPool, StepResult

__all__ = ["EnvPool", "StepResult"]
