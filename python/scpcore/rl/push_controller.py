"""A scripted pushing controller: what a policy through the same DOFs can do on the push task, the ceiling its
learners are read against (issue 48). It knows the scene (the task object's extent from the scene file) and
moves the grip point with the reach controller's damped least squares (scpcore.rl.ceiling.grip_action), solved in
action units, with the wheels moving the hand through the base (the robot's drive description gives their radius
and track) and two more points of the hand solved beside the grip point: one HAND_AXIS_M up the grip link,
held behind the grip point along the push (HAND_PITCH_DEG above level), points the hand along the push; one
HAND_SIDE_M across the palm, held above or below it, stands the fingers one over the other. The lower fingertip then pushes, at
CONTACT_HEIGHT_M over the top the object stands on, low enough that a tall glass slides rather than tips, and
nothing of the hand passes over a narrow object to push it high (Fetch's fixed fingers are 8.7 cm apart: with
them side by side a mug or a glass goes between them to the palm; with the hand pointing down, the palm, which
is wider than the fingers, meets a tall object first, at least 6 cm up). Its phases, replanned every action from
the observed object and goal:

- start: a hand already low in the lane behind the object goes down to the push; any other low hand lifts first;
- lift: straight up to CLEARANCE_M over the object's top, so that the hand never sweeps through the object
  (from below the top the object stands on, out toward the robot first);
- over: above the point behind the object (seen from the goal, STANDOFF_M beyond its bounding circle);
- down: to that point at the push height;
- push: along the object-to-goal line at most PUSH_SPEED_M per action (slowing as the object nears its goal),
  steered back onto the line through the object's centre by at most LATERAL_STEP_M per action; an object that
  turns out of the lane (more than LATERAL_LIMIT x its radius, or LATERAL_FLOOR_M, to the side, or the fingertip
  past its centre) is held where it is if it is within NEAR_GOAL_M of its goal, and otherwise left: the hand
  retreats from it and goes down behind it again (or, from beside it, up and round);
- hold: within HOLD_RADIUS_M of the goal every DOF holds still, the hand first backing off along the push if it
  is at the object, and pushes again if the object ends up more than RESUME_RADIUS_M off its goal.
No learning: a lower bound on what the DOFs can do. The hand's geometry is Fetch's (fetch.urdf)."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from ..engine.model import Model
from ..envs.batch import EnvBatch
from ..errors import InvalidArgumentError
from .ceiling import CeilingResult, WheeledBase, full_action_travel, grip_action, joint_positions

# The hand, from fetch.urdf: the fingers reach 3 cm ahead of the grip point (their boxes x in [0, 0.06], the grip
# point at x = 0.03) and stand 5.04 cm to either side of it along the grip link's y.
FINGERTIP_AHEAD_M = 0.03
FINGER_OFFSET_M = 0.0504
CONTACT_HEIGHT_M = 0.045  # the lower fingertip's centre over the top the object stands on (a glass 7 cm wide
                          # tips when pushed above about 5.5 cm: its radius over the contacts' friction, 0.64)
STANDOFF_M = 0.06        # the grip point's distance from the object's bounding circle where a push starts: the
                         # fingertips' 3 cm and 3 cm of air
CLEARANCE_M = 0.10       # the grip point over the object's top when the hand goes over it: the lower finger and
                         # the palm, 7 cm below it, clear the top
PUSH_SPEED_M = 0.02      # the most the push moves the hand per action (0.2 m/s: the object slides, is not thrown)
PUSH_SLOWING = 0.5       # of the object's remaining distance per action, below PUSH_SPEED_M
LATERAL_GAIN = 0.7       # of the hand's offset from the line through the object's centre, corrected per action
LATERAL_STEP_M = 0.01    # at most this much per action, so that the hand does not swing into the object
HOLD_RADIUS_M = 0.025    # the object this near its goal (horizontally): hold (the success radius is 0.05)
RESUME_RADIUS_M = 0.035  # a held object this far off its goal again: push again
NEAR_GOAL_M = 0.045      # an object that leaves the lane this near its goal is held, not gone round
BACK_OFF_M = 0.02        # holding, the hand backs this far off along the push
ARRIVED_M = 0.02         # a waypoint this near is reached
CONTACT_BELOW_TOP_M = 0.015  # behind the object, the lower fingertip this far below its top meets it
RETREAT_M = 0.05         # leaving an object, the hand first moves this far clear of its bounding circle
RETREAT_STEP_M = 0.03    # per action
OUT_STEP_M = 0.04        # per action, out from under the top the object stands on
LATERAL_LIMIT = 0.6      # of the object's radius: farther to the side of the push line, leave it
LATERAL_FLOOR_M = 0.04   # the radius that limit takes for a narrower object
APPROACH_GAIN = 0.8      # of the error per action on the way to the push
HAND_AXIS_M = 0.10       # a second point of the hand this far behind the grip point along the grip link's x
HAND_AXIS_WEIGHT = 0.5   # of that point's error beside the grip point's: the hand is held along the push
HAND_PITCH_DEG = 15.0    # that point this far above level: the wrist, 30 cm behind the fingertips, rides higher
                         # over what stands behind the object
HAND_SIDE_M = 0.05       # a third point this far along the grip link's y (from finger to finger)
HAND_SIDE_WEIGHT = 1.0   # held straight above or below the grip point: the fingers one over the other
PHASES = ("start", "lift", "over", "down", "push", "retreat", "hold")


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


def wheeled_base(model: Model, dofs: Sequence[str]) -> WheeledBase | None:
    """The base's wheels among dofs, from the robot's drive description (<robot>.drives.json, its "real" profile's
    diff-drive base: the controller's wheel radius and track); None where it has none or a wheel does not act."""
    path = Path(model.robot_path).with_suffix(".drives.json")
    if not path.exists():
        return None
    base = json.loads(path.read_text()).get("real", {}).get("base")
    if not base or base.get("type") != "diff_drive":
        return None
    names = list(dofs)
    if base["right_joint"] not in names or base["left_joint"] not in names:
        return None
    return WheeledBase(names.index(base["right_joint"]), names.index(base["left_joint"]), float(base["wheel_radius"]),
                       float(base["track"]))


class PushController:
    """The controller for one batch's environments (their phases kept between actions)."""

    def __init__(self, model: Model, batch: EnvBatch, dofs: Sequence[str], scales: np.ndarray) -> None:
        if batch.task not in ("push", "push_clear") or batch.goal_size == 0:
            raise InvalidArgumentError("push controller: expected a goal-conditioned push batch")
        self.model, self.batch = model, batch
        self.acting = [model.dof_index(name) for name in dofs]
        self.travel = full_action_travel(model, dofs, scales)
        self.extents = object_extents(model)
        self.base = wheeled_base(model, dofs)
        self.phases = ["start"] * batch.count
        # The same robot with its grip point moved back along the grip link's x (toward the wrist), and moved
        # along its y (toward a finger): held behind and above the grip point, they set the hand's orientation.
        self.back = self._hand_point(np.asarray(model.grip_offset) - np.array([HAND_AXIS_M, 0.0, 0.0]))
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

    def _phase(self, phase: str, *, low: bool, in_lane: bool, along: float, behind_it: bool, remaining: float,
               radius: float, clear_of_it: bool, grip_z: float, top_z: float, at_over: bool,
               at_behind: bool) -> str:
        """The next phase from the current one and where the hand is (along: the lower fingertip's place along the
        push from the object's centre, < 0 behind it)."""
        if phase == "start":  # from the lane behind the object straight to the push; otherwise up first
            phase = "down" if low and in_lane and along < -radius else "lift" if low else "over"
        if remaining < HOLD_RADIUS_M:
            phase = "hold"
        elif phase == "hold" and remaining > RESUME_RADIUS_M:
            phase = "push" if low and in_lane and behind_it else "retreat" if low else "lift"
        if phase == "push" and not (in_lane and behind_it):  # the object turned out of the lane
            phase = "hold" if remaining < NEAR_GOAL_M else "retreat"
        if phase == "retreat" and clear_of_it:  # behind it: down to the push again; beside it: round, over it
            phase = "down" if low and along < -radius - 0.01 else "lift"
        if phase == "lift" and grip_z > top_z + CLEARANCE_M - 0.015:
            phase = "over"
        if phase == "over" and at_over:
            phase = "down"
        if phase == "down" and at_behind:
            phase = "push"
        return phase

    def _action(self, e: int, observation: np.ndarray, extent: ObjectExtent) -> np.ndarray:
        grip = self.batch.grip_in_start_frame(observation)
        fingertip_z = grip[2] - FINGER_OFFSET_M  # the lower finger's
        centre = observation[self.batch.achieved_goal_slice]
        goal = observation[self.batch.desired_goal_slice]
        to_goal = (goal - centre)[:2]
        remaining = float(np.linalg.norm(to_goal))
        direction = to_goal / max(remaining, 1e-9)
        support_z = centre[2] - extent.bottom_m
        push_z = support_z + CONTACT_HEIGHT_M + FINGER_OFFSET_M
        top_z = centre[2] + extent.top_m
        behind = np.array([*(centre[:2] - direction * (extent.radius_m + STANDOFF_M)), push_z])
        over = np.array([*behind[:2], top_z + CLEARANCE_M])
        relative = (grip - centre)[:2]
        grip_along = float(relative @ direction)
        aside = relative - grip_along * direction  # from the push line through the centre
        along = grip_along + FINGERTIP_AHEAD_M
        low = fingertip_z < top_z + 0.01
        in_lane = float(np.linalg.norm(aside)) < LATERAL_LIMIT * max(extent.radius_m, LATERAL_FLOOR_M)
        q = joint_positions(self.model, observation[self.batch.observation_fields["joint_positions"]])
        pitch = np.radians(HAND_PITCH_DEG)
        hand_back = np.array([*(-np.cos(pitch) * direction), np.sin(pitch)])  # the hand's axis, back to the wrist
        toward_finger = self.batch.in_start_frame(observation, self.side.grip_point(q)) - grip
        phase = self._phase(
            self.phases[e], low=low, in_lane=in_lane, along=along, behind_it=along < 0.0, remaining=remaining,
            radius=extent.radius_m,
            clear_of_it=not (low and np.linalg.norm(relative) < extent.radius_m + RETREAT_M),
            grip_z=grip[2], top_z=top_z, at_over=np.linalg.norm((grip - over)[:2]) < ARRIVED_M and grip[2] > top_z,
            at_behind=(np.linalg.norm((grip - behind)[:2]) < ARRIVED_M
                       and fingertip_z < top_z - CONTACT_BELOW_TOP_M))
        self.phases[e] = phase
        gain = APPROACH_GAIN
        at_object = np.linalg.norm(relative) < extent.radius_m + BACK_OFF_M
        if phase == "hold":  # back off along the push while the hand is at the object, so that it goes no further
            if not at_object:
                return np.zeros(len(self.acting))
            target = grip - np.array([*(direction * BACK_OFF_M), 0.0])
        elif phase == "push":  # along the line at a bounded speed, steered back onto the line through the centre
            speed = min(PUSH_SPEED_M, PUSH_SLOWING * remaining)
            lateral = LATERAL_GAIN * aside
            lateral *= min(1.0, LATERAL_STEP_M / max(float(np.linalg.norm(lateral)), 1e-12))
            target = np.array([*(grip[:2] + direction * speed - lateral), push_z])
            gain = 1.0
        elif phase == "retreat":  # straight away from the object's centre, at the push height
            away = relative / max(float(np.linalg.norm(relative)), 1e-9)
            target = np.array([*(grip[:2] + RETREAT_STEP_M * away), push_z])
        elif phase == "lift" and fingertip_z < support_z:  # under the top it stands on: out toward the robot
            toward = observation[self.batch.observation_fields["base_pose"]][:2] - grip[:2]
            toward /= max(float(np.linalg.norm(toward)), 1e-9)
            target = np.array([*(grip[:2] + OUT_STEP_M * toward), grip[2] + 0.02])
        elif phase == "lift":  # straight up, so that the hand does not sweep through the object
            target = np.array([grip[0], grip[1], top_z + CLEARANCE_M])
        else:
            target = over if phase == "over" else behind
        pointing = (self.back, target + HAND_AXIS_M * hand_back, HAND_AXIS_WEIGHT)
        # The fingers one over the other, whichever way up the palm's y now points (a half turn gains nothing).
        finger_axis = np.array([0.0, 0.0, 1.0 if toward_finger[2] >= 0.0 else -1.0])
        upright = (self.side, target + HAND_SIDE_M * finger_axis, HAND_SIDE_WEIGHT)
        # Holding, the base stays where it is: the hand backs off with the arm alone.
        return grip_action(self.model, self.batch, observation, self.acting, self.travel, grip, target, gain,
                           (pointing, upright), base=None if phase == "hold" else self.base, in_action_units=True)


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
