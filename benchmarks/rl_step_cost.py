"""Where one RL training step's time goes (issue 48), per environment step on one core, for several learner paths
side by side in one run: today's (v2: stable-baselines3's SAC + HER on torch, one environment, the task's solver)
and the faster ones (sbx's SAC on jax, several environments per engine call with the gradient steps matched, the
generalized solver). Every path trains with the experiment's learner settings (scpcore.rl.learner.make_learner
with RlParameters: SAC + HER "future" with 4 goals, [64, 64], batch 256, one gradient step per environment step,
observations and rewards normalised) from seed 0's fixed start.

Each path runs in its own process pinned to one core (--core), in alternating rounds, and is timed by wrapping the
calls a training step makes (each bucket gets its own time, less the time of the wrapped calls inside it):
  engine physics           the environments' physics steps (scp_env_batch_get_physics_counters' step_s)
  engine rest              the engine call less its physics: observations, rewards, resets (restores), buffers
  env wrapper              Sb3VecEnv: the goal Dicts, infos, terminal observations
  normalisation            VecNormalize: running statistics and normalising observations and rewards
  policy inference         the policy's predict for the next action
  gradient step            the learner's train less the replay sampling inside it
  replay and HER           the replay buffer's add and sample (HER's relabelling, its engine rewards included)
  logging                  the learner's logger (record, dump, _dump_logs)
  learner overhead         learn()'s wall time less all of the above (SB3's loop, callbacks, bookkeeping)
  evaluation (amortised)   one evaluation (eval_starts episodes of 50 steps with the deterministic policy) times
                           the checkpoints per run, over the run's steps, for the schedules given (--schedules)
Before the clock: learning_starts random steps, then --warm-up training steps (jax compiles its update there).

    python benchmarks/rl_step_cost.py [--task push] [--paths v2,sbx,sbx-8,sbx-8-generalized,...] [--steps 2000]
                                      [--rounds 3] [--core 1] [--json FILE]

Needs .[rl,rl-jax]. Prints a table of medians over the rounds (ms per environment step) and writes JSON with the
rounds, the commit, the tree, the CPU and every model option."""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from collections import defaultdict
from typing import Any, Callable

# name: (RlParameters changes, what it is)
PATHS: dict[str, tuple[dict[str, Any], str]] = {
    "v2": (dict(library="sb3"), "v2's path: stable-baselines3 SAC (torch), 1 environment, the task's solver"),
    "sbx": (dict(library="sbx"), "sbx SAC (jax), 1 environment, the task's solver"),
    "sbx-8": (dict(library="sbx", envs_per_learner=8),
              "sbx SAC, 8 environments per engine call and 8 gradient steps per call, the task's solver"),
    "sbx-8-generalized": (dict(library="sbx", envs_per_learner=8, solver="generalized"),
                          "sbx SAC, 8 environments per call, 8 gradient steps per call, the generalized solver"),
    "sbx-32-generalized": (dict(library="sbx", envs_per_learner=32, solver="generalized", learning_starts=2000),
                           "sbx SAC, 32 environments per call, 32 gradient steps per call, the generalized solver "
                           "(2,000 learning starts: HER needs an ended episode in each environment)"),
}
BUCKETS = ("engine physics", "engine rest", "env wrapper", "normalisation", "policy inference", "gradient step",
           "replay and HER", "logging", "learner overhead")
# (steps, checkpoints, evaluation episodes) a run's evaluation is amortised over: v2's reach schedule, and one of
# the field's push length with ten checkpoints.
SCHEDULES = ((30_000, 5, 100), (200_000, 10, 100))


