"""Physics sanity as a researcher would check it: signs of actions, limits, pushing, resting."""

from __future__ import annotations

import numpy as np
import pytest
import scpcore
from conftest import single_dof_actions


def yaw(pose: np.ndarray) -> float:
    x, y, z, w = pose[3:]
    return float(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))


@pytest.fixture()
def floor_world() -> scpcore.World:
    return scpcore.World(scpcore.Model("fetch", None))


def test_wheels_forward_drive_forward_and_opposite_wheels_turn_left(floor_world: scpcore.World) -> None:
    start = floor_world.body_pose("base_link")
    forward = np.zeros(10)
    forward[:2] = 1.0
    for _ in range(10):
        floor_world.step(forward)
    moved = floor_world.body_pose("base_link")
    assert moved[0] - start[0] > 0.3 and abs(moved[1] - start[1]) < 0.05
    turn = np.zeros(10)
    turn[:2] = [1.0, -1.0]  # right wheel forward, left back: counter-clockwise
    for _ in range(5):
        floor_world.step(turn)
    assert yaw(floor_world.body_pose("base_link")) - yaw(moved) > 0.3


def test_negative_wheel_actions_drive_backwards(floor_world: scpcore.World) -> None:
    start = floor_world.body_pose("base_link")
    backward = np.zeros(10)
    backward[:2] = -1.0
    for _ in range(10):
        floor_world.step(backward)
    assert floor_world.body_pose("base_link")[0] - start[0] < -0.3


def test_torso_lift_raises_the_camera_and_stops_at_its_limit(floor_world: scpcore.World) -> None:
    model = floor_world.model
    camera = model.camera_body_id
    z0 = floor_world.body_pose(camera)[2]
    for _ in range(10):
        floor_world.step(single_dof_actions(model, "torso_lift_joint", 1.0))
    assert floor_world.body_pose(camera)[2] - z0 == pytest.approx(0.1, abs=0.01)
    for _ in range(50):
        floor_world.step(single_dof_actions(model, "torso_lift_joint", 1.0))
    assert floor_world.joint_positions()[2] == pytest.approx(model.dofs[2].upper, abs=0.005)
    for _ in range(60):
        floor_world.step(single_dof_actions(model, "torso_lift_joint", -1.0))
    assert floor_world.joint_positions()[2] == pytest.approx(model.dofs[2].lower, abs=0.005)


def test_an_arm_sweep_moves_the_object_on_the_table(table_model: scpcore.Model) -> None:
    world = scpcore.World(table_model)
    before = world.body_pose("box")
    for _ in range(6):
        world.step(single_dof_actions(table_model, "shoulder_pan_joint", 1.0))
    assert np.linalg.norm(world.body_pose("box")[:3] - before[:3]) > 0.03


def test_an_idle_apartment_stays_still_for_ten_seconds(apartment: scpcore.Model) -> None:
    world = scpcore.World(apartment)
    world.sample_start(4)
    objects, joints = world.object_poses(), world.joint_positions()
    for _ in range(100):
        world.step(np.zeros(10))
    assert np.abs(world.object_poses()[:, :3] - objects[:, :3]).max() < 1e-3
    assert np.abs(world.joint_positions() - joints).max() < 1e-3
