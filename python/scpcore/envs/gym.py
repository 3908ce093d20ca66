"""gymnasium classes over the engine's environments: `ScpEnv` (one environment) and `ScpVectorEnv` (N of them
stepped in one C call on the engine's threads, next-step auto-reset). Importing this module registers an id
scpcore/<Robot><Task>-v0 for each robot and each task of the library (scpcore/FetchReach-v0, scpcore/FetchPush-v0,
scpcore/JackRabbotReach-v0, scpcore/JackRabbotPush-v0; needs the `rl` extra: pip install ".[rl]")."""

from __future__ import annotations

from typing import Any, Sequence

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv

from ..engine.core import Model, task_names
from ..engine.starts import START_DISTRIBUTIONS
from ..errors import InvalidArgumentError
from .pool import EnvPool

ROBOTS = {"Fetch": "fetch", "JackRabbot": "jackrabbot"}


def _spaces(pool: EnvPool, image_observation: bool) -> tuple[spaces.Space, spaces.Box]:
    state = spaces.Box(-np.inf, np.inf, (pool.observation_size,), np.float64)
    action = spaces.Box(-1.0, 1.0, (pool.action_size,), np.float64)
    if not image_observation:
        return state, action
    return spaces.Dict({"state": state, "image": spaces.Box(0, 255, pool.image_shape, np.uint8)}), action


def _sampler(starts: str) -> Any:
    if starts not in START_DISTRIBUTIONS:
        raise InvalidArgumentError(f"starts: expected one of {', '.join(START_DISTRIBUTIONS)}, got {starts!r}")
    return START_DISTRIBUTIONS[starts]


def _pool(count: int, robot: str, scene: str, model: Model | None, render_mode: str | None,
          image_observation: bool, starts: str, **options: Any) -> EnvPool:
    """The engine pool behind either class: images when they are observed or rendered."""
    if render_mode not in (None, "rgb_array"):
        raise InvalidArgumentError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
    return EnvPool(model or Model(robot, scene), count, images=image_observation or render_mode == "rgb_array",
                   sampler=_sampler(starts), **options)


def _seed_of(rng: np.random.Generator) -> int:
    return int(rng.integers(0, 2**63))


