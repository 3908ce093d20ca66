"""The gymnasium environments (scpcore.envs): every registered id passes gymnasium's checker; one seed and one
action sequence give the same bytes every time, and the vector env equals its environments stepped one by one,
through auto-resets; scripted hands reach and push with the reward and success the task documents; bad input is
refused by name."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import scpcore  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402
from scpcore.engine import task_names  # noqa: E402
from scpcore.engine.options import goal_conditioned_task_names  # noqa: E402
from scpcore.envs import EnvBatch  # noqa: E402
from scpcore.envs.gym import ENV_IDS, ROBOTS, ScpEnv, ScpVectorEnv, engine_seed  # noqa: E402

ARM = ["shoulder_pan_joint", "shoulder_lift_joint", "upperarm_roll_joint", "elbow_flex_joint", "forearm_roll_joint",
       "wrist_flex_joint", "wrist_roll_joint"]
UPPER, FORE = 0.4, 0.35  # the bench arm's link lengths (robot_files.two_joint_arm)


def test_the_tasks_and_their_gymnasium_ids_come_from_the_library() -> None:
    assert task_names() == ["reach", "push", "reach_point", "push_clear"]
    assert goal_conditioned_task_names() == ["push", "reach_point", "push_clear"]
    # Per robot: three rewards of each goal-conditioned task, the shaped one of reach; push_clear (push-v3) for Fetch.
    assert len(ENV_IDS) == len(ROBOTS) * (1 + 3 * 2) + 3
    assert {"scpcore/ApartmentFetchReachShaped-v2", "scpcore/ApartmentFetchPush-v2",
            "scpcore/ApartmentFetchPushDense-v2", "scpcore/ApartmentFetchReachPoint-v2",
            "scpcore/ApartmentJackRabbotPushShaped-v2"} <= set(ENV_IDS)
    assert not any(env_id.split("/")[1].startswith(("FetchReach", "FetchPush")) for env_id in ENV_IDS)
    spec = gymnasium.spec("scpcore/ApartmentFetchReachPoint-v2")
    assert spec.max_episode_steps == 50
    assert spec.kwargs["start_bank_size"] == 256 and spec.kwargs["start_bank_seed"] == 0
    # What the environment is, in its spec: the drives, the action interface and scales, the solver.
    assert spec.kwargs["drives"] == "urdf" and spec.kwargs["actions"] == "velocity"
    assert spec.kwargs["action_scales"] == "grip" and spec.kwargs["solver"] == "direct"
    push = gymnasium.spec("scpcore/ApartmentFetchPush-v2").kwargs
    assert push["solver"] == "sequential_impulse"
    assert push["object_max_distance_m"] == 0.25 and push["goal_range_m"] == (0.10, 0.15)
    # Push's third version is the engine task push_clear, for Fetch only (the robot its ceiling was shown with),
    # from near-object starts with the generalized solver.
    assert {"scpcore/ApartmentFetchPush-v3", "scpcore/ApartmentFetchPushDense-v3",
            "scpcore/ApartmentFetchPushShaped-v3"} <= set(ENV_IDS)
    assert not any("JackRabbotPush" in env_id and env_id.endswith("-v3") for env_id in ENV_IDS)
    clear = gymnasium.spec("scpcore/ApartmentFetchPush-v3").kwargs
    assert clear["task"] == "push_clear" and clear["starts"] == "near_object" and clear["solver"] == "generalized"
    assert clear["object_max_distance_m"] == 0.25 and clear["goal_range_m"] == (0.10, 0.15)
    assert "starts" not in push  # -v2's kwargs are as they were


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_every_registered_id_makes_a_vector_env_of_the_asked_size_through_gymnasium(env_id: str) -> None:
    vector = gymnasium.make_vec(env_id, num_envs=2, start_bank_size=2)  # make_vec passes the spec's 50 steps
    observations, _ = vector.reset(seed=5)
    assert vector.num_envs == 2 and vector.observation_space.contains(observations)
    _, rewards, terminated, truncated, _ = vector.step(vector.action_space.sample())
    assert rewards.shape == terminated.shape == truncated.shape == (2,)
    vector.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_every_registered_id_passes_the_gymnasium_and_stable_baselines3_checkers_without_warnings(
        env_id: str) -> None:
    sb3_checker = pytest.importorskip("stable_baselines3.common.env_checker")
    env = gymnasium.make(env_id, max_steps=10, render_mode="rgb_array", start_bank_size=4)  # fewer starts to draw
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
        sb3_checker.check_env(env.unwrapped)
    assert [str(warning.message) for warning in caught] == []
    observation, _ = env.reset(seed=1)
    assert env.observation_space.contains(observation)
    assert env.render().shape == (128, 128, 3)
    env.close()


def play(env, seed: int, actions: list[np.ndarray]) -> list[bytes]:
    observation, _ = env.reset(seed=seed)
    record = [np.asarray(observation).tobytes()]
    for action in actions:
        observation, reward, terminated, truncated, info = env.step(action)
        record.append(np.asarray(observation).tobytes() + np.float64(reward).tobytes()
                      + bytes([terminated, truncated, info["is_success"]]))
    return record


def test_one_seed_and_one_action_sequence_give_the_same_bytes(apartment: scpcore.Model) -> None:
    rng = np.random.default_rng(0)
    actions = [rng.uniform(-1, 1, len(ARM)) for _ in range(12)]
    first = play(ScpEnv(model=apartment, dofs=ARM), 7, actions)
    again = play(ScpEnv(model=apartment, dofs=ARM), 7, actions)
    assert first == again
    assert play(ScpEnv(model=apartment, dofs=ARM), 8, actions) != first


def test_the_vector_env_equals_its_environments_stepped_one_by_one_through_auto_resets(
        apartment: scpcore.Model) -> None:
    count, steps, max_steps = 3, 14, 5  # every environment ends and auto-resets twice
    vector = ScpVectorEnv(count, model=apartment, dofs=ARM, max_steps=max_steps, num_threads=2, action_scales=None)
    singles = [EnvBatch(apartment, 1, dofs=ARM, max_steps=max_steps, num_threads=1) for _ in range(count)]
    rng = np.random.default_rng(1)
    actions = rng.uniform(-1, 1, (steps, count, len(ARM)))
    observations, _ = vector.reset(seed=40)
    for i, single in enumerate(singles):
        assert np.array_equal(single.reset([engine_seed(40 + i)])[0][0], observations[i])
    ends = 0
    for k in range(steps):
        observations, rewards, terminated, truncated, info = vector.step(actions[k])
        ends += int(terminated.sum() + truncated.sum())
        for i, single in enumerate(singles):
            alone = single.step(actions[k, i:i + 1])
            assert np.array_equal(alone.observations[0], observations[i]), (k, i)
            assert alone.rewards[0] == rewards[i] and alone.truncated[0] == truncated[i]
            assert alone.terminated[0] == terminated[i]
            assert alone.success[0] == info.get("is_success", np.zeros(count, bool))[i]
    assert ends >= 2 * count
    vector.close()


def inverse_kinematics(radius: float, angle: float) -> np.ndarray:
    """Shoulder and elbow angles that put the bench arm's hand at (radius, angle) around its base."""
    cosine = np.clip((radius**2 - UPPER**2 - FORE**2) / (2 * UPPER * FORE), -1.0, 1.0)
    elbow = np.arccos(cosine)
    return np.array([angle - np.arctan2(FORE * np.sin(elbow), UPPER + FORE * np.cos(elbow)), elbow])


