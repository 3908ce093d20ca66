"""gymnasium classes over the engine's environments (needs the `rl` extra: pip install ".[rl]").

- `ScpGoalEnv` / `ScpGoalVectorEnv`: goal-conditioned, in gymnasium-robotics' GoalEnv conventions: Dict observations
  (observation, achieved_goal, desired_goal; float32), `compute_reward(achieved, desired, info)` vectorised,
  reward_type "sparse" (0 at the goal, -1 elsewhere) or "dense" (-distance), success does not end an episode,
  info["is_success"] and info["is_failure"] (push: the object fell, which ends it).
- `ScpEnv` / `ScpVectorEnv`: a flat observation vector and the task's shaped reward (success ends the episode).

Actions are float32 in [-1, 1], clipped to the space as gymnasium-robotics does, each times its DOF's action scale
(action_scales "grip", the default: the grip-limited scales of scpcore.envs.scales, so that a full action moves the
grip point at most about 5 cm). The observation holds every DOF of the robot, acting or not (positions, cos and sin
of continuous joints, velocities, the drives' lags), the base's pose and velocity and the grip point; its named
parts are `observation_fields` (the engine's layout). The vector classes step N environments in one C call on
the engine's threads and are, bit for bit, gymnasium's SyncVectorEnv over the single class with the same seed
(environment i of reset(seed=s) is the single env's reset(seed=s + i), and an auto-reset starts the episode that
the single env's reset() starts).

Importing the module registers, for each robot (Fetch, JackRabbot) in the apartment, with max_episode_steps 50, a
bank of 256 starts (start_bank_seed 0), the robot file's drives (RL_DRIVES), velocity actions, grip-limited action
scales and the task's solver (RL_SOLVERS):
  scpcore/Apartment<Robot><Task>-v2       goal-conditioned, sparse   (tasks reach_point, push)
  scpcore/Apartment<Robot><Task>Dense-v2  goal-conditioned, dense
  scpcore/Apartment<Robot><Task>Shaped-v2 flat, shaped               (tasks reach, reach_point, push)
and, for Fetch, push's third version, the engine task push_clear (push drawn as FetchPush is; its near-object
starts, the generalized solver): scpcore/ApartmentFetchPush-v3, ...PushDense-v3, ...PushShaped-v3;
e.g. scpcore/ApartmentFetchReachPoint-v2 (v1, before 0.14: the finger's origin as the gripper, the acting DOFs
only in the observation, unit action scales, the default solver). The names say the scene, so that they
never read as gymnasium-robotics' FetchReach/FetchPush, tasks with other dynamics (a mocap-driven gripper on a
table)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv

from ..engine.model import Model
from ..engine.model_spec import MODEL_PRESETS, split_model_settings, take_model_options
from ..engine.options import TaskRegistration, goal_conditioned_task_names, task_names, task_registrations
from ..engine.starts import START_DISTRIBUTIONS
from ..errors import InvalidArgumentError
from .batch import EnvBatch
from .scales import action_scales_for

ROBOTS = {"Fetch": "fetch", "JackRabbot": "jackrabbot"}
MAX_EPISODE_STEPS = 50
START_BANK_SIZE = 256  # the registered ids' bank: 256 starts, entry j the fresh start of seed j
# Every observation entry is a position (m, inside a building), a velocity (m/s, rad/s, bounded by the drives), an
# angle, a cosine or sine, or a quaternion component: all far below this in magnitude. A finite bound, because
# gymnasium's and stable-baselines3's checkers warn about infinite ones.
OBSERVATION_BOUND = 1.0e4
# The registered ids' drives: the robot file's. The paper profile (pybullet's velocity motors at 100,000 N or N m
# against Bullet's joint limits, whose impulse is capped at 100 N s a step) drives joints through their limits
# under full actions (Fetch's torso to 0.93 m of a 0.386 m travel), which no learner should be trained on.
RL_DRIVES = "urdf"


def _checked_registrations() -> dict[str, TaskRegistration]:
    """The library's task registrations, each naming a start distribution and robots that exist here (a task
    naming others fails at import, by name, rather than at its first environment)."""
    registrations = task_registrations()
    for task, registration in registrations.items():
        if registration.starts not in START_DISTRIBUTIONS:
            raise InvalidArgumentError(f"task {task}: its registration's starts {registration.starts!r} is none of "
                                       f"{', '.join(START_DISTRIBUTIONS)}")
        unknown = [robot for robot in registration.id_robots if robot not in ROBOTS]
        if unknown:
            raise InvalidArgumentError(f"task {task}: its registration's robots {', '.join(unknown)} are none of "
                                       f"{', '.join(ROBOTS)}")
    return registrations


# Each task's registration, declared with the task in its C++ file (envs/tasks/<name>.cpp says why each is what it
# is; scp_task_get_info): the solver its ids step with, its start distribution where it is not reach starts, the
# ids' sizing of the object and goal, and the ids' name, version and robots.
TASK_REGISTRATIONS = _checked_registrations()
RL_SOLVERS = {task: registration.solver for task, registration in TASK_REGISTRATIONS.items()}
TASK_SIZING: dict[str, dict[str, Any]] = {task: dict(registration.sizing)
                                          for task, registration in TASK_REGISTRATIONS.items() if registration.sizing}
RL_STARTS = {task: registration.starts for task, registration in TASK_REGISTRATIONS.items()
             if registration.starts != "reach"}


def _sampler(starts: str) -> Any:
    if starts not in START_DISTRIBUTIONS:
        raise InvalidArgumentError(f"starts: expected one of {', '.join(START_DISTRIBUTIONS)}, got {starts!r}")
    return START_DISTRIBUTIONS[starts]


def _seed_of(rng: np.random.Generator) -> int:
    return int(rng.integers(0, 2**63))


def engine_seed(seed: int) -> int:
    """The engine seed behind gymnasium's reset(seed=seed): drawn from np_random(seed), as Env.reset seeds it."""
    return _seed_of(gymnasium.utils.seeding.np_random(int(seed))[0])


