"""A robot that holds still stays where it is; one that waves its arm in free space does too; a push beyond
what friction holds still slides it (the base is held by friction, not welded)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import scpcore

from scpcore.bench.creep import (FETCH_ARM, IDLE_BOUND_M, IDLE_YAW_BOUND_RAD, SWING_BOUND_M, hold_or_swing,
                   touched_only_the_floor)


@pytest.mark.parametrize("robot", ["fetch", "jackrabbot"])
@pytest.mark.parametrize("scene", ["apartment", "office"])
def test_a_robot_holding_still_does_not_creep_for_ten_seconds(robot: str, scene: str) -> None:
    world = scpcore.World(scpcore.Model(robot, scene))
    for seed in (0, 1):
        world.sample_start(seed)
        moved, turned = hold_or_swing(world, None)
        assert moved < IDLE_BOUND_M and turned < IDLE_YAW_BOUND_RAD, (seed, moved, turned)


@pytest.mark.parametrize("scene", ["apartment", "office"])
def test_an_arm_swinging_at_full_speed_in_free_space_leaves_the_base_where_it_was(scene: str) -> None:
    # Measured over 20 seeds per scene in docs/physics.md; these seeds are the first ones.
    world = scpcore.World(scpcore.Model("fetch", scene))
    free_runs = 0
    for seed in (0, 1):
        for joint in FETCH_ARM:
            world.sample_start(seed)
            moved, turned = hold_or_swing(world, joint)
            if not touched_only_the_floor(world):
                continue  # the arm met furniture, an object or the robot: the base may be pushed
            free_runs += 1
            assert moved < SWING_BOUND_M and turned < IDLE_YAW_BOUND_RAD, (seed, joint, moved, turned)
    assert free_runs >= 6


# The starts in which the shoulder pan slid the base most while the friction rows were rigid (docs/physics.md: 15.4 mm
# and 16.6 mm over 10 s): the arm high and reaching, so its sideways reaction unloads one
# wheel, and the solver loaded that wheel with one side of an opposite pair of sideways wheel forces.
WORST_PAN_STARTS = [("apartment", 19), ("office", 18)]


@pytest.mark.parametrize(("scene", "seed"), WORST_PAN_STARTS)
def test_the_shoulder_pan_no_longer_slides_the_base_from_the_starts_where_it_slid_most(scene: str, seed: int) -> None:
    world = scpcore.World(scpcore.Model("fetch", scene))
    world.sample_start(seed)
    moved, turned = hold_or_swing(world, "shoulder_pan_joint")
    assert touched_only_the_floor(world)
    assert moved < SWING_BOUND_M and turned < IDLE_YAW_BOUND_RAD, (moved, turned)


def test_rigid_friction_rows_let_the_wheels_fight_and_the_base_slide_from_such_a_start() -> None:
    # The cause, shown: the same start with Bullet's rigid friction (friction stiffness 0) slides by millimetres.
    world = scpcore.World(scpcore.Model("fetch", "apartment", friction_stiffness=0.0))
    world.sample_start(WORST_PAN_STARTS[0][1])
    moved, _ = hold_or_swing(world, "shoulder_pan_joint")
    assert moved > 1e-3


@pytest.mark.parametrize("value", [-1e-5, float("nan"), float("inf")])
def test_a_friction_stiffness_below_zero_or_not_finite_is_refused_naming_the_option(value: float) -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="friction_stiffness"):
        scpcore.Model("fetch", "apartment", friction_stiffness=value)


WALL_SCENE = {
    "schema": "scpcore-scene/1", "name": "wall",
    "rooms": [{"name": "room", "min": [-3, -3], "max": [3, 3]}],
    "elements": [
        {"name": "floor", "category": "floor", "pos": [0, 0, 0],
         "parts": [{"shape": "box", "size": [6, 6, 0.1], "offset": [0, 0, -0.05]}]},
        {"name": "wall", "category": "wall", "pos": [0.5, 0.6, 0],
         "parts": [{"shape": "box", "size": [2.0, 0.1, 2.0], "offset": [0, 0.05, 1.0]}]},
    ],
}


def push_the_wall(scene: Path, effort_scale: float, solver: str = "sequential_impulse") -> tuple[float, bool]:
    """The arm, straight ahead, pans into a wall on the robot's left for 2 s: base displacement and whether
    the log shows the arm on the wall."""
    model = scpcore.Model("fetch", scene, motor_effort_scale=effort_scale, solver=solver)
    world = scpcore.World(model)
    for _ in range(5):
        world.step(np.zeros(model.dof_count))
    world.clear_contact_log()
    start = world.body_pose(model.root_body_id)
    actions = np.zeros(model.dof_count)
    actions[model.dof_index("shoulder_pan_joint")] = 1.0
    for _ in range(20):
        world.step(actions)
    end = world.body_pose(model.root_body_id)
    on_wall = any(model.body_categories[c["body_b"]] == "wall" for c in world.contact_log())
    return float(np.linalg.norm(end[:2] - start[:2])), on_wall


@pytest.mark.parametrize("solver", ["sequential_impulse", "generalized"])
def test_a_push_beyond_friction_slides_the_base_and_one_below_it_does_not(tmp_path: Path, solver: str) -> None:
    scene = tmp_path / "wall.json"
    scene.write_text(json.dumps(WALL_SCENE))
    held, touched = push_the_wall(scene, 1.0, solver)  # the pan's 34 N m is far below what the wheels' friction holds
    assert touched and held < SWING_BOUND_M
    slid, touched = push_the_wall(scene, 5.0, solver)  # five times the effort pushes harder than friction holds
    assert touched and slid > 0.01


@pytest.mark.parametrize("value", [-0.1, 1.5, float("nan")])
def test_a_solver_warm_start_outside_zero_to_one_is_refused_naming_the_option(value: float) -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="solver_warm_start"):
        scpcore.Model("fetch", "apartment", solver_warm_start=value)


@pytest.mark.parametrize("value", [0, -3, 1001])
def test_solver_motor_sweeps_outside_one_to_a_thousand_are_refused_naming_the_option(value: int) -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="solver_motor_sweeps"):
        scpcore.Model("fetch", "apartment", solver_motor_sweeps=value)


def test_more_motor_sweeps_solve_the_same_step_in_fewer_solver_iterations() -> None:
    iterations = {}
    for sweeps in (1, 4):
        world = scpcore.World(scpcore.Model("fetch", "apartment", solver_motor_sweeps=sweeps))
        world.sample_start(3)
        world.reset_physics_counters()
        actions = np.zeros(world.model.dof_count)
        actions[world.model.dof_index("shoulder_pan_joint")] = 1.0
        for _ in range(5):
            world.step(actions)
        counters = world.physics_counters()
        iterations[sweeps] = counters.iterations / counters.island_solves
    assert iterations[4] < iterations[1]
