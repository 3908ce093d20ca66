"""The goal-conditioned environments (scpcore.envs.gym.ScpGoalEnv, ScpGoalVectorEnv, the SB3 VecEnv with a goal
reward): compute_reward gives every step's reward from the goals alone, the vector env is gymnasium's
SyncVectorEnv over the single env (seeding, masks, auto-resets), actions are clipped, a banked start is the fresh
start of its seed, and stable-baselines3's HER learns through the engine's reward."""

from __future__ import annotations

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import scpcore  # noqa: E402
from scpcore.envs import EnvBatch  # noqa: E402
from scpcore.envs.gym import ScpGoalEnv, ScpGoalVectorEnv  # noqa: E402

ARM = ["shoulder_pan_joint", "shoulder_lift_joint", "upperarm_roll_joint", "elbow_flex_joint", "forearm_roll_joint",
       "wrist_flex_joint", "wrist_roll_joint"]


@pytest.mark.parametrize("task,reward_type", [("reach_point", "sparse"), ("reach_point", "dense"),
                                              ("push", "dense")])
def test_compute_reward_gives_each_steps_reward_from_its_goals_alone_vectorised(
        apartment: scpcore.Model, task: str, reward_type: str) -> None:
    env = ScpGoalEnv(model=apartment, task=task, reward_type=reward_type, max_steps=12)
    observation, _ = env.reset(seed=4)
    rng = np.random.default_rng(0)
    achieved, desired, rewards = [], [], []
    for _ in range(12):
        observation, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, env.action_space.shape))
        assert env.compute_reward(observation["achieved_goal"], observation["desired_goal"], info) == reward
        assert env.compute_terminated(observation["achieved_goal"], observation["desired_goal"], info) == terminated
        achieved.append(observation["achieved_goal"])
        desired.append(observation["desired_goal"])
        rewards.append(reward)
        if terminated or truncated:
            break
    batch = env.compute_reward(np.array(achieved), np.array(desired), [{}] * len(rewards))
    assert batch.shape == (len(rewards),) and np.array_equal(batch, rewards)
    # Relabelled goals: the reward of any pair, 0 at the goal, the success radius (0.05 m) the edge.
    goal = np.array(desired[0])
    near, far = goal + np.float32([0.049, 0, 0]), goal + np.float32([0.051, 0, 0])
    expected = [0.0, 0.0, -1.0] if reward_type == "sparse" else [0.0, -0.049, -0.051]
    assert env.compute_reward(np.array([goal, near, far]), np.array([goal] * 3), None) == pytest.approx(expected,
                                                                                                     abs=1e-6)
    env.close()


def test_reaching_the_goal_does_not_end_a_goal_conditioned_episode(apartment: scpcore.Model) -> None:
    """The GoalEnv convention (HER reuses stored end flags for relabelled goals): only the step limit or a failure
    ends an episode. A goal radius wider than the room makes every step a success."""
    env = ScpGoalEnv(model=apartment, task="reach_point", max_steps=5, success_radius_m=50.0)
    env.reset(seed=1)
    for step in range(5):
        _, reward, terminated, truncated, info = env.step(np.zeros(env.action_space.shape))
        assert info["is_success"] and reward == 0.0 and not terminated and not info["is_failure"]
    assert truncated


def test_actions_outside_the_box_are_clipped_to_it(apartment: scpcore.Model) -> None:
    clipped, bounded = (ScpGoalEnv(model=apartment, dofs=ARM) for _ in range(2))
    clipped.reset(seed=2)
    bounded.reset(seed=2)
    wild = np.array([1.7, -3.0, 0.2, 1.0001, -1.2, 0.0, 9.0], np.float32)
    first, second = clipped.step(wild)[0], bounded.step(np.clip(wild, -1, 1))[0]
    assert all(np.array_equal(first[key], second[key]) for key in first)
    assert clipped.action_space.dtype == np.float32 and clipped.observation_space["observation"].dtype == np.float32


def test_the_goal_vector_env_is_gymnasiums_sync_vector_env_over_the_single_env(apartment: scpcore.Model) -> None:
    """Same seed, same actions: the same observations, rewards, end flags and info (with its masks) through
    auto-resets, with a start bank shared by the environments."""
    count, steps = 3, 11
    kwargs = dict(model=apartment, dofs=ARM, max_steps=4, start_bank_size=2, start_bank_seed=70)
    vector = ScpGoalVectorEnv(count, num_threads=2, **kwargs)
    sync = gymnasium.vector.SyncVectorEnv([lambda: ScpGoalEnv(**kwargs) for _ in range(count)])
    mine, theirs = vector.reset(seed=40), sync.reset(seed=40)
    assert all(np.array_equal(mine[0][key], theirs[0][key]) for key in mine[0]) and mine[1] == theirs[1] == {}
    rng = np.random.default_rng(5)
    reported = silent = 0
    for _ in range(steps):
        actions = rng.uniform(-1, 1, (count, len(ARM))).astype(np.float32)
        a, b = vector.step(actions), sync.step(actions)
        assert all(np.array_equal(a[0][key], b[0][key]) for key in a[0])
        for ours, reference in zip(a[1:4], b[1:4]):
            assert np.array_equal(ours, reference)
        assert sorted(a[4]) == sorted(b[4])
        for key in a[4]:
            assert np.array_equal(a[4][key], b[4][key]), key
        if a[4]:
            assert sorted(a[4]) == ["_is_failure", "_is_success", "is_failure", "is_success"]
            reported += 1
        else:
            silent += 1  # every environment auto-reset in this step: none reports, as in SyncVectorEnv
    assert reported >= 8 and silent >= 2
    vector.close()
    sync.close()