class Buckets:
    """Exclusive wall time per bucket of wrapped calls: a call's time less that of wrapped calls inside it."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = defaultdict(float)
        self._inner: list[float] = []

    def wrap(self, owner: Any, name: str, bucket: str) -> None:
        original: Callable[..., Any] = getattr(owner, name)

        def timed(*args: Any, **kwargs: Any) -> Any:
            started = time.perf_counter()
            self._inner.append(0.0)
            try:
                return original(*args, **kwargs)
            finally:
                elapsed = time.perf_counter() - started
                self.seconds[bucket] += elapsed - self._inner.pop()
                if self._inner:
                    self._inner[-1] += elapsed

        setattr(owner, name, timed)  # on the instance: shadows its class's method for this object only

    def clear(self) -> None:
        self.seconds.clear()


def update_flops(observation_size: int, action_size: int, hidden: tuple[int, ...], batch: int, critics: int) -> float:
    """Multiply-adds x 2 of one SAC update (batch samples): the actor on the next observations, the target critics,
    the critics' forward and backward (x 3), the actor's forward and backward through the critics (x 3)."""
    def mlp(inputs: int, outputs: int) -> int:
        sizes = (inputs, *hidden, outputs)
        return sum(a * b for a, b in zip(sizes, sizes[1:]))

    actor = mlp(observation_size, 2 * action_size)
    critic = critics * mlp(observation_size + action_size, 1)
    return 2.0 * batch * (actor + critic + 3 * critic + 3 * (actor + critic))


def measure(path: str, task: str, steps: int, warm_up: int) -> dict[str, Any]:
    """One path's buckets (ms per environment step), in this process."""
    from scpcore.rl.learner import EPISODE_STEPS, evaluate, limit_jax_to_one_thread, make_learner
    from scpcore.rl.parameters import RlParameters

    changes, _ = PATHS[path]
    p = RlParameters.of(task=task, **changes)
    if p.library == "sbx":
        limit_jax_to_one_thread()
    from scpcore.engine.starts import START_DISTRIBUTIONS
    from scpcore.envs.batch import EnvBatch
    from scpcore.envs.gym import engine_seed

    model = p.make_model()
    dofs = list(model.dof_names)
    learner, env = make_learner(model, p, dofs, 0)
    sb3_env, pool = env.venv, env.venv.pool
    buckets = Buckets()
    for owner, name, bucket in ((pool, "step", "engine"), (pool, "reset", "engine"),
                                (sb3_env, "step_wait", "env wrapper"), (sb3_env, "reset", "env wrapper"),
                                (env, "step_wait", "normalisation"), (env, "reset", "normalisation"),
                                (env, "normalize_obs", "normalisation"), (env, "normalize_reward", "normalisation"),
                                (learner.policy, "predict", "policy inference"), (learner, "train", "gradient step"),
                                (learner.replay_buffer, "add", "replay and HER"),
                                (learner.replay_buffer, "sample", "replay and HER"),
                                (learner, "_dump_logs", "logging")):
        buckets.wrap(owner, name, bucket)
    learner.learn(p.learning_starts + warm_up)
    for name in ("record", "dump"):
        buckets.wrap(learner.logger, name, "logging")  # the logger learn() made
    buckets.clear()
    pool.reset_physics_counters()
    wall, cpu = time.perf_counter(), time.process_time()
    learner.learn(steps, reset_num_timesteps=False)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    physics = pool.physics_counters().step_s
    seconds = dict(buckets.seconds)
    seconds["engine physics"] = physics
    seconds["engine rest"] = seconds.pop("engine", 0.0) - physics
    seconds["learner overhead"] = wall - sum(seconds.values())
    per_step = {bucket: 1000.0 * seconds.get(bucket, 0.0) / steps for bucket in BUCKETS}

    evaluation = EnvBatch(model, p.eval_starts, task=p.task, reward_type=p.reward_type, dofs=dofs,
                          max_steps=EPISODE_STEPS, num_threads=1, sampler=START_DISTRIBUTIONS[p.starts],
                          action_scales=p.scales_of(model, dofs), start_bank_size=1, start_bank_seed=0,
                          **p.task_sizing())
    seeds = [engine_seed(p.eval_seed + j) for j in range(p.eval_starts)]
    evaluate(learner, env.normalize_obs, evaluation, seeds)  # the first draws the start and compiles
    started = time.perf_counter()
    evaluate(learner, env.normalize_obs, evaluation, seeds)
    evaluation_s = time.perf_counter() - started
    evaluation.close()
    observation_size = sum(space.shape[0] for space in env.observation_space.spaces.values())
    flops = update_flops(observation_size, len(dofs), p.net_arch, p.batch_size, p.n_critics)
    return {"path": path, "ms_per_env_step": per_step, "all_in_ms_without_evaluation": 1000.0 * wall / steps,
            "cpu_ms_per_env_step": 1000.0 * cpu / steps, "evaluation_s_per_checkpoint": evaluation_s,
            "eval_starts": p.eval_starts, "physics_steps": pool.physics_counters().steps,
            "update_mflop": flops / 1e6,
            "gradient_gflop_per_s": flops / 1e9 / max(1e-12, per_step["gradient step"] / 1000.0
                                                      / p.gradient_steps),
            "parameters": {k: v for k, v in vars(p).items() if k != "model"}, "model_fingerprint": model.fingerprint,
            "model_options": model.options}


def amortised(record: dict[str, Any], schedule: tuple[int, int, int]) -> float:
    steps, checkpoints, episodes = schedule
    return 1000.0 * record["evaluation_s_per_checkpoint"] * episodes / record["eval_starts"] * checkpoints / steps


def median(values: list[float]) -> float:
    ordered = sorted(values)
    middle = len(ordered) // 2
    return ordered[middle] if len(ordered) % 2 else 0.5 * (ordered[middle - 1] + ordered[middle])


