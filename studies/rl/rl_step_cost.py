"""What one step of the RL experiment costs, split: the engine's environment step (one environment, the
experiment's task and DOFs) and SAC's gradient step (the zoo's FetchReach settings, HER sampling included), each
with torch at 1 thread and at its default, to show whether torch's threads and the engine's compete
(issue 38: 7 ms and 12 ms were measured on 2 cores).

    python studies/rl/rl_step_cost.py [--env-steps 500] [--gradient-steps 200] [--out FILE.json]

Medians of --rounds rounds; prints JSON (the machine's CPU and torch's thread counts included)."""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env-steps", type=int, default=500)
    parser.add_argument("--gradient-steps", type=int, default=200)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()

    import torch
    from stable_baselines3 import SAC, HerReplayBuffer
    from stable_baselines3.common.vec_env import VecNormalize

    import scpcore
    from scpcore.engine.starts import START_DISTRIBUTIONS
    from scpcore.envs.sb3 import Sb3VecEnv
    from scpcore.rl.parameters import RlParameters

    p = RlParameters()
    model = p.make_model()
    dofs = list(model.dof_names)
    default_threads = torch.get_num_threads()
    results: dict[str, list[float]] = {}

    def learner(threads: int) -> tuple[SAC, VecNormalize]:
        torch.set_num_threads(threads)
        env = VecNormalize(Sb3VecEnv(model, 1, task=p.task, reward_type=p.reward_type, dofs=dofs, max_steps=50,
                                     seed=0, num_threads=1, sampler=START_DISTRIBUTIONS["reach"],
                                     start_bank_size=16, action_scales=p.scales_of(model, dofs)),
                           norm_reward=True, gamma=p.gamma)
        sac = SAC("MultiInputPolicy", env, learning_rate=p.learning_rate, gamma=p.gamma, batch_size=p.batch_size,
                  learning_starts=p.learning_starts, policy_kwargs=dict(net_arch=list(p.net_arch)),
                  replay_buffer_class=HerReplayBuffer,
                  replay_buffer_kwargs=dict(n_sampled_goal=4, goal_selection_strategy="future"), seed=0,
                  device="cpu", verbose=0)
        sac.learn(p.learning_starts + 50)  # fills the buffer past learning_starts
        return sac, env

    for _ in range(args.rounds):
        for threads in sorted({1, default_threads}):
            sac, env = learner(threads)
            env.reset()
            actions = np.random.default_rng(0).uniform(-1, 1, (args.env_steps, 1, len(dofs)))
            started = time.perf_counter()
            for a in actions:
                env.step(a)
            results.setdefault(f"env_step_ms_torch_{threads}_threads", []).append(
                1000 * (time.perf_counter() - started) / args.env_steps)
            started = time.perf_counter()
            sac.train(gradient_steps=args.gradient_steps, batch_size=p.batch_size)
            results.setdefault(f"gradient_step_ms_torch_{threads}_threads", []).append(
                1000 * (time.perf_counter() - started) / args.gradient_steps)
            started = time.perf_counter()
            for _ in range(args.gradient_steps):
                sac.replay_buffer.sample(p.batch_size, env=sac._vec_normalize_env)
            results.setdefault(f"her_sample_ms_torch_{threads}_threads", []).append(
                1000 * (time.perf_counter() - started) / args.gradient_steps)
            env.close()
    summary = {"scpcore": scpcore.__version__, "cpu": platform.processor() or platform.machine(),
               "torch": torch.__version__, "torch_default_threads": default_threads,
               "medians_ms": {k: round(float(np.median(v)), 3) for k, v in results.items()},
               "rounds": {k: [round(x, 3) for x in v] for k, v in results.items()}}
    print(json.dumps(summary, indent=1))
    if args.out:
        with open(args.out, "w") as handle:
            json.dump(summary, handle, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
