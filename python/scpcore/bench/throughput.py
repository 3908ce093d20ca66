"""`scp-bench bench`: SC-experiment throughput of scpcore against pybullet and MuJoCo on the same protocol, run
side by side in alternating rounds, plus the full pipeline with VGG16 features against a plain pybullet +
torch loop. Prints experiments/s, ratios, scpcore's time per stage and memory, and writes them to JSON.

Protocol (every system): Fetch in the apartment, the same start states (sampled by scpcore) and the same
experiments (DOF, 10 values uniform in [-1, 1], a permutation); 1/240 s physics steps, 24 per action; restore,
10 actions, render 128x128, restore, 10 permuted actions, render. Solvers as each system's users run them:
scpcore at most 50 warm-started iterations (its default), pybullet 50 cold ones (its default; its Python API
cannot warm-start a multibody's rows), MuJoCo its Newton solver (default tolerance). No shadows anywhere.

Per core: scpcore on 1 thread against each peer in one process. All cores: scpcore on one thread per core
against one peer process per core, each with an equal share of the plan (the peers' Python loops hold the
GIL). Alongside: scpcore's physics counters (constraint rows, iterations, time per stage of a step) and
MuJoCo's rows and iterations per step, so the remaining cost is visible.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import statistics
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np
import scpcore
from scpcore.distances import Vgg16Distance
from scpcore.engine.options import SOLVERS
from scpcore.engine.pool import Pool
from scpcore.engine.starts import start_seed
from scpcore.runs.files import software_versions
from scpcore.sc.experiment import sample_sequence


def rss_mb() -> float:
    with open("/proc/self/status") as handle:
        for line in handle:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def make_plan(model: scpcore.Model, experiments: int, seed: int) -> dict[str, np.ndarray]:
    trials = (experiments + model.dof_count - 1) // model.dof_count
    plans = [sample_sequence(seed, t, d, 10) for t in range(trials) for d in range(model.dof_count)][:experiments]
    return {"start_index": np.arange(experiments) // model.dof_count,
            "dofs": np.arange(experiments) % model.dof_count,
            "values": np.stack([v for v, _ in plans]),
            "permutations": np.stack([p for _, p in plans]),
            "seeds": np.array([start_seed(seed, t) for t in range(trials)], dtype=np.uint64)}


def restamped(states: np.ndarray, model: scpcore.Model) -> np.ndarray:
    """The same start states for a model that differs only in solver options: the state layout does not depend
    on them, but a state's header names its model (fingerprint, bytes 8-16)."""
    stamped = states.copy()
    stamped[:, 8:16] = np.frombuffer(scpcore.World(model).get_state()[8:16], dtype=np.uint8)
    return stamped


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="scp-bench bench", description=__doc__.splitlines()[0])
    parser.add_argument("--experiments", type=int, default=20, help="SC-experiments per system per round")
    parser.add_argument("--rounds", type=int, default=3, help="alternating rounds (medians are reported)")
    parser.add_argument("--threads", type=int, default=0,
                        help="scpcore threads and peer processes for the all-core figures (0: one per core)")
    parser.add_argument("--systems", default="scpcore,pybullet,mujoco,pipeline",
                        help="comma-separated subset of scpcore, pybullet, mujoco, pipeline")
    parser.add_argument("--json", default="bench.json", help="where to write the figures (default: bench.json)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--solver-iterations", type=int, default=None,
                        help="scpcore's solver iterations (default: the model's, 50)")
    parser.add_argument("--solver-warm-start", type=float, default=None,
                        help="scpcore's warm-start fraction (default: the model's, 1; 0 and 50 iterations: 0.3's)")
    parser.add_argument("--solver", default=None, choices=list(SOLVERS),
                        help="scpcore's solver (default: the model's)")
    parser.add_argument("--contact-stiffness", type=float, default=None,
                        help="scpcore's contact_stiffness in N/m, 0 rigid (default: the model's)")
    parser.add_argument("--physics-dt", type=float, default=None,
                        help="scpcore's physics step in s (default: the model's; actions stay 0.1 s). The peers "
                             "keep 1/240 s: solver_accuracy.py says what a step costs in accuracy")
    parser.add_argument("--no-settle", action="store_true",
                        help="leave out the settle of each trial's start (by default every system settles each "
                             "start for the sampler's settle time, as the pipeline does once per trial)")
    parser.add_argument("--cold-solver-too", action="store_true",
                        help="also time scpcore at 1 thread with 0.3's solver (50 cold iterations) from the same "
                             "starts, to show the warm start's effect side by side")
    parser.add_argument("--direct-too", action="store_true",
                        help="also time scpcore at 1 thread with the direct solver (its default contact stiffness, "
                             "4.8e10 N/m), side by side with the default and the peers")
    parser.add_argument("--generalized-too", action="store_true",
                        help="also time scpcore at 1 thread with the generalized-coordinate solver, side by side "
                             "with the default and the peers")
    parser.add_argument("--generalized-softness", type=float, default=None,
                        help="also time the generalized solver with this generalized_softness (its default: 1e-3)")
    args = parser.parse_args(argv)
    systems = set(args.systems.split(","))

    from .peers import (
        DT,
        SANITY_BOUNDS_MM,
        MujocoPeer,
        PeerProcesses,
        PybulletPeer,
        ScpcoreProbe,
        sane,
        sanity,
        start_poses,
        time_peer,
    )

    steps_per_action = None if args.physics_dt is None else int(round(0.1 / args.physics_dt))
    model = scpcore.Model("fetch", "apartment", solver_iterations=args.solver_iterations,
                          solver_warm_start=args.solver_warm_start, solver=args.solver or "sequential_impulse",
                          contact_stiffness=args.contact_stiffness, physics_dt=args.physics_dt,
                          steps_per_action=steps_per_action)
    plan = make_plan(model, args.experiments, args.seed)
    settle_steps = 0 if args.no_settle else int(round(scpcore.SamplerOptions().settle_s / DT))
    baseline_rss = rss_mb()
    pools = {1: Pool(model, num_threads=1)}
    rss_one = rss_mb()
    all_threads = args.threads or os.cpu_count() or 1
    if all_threads > 1:
        pools[all_threads] = Pool(model, num_threads=all_threads)
    rss_all = rss_mb()
    starts = pools[1].sample_starts(plan["seeds"])
    poses = start_poses(model, starts)

    runs: dict[str, Callable[[], float]] = {}
    for threads, pool in pools.items():
        def run_pool(pool=pool) -> float:
            started = time.perf_counter()
            # The pipeline samples and settles each trial's start with the model's solver: the same bytes again.
            settled = pool.sample_starts(plan["seeds"]) if settle_steps else starts
            pool.run(settled, plan["start_index"], plan["dofs"], plan["values"], plan["permutations"])
            return time.perf_counter() - started
        if "scpcore" in systems:
            runs[f"scpcore {threads} thread{'s' if threads > 1 else ''}"] = run_pool
    variants: dict[str, dict[str, Any]] = {}
    if args.cold_solver_too:
        variants["scpcore 1 thread, 0.3 solver"] = {"solver_iterations": 50, "solver_warm_start": 0.0}
    if args.direct_too:
        variants["scpcore 1 thread, direct"] = {"solver": "direct"}
    if args.generalized_too:
        variants["scpcore 1 thread, generalized"] = {"solver": "generalized"}
    if args.generalized_softness is not None:
        variants[f"scpcore 1 thread, generalized {args.generalized_softness:g}"] = {
            "solver": "generalized", "generalized_softness": args.generalized_softness}
    variant_pools: dict[str, Pool] = {}
    variant_sanity: dict[str, Any] = {}
    for variant, options in variants.items():
        if "scpcore" not in systems:
            break
        variant_model = scpcore.Model("fetch", "apartment", **options)
        variant_pools[variant] = Pool(variant_model, num_threads=1)
        variant_starts = restamped(starts, variant_model)
        variant_sanity[variant] = ScpcoreProbe(variant_model, variant_starts)

        def run_variant(pool=variant_pools[variant], stamped=variant_starts) -> float:
            started = time.perf_counter()
            settled = pool.sample_starts(plan["seeds"]) if settle_steps else stamped
            pool.run(settled, plan["start_index"], plan["dofs"], plan["values"], plan["permutations"])
            return time.perf_counter() - started
        runs[variant] = run_variant
    peers: dict[str, Any] = {}
    if "pybullet" in systems or "pipeline" in systems:
        peers["pybullet"] = PybulletPeer(model)
        peers["pybullet"].prepare(poses)
    if "mujoco" in systems:
        peers["mujoco"] = MujocoPeer(model)
        peers["mujoco"].prepare(poses)
    peer_stages: dict[str, list[dict[str, float]]] = {}
    process_groups: dict[str, Any] = {}
    for name in ("pybullet", "mujoco"):
        if name not in systems:
            continue

        def run_peer(peer=peers[name], name=name) -> float:
            before = vars(peer.stage_s).copy()
            elapsed = time_peer(peer, plan, settle_steps=settle_steps)
            peer_stages.setdefault(name, []).append({k: v - before[k] for k, v in vars(peer.stage_s).items()})
            return elapsed
        runs[name] = run_peer
        if all_threads > 1:
            process_groups[name] = PeerProcesses(name, all_threads, poses, plan, settle_steps)
            runs[f"{name} {all_threads} processes"] = process_groups[name].run
    # Every system is held still for 1 s from the same starts and measured the same way; a system that does not
    # keep its robot and objects in place gets no ratio.
    checked = min(len(starts), 5)
    sanity_figures = {"scpcore": sanity(ScpcoreProbe(model, starts), checked)}
    for variant, probe in variant_sanity.items():
        sanity_figures[variant] = sanity(probe, checked)
    for name, peer in peers.items():
        sanity_figures[name] = sanity(peer, checked)
    print(f"  sanity over 1 s of holding still from {checked} starts (bounds "
          + ", ".join(f"{k} < {v:g} mm" for k, v in SANITY_BOUNDS_MM.items()) + "):")
    for name, figures in sanity_figures.items():
        print(f"    {name:<10} " + ", ".join(f"{k} {v:.3f} mm" for k, v in figures.items())
              + ("  ok" if sane(figures) else "  FAILED: no ratio is reported for it"))
    features = None
    if "pipeline" in systems:
        features = Vgg16Distance(precision="fp32", device="cpu")

        def scpcore_pipeline() -> float:
            from concurrent.futures import ThreadPoolExecutor

            started = time.perf_counter()
            pool = pools[max(pools)]
            per_trial = model.dof_count
            chunks = [slice(i, i + per_trial) for i in range(0, len(plan["dofs"]), per_trial)]

            def simulate(chunk: slice) -> Any:
                return pool.run(starts, plan["start_index"][chunk], plan["dofs"][chunk], plan["values"][chunk],
                                plan["permutations"][chunk])
            with ThreadPoolExecutor(1) as simulator:  # simulation of the next chunk overlaps features
                pending = simulator.submit(simulate, chunks[0])
                for position in range(len(chunks)):
                    result = pending.result()
                    if position + 1 < len(chunks):
                        pending = simulator.submit(simulate, chunks[position + 1])
                    features.distances(result.images[:, 0], result.images[:, 1])
            return time.perf_counter() - started

        runs["scpcore pipeline (VGG16)"] = scpcore_pipeline
        runs["pybullet + torch loop (VGG16)"] = lambda: time_peer(peers["pybullet"], plan, features, settle_steps)

    times: dict[str, list[float]] = {name: [] for name in runs}
    cpu_times: dict[str, list[float]] = {name: [] for name in runs}
    stage_rounds: list[dict[str, float]] = []
    counter_rounds: list[Any] = []
    rss_after: list[float] = []
    for round_index in range(args.rounds):
        order = list(runs) if round_index % 2 == 0 else list(reversed(runs))  # alternate the order
        for variant_pool in variant_pools.values():  # their counters then hold the last round's experiments alone
            variant_pool.reset_stage_times()
        for name in order:
            pools[1].reset_stage_times()
            cpu_started = time.process_time()  # this process's threads, the renderer's included
            times[name].append(runs[name]())
            cpu_times[name].append(time.process_time() - cpu_started)
            if name == "scpcore 1 thread":
                t = pools[1].stage_times()
                stage_rounds.append({"restore": t.restore_s, "physics": t.physics_s, "render": t.render_s,
                                     "readout": t.readout_s})
                counter_rounds.append(pools[1].physics_counters())
        rss_after.append(rss_mb())

    n = len(plan["dofs"])
    rates = {name: n / statistics.median(values) for name, values in times.items()}
    print(f"scpcore {scpcore.__version__} on {platform.machine()}, {os.cpu_count()} cores; {n} SC-experiments per "
          f"system, median of {args.rounds} alternating rounds (Fetch in the apartment, 128x128, l = 10); scpcore "
          f"solver {model.solver}, dt 1/{1 / model.physics_dt:.0f} s; "
          + (f"each start settled for {settle_steps} steps of 1/240 s first" if settle_steps else "no settle"))
    print(f"  {'system':<32} {'experiments/s':>14} {'CPU s per experiment':>21}")
    for name, rate in rates.items():
        cpu = "other processes" if "processes" in name else f"{statistics.median(cpu_times[name]) / n:.4f}"
        print(f"  {name:<32} {rate:>14.2f} {cpu:>21}")
    ratios: dict[str, float] = {}
    pairs = [("scpcore 1 thread", "scpcore 1 thread, 0.3 solver"),
             ("scpcore 1 thread", "pybullet"), ("scpcore 1 thread", "mujoco"),
             *[(variant, theirs) for variant in variants if variant != "scpcore 1 thread, 0.3 solver"
               for theirs in ("scpcore 1 thread", "pybullet", "mujoco")],
             (f"scpcore {max(pools)} threads", f"pybullet {max(pools)} processes"),
             (f"scpcore {max(pools)} threads", f"mujoco {max(pools)} processes"),
             ("scpcore pipeline (VGG16)", "pybullet + torch loop (VGG16)")]
    insane = {name for name, figures in sanity_figures.items() if not sane(figures)}
    for ours, theirs in pairs:
        # A variant has its own sanity line; every other run is checked as its system.
        failed = [checked_as for checked_as in (run if run in sanity_figures else run.split(" ")[0]
                                                for run in (ours, theirs)) if checked_as in insane]
        if failed:
            print(f"  ratio {ours} / {theirs}: not reported ({failed[0]} fails the sanity check)")
            continue
        if ours in rates and theirs in rates:
            # Each round times both systems minutes apart at most; the per-round ratios show the noise.
            per_round = sorted(t_theirs / t_ours for t_ours, t_theirs in zip(times[ours], times[theirs]))
            ratios[f"{ours} / {theirs}"] = {"of_medians": rates[ours] / rates[theirs], "per_round": per_round}
            line = (f"  ratio {ours} / {theirs}: wall {rates[ours] / rates[theirs]:.2f}x (per round "
                    f"{per_round[0]:.2f}-{per_round[-1]:.2f}x)")
            if "processes" not in theirs:  # both in this process: its CPU time is theirs alone
                cpu_rounds = sorted(c_theirs / c_ours for c_ours, c_theirs in zip(cpu_times[ours], cpu_times[theirs]))
                cpu_ratio = statistics.median(cpu_times[theirs]) / statistics.median(cpu_times[ours])
                ratios[f"{ours} / {theirs}"].update({"cpu_of_medians": cpu_ratio, "cpu_per_round": cpu_rounds})
                line += f", CPU {cpu_ratio:.2f}x (per round {cpu_rounds[0]:.2f}-{cpu_rounds[-1]:.2f}x)"
            print(line)
    stages = {}
    if stage_rounds:
        stages = {k: statistics.median(r[k] for r in stage_rounds) / n * 1000.0 for k in stage_rounds[0]}
        print("  scpcore per experiment (1 thread, ms): " + ", ".join(f"{k} {v:.1f}" for k, v in stages.items()))
    solver: dict[str, Any] = {}
    counted = {"scpcore": counter_rounds[len(counter_rounds) // 2]} if counter_rounds else {}
    counted.update({variant: pool.physics_counters() for variant, pool in variant_pools.items()})
    for label, c in counted.items():
        rows = (c.contact_rows + c.friction_rows + c.joint_rows) / max(1, c.island_solves)
        per_step = lambda seconds, c=c: seconds / max(1, c.steps) * 1e6
        solver[label] = {
            "steps_per_experiment": c.steps / n, "iterations_per_solve": c.iterations / max(1, c.island_solves),
            "island_solves_per_step": c.island_solves / max(1, c.steps), "rows_per_solve": rows,
            "contact_rows_per_step": c.contact_rows / c.steps,
            "friction_rows_per_step": c.friction_rows / c.steps, "joint_rows_per_step": c.joint_rows / c.steps,
            "us_per_step": per_step(c.step_s), "collision_us": per_step(c.collision_s),
            "setup_us": per_step(c.setup_s), "iterate_us": per_step(c.iterate_s),
            "other_us": per_step(c.step_s - c.collision_s - c.setup_s - c.iterate_s),
            "ns_per_row_iteration": c.iterate_s / max(1, c.iterations * rows) * 1e9,
            "fallbacks_per_solve": c.solver_fallbacks / max(1, c.island_solves),
            "unconverged_per_solve": c.unconverged_solves / max(1, c.island_solves)}
        f = solver[label]
        print(f"  {label} physics: {f['steps_per_experiment']:.0f} steps per experiment, {f['us_per_step']:.1f} us per "
              f"step = collision {f['collision_us']:.1f} + solver setup {f['setup_us']:.1f} + solve "
              f"{f['iterate_us']:.1f} + integration and the engine's own {f['other_us']:.1f}; "
              f"{f['island_solves_per_step']:.1f} island solves per step, {f['rows_per_solve']:.1f} rows per solve "
              f"(per step: contact {f['contact_rows_per_step']:.1f}, friction {f['friction_rows_per_step']:.1f}, "
              f"motors and limits {f['joint_rows_per_step']:.1f}), {f['iterations_per_solve']:.1f} iterations per "
              f"solve, fallbacks {f['fallbacks_per_solve']:.3f} and unconverged Newton solves "
              f"{f['unconverged_per_solve']:.4f} per solve")
    for name, rounds in peer_stages.items():
        middle = sorted(rounds, key=lambda r: sum(r.values()))[len(rounds) // 2]
        stages[f"{name}_ms"] = {k: v / n * 1000.0 for k, v in middle.items()}
        print(f"  {name} per experiment (one process, ms): "
              + ", ".join(f"{k} {v:.1f}" for k, v in stages[f'{name}_ms'].items()))
    if "mujoco" in peers:
        work = [peers["mujoco"].solver_work(int(plan["start_index"][i]), int(plan["dofs"][i]), plan["values"][i])
                for i in range(min(n, 10))]
        solver["mujoco"] = {k: float(np.mean([w[k] for w in work])) for k in work[0]}
        print(f"  mujoco physics: {solver['mujoco']['rows_per_step']:.1f} constraint rows and "
              f"{solver['mujoco']['iterations_per_step']:.1f} Newton iterations per step (first {len(work)} "
              "experiments, untimed)")
    if features is not None:
        pair = np.stack([np.zeros((128, 128, 3), np.uint8), np.full((128, 128, 3), 90, np.uint8)])
        started = time.perf_counter()
        for _ in range(3):
            features.features(pair)
        stages["features_per_pair_ms"] = (time.perf_counter() - started) / 3 * 1000.0
        print(f"  VGG16 features per image pair (fp32, CPU): {stages['features_per_pair_ms']:.0f} ms")
    # Growth check: the same pool runs 1x, 2x and 4x the experiments; resident memory should not follow.
    growth = []
    for repeat in (1, 2, 4):
        for _ in range(repeat):
            pools[1].run(starts, plan["start_index"], plan["dofs"], plan["values"], plan["permutations"])
        growth.append({"experiments_run": repeat * n, "rss_mb": rss_mb()})
    memory = {"baseline_mb": baseline_rss, "one_worker_mb": rss_one - baseline_rss, "growth": growth,
              "per_extra_worker_mb": (rss_all - rss_one) / max(1, all_threads - 1) if all_threads > 1 else None,
              "rss_after_each_round_mb": rss_after, "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}
    print(f"  memory: first worker {memory['one_worker_mb']:.0f} MB, each further worker "
          f"{memory['per_extra_worker_mb'] or 0:.0f} MB; RSS after each round "
          + ", ".join(f"{v:.0f}" for v in rss_after) + " MB; after a 1-thread pool ran "
          + ", ".join(f"{g['experiments_run']}" for g in growth) + " more experiments: "
          + ", ".join(f"{g['rss_mb']:.0f}" for g in growth) + " MB")
    Path(args.json).write_text(json.dumps({"software": software_versions(), "experiments": n, "rounds": args.rounds,
                                           "seconds": times, "cpu_seconds": cpu_times,
                                           "settle_steps": settle_steps, "scpcore_model": {
                                               "solver": model.solver, "physics_dt": model.physics_dt,
                                               "steps_per_action": model.steps_per_action,
                                               "contact_stiffness": args.contact_stiffness},
                                           "experiments_per_s": rates, "ratios": ratios, "scpcore_stage_ms": stages,
                                           "sanity_mm": sanity_figures, "solver": solver,
                                           "memory": memory, "machine": platform.platform()}, indent=1))
    print(f"  wrote {args.json}")
    for peer in peers.values():
        peer.close()
    for group in process_groups.values():
        group.close()
    for pool in pools.values():
        pool.close()
    for pool in variant_pools.values():
        pool.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
