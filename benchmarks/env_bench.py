"""Environment steps per second of the push task (or reach) on: scpcore's vector environment (one C call steps N
worlds on the engine's threads) at 1 thread and at all cores; gymnasium's SyncVectorEnv over the single scpcore
environment (N Python step calls); and the same task built on pybullet (benchmarks/pybullet_push_env.py over
scpcore.bench.peers' PybulletPeer) in a SyncVectorEnv (one process) and an AsyncVectorEnv (one process per core). Same
DOFs (the 7 arm joints), episode length and goal range as `scp-bench rl`; random actions from one seed; alternating
rounds, median. Per-core figures divide by the cores used. Before any ratio, scpcore and the pybullet peer are
checked as in the SC benchmark (peers.sanity: 1 s of holding still from the starts moves nothing by 1 mm).

    python benchmarks/env_bench.py [--envs 8] [--steps 200] [--rounds 3] [--task push] [--max-steps 30] [--solver S]

--max-steps longer than --steps measures stepping alone: no episode ends, so no environment resets. scpcore runs
twice: with a fresh reach start per reset (a sampled state and its settle), and with a start bank of as many starts
as the pybullet env restores from (STARTS), drawn before the clock starts as pybullet's are."""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

MAX_STEPS = 30
GOAL_RANGE_M = (0.05, 0.10)
STARTS = 32  # start states the pybullet peer restores from (drawn by scpcore's reach sampler)


def main() -> int:
    from scpcore.engine import task_names

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--envs", type=int, default=8)
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--task", default="push", choices=task_names())
    parser.add_argument("--max-steps", type=int, default=MAX_STEPS, help="actions per episode")
    parser.add_argument("--solver", default="sequential_impulse",
                        help="scpcore's solver (sequential_impulse, direct, generalized); the peer is unchanged")
    args = parser.parse_args()

    import gymnasium
    import scpcore
    from scpcore.bench.peers import SANITY_BOUNDS_MM, ScpcoreProbe, sane, sanity
    from scpcore.bench.throughput import restamped
    from pybullet_push_env import PybulletPushEnv, reach_starts
    from scpcore.envs.gym import ScpEnv, ScpVectorEnv

    model = scpcore.Model("fetch", "apartment", solver=args.solver)
    arm = [d for d in model.dof_names if d not in ("r_wheel_joint", "l_wheel_joint", "torso_lift_joint")]
    actions = np.random.default_rng(0).uniform(-1, 1, (args.steps, args.envs, len(arm)))
    cores = os.cpu_count() or 1
    task = dict(task=args.task, dofs=arm, max_steps=args.max_steps, goal_range_m=GOAL_RANGE_M)
    # The peer restores states of the default model (its poses are read from them); scpcore's probe gets the
    # same states stamped for its own model.
    starts = reach_starts(scpcore.Model("fetch", "apartment"), STARTS)
    autoreset = gymnasium.vector.AutoresetMode.NEXT_STEP

    def pybullet_env() -> PybulletPushEnv:
        return PybulletPushEnv(arm, starts, max_steps=args.max_steps, goal_range_m=GOAL_RANGE_M)

    checked = 8
    peer_env = pybullet_env()
    figures = {"scpcore": sanity(ScpcoreProbe(model, restamped(starts, model)), checked),
               "pybullet": sanity(peer_env.peer, checked)}
    peer_env.close()
    print(f"sanity over 1 s of holding still from {checked} starts (bounds "
          f"{', '.join(f'{k} {v:g} mm' for k, v in SANITY_BOUNDS_MM.items())}):")
    for name, values in figures.items():
        print(f"  {name:<10} " + ", ".join(f"{k} {v:.3f} mm" for k, v in values.items()) +
              ("" if sane(values) else "  FAILS"))

    def banked(threads: int) -> ScpVectorEnv:
        env = ScpVectorEnv(args.envs, model=model, num_threads=threads, start_bank_size=STARTS, **task)
        env.draw_start_bank()
        return env

    systems = {
        "scpcore vector, 1 thread, fresh starts": (lambda: ScpVectorEnv(args.envs, model=model, num_threads=1,
                                                                        **task), 1),
        f"scpcore vector, {cores} threads, fresh starts": (lambda: ScpVectorEnv(
            args.envs, model=model, num_threads=cores, **task), cores),
        f"scpcore vector, 1 thread, bank of {STARTS}": (lambda: banked(1), 1),
        f"scpcore vector, {cores} threads, bank of {STARTS}": (lambda: banked(cores), cores),
        "gymnasium SyncVectorEnv over ScpEnv": (lambda: gymnasium.vector.SyncVectorEnv(
            [lambda: ScpEnv(model=model, **task) for _ in range(args.envs)], autoreset_mode=autoreset), 1),
    }
    if args.task == "push":
        systems["pybullet SyncVectorEnv"] = (lambda: gymnasium.vector.SyncVectorEnv(
            [pybullet_env for _ in range(args.envs)], autoreset_mode=autoreset), 1)
        systems[f"pybullet AsyncVectorEnv, {cores} processes"] = (lambda: gymnasium.vector.AsyncVectorEnv(
            [pybullet_env for _ in range(args.envs)], autoreset_mode=autoreset, context="spawn"), cores)
    rates: dict[str, list[float]] = {name: [] for name in systems}
    for _ in range(args.rounds):
        for name, (make, _cores) in systems.items():
            env = make()
            env.reset(seed=0)
            started = time.perf_counter()
            for k in range(args.steps):
                env.step(actions[k])
            rates[name].append(args.envs * args.steps / (time.perf_counter() - started))
            env.close()
    print(f"{args.task}, Fetch in the apartment (scpcore solver {args.solver}), {len(arm)} arm DOFs, "
          f"{args.envs} envs x {args.steps} steps, episodes of {args.max_steps} actions, median of {args.rounds} alternating rounds ({cores} cores)")
    per_core = {name: float(np.median(rates[name])) / used for name, (_make, used) in systems.items()}
    pybullet_per_core = max((v for k, v in per_core.items() if k.startswith("pybullet")), default=None)
    if pybullet_per_core is not None and not all(sane(v) for v in figures.values()):
        print("  no ratio to pybullet: a system fails the sanity check")
        pybullet_per_core = None
    for name, (_make, used) in systems.items():
        median = float(np.median(rates[name]))
        ratio = f"  {per_core[name] / pybullet_per_core:5.2f}x pybullet per core" if pybullet_per_core else ""
        print(f"  {name:<46} {median:8.1f} env steps/s  {per_core[name]:8.1f} per core{ratio}  "
              f"(rounds {', '.join(f'{r:.0f}' for r in rates[name])})")
    if pybullet_per_core:
        print("  (the ratio is to pybullet's better per-core figure)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
