"""One run of the RL experiment: SAC (or sb3-contrib's TQC) with hindsight experience replay (stable-baselines3) on
the engine's goal-conditioned vector env, set up as rl-baselines3-zoo sets FetchReach (lr 1e-3, gamma 0.95, batch
256, 1,000 learning starts, [64, 64] networks, observations normalised by running statistics, HER "future" with 4
sampled goals), evaluated with the deterministic policy on held-out fresh starts at fixed checkpoints."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ..engine.core import Model
from ..engine.starts import START_DISTRIBUTIONS
from ..envs.gym import engine_seed, goal_observations
from ..envs.pool import EnvBatch
from .parameters import RlParameters

EPISODE_STEPS = 50  # the registered ids' max_episode_steps


def evaluate(policy: Any, normalise: Any, batch: EnvBatch, seeds: list[int]) -> tuple[float, float]:
    """(success rate, median final goal distance) of the deterministic policy over one episode from each start
    (success read at the episode's last step, as gymnasium-robotics and SB3's evaluation read it)."""
    state, _ = batch.reset(seeds)
    for _ in range(EPISODE_STEPS):
        actions, _ = policy.predict(normalise(goal_observations(batch, state)), deterministic=True)
        result = batch.step(np.clip(np.asarray(actions, dtype=np.float64), -1.0, 1.0))
        state = result.observations
    goals = goal_observations(batch, state)
    distance = np.linalg.norm(goals["achieved_goal"] - goals["desired_goal"], axis=1)
    return float(result.success.mean()), float(np.median(distance))


def learner_class(algorithm: str) -> Any:
    """SB3's SAC or sb3-contrib's TQC (in the .[rl] extra)."""
    if algorithm == "tqc":
        from sb3_contrib import TQC
        return TQC
    from stable_baselines3 import SAC
    return SAC


def train_and_evaluate(model: Model, parameters: RlParameters, dofs: list[str], seed: int,
                       on_checkpoint: Callable[[dict[str, Any]], None] | None = None,
                       tensorboard: tuple[Path, str] | None = None) -> dict[str, Any]:
    """One (DOF set, seed) run: its checkpoints' evaluation success and distance, and its training episodes';
    on_checkpoint, if given, sees each checkpoint's figures as they come. tensorboard: (folder, run name) for
    SB3's TensorBoard events (its training statistics, and eval/success and eval/distance_m at each
    checkpoint); they change nothing the run computes."""
    import torch
    from stable_baselines3 import HerReplayBuffer
    from stable_baselines3.common.vec_env import VecNormalize

    from ..envs.sb3 import Sb3VecEnv

    p = parameters
    torch.set_num_threads(1)  # a [64, 64] network gains nothing from more; runs go in parallel instead
    started = time.perf_counter()
    env = VecNormalize(Sb3VecEnv(model, 1, task=p.task, reward_type=p.reward_type, dofs=dofs,
                                 max_steps=EPISODE_STEPS, seed=seed, num_threads=p.threads,
                                 sampler=START_DISTRIBUTIONS["reach"], start_bank_size=p.start_bank_size),
                       norm_reward=False, gamma=p.gamma)
    learner = learner_class(p.algorithm)(
        "MultiInputPolicy", env, learning_rate=p.learning_rate, gamma=p.gamma, batch_size=p.batch_size,
        learning_starts=p.learning_starts, buffer_size=p.buffer_size, tau=p.tau, gradient_steps=p.gradient_steps,
        policy_kwargs=dict(net_arch=list(p.net_arch), n_critics=p.n_critics), replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs=dict(n_sampled_goal=p.n_sampled_goal, goal_selection_strategy="future"),
        seed=seed, device="cpu", verbose=0)
    if tensorboard:
        from stable_baselines3.common.logger import configure

        # One event file per run, in folder/run name, for the whole run (SB3 would start one per learn call).
        learner.set_logger(configure(str(tensorboard[0] / tensorboard[1]), ["tensorboard"]))
    evaluation = EnvBatch(model, p.eval_starts, task=p.task, reward_type=p.reward_type, dofs=dofs,
                          max_steps=EPISODE_STEPS, num_threads=p.threads, sampler=START_DISTRIBUTIONS["reach"])
    eval_seeds = [engine_seed(p.eval_seed + j) for j in range(p.eval_starts)]
    interval = p.steps // p.checkpoints
    checkpoints, success, distance, train_success = [], [], [], []
    for c in range(1, p.checkpoints + 1):
        learner.learn(interval, reset_num_timesteps=False)
        rate, median = evaluate(learner, env.normalize_obs, evaluation, eval_seeds)
        if tensorboard:
            learner.logger.record("eval/success", rate)
            learner.logger.record("eval/distance_m", median)
            learner.logger.dump(c * interval)
        checkpoints.append(c * interval)
        success.append(rate)
        distance.append(median)
        train_success.append(float(np.mean(learner.ep_success_buffer)) if learner.ep_success_buffer else None)
        if on_checkpoint is not None:
            on_checkpoint({"step": checkpoints[-1], "eval_success": rate, "eval_distance_m": median,
                           "train_success_last_100": train_success[-1],
                           "seconds": round(time.perf_counter() - started, 1)})
    evaluation.close()
    env.close()
    return {"checkpoints": checkpoints, "eval_success": success, "eval_distance_m": distance,
            "train_success_last_100": train_success, "auc": float(np.mean(success)),
            "seconds": round(time.perf_counter() - started, 1)}
