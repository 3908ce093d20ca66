"""The Python front: what a Model reports, and the handles' life cycle."""

from __future__ import annotations

import numpy as np
import pytest
import scpcore

FETCH_DOFS = [
    "r_wheel_joint", "l_wheel_joint", "torso_lift_joint", "shoulder_pan_joint", "shoulder_lift_joint",
    "upperarm_roll_joint", "elbow_flex_joint", "forearm_roll_joint", "wrist_flex_joint", "wrist_roll_joint",
]


def test_fetch_exposes_its_ten_dofs_with_reference_limits(apartment: scpcore.Model) -> None:
    assert apartment.dof_names == FETCH_DOFS
    torso = apartment.dofs[2]
    assert torso.type == "prismatic" and torso.has_limits
    assert (torso.lower, torso.upper, torso.max_velocity, torso.max_effort) == (0.0, 0.38615, 0.1, 450.0)
    assert apartment.dofs[0].type == "continuous" and apartment.dofs[0].max_velocity == 17.4
    assert apartment.dofs[5].type == "continuous"  # upperarm roll has no limits


def test_apartment_counts_rooms_furniture_and_objects(apartment: scpcore.Model) -> None:
    categories = apartment.body_categories
    assert apartment.room_count >= 3
    assert categories.count("furniture") >= 10
    assert categories.count("object") == apartment.object_count >= 20
    assert apartment.body_names[apartment.camera_body_id] == "eyes"
    assert all(apartment.body_kinds[b] == "movable" for b in apartment.object_body_ids)


def test_names_and_ids_round_trip(apartment: scpcore.Model) -> None:
    for name in ("base_link", "gripper_link", "floor", "sofa", "mug_blue"):
        assert apartment.body_names[apartment.body_id(name)] == name
    assert apartment.dof_index("elbow_flex_joint") == 6


def test_world_reports_poses_and_joints(apartment: scpcore.Model) -> None:
    with scpcore.World(apartment) as world:
        world.sample_start(0)
        assert world.joint_positions().shape == (10,)
        assert np.abs(world.joint_velocities()).max() < 1e-3  # settled (rad/s, m/s)
        poses = world.object_poses()
        assert poses.shape == (apartment.object_count, 7)
        np.testing.assert_allclose(np.linalg.norm(poses[:, 3:], axis=1), 1.0, atol=1e-9)
        assert np.array_equal(world.body_pose("mug_blue"), poses[apartment.object_names.index("mug_blue")])
        assert world.time == 0.0
        world.step(np.zeros(10))
        assert world.time == pytest.approx(0.1)


def test_close_is_idempotent_and_use_after_close_is_a_clear_error(apartment: scpcore.Model) -> None:
    world = scpcore.World(apartment)
    world.close()
    world.close()
    with pytest.raises(scpcore.InvalidArgumentError, match="after close"):
        world.step(np.zeros(10))


def test_a_world_keeps_working_after_its_model_is_closed() -> None:
    model = scpcore.Model("fetch", None)
    world = scpcore.World(model)
    model.close()
    world.step(np.full(10, 0.5))
    assert world.joint_positions()[2] > 0.0


def test_dof_subset_selects_and_orders_the_action_space() -> None:
    model = scpcore.Model("fetch", None, dofs=["wrist_roll_joint", "torso_lift_joint"])
    assert model.dof_names == ["wrist_roll_joint", "torso_lift_joint"]
    world = scpcore.World(model)
    world.step([0.0, 1.0])
    assert world.joint_positions()[1] == pytest.approx(0.01, abs=2e-3)


def test_the_model_lists_the_robot_link_pairs_that_never_collide() -> None:
    model = scpcore.Model("fetch", "apartment")
    named = {(model.body_names[a], model.body_names[b]) for a, b in model.never_colliding_link_pairs}
    # touching in the zero pose
    assert {("torso_fixed_link", "shoulder_pan_link"), ("torso_lift_link", "shoulder_lift_link")} <= named
    # on the two sides of the torso joint: the base, and the torso_fixed_link riding on it
    assert {("base_link", "torso_lift_link"), ("torso_fixed_link", "torso_lift_link")} <= named
    # links several joints apart may collide
    assert ("shoulder_pan_link", "gripper_link") not in named and ("gripper_link", "shoulder_pan_link") not in named
    assert all(a < b <= model.robot_link_count for a, b in model.never_colliding_link_pairs)
