"""One run of the RL experiment: SAC (or sb3-contrib's TQC; or sbx's SAC, TQC, CrossQ or DroQ on jax) with
hindsight experience replay (stable-baselines3's buffer) on the engine's goal-conditioned vector env, set up as
rl-baselines3-zoo sets FetchReach (lr 1e-3, gamma 0.95, batch 256, 1,000 learning starts, [64, 64] networks,
observations and rewards normalised by running statistics (VecNormalize, gamma 0.95), HER "future" with 4
sampled goals), evaluated with the deterministic policy on held-out fresh starts (a fixed-start run: its start
with held-out goals) at fixed checkpoints. A run's training bank (RlParameters.start_bank_seed) depends only on
its seed, so every condition of a seed starts from the same states."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ..engine.model import Model
from ..engine.starts import START_DISTRIBUTIONS
from ..envs.gym import engine_seed, goal_observations
from ..envs.batch import EnvBatch
from .parameters import RlParameters

EPISODE_STEPS = 50  # the registered ids' max_episode_steps


def evaluate(policy: Any, normalise: Any, batch: EnvBatch, seeds: list[int]) -> dict[str, float]:
    """The deterministic policy over one episode from each start: success rate (read at the episode's last step,
    as gymnasium-robotics and SB3's evaluation read it), median final goal distance, and what it did with the
    base (median distance driven from the start, m, and median |yaw| turned, rad)."""
    state, _ = batch.reset(seeds)
    for _ in range(EPISODE_STEPS):
        actions, _ = policy.predict(normalise(goal_observations(batch, state)), deterministic=True)
        result = batch.step(np.clip(np.asarray(actions, dtype=np.float64), -1.0, 1.0))
        state = result.observations
    goals = goal_observations(batch, state)
    distance = np.linalg.norm(goals["achieved_goal"] - goals["desired_goal"], axis=1)
    base = state[:, batch.observation_fields["base_pose"]]
    return {"eval_success": float(result.success.mean()), "eval_distance_m": float(np.median(distance)),
            "eval_base_moved_m": float(np.median(np.linalg.norm(base[:, :2], axis=1))),
            "eval_base_turned_rad": float(np.median(np.abs(np.arctan2(base[:, 3], base[:, 2]))))}


def learner_class(algorithm: str, library: str = "sb3") -> Any:
    """The learner's class: stable-baselines3's SAC or sb3-contrib's TQC (torch, the .[rl] extra), or sbx's SAC,
    TQC or CrossQ (jax, the .[rl-jax] extra; DroQ is sbx's SAC with dropout and layer norm)."""
    if library == "sbx":
        import sbx

        return {"sac": sbx.SAC, "droq": sbx.SAC, "tqc": sbx.TQC, "crossq": sbx.CrossQ}[algorithm]
    if algorithm == "tqc":
        from sb3_contrib import TQC
        return TQC
    from stable_baselines3 import SAC
    return SAC


def limit_jax_to_one_thread() -> None:
    """XLA's CPU client runs its own thread pool unless told otherwise before jax is imported: a run is one core's
    work, as torch's is at set_num_threads(1), so that runs go side by side instead."""
    import os
    import sys

    if "jax" not in sys.modules and "XLA_FLAGS" not in os.environ:
        os.environ["XLA_FLAGS"] = "--xla_cpu_multi_thread_eigen=false intra_op_parallelism_threads=1"


DROQ_DROPOUT = 0.01  # DroQ's critic dropout rate (the paper's and sbx's example)


def learner_arguments(p: RlParameters) -> dict[str, Any]:
    """The learner's keyword arguments beyond the policy and the environment. The gradient steps per call are
    p.gradient_steps per environment step times the environments stepped per call, so that the update-to-data
    ratio does not depend on envs_per_learner. DroQ (Hiraoka et al. 2022) in sbx's form: SAC's critics with
    dropout 0.01 and layer norm, the actor updated once per environment step (policy_delay = the gradient steps
    per environment step). CrossQ: no target networks (no tau), its own policy delay (3). An empty net_arch
    leaves the library's own (sbx's CrossQ: [256, 256] actor, [1024, 1024] critics)."""
    from stable_baselines3 import HerReplayBuffer

    arguments: dict[str, Any] = dict(
        learning_rate=p.learning_rate, gamma=p.gamma, batch_size=p.batch_size, learning_starts=p.learning_starts,
        buffer_size=p.buffer_size, gradient_steps=p.gradient_steps * p.envs_per_learner,
        policy_kwargs=dict(n_critics=p.n_critics, **({"net_arch": list(p.net_arch)} if p.net_arch else {})),
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs=dict(n_sampled_goal=p.n_sampled_goal, goal_selection_strategy="future"),
        device="cpu", verbose=0)
    if p.algorithm != "crossq":
        arguments["tau"] = p.tau
    if p.algorithm == "droq":
        arguments["policy_kwargs"].update(dropout_rate=DROQ_DROPOUT, layer_norm=True)
        arguments["policy_delay"] = p.gradient_steps
    return arguments


def make_learner(model: Model, p: RlParameters, dofs: list[str], seed: int) -> tuple[Any, Any]:
    """(learner, its VecNormalize environment): envs_per_learner environments of the task from seed's training
    bank, stepped in one engine call, observations and rewards normalised as the zoo does."""
    from stable_baselines3.common.vec_env import VecNormalize

    from ..envs.sb3 import Sb3VecEnv

    if p.library == "sbx":
        limit_jax_to_one_thread()
    else:
        import torch

        torch.set_num_threads(1)  # a [64, 64] network gains nothing from more; runs go in parallel instead
    env = VecNormalize(Sb3VecEnv(model, p.envs_per_learner, task=p.task, reward_type=p.reward_type, dofs=dofs,
                                 max_steps=EPISODE_STEPS, seed=seed, num_threads=p.threads,
                                 sampler=START_DISTRIBUTIONS[p.starts], start_bank_size=p.start_bank_size,
                                 start_bank_seed=p.start_bank_seed(seed), action_scales=p.scales_of(model, dofs),
                                 **p.task_sizing()),
                       norm_reward=p.norm_reward, gamma=p.gamma)
    learner = learner_class(p.algorithm, p.library)("MultiInputPolicy", env, seed=seed, **learner_arguments(p))
    return learner, env


def train_and_evaluate(model: Model, parameters: RlParameters, dofs: list[str], seed: int,
                       on_checkpoint: Callable[[dict[str, Any]], None] | None = None,
                       tensorboard: tuple[Path, str] | None = None) -> dict[str, Any]:
    """One (DOF set, seed) run: its checkpoints' evaluation success and distance, and its training episodes';
    on_checkpoint, if given, sees each checkpoint's figures as they come. tensorboard: (folder, run name) for
    SB3's TensorBoard events (its training statistics, and eval/success and eval/distance_m at each
    checkpoint); they change nothing the run computes."""
    p = parameters
    started = time.perf_counter()
    scales = p.scales_of(model, dofs)
    sizing = p.task_sizing()
    bank_seed = p.start_bank_seed(seed)
    learner, env = make_learner(model, p, dofs, seed)
    if tensorboard:
        from stable_baselines3.common.logger import configure

        # One event file per run, in folder/run name, for the whole run (SB3 would start one per learn call).
        learner.set_logger(configure(str(tensorboard[0] / tensorboard[1]), ["tensorboard"]))
    # A fixed start (a bank of one) is evaluated from that start with held-out goals; otherwise fresh starts.
    evaluation = EnvBatch(model, p.eval_starts, task=p.task, reward_type=p.reward_type, dofs=dofs,
                          max_steps=EPISODE_STEPS, num_threads=p.threads, sampler=START_DISTRIBUTIONS[p.starts],
                          action_scales=scales, start_bank_size=1 if p.fixed_start else 0,
                          start_bank_seed=bank_seed if p.fixed_start else 0, **sizing)
    eval_seeds = [engine_seed(p.eval_seed + j) for j in range(p.eval_starts)]
    interval = p.steps // p.checkpoints
    checkpoints: list[int] = []
    figures: dict[str, list[Any]] = {key: [] for key in ("eval_success", "eval_distance_m", "eval_base_moved_m",
                                                         "eval_base_turned_rad", "train_success_last_100")}
    for c in range(1, p.checkpoints + 1):
        learner.learn(interval, reset_num_timesteps=False)
        measured = evaluate(learner, env.normalize_obs, evaluation, eval_seeds)
        if tensorboard:
            learner.logger.record("eval/success", measured["eval_success"])
            learner.logger.record("eval/distance_m", measured["eval_distance_m"])
            learner.logger.dump(c * interval)
        checkpoints.append(c * interval)
        measured["train_success_last_100"] = (float(np.mean(learner.ep_success_buffer))
                                              if learner.ep_success_buffer else None)
        for key, value in measured.items():
            figures[key].append(value)
        if on_checkpoint is not None:
            on_checkpoint({"step": checkpoints[-1], **measured, "seconds": round(time.perf_counter() - started, 1)})
    evaluation.close()
    env.close()
    return {"checkpoints": checkpoints, "start_bank_seed": bank_seed, **figures,
            "auc": float(np.mean(figures["eval_success"])),
            "action_scales": scales, "seconds": round(time.perf_counter() - started, 1)}
