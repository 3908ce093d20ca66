"""A scripted pushing controller: what a policy through the same DOFs can do on the push task, the ceiling its
learners are read against (issue 48). It knows the scene (the task object's extent from the scene file) and
moves the grip point with the reach controller's damped least squares (scpcore.rl.ceiling.grip_action), with two
more points of the hand solved beside it: one HAND_AXIS_M up the grip link holds the hand pointing down, one
HAND_SIDE_M across the palm holds the palm's broad face (and the two fingers, 8.7 cm apart, which keep a mug or a
glass between them) across the push. Its phases, replanned every action from the observed object and goal:

- start: a hand already low in the lane behind the object goes down to the push; any other low hand lifts first;
- lift: straight up to CLEARANCE_M over the object's top, so that the hand never sweeps through the object;
- over: above the point behind the object (seen from the goal, STANDOFF_M beyond its bounding circle);
- down: to that point at the push height (half the object's height, the fingertips at least TIP_CLEARANCE_M
  off the top it stands on, at most PUSH_HEIGHT_MAX_M above its base);
- push: along the object-to-goal line at most PUSH_SPEED_M per action (slowing as the object nears its goal),
  steered back onto the line through the object's centre; an object that turns out of the lane (more than
  LATERAL_LIMIT x its radius, or LATERAL_FLOOR_M, to the side, or the hand past its centre) sends the hand up
  and round again;
- hold: within HOLD_RADIUS_M of the goal the hand backs off along the push (the drives' lag would carry it
  on), and pushes again if the object ends up more than RESUME_RADIUS_M off its goal.
The wheels are held. No learning: a lower bound on what the DOFs can do."""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..engine.model import Model
from ..envs.batch import EnvBatch
from ..errors import InvalidArgumentError
from .ceiling import CeilingResult, full_action_travel, grip_action, joint_positions

STANDOFF_M = 0.07        # the grip point's distance from the object's bounding circle where a push starts: the
                         # palm's half depth (3.5 cm, its face toward the push) and 3.5 cm of air
CLEARANCE_M = 0.06       # over the object's top when the hand goes over it
FINGERTIPS_M = 0.03      # how far the fingertips reach below the grip point with the hand pointing down (Fetch)
TIP_CLEARANCE_M = 0.03  # kept between the fingertips and the top the object stands on (they would catch on it)
PUSH_HEIGHT_MAX_M = 0.10  # above the object's base
PUSH_SPEED_M = 0.02      # the most the push moves the hand per action (0.2 m/s: the object slides, is not thrown)
PUSH_SLOWING = 0.5       # of the object's remaining distance per action, below PUSH_SPEED_M
LATERAL_GAIN = 0.7       # of the hand's offset from the line through the object's centre, corrected per action
HOLD_RADIUS_M = 0.015    # the object this near its goal (horizontally): hold (the success radius is 0.05)
RESUME_RADIUS_M = 0.035  # a held object this far off its goal again: push again
BACK_OFF_M = 0.02        # holding, the hand backs this far off along the push
ARRIVED_M = 0.02         # a waypoint this near is reached
CONTACT_BELOW_TOP_M = 0.015  # behind the object, the grip point this far below its top meets it
LATERAL_LIMIT = 0.6      # of the object's radius: farther to the side of the push line, leave it and go round
LATERAL_FLOOR_M = 0.04   # the radius that limit takes for a narrower object
NEAR_M = 0.04            # a low hand this near the object's bounding circle lifts before it moves across
APPROACH_GAIN = 0.8      # of the error per action on the way to the push
HAND_AXIS_M = 0.10       # a second point of the hand this far behind the grip point along the grip link's x
HAND_AXIS_WEIGHT = 0.5   # of that point's error beside the grip point's: the hand is held pointing down
HAND_SIDE_M = 0.05       # a third point this far along the grip link's y (across the palm, from finger to finger)
HAND_SIDE_WEIGHT = 0.5   # held across the push: the palm's broad face (13 cm) pushes, not its narrow edge
PHASES = ("start", "lift", "over", "down", "push", "hold")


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


def in_start_frame(batch: EnvBatch, observation: np.ndarray, point: np.ndarray) -> np.ndarray:
    """A point given in the base frame, in the episode's start frame (from the observed planar base pose)."""
    x, y, cos_yaw, sin_yaw = observation[batch.observation_fields["base_pose"]]
    return np.array([x + cos_yaw * point[0] - sin_yaw * point[1], y + sin_yaw * point[0] + cos_yaw * point[1],
                     point[2]])


def grip_in_start_frame(batch: EnvBatch, observation: np.ndarray) -> np.ndarray:
    """The grip point in the episode's start frame, from the observation's base-frame grip."""
    return in_start_frame(batch, observation, observation[batch.observation_fields["grip"]])


