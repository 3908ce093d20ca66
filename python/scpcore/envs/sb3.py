"""stable-baselines3's VecEnv over the engine's vector environment: its learners step N worlds in one C call. SB3
resets an environment in the step that ended its episode and passes the last observation in
info["terminal_observation"], so the batch runs with same-step auto-reset. With a goal-conditioned reward
(reward_type "sparse" or "dense") observations are GoalEnv Dicts and env_method("compute_reward", ...) answers
HerReplayBuffer's relabelling from the engine's own reward."""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from ..engine.model import Model
from ..engine.options import SamplerOptions
from ..errors import InvalidArgumentError
from .gym import (action_space, clipped, engine_seed, failures, flat_observation_space, goal_observation_space,
                  goal_observations)
from .batch import EnvBatch


class Sb3VecEnv(VecEnv):
    """num_envs environments of one task; environment i is DummyVecEnv's environment i over the single gymnasium
    class with seed + i (its engine seed drawn from np_random(seed + i)); a reset without new seeds starts each
    environment's next episode."""

    def __init__(self, model: Model, num_envs: int, *, task: str = "push", dofs: Sequence[str] | None = None,
                 max_steps: int | None = None, seed: int = 0, num_threads: int = 0,
                 sampler: SamplerOptions | None = None, reward_type: str = "shaped", **task_options: Any) -> None:
        self.pool = EnvBatch(model, num_envs, task=task, dofs=dofs, max_steps=max_steps, num_threads=num_threads,
                             sampler=sampler, autoreset="same_step", reward_type=reward_type, **task_options)
        self.goal_conditioned = self.pool.goal_size > 0
        observation_space: spaces.Space = (
            goal_observation_space(self.pool) if self.goal_conditioned
            else flat_observation_space(self.pool))
        self.render_mode = None  # SB3 reads it; images are not part of these observations
        super().__init__(num_envs, observation_space, action_space(self.pool))
        self.base_seed = int(seed)
        self._started = False
        self._actions: np.ndarray | None = None

    def _observations(self, state: np.ndarray) -> Any:
        return goal_observations(self.pool, state) if self.goal_conditioned else state

    def reset(self) -> Any:
        if self._started and all(s is None for s in self._seeds):
            observations, _ = self.pool.reset(None)
        else:
            seeds = [self.base_seed + i if s is None else int(s) for i, s in enumerate(self._seeds)]
            observations, _ = self.pool.reset([engine_seed(s) for s in seeds])
        self._reset_seeds()
        self._started = True
        return self._observations(observations)

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = clipped(actions, (self.num_envs, self.pool.action_size))  # SB3's Gaussian exceeds the box

    def step_wait(self) -> tuple[Any, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        assert self._actions is not None, "step_async first"
        result = self.pool.step(self._actions)
        dones = result.terminated | result.truncated
        failed = failures(self.pool, result.terminated, result.success)
        last = self._observations(result.final_observations) if dones.any() else None
        infos: list[dict[str, Any]] = []
        for i in range(self.num_envs):
            info: dict[str, Any] = {"is_success": bool(result.success[i]), "is_failure": bool(failed[i])}
            if dones[i]:
                assert last is not None
                info["terminal_observation"] = ({key: value[i].copy() for key, value in last.items()}
                                                if self.goal_conditioned else last[i].copy())
                info["TimeLimit.truncated"] = bool(result.truncated[i] and not result.terminated[i])
            infos.append(info)
        return self._observations(result.observations), result.rewards.astype(np.float32), dones, infos

    def compute_reward(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any) -> np.ndarray:
        """The engine's reward of goals of shape (..., 3) (HER relabels batches with it), float32 as SB3 stores."""
        return self.pool.compute_reward(achieved_goal, desired_goal)[0].astype(np.float32)

    def close(self) -> None:
        self.pool.close()

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        return [getattr(self, attr_name)] * len(self._get_indices(indices))

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        setattr(self, attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any) -> list[Any]:
        """The environments share the engine batch, so a method answers for all of them at once: compute_reward
        (what HerReplayBuffer calls, with indices=[0]) is the one they have."""
        if method_name != "compute_reward":
            raise InvalidArgumentError(f"env_method: the engine's environments have compute_reward only, not "
                                       f"{method_name!r}")
        if not self.goal_conditioned:
            raise InvalidArgumentError("env_method('compute_reward'): the shaped reward depends on more than the "
                                       "goals; make the VecEnv with reward_type 'sparse' or 'dense'")
        reward = self.compute_reward(*method_args, **method_kwargs)
        return [reward] * len(self._get_indices(indices))

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        return [False] * len(self._get_indices(indices))
