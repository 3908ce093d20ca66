"""The generalized-coordinate solver (solver="generalized": the robot in its joint space, objects as free bodies,
each island's rows solved by Newton's method): the base holds and does not creep, batches on 1, 2 and 4 threads
give the same bytes and contact logs, Newton solves stopped at their limit are counted.
(Its dynamics against Bullet's, free fall, resting, a pendulum's energy, limits and motors: cpp/tests/
test_generalized.cpp; a fresh process replaying a state: test_determinism.py; the scripted contact causes:
test_contacts.py; a push below and above friction: test_base_holds.py; a link it does not model refused:
test_solver.py.)"""

from __future__ import annotations

import json

import numpy as np
import pytest
import scpcore

from scpcore.engine.pool import Pool
from scpcore.bench.creep import IDLE_BOUND_M, IDLE_YAW_BOUND_RAD, SWING_BOUND_M, creep, hold_or_swing, touched_only_the_floor
from scpcore.sc.experiment import ExperimentRunner

WORST_PAN_START = 19  # test_base_holds.py: where rigid friction rows let the shoulder pan slide the base most


@pytest.fixture(scope="module")
def generalized() -> scpcore.Model:
    return scpcore.Model("fetch", "apartment", solver="generalized")


@pytest.mark.parametrize("robot", ["fetch", "jackrabbot"])
def test_a_robot_holding_still_does_not_creep_for_ten_seconds(robot: str) -> None:
    world = scpcore.World(scpcore.Model(robot, "apartment", solver="generalized"))
    for seed in (0, 1):
        world.sample_start(seed)
        moved, turned = hold_or_swing(world, None)
        assert moved < IDLE_BOUND_M and turned < IDLE_YAW_BOUND_RAD, (seed, moved, turned)


def test_the_base_does_not_creep_holding_still_or_swinging_the_arm_in_free_space(generalized) -> None:
    figures = creep(generalized)
    assert figures["free_swings"] >= 6, figures
    assert figures["within_bounds"], figures
    assert figures["hold_yaw_mrad"] < IDLE_YAW_BOUND_RAD * 1e3


def test_the_shoulder_pan_does_not_slide_the_base_from_the_start_where_it_slid_most(generalized) -> None:
    world = scpcore.World(generalized)
    world.sample_start(WORST_PAN_START)
    moved, turned = hold_or_swing(world, "shoulder_pan_joint")
    assert touched_only_the_floor(world)
    assert moved < SWING_BOUND_M and turned < IDLE_YAW_BOUND_RAD, (moved, turned)


def test_experiments_are_byte_equal_across_thread_counts(generalized) -> None:
    runs = {}
    for threads in (1, 2, 4):
        runner = ExperimentRunner(generalized, num_threads=threads)
        records = [r for trial in runner.run_trials(11, [0, 1]) for r in trial.records]
        runs[threads] = json.dumps([(r.contacts, r.state_digests) for r in records])
        runner.close()
    assert runs[1] == runs[2] == runs[4]
    assert any(contacts for contacts, _ in json.loads(runs[1])), "no contact logged at all"


@pytest.mark.parametrize("value", [0.0, 1e-13, 2.0, float("nan"), float("inf")])
def test_a_generalized_softness_outside_its_range_is_refused_naming_the_option(value: float) -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="generalized_softness"):
        scpcore.Model("fetch", None, solver="generalized", generalized_softness=value)


def test_the_softness_is_part_of_the_generalized_fingerprint_and_of_no_other() -> None:
    default = scpcore.Model("fetch", None)
    assert default.fingerprint == scpcore.Model("fetch", None, generalized_softness=1e-6).fingerprint
    generalized = scpcore.Model("fetch", None, solver="generalized")
    assert generalized.fingerprint == scpcore.Model("fetch", None, solver="generalized",
                                                    generalized_softness=1e-3).fingerprint
    assert generalized.fingerprint != scpcore.Model("fetch", None, solver="generalized",
                                                    generalized_softness=1e-6).fingerprint


def test_a_robot_holding_still_converges_every_newton_solve(generalized) -> None:
    world = scpcore.World(generalized)
    world.sample_start(0)
    world.reset_physics_counters()
    hold_or_swing(world, None)
    counters = world.physics_counters()
    assert counters.island_solves > 0
    assert counters.unconverged_solves == 0, counters


def test_solves_stopped_at_the_step_limit_are_counted_in_worlds_and_pools(generalized) -> None:
    # Driving a wheel from start 0 is where the friction bounds' fixed point cycles (studies/generalized_solver,
    # "Where the accuracy gap comes from"): some solves stop at the limit and keep their last iterate.
    values = np.array([[1.0, -1.0, 1.0, 1.0, -1.0]])
    world = scpcore.World(generalized)
    world.sample_start(0)
    world.reset_physics_counters()
    actions = np.zeros(generalized.dof_count)
    for value in values[0]:
        actions[generalized.dof_index("r_wheel_joint")] = value
        world.step(actions)
    counters = world.physics_counters()
    assert 0 < counters.unconverged_solves < counters.island_solves, counters
    with Pool(generalized, num_threads=2) as pool:
        starts = pool.sample_starts(np.array([0, 0], dtype=np.uint64))
        dof = generalized.dof_index("r_wheel_joint")
        pool.run(starts, np.array([0, 1]), np.array([dof, dof]), np.repeat(values, 2, axis=0),
                 np.tile(np.arange(5), (2, 1)))
        summed = pool.physics_counters()
    assert 0 < summed.unconverged_solves < summed.island_solves, summed  # summed over the pool's worlds
