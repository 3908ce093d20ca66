"""Does the answer converge as the step shrinks? (protocol.md, written before the run.)

Usage: python studies/convergence/convergence.py [--experiments 60] [--threads 2]
       [--json studies/convergence/results/convergence.json]

Plays the accuracy plan (scpcore.bench.throughput.make_plan, Fetch in the apartment, seed 7) at 1/240, 1/480,
1/960, 1/1920 and 1/3840 s, each solved to convergence (sequential impulse, cold, residual below 1e-14, at most
1000 iterations), and the default setting at 1/240 s; prints the p90 differences of the end states between
successive steps (base, yaw, joints, objects; all, wheel and other experiments), their observed orders, the
commute flips, the default's error against the finest step and the protocol's two decisions; writes it all with
the software block (commit, tree, CPU, version) to the JSON.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
import scpcore
from scpcore.bench.accuracy import ERROR_KEYS, accuracy_plan, commute_threshold, commutes, distances, group_p90s, play
from scpcore.runs.files import software_versions

STEPS = (240, 480, 960, 1920, 3840)  # steps per second
ACTION_S = 0.1
CONVERGED = {"solver_iterations": 1000, "solver_residual": 1e-14, "solver_warm_start": 0.0}
PROMISED_ORDER = 1.0  # semi-implicit Euler
MEAN_ORDER_RULE = 0.8
REFERENCE_SHARE = 0.10  # of the default's error


def step_options(rate: int) -> dict[str, object]:
    return {**CONVERGED, "physics_dt": 1.0 / rate, "steps_per_action": int(round(ACTION_S * rate))}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--experiments", type=int, default=60)
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--threads", type=int, default=1, help="pool threads (results do not depend on them)")
    parser.add_argument("--json", default="studies/convergence/results/convergence.json")
    args = parser.parse_args(argv)

    setup = accuracy_plan(args.experiments, args.seed, args.threads)
    model, plan, starts, held, wheels, groups = (setup.model, setup.plan, setup.starts, setup.held, setup.wheels,
                                                 setup.groups)
    n = len(plan["dofs"])
    print(f"scpcore {scpcore.__version__}: {n} SC-experiments x 2 branches from {len(starts)} starts, "
          f"{int(wheels.sum() // 2)} of them driving a wheel; each step solved to convergence {CONVERGED}")

    runs: dict[int, dict[str, object]] = {}
    costs: dict[str, dict[str, float]] = {}
    for rate in STEPS:
        started = time.perf_counter()
        runs[rate] = play(step_options(rate), starts, plan, threads=args.threads)
        costs[f"1/{rate}"] = {"wall_s": time.perf_counter() - started,
                              "iterations_per_solve": runs[rate]["iterations_per_solve"],
                              "physics_ms_per_experiment": runs[rate]["physics_ms_per_experiment"]}
        print(f"  1/{rate} s: {costs[f'1/{rate}']['wall_s']:.0f} s, "
              f"{runs[rate]['iterations_per_solve']:.1f} iterations per island solve")
        sys.stdout.flush()
    started = time.perf_counter()
    default = play({}, starts, plan, threads=args.threads)
    costs["default"] = {"wall_s": time.perf_counter() - started,
                        "iterations_per_solve": default["iterations_per_solve"],
                        "physics_ms_per_experiment": default["physics_ms_per_experiment"]}

    finest = runs[STEPS[-1]]
    threshold = commute_threshold(finest, plan["start_index"])
    decisions = {rate: commutes(run, threshold) for rate, run in runs.items()}
    differences: dict[str, dict[str, object]] = {}
    for coarse, fine in zip(STEPS, STEPS[1:]):
        figures = distances(runs[coarse], runs[fine], held)
        differences[f"1/{coarse} vs 1/{fine}"] = {
            **group_p90s(figures, groups),
            "commute_flips": int((decisions[coarse] != decisions[fine]).sum())}
    default_figures = distances(default, finest, held)
    default_error: dict[str, object] = dict(group_p90s(default_figures, groups))
    default_error["commute_flips"] = int((commutes(default, threshold) != decisions[STEPS[-1]]).sum())

    pairs = list(differences)
    orders = {key: [math.log2(differences[a]["all"][key] / differences[b]["all"][key])
                    if differences[b]["all"][key] > 0 and differences[a]["all"][key] > 0 else float("nan")
                    for a, b in zip(pairs, pairs[1:])] for key in ERROR_KEYS}
    def shrinking(key: str) -> bool:
        return all(differences[b]["all"][key] < differences[a]["all"][key] for a, b in zip(pairs, pairs[1:]))

    converges = {key: bool(shrinking(key) and np.nanmean(orders[key]) >= MEAN_ORDER_RULE) for key in ERROR_KEYS}
    reference = None
    for coarse, pair in zip(STEPS, pairs):
        if all(differences[pair]["all"][key] < REFERENCE_SHARE * default_error["all"][key] for key in ERROR_KEYS):
            reference = f"1/{coarse}"
            break

    print("  p90 of the end-state differences between successive steps (all / wheel / other experiments):")
    for pair in pairs:
        row = differences[pair]
        cells = "  ".join(f"{key} {row['all'][key]:.4g} / {row['wheel experiments'][key]:.4g} / "
                          f"{row['other experiments'][key]:.4g}" for key in ERROR_KEYS)
        print(f"    {pair}: {cells}; flips {row['commute_flips']} of {n}")
    cells = "  ".join(f"{key} {default_error['all'][key]:.4g}" for key in ERROR_KEYS)
    print(f"    default (50 warm iterations, 1/240 s) vs 1/{STEPS[-1]}: {cells}; "
          f"flips {default_error['commute_flips']}")
    for key in ERROR_KEYS:
        print(f"  {key}: observed orders {', '.join(f'{o:.2f}' for o in orders[key])} (promised {PROMISED_ORDER}); "
              f"rule 1: {'converges' if converges[key] else 'does not converge'} at the integrator's rate")
    print(f"  rule 2: converged reference {reference or 'none within 1/' + str(STEPS[-1]) + ' s'}")
    if n < 60:
        print(f"  ({n} experiments, fewer than the protocol's 60: this run decides nothing)")

    out = Path(args.json)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({
        "software": software_versions(), "protocol": "studies/convergence/protocol.md", "experiments": n,
        "seed": args.seed, "steps": [f"1/{rate}" for rate in STEPS], "solve": CONVERGED,
        "model_options": {f"1/{rate}": step_options(rate) for rate in STEPS}, "commute_threshold": threshold,
        "differences": differences, "default_error": default_error, "observed_orders": orders,
        "rule_1_converges": converges, "rule_2_reference": reference, "costs": costs,
        "decides": n >= 60}, indent=1))
    print(f"  wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