def environment_preset(task: str) -> Any:
    """The model options of a task's environments: the environment preset (the robot file's drives, RL_DRIVES,
    velocity actions) with the task's solver (RL_SOLVERS)."""
    return MODEL_PRESETS["environment"].replace(drives=RL_DRIVES, solver=RL_SOLVERS.get(task, "sequential_impulse"))


@dataclass(frozen=True)
class EnvSettings:
    """Every setting of the classes here but the vector classes' num_envs and num_threads. model: a Model to use
    as it is (a user URDF and scene, fixed base), or the model's options (a ModelSpec; None: the task's,
    environment_preset). dofs: the acting DOFs (default: every DOF). starts: the start-state distribution
    ("reach", default; "anywhere" for a fixed-base arm). start_bank_size: 0, a fresh start per episode; B, a bank
    of B starts (entry j the fresh start of seed start_bank_seed + j), restored. max_episode_steps: what
    gymnasium's make_vec passes from the spec (give it or max_steps)."""

    model: Any = None
    task: str = "push"
    reward_type: str = "shaped"
    dofs: tuple[str, ...] | None = None
    max_steps: int | None = None
    image_observation: bool = False
    render_mode: str | None = None
    width: int | None = None
    height: int | None = None
    backend: str = "auto"
    starts: str = "reach"
    goal_range_m: tuple[float, float] | None = None
    success_radius_m: float | None = None
    start_bank_size: int = 0
    start_bank_seed: int = 0
    action_scales: str | Sequence[float] | None = "grip"
    object_max_distance_m: float | None = None
    max_episode_steps: int | None = None

    @classmethod
    def of(cls, settings: dict[str, Any], **class_defaults: Any) -> "EnvSettings":
        """A class's keyword arguments (settings over its class_defaults): the settings above by name, and any model
        option (robot="jackrabbot", drives="paper", solver="direct", ...) applied to the task's preset (or to a
        ModelSpec given as model; not with a Model, which fixes them)."""
        merged = {**class_defaults, **settings}
        # dofs are the environment's acting DOFs, chosen among the model's (which keeps every DOF).
        model = merged.get("model")
        if isinstance(model, Model):
            given, rest = take_model_options(merged, leave_out=("dofs",))
            if given:
                raise InvalidArgumentError(f"{', '.join(given)}: set by the model when one is given (Model(...))")
        else:
            model, rest = split_model_settings(merged, environment_preset(merged.get("task", cls.task)),
                                               leave_out=("dofs",))
        rest.pop("model", None)
        unknown = sorted(set(rest) - set(cls.__dataclass_fields__))
        if unknown:
            raise InvalidArgumentError(f"{', '.join(unknown)}: neither an environment setting (EnvSettings) nor a "
                                       "model option (scpcore.engine.model_spec)")
        if rest.get("dofs") is not None:
            rest["dofs"] = tuple(rest["dofs"])
        return cls(model=model, **rest)

    def make_model(self) -> Model:
        return self.model if isinstance(self.model, Model) else Model(spec=self.model)


