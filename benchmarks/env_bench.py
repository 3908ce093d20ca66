"""Environment steps per second of scpcore's vector environment (one C call steps N worlds on the engine's
threads) against gymnasium's SyncVectorEnv over the single scpcore environment (N Python step calls), on the
same task, DOFs, seeds and actions, in alternating rounds. Per-core figures divide by the threads used.

    python benchmarks/env_bench.py [--envs 8] [--steps 200] [--rounds 3] [--task push]

The pybullet peer of the push task (issue 13) is not built yet."""

from __future__ import annotations

import argparse
import os
import time

import numpy as np


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--envs", type=int, default=8)
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--task", default="push", choices=["reach", "push"])
    args = parser.parse_args()

    import gymnasium

    import scpcore
    from scpcore.envs.gym import ScpEnv, ScpVectorEnv

    model = scpcore.Model("fetch", "apartment")
    arm = [d for d in model.dof_names if d not in ("r_wheel_joint", "l_wheel_joint", "torso_lift_joint")]
    actions = np.random.default_rng(0).uniform(-1, 1, (args.steps, args.envs, len(arm)))
    cores = os.cpu_count() or 1

    def vector(threads: int):
        return ScpVectorEnv(args.envs, model=model, task=args.task, dofs=arm, num_threads=threads)

    def sync():
        return gymnasium.vector.SyncVectorEnv(
            [lambda: ScpEnv(model=model, task=args.task, dofs=arm) for _ in range(args.envs)],
            autoreset_mode=gymnasium.vector.AutoresetMode.NEXT_STEP)

    systems = {"scpcore vector, 1 thread": (lambda: vector(1), 1),
               f"scpcore vector, {cores} threads": (lambda: vector(cores), cores),
               "gymnasium SyncVectorEnv over ScpEnv": (sync, 1)}
    rates: dict[str, list[float]] = {name: [] for name in systems}
    for _ in range(args.rounds):
        for name, (make, _threads) in systems.items():
            env = make()
            env.reset(seed=0)
            started = time.perf_counter()
            for k in range(args.steps):
                env.step(actions[k])
            rates[name].append(args.envs * args.steps / (time.perf_counter() - started))
            env.close()
    print(f"{args.task}, Fetch in the apartment, {len(arm)} arm DOFs, {args.envs} envs x {args.steps} steps, "
          f"median of {args.rounds} alternating rounds ({cores} cores)")
    reference = float(np.median(rates["gymnasium SyncVectorEnv over ScpEnv"]))
    for name, (_make, threads) in systems.items():
        median = float(np.median(rates[name]))
        print(f"  {name:<40} {median:8.1f} env steps/s  {median / threads:8.1f} per core  "
              f"{median / reference:5.2f}x SyncVectorEnv  (rounds {', '.join(f'{r:.0f}' for r in rates[name])})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
