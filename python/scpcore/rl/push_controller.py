"""A scripted pushing controller: what a policy through the same DOFs can do on the push task, the ceiling its
learners are read against (issue 48). It knows the scene (the task object's extent from the scene file) and
moves the grip point with the reach controller's damped least squares (scpcore.rl.ceiling.grip_action), the hand
held pointing down by a second point of it HAND_AXIS_M up the grip link, through waypoints replanned every
action from the observed object and goal:

- above: over the point behind the object (seen from the goal, STANDOFF_M beyond its bounding circle), at any
  height over its top;
- behind: down to that point, at the push height (half the object's height, at least PUSH_HEIGHT_MIN_M above its
  base, at most PUSH_HEIGHT_MAX_M), until the grip point is below the object's top;
- push: along the object-to-goal line, the target at most PUSH_LEAD_M ahead of the contact point and never past
  where the object meets its goal, until the object is within HOLD_RADIUS_M of it;
- hold: the hand backs off along the push (the drives' lag would carry it on), until the object is pushed more
  than RESUME_RADIUS_M off its goal.
It goes back to "above" when the grip point leaves the line behind the object (more than LATERAL_LIMIT x the
object's radius, or LATERAL_FLOOR_M, to the side, or past its centre). The wheels are held. No learning: a lower
bound on what the DOFs can do."""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..engine.model import Model
from ..envs.batch import EnvBatch
from ..errors import InvalidArgumentError
from .ceiling import CeilingResult, full_action_travel, grip_action

STANDOFF_M = 0.08        # the grip point's distance from the object's bounding circle behind it
CLEARANCE_M = 0.08       # over the object's top on the way behind it
PUSH_HEIGHT_MIN_M = 0.03  # above the object's base
PUSH_HEIGHT_MAX_M = 0.10
PUSH_LEAD_M = 0.06       # how far ahead of the contact point the push aims
HOLD_RADIUS_M = 0.02     # the object this near its goal (horizontally): hold (the success radius is 0.05)
RESUME_RADIUS_M = 0.035  # a held object pushed this far off its goal again: start again from above
BACK_OFF_M = 0.03        # holding, the hand backs this far off along the push
ARRIVED_M = 0.02         # a waypoint this near is reached
CONTACT_BELOW_TOP_M = 0.015  # behind the object, the grip point this far below its top meets it
LATERAL_LIMIT = 0.7      # of the object's radius: farther to the side, start again from above
LATERAL_FLOOR_M = 0.06   # the radius that limit takes for a narrower object (the hand is wider than a mug)
APPROACH_GAIN = 0.8      # of the error per action on the way behind the object
PUSH_GAIN = 0.8          # of the error per action while pushing (the reach controller's 0.5 elsewhere)
HAND_AXIS_M = 0.10       # a second point of the hand this far behind the grip point along the grip link's x
HAND_AXIS_WEIGHT = 0.5   # of that point's error beside the grip point's: the hand is held pointing down
PHASES = ("above", "behind", "push", "hold")


@dataclass(frozen=True)
class ObjectExtent:
    radius_m: float   # the horizontal bounding circle around the body's origin
    bottom_m: float   # below the origin
    top_m: float      # above the origin


def object_extents(model: Model) -> dict[int, ObjectExtent]:
    """Each movable object's extent from the scene file's parts (boxes, cylinders and spheres), by body id."""
    if model.scene_path is None:
        raise InvalidArgumentError("push controller: the model has no scene, so no task object")
    elements = {element["name"]: element for element in json.loads(model.scene_path.read_text())["elements"]}
    extents: dict[int, ObjectExtent] = {}
    for body in model.object_body_ids:
        element = elements[model.body_names[body]]
        radius, bottom, top = 0.0, np.inf, -np.inf
        for part in element["parts"]:
            offset = np.asarray(part.get("offset", (0.0, 0.0, 0.0)), dtype=np.float64)
            if part["shape"] == "box":
                half = 0.5 * np.asarray(part["size"], dtype=np.float64)
                across, up = float(np.hypot(half[0], half[1])), float(half[2])
            elif part["shape"] == "cylinder":
                across, up = float(part["radius"]), 0.5 * float(part["length"])
            elif part["shape"] == "sphere":
                across = up = float(part["radius"])
            else:
                raise InvalidArgumentError(f"push controller: object '{element['name']}' has a part of shape "
                                           f"'{part['shape']}'; expected box, cylinder or sphere")
            radius = max(radius, float(np.hypot(offset[0], offset[1])) + across)
            bottom, top = min(bottom, offset[2] - up), max(top, offset[2] + up)
        extents[body] = ObjectExtent(radius, -bottom, top)
    return extents


def grip_in_start_frame(batch: EnvBatch, observation: np.ndarray) -> np.ndarray:
    """The grip point in the episode's start frame, from the base-frame grip and the base's planar pose."""
    fields = batch.observation_fields
    grip = observation[fields["grip"]]
    x, y, cos_yaw, sin_yaw = observation[fields["base_pose"]]
    return np.array([x + cos_yaw * grip[0] - sin_yaw * grip[1], y + sin_yaw * grip[0] + cos_yaw * grip[1], grip[2]])


