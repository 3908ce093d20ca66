"""What a learner is given (issue 38): the grip point between Fetch's fingers, on the wrist's roll axis; the
observation with every DOF, acting or not, and the drives' lag; per-DOF action scales that bound a full action's
step of the grip point; position-delta actions; reach goals the arm has been to and a push task sized as
FetchPush; the scripted controller's ceiling; gymnasium.make_vec as gymnasium calls it."""

from __future__ import annotations

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import scpcore  # noqa: E402
from scpcore.envs import EnvBatch  # noqa: E402
from scpcore.envs.gym import ScpGoalEnv, ScpGoalVectorEnv  # noqa: E402
from scpcore.envs.scales import GRIP_STEP_M, grip_displacements, grip_limited_scales, table_path  # noqa: E402
from scpcore.rl.ceiling import joint_positions  # noqa: E402

ARM = ["shoulder_pan_joint", "shoulder_lift_joint", "upperarm_roll_joint", "elbow_flex_joint", "forearm_roll_joint",
       "wrist_flex_joint", "wrist_roll_joint"]


def pose_matrix(pose: np.ndarray) -> np.ndarray:
    """A body pose (x, y, z, qx, qy, qz, qw) as a 4 x 4 matrix."""
    x, y, z, w = pose[3:7]
    rotation = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    matrix = np.eye(4)
    matrix[:3, :3], matrix[:3, 3] = rotation, pose[:3]
    return matrix


def test_fetchs_grip_point_is_the_centre_between_its_finger_pads(apartment: scpcore.Model) -> None:
    assert apartment.body_names[apartment.grip_body_id] == "gripper_link"
    assert "fetch.grip.json" in apartment.grip_source
    world = scpcore.World(apartment)
    world.sample_start(5)
    pads = [pose_matrix(world.body_pose(name)) @ np.array([0.03, 0.0, 0.0, 1.0])
            for name in ("l_gripper_finger_link", "r_gripper_finger_link")]
    base = np.linalg.inv(pose_matrix(world.body_pose(apartment.root_body_id)))
    between = (base @ ((pads[0] + pads[1]) / 2))[:3]
    assert np.allclose(apartment.grip_point(world.joint_positions()), between, atol=1e-9)
    # The environment observes that point: forward kinematics of its observed joints gives its observed grip.
    env = EnvBatch(apartment, 1, task="reach_point", reward_type="dense", dofs=ARM)
    observation = env.reset([5])[0][0]
    field = env.observation_fields
    q = joint_positions(apartment, observation[field["joint_positions"]])  # continuous joints as cos, sin
    assert np.allclose(apartment.grip_point(q), observation[field["grip"]], atol=1e-6)


def test_rolling_the_wrist_moves_the_grip_point_less_than_a_centimetre(apartment: scpcore.Model) -> None:
    q = np.zeros(apartment.dof_count)
    q[apartment.dof_index("elbow_flex_joint")] = 1.2
    roll = apartment.dof_index("wrist_roll_joint")
    points = []
    for angle in np.linspace(-np.pi, np.pi, 13):
        q[roll] = angle
        points.append(apartment.grip_point(q))
    assert np.ptp(np.array(points), axis=0).max() < 0.01
    # In the simulation: full wrist-roll actions for a second.
    env = ScpGoalEnv(model=apartment, dofs=["wrist_roll_joint"], action_scales=None)
    first, _ = env.reset(seed=3)
    for _ in range(10):
        last, *_ = env.step(np.ones(1, np.float32))
    assert np.linalg.norm(last["achieved_goal"] - first["achieved_goal"]) < 0.01


def test_the_drives_lag_shows_in_the_observation(apartment: scpcore.Model) -> None:
    """The robot file's acceleration-limited drives keep moving after an action ends: the observation says how
    far the joint still has to go."""
    env = EnvBatch(apartment, 1, task="reach_point", reward_type="dense", dofs=["shoulder_pan_joint"])
    lags, q = env.observation_fields["drive_lags"], env.observation_fields["joint_positions"]
    pan = apartment.dof_index("shoulder_pan_joint")
    start, _ = env.reset([9])
    moved = env.step(np.ones((1, 1))).observations
    lag = moved[0, lags][pan]
    assert lag > 0.01  # the commanded position leads the joint
    held = env.step(np.zeros((1, 1))).observations
    # It keeps moving with no action.
    assert joint_positions(apartment, held[0, q])[pan] - joint_positions(apartment, moved[0, q])[pan] > 0.5 * lag
    assert abs(held[0, lags][pan]) < abs(lag)
    assert start[0, lags][pan] == pytest.approx(0.0, abs=5e-3)  # a settled start keeps no lag