class PushController:
    """The controller for one batch's environments (their phases kept between actions)."""

    def __init__(self, model: Model, batch: EnvBatch, dofs: Sequence[str], scales: np.ndarray) -> None:
        if batch.task not in ("push", "push_clear") or batch.goal_size == 0:
            raise InvalidArgumentError("push controller: expected a goal-conditioned push batch")
        self.model, self.batch = model, batch
        self.acting = [model.dof_index(name) for name in dofs]
        self.travel = full_action_travel(model, dofs, scales)
        self.extents = object_extents(model)
        self.phases = ["start"] * batch.count
        # The same robot with its grip point moved back along the grip link's x (toward the wrist): held over the
        # grip point, it points the fingers down, so that the hand's own links stay above the table.
        offset = np.asarray(model.grip_offset) - np.array([HAND_AXIS_M, 0.0, 0.0])
        self.back = self._hand_point(offset)
        self.side = self._hand_point(np.asarray(model.grip_offset) + np.array([0.0, HAND_SIDE_M, 0.0]))

    def _hand_point(self, offset: np.ndarray) -> Model:
        """The same robot with its grip point at offset in the grip link's frame."""
        model = self.model
        return Model(model.robot_path, model.scene_path, drives=model.drives, actions=model.actions,
                     solver=model.solver, grip_link=model.body_names[model.grip_body_id], grip_offset=offset)

    def reset(self) -> None:
        self.phases = ["start"] * self.batch.count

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
        # At half the object's height, but with the fingertips off the top it stands on.
        height = min(max(0.5 * (extent.top_m + extent.bottom_m), FINGERTIPS_M + TIP_CLEARANCE_M), PUSH_HEIGHT_MAX_M)
        push_z = centre[2] - extent.bottom_m + height
        top_z = centre[2] + extent.top_m
        behind = np.array([*(centre[:2] - direction * (extent.radius_m + STANDOFF_M)), push_z])
        over = np.array([*behind[:2], top_z + CLEARANCE_M])
        relative = (grip - centre)[:2]
        along = float(relative @ direction)  # < 0: behind the centre
        aside = relative - along * direction  # from the push line through the centre
        low = grip[2] < top_z + 0.01
        in_lane = float(np.linalg.norm(aside)) < LATERAL_LIMIT * max(extent.radius_m, LATERAL_FLOOR_M)
        phase = self.phases[e]
        if phase == "start":  # from the lane behind the object straight to the push; otherwise up first
            phase = "down" if low and in_lane and along < -extent.radius_m else "lift" if low else "over"
        if remaining < HOLD_RADIUS_M:
            phase = "hold"
        elif phase == "hold" and remaining > RESUME_RADIUS_M:
            phase = "push" if low and in_lane and along < 0.0 else "lift"
        if phase == "push" and not (in_lane and along < 0.0):  # the object turned away: go round, over it
            phase = "lift"
        if phase == "lift" and grip[2] > top_z + 0.5 * CLEARANCE_M:
            phase = "over"
        if phase == "over" and np.linalg.norm((grip - over)[:2]) < ARRIVED_M and grip[2] > top_z:
            phase = "down"
        if (phase == "down" and np.linalg.norm((grip - behind)[:2]) < ARRIVED_M
                and grip[2] < top_z - CONTACT_BELOW_TOP_M):
            phase = "push"
        self.phases[e] = phase
        gain = APPROACH_GAIN
        if phase == "hold":  # back off along the push while the hand is at the object, so that it goes no further
            near = np.linalg.norm(relative) < extent.radius_m + BACK_OFF_M
            target = grip - np.array([*(direction * (BACK_OFF_M if near else 0.0)), 0.0])
        elif phase == "push":  # along the line at a bounded speed, steered back onto the line through the centre
            speed = min(PUSH_SPEED_M, PUSH_SLOWING * remaining)
            target = np.array([*(grip[:2] + direction * speed - LATERAL_GAIN * aside), push_z])
            gain = 1.0
        elif phase == "lift":  # straight up, so that the hand does not sweep through the object
            target = np.array([grip[0], grip[1], top_z + CLEARANCE_M])
        else:
            target = over if phase == "over" else behind
        up = (self.back, target + np.array([0.0, 0.0, HAND_AXIS_M]), HAND_AXIS_WEIGHT)
        # Across the push, on whichever side the palm's y now points (a half turn of the wrist gains nothing).
        across = np.array([-direction[1], direction[0], 0.0])
        q = joint_positions(self.model, observation[self.batch.observation_fields["joint_positions"]])
        if (in_start_frame(self.batch, observation, self.side.grip_point(q)) - grip) @ across < 0.0:
            across = -across
        side = (self.side, target + HAND_SIDE_M * across, HAND_SIDE_WEIGHT)
        return grip_action(self.model, self.batch, observation, self.acting, self.travel, grip, target, gain,
                           (up, side))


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