class ScpEnv(gymnasium.Env):
    """One task environment on one world. Observations: the documented state vector (scp_env_info), or with
    image_observation a dict of it and the camera image. Actions in [-1, 1] on `dofs` (default: every DOF).
    starts: the start-state distribution ("reach", default; "anywhere" for a fixed-base arm). model: a Model to
    use instead of robot and scene (a user URDF and scene, fixed base)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, robot: str = "fetch", scene: str = "apartment", task: str = "push",
                 dofs: Sequence[str] | None = None, max_steps: int | None = None, image_observation: bool = False,
                 render_mode: str | None = None, width: int | None = None, height: int | None = None,
                 backend: str = "auto", starts: str = "reach", goal_range_m: tuple[float, float] | None = None,
                 success_radius_m: float | None = None, model: Model | None = None) -> None:
        self.render_mode = render_mode
        self.image_observation = image_observation
        self._pool = _pool(1, robot, scene, model, render_mode, image_observation, starts, task=task, dofs=dofs,
                           max_steps=max_steps, width=width, height=height, num_threads=1, backend=backend,
                           goal_range_m=goal_range_m, success_radius_m=success_radius_m)
        self.model = self._pool.model
        self.observation_space, self.action_space = _spaces(self._pool, image_observation)
        self._image: np.ndarray | None = None

    def _observation(self, state: np.ndarray, images: np.ndarray | None) -> Any:
        self._image = images[0] if images is not None else None
        if self.image_observation:
            return {"state": state[0], "image": images[0]}
        return state[0]

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict]:
        super().reset(seed=seed)
        state, images = self._pool.reset([_seed_of(self.np_random)])
        return self._observation(state, images), {"is_success": False}

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict]:
        array = np.asarray(action, dtype=np.float64)
        if array.shape != (self._pool.action_size,):
            raise InvalidArgumentError(f"action: expected shape ({self._pool.action_size},), got {array.shape}")
        result = self._pool.step(array[None])
        return (self._observation(result.observations, result.images), float(result.rewards[0]),
                bool(result.terminated[0]), bool(result.truncated[0]), {"is_success": bool(result.success[0])})

    def render(self) -> np.ndarray | None:
        return self._image.copy() if self.render_mode == "rgb_array" and self._image is not None else None

    def close(self) -> None:
        self._pool.close()


class ScpVectorEnv(VectorEnv):
    """num_envs environments stepped in one C call on num_threads engine threads (0: all cores), with
    gymnasium's next-step auto-reset; sub-environment i is bit for bit ScpEnv with the same seed and actions."""

    metadata = {"render_modes": ["rgb_array"], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int, robot: str = "fetch", scene: str = "apartment", task: str = "push",
                 dofs: Sequence[str] | None = None, max_steps: int | None = None, image_observation: bool = False,
                 render_mode: str | None = None, width: int | None = None, height: int | None = None,
                 backend: str = "auto", num_threads: int = 0, starts: str = "reach",
                 goal_range_m: tuple[float, float] | None = None, success_radius_m: float | None = None,
                 model: Model | None = None) -> None:
        self.num_envs = int(num_envs)
        self.render_mode = render_mode
        self.image_observation = image_observation
        self._pool = _pool(self.num_envs, robot, scene, model, render_mode, image_observation, starts, task=task,
                           dofs=dofs, max_steps=max_steps, width=width, height=height, num_threads=num_threads,
                           backend=backend, goal_range_m=goal_range_m, success_radius_m=success_radius_m)
        self.model = self._pool.model
        self.single_observation_space, self.single_action_space = _spaces(self._pool, image_observation)
        self.observation_space = gymnasium.vector.utils.batch_space(self.single_observation_space, self.num_envs)
        self.action_space = gymnasium.vector.utils.batch_space(self.single_action_space, self.num_envs)
        self._images: np.ndarray | None = None

    def _observation(self, state: np.ndarray, images: np.ndarray | None) -> Any:
        self._images = images
        return {"state": state, "image": images} if self.image_observation else state

    def reset(self, *, seed: int | Sequence[int] | None = None,
              options: dict[str, Any] | None = None) -> tuple[Any, dict]:
        """seed: one integer (environment i gets seed + i, as gymnasium's vector envs do), one per environment,
        or None (drawn from the vector env's generator)."""
        if seed is None:
            seeds = [_seed_of(self.np_random) for _ in range(self.num_envs)]
        elif isinstance(seed, (int, np.integer)):
            self._np_random, _ = gymnasium.utils.seeding.np_random(int(seed))
            seeds = [int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = [int(s) for s in seed]
        state, images = self._pool.reset(seeds)
        return self._observation(state, images), {"is_success": np.zeros(self.num_envs, bool)}

    def step(self, actions: Any) -> tuple[Any, np.ndarray, np.ndarray, np.ndarray, dict]:
        result = self._pool.step(np.asarray(actions, dtype=np.float64))
        return (self._observation(result.observations, result.images), result.rewards, result.terminated,
                result.truncated, {"is_success": result.success})

    def render(self) -> tuple[np.ndarray, ...] | None:
        if self.render_mode != "rgb_array" or self._images is None:
            return None
        return tuple(image.copy() for image in self._images)

    def close_extras(self, **kwargs: Any) -> None:
        self._pool.close()


def _id_part(task: str) -> str:
    """A task's name as it reads in a gymnasium id: "push" -> "Push", "pick_place" -> "PickPlace"."""
    return "".join(word.capitalize() for word in task.split("_"))


def register_environments() -> list[str]:
    """Registers every robot x task id (idempotent); returns the ids."""
    ids = []
    for robot_name, robot in ROBOTS.items():
        for task in task_names():
            env_id = f"scpcore/{robot_name}{_id_part(task)}-v0"
            if env_id not in gymnasium.registry:
                gymnasium.register(id=env_id, entry_point="scpcore.envs.gym:ScpEnv",
                                   vector_entry_point="scpcore.envs.gym:ScpVectorEnv",
                                   kwargs={"robot": robot, "scene": "apartment", "task": task})
            ids.append(env_id)
    return ids


ENV_IDS = register_environments()