def test_the_paper_drives_keep_no_lag_so_the_lag_reads_zero() -> None:
    model = scpcore.Model("fetch", "apartment", drives="paper")
    env = EnvBatch(model, 1, task="reach_point", reward_type="dense", dofs=ARM)
    env.reset([9])
    moved = env.step(np.ones((1, len(ARM)))).observations
    assert np.all(moved[0, env.observation_fields["drive_lags"]] == 0.0)


def test_an_action_times_its_scale_is_the_unscaled_action_of_that_size(apartment: scpcore.Model) -> None:
    scales = [0.5, 0.25, 1.0]
    dofs = ARM[:3]
    scaled = EnvBatch(apartment, 1, task="reach_point", reward_type="dense", dofs=dofs, action_scales=scales)
    plain = EnvBatch(apartment, 1, task="reach_point", reward_type="dense", dofs=dofs)
    assert np.array_equal(scaled.reset([4])[0], plain.reset([4])[0])
    action = np.array([[1.0, -0.8, 0.3]])
    for _ in range(3):
        a, b = scaled.step(action).observations, plain.step(action * scales).observations
        assert np.array_equal(a, b)
    # The gymnasium class clips first, then scales: 3.0 is a full action, half the DOF's speed.
    env = ScpGoalEnv(model=apartment, dofs=dofs, action_scales=scales)
    env.reset(seed=4)
    unclipped = env.step(np.array([3.0, -0.8, 0.3], np.float32))[0]
    twin = ScpGoalEnv(model=apartment, dofs=dofs, action_scales=scales)
    twin.reset(seed=4)
    clipped = twin.step(np.array([1.0, -0.8, 0.3], np.float32))[0]
    assert all(np.array_equal(unclipped[k], clipped[k]) for k in unclipped)


def test_bad_action_scales_are_refused_by_name(apartment: scpcore.Model) -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match=r"action_scales\[1\] must lie in \(0, 1\], got 1.5"):
        EnvBatch(apartment, 1, dofs=ARM[:2], action_scales=[0.5, 1.5])
    with pytest.raises(scpcore.InvalidArgumentError, match="expected one per acting DOF \\(2\\), got 3"):
        EnvBatch(apartment, 1, dofs=ARM[:2], action_scales=[0.5, 0.5, 0.5])
    with pytest.raises(scpcore.InvalidArgumentError, match="action_scales: expected 'grip', None"):
        ScpGoalEnv(model=apartment, dofs=ARM[:2], action_scales="fast")


def test_the_committed_scales_replay_and_bound_a_full_actions_step(apartment: scpcore.Model) -> None:
    """The table's displacements reproduce to the bit on the first starts they were measured on; its scales are
    the rule's (refinement only lowers them); and under them a full action moved the grip point at most about
    5 cm at the median, for every DOF of every entry (measured when the table was written)."""
    import json

    entries = json.loads(table_path().read_text())["entries"]
    entry = entries["fetch/apartment/urdf/velocity/sequential_impulse/reach"]
    assert entry["model_fingerprint"] == apartment.fingerprint
    stored = np.array(entry["displacements_m"])
    replayed = grip_displacements(apartment, scpcore.engine.starts.START_DISTRIBUTIONS["reach"], starts=2)
    assert np.array_equal(replayed, stored[:2])
    for key, entry in entries.items():
        names = list(entry["scales"])
        scales = np.array([entry["scales"][n] for n in names])
        rule = grip_limited_scales(np.array(entry["displacements_m"]))
        assert np.all(scales <= rule) and np.all((scales == rule) | (scales < 1.0)), key
        scaled = np.array([entry["scaled_median_displacement_m"][n] for n in names])
        assert np.all(scaled <= GRIP_STEP_M * 1.1), (key, dict(zip(names, scaled)))


