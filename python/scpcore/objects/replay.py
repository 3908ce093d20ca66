"""An object-discovery run as a reference (runs.reference): its classification and scores recomputed from the
committed trial records with the current code, and a fixed sample of its trials replayed through the engine.

A discovery's records hold no learned distance: every field of a replayed trial (each experiment's readings, what
the robot touched, what moved) must equal the logged one exactly."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Sequence

from ..runs.files import read_trial_log
from ..runs.reference import (
    SAMPLE_FRACTION,
    SAMPLE_MINIMUM,
    SAMPLE_SEED,
    ReplayFindings,
    differences,
    pin_reference,
    read_reference,
    read_run_file,
    sample_units,
    verdict_differences,
)
from .discover import DiscoveryParameters, discovery_rollouts
from .result import Discovery, summarise
from .rollouts import TrialRecord

KIND = "objects"
KEPT_FILES = ("run.json", "trials.jsonl")


def _records(directory: Path) -> list[TrialRecord]:
    logged = read_trial_log(directory / "trials.jsonl")
    return [TrialRecord.from_json(logged[t]) for t in sorted(logged)]


def recompute(directory: str | Path) -> Discovery:
    """The discovery's classification and scores from its logged trials, with this code."""
    directory = Path(directory)
    p = DiscoveryParameters.from_stored(read_run_file(directory)["parameters"])
    return summarise(p.build_model(), _records(directory), scoring=True)


def verdicts(discovery: Discovery) -> dict[str, Any]:
    """What a discovery reference pins: each method's scores and every object's record."""
    return json.loads(json.dumps({"trials": len(discovery.trials), "scores": discovery.scores,
                                  "objects": discovery.objects()}))


def check_verdicts(directory: str | Path) -> Discovery:
    directory = Path(directory)
    discovery = recompute(directory)
    verdict_differences(directory.name, read_reference(directory)["verdicts"], verdicts(discovery))
    return discovery


def pin(directory: str | Path, description: str, provenance: dict[str, Any]) -> Path:
    directory = Path(directory)
    return pin_reference(directory, kind=KIND, description=description, verdicts=verdicts(recompute(directory)),
                         keep=KEPT_FILES, provenance=provenance)


def replay(directory: str | Path, *, seed: int = SAMPLE_SEED, fraction: float = SAMPLE_FRACTION,
           minimum: int = SAMPLE_MINIMUM, threads: int = 0, trials: Sequence[int] | None = None) -> ReplayFindings:
    """Replays a fixed sample of a discovery's trials (at least `fraction` of its experiments and `minimum` of
    them; each trial holds one experiment per DOF) and compares each with its logged record."""
    directory = Path(directory)
    stored = read_run_file(directory)
    p = DiscoveryParameters.from_stored(stored["parameters"])
    logged = {r.trial: r.to_json() for r in _records(directory)}
    per_trial = max(1, len(next(iter(logged.values()))["experiments"]))
    if trials is None:
        # Trials are the units: a fraction of them holds that fraction of the experiments.
        trials = sample_units({"trials": list(logged)}, seed=seed, fraction=fraction,
                              minimum=math.ceil(minimum / per_trial))  # type: ignore[assignment]
    findings = ReplayFindings(directory.name, units_total=len(logged) * per_trial,
                              measures={"compared": "every field: each reading, what was touched and what moved"})
    model = p.build_model()
    findings.check_fingerprint(stored, model.fingerprint)
    rollouts = discovery_rollouts(p, model, threads)
    try:
        replayed = rollouts.run_trials(p.seed, list(trials))
    finally:
        rollouts.close()
    for record in replayed:
        expected, got = logged[record.trial], record.to_json()
        if len(expected["experiments"]) != len(got["experiments"]):
            findings.unit(f"trial {record.trial}", differences(expected, got))
            continue
        for position, (a, b) in enumerate(zip(expected["experiments"], got["experiments"])):
            findings.unit(f"trial {record.trial}, experiment {position} (DOF {a.get('dof', '?')})", differences(a, b))
        seen = differences(expected["seen"], got["seen"], "seen")
        if seen:
            findings.mismatches[f"trial {record.trial}"] = seen
    findings.raise_if_any()
    return findings