def test_a_banked_start_is_the_fresh_start_of_its_seed(apartment: scpcore.Model) -> None:
    """Entry j of a bank seeded s is the fresh start of seed s + j; every episode starts from one of them (goals
    drawn per episode, so the comparison leaves the desired goal out)."""
    kwargs = dict(task="reach_point", reward_type="sparse", dofs=ARM, num_threads=2)
    fresh = EnvBatch(apartment, 3, **kwargs)
    starts, _ = fresh.reset([500, 501, 502])
    without_goal = slice(0, fresh.desired_goal_slice.start)
    banked = EnvBatch(apartment, 8, start_bank_size=3, start_bank_seed=500, **kwargs)
    first, _ = banked.reset(list(range(8)))
    used = set()
    for row in first:
        matches = [j for j in range(3) if np.array_equal(row[without_goal], starts[j][without_goal])]
        assert len(matches) == 1, "a banked start that is no fresh start"
        used.add(matches[0])
    assert len(used) >= 2
    one = EnvBatch(apartment, 1, start_bank_size=1, start_bank_seed=501, **kwargs)
    assert np.array_equal(one.reset([12345])[0][0][without_goal], starts[1][without_goal])


def test_a_reset_without_seeds_starts_the_episode_an_auto_reset_would(apartment: scpcore.Model) -> None:
    kwargs = dict(dofs=ARM[:2], max_steps=2, num_threads=1)
    manual, automatic = EnvBatch(apartment, 2, **kwargs), EnvBatch(apartment, 2, **kwargs)
    manual.reset([8, 9])
    automatic.reset([8, 9])
    hold = np.full((2, 2), 0.3)
    for _ in range(2):
        manual.step(hold)
        automatic.step(hold)
    assert np.array_equal(manual.reset(None)[0], automatic.step(hold).observations)
    with pytest.raises(scpcore.InvalidArgumentError, match="there was no first one"):
        EnvBatch(apartment, 1, **kwargs).reset(None)


def test_shaped_batches_and_bad_goals_are_refused_by_compute_reward(apartment: scpcore.Model) -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="shaped reward depends on more than the goals"):
        EnvBatch(apartment, 1).compute_reward(np.zeros(3), np.zeros(3))
    goal = EnvBatch(apartment, 1, task="reach_point", reward_type="dense")
    with pytest.raises(scpcore.InvalidArgumentError, match="expected achieved and desired goals of one shape"):
        goal.compute_reward(np.zeros((2, 3)), np.zeros((3, 3)))
    with pytest.raises(scpcore.InvalidArgumentError, match="needs a task whose success is a distance"):
        EnvBatch(apartment, 1, task="reach", reward_type="sparse")
    with pytest.raises(scpcore.InvalidArgumentError, match="reward_type: expected one of shaped, sparse, dense"):
        EnvBatch(apartment, 1, reward_type="binary")


def test_her_relabels_through_the_engines_reward_in_the_stable_baselines3_vec_env(apartment: scpcore.Model) -> None:
    sb3 = pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.vec_env import VecNormalize

    from scpcore.envs.sb3 import Sb3VecEnv

    vector = Sb3VecEnv(apartment, 2, task="reach_point", reward_type="sparse", dofs=ARM, max_steps=20, seed=3,
                       num_threads=2, start_bank_size=4)
    model = sb3.SAC("MultiInputPolicy", VecNormalize(vector, norm_reward=False), learning_starts=60, batch_size=32,
                    replay_buffer_class=sb3.HerReplayBuffer,
                    replay_buffer_kwargs=dict(n_sampled_goal=4, goal_selection_strategy="future"),
                    policy_kwargs=dict(net_arch=[32, 32]), seed=0)
    model.learn(160)
    buffer = model.replay_buffer
    assert buffer.size() == 80 and model.num_timesteps == 160
    sample = buffer.sample(256)  # 80 % relabelled with achieved goals of the same episode
    rewards = sample.rewards.numpy().ravel()
    recomputed = vector.compute_reward(sample.next_observations["achieved_goal"].numpy(),
                                       sample.observations["desired_goal"].numpy(), None)
    assert np.array_equal(rewards, recomputed)
    assert set(np.unique(rewards)) == {-1.0, 0.0}  # relabelled goals reached: the future goal of the same step
    vector.seed(11)
    vector.reset()
    for _ in range(20):  # max_steps: the last step ends both episodes
        _, step_rewards, dones, infos = vector.step(np.zeros((2, len(ARM))))
    assert dones.all() and all(info["TimeLimit.truncated"] for info in infos)
    for info, reward in zip(infos, step_rewards):
        last = info["terminal_observation"]
        assert set(last) == {"observation", "achieved_goal", "desired_goal"}
        assert vector.compute_reward(last["achieved_goal"], last["desired_goal"], info) == reward
    assert vector.env_method("compute_reward", np.zeros((5, 3)), np.zeros((5, 3)), [{}] * 5,
                             indices=[0])[0].tolist() == [0.0] * 5
