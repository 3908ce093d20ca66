"""SCP trials per second of one run done in this process and on a local Ray cluster (issue 14's scaling table).

    python benchmarks/cluster_bench.py [--trials 16] [--features vgg16] [--rounds 2]

Systems, each the same run (Fetch in the apartment, the given trials and features) into a fresh directory:
- local, 1 core: ScpRun in a child process held to one core (sched_setaffinity, one torch thread), the
  single-process equivalent of one actor;
- local, 1 engine thread: ScpRun in this process (the engine simulates the next trial on its thread while this
  thread computes the last one's distances, so it can keep 2 cores busy);
- local, all cores: the same with one engine thread per core;
- Ray, 1 actor and Ray, N actors (one CPU and one engine thread each) on a local cluster of all cores, the driver
  recording; an actor simulates a trial and then computes its distances.
Steady throughput counts the trials after the first (the first includes the actors' start); start is the time
from run() to the first trial recorded; per-trial overhead is 1-actor time per trial minus the local 1-core
time per trial. The cluster's own start is timed once."""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np


def timed_run(directory: Path, parameters, executor=None) -> dict[str, float]:
    from scpcore.sc.run import ScpRun

    stamps: list[float] = []
    run = ScpRun(directory, parameters, progress=False, executor=executor,
                 on_trial=lambda trial: stamps.append(time.perf_counter()))
    started = time.perf_counter()
    run.run()
    total = time.perf_counter() - started
    steady = (len(stamps) - 1) / (stamps[-1] - stamps[0])
    return {"total_s": total, "start_s": stamps[0] - started, "trials_per_s": steady}


def one_core_run(directory: Path, parameters) -> dict[str, float]:
    """timed_run in a child process held to one core, as an actor with one CPU is."""
    code = ("import json, os, sys, torch; from pathlib import Path; os.sched_setaffinity(0, {0}); "
            "torch.set_num_threads(1); sys.path.insert(0, sys.argv[1]); import cluster_bench; "
            "from scpcore.sc import RunParameters; "
            "print(json.dumps(cluster_bench.timed_run(Path(sys.argv[2]), RunParameters.of(**json.loads(sys.argv[3])))))")
    output = subprocess.run([sys.executable, "-c", code, str(Path(__file__).parent), str(directory),
                             json.dumps(asdict(parameters))], capture_output=True, text=True, check=True)
    return json.loads(output.stdout.strip().splitlines()[-1])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--trials", type=int, default=16)
    parser.add_argument("--features", default="vgg16", choices=["vgg16", "pixel"])
    parser.add_argument("--rounds", type=int, default=2)
    args = parser.parse_args()

    from scpcore.cluster import RayExecutor, connect, shutdown
    from scpcore.sc.run import RunParameters

    cores = os.cpu_count() or 1
    base = RunParameters.of(trials=args.trials, features=args.features)
    scratch = Path(tempfile.mkdtemp(prefix="scpcore_cluster_bench_"))
    started = time.perf_counter()
    cluster = connect(None, num_cpus=cores)
    cluster_start = time.perf_counter() - started
    systems = {
        "local, 1 core": (1, 0),
        "local, 1 engine thread": (1, None),
        f"local, {cores} engine threads": (cores, None),
        "Ray, 1 actor": (1, 1),
        f"Ray, {cores} actors": (1, cores),
    }
    figures: dict[str, list[dict[str, float]]] = {name: [] for name in systems}
    try:
        for round_index in range(args.rounds):
            for name, (threads, actors) in systems.items():
                directory = scratch / f"{round_index}_{len(figures[name])}_{name.replace(' ', '_').replace(',', '')}"
                parameters = replace(base, threads=threads)
                if actors == 0:
                    figures[name].append(one_core_run(directory, parameters))
                elif actors is None:
                    figures[name].append(timed_run(directory, parameters))
                else:
                    with RayExecutor(actors=actors) as executor:
                        figures[name].append(timed_run(directory, parameters, executor))
                shutil.rmtree(directory)
    finally:
        shutdown()
        shutil.rmtree(scratch, ignore_errors=True)
    print(f"SCP run, Fetch in the apartment, {args.trials} trials x 10 DOFs, {args.features} distance, "
          f"{cores} cores; local Ray cluster started in {cluster_start:.1f} s ({cluster['cpus']} CPUs); median of "
          f"{args.rounds} alternating rounds")
    local = float(np.median([f["trials_per_s"] for f in figures["local, 1 core"]]))
    for name, runs in figures.items():
        rate = float(np.median([f["trials_per_s"] for f in runs]))
        start = float(np.median([f["start_s"] for f in runs]))
        total = float(np.median([f["total_s"] for f in runs]))
        print(f"  {name:<26} {rate:6.3f} trials/s steady ({1 / rate:6.2f} s per trial, {rate / local:4.2f}x local "
              f"1 core)  first trial after {start:5.1f} s  run {total:6.1f} s")
    one_actor = float(np.median([f["trials_per_s"] for f in figures["Ray, 1 actor"]]))
    print(f"  overhead per trial, 1 actor against local 1 core: {1 / one_actor - 1 / local:+.3f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