def test_position_delta_actions_move_the_commanded_position_by_the_scaled_travel() -> None:
    model = scpcore.Model("fetch", "apartment", drives="paper", actions="position")
    env = ScpGoalEnv(model=model, dofs=["elbow_flex_joint"], action_scales=[0.5])
    field = env.observation_fields
    first, _ = env.reset(seed=2)
    elbow = model.dof_index("elbow_flex_joint")
    env.step(np.ones(1, np.float32))
    for _ in range(5):
        settled, *_ = env.step(np.zeros(1, np.float32))
    travel = model.dofs[elbow].max_velocity * model.physics_dt * model.steps_per_action
    q = [joint_positions(model, o["observation"][field["joint_positions"]].astype(np.float64))[elbow]
         for o in (first, settled)]
    assert q[1] - q[0] == pytest.approx(0.5 * travel, abs=2e-3)


def test_make_vec_builds_the_engines_vector_env_as_gymnasium_calls_it() -> None:
    vector = gymnasium.make_vec("scpcore/ApartmentFetchReachPoint-v2", num_envs=2)
    assert isinstance(vector.unwrapped, ScpGoalVectorEnv)
    observations, _ = vector.reset(seed=7)
    single = gymnasium.make("scpcore/ApartmentFetchReachPoint-v2")
    first, _ = single.reset(seed=7)
    assert all(np.array_equal(observations[k][0], first[k]) for k in first)
    actions = np.full((2, vector.single_action_space.shape[0]), 0.3, np.float32)
    stepped = vector.step(actions)[0]
    alone = single.step(actions[0])[0]
    assert all(np.array_equal(stepped[k][0], alone[k]) for k in alone)
    with pytest.raises(scpcore.InvalidArgumentError, match="max_episode_steps \\(50\\) and max_steps \\(9\\) differ"):
        gymnasium.make_vec("scpcore/ApartmentFetchReachPoint-v2", num_envs=2, max_steps=9)
    vector.close()
    single.close()


def test_the_registered_push_puts_the_object_within_reach_and_the_goal_beyond_the_success_radius() -> None:
    env = gymnasium.make("scpcore/ApartmentFetchPush-v2")
    fields = env.unwrapped.observation_fields
    for seed in range(4):
        observation, _ = env.reset(seed=seed)
        assert np.linalg.norm(observation["observation"][fields["grip_to_object"]]) <= 0.25 + 1e-6
        # The achieved goal is the object: its goal lies 0.10-0.15 m away on its surface.
        distance = np.linalg.norm(observation["achieved_goal"] - observation["desired_goal"])
        assert 0.10 - 1e-5 <= distance <= 0.15 + 1e-5
        _, reward, *_ = env.step(np.zeros(env.action_space.shape, np.float32))
        assert reward == -1.0  # holding still is no success
    env.close()


def test_the_reach_goals_are_points_the_arm_reached_and_the_controller_reaches_them() -> None:
    """The committed ceiling replays: the scripted controller on the first held-out starts gives the committed
    per-start outcome to the bit, and reaches them."""
    import json
    from pathlib import Path

    from scpcore.engine.starts import START_DISTRIBUTIONS
    from scpcore.envs.gym import engine_seed
    from scpcore.rl.ceiling import run_ceiling
    from scpcore.rl.parameters import RlParameters

    committed = json.loads((Path(__file__).parents[2] / "studies" / "rl" / "results" / "v2" / "ceiling_all.json").read_text())
    p = RlParameters()
    model = p.make_model()
    dofs = list(model.dof_names)
    assert committed["dofs"] == dofs and committed["action_scales"] == p.scales_of(model, dofs)
    result = run_ceiling(model, dofs, [engine_seed(p.eval_seed + j) for j in range(3)],
                         action_scales=p.scales_of(model, dofs), sampler=START_DISTRIBUTIONS["reach"])
    assert result.final_distance_m.tolist() == committed["final_distance_m"][:3]
    assert result.success.tolist() == committed["success"][:3] == [True] * 3


def test_full_actions_into_a_joint_limit_stop_at_it_under_the_registered_drives() -> None:
    """What a learner is trained on must hold its joint limits: sustained full actions into them stop there (the
    paper profile's motors push through them: CHANGELOG 0.14.0)."""
    env = gymnasium.make("scpcore/ApartmentFetchReachPoint-v2").unwrapped
    model = env.model
    observation, _ = env.reset(seed=0)
    q_field = env.observation_fields["joint_positions"]
    for name, direction in (("torso_lift_joint", 1.0), ("elbow_flex_joint", -1.0), ("shoulder_lift_joint", -1.0)):
        env.reset(seed=0)
        action = np.zeros(env.action_space.shape, np.float32)
        action[model.dof_index(name)] = direction
        for _ in range(40):
            observation, *_ = env.step(action)
        dof = model.dofs[model.dof_index(name)]
        q = joint_positions(model, observation["observation"][q_field].astype(np.float64))[model.dof_index(name)]
        assert dof.lower - 0.01 <= q <= dof.upper + 0.01, (name, q, dof.lower, dof.upper)
    env.close()