def toward(q: np.ndarray, target: np.ndarray) -> np.ndarray:
    return np.clip((target - q) / (1.5 * 0.1), -1.0, 1.0)  # one action moves at most 1.5 rad/s x 0.1 s


def polar(point: np.ndarray) -> tuple[float, float]:
    return float(np.hypot(point[0], point[1])), float(np.arctan2(point[1], point[0]))


def test_a_hand_driven_into_the_object_raises_the_reach_reward_to_a_touch(bench: scpcore.Model) -> None:
    env = ScpEnv(model=bench, task="reach", starts="anywhere", max_steps=40, action_scales=None)
    field = env.observation_fields
    observation, _ = env.reset(seed=2)
    rewards = []
    for _ in range(40):
        # The object's centre: the hand meets its side.
        target = inverse_kinematics(*polar(observation[field["object_position"]][:2]))
        observation, reward, terminated, truncated, info = env.step(toward(observation[field["joint_positions"]],
                                                                           target))
        rewards.append(reward)
        if terminated or truncated:
            break
    assert terminated and info["is_success"]  # touching the object is the reach task's success
    assert rewards[-1] > rewards[0] + 0.03
    assert reward == pytest.approx(-np.linalg.norm(observation[field["grip_to_object"]]), abs=1e-9)


@pytest.mark.parametrize("seed", [10, 39])
def test_a_scripted_sweep_pushes_the_box_onto_its_goal(bench: scpcore.Model, seed: int) -> None:
    """Seeds whose goal (8 cm from the box) lies along the arc the arm sweeps: fold, turn behind the box,
    unfold, then sweep the forearm through the box."""
    env = ScpEnv(model=bench, task="push", starts="anywhere", max_steps=80, goal_range_m=(0.08, 0.08),
                 action_scales=None)
    field = env.observation_fields
    observation, _ = env.reset(seed=seed)
    box_radius, box_angle = polar(observation[field["object_position"]][:2])
    goal_radius, goal_angle = polar(observation[field["goal"]][:2])
    assert abs(goal_radius - box_radius) < 0.02
    assert np.linalg.norm(observation[field["object_to_goal"]][:2]) == pytest.approx(0.08)
    side = np.sign(goal_angle - box_angle)
    hand_angle = polar(observation[field["grip"]][:2])[1]
    plan = [inverse_kinematics(0.2, hand_angle), inverse_kinematics(0.2, box_angle - side * 0.45),
            inverse_kinematics(box_radius + 0.05, box_angle - side * 0.45)]
    first_reward = None
    for _ in range(80):
        q = observation[field["joint_positions"]]
        if plan and np.abs(plan[0] - q).max() < 0.02:
            plan.pop(0)
        target = plan[0] if plan else inverse_kinematics(box_radius + 0.05,
                                                         polar(observation[field["grip"]][:2])[1] + side * 0.04)
        observation, reward, terminated, truncated, info = env.step(toward(q, target))
        first_reward = reward if first_reward is None else first_reward
        if terminated or truncated:
            break
    assert terminated and info["is_success"]
    assert np.linalg.norm(observation[field["object_to_goal"]][:2]) < 0.05  # horizontally
    assert reward > first_reward