def make_batch(count: int, s: EnvSettings, num_threads: int, autoreset: str = "next_step") -> EnvBatch:
    """The engine batch behind every class here: images when they are observed or rendered; the action scales
    resolved."""
    if s.render_mode not in (None, "rgb_array"):
        raise InvalidArgumentError(f"render_mode: expected None or 'rgb_array', got {s.render_mode!r}")
    model = s.make_model()
    max_steps = s.max_steps
    if s.max_episode_steps is not None:
        if max_steps is not None and max_steps != s.max_episode_steps:
            raise InvalidArgumentError(f"max_episode_steps ({s.max_episode_steps}) and max_steps ({max_steps}) "
                                       "differ; give one")
        max_steps = s.max_episode_steps
    scales = s.action_scales
    dofs = list(s.dofs) if s.dofs is not None else None
    if isinstance(scales, str):
        if scales != "grip":
            raise InvalidArgumentError(f"action_scales: expected 'grip', None or one scale per acting DOF, got "
                                       f"{scales!r}")
        scales = action_scales_for(model, dofs)
    return EnvBatch(model, count, images=s.image_observation or s.render_mode == "rgb_array",
                    sampler=_sampler(s.starts), task=s.task, dofs=dofs, max_steps=max_steps,
                    width=s.width, height=s.height, num_threads=num_threads, backend=s.backend,
                    goal_range_m=s.goal_range_m, success_radius_m=s.success_radius_m,
                    reward_type=s.reward_type, start_bank_size=s.start_bank_size,
                    start_bank_seed=s.start_bank_seed, autoreset=autoreset, action_scales=scales,
                    object_max_distance_m=s.object_max_distance_m)


def _checked_reward_type(settings: EnvSettings) -> EnvSettings:
    if settings.reward_type not in ("sparse", "dense"):
        raise InvalidArgumentError(f"reward_type: expected 'sparse' or 'dense', got {settings.reward_type!r}")
    return settings


def action_space(batch: EnvBatch) -> spaces.Box:
    return spaces.Box(-1.0, 1.0, (batch.action_size,), np.float32)


def flat_observation_space(batch: EnvBatch) -> spaces.Box:
    return spaces.Box(-OBSERVATION_BOUND, OBSERVATION_BOUND, (batch.observation_size,), np.float64)


def goal_observation_space(batch: EnvBatch) -> spaces.Dict:
    size = batch.observation_slice.stop

    def box(n: int) -> spaces.Box:
        return spaces.Box(-OBSERVATION_BOUND, OBSERVATION_BOUND, (n,), np.float32)

    return spaces.Dict({"observation": box(size), "achieved_goal": box(batch.goal_size),
                        "desired_goal": box(batch.goal_size)})


def goal_observations(batch: EnvBatch, state: np.ndarray) -> dict[str, np.ndarray]:
    """The engine's observation rows split as GoalEnv's Dict, float32 (what the reward was computed from)."""
    state32 = state.astype(np.float32)
    return {"observation": state32[..., batch.observation_slice],
            "achieved_goal": state32[..., batch.achieved_goal_slice],
            "desired_goal": state32[..., batch.desired_goal_slice]}


def clipped(actions: Any, shape: tuple[int, ...]) -> np.ndarray:
    array = np.asarray(actions, dtype=np.float64)
    if array.shape != shape:
        raise InvalidArgumentError(f"{'action' if len(shape) == 1 else 'actions'}: expected shape {shape}, got "
                                   f"{array.shape}")
    bad = np.argwhere(~np.isfinite(array))
    if len(bad):
        where = f"env {bad[0][0]}: action {bad[0][1]}" if array.ndim == 2 else f"action {bad[0][0]}"
        raise InvalidArgumentError(f"{where} must be finite, got {array[tuple(bad[0])]}")
    return np.clip(array, -1.0, 1.0)


