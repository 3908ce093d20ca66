"""The engine's vector environment (scp_env_batch): N task environments stepped in one C call on worker threads,
into numpy buffers, with the GIL released. gymnasium's classes (scpcore.envs.gym) and stable-baselines3's VecEnv
(scpcore.envs.sb3) sit on top of it. (The class was EnvPool before 0.9, a name sail-sg/envpool's users know for
another API.)"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..engine.binding import OwnedHandle, check, ffi, lib, pointer
from ..engine.model import Model
from ..engine.options import AUTORESETS, SamplerOptions, c_defaults, renderer_options, sampler_options_struct
from ..engine.world import PhysicsCounters
from ..errors import InvalidArgumentError

REWARD_TYPES = ("shaped", "sparse", "dense")


@dataclass
class StepResult:
    """What one EnvBatch.step returns, one row per environment: observations, rewards, the terminated,
    truncated and success flags, the images (with images=True) and, under same-step auto-reset, the final
    observations of the episodes that ended."""

    observations: np.ndarray  # (n, observation_size) float64
    rewards: np.ndarray       # (n,) float64
    terminated: np.ndarray    # (n,) bool
    truncated: np.ndarray     # (n,) bool
    success: np.ndarray       # (n,) bool
    images: np.ndarray | None  # (n, H, W, 3) uint8 with images=True
    final_observations: np.ndarray | None = None  # same-step auto-reset: rows of the episodes that ended


class EnvBatch(OwnedHandle):
    """count environments of one task (a name from scpcore.engine.task_names()) on one model. dofs: the DOF names
    the agent acts on (None: all); goal_range_m: the goal's distance from the object's (push) or the gripper's
    (reach_point) start; success_radius_m: how close counts.
    autoreset: "next_step" (gymnasium's vector default) or "same_step" (the ending step resets and returns the last
    observation in StepResult.final_observations, as stable-baselines3 expects).
    reward_type: "shaped" (the task's own reward; success ends the episode), "sparse" or "dense" (goal-conditioned:
    the observation ends with the achieved and the desired goal, at achieved_goal_slice and desired_goal_slice, and
    compute_reward gives the reward of any pair of goals).
    start_bank_size: 0, a fresh start per episode; B > 0, episodes start from B starts drawn once (entry j: the fresh
    start of seed start_bank_seed + j) and restored, so that a reset costs a restore.
    object_max_distance_m: the task object is the movable object nearest the grip point within this (m) at the
    start (default 0.5; starts are redrawn until one is).
    action_scales: one per acting DOF in (0, 1] (None: 1 each): an action a commands a * scale of the DOF's
    velocity limit (or of its travel in one action under position actions); scpcore.envs.scales measures the
    grip-limited ones."""

    _kind = "env batch"

    def __init__(self, model: Model, count: int, *, task: str = "push", dofs: Sequence[str] | None = None,
                 max_steps: int | None = None, goal_range_m: tuple[float, float] | None = None,
                 success_radius_m: float | None = None, images: bool = False, width: int | None = None,
                 height: int | None = None, num_threads: int = 0, backend: str = "auto",
                 sampler: SamplerOptions | None = None, autoreset: str = "next_step", reward_type: str = "shaped",
                 start_bank_size: int = 0, start_bank_seed: int = 0,
                 action_scales: Sequence[float] | None = None,
                 object_max_distance_m: float | None = None) -> None:
        if reward_type not in REWARD_TYPES:
            raise InvalidArgumentError(f"reward_type: expected one of {', '.join(REWARD_TYPES)}, got {reward_type!r}")
        if autoreset not in AUTORESETS:
            raise InvalidArgumentError(f"autoreset: expected one of {', '.join(AUTORESETS)}, got {autoreset!r}")
        if not isinstance(count, (int, np.integer)) or isinstance(count, bool) or count < 1:
            raise InvalidArgumentError(f"count: expected an integer >= 1, got {count!r}")
        if isinstance(dofs, str):
            raise InvalidArgumentError("dofs: expected a sequence of DOF names, got one string")
        self.model = model
        options = c_defaults("scp_env_options")  # a field left None keeps its C default
        keep = [ffi.new("char[]", str(task).encode())]  # the library checks it against its tasks
        options.task = keep[-1]
        if dofs is not None:
            keep.append(ffi.new("char[]", ",".join(dofs).encode()))
            options.dofs = keep[-1]
        if max_steps is not None:
            options.max_steps = int(max_steps)
        if goal_range_m is not None:
            options.goal_min_m, options.goal_max_m = (float(v) for v in goal_range_m)
        if success_radius_m is not None:
            options.success_radius_m = float(success_radius_m)
        if object_max_distance_m is not None:
            options.object_max_distance_m = float(object_max_distance_m)
        if sampler is not None:
            options.sampler = sampler_options_struct(sampler)[0]
        options.num_threads = int(num_threads)
        renderer_options(options.renderer, width=width, height=height, backend=backend)
        options.images = 1 if images else 0
        options.autoreset = AUTORESETS[autoreset]
        keep.append(ffi.new("char[]", reward_type.encode()))
        options.reward_type = keep[-1]
        options.start_bank_size = int(start_bank_size)
        options.start_bank_seed = int(start_bank_seed)
        if action_scales is not None:
            scales = np.ascontiguousarray(action_scales, dtype=np.float64)
            if scales.ndim != 1:
                raise InvalidArgumentError(f"action_scales: expected one value per acting DOF, got shape "
                                           f"{scales.shape}")
            keep.append(scales)  # the library copies it at creation
            options.action_scales = ffi.cast("const double*", ffi.from_buffer(scales))
            options.action_scales_size = scales.size
        self.action_scales = (tuple(float(v) for v in action_scales) if action_scales is not None else None)
        self.autoreset = autoreset
        self.reward_type = reward_type
        self.start_bank_size = int(start_bank_size)
        self.start_bank_seed = int(start_bank_seed)
        out = ffi.new("scp_env_batch**")
        check(lib.scp_env_batch_create(model.handle, options, int(count), out))
        self._own(out[0], lib.scp_env_batch_free)
        info = ffi.new("scp_env_info*")
        check(lib.scp_env_batch_get_info(self._handle, info))
        self.count = int(info.env_count)
        self.observation_size = int(info.observation_size)
        self.action_size = int(info.action_size)
        self.thread_count = int(info.thread_count)
        self.task = task
        self.images = bool(images)
        self.image_shape = (int(info.height), int(info.width), 3)
        self.dof_names = list(dofs) if dofs is not None else list(model.dof_names)
        self.goal_size = int(info.goal_size)
        achieved, desired = int(info.achieved_goal_offset), int(info.desired_goal_offset)
        self.achieved_goal_slice = slice(achieved, achieved + self.goal_size)
        self.desired_goal_slice = slice(desired, desired + self.goal_size)
        # The observation's named parts (scp_env_batch_get_observation_field), e.g. "grip", "joint_positions".
        self.observation_fields: dict[str, slice] = {}
        name, offset, size = ffi.new("const char**"), ffi.new("size_t*"), ffi.new("size_t*")
        for i in range(lib.scp_env_batch_observation_field_count(self._handle)):
            check(lib.scp_env_batch_get_observation_field(self._handle, i, name, offset, size))
            self.observation_fields[ffi.string(name[0]).decode()] = slice(int(offset[0]), int(offset[0] + size[0]))
        # The part of a goal-conditioned observation that is not a goal (gymnasium-robotics' "observation").
        self.observation_slice = slice(0, achieved if self.goal_size else self.observation_size)

    def _image_buffer(self) -> np.ndarray | None:
        return np.empty((self.count,) + self.image_shape, np.uint8) if self.images else None

    def reset(self, seeds: Sequence[int] | None) -> tuple[np.ndarray, np.ndarray | None]:
        """New episodes: (observations, images). seeds: one per environment (episode 0 of each), or None: each
        environment's next episode of the seed it has, as an auto-reset would start it."""
        if seeds is None:
            seed_pointer, seed_count = ffi.NULL, 0
        else:
            seed_array = np.ascontiguousarray(seeds, dtype=np.uint64)
            if seed_array.shape != (self.count,):
                raise InvalidArgumentError(f"seeds: expected {self.count} seeds, got shape {seed_array.shape}")
            seed_pointer, seed_count = ffi.cast("const uint64_t*", ffi.from_buffer(seed_array)), seed_array.size
        observations = np.empty((self.count, self.observation_size))
        images = self._image_buffer()
        check(lib.scp_env_batch_reset(self.handle, seed_pointer, seed_count, pointer(observations, "double*"),
                                     observations.size,
                                     pointer(images, "uint8_t*") if images is not None else ffi.NULL,
                                     images.size if images is not None else 0))
        return observations, images

    def step(self, actions: np.ndarray) -> StepResult:
        """One action per environment: actions (env_count, action_size) in [-1, 1]; the observations, rewards, end
        flags, success (and images) of every environment, from one C call. Ended episodes reset as autoreset says."""
        array = np.asarray(actions)
        if array.shape != (self.count, self.action_size):
            raise InvalidArgumentError(f"actions: expected shape ({self.count}, {self.action_size}), got "
                                       f"{array.shape}")
        array = np.ascontiguousarray(array, dtype=np.float64)
        result = StepResult(np.empty((self.count, self.observation_size)), np.empty(self.count),
                            np.empty(self.count, np.uint8), np.empty(self.count, np.uint8),
                            np.empty(self.count, np.uint8), self._image_buffer())
        step = ffi.new("scp_env_step*")
        step.actions, step.actions_size = ffi.cast("const double*", ffi.from_buffer(array)), array.size
        step.observations = pointer(result.observations, "double*")
        step.observations_size = result.observations.size
        step.rewards, step.rewards_size = pointer(result.rewards, "double*"), self.count
        step.terminated, step.terminated_size = pointer(result.terminated, "uint8_t*"), self.count
        step.truncated, step.truncated_size = pointer(result.truncated, "uint8_t*"), self.count
        step.success, step.success_size = pointer(result.success, "uint8_t*"), self.count
        if result.images is not None:
            step.images, step.images_size = pointer(result.images, "uint8_t*"), result.images.size
        if self.autoreset == "same_step":
            result.final_observations = np.full((self.count, self.observation_size), np.nan)
            step.final_observations = pointer(result.final_observations, "double*")
            step.final_observations_size = result.final_observations.size
        check(lib.scp_env_batch_step(self.handle, step))
        result.terminated = result.terminated.astype(bool)
        result.truncated = result.truncated.astype(bool)
        result.success = result.success.astype(bool)
        return result

    def physics_counters(self) -> PhysicsCounters:
        """The environments' physics counters summed over their worlds since creation or the last
        reset_physics_counters (start-bank draws not counted): step_s against a timer around step() tells the physics
        from the rest of a step."""
        out = ffi.new("scp_physics_counters*")
        check(lib.scp_env_batch_get_physics_counters(self.handle, out))
        return PhysicsCounters.from_struct(out)

    def task_objects(self) -> np.ndarray:
        """(count,) int32: each environment's task object in its current episode (a body id of the model, 0 before
        its first reset)."""
        out = np.zeros(self.count, np.int32)
        check(lib.scp_env_batch_get_task_objects(self.handle, pointer(out, "int32_t*"), out.size))
        return out

    def in_start_frame(self, observations: np.ndarray, points: np.ndarray) -> np.ndarray:
        """Points given in the base frame (..., 3), in their episodes' start frame, from the observed planar base
        pose of observations (..., observation_size)."""
        x, y, cos_yaw, sin_yaw = np.moveaxis(observations[..., self.observation_fields["base_pose"]], -1, 0)
        return np.stack([x + cos_yaw * points[..., 0] - sin_yaw * points[..., 1],
                         y + sin_yaw * points[..., 0] + cos_yaw * points[..., 1], points[..., 2]], axis=-1)

    def grip_in_start_frame(self, observations: np.ndarray) -> np.ndarray:
        """The grip point (..., 3) in the episodes' start frame, from the observations' base-frame grip."""
        return self.in_start_frame(observations, observations[..., self.observation_fields["grip"]])

    def reset_physics_counters(self) -> None:
        """Sets the summed physics counters of every environment to zero."""
        lib.scp_env_batch_reset_physics_counters(self.handle)

    def draw_start_bank(self) -> None:
        """Draws every bank start not drawn yet, on the batch's threads, so that no later reset pays for one
        (otherwise each is drawn when an episode first picks it)."""
        check(lib.scp_env_batch_draw_start_bank(self.handle))

    def compute_reward(self, achieved_goal: np.ndarray, desired_goal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The goal-conditioned reward and success of goal pairs of shape (..., goal_size), as a step computes them:
        (rewards, success) of shape (...). Goal-conditioned batches only (reward_type sparse or dense)."""
        achieved = np.ascontiguousarray(achieved_goal, dtype=np.float64)
        desired = np.ascontiguousarray(desired_goal, dtype=np.float64)
        if self.goal_size == 0:
            raise InvalidArgumentError("compute_reward: the shaped reward depends on more than the goals; make the "
                                       "batch with reward_type 'sparse' or 'dense'")
        if achieved.shape != desired.shape or achieved.ndim == 0 or achieved.shape[-1] != self.goal_size:
            raise InvalidArgumentError(f"compute_reward: expected achieved and desired goals of one shape (..., "
                                       f"{self.goal_size}), got {achieved.shape} and {desired.shape}")
        batch = achieved.shape[:-1]
        count = int(np.prod(batch, dtype=np.int64))
        rewards = np.empty(count)
        success = np.empty(count, np.uint8)
        check(lib.scp_env_batch_compute_reward(self.handle, pointer(achieved, "const double*"),
                                              pointer(desired, "const double*"), achieved.size, count,
                                              pointer(rewards, "double*"), pointer(success, "uint8_t*")))
        return rewards.reshape(batch), success.astype(bool).reshape(batch)