def table(rounds: dict[str, list[dict[str, Any]]]) -> str:
    paths = list(rounds)
    lines = [f"{'ms per environment step (median)':34}" + "".join(f"{path:>20}" for path in paths)]
    for bucket in BUCKETS:
        lines.append(f"{bucket:34}" + "".join(
            f"{median([r['ms_per_env_step'][bucket] for r in rounds[path]]):20.3f}" for path in paths))
    lines.append(f"{'all in, training (wall)':34}" + "".join(
        f"{median([r['all_in_ms_without_evaluation'] for r in rounds[path]]):20.3f}" for path in paths))
    lines.append(f"{'  the same, process CPU':34}" + "".join(
        f"{median([r['cpu_ms_per_env_step'] for r in rounds[path]]):20.3f}" for path in paths))
    for schedule in SCHEDULES:
        label = f"evaluation, {schedule[0] // 1000}k steps / {schedule[1]} ckpts"
        lines.append(f"{label:34}" + "".join(
            f"{median([amortised(r, schedule) for r in rounds[path]]):20.3f}" for path in paths))
        lines.append(f"{'  all in with it':34}" + "".join(
            f"{median([r['all_in_ms_without_evaluation'] + amortised(r, schedule) for r in rounds[path]]):20.3f}"
            for path in paths))
    lines.append(f"{'SAC update GFLOP/s (its model)':34}" + "".join(
        f"{median([r['gradient_gflop_per_s'] for r in rounds[path]]):20.2f}" for path in paths))
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--task", default="push", choices=("push", "reach_point"))
    parser.add_argument("--paths", default=",".join(PATHS), help=f"comma list of {', '.join(PATHS)}")
    parser.add_argument("--steps", type=int, default=2000, help="timed environment steps per path and round")
    parser.add_argument("--warm-up", type=int, default=400, help="training steps before the clock")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--core", type=int, default=1, help="the CPU every path is pinned to")
    parser.add_argument("--json", default=None, help="write the rounds and the provenance here")
    parser.add_argument("--one", default=None, help=argparse.SUPPRESS)  # a child process: one path, JSON out
    args = parser.parse_args()
    if args.one:
        print(json.dumps(measure(args.one, args.task, args.steps, args.warm_up)))
        return 0
    paths = args.paths.split(",")
    unknown = [path for path in paths if path not in PATHS]
    if unknown:
        parser.error(f"--paths: unknown {', '.join(unknown)}; expected some of {', '.join(PATHS)}")
    from scpcore.runs.files import source_provenance

    provenance = source_provenance()  # the code the children run: read before the first, not after the last
    rounds: dict[str, list[dict[str, Any]]] = {path: [] for path in paths}
    for round_index in range(args.rounds):
        for path in paths:
            command = ["taskset", "-c", str(args.core), sys.executable, __file__, "--one", path, "--task", args.task,
                       "--steps", str(args.steps), "--warm-up", str(args.warm_up)]
            done = subprocess.run(command, capture_output=True, text=True, env={**os.environ, "PYTHONWARNINGS":
                                                                                    "ignore"})
            if done.returncode != 0:
                sys.stderr.write(done.stderr)
                return done.returncode
            rounds[path].append(json.loads(done.stdout.strip().splitlines()[-1]))
            print(f"round {round_index + 1}, {path}: {rounds[path][-1]['all_in_ms_without_evaluation']:.2f} ms per "
                  "environment step", file=sys.stderr, flush=True)
    print(f"task {args.task}, {args.steps} timed steps per path and round, {args.rounds} rounds, core {args.core}")
    for path in paths:
        print(f"  {path}: {PATHS[path][1]}")
    print(table(rounds))
    if args.json:
        from scpcore import __version__
        from scpcore.engine.model import Model
        from scpcore.rl.experiment import rl_setup
        from scpcore.runs.files import software_versions

        first = rounds[paths[0]][0]
        library = "sbx" if any(PATHS[path][0].get("library") == "sbx" for path in paths) else "sb3"
        summary = {"scpcore": __version__, "commit": provenance["commit"], "tree": provenance["tree"],
                   "software": software_versions(rl_setup(Model("fetch", "apartment"), library)),
                   "command": " ".join(sys.argv), "task": args.task, "steps": args.steps, "warm_up": args.warm_up,
                   "core": args.core, "paths": {path: PATHS[path][1] for path in paths},
                   "schedules": SCHEDULES, "table": table(rounds), "rounds": rounds,
                   "first_path_model_options": first["model_options"]}
        with open(args.json, "w") as handle:
            json.dump(summary, handle, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