def failures(batch: EnvBatch, terminated: np.ndarray, success: np.ndarray) -> np.ndarray:
    """Episodes that ended failed: under the goal-conditioned rewards every termination; under the shaped one a
    termination without success."""
    return terminated.copy() if batch.goal_size else terminated & ~success


class _SingleEnv(gymnasium.Env):
    """What the two single-environment classes share: the engine batch of one, seeding, stepping, rendering."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, settings: EnvSettings) -> None:
        self.settings = settings
        self.render_mode = settings.render_mode
        self.image_observation = settings.image_observation
        self._batch = make_batch(1, settings, num_threads=1)
        self.model = self._batch.model
        self.action_space = action_space(self._batch)
        self.action_scales = self._batch.action_scales
        self.observation_fields = self._batch.observation_fields
        self._image: np.ndarray | None = None
        self._started = False

    def _observation(self, state: np.ndarray, images: np.ndarray | None) -> Any:
        raise NotImplementedError

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict]:
        """seed: a new episode sequence, its engine seed drawn from np_random(seed); None: the next episode of the
        sequence (the first reset without a seed draws one at random)."""
        super().reset(seed=seed)
        if seed is None and self._started:
            state, images = self._batch.reset(None)
        else:
            state, images = self._batch.reset([_seed_of(self.np_random)])
        self._started = True
        self._image = images[0] if images is not None else None
        return self._observation(state, images), {}

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict]:
        result = self._batch.step(clipped(action, (self._batch.action_size,))[None])
        self._image = result.images[0] if result.images is not None else None
        info = {"is_success": bool(result.success[0]),
                "is_failure": bool(failures(self._batch, result.terminated, result.success)[0])}
        return (self._observation(result.observations, result.images), float(result.rewards[0]),
                bool(result.terminated[0]), bool(result.truncated[0]), info)

    def render(self) -> np.ndarray | None:
        return self._image.copy() if self.render_mode == "rgb_array" and self._image is not None else None

    def close(self) -> None:
        self._batch.close()


class ScpEnv(_SingleEnv):
    """One task environment (default: push) with the flat observation vector (scp_env_info) and the task's shaped
    reward, or with image_observation a dict of it ("state") and the camera image. Actions in [-1, 1] on `dofs`.
    settings: EnvSettings's by name and any model option (robot="jackrabbot", ...; EnvSettings.of)."""

    def __init__(self, **settings: Any) -> None:
        super().__init__(EnvSettings.of(settings, reward_type="shaped"))
        state = flat_observation_space(self._batch)
        self.observation_space = (spaces.Dict({"state": state, "image": spaces.Box(0, 255, self._batch.image_shape,
                                                                                   np.uint8)})
                                  if self.image_observation else state)

    def _observation(self, state: np.ndarray, images: np.ndarray | None) -> Any:
        if self.image_observation:
            assert images is not None
            return {"state": state[0], "image": images[0]}
        return state[0]


class ScpGoalEnv(_SingleEnv):
    """One goal-conditioned task environment (tasks: scpcore.engine.goal_conditioned_task_names()) in
    gymnasium-robotics' GoalEnv conventions. Goals are in the episode's start frame (the robot base when the episode
    began); the observation holds no goal, so a relabelled goal leaves it true. Default task reach_point,
    reward_type "sparse" (or "dense"); settings as ScpEnv's."""

    def __init__(self, **settings: Any) -> None:
        super().__init__(_checked_reward_type(EnvSettings.of(settings, task="reach_point", reward_type="sparse",
                                                             image_observation=False)))
        self.reward_type = self.settings.reward_type
        self.observation_space = goal_observation_space(self._batch)

    def _observation(self, state: np.ndarray, images: np.ndarray | None) -> Any:
        return {key: value[0] for key, value in goal_observations(self._batch, state).items()}

    def compute_reward(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any) -> Any:
        """The reward of goals of shape (..., 3), as step gave it for the goals of its observation (info is not
        needed: the reward depends on the goals alone)."""
        rewards, _ = self._batch.compute_reward(achieved_goal, desired_goal)
        return rewards if rewards.ndim else float(rewards)

    def compute_terminated(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any) -> Any:
        """Reaching a goal never ends an episode; only a failure does, which is not a function of the goals (push:
        the object fell): step reports it in info["is_failure"], which this reads back (one info or a sequence)."""
        if isinstance(info, dict) or info is None:
            return bool((info or {}).get("is_failure", False))
        return np.array([bool(i.get("is_failure", False)) for i in info])

    def compute_truncated(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any) -> Any:
        """Truncation depends on the step count, not on the goals: the engine and TimeLimit report it."""
        return np.zeros(np.shape(achieved_goal)[:-1], bool) if np.ndim(achieved_goal) > 1 else False


