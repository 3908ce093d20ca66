"""Each solver setting against the converged answer, and the default by its rule (accuracy_protocol.md, written
before the run).

Usage: python studies/convergence/accuracy.py [--convergence studies/convergence/results/convergence.json]
       [--experiments 60] [--threads 2] [--json studies/convergence/results/accuracy.json]

Reads the convergence study's result for the reference step (its rule 2, else its finest step with the floor
beside every figure), plays the accuracy plan under the reference and every setting (sequential impulse with 50
warm iterations, converged sequential impulse, direct, generalized; at 1/240, 1/120 and 1/80 s), replays one
experiment per DOF of every SCP reference run under each, plays the fair MuJoCo peer at 1/240 and 1/3840 s, prints
the table and the rule's decision, and writes it all with the software block to the JSON.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
import scpcore
from scpcore.bench.accuracy import (ERROR_KEYS, accuracy_plan, commute_threshold, commutes, distances, group_p90s,
                                    p90, play, play_mujoco)
from scpcore.distances import PixelDistance
from scpcore.runs.files import software_versions
from scpcore.sc.replay import replay_sample, replay_under

CONVERGED = {"solver_iterations": 1000, "solver_residual": 1e-14, "solver_warm_start": 0.0}
SOLVERS = {"sequential impulse, 50 warm iterations": {},
           "sequential impulse, converged": CONVERGED,
           "direct": {"solver": "direct"},
           "generalized": {"solver": "generalized"}}
RATES = (240, 120, 80)
DEFAULT = "sequential impulse, 50 warm iterations, 1/240 s"
REFERENCE_RUNS = Path("results/reference")


def at_step(rate: int) -> dict[str, object]:
    return {"physics_dt": 1.0 / rate, "steps_per_action": int(round(0.1 * rate))}


def scp_reference_runs() -> list[Path]:
    return sorted(d for d in REFERENCE_RUNS.iterdir()
                  if (d / "reference.json").is_file() and json.loads((d / "reference.json").read_text())
                  .get("kind", "scp") == "scp")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--convergence", default="studies/convergence/results/convergence.json")
    parser.add_argument("--experiments", type=int, default=60)
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--json", default="studies/convergence/results/accuracy.json")
    args = parser.parse_args(argv)

    convergence = json.loads(Path(args.convergence).read_text())
    reference_step = convergence["rule_2_reference"] or convergence["steps"][-1]
    rate = int(reference_step.split("/")[1])
    floor = None if convergence["rule_2_reference"] else convergence["differences"][
        f"{convergence['steps'][-2]} vs {convergence['steps'][-1]}"]
    reference_options = {**CONVERGED, **at_step(rate)}

    setup = accuracy_plan(args.experiments, args.seed, args.threads)
    model, plan, starts, held, wheels, groups = (setup.model, setup.plan, setup.starts, setup.held, setup.wheels,
                                                 setup.groups)
    n = len(plan["dofs"])
    runs_dirs = scp_reference_runs()
    samples = {d.name: replay_sample(d) for d in runs_dirs}
    print(f"scpcore {scpcore.__version__}: reference {reference_step} s, converged solve "
          f"({'rule 2' if floor is None else 'no step passed rule 2: the finest, with its floor'}); {n} plan "
          f"experiments; replay samples of {len(runs_dirs)} SCP reference runs "
          f"({sum(len(s) for s in samples.values())} experiments)")

    def measure(options: dict[str, object]) -> dict[str, object]:
        started = time.process_time()
        played = play(options, starts, plan, threads=args.threads)
        replays = {name: replay_under(REFERENCE_RUNS / name, sample, threads=args.threads, **options)
                   for name, sample in samples.items()}
        return {"plan": played, "replays": replays, "cpu_s": time.process_time() - started}

    reference = measure(reference_options)
    threshold = commute_threshold(reference["plan"], plan["start_index"])
    pixel = PixelDistance()

    def view_distances(played: dict[str, object]) -> np.ndarray:
        return pixel.distances(played["images"][:, 0], played["images"][:, 1])

    reference_d = view_distances(reference["plan"])
    reference_commutes = commutes(reference["plan"], threshold)
    rows: dict[str, dict[str, object]] = {}
    for rate_ in RATES:
        for solver, options in SOLVERS.items():
            name = f"{solver}, 1/{rate_} s"
            options = {**options, **at_step(rate_)}
            got = measure(options)
            figures = distances(got["plan"], reference["plan"], held)
            plan_flips = int((commutes(got["plan"], threshold) != reference_commutes).sum())
            d = np.abs(view_distances(got["plan"]) - reference_d) / threshold
            replay_flips, replay_d = 0, []
            for run_name, decisions in got["replays"].items():
                for mine, theirs in zip(decisions, reference["replays"][run_name]):
                    replay_flips += int(mine.commutes != theirs.commutes)
                    replay_d.append(abs(mine.distance - theirs.distance))
            rows[name] = {
                "options": options, "state_p90": group_p90s(figures, groups),
                "plan_flips": plan_flips, "replay_flips": replay_flips,
                "replay_decisions": sum(len(v) for v in got["replays"].values()),
                "distance_difference_over_threshold": {"median": float(np.median(d)), "p90": p90(d)},
                "replay_distance_difference": {"median": float(np.median(replay_d)), "p90": p90(np.array(replay_d))},
                "physics_ms_per_experiment": got["plan"]["physics_ms_per_experiment"],
                "iterations_per_solve": got["plan"]["iterations_per_solve"], "cpu_s": got["cpu_s"]}
            r = rows[name]
            print(f"  {name}: " + "  ".join(f"{k} {r['state_p90']['all'][k]:.4g}" for k in ERROR_KEYS) +
                  f"; flips plan {plan_flips}/{n}, replays {replay_flips}/{r['replay_decisions']}; "
                  f"physics {r['physics_ms_per_experiment']:.1f} ms/experiment")
            sys.stdout.flush()

    mujoco_coarse = play_mujoco(model, starts, plan, 1 / 240)
    mujoco_fine = play_mujoco(model, starts, plan, 1 / 3840)
    mujoco_figures = distances(mujoco_coarse, mujoco_fine, held)
    mujoco = group_p90s(mujoco_figures, groups)
    print("  MuJoCo (fair peer) 1/240 s against its 1/3840 s: " +
          "  ".join(f"{k} {mujoco['all'][k]:.4g}" for k in ERROR_KEYS))
    if floor is not None:
        print("  floor (1/1920 vs 1/3840 s, converged): " + "  ".join(f"{k} {floor['all'][k]:.4g}" for k in ERROR_KEYS))

    default = rows[DEFAULT]

    def no_worse(row: dict[str, object]) -> bool:
        flips = row["plan_flips"] + row["replay_flips"]
        return flips <= default["plan_flips"] + default["replay_flips"] and all(
            row["state_p90"]["all"][k] <= default["state_p90"]["all"][k] for k in ERROR_KEYS)

    passing = {name: row for name, row in rows.items() if name != DEFAULT and no_worse(row)}
    faster = {name: row for name, row in passing.items()
              if row["physics_ms_per_experiment"] < default["physics_ms_per_experiment"]}
    winner = min(faster, key=lambda k: faster[k]["physics_ms_per_experiment"]) if faster else None
    print(f"  no worse than the default: {', '.join(passing) or 'none'}; the rule's default: "
          f"{winner or 'the default stays'}")

    out = Path(args.json)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({
        "software": software_versions(), "protocol": "studies/convergence/accuracy_protocol.md",
        "reference": {"step": reference_step, "options": reference_options, "rule_2": floor is None},
        "floor": floor, "experiments": n, "commute_threshold": threshold,
        "replay_samples": {k: [list(e) for e in v] for k, v in samples.items()}, "settings": rows,
        "mujoco_1_240_vs_1_3840": mujoco, "no_worse_than_default": list(passing), "rule_default": winner},
        indent=1))
    print(f"  wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
