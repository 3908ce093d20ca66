"""The reach task's ceiling (issue 38): the scripted controller (scpcore.rl.ceiling) through a set of DOFs on the
RL experiment's evaluation starts (the held-out fresh starts 1,000,000 + j, or one fixed start with held-out
goals), with the registered environment's drives, solver and grip-limited action scales. The gate is read
against it: a learner's success is bounded by what the DOFs can reach.

    python scripts/rl_ceiling.py [--dofs all|arm|name,name,...] [--starts 100] [--fixed] [--out FILE.json]

Prints the rate with its Wilson 95 % interval; --out keeps every start's success and distances."""

from __future__ import annotations

import argparse
import json

ARM = ("shoulder_pan_joint", "shoulder_lift_joint", "upperarm_roll_joint", "elbow_flex_joint", "forearm_roll_joint",
       "wrist_flex_joint", "wrist_roll_joint")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dofs", default="all")
    parser.add_argument("--starts", type=int, default=100)
    parser.add_argument("--fixed", action="store_true", help="the fixed start (bank seed 0) with held-out goals")
    parser.add_argument("--out", default=None)
    args = parser.parse_args()

    import numpy as np

    import scpcore
    from scpcore.engine.starts import START_DISTRIBUTIONS
    from scpcore.envs.gym import engine_seed
    from scpcore.rl.ceiling import run_ceiling
    from scpcore.rl.parameters import RlParameters
    from scpcore.sc.estimate import wilson_interval

    p = RlParameters()
    model = p.make_model()
    dofs = (list(model.dof_names) if args.dofs == "all" else list(ARM) if args.dofs == "arm"
            else args.dofs.split(","))
    scales = p.scales_of(model, dofs)
    seeds = [engine_seed(p.eval_seed + j) for j in range(args.starts)]
    result = run_ceiling(model, dofs, seeds, action_scales=scales, sampler=START_DISTRIBUTIONS["reach"],
                         start_bank_size=1 if args.fixed else 0)
    reached = int(result.success.sum())
    low, high = wilson_interval(reached, args.starts)
    record = {"scpcore": scpcore.__version__, "task": p.task, "dofs": dofs, "fixed_start": args.fixed,
              "drives": p.drives, "solver": p.model_solver, "action_scales": scales,
              "eval_seeds": f"engine_seed({p.eval_seed} + j), j < {args.starts}", "rate": reached / args.starts,
              "wilson95": [low, high], "success": result.success.tolist(),
              "start_distance_m": result.start_distance_m.tolist(),
              "final_distance_m": result.final_distance_m.tolist(),
              "median_final_distance_m": float(np.median(result.final_distance_m)),
              "command": "python scripts/rl_ceiling.py " + " ".join(
                  [f"--dofs {args.dofs}", f"--starts {args.starts}"] + (["--fixed"] if args.fixed else []))}
    print(f"{args.dofs}{' (fixed start)' if args.fixed else ''}: reached {reached} of {args.starts} "
          f"({reached / args.starts:.2f}, Wilson 95 % [{low:.2f}, {high:.2f}]); median final distance "
          f"{record['median_final_distance_m']:.3f} m")
    if args.out:
        with open(args.out, "w") as handle:
            json.dump(record, handle, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