class _VectorEnv(VectorEnv):
    """What the two vector classes share: one engine batch, gymnasium's seeding, masks and next-step auto-reset."""

    metadata = {"render_modes": ["rgb_array"], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int, num_threads: int, settings: EnvSettings) -> None:
        self.num_envs = int(num_envs)
        self.settings = settings
        self.render_mode = settings.render_mode
        self.image_observation = settings.image_observation
        self._batch = make_batch(self.num_envs, settings, num_threads=num_threads)
        self.model = self._batch.model
        self.action_scales = self._batch.action_scales
        self.observation_fields = self._batch.observation_fields
        self.single_action_space = action_space(self._batch)
        self.action_space = gymnasium.vector.utils.batch_space(self.single_action_space, self.num_envs)
        self._images: np.ndarray | None = None
        self._started = False
        self._resetting = np.zeros(self.num_envs, bool)  # ended last step: this step starts their next episode

    def _set_observation_space(self, single: spaces.Space) -> None:
        self.single_observation_space = single
        self.observation_space = gymnasium.vector.utils.batch_space(single, self.num_envs)

    def _observation(self, state: np.ndarray, images: np.ndarray | None) -> Any:
        raise NotImplementedError

    def reset(self, *, seed: int | Sequence[int] | None = None,
              options: dict[str, Any] | None = None) -> tuple[Any, dict]:
        """seed: one integer (environment i as the single env's reset(seed=seed + i), as gymnasium's vector envs
        do), one per environment, or None (each environment's next episode; the first time, seeds drawn from
        the vector env's generator)."""
        if seed is None and self._started:
            state, images = self._batch.reset(None)
        else:
            if seed is None:
                seeds = [_seed_of(self.np_random) for _ in range(self.num_envs)]
            else:
                if isinstance(seed, (int, np.integer)):
                    self._np_random, _ = gymnasium.utils.seeding.np_random(int(seed))
                    seed = [int(seed) + i for i in range(self.num_envs)]
                if len(seed) != self.num_envs:
                    raise InvalidArgumentError(f"seed: expected {self.num_envs} seeds, got {len(seed)}")
                seeds = [engine_seed(s) for s in seed]
            state, images = self._batch.reset(seeds)
        self._started = True
        self._resetting[:] = False
        self._images = images
        return self._observation(state, images), {}

    def step(self, actions: Any) -> tuple[Any, np.ndarray, np.ndarray, np.ndarray, dict]:
        result = self._batch.step(clipped(actions, (self.num_envs, self._batch.action_size)))
        self._images = result.images
        reported = ~self._resetting  # an environment that auto-reset in this step reports nothing (gymnasium)
        info = ({"is_success": result.success, "_is_success": reported.copy(),
                 "is_failure": failures(self._batch, result.terminated, result.success), "_is_failure": reported}
                if reported.any() else {})
        self._resetting = result.terminated | result.truncated
        return (self._observation(result.observations, result.images), result.rewards, result.terminated,
                result.truncated, info)

    def draw_start_bank(self) -> None:
        """Draws the whole start bank now, on the engine's threads (else each start when an episode picks it)."""
        self._batch.draw_start_bank()

    def render(self) -> tuple[np.ndarray, ...] | None:
        if self.render_mode != "rgb_array" or self._images is None:
            return None
        return tuple(image.copy() for image in self._images)

    def close_extras(self, **kwargs: Any) -> None:
        self._batch.close()


