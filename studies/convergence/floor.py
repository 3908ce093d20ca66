"""Exploratory, after the verdicts (not in the protocols): how far two solves of the same step, both converged,
land apart on the accuracy plan: the convergence study's cold solve (at most 1000 iterations, residual below
1e-14) against a warm-started one (at most 2000, residual below 1e-16). Where two equally valid solutions of one
step differ as much as successive steps do, a finer step cannot converge the answer further.

Usage: python studies/convergence/floor.py [--rate 3840] [--experiments 60] [--threads 2]
       [--contact-stiffness N_PER_M] [--json studies/convergence/results/floor_3840.json]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from scpcore.bench.accuracy import accuracy_plan, distances, group_p90s, play
from scpcore.runs.files import software_versions

COLD = {"solver_iterations": 1000, "solver_residual": 1e-14, "solver_warm_start": 0.0}
WARM = {"solver_iterations": 2000, "solver_residual": 1e-16, "solver_warm_start": 1.0}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rate", type=int, default=3840, help="steps per second")
    parser.add_argument("--experiments", type=int, default=60)
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--contact-stiffness", type=float, default=None,
                        help="normal contacts' stiffness, N/m (default: the model's, rigid)")
    parser.add_argument("--json", default=None)
    args = parser.parse_args(argv)
    step = {"physics_dt": 1.0 / args.rate, "steps_per_action": int(round(0.1 * args.rate))}
    if args.contact_stiffness is not None:
        step["contact_stiffness"] = args.contact_stiffness

    setup = accuracy_plan(args.experiments, args.seed, args.threads)
    plan, starts, held = setup.plan, setup.starts, setup.held
    cold = play({**COLD, **step}, starts, plan, threads=args.threads)
    warm = play({**WARM, **step}, starts, plan, threads=args.threads)
    figures = distances(warm, cold, held)
    p90 = group_p90s(figures, setup.groups)
    for group, row in p90.items():
        print(f"1/{args.rate} s, two converged solves, {group}: " +
              "  ".join(f"{k} {v:.4g}" for k, v in row.items()))
    print(f"iterations per solve: cold {cold['iterations_per_solve']:.0f}, warm {warm['iterations_per_solve']:.0f}")
    suffix = "" if args.contact_stiffness is None else f"_contact_{args.contact_stiffness:g}"
    out = Path(args.json or f"studies/convergence/results/floor_{args.rate}{suffix}.json")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({"software": software_versions(), "exploratory": True, "step": f"1/{args.rate}",
                               "model_options": step,
                               "cold": COLD, "warm": WARM, "experiments": len(plan["dofs"]), "p90": p90,
                               "iterations_per_solve": {"cold": cold["iterations_per_solve"],
                                                        "warm": warm["iterations_per_solve"]}}, indent=1))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