class PushController:
    """The controller for one batch's environments (their phases kept between actions)."""

    def __init__(self, model: Model, batch: EnvBatch, dofs: Sequence[str], scales: np.ndarray) -> None:
        if batch.task not in ("push", "push_clear") or batch.goal_size == 0:
            raise InvalidArgumentError("push controller: expected a goal-conditioned push batch")
        self.model, self.batch = model, batch
        self.acting = [model.dof_index(name) for name in dofs]
        self.travel = full_action_travel(model, dofs, scales)
        self.extents = object_extents(model)
        self.phases = ["above"] * batch.count
        # The same robot with its grip point moved back along the grip link's x (toward the wrist): held over the
        # grip point, it points the fingers down, so that the hand's own links stay above the table.
        offset = np.asarray(model.grip_offset) - np.array([HAND_AXIS_M, 0.0, 0.0])
        self.back = Model(model.robot_path, model.scene_path, drives=model.drives, actions=model.actions,
                          solver=model.solver, grip_link=model.body_names[model.grip_body_id], grip_offset=offset)

    def reset(self) -> None:
        self.phases = ["above"] * self.batch.count

    def actions(self, observations: np.ndarray) -> np.ndarray:
        objects = self.batch.task_objects()
        return np.stack([self._action(e, row, self.extents[int(objects[e])]) for e, row in enumerate(observations)])

    def _action(self, e: int, observation: np.ndarray, extent: ObjectExtent) -> np.ndarray:
        grip = grip_in_start_frame(self.batch, observation)
        centre = observation[self.batch.achieved_goal_slice]
        goal = observation[self.batch.desired_goal_slice]
        to_goal = (goal - centre)[:2]
        remaining = float(np.linalg.norm(to_goal))
        direction = to_goal / max(remaining, 1e-9)
        if remaining < HOLD_RADIUS_M:
            self.phases[e] = "hold"
        elif self.phases[e] == "hold" and remaining > RESUME_RADIUS_M:
            self.phases[e] = "above"
        if self.phases[e] == "hold":  # back off along the push, so that the drives' lag pushes no further
            return grip_action(self.model, self.batch, observation, self.acting, self.travel, grip,
                               grip - np.array([*(direction * BACK_OFF_M), 0.0]), APPROACH_GAIN)
        height = float(np.clip(0.5 * (extent.top_m + extent.bottom_m), PUSH_HEIGHT_MIN_M, PUSH_HEIGHT_MAX_M))
        push_z = centre[2] - extent.bottom_m + height
        behind = np.array([*(centre[:2] - direction * (extent.radius_m + STANDOFF_M)), push_z])
        above = np.array([*behind[:2], centre[2] + extent.top_m + CLEARANCE_M])
        relative = (grip - centre)[:2]
        along = float(relative @ direction)                      # < 0: behind the centre
        aside = float(abs(relative[0] * direction[1] - relative[1] * direction[0]))
        if self.phases[e] == "push" and (aside > LATERAL_LIMIT * max(extent.radius_m, LATERAL_FLOOR_M) or along > 0.0):
            self.phases[e] = "above"
        # Over the point behind it at any height clear of its top will do: the descent follows.
        if (self.phases[e] == "above" and np.linalg.norm((grip - above)[:2]) < ARRIVED_M
                and grip[2] > centre[2] + extent.top_m):
            self.phases[e] = "behind"
        # Behind it and low enough to meet it (the hand's own links may keep the grip point above the push height).
        if (self.phases[e] == "behind" and np.linalg.norm((grip - behind)[:2]) < ARRIVED_M
                and grip[2] < centre[2] + extent.top_m - CONTACT_BELOW_TOP_M):
            self.phases[e] = "push"
        if self.phases[e] == "push":
            # Never further ahead than where the object meets its goal: the push slows as it nears it.
            lead = min(PUSH_LEAD_M, remaining)
            target = np.array([*(centre[:2] - direction * extent.radius_m + direction * lead), push_z])
            gain = PUSH_GAIN
        else:
            target, gain = (above if self.phases[e] == "above" else behind), APPROACH_GAIN
        up = (self.back, target + np.array([0.0, 0.0, HAND_AXIS_M]), HAND_AXIS_WEIGHT)
        return grip_action(self.model, self.batch, observation, self.acting, self.travel, grip, target, gain, up)


def run_push_ceiling(model: Model, dofs: Sequence[str], seeds: Sequence[int], *, task: str = "push", steps: int = 50,
                     action_scales: Sequence[float] | None = None, threads: int = 1, sampler=None,
                     start_bank_size: int = 0, start_bank_seed: int = 0, **task_options) -> CeilingResult:
    """The controller on a push task (push or push_clear) from the episodes of the engine seeds `seeds` (one
    environment each; start_bank_size B > 0: from a bank of B starts from start_bank_seed), for `steps` actions;
    success and distances as the learners' evaluation reads them (the sparse reward's success at the episode's
    last step; an episode that failed early, its object fallen, is a failure)."""
    scales = np.ones(len(dofs)) if action_scales is None else np.asarray(action_scales, dtype=np.float64)
    batch = EnvBatch(model, len(seeds), task=task, reward_type="sparse", dofs=dofs, max_steps=steps,
                     num_threads=threads, sampler=sampler, action_scales=list(scales),
                     start_bank_size=start_bank_size, start_bank_seed=start_bank_seed, **task_options)
    controller = PushController(model, batch, dofs, scales)
    state, _ = batch.reset(list(seeds))
    start = np.linalg.norm(state[:, batch.achieved_goal_slice] - state[:, batch.desired_goal_slice], axis=1)
    success = np.zeros(len(seeds), bool)
    final = np.full(len(seeds), np.nan)
    ended = np.zeros(len(seeds), bool)  # an episode that failed early (the object fell) counts as it ended
    for _ in range(steps):
        result = batch.step(np.where(ended[:, None], 0.0, controller.actions(state)))
        state = result.observations
        now = (result.terminated | result.truncated) & ~ended
        success[now] = result.success[now]
        final[now] = np.linalg.norm(state[now][:, batch.achieved_goal_slice] - state[now][:, batch.desired_goal_slice],
                                    axis=1)
        ended |= now
    batch.close()
    return CeilingResult(success=success, final_distance_m=final, start_distance_m=start)