class ScpVectorEnv(_VectorEnv):
    """num_envs ScpEnv stepped in one C call on num_threads engine threads (0: all cores)."""

    def __init__(self, num_envs: int, num_threads: int = 0, **settings: Any) -> None:
        super().__init__(num_envs, num_threads, EnvSettings.of(settings, reward_type="shaped"))
        state = flat_observation_space(self._batch)
        self._set_observation_space(spaces.Dict({"state": state, "image": spaces.Box(0, 255, self._batch.image_shape,
                                                                                     np.uint8)})
                                    if self.image_observation else state)

    def _observation(self, state: np.ndarray, images: np.ndarray | None) -> Any:
        return {"state": state, "image": images} if self.image_observation else state


class ScpGoalVectorEnv(_VectorEnv):
    """num_envs ScpGoalEnv stepped in one C call on num_threads engine threads (0: all cores)."""

    def __init__(self, num_envs: int, num_threads: int = 0, **settings: Any) -> None:
        super().__init__(num_envs, num_threads, _checked_reward_type(EnvSettings.of(
            settings, task="reach_point", reward_type="sparse", image_observation=False)))
        self.reward_type = self.settings.reward_type
        self._set_observation_space(goal_observation_space(self._batch))

    def _observation(self, state: np.ndarray, images: np.ndarray | None) -> Any:
        return goal_observations(self._batch, state)

    def compute_reward(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any) -> np.ndarray:
        """The reward of goals of shape (..., 3), as the environments' steps give it."""
        return self._batch.compute_reward(achieved_goal, desired_goal)[0]


def _id_part(task: str) -> str:
    """A task's name as it reads in a gymnasium id: "push" -> "Push", "reach_point" -> "ReachPoint"."""
    return "".join(word.capitalize() for word in task.split("_"))


def task_id(task: str) -> tuple[str, int, tuple[str, ...]]:
    """How a task is registered: its name in the ids, the id version and the robots (its registration; its own
    name capitalised and every robot where that names none)."""
    registration = TASK_REGISTRATIONS[task]
    return (registration.id_name or _id_part(task), registration.id_version,
            registration.id_robots or tuple(ROBOTS))


def env_id(robot_name: str, task: str, reward_type: str) -> str:
    suffix = {"sparse": "", "dense": "Dense", "shaped": "Shaped"}[reward_type]
    name, version, _ = task_id(task)
    return f"scpcore/Apartment{robot_name}{name}{suffix}-v{version}"


def register_environments() -> list[str]:
    """Registers every robot x task x reward id (idempotent); returns the ids."""
    ids = []
    goal_tasks = set(goal_conditioned_task_names())
    for robot_name, robot in ROBOTS.items():
        for task in (name for name in task_names() if robot_name in task_id(name)[2]):
            for reward_type in (("sparse", "dense", "shaped") if task in goal_tasks else ("shaped",)):
                name = env_id(robot_name, task, reward_type)
                goal = reward_type != "shaped"
                kwargs: dict[str, Any] = {"robot": robot, "scene": "apartment", "task": task,
                                          "max_steps": MAX_EPISODE_STEPS, "start_bank_size": START_BANK_SIZE,
                                          "start_bank_seed": 0, "drives": RL_DRIVES, "actions": "velocity",
                                          "solver": RL_SOLVERS[task], "action_scales": "grip",
                                          **TASK_SIZING.get(task, {})}
                if task in RL_STARTS:
                    kwargs["starts"] = RL_STARTS[task]
                if goal:
                    kwargs["reward_type"] = reward_type
                if name not in gymnasium.registry:
                    gymnasium.register(id=name, max_episode_steps=MAX_EPISODE_STEPS, kwargs=kwargs,
                                       entry_point=f"scpcore.envs.gym:{'ScpGoalEnv' if goal else 'ScpEnv'}",
                                       vector_entry_point=(f"scpcore.envs.gym:"
                                                           f"{'ScpGoalVectorEnv' if goal else 'ScpVectorEnv'}"))
                ids.append(name)
    return ids


ENV_IDS = register_environments()
