"""SHA-256 of what a fixed SCP run, a fixed object-discovery run and a fixed environment rollout produce, so that a
change meant to leave results alone (a refactor) can show it did: run it before and after and compare the lines.

    python scripts/output_hashes.py [--out scp_runs/output_hashes]

The JSON outputs are hashed without their software versions (the version and platform strings, which a release
changes) and without wall-clock timings; every other byte counts. --without drops more keys wherever they occur,
so that outputs can be compared with a release from before those keys existed: against 0.11,
`--drives urdf --without state_digests,drives` (the end-state digests of 0.12 and the drive profile of 0.13).
--drives runs all three under a drive profile (default: the model's default); --solver runs the SCP run and the
environment rollout under a solver (the discovery run, which has no solver option, is left out then)."""

from __future__ import annotations

import argparse
import hashlib
import json
import shutil
import sys
from pathlib import Path
from typing import Any

import numpy as np
import scpcore
from scpcore.sc.run import RunParameters, ScpRun

VOLATILE = {"software", "scpcore_version", "runtime_s", "seconds", "elapsed_s"}


def without_volatile(data: Any) -> Any:
    if isinstance(data, dict):
        return {k: without_volatile(v) for k, v in data.items() if k not in VOLATILE}
    if isinstance(data, list):
        return [without_volatile(v) for v in data]
    return data


def json_hash(path: Path) -> str:
    return hashlib.sha256(json.dumps(without_volatile(json.loads(path.read_text())), sort_keys=True).encode()).hexdigest()


def lines_hash(path: Path) -> str:
    digest = hashlib.sha256()
    for line in path.read_text().splitlines():
        digest.update(json.dumps(without_volatile(json.loads(line)), sort_keys=True).encode())
    return digest.hexdigest()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default="scp_runs/output_hashes")
    parser.add_argument("--without", default="", help="comma-separated keys to leave out of the JSON hashes")
    parser.add_argument("--drives", default=None, help="the drive profile of all three (default: the model's)")
    parser.add_argument("--solver", default=None, help="the solver of the SCP run and the rollout (default: the "
                                                       "model's; the discovery run is then left out)")
    args = parser.parse_args()
    VOLATILE.update(key for key in args.without.split(",") if key)
    drives = {"drives": args.drives} if args.drives else {}
    solver = {"solver": args.solver} if args.solver else {}
    out = Path(args.out)
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)

    scp = out / "scp"
    ScpRun(scp, RunParameters.of(features="pixel", trials=4, length=4, seed=5, control="empty", threads=2, **drives,
                                 **solver), progress=False).run()
    print(f"scp.json           {json_hash(scp / 'scp.json')}")
    print(f"experiments.jsonl  {lines_hash(scp / 'experiments.jsonl')}")

    if not solver:
        from scpcore.objects import DiscoveryParameters, DiscoveryRun

        objects = out / "objects"
        DiscoveryRun(objects, DiscoveryParameters.of(trials=4, seed=5, threads=2, **drives), progress=False).run()
        print(f"objects.json       {json_hash(objects / 'objects.json')}")
        print(f"trials.jsonl       {lines_hash(objects / 'trials.jsonl')}")

    from scpcore.envs.batch import EnvBatch

    model = scpcore.Model("fetch", "apartment", **drives, **solver)
    pool = EnvBatch(model, 4, num_threads=2)
    observations, _ = pool.reset([11, 12, 13, 14])
    digest = hashlib.sha256(observations.tobytes())
    rng = np.random.default_rng(3)
    for _ in range(20):
        step = pool.step(rng.uniform(-1, 1, (4, pool.action_size)))
        for array in (step.observations, step.rewards, step.terminated, step.truncated, step.success):
            digest.update(np.ascontiguousarray(array).tobytes())
    print(f"env rollout        {digest.hexdigest()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
