"""How far each solver setting lands from a converged solution, and what it costs.

Usage: python benchmarks/solver_accuracy.py [--experiments 60] [--json solver_accuracy.json]

Bullet's sequential-impulse solver stops after a fixed number of iterations, before it has converged (the
motor rows of a long arm converge slowly), so every setting is an approximation of the same physics. This
benchmark plays the same SC-experiments (Fetch in the apartment, the same start states and sequences) under
each setting and under a reference that runs until its residual is below 1e-14 (at most 1000 iterations), and
reports each setting's distance from the reference at the end of every branch: base position and yaw, arm and
torso joint positions (the wheels are continuous and left out), object positions. A second reference
(2000 iterations, warm started) shows how far two converged solutions already differ: the sensitivity of the
experiments themselves, below which no setting can be judged.

The starts are re-stamped for each setting's model (throughput.restamped) so that all play the same start.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
import scpcore
from scpcore.engine.pool import Pool
from throughput import make_plan, restamped

REFERENCE = {"solver_iterations": 1000, "solver_residual": 1e-14, "solver_warm_start": 0.0}
SECOND_REFERENCE = {"solver_iterations": 2000, "solver_residual": 1e-16, "solver_warm_start": 1.0}
SETTINGS = {
    "cold, 50 iterations (0.3 default)": {"solver_iterations": 50, "solver_warm_start": 0.0},
    "cold, 30 iterations": {"solver_iterations": 30, "solver_warm_start": 0.0},
    "cold, 100 iterations": {"solver_iterations": 100, "solver_warm_start": 0.0},
    "warm 0.85, 50 iterations": {"solver_iterations": 50, "solver_warm_start": 0.85},
    "warm, 50 iterations (default)": {"solver_iterations": 50, "solver_warm_start": 1.0},
    "warm, 30 iterations": {"solver_iterations": 30, "solver_warm_start": 1.0},
    "warm, 20 iterations": {"solver_iterations": 20, "solver_warm_start": 1.0},
    "warm, 50 iterations, 4 motor sweeps": {"solver_iterations": 50, "solver_warm_start": 1.0,
                                            "solver_motor_sweeps": 4},
    "warm, 50 iterations, 40 motor sweeps": {"solver_iterations": 50, "solver_warm_start": 1.0,
                                             "solver_motor_sweeps": 40},
    "warm, 30 iterations, residual 1e-6": {"solver_iterations": 30, "solver_warm_start": 1.0,
                                           "solver_residual": 1e-6},
    "warm, 30 iterations, residual 1e-5": {"solver_iterations": 30, "solver_warm_start": 1.0,
                                           "solver_residual": 1e-5},
    "warm, 50 iterations, contact_cfm 1e-9": {"contact_cfm": 1e-9},
    "direct, rigid contacts": {"solver": "direct"},
    "direct, contact_cfm 1e-9": {"solver": "direct", "contact_cfm": 1e-9},
    "direct, contact_cfm 1e-7": {"solver": "direct", "contact_cfm": 1e-7},
    "direct, contact_cfm 1e-9, dt 1/120": {"solver": "direct", "contact_cfm": 1e-9, "physics_dt": 1 / 120,
                                          "steps_per_action": 12},
    "direct, contact_cfm 1e-9, dt 1/80": {"solver": "direct", "contact_cfm": 1e-9, "physics_dt": 1 / 80,
                                         "steps_per_action": 8},
}


def play(options: dict[str, object], starts: np.ndarray, plan: dict[str, np.ndarray]) -> dict[str, object]:
    model = scpcore.Model("fetch", "apartment", **options)
    stamped = restamped(starts, model)
    with Pool(model, num_threads=1) as pool:
        started = time.perf_counter()
        result = pool.run(stamped, plan["start_index"], plan["dofs"], plan["values"], plan["permutations"])
        elapsed = time.perf_counter() - started
        counters = pool.physics_counters()
    return {"base": result.base_poses, "objects": result.object_poses, "joints": result.joint_positions,
            "experiments_per_s": len(plan["dofs"]) / elapsed,
            "iterations_per_solve": counters.iterations / max(1, counters.island_solves),
            "fallback_share": counters.solver_fallbacks / max(1, counters.island_solves),
            "physics_us_per_step": counters.step_s / max(1, counters.steps) * 1e6}


def yaw(poses: np.ndarray) -> np.ndarray:
    x, y, z, w = (poses[..., i] for i in range(3, 7))
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def distances(run: dict[str, object], reference: dict[str, object], held_joints: np.ndarray) -> dict[str, np.ndarray]:
    base, ref_base = run["base"], reference["base"]
    joint_error = np.abs(run["joints"] - reference["joints"])[..., held_joints]
    return {"base_mm": np.linalg.norm(base[..., :2] - ref_base[..., :2], axis=-1).ravel() * 1e3,
            "yaw_mrad": np.abs(np.angle(np.exp(1j * (yaw(base) - yaw(ref_base))))).ravel() * 1e3,
            "joints_mrad_or_mm": joint_error.max(axis=-1).ravel() * 1e3,
            "objects_mm": np.linalg.norm(run["objects"][..., :3] - reference["objects"][..., :3],
                                         axis=-1).max(axis=-1).ravel() * 1e3}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--experiments", type=int, default=60)
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--json", default="solver_accuracy.json")
    parser.add_argument("--only", default="", help="run only the settings whose names contain this text")
    args = parser.parse_args(argv)

    model = scpcore.Model("fetch", "apartment")
    plan = make_plan(model, args.experiments, args.seed)
    n = len(plan["dofs"])
    with Pool(model, num_threads=1) as pool:
        starts = pool.sample_starts(plan["seeds"])
    held = np.array([d.type != "continuous" for d in model.dofs])

    reference = play(REFERENCE, starts, plan)
    rows = {"second reference (2000 warm iterations, residual 1e-16)": SECOND_REFERENCE, **SETTINGS}
    rows = {name: options for name, options in rows.items() if args.only in name}
    report: dict[str, dict[str, object]] = {}
    print(f"scpcore {scpcore.__version__}: {n} SC-experiments x 2 branches, distance from the converged "
          "reference (cold, residual < 1e-14, at most 1000 iterations) at the end of each branch")
    print(f"  {'setting':<56} {'iter/solve':>10} {'us/step':>8} {'fallbacks':>9}   median / 90th percentile / max / "
          "share over 1")
    for name, options in rows.items():
        run = play(options, starts, plan)
        figures = distances(run, reference, held)
        report[name] = {"options": options, "iterations_per_solve": run["iterations_per_solve"],
                         "fallback_share": run["fallback_share"],
                        "physics_us_per_step": run["physics_us_per_step"],
                        **{k: {"median": float(np.median(v)), "p90": float(np.percentile(v, 90)),
                               "max": float(v.max()), "share_over_1": float((v > 1.0).mean())}
                           for k, v in figures.items()}}
        print(f"  {name:<56} {run['iterations_per_solve']:>10.1f} {run['physics_us_per_step']:>8.0f} "
              f"{run['fallback_share']:>9.3f}")
        for key, values in figures.items():
            print(f"      {key:<20} {np.median(values):9.3f} / {np.percentile(values, 90):8.3f} / {values.max():8.3f} / {(values > 1.0).mean():5.3f}")
        sys.stdout.flush()
    Path(args.json).write_text(json.dumps({"experiments": n, "reference": REFERENCE, "settings": report},
                                          indent=1))
    print(f"  wrote {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
