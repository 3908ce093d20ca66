"""Control worlds (the same robot start, sequences and permutations with less of the scene), the decomposition
of each DOF's non-commutation into its environmental and intrinsic parts, and the action interfaces."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import scpcore
from claim_checks import check_wheels_fail_without_a_world
from scpcore.cli import main
from scpcore.distances import PixelDistance
from scpcore.sc.control import claims_against_control, decompose, environmental
from scpcore.sc.experiment import ExperimentRunner, sample_sequence
from scpcore.sc.replay import recompute
from scpcore.sc.run import RunParameters, ScpRun

HEADER_BYTES = 32  # magic, format, fingerprint, size, checksum; the robot's values come first after it


def test_the_empty_control_holds_only_the_floor_and_the_same_robot_state(apartment: scpcore.Model) -> None:
    empty = apartment.with_scene_content("floor")
    assert set(empty.body_categories[1:]) == {"robot_link", "floor"}
    assert empty.body_names[:empty.robot_link_count + 1] == apartment.body_names[:apartment.robot_link_count + 1]
    assert empty.object_count == 0 and empty.static_count == apartment.body_categories.count("floor")
    static = apartment.with_scene_content("static")
    assert static.object_count == 0 and static.static_count == apartment.static_count
    assert apartment.robot_fingerprint == empty.robot_fingerprint == static.robot_fingerprint
    assert len({apartment.fingerprint, empty.fingerprint, static.fingerprint}) == 3

    scene_world, control_world = scpcore.World(apartment), scpcore.World(empty)
    start = scene_world.sample_start(5)
    control_world.set_robot_state(apartment, start)
    assert np.array_equal(control_world.joint_positions(), scene_world.joint_positions())
    assert np.array_equal(control_world.body_pose(empty.root_body_id), scene_world.body_pose(apartment.root_body_id))
    control_start = control_world.get_state()
    assert control_start[HEADER_BYTES:] == start[HEADER_BYTES:len(control_start)]  # the robot's bytes, all of them


def test_a_robot_state_is_refused_from_another_robot_or_physics(apartment: scpcore.Model) -> None:
    jackrabbot = scpcore.Model("jackrabbot", "apartment")
    state = scpcore.World(jackrabbot).sample_start(0)
    control = scpcore.World(apartment.with_scene_content("floor"))
    with pytest.raises(scpcore.StateError, match="robot fingerprints differ"):
        control.set_robot_state(jackrabbot, state)
    with pytest.raises(scpcore.StateError, match="another model"):  # checked against the model it names
        control.set_robot_state(apartment, state)
    with pytest.raises(scpcore.StateError, match="robot fingerprints differ"):
        scpcore.World(scpcore.Model("fetch", None, actions="position")).set_robot_state(apartment, state)


def test_scene_and_control_experiments_pair_by_index_in_their_inputs(apartment: scpcore.Model) -> None:
    runner = ExperimentRunner(apartment, control="empty", length=4, num_threads=2)
    simulated = runner.run_trials(3, [0, 1])
    for trial, one in zip((0, 1), simulated):
        start = runner.start(3, trial)
        control_start = runner.control_start(start)
        assert control_start[HEADER_BYTES:] == start[HEADER_BYTES:len(control_start)]
        assert one.control is not None and len(one.control.records) == len(one.records) == apartment.dof_count
        for scene, control in zip(one.records, one.control.records):
            assert (scene.trial, scene.dof, scene.sequence, scene.permutation) == \
                   (control.trial, control.dof, control.sequence, control.permutation)
            assert control.moved_objects == []  # no objects to move
    runner.close()


def play_both(runner: ExperimentRunner, dof: str, values: list[float]) -> tuple[float, float, str, str]:
    """Scene and control distances (pixel) and causes of one scripted experiment from the zero pose."""
    runner.world.reset()
    start = runner.world.get_state()
    values_array, permutation = np.array(values), np.arange(len(values))[::-1]
    index = runner.model.dof_index(dof)
    scene, a, b = runner.compare(start, index, values_array, permutation)
    control_runner = ExperimentRunner(runner.control_model)
    control, c, d = control_runner.compare(runner.control_start(start), index, values_array, permutation)
    control_runner.close()
    distances = PixelDistance().distances(np.stack([a, c]), np.stack([b, d]))
    return float(distances[0]), float(distances[1]), scene.cause(), control.cause()


def test_an_arm_swept_into_a_box_fails_in_the_scene_only_and_a_wheel_the_drive_cannot_follow_fails_in_both(
        table_model: scpcore.Model) -> None:
    runner = ExperimentRunner(table_model, control="empty")
    threshold = 1e-6
    # The shoulder pan swings the arm through the box on the table: only the scene has the box to push.
    scene, control, scene_cause, control_cause = play_both(runner, "shoulder_pan_joint", [0.5] * 8 + [0.2, -0.3])
    assert scene > threshold and scene_cause == "moved object"
    assert control <= threshold and control_cause == "none found"
    # Full-speed reversals of one wheel: its 8.85 N m cannot follow, the travel it loses depends on the order.
    wheel_scene, wheel_control, wheel_scene_cause, wheel_control_cause = play_both(
        runner, "r_wheel_joint", [1.0, -1.0, 1.0, -1.0])
    assert wheel_scene > threshold and wheel_control > threshold
    assert wheel_scene_cause == wheel_control_cause == "effort saturation"
    runner.close()
    scene_commutes = np.array([[scene <= threshold, wheel_scene <= threshold]])
    control_commutes = np.array([[control <= threshold, wheel_control <= threshold]])
    rows = decompose(scene_commutes, control_commutes, ["shoulder_pan_joint", "r_wheel_joint"])
    assert (rows[0]["environmental"]["count"], rows[0]["intrinsic"]["count"]) == (1, 0)
    assert (rows[1]["environmental"]["count"], rows[1]["intrinsic"]["count"]) == (0, 1)


def test_the_decomposition_counts_and_mcnemar_on_hand_made_trials() -> None:
    # 10 trials, one DOF: commutes in both 4, control only 3, scene only 1, neither 2.
    scene = np.array([True] * 4 + [False] * 3 + [True] + [False] * 2)[:, None]
    control = np.array([True] * 4 + [True] * 3 + [False] + [False] * 2)[:, None]
    row = decompose(scene, control, ["a"])[0]
    assert row["scp_scene"]["count"] == 5 and row["scp_control"]["count"] == 7
    assert (row["environmental"]["count"], row["reverse"]["count"], row["intrinsic"]["count"]) == (3, 1, 3)
    assert (row["environmental_given_control"]["count"], row["environmental_given_control"]["of"]) == (3, 7)
    assert row["environmental"]["rate"] == pytest.approx(0.3)
    low, high = row["environmental"]["ci95"]
    assert 0.10 < low < 0.3 < high < 0.61  # Wilson 95 % for 3 of 10: [0.108, 0.603]
    # 1 - SCP(scene) = environmental + intrinsic - reverse, trial by trial summed.
    assert 1 - row["scp_scene"]["rate"] == pytest.approx(row["environmental"]["rate"] + row["intrinsic"]["rate"]
                                                         - row["reverse"]["rate"])
    assert row["mcnemar"] == {"environmental_only": 3, "reverse_only": 1, "p": pytest.approx(0.625)}
    with pytest.raises(scpcore.InvalidArgumentError, match="same shape|one shape"):
        decompose(scene, control[:5], ["a"])


def test_the_claims_are_tested_on_the_scp_and_on_its_environmental_part() -> None:
    names = ["r_wheel_joint", "l_wheel_joint", "torso_lift_joint", "shoulder_pan_joint"]
    trials = 12
    # The wheels never commute, in the scene or without a world: intrinsic, not environmental.
    scene = np.ones((trials, 4), dtype=bool)
    scene[:, :2] = False
    control = scene.copy()
    claims = claims_against_control(scene, control, names)
    assert claims["scp"][0]["holds"] and not claims["environmental"][0]["holds"]
    assert not environmental(scene, control).any()
    torso = claims["always_commutes"][0]
    assert torso["holds_scp"] and torso["holds_environmental"]
    # Now the shoulder pan is pushed by the world in every trial: the environmental ordering is reversed.
    scene[:, 3] = False
    claims = claims_against_control(scene, control, names)
    assert not claims["environmental"][0]["holds"]
    assert claims["environmental"][0]["pairs"][-1]["trials_lower_only"] == trials


@pytest.mark.slow  # 25 s
def test_a_run_stores_the_decomposition_and_reads_it_back_on_resume(tmp_path: Path) -> None:
    parameters = RunParameters.of(features="pixel", trials=3, length=4, seed=3, control="empty",
                                  dofs=["r_wheel_joint", "shoulder_pan_joint", "wrist_flex_joint"])
    result = ScpRun(tmp_path / "run", parameters, progress=False).run()
    control = result.summary["control"]
    assert control["control"] == "empty" and control["scene_content"] == "floor"
    assert [row["dof"] for row in control["dofs"]] == list(parameters.model.dofs)
    for row, estimate in zip(control["dofs"], result.estimates):
        assert row["scp_scene"]["rate"] == pytest.approx(estimate.scp)
        assert 1 - row["scp_scene"]["rate"] == pytest.approx(
            row["environmental"]["rate"] + row["intrinsic"]["rate"] - row["reverse"]["rate"])
    assert len(control["experiments"]) == 3 * 3
    header = (tmp_path / "run" / "scp.csv").read_text().splitlines()[0]
    assert "environmental_rate" in header and "intrinsic_ci95_high" in header and "mcnemar_p" in header
    logged = [json.loads(line) for line in (tmp_path / "run" / "experiments.jsonl").read_text().splitlines()]
    assert all(line["control"]["control"] == "empty" for line in logged)
    resumed = ScpRun(tmp_path / "run", resume=True, progress=False).run()
    assert json.dumps(resumed.summary["control"]) == json.dumps(control)


def test_unknown_control_and_action_values_are_refused_naming_the_option_and_the_choices(
        capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="control.*none, empty, static.*'world'"):
        RunParameters.of(control="world").validate()
    with pytest.raises(scpcore.InvalidArgumentError, match="actions.*velocity, position.*'torque'"):
        RunParameters.of(actions="torque").validate()
    with pytest.raises(scpcore.InvalidArgumentError, match="actions.*velocity, position"):
        scpcore.Model("fetch", None, actions="torque")
    with pytest.raises(scpcore.InvalidArgumentError, match="scene_content.*all, static, floor"):
        scpcore.Model("fetch", None, scene_content="walls")
    with pytest.raises(scpcore.InvalidArgumentError, match="action_scale"):
        RunParameters.of(action_scale=1.5).validate()
    assert main(["run", "--control", "world", "--trials", "1"]) == 2
    assert "--control" in capsys.readouterr().err
    assert main(["run", "--actions", "torque", "--trials", "1"]) == 2
    assert "--actions" in capsys.readouterr().err


def test_position_actions_move_a_free_joint_by_the_sum_of_its_displacements_in_any_order() -> None:
    model = scpcore.Model("fetch", None, actions="position")
    world = scpcore.World(model)
    dof = model.dof_index("wrist_roll_joint")
    values = np.array([0.9, -0.4, 0.7, -1.0, 0.3])
    ends = []
    for order in (np.arange(5), np.arange(5)[::-1]):
        world.reset()
        start = world.joint_positions()[dof]
        for k in order:
            actions = np.zeros(model.dof_count)
            actions[dof] = values[k]
            world.step(actions)
        world.settle(240)
        ends.append(world.joint_positions()[dof] - start)
    travel = values.sum() * model.dofs[dof].max_velocity * model.steps_per_action * model.physics_dt
    assert ends[0] == pytest.approx(travel, abs=5e-3) and ends[1] == pytest.approx(travel, abs=5e-3)
    assert math.isclose(ends[0], ends[1], abs_tol=1e-3)


def test_action_scale_scales_the_same_draws() -> None:
    full, permutation = sample_sequence(4, 2, 1, 10)
    scaled, same_permutation = sample_sequence(4, 2, 1, 10, 0.3)
    assert np.array_equal(permutation, same_permutation)
    assert np.allclose(scaled, 0.3 * full)


@pytest.mark.study  # the rerun of reference fetch_wheels_empty_control (tests/sc/test_reference_claims.py)
def test_fetchs_wheels_fail_to_commute_without_a_world_and_its_torso_never_does(tmp_path: Path) -> None:
    """Measured with 0.7.0 (VGG16, 30 trials, four apartment runs): the wheels' intrinsic rate was 0.67-0.90,
    all of it effort saturation. Checked here with the pixel distance on 20 trials."""
    parameters = RunParameters.of(features="pixel", trials=20, seed=11, control="empty", drives="urdf",
                                  dofs=["r_wheel_joint", "l_wheel_joint", "torso_lift_joint"])
    ScpRun(tmp_path / "run", parameters, progress=False).run()
    check_wheels_fail_without_a_world(recompute(tmp_path / "run"))
