"""The drive profiles (docs/drives.md): paper's drives follow a velocity step in one physics step, real's base ramps
at its slew limits and its arm tracks its trajectory, urdf stays what it was; each profile is in the fingerprint,
holds still, keeps penetration within the stated bounds, keeps the objects on the floor plan, and is deterministic
across threads, processes and a resume; real is refused where the robot has no description of its controllers."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import scpcore
from scpcore.cli import main
from scpcore.errors import InvalidArgumentError, ParseError
from scpcore.sc.run import RunParameters, ScpRun

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "studies" / "drives"))
from scpcore.bench.creep import IDLE_BOUND_M, IDLE_YAW_BOUND_RAD, hold_or_swing  # noqa: E402
from drive_sanity import SCENE_PENETRATION_BOUND_M, full_speed_probe  # noqa: E402

PROFILES = ["urdf", "paper", "real"]
# The real profile's numbers (assets/robots/fetch.drives.json).
FETCH_BASE = {"wheel_radius": 0.0605, "track": 0.37476, "linear": 1.0, "angular": 4.5, "linear_acceleration": 0.75,
              "angular_acceleration": 3.0}
# How far the real arm may lag its reference trajectory on a bare floor (rad), stated in docs/drives.md.
TRAJECTORY_ERROR_BOUND_RAD = 1e-3


def one_dof(model: scpcore.Model, dof: str, value: float = 1.0) -> np.ndarray:
    actions = np.zeros(model.dof_count)
    actions[model.dof_index(dof)] = value
    return actions


@pytest.mark.parametrize(("robot", "dof"), [("fetch", "r_wheel_joint"), ("fetch", "shoulder_lift_joint"),
                                            ("jackrabbot", "left_wheel"), ("jackrabbot", "m1n6s200_joint_2")])
def test_paper_drives_follow_a_velocity_step_within_one_physics_step(robot: str, dof: str) -> None:
    model = scpcore.Model(robot, None, drives="paper", steps_per_action=1)
    world = scpcore.World(model)
    world.step(one_dof(model, dof))
    target = model.dofs[model.dof_index(dof)].max_velocity
    assert world.joint_velocities()[model.dof_index(dof)] == pytest.approx(target, rel=0.01)
    # The robot file's drives do not: the Fetch wheel's 8.85 N m takes many steps.
    if dof == "r_wheel_joint":
        urdf = scpcore.World(scpcore.Model(robot, None, steps_per_action=1))
        urdf.step(one_dof(urdf.model, dof))
        assert urdf.joint_velocities()[model.dof_index(dof)] < 0.1 * target


# Turning on the spot towards the full 4.5 rad/s, the 8.85 N m wheel motors reach their effort limit and fall behind
# the 3 rad/s^2 ramp: the turning check commands 1.7 rad/s.
@pytest.mark.parametrize(("right", "left"), [(1.0, 1.0), (0.3, -0.3)], ids=["straight", "turning"])
def test_real_base_ramps_its_twist_at_the_slew_limits_up_to_the_clamp(right: float, left: float) -> None:
    model = scpcore.Model("fetch", None, drives="real", steps_per_action=1)
    world = scpcore.World(model)
    actions = np.zeros(model.dof_count)
    actions[model.dof_index("r_wheel_joint")] = right
    actions[model.dof_index("l_wheel_joint")] = left
    command = np.array([right, left]) * model.dofs[model.dof_index("r_wheel_joint")].max_velocity
    r, track = FETCH_BASE["wheel_radius"], FETCH_BASE["track"]
    v_command = float(np.clip(r * command.sum() / 2, -FETCH_BASE["linear"], FETCH_BASE["linear"]))
    w_command = float(np.clip(r * (command[0] - command[1]) / track, -FETCH_BASE["angular"], FETCH_BASE["angular"]))
    wheels = [model.dof_index("r_wheel_joint"), model.dof_index("l_wheel_joint")]

    def reference(t: float) -> np.ndarray:  # the wheels' velocities under the ramped twist at time t
        v = float(np.clip(FETCH_BASE["linear_acceleration"] * t, 0, abs(v_command))) * np.sign(v_command)
        w = float(np.clip(FETCH_BASE["angular_acceleration"] * t, 0, abs(w_command))) * np.sign(w_command)
        return np.array([(v + w * track / 2) / r, (v - w * track / 2) / r])

    # Each wheel's mean velocity over every 0.1 s against the reference's: the drives follow the ramp (the wheels'
    # own velocities ripple about it while they hold their integrated positions).
    before = world.joint_positions()[wheels]
    for interval in range(20):
        for _ in range(24):
            world.step(actions)
        after = world.joint_positions()[wheels]
        times = (interval * 24 + np.arange(1, 25)) / 240
        expected = np.mean([reference(t) for t in times], axis=0)
        np.testing.assert_allclose((after - before) / 0.1, expected, atol=0.03 * np.abs(reference(2.0)).max() + 0.05,
                                   err_msg=f"interval {interval}")
        before = after
    assert np.abs(expected).max() == pytest.approx(np.abs(reference(2.0)).max())  # it reached the clamp


def test_real_arm_tracks_its_acceleration_limited_trajectory_within_the_stated_error() -> None:
    model = scpcore.Model("fetch", None, drives="real", steps_per_action=1)
    world = scpcore.World(model)
    d = model.dof_index("shoulder_pan_joint")
    velocity_limit, acceleration_limit = 1.256, 1.5  # MoveIt's (fetch.drives.json)
    assert model.dofs[d].max_velocity == velocity_limit
    start = world.joint_positions()[d]
    velocity, reference, largest_error = 0.0, start, 0.0
    for step in range(360):
        value = 1.0 if step < 120 else -0.5  # full speed, then a reversal at half speed, clear of the robot
        world.step(one_dof(model, "shoulder_pan_joint", value))
        velocity += float(np.clip(value * velocity_limit - velocity, -acceleration_limit / 240,
                                  acceleration_limit / 240))
        reference += velocity / 240
        largest_error = max(largest_error, abs(world.joint_positions()[d] - reference))
    assert largest_error < TRAJECTORY_ERROR_BOUND_RAD
    assert velocity == pytest.approx(-0.5 * velocity_limit)  # the reversal was reached
    assert largest_error > 0.0


def test_the_urdf_profile_is_the_robot_files_drives_and_keeps_the_fingerprints_of_before() -> None:
    # The pinned reference runs were made before the profiles existed; their models must still be these.
    pinned = json.loads((Path(__file__).resolve().parents[2] / "results" / "reference" / "fetch_apartment_seed0"
                         / "run.json").read_text())
    model = scpcore.Model("fetch", "apartment", drives="urdf")
    assert model.fingerprint == pinned["resolved"]["model_fingerprint"]
    assert model.fingerprint == scpcore.Model("fetch", "apartment").fingerprint
    assert model.robot_variant == "" and model.drive_notes == []
    assert model.dofs[model.dof_index("r_wheel_joint")].max_effort == 8.85


def test_each_profile_has_its_own_fingerprint_and_paper_names_its_robot_variant() -> None:
    models = {drives: scpcore.Model("fetch", "apartment", drives=drives) for drives in PROFILES}
    assert len({m.fingerprint for m in models.values()}) == 3
    assert len({m.robot_fingerprint for m in models.values()}) == 3
    paper = models["paper"]
    assert paper.robot_variant == "igibson"
    assert paper.body_masses[paper.root_body_id] == pytest.approx(1000.1294)
    assert models["urdf"].body_masses[paper.root_body_id] == pytest.approx(70.1294)
    assert all(dof.max_effort == 100000.0 for dof in paper.dofs)
    assert any("fetch_gripper.urdf" in note for note in paper.drive_notes)
    jackrabbot = scpcore.Model("jackrabbot", None, drives="paper")
    assert jackrabbot.dofs[jackrabbot.dof_index("m1n6s200_joint_1")].max_velocity == 1.0


def test_a_user_urdf_takes_urdf_and_paper_and_real_is_refused_naming_the_choices(tmp_path: Path) -> None:
    robot = tmp_path / "my_fetch.urdf"
    shutil.copyfile(scpcore.engine.assets.robot_path("fetch"), robot)
    paper = scpcore.Model(robot, None, drives="paper")
    assert paper.robot_variant == ""  # no description beside it: the drives alone, not the bundled robot's variant
    assert all(dof.max_effort == 100000.0 for dof in paper.dofs)
    assert paper.body_masses[paper.root_body_id] == pytest.approx(70.1294)
    with pytest.raises(InvalidArgumentError, match=r"drives 'real'.*my_fetch.drives.json.*'urdf' or 'paper'"):
        scpcore.Model(robot, None, drives="real")


def test_an_unknown_profile_is_refused_with_the_choices(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(InvalidArgumentError, match="drives: expected one of urdf, paper, real, got 'pybullet'"):
        scpcore.Model("fetch", None, drives="pybullet")
    with pytest.raises(InvalidArgumentError, match="drives: expected one of urdf, paper, real, got 'fast'"):
        RunParameters.of(drives="fast")
    assert main(["run", "--drives", "fast", "--trials", "1"]) == 2
    assert "--drives: expected one of urdf, paper, real" in capsys.readouterr().err
    options = scpcore.engine.binding.ffi.new("scp_model_options*")
    lib = scpcore.engine.binding.lib
    lib.scp_model_options_default(options)
    path = scpcore.engine.binding.ffi.new("char[]", str(scpcore.engine.assets.robot_path("fetch")).encode())
    options.robot_path = path
    options.drives = 7
    out = scpcore.engine.binding.ffi.new("scp_model**")
    assert lib.scp_model_create(options, out) != 0
    message = scpcore.engine.binding.ffi.string(lib.scp_last_error()).decode()
    assert "options.drives: expected SCP_DRIVES_URDF" in message


def test_real_refuses_position_actions_naming_why() -> None:
    with pytest.raises(InvalidArgumentError, match="drives 'real' takes velocity actions only"):
        scpcore.Model("fetch", None, drives="real", actions="position")


def test_a_broken_drive_description_is_a_parse_error_naming_the_file_and_the_key(tmp_path: Path) -> None:
    robot = tmp_path / "r.urdf"
    shutil.copyfile(scpcore.engine.assets.robot_path("fetch"), robot)
    description = json.loads(Path(str(scpcore.engine.assets.robot_path("fetch"))[:-5] + ".drives.json").read_text())
    description["real"]["joints"]["shoulder_pan_joint"]["max_acceleration"] = -1
    (tmp_path / "r.drives.json").write_text(json.dumps(description))
    with pytest.raises(ParseError, match=r"r.drives.json: real.joints.shoulder_pan_joint.max_acceleration"):
        scpcore.Model(robot, None, drives="real")
    description["real"]["joints"]["shoulder_pan_joint"]["max_acceleration"] = 1.5
    description["real"]["base"]["left_joint"] = "no_such_wheel"
    (tmp_path / "r.drives.json").write_text(json.dumps(description))
    with pytest.raises(ParseError, match=r"real.base.left_joint: 'no_such_wheel' is not a movable joint"):
        scpcore.Model(robot, None, drives="real")


@pytest.mark.parametrize("drives", PROFILES)
@pytest.mark.parametrize("robot", ["fetch", "jackrabbot"])
def test_a_robot_holding_still_does_not_creep_under_any_profile(robot: str, drives: str) -> None:
    world = scpcore.World(scpcore.Model(robot, "apartment", drives=drives))
    for seed in (0, 1):
        world.sample_start(seed)
        moved, turned = hold_or_swing(world, None)
        assert moved < IDLE_BOUND_M and turned < IDLE_YAW_BOUND_RAD, (seed, moved, turned)


# JackRabbot's real profile is its urdf one (test below); the urdf probes, the drives of before, run in CI, as do
# Fetch's real and JackRabbot's paper probes (7-11 s each; the test command's budget keeps Fetch's paper one).
@pytest.mark.parametrize(("robot", "drives"), [
    ("fetch", "paper"), pytest.param("fetch", "real", marks=pytest.mark.slow),
    pytest.param("jackrabbot", "paper", marks=pytest.mark.slow),
    pytest.param("fetch", "urdf", marks=pytest.mark.slow), pytest.param("jackrabbot", "urdf", marks=pytest.mark.slow)])
def test_full_speed_drives_stay_within_the_penetration_bounds_and_keep_objects_on_the_floor_plan(
        robot: str, drives: str) -> None:
    probe = full_speed_probe(robot, "apartment", drives, seeds=6)
    assert probe["runs_touching_scene"] >= 5, probe  # the drives did meet the scene
    assert probe["deepest_penetration_m"] < SCENE_PENETRATION_BOUND_M, probe
    assert probe["objects_off_floor_plan"] == 0, probe


def test_jackrabbots_real_profile_drives_exactly_as_its_urdf_one() -> None:
    # Its description sets the Kinova limits the robot file already has, and no source gives its base: only the
    # notes and the fingerprint differ.
    worlds = [scpcore.World(scpcore.Model("jackrabbot", "apartment", drives=drives)) for drives in ("urdf", "real")]
    rng = np.random.default_rng(4)
    for world in worlds:
        world.sample_start(2)
    for _ in range(20):
        actions = rng.uniform(-1, 1, worlds[0].model.dof_count)
        for world in worlds:
            world.step(actions)
    assert worlds[0].joint_positions().tobytes() == worlds[1].joint_positions().tobytes()
    assert worlds[0].object_poses().tobytes() == worlds[1].object_poses().tobytes()
    assert worlds[0].model.fingerprint != worlds[1].model.fingerprint


REPLAY_SCRIPT = """
import json, sys
import numpy as np
import scpcore
spec = json.loads(sys.argv[1])
model = scpcore.Model("fetch", "apartment", drives=spec["drives"])
world = scpcore.World(model)
world.set_state(open(spec["state"], "rb").read())
for dof, value in spec["actions"]:
    actions = np.zeros(model.dof_count)
    actions[model.dof_index(dof)] = value
    world.step(actions)
