"""A task's ceiling (issues 38 and 48): a scripted controller through a set of DOFs (reach_point: scpcore.rl.ceiling;
push: scpcore.rl.push_controller) on the RL experiment's evaluation starts (the held-out fresh starts
1,000,000 + j, the registered id's bank of 256 starts with those held-out episodes, or fixed starts with held-out
goals: the experiment evaluates seed s from the fixed start of seed s), with the registered environment's drives,
solver and grip-limited action scales. The gate is read against it: a learner's success is bounded by what the
DOFs can do.

    python studies/rl/rl_ceiling.py [--task reach_point|push|push_clear] [--solver S] [--dofs all|arm|name,name,...]
        [--starts 100] [--eval-seed 1000000] [--fixed [--start-seeds N] [--first-start-seed F] | --bank 256]
        [--out FILE.json]

Prints the rate with its Wilson 95 % interval; --out keeps every start's success and distances."""

from __future__ import annotations

import argparse
import json
import sys

ARM = ("shoulder_pan_joint", "shoulder_lift_joint", "upperarm_roll_joint", "elbow_flex_joint", "forearm_roll_joint",
       "wrist_flex_joint", "wrist_roll_joint")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--task", default="reach_point", choices=("reach_point", "push", "push_clear"))
    parser.add_argument("--solver", default=None, help="the environments' solver (default: the task's)")
    parser.add_argument("--bank", type=int, default=0,
                        help="episodes from a bank of this many starts (the registered ids: 256), held-out seeds")
    parser.add_argument("--first-start-seed", type=int, default=0, help="with --fixed: the first fixed start's seed")
    parser.add_argument("--eval-seed", type=int, default=None,
                        help="the episodes' first engine seed (default: the experiment's held-out 1,000,000; "
                             "2,000,000: the push controller's development episodes)")
    parser.add_argument("--dofs", default="all")
    parser.add_argument("--starts", type=int, default=100)
    parser.add_argument("--fixed", action="store_true", help="the fixed start (bank seed 0) with held-out goals")
    parser.add_argument("--start-seeds", type=int, default=1,
                        help="with --fixed: the fixed starts of seeds 0..N-1 (the experiment's seeds), each with the "
                             "held-out goals (default: 1)")
    parser.add_argument("--out", default=None)
    args = parser.parse_args()

    import numpy as np

    import scpcore
    from scpcore.engine.starts import START_DISTRIBUTIONS
    from scpcore.envs.gym import engine_seed
    from scpcore.rl.ceiling import run_ceiling
    from scpcore.rl.parameters import RlParameters
    from scpcore.rl.push_controller import run_push_ceiling
    from scpcore.runs.files import software_versions
    from scpcore.stats import wilson_interval

    seeded = {} if args.eval_seed is None else {"eval_seed": args.eval_seed}
    p = RlParameters.of(task=args.task, solver=args.solver, **seeded)
    model = p.make_model()
    dofs = (list(model.dof_names) if args.dofs == "all" else list(ARM) if args.dofs == "arm"
            else args.dofs.split(","))
    scales = p.scales_of(model, dofs)
    seeds = [engine_seed(p.eval_seed + j) for j in range(args.starts)]
    first = args.first_start_seed
    start_seeds = list(range(first, first + args.start_seeds)) if args.fixed else [0]
    controller = run_ceiling if args.task == "reach_point" else run_push_ceiling
    results = [controller(model, dofs, seeds, task=args.task, action_scales=scales,
                          sampler=START_DISTRIBUTIONS[p.starts], start_bank_size=1 if args.fixed else args.bank,
                          start_bank_seed=start_seed, **p.task_sizing())
               for start_seed in start_seeds]
    success = np.concatenate([r.success for r in results])
    final_distance = np.concatenate([r.final_distance_m for r in results])
    reached, episodes = int(success.sum()), len(success)
    low, high = wilson_interval(reached, episodes)
    per_start = {str(s): float(r.success.mean()) for s, r in zip(start_seeds, results)} if args.fixed else None
    record = {"scpcore": scpcore.__version__, "software": software_versions(), "task": p.task, "dofs": dofs,
              "fixed_start": args.fixed, "bank": args.bank, "model_fingerprint": model.fingerprint,
              "start_bank_seeds": start_seeds if args.fixed else None, "rate_per_start": per_start,
              "drives": p.model_spec.drives, "solver": p.model_spec.solver, "action_scales": scales,
              "eval_seeds": f"engine_seed({p.eval_seed} + j), j < {args.starts}", "rate": reached / episodes,
              "wilson95": [low, high], "success": success.tolist(),
              "start_distance_m": np.concatenate([r.start_distance_m for r in results]).tolist(),
              "final_distance_m": final_distance.tolist(),
              "median_final_distance_m": float(np.median(final_distance)),
              "task_sizing": p.task_sizing(),
              "command": "python studies/rl/rl_ceiling.py " + " ".join(sys.argv[1:])}
    if per_start:
        print("per fixed start: " + ", ".join(f"seed {s} {rate:.2f}" for s, rate in per_start.items()))
    print(f"{args.dofs}{' (fixed starts)' if args.fixed else ''}: reached {reached} of {episodes} "
          f"({reached / episodes:.2f}, Wilson 95 % [{low:.2f}, {high:.2f}]); median final distance "
          f"{record['median_final_distance_m']:.3f} m")
    if args.out:
        with open(args.out, "w") as handle:
            json.dump(record, handle, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