@pytest.mark.slow  # 25 s
def test_an_object_knocked_off_its_table_costs_the_rest_of_the_episode(apartment: scpcore.Model) -> None:
    """Every push step costs, so a fall must not end the episode cheaply: the falling step's reward is the fallen
    state's cost (full distance to the goal, plus the approach term) for each action left, itself included."""
    max_steps = 30
    pool = EnvBatch(apartment, 16, task="push", max_steps=max_steps, goal_range_m=(0.05, 0.10), num_threads=2,
                   autoreset="same_step")
    pool.reset(list(range(16)))
    rng = np.random.default_rng(0)
    steps = np.zeros(16, dtype=int)
    falls = 0
    for _ in range(120):
        result = pool.step(rng.uniform(-1.0, 1.0, (16, pool.action_size)))
        steps += 1
        for i in np.flatnonzero(result.terminated & ~result.success.astype(bool)):
            last = result.final_observations[i]
            to_goal = last[pool.observation_fields["object_to_goal"]]
            cost = np.linalg.norm(to_goal) + 0.1 * np.linalg.norm(last[pool.observation_fields["grip_to_object"]])
            assert to_goal[2] < -0.09  # it fell: 0.1 m below the goal's height (the base frame may tilt a little)
            assert result.rewards[i] == pytest.approx(-cost * (max_steps - steps[i] + 1), rel=1e-9)
            falls += 1
        steps[result.terminated | result.truncated] = 0
    assert falls >= 2  # random arm swings knock objects off in about 6 % of episodes