world.settle(240)
open(spec["out"], "wb").write(world.get_state())
"""

ACTIONS = [("r_wheel_joint", 1.0), ("shoulder_pan_joint", -0.7), ("l_wheel_joint", 0.6), ("torso_lift_joint", 1.0),
           ("r_wheel_joint", -1.0), ("elbow_flex_joint", 0.9)]


@pytest.mark.parametrize("drives", ["paper", "real"])
def test_a_state_replays_identically_in_a_fresh_process_under_each_profile(tmp_path: Path, drives: str) -> None:
    model = scpcore.Model("fetch", "apartment", drives=drives)
    world = scpcore.World(model)
    state = tmp_path / "start.state"
    state.write_bytes(world.sample_start(5))
    for dof, value in ACTIONS:
        world.step(one_dof(model, dof, value))
    world.settle(240)
    out = tmp_path / "replayed.state"
    spec = {"drives": drives, "state": str(state), "actions": ACTIONS, "out": str(out)}
    subprocess.run([sys.executable, "-c", REPLAY_SCRIPT, json.dumps(spec)], check=True, timeout=300)
    assert out.read_bytes() == world.get_state()


# Both profiles' runs (12-13 s each) are left to CI's slow stage for the test command's budget.
@pytest.mark.parametrize("drives", [pytest.param("paper", marks=pytest.mark.slow),
                                    pytest.param("real", marks=pytest.mark.slow)])
def test_a_run_under_each_profile_gives_the_same_bytes_on_one_or_two_threads_and_after_a_resume(
        tmp_path: Path, drives: str) -> None:
    fast = dict(features="pixel", trials=3, length=4, dofs=["r_wheel_joint", "shoulder_pan_joint"], seed=3,
                control="empty", drives=drives)
    one = ScpRun(tmp_path / "one", RunParameters.of(**fast, threads=1), progress=False).run()
    ScpRun(tmp_path / "two", RunParameters.of(**fast, threads=2), progress=False).run()
    log = (tmp_path / "one" / "experiments.jsonl").read_bytes()
    assert (tmp_path / "two" / "experiments.jsonl").read_bytes() == log
    assert json.loads((tmp_path / "one" / "run.json").read_text())["parameters"]["model"]["drives"] == drives
    assert f"Drives: {drives}" in (tmp_path / "one" / "index.html").read_text()
    # A resume after the last trial was lost gives the same log again.
    (tmp_path / "one" / "experiments.jsonl").write_bytes(b"".join(log.splitlines(keepends=True)[:-1]))
    (tmp_path / "one" / "scp.json").unlink()
    ScpRun(tmp_path / "one", resume=True, progress=False).run()
    assert (tmp_path / "one" / "experiments.jsonl").read_bytes() == log
    assert one.summary["parameters"]["model"]["drives"] == drives
