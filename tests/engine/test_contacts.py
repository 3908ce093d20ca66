"""The contact log (what the robot touched, when first, how hard), its determinism, and the causes of
non-commuting experiments read from it; reach starts; the settle that lets lagging drives arrive."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import scpcore
from conftest import single_dof_actions
from scpcore.engine.pool import Pool
from scpcore.engine.starts import start_seed
from scpcore.sc.experiment import ExperimentRunner, sample_sequence
from scpcore.stats import bootstrap_tau
from scpcore.sc.run import RunParameters


def named(model: scpcore.Model, log: np.ndarray) -> dict[tuple[str, str], tuple[int, float]]:
    return {(model.body_names[c["body_a"]], model.body_names[c["body_b"]]): (int(c["first_step"]),
                                                                             float(c["max_impulse"])) for c in log}


def test_the_log_names_the_arm_on_the_table_top_with_its_first_step_and_impulse(table_model: scpcore.Model) -> None:
    world = scpcore.World(table_model)
    lower = single_dof_actions(table_model, "shoulder_lift_joint", 1.0)  # positive lift lowers the arm
    for _ in range(8):
        world.step(lower)
    log = named(table_model, world.contact_log())
    on_table = {pair: value for pair, value in log.items() if pair[1] == "table"}
    assert on_table, log
    first_step, impulse = min(on_table.values())
    assert 0 < first_step < 8 * table_model.steps_per_action and impulse > 0
    assert ("r_wheel_link", "floor") in log and log[("r_wheel_link", "floor")][0] == 0  # support, from the start
    world.clear_contact_log()
    assert len(world.contact_log()) == 0


def test_contact_logs_are_byte_equal_across_worlds_and_thread_counts(apartment: scpcore.Model) -> None:
    runs = {}
    for threads in (1, 2, 4):
        runner = ExperimentRunner(apartment, num_threads=threads)
        records = [r for trial in runner.run_trials(11, [0, 1]) for r in trial.records]
        runs[threads] = json.dumps([r.contacts for r in records])
        runner.close()
    assert runs[1] == runs[2] == runs[4]
    assert any(json.loads(runs[1])), "no contact logged at all"
    # The single-world path plays the same engine calls and logs the same contacts.
    runner = ExperimentRunner(apartment)
    start = runner.start(11, 1)
    single, _, _ = runner.run(start, 11, 1, 4)
    batch = [r for r in runner.run_trial(11, 1).records if r.dof == 4][0]
    assert json.dumps(single.contacts) == json.dumps(batch.contacts)
    runner.close()


def test_a_full_contact_buffer_counts_what_did_not_fit(apartment: scpcore.Model) -> None:
    pool = Pool(apartment, num_threads=1)
    starts = pool.sample_starts([start_seed(0, 0)])
    values, permutation = sample_sequence(0, 0, 0, 10)
    result = pool.run(starts, [0], [0], values[None], permutation[None], contacts_per_branch=1)
    assert result.contact_counts[0, 0] > 1  # four wheel and caster contacts with the floor at least
    assert len(result.branch_contacts(0, 0)) == 1
    pool.close()


@pytest.fixture(scope="module")
def floor_runner() -> ExperimentRunner:
    return ExperimentRunner(scpcore.Model("fetch", None))


def explain(runner: ExperimentRunner, dof: str, values: list[float]) -> tuple[str, str]:
    world = runner.world
    world.reset()
    start = world.get_state()
    dof_index = runner.model.dof_index(dof)
    record, _, _ = runner.compare(start, dof_index, np.array(values), np.arange(len(values))[::-1])
    return record.explain()


@pytest.mark.parametrize("solver", ["sequential_impulse", "generalized"])
def test_scripted_collisions_get_the_cause_they_should(table_scene_path: Path, solver: str) -> None:
    table_runner = ExperimentRunner(scpcore.Model("fetch", table_scene_path, solver=solver))
    # The arm swung left through the box on the table moves it.
    cause, which = explain(table_runner, "shoulder_pan_joint", [1.0] * 6 + [0.2, -0.3, 0.1, 0.0])
    assert (cause, which) == ("moved object", "box")
    # The arm lowered onto the table top is blocked by it.
    cause, which = explain(table_runner, "shoulder_lift_joint", [1.0] * 8 + [-0.2, 0.1])
    assert (cause, which) == ("blocked by static", "table (furniture)")
    table_runner.close()
    floor = ExperimentRunner(scpcore.Model("fetch", None, solver=solver))
    # The elbow, folding the arm held straight ahead downwards, drives the gripper into the robot's own base.
    cause, which = explain(floor, "elbow_flex_joint", [1.0] * 18 + [0.5, 0.8])
    assert cause == "self-collision" and "base_link" in which
    # The torso, down at the bottom of its travel in the zero pose, driven further down sits at its limit.
    cause, which = explain(floor, "torso_lift_joint", [-1.0] * 4 + [0.5, 0.2, -0.3, 0.4, 0.1, 0.6])
    assert (cause, which) == ("joint limit", "torso_lift_joint")
    floor.close()


def test_an_acceleration_limited_joint_ends_where_its_actions_sum_once_settled(floor_runner: ExperimentRunner) -> None:
    model = floor_runner.model
    elbow = model.dof_index("elbow_flex_joint")
    values, permutation = np.array([0.9, -0.4, 0.7, -1.0, 0.3, 0.5, -0.8, 0.6, 0.2, -0.1]), np.arange(10)[::-1]
    world = floor_runner.world
    world.reset()
    start = world.get_state()
    record, _, _ = floor_runner.compare(start, elbow, values, permutation)
    assert not record.robot_differs  # within 1e-3 after the settle
    unsettled = ExperimentRunner(model, settle_s=0.0)
    record, _, _ = unsettled.compare(start, elbow, values, permutation)
    assert record.robot_differs  # the drive still lags, by an amount that depends on the last actions
    unsettled.close()


def distance_to_box(point: np.ndarray, low: np.ndarray, high: np.ndarray) -> float:
    return float(np.linalg.norm(point - np.clip(point, low, high)))


def distance_to_segment(point: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    t = np.clip(np.dot(point - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
    return float(np.linalg.norm(a + t * (b - a) - point))


def test_reach_starts_put_the_gripper_near_an_object_or_a_furniture_top_edge(table_model: scpcore.Model) -> None:
    # conftest's table scene: a table top 0.6 x 1.2 m at z 0.65 centred at (0.9, 0) and a box on it.
    world = scpcore.World(table_model)
    corners = [np.array([0.9 + x, y, 0.65]) for x, y in ((-0.3, -0.6), (0.3, -0.6), (0.3, 0.6), (-0.3, 0.6))]
    box_low, box_high = np.array([0.8, 0.3, 0.65]), np.array([0.9, 0.4, 0.85])
    options = scpcore.SamplerOptions(reach=True)
    for seed in range(8):
        world.sample_start(seed, options)
        # The gripper: the deepest link of the robot (the first finger of Fetch's gripper).
        tip = world.body_pose("r_gripper_finger_link")[:3]
        edge = min(distance_to_segment(tip, corners[i], corners[(i + 1) % 4]) for i in range(4))
        nearest = min(edge, distance_to_box(tip, box_low, box_high))
        assert 0.045 <= nearest <= 0.31, (seed, nearest)  # after 0.5 s of settling with the arm held


def test_the_new_options_refuse_bad_values_with_typed_errors(apartment: scpcore.Model, tmp_path: Path) -> None:
    world = scpcore.World(apartment)
    with pytest.raises(scpcore.InvalidArgumentError, match="reach_min"):
        world.sample_start(0, scpcore.SamplerOptions(reach=True, reach_min_m=0.4, reach_max_m=0.2))
    with pytest.raises(scpcore.InvalidArgumentError, match="max_steps"):
        world.settle(-1)
    with pytest.raises(scpcore.InvalidArgumentError, match="starts"):
        RunParameters.of(starts="kitchen").validate()
    with pytest.raises(scpcore.InvalidArgumentError, match="settle_s"):
        RunParameters.of(settle_s=-1.0).validate()
    with pytest.raises(scpcore.InvalidArgumentError, match="settle_s"):
        ExperimentRunner(apartment, settle_s=float("nan"))
    pool = Pool(apartment, num_threads=1)
    starts = pool.sample_starts([1])
    values, permutation = sample_sequence(0, 0, 0, 4)
    for keyword, bad in (("settle_steps", -3), ("contacts_per_branch", -1)):
        with pytest.raises(scpcore.InvalidArgumentError, match=keyword):
            pool.run(starts, [0], [0], values[None], permutation[None], **{keyword: bad})
    pool.close()
    source = (Path(scpcore.__file__).parent / "assets" / "robots" / "fetch.urdf")
    if not source.is_file():
        source = Path(__file__).resolve().parents[2] / "assets" / "robots" / "fetch.urdf"
    text = source.read_text()
    broken = tmp_path / "drive.urdf"
    broken.write_text(text.replace('<drive max_acceleration="14.0"/>', '<drive max_acceleration="-2"/>'))
    with pytest.raises(scpcore.ParseError, match="max_acceleration"):
        scpcore.Model(broken, None)
    half = tmp_path / "contact.urdf"
    half.write_text(text.replace('<damping value="30000"/>', "", 1))
    with pytest.raises(scpcore.ParseError, match="stiffness"):
        scpcore.Model(half, None)


def test_the_bootstrap_tau_on_hand_made_trials() -> None:
    # Three DOFs over four trials: commuting indicators and "touched nothing" indicators.
    commutes = np.array([[1, 1, 0], [1, 0, 0], [1, 1, 0], [1, 1, 1]], dtype=float)
    untouched = np.array([[1, 1, 0], [1, 1, 0], [1, 0, 0], [1, 1, 0]], dtype=float)
    tau, (low, high), defined = bootstrap_tau(commutes, untouched, resamples=500, seed=3)
    assert tau == pytest.approx(1.0)  # means (1, .75, .25) and (1, .75, 0) rank alike
    assert defined > 0 and low <= tau <= high <= 1.0
    tau, interval, _ = bootstrap_tau(commutes, 1 - untouched, resamples=200, seed=3)
    assert tau == pytest.approx(-1.0) and interval[0] >= -1.0
    with pytest.raises(scpcore.InvalidArgumentError):
        bootstrap_tau(commutes, untouched[:, :2])
