"""The push task of scpcore.envs built on pybullet, as a pybullet user would write it: a gymnasium.Env over one
pybullet client (scpcore.bench.peers' PybulletPeer: the same URDF and scene, self-collision with scpcore's
never-colliding pairs excluded, velocity motors holding at the URDF effort, objects asleep at the start),
stepped by stepSimulation from Python, vectorised with gymnasium's SyncVectorEnv or AsyncVectorEnv.

The task follows scpcore's (cpp/src/envs/task.h): actions in [-1, 1] on the acting DOFs scale their velocity
limits, the others hold still, one action = 24 steps of 1/240 s; the observation is the same vector (acting DOFs'
q and qdot, gripper, object position and quaternion, goal, gripper - object, object - goal, all in the base frame);
reward -|object - goal|_xy - 0.1 |gripper - object|; success within 0.05 m; failure when the object drops 0.1 m;
truncation at max_steps. Start states come from scpcore's reach-start sampler (pybullet has none), drawn once and
restored with restoreState; the task object is the movable object nearest the gripper within 0.5 m; the goal lies
at a distance in goal_range_m in a random direction (without scpcore's check that it lies on the same surface)."""

from __future__ import annotations

import math
from typing import Any, Sequence

import gymnasium
import numpy as np
import scpcore
from gymnasium import spaces
from scpcore.bench.peers import STEPS_PER_ACTION, PybulletPeer, start_poses
from scpcore.engine.starts import START_DISTRIBUTIONS

APPROACH_WEIGHT = 0.1
SUCCESS_RADIUS = 0.05
OBJECT_MAX_DISTANCE = 0.5
FALL_DROP = 0.1


def reach_starts(model: scpcore.Model, count: int, first_seed: int = 0) -> np.ndarray:
    """count start states from scpcore's reach sampler that have a movable object within reach of the gripper."""
    world = scpcore.World(model)
    states = []
    seed = first_seed
    while len(states) < count:
        world.sample_start(seed, START_DISTRIBUTIONS["reach"])
        hand = world.body_pose(model.gripper_body_id)[:3]
        if np.linalg.norm(world.object_poses()[:, :3] - hand, axis=1).min() < OBJECT_MAX_DISTANCE:
            states.append(np.frombuffer(world.get_state(), np.uint8))
        seed += 1
    return np.stack(states)


class PybulletPushEnv(gymnasium.Env):
    metadata = {"render_modes": []}

    def __init__(self, dofs: Sequence[str], starts: np.ndarray, max_steps: int = 30,
                 goal_range_m: tuple[float, float] = (0.05, 0.10)) -> None:
        model = scpcore.Model("fetch", "apartment")
        self.peer = PybulletPeer(model)
        self.peer.prepare(start_poses(model, starts))
        p, c = self.peer.p, self.peer.client
        self.p, self.client = p, c
        self.acting = [model.dof_names.index(d) for d in dofs]
        self.acting_joints = [self.peer.joints[i] for i in self.acting]
        links = {p.getJointInfo(self.peer.robot, j, physicsClientId=c)[12].decode(): j
                 for j in range(p.getNumJoints(self.peer.robot, physicsClientId=c))}
        self.gripper = links[model.body_names[model.gripper_body_id]]
        self.inertial = p.getDynamicsInfo(self.peer.robot, -1, physicsClientId=c)[3:5]
        self.max_steps, self.goal_range = max_steps, goal_range_m
        k = len(self.acting)
        self.observation_space = spaces.Box(-np.inf, np.inf, (2 * k + 19,), np.float64)
        self.action_space = spaces.Box(-1.0, 1.0, (k,), np.float32)
        self.targets = np.zeros(len(self.peer.joints))
        self.start = self.object = 0
        self.goal = np.zeros(3)
        self.steps = 0
        self.start_z = 0.0

    def _base(self) -> tuple[Any, Any]:
        """The base link frame (pybullet reports the base by its inertial frame) and its inverse."""
        p, c = self.p, self.client
        com, orientation = p.getBasePositionAndOrientation(self.peer.robot, physicsClientId=c)
        frame = p.multiplyTransforms(com, orientation, *p.invertTransform(*self.inertial))
        return frame, p.invertTransform(*frame)

    def _hand(self) -> np.ndarray:
        p, c = self.p, self.client
        return np.array(p.getLinkState(self.peer.robot, self.gripper, computeForwardKinematics=True,
                                       physicsClientId=c)[4])

    def _observation(self) -> np.ndarray:
        p, c = self.p, self.client
        states = p.getJointStates(self.peer.robot, self.acting_joints, physicsClientId=c)
        _, to_base = self._base()
        in_base = lambda v: np.array(p.multiplyTransforms(*to_base, v, [0, 0, 0, 1])[0])
        hand = in_base(self._hand())
        position, orientation = p.getBasePositionAndOrientation(self.object, physicsClientId=c)
        object_position, object_orientation = p.multiplyTransforms(*to_base, position, orientation)
        object_position = np.array(object_position)
        goal = in_base(self.goal)
        return np.concatenate([[s[0] for s in states], [s[1] for s in states], hand, object_position,
                               object_orientation, goal, hand - object_position, object_position - goal])

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        p, c = self.p, self.client
        self.start = int(self.np_random.integers(len(self.peer.saved)))
        self.peer.restore(self.start)
        hand = self._hand()
        positions = np.array([p.getBasePositionAndOrientation(b, physicsClientId=c)[0] for b in self.peer.objects])
        nearest = int(np.argmin(np.linalg.norm(positions - hand, axis=1)))
        self.object = self.peer.objects[nearest]
        angle = self.np_random.uniform(-math.pi, math.pi)
        distance = self.np_random.uniform(*self.goal_range)
        self.goal = positions[nearest] + distance * np.array([math.cos(angle), math.sin(angle), 0.0])
        self.start_z = float(positions[nearest][2])
        self.steps = 0
        return self._observation(), {}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        p, c = self.p, self.client
        action = np.asarray(action, dtype=np.float64)
        if action.shape != self.action_space.shape or not np.all(np.isfinite(action)) or np.abs(action).max() > 1:
            raise ValueError(f"action: expected {self.action_space.shape} finite values in [-1, 1], got {action}")
        self.targets[:] = 0.0
        self.targets[self.acting] = action * self.peer.velocities[self.acting]
        p.setJointMotorControlArray(self.peer.robot, self.peer.joints, p.VELOCITY_CONTROL,
                                    targetVelocities=self.targets.tolist(), forces=self.peer.efforts,
                                    physicsClientId=c)
        for _ in range(STEPS_PER_ACTION):
            p.stepSimulation(physicsClientId=c)
        self.steps += 1
        hand = self._hand()
        position = np.array(p.getBasePositionAndOrientation(self.object, physicsClientId=c)[0])
        to_goal = float(np.linalg.norm((position - self.goal)[:2]))
        reward = -to_goal - APPROACH_WEIGHT * float(np.linalg.norm(hand - position))
        success = to_goal < SUCCESS_RADIUS
        terminated = success or position[2] < self.start_z - FALL_DROP
        truncated = not terminated and self.steps >= self.max_steps
        return self._observation(), reward, terminated, truncated, {"is_success": success}

    def close(self) -> None:
        self.peer.close()