@pytest.mark.slow  # starts redrawn until one has such an object: 10-20 s
def test_push_clear_draws_an_object_a_push_slides_on_a_raised_top_with_nothing_on_its_path(
        apartment: scpcore.Model) -> None:
    from scpcore.rl.push_controller import object_extents

    extents = object_extents(apartment)
    batch = EnvBatch(apartment, 4, task="push_clear", reward_type="sparse", max_steps=5, num_threads=1,
                     sampler=scpcore.engine.starts.START_DISTRIBUTIONS["near_object"], object_max_distance_m=0.25,
                     goal_range_m=(0.10, 0.15))
    observations, _ = batch.reset([11, 12, 13, 14])
    chosen = batch.task_objects()
    assert len(set(chosen.tolist())) > 1  # not one object every time
    for body, row in zip(chosen, observations):
        extent, mass = extents[int(body)], apartment.body_masses[int(body)]
        height = extent.top_m + extent.bottom_m
        assert height >= 0.05 and mass <= 2.0, apartment.body_names[body]
        distance = np.linalg.norm(row[batch.achieved_goal_slice] - row[batch.desired_goal_slice])
        assert 0.10 - 1e-5 <= distance <= 0.15 + 1e-5
    # push's own draws from the same seeds take objects push_clear never would (a book, a remote, a bottle).
    plain = EnvBatch(apartment, 16, task="push", reward_type="sparse", max_steps=5, num_threads=1,
                     sampler=scpcore.engine.starts.START_DISTRIBUTIONS["reach"], object_max_distance_m=0.25,
                     goal_range_m=(0.10, 0.15))
    plain.reset(list(range(16)))
    heights = [extents[int(b)].top_m + extents[int(b)].bottom_m for b in plain.task_objects()]
    assert min(heights) < 0.05
    batch.close()
    plain.close()


def test_the_push_controller_reads_each_objects_extent_from_the_scene_file(apartment: scpcore.Model) -> None:
    from scpcore.rl.push_controller import object_extents

    extents = object_extents(apartment)
    assert set(extents) == set(apartment.object_body_ids)
    mug = extents[apartment.body_names.index("mug_blue")]  # a cylinder, radius 0.04, 0.1 long, about its centre
    assert (mug.radius_m, mug.bottom_m, mug.top_m) == pytest.approx((0.04, 0.05, 0.05))
    book = extents[apartment.body_names.index("book_red")]  # a 0.22 x 0.15 x 0.03 box: its half diagonal
    assert (book.radius_m, book.bottom_m, book.top_m) == pytest.approx((np.hypot(0.11, 0.075), 0.015, 0.015))
    chair = extents[apartment.body_names.index("chair_kitchen")]  # parts offset from its origin on the floor
    assert chair.bottom_m == pytest.approx(0.0, abs=1e-9) and chair.top_m > 0.48


@pytest.mark.slow  # 8 episodes of 50 actions with the controller's kinematics in Python: about 10 s
def test_the_push_controller_pushes_most_development_objects_into_their_goals(apartment: scpcore.Model) -> None:
    from scpcore.envs.gym import engine_seed
    from scpcore.rl.parameters import RlParameters
    from scpcore.rl.push_controller import run_push_ceiling

    # The controller's development episodes (protocol_v3_environment.md, amendment of 2026-12-25), not the
    # held-out ones its ceiling is read on.
    p = RlParameters.of(task="push_clear")
    model = p.make_model()
    dofs = list(model.dof_names)
    seeds = [engine_seed(2_000_000 + j) for j in range(8)]
    result = run_push_ceiling(model, dofs, seeds, task="push_clear", action_scales=p.scales_of(model, dofs),
                              sampler=scpcore.engine.starts.START_DISTRIBUTIONS[p.starts], start_bank_size=256,
                              **p.task_sizing())
    # The third controller pushes all 8 there (0.91 of 384 development episodes): 6 leaves room for a CPU whose
    # floating point takes an episode another way, not for the second controller's 3 of 8.
    assert result.success.sum() >= 6, (result.success, result.final_distance_m)
    assert (result.final_distance_m < result.start_distance_m).all(), (result.start_distance_m,
                                                                       result.final_distance_m)
