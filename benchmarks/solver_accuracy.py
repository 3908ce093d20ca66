"""How far each solver setting lands from a tight reference solve, and what it costs.

Usage: python benchmarks/solver_accuracy.py [--experiments 60] [--json solver_accuracy.json] [--only TEXT]
       [--friction-shape box] [--no-creep]

Every setting approximates the same physics: Bullet's sequential impulse stops after a fixed number of
iterations before it has converged (the motor rows of a long arm converge slowly), the direct solver solves
each step's rows exactly but with box friction, and a longer time step integrates more coarsely. This benchmark
plays the same SC-experiments (Fetch in the apartment, the same start states and sequences) under each setting
and under a reference: sequential impulse run until its residual is below 1e-14 (at most 1000 cold iterations) at
a quarter of the default time step (1/960 s). For each setting it reports, at the end of every branch, the
distance from the reference: base position and yaw, the joints with limits (arm and torso; the wheels and
Fetch's three continuous roll joints are left out), objects; then how many of the 2 x n end views decide
"commutes" otherwise than the reference's (pixel distance, threshold 0.05 x the median distance between views
of different starts: the pipeline's calibration rule on this plan); the base creep under the hold and swing
protocols of scpcore.bench.creep (with the setting's own start sampling and settle); the share of island solves
where the direct solve failed and Bullet fell back to sequential impulse, and where the generalized solver's
Newton steps stopped at their limit; iterations per solve and physics time per step (noisy: a shared machine).

Two floors come first, below which no setting can be judged: a second converged solve at 1/960 s (warm started,
2000 iterations, residual 1e-16), which shows how far two equally valid solutions of these experiments already
differ, and the converged solve at the default 1/240 s, which shows what the default time step alone costs.

The starts are re-stamped for each setting's model (throughput.restamped) so that all play the same start.
Each setting's errors are also given for the experiments that drive a wheel (Fetch's r_ and l_wheel_joint) and
for the others (arm and torso) on their own: the base and yaw percentiles of the whole table come from the
wheels' experiments. --friction-shape box plays the whole table, reference and floors included, with a friction
box on every contact (Model friction_shape), where sequential impulse gives the robot's contacts a circle: the
generalized solver's friction.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
import scpcore
from scpcore.bench.accuracy import (ERROR_KEYS, accuracy_plan, commute_threshold, commutes, cpu_model, distances,
                                    percentiles, play)
from scpcore.bench.creep import creep
from scpcore.runs.files import software_versions

CONVERGED = {"solver_iterations": 1000, "solver_residual": 1e-14, "solver_warm_start": 0.0}
FINE_STEP = {"physics_dt": 1 / 960, "steps_per_action": 96}
REFERENCE = {**CONVERGED, **FINE_STEP}
FLOORS = {
    "floor: second converged solve at 1/960 s": {"solver_iterations": 2000, "solver_residual": 1e-16,
                                                 "solver_warm_start": 1.0, **FINE_STEP},
    "floor: converged solve at 1/240 s": CONVERGED,
}
SETTINGS = {
    "sequential impulse, cold, 50 iterations (0.3 default)": {"solver_iterations": 50, "solver_warm_start": 0.0},
    "sequential impulse, warm, 50 iterations (default)": {},
    "sequential impulse, warm, 30 iterations": {"solver_iterations": 30},
    "sequential impulse, warm, 50 iterations, dt 1/120": {"physics_dt": 1 / 120, "steps_per_action": 12},
    "sequential impulse, warm, 50 iterations, contact stiffness 4.8e10": {"contact_stiffness": 4.8e10},
    "direct, rigid contacts": {"solver": "direct", "contact_stiffness": 0.0},
    "direct, contact stiffness 4.8e10": {"solver": "direct", "contact_stiffness": 4.8e10},
    "direct, contact stiffness 4.8e8": {"solver": "direct", "contact_stiffness": 4.8e8},
    "direct, dt 1/160": {"solver": "direct", "physics_dt": 1 / 160, "steps_per_action": 16},
    "direct, dt 1/120": {"solver": "direct", "physics_dt": 1 / 120, "steps_per_action": 12},
    "direct, dt 1/80": {"solver": "direct", "physics_dt": 1 / 80, "steps_per_action": 8},
    "generalized (softness 1e-3, its default)": {"solver": "generalized"},
    "generalized, softness 1e-6": {"solver": "generalized", "generalized_softness": 1e-6},
    "generalized, dt 1/120": {"solver": "generalized", "physics_dt": 1 / 120, "steps_per_action": 12},
    "generalized, dt 1/80": {"solver": "generalized", "physics_dt": 1 / 80, "steps_per_action": 8},
    # Finer steps than the default's: how far the answer moves with the step, beside what a solver leaves
    # unsolved (until 0.22 the model itself moved too: its rows were stated per step).
    "generalized, dt 1/480": {"solver": "generalized", "physics_dt": 1 / 480, "steps_per_action": 48},
    "generalized, dt 1/960": {"solver": "generalized", **FINE_STEP},
    "converged solve, dt 1/480": {**CONVERGED, "physics_dt": 1 / 480, "steps_per_action": 48},
    "converged solve, dt 1/1920": {**CONVERGED, "physics_dt": 1 / 1920, "steps_per_action": 192},
}
DEFAULT = "sequential impulse, warm, 50 iterations (default)"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--experiments", type=int, default=60)
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--json", default="solver_accuracy.json")
    parser.add_argument("--only", default="",
                        help="run only the settings whose names contain this text, or one of several separated "
                             "by | (and the floors and the default)")
    parser.add_argument("--no-creep", action="store_true", help="skip the hold and swing protocols")
    parser.add_argument("--friction-shape", choices=("solver_default", "box"), default="solver_default",
                        help="every model's friction_shape, the reference's too (default: each solver's own)")
    args = parser.parse_args(argv)
    shape = {} if args.friction_shape == "solver_default" else {"friction_shape": args.friction_shape}

    setup = accuracy_plan(args.experiments, args.seed)
    plan, starts, held, wheels = setup.plan, setup.starts, setup.held, setup.wheels
    n = len(plan["dofs"])

    started = time.perf_counter()
    reference = play({**REFERENCE, **shape}, starts, plan)
    reference_s = time.perf_counter() - started
    threshold = commute_threshold(reference, plan["start_index"])
    reference_commutes = commutes(reference, threshold)
    rows = {**FLOORS, **SETTINGS}
    wanted = args.only.split("|")
    rows = {name: options for name, options in rows.items()
            if any(text in name for text in wanted) or name in FLOORS or name == DEFAULT}
    report: dict[str, dict[str, object]] = {}
    print(f"scpcore {scpcore.__version__} ({cpu_model()}): {n} SC-experiments x 2 "
          f"branches from {len(starts)} starts, against the reference (sequential impulse, residual < 1e-14, at "
          f"most 1000 cold iterations, dt 1/960 s; {reference_s:.0f} s); {reference_commutes.sum()} of {n} "
          f"commute there (pixel threshold {threshold:.3g}); friction shape: {args.friction_shape}")
    print("  errors at the end of each branch: median / 90th percentile / max")
    for name, options in rows.items():
        started = time.perf_counter()
        options = {**options, **shape}
        run = play(options, starts, plan)
        figures = distances(run, reference, held)
        flips = int((commutes(run, threshold) != reference_commutes).sum())
        creep_figures = {} if args.no_creep or name in FLOORS else creep(run["model"])
        elapsed = time.perf_counter() - started
        report[name] = {"options": options, "iterations_per_solve": run["iterations_per_solve"],
                        "fallback_share": run["fallback_share"], "unconverged_share": run["unconverged_share"],
                        "physics_us_per_step": run["physics_us_per_step"],
                        "physics_ms_per_experiment": run["physics_ms_per_experiment"],
                        "commute_flips": flips, "decisions": n, "creep": creep_figures,
                        **{k: percentiles(v) for k, v in figures.items()},
                        "wheel_experiments": {k: percentiles(v[wheels]) for k, v in figures.items()},
                        "other_experiments": {k: percentiles(v[~wheels]) for k, v in figures.items()}}
        print(f"  {name}  ({elapsed:.0f} s)")
        print(f"      {run['iterations_per_solve']:.1f} iterations/solve, fallbacks {run['fallback_share']:.3f}, "
              f"unconverged {run['unconverged_share']:.4f}, "
              f"physics {run['physics_us_per_step']:.0f} us/step = {run['physics_ms_per_experiment']:.1f} "
              f"ms/experiment; commute decisions unlike the reference's: {flips} of {n}")
        for key in ERROR_KEYS:
            values = figures[key]
            print(f"      {key:<20} {np.median(values):9.3f} / {np.percentile(values, 90):8.3f} / {values.max():8.3f}"
                  f"   p90 wheel experiments {np.percentile(values[wheels], 90):8.3f}, "
                  f"others {np.percentile(values[~wheels], 90):8.3f}")
        if creep_figures:
            c = creep_figures
            print(f"      creep over 10 s: hold {c['hold_mm']:.5f} mm {c['hold_yaw_mrad']:.4f} mrad, free swing "
                  f"{c['swing_mm']:.5f} mm {c['swing_yaw_mrad']:.4f} mrad ({c['free_swings']} swings), "
                  f"{'within' if c['within_bounds'] else 'OUTSIDE'} the test bounds")
        sys.stdout.flush()
    Path(args.json).write_text(json.dumps({"scpcore": scpcore.__version__, "software": software_versions(),
                                           "experiments": n,
                                           "reference": REFERENCE, "commute_threshold": threshold,
                                           "reference_commutes": int(reference_commutes.sum()),
                                           "cpu": cpu_model(), "friction_shape": args.friction_shape,
                                           "settings": report}, indent=1))
    print(f"  wrote {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
