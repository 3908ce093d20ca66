"""A scripted reaching controller: what a policy through the same DOFs can reach on the same starts, the ceiling
the learners' gate is read against (issue 38). Before each action it takes the grip point's Jacobian with
respect to the acting DOFs from the robot file's forward kinematics at the observed joint positions (central
differences of Model.grip_point; a DOF that does not move the grip point in the base frame, a wheel, gets a zero
column and is held), turns it into the episode's start frame with the observed base yaw, and commands the damped
least-squares step toward the goal, as a fraction of each DOF's travel in one action, the whole action shrunk
(not clipped per DOF) to stay in [-1, 1]. No learning and no knowledge of the scene: a lower bound on what the
DOFs can do."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..engine.model import Model
from ..envs.batch import EnvBatch

DIFFERENCE = 1e-4  # rad or m: the forward-kinematics step of the Jacobian
DAMPING = 1e-3     # of the damped least squares, m^2
ACTION_DAMPING = 1e-4  # of the damped least squares in action units (m^2 per full action squared)
LIMIT_MARGIN = 0.02  # rad or m kept from a joint limit
GAIN = 0.5           # of the error commanded per action: the drives' ramps overshoot a full correction


@dataclass(frozen=True)
class WheeledBase:
    """A differential-drive base's wheels among the acting DOFs, read as the engine's diff-drive controller reads
    them: forward speed radius (right + left) / 2, turn rate radius (right - left) / track."""
    right: int    # positions in the acting DOFs
    left: int
    radius_m: float
    track_m: float

    def columns(self, cos_yaw: float, sin_yaw: float, base: np.ndarray, point: np.ndarray) -> np.ndarray:
        """(3, 2): d point / d (right, left) wheel angle in the start frame, for a point carried by the base."""
        forward = 0.5 * self.radius_m * np.array([cos_yaw, sin_yaw, 0.0])
        offset = point - base
        turn = self.radius_m / self.track_m * np.array([-offset[1], offset[0], 0.0])
        return np.stack([forward + turn, forward - turn], axis=1)


@dataclass
class CeilingResult:
    success: np.ndarray          # (starts,) bool, at the episode's last step (as the evaluation reads it)
    final_distance_m: np.ndarray  # (starts,)
    start_distance_m: np.ndarray  # (starts,)

    @property
    def rate(self) -> float:
        return float(self.success.mean())


def joint_positions(model: Model, observed: np.ndarray) -> np.ndarray:
    """Every DOF's position from the observation's joint_positions part (continuous joints as cos, sin)."""
    q = np.empty(model.dof_count)
    i = 0
    for d, dof in enumerate(model.dofs):
        if dof.type == "continuous":
            q[d] = np.arctan2(observed[i + 1], observed[i])
            i += 2
        else:
            q[d] = observed[i]
            i += 1
    return q


def grip_jacobian(model: Model, q: np.ndarray, acting: Sequence[int]) -> np.ndarray:
    """(3, len(acting)): d grip point / d q of the acting DOFs, in the root frame, by central differences."""
    columns = []
    for d in acting:
        ahead, behind = q.copy(), q.copy()
        ahead[d] += DIFFERENCE
        behind[d] -= DIFFERENCE
        columns.append((model.grip_point(ahead) - model.grip_point(behind)) / (2 * DIFFERENCE))
    return np.stack(columns, axis=1)


def grip_action(model: Model, batch: EnvBatch, observation: np.ndarray, acting: Sequence[int], travel: np.ndarray,
                grip: np.ndarray, target: np.ndarray, gain: float = GAIN,
                others: Sequence[tuple[Model, np.ndarray, float]] = (), base: WheeledBase | None = None,
                in_action_units: bool = False) -> np.ndarray:
    """One environment's action moving the grip point (grip, in the episode's start frame) toward target (start
    frame): travel is each acting DOF's displacement under a full action (scale x velocity limit x action time).
    The drives' lag (travel commanded but not made yet) counts as made; a DOF whose step would cross its joint
    limit is dropped from the solve. others: (a model whose grip point is another point of the hand, that point's
    target in the start frame, its weight) each, solved with it, which set the hand's orientation. base: the
    wheels move every point through the base (otherwise they do not move the grip point in the base frame, and
    are held). in_action_units: the least-norm step in actions rather than in joint units, so that a slow DOF
    (the torso's 1 cm per action) is not the one that takes a move and shrinks the whole action with it."""
    fields = batch.observation_fields
    q = joint_positions(model, observation[fields["joint_positions"]])
    lag = observation[fields["drive_lags"]]
    x, y, cos_yaw, sin_yaw = observation[fields["base_pose"]]
    origin = np.array([x, y, 0.0])
    yaw = np.array([[cos_yaw, -sin_yaw, 0.0], [sin_yaw, cos_yaw, 0.0], [0.0, 0.0, 1.0]])
    heading = q + lag  # where the drives are going

    def start_frame_jacobian(hand: Model, point: np.ndarray) -> np.ndarray:
        jacobian = yaw @ grip_jacobian(hand, heading, acting)
        if base is not None:
            jacobian[:, [base.right, base.left]] = base.columns(cos_yaw, sin_yaw, origin, point)
        return jacobian

    jacobian = start_frame_jacobian(model, grip)
    error = gain * (target - grip) - jacobian @ lag[list(acting)]
    for other, other_target, weight in others:
        other_now = yaw @ other.grip_point(q) + origin
        other_jacobian = start_frame_jacobian(other, other_now)
        other_error = gain * (other_target - other_now) - other_jacobian @ lag[list(acting)]
        jacobian = np.vstack([jacobian, weight * other_jacobian])
        error = np.concatenate([error, weight * other_error])
    units = travel if in_action_units else np.ones(len(acting))
    damping = ACTION_DAMPING if in_action_units else DAMPING
    free = np.ones(len(acting), bool)
    for _ in range(len(acting)):
        used = jacobian * free * units
        step = units * (used.T @ np.linalg.solve(used @ used.T + damping * np.eye(len(error)), error))
        crossing = [i for i, d in enumerate(acting) if free[i] and model.dofs[d].has_limits and not
                    model.dofs[d].lower + LIMIT_MARGIN <= heading[d] + step[i] <= model.dofs[d].upper - LIMIT_MARGIN]
        if not crossing:
            break
        free[crossing] = False
    action = step / travel
    largest = np.abs(action).max()
    return action / largest if largest > 1.0 else action


def controller_action(model: Model, batch: EnvBatch, observation: np.ndarray, acting: Sequence[int],
                      travel: np.ndarray) -> np.ndarray:
    """The reach controller's action: the grip point (reach_point's achieved goal) toward the desired goal."""
    return grip_action(model, batch, observation, acting, travel, observation[batch.achieved_goal_slice],
                       observation[batch.desired_goal_slice])


def full_action_travel(model: Model, dofs: Sequence[str], scales: np.ndarray) -> np.ndarray:
    """Each acting DOF's displacement under one full action: scale x velocity limit x the action's duration."""
    acting = [model.dof_index(name) for name in dofs]
    return scales * np.array([model.dofs[d].max_velocity for d in acting]) * model.physics_dt * model.steps_per_action


def run_ceiling(model: Model, dofs: Sequence[str], seeds: Sequence[int], *, task: str = "reach_point",
                steps: int = 50, action_scales: Sequence[float] | None = None, threads: int = 1,
                sampler=None, start_bank_size: int = 0, start_bank_seed: int = 0) -> CeilingResult:
    """The controller from the fresh starts of the engine seeds `seeds` (one environment each; start_bank_size 1:
    from the fixed start of seed start_bank_seed with each seed's goal), for `steps` actions; success and
    distances as the learners' evaluation reads them."""
    scales = np.ones(len(dofs)) if action_scales is None else np.asarray(action_scales, dtype=np.float64)
    batch = EnvBatch(model, len(seeds), task=task, reward_type="sparse", dofs=dofs, max_steps=steps,
                     num_threads=threads, sampler=sampler, action_scales=list(scales),
                     start_bank_size=start_bank_size, start_bank_seed=start_bank_seed)
    acting = [model.dof_index(name) for name in dofs]
    travel = full_action_travel(model, dofs, scales)
    state, _ = batch.reset(list(seeds))
    start = np.linalg.norm(state[:, batch.achieved_goal_slice] - state[:, batch.desired_goal_slice], axis=1)
    for _ in range(steps):
        actions = np.stack([controller_action(model, batch, row, acting, travel) for row in state])
        result = batch.step(actions)
        state = result.observations
    final = np.linalg.norm(state[:, batch.achieved_goal_slice] - state[:, batch.desired_goal_slice], axis=1)
    batch.close()
    return CeilingResult(success=result.success.copy(), final_distance_m=final, start_distance_m=start)