def test_bad_actions_and_ids_are_refused_by_name(apartment: scpcore.Model) -> None:
    env = ScpEnv(model=apartment, dofs=ARM)
    env.reset(seed=0)
    for action, message in ((np.full(7, np.nan), "action 0 must be finite, got nan"),
                            (np.zeros(6), "action: expected shape \\(7,\\), got \\(6,\\)")):
        with pytest.raises(scpcore.InvalidArgumentError, match=message):
            env.step(action)
    vector = ScpVectorEnv(2, model=apartment, dofs=ARM, num_threads=1)
    vector.reset(seed=0)
    with pytest.raises(scpcore.InvalidArgumentError, match="actions: expected shape \\(2, 7\\)"):
        vector.step(np.zeros((3, 7)))
    bad = np.zeros((2, 7))
    bad[1, 3] = np.inf
    with pytest.raises(scpcore.InvalidArgumentError, match="env 1: action 3 must be finite"):
        vector.step(bad)
    twin = ScpVectorEnv(2, model=apartment, dofs=ARM, num_threads=1)
    twin.reset(seed=0)
    hold = np.full((2, 7), 0.5)
    assert np.array_equal(vector.step(hold)[0], twin.step(hold)[0])  # the refused step moved nothing
    with pytest.raises(scpcore.InvalidArgumentError, match="unknown DOF 'elbow'"):
        ScpEnv(model=apartment, dofs=["elbow"], action_scales=None)
    with pytest.raises(scpcore.InvalidArgumentError, match="dofs: elbow not DOFs of the model"):
        ScpEnv(model=apartment, dofs=["elbow"])
    with pytest.raises(scpcore.InvalidArgumentError, match="task: expected one of reach, push.*, got 'fly'"):
        ScpEnv(model=apartment, task="fly")
    with pytest.raises(gymnasium.error.NameNotFound, match="ApartmentFetchFly"):
        gymnasium.make("scpcore/ApartmentFetchFly-v2")


def test_same_step_auto_reset_is_next_step_auto_reset_one_call_earlier(apartment: scpcore.Model) -> None:
    """The ending step returns the new episode's first observation, and the ending one apart: what next-step
    auto-reset returns at the ending step and at the call after it."""
    kwargs = dict(dofs=ARM, max_steps=3, num_threads=1)
    same = EnvBatch(apartment, 2, autoreset="same_step", **kwargs)
    later = EnvBatch(apartment, 2, **kwargs)
    same.reset([3, 4])
    later.reset([3, 4])
    hold = np.full((2, len(ARM)), 0.2)
    for _ in range(2):
        assert np.array_equal(same.step(hold).observations, later.step(hold).observations)
    ending, ended = same.step(hold), later.step(hold)
    assert ending.truncated.all() and ended.truncated.all()
    assert np.array_equal(ending.final_observations, ended.observations)
    assert np.array_equal(ending.observations, later.step(hold).observations)  # the reset, one call later
    with pytest.raises(scpcore.InvalidArgumentError, match="autoreset: expected one of next_step, same_step"):
        EnvBatch(apartment, 1, autoreset="never")


def test_the_stable_baselines3_vec_env_hands_over_the_last_observation_of_each_episode(
        apartment: scpcore.Model) -> None:
    pytest.importorskip("stable_baselines3")
    from scpcore.envs.sb3 import Sb3VecEnv

    vector = Sb3VecEnv(apartment, 2, dofs=ARM[:2], max_steps=2, seed=9, num_threads=1)
    reference = EnvBatch(apartment, 2, dofs=ARM[:2], max_steps=2, num_threads=1)
    assert np.array_equal(vector.reset(), reference.reset([engine_seed(9), engine_seed(10)])[0])
    hold = np.full((2, 2), -0.4)
    vector.step(hold)
    reference.step(hold)
    observations, rewards, dones, infos = vector.step(hold)
    last = reference.step(hold)
    assert dones.all() and all(info["TimeLimit.truncated"] for info in infos)
    assert all(np.array_equal(info["terminal_observation"], last.observations[i]) for i, info in enumerate(infos))
    assert np.array_equal(rewards, last.rewards.astype(np.float32))
    assert np.array_equal(observations, reference.step(hold).observations)  # the next episode's start


def test_the_batchs_physics_counters_count_its_environments_physics_steps_and_reset(apartment: scpcore.Model) -> None:
    batch = EnvBatch(apartment, 3, task="push", dofs=ARM, max_steps=10, num_threads=1)
    batch.reset([1, 2, 3])
    batch.reset_physics_counters()  # the starts' settling is not a step's
    for _ in range(4):
        batch.step(np.zeros((3, len(ARM))))
    counters = batch.physics_counters()
    assert counters.steps == 3 * 4 * apartment.steps_per_action and counters.step_s > 0.0
    batch.reset_physics_counters()
    assert batch.physics_counters().steps == 0 and batch.physics_counters().step_s == 0.0
    batch.close()
