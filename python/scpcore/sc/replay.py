"""An SCP run as a reference (runs.reference): its verdicts recomputed from the committed records with the current
code, and a fixed sample of its SC-experiments replayed through the engine and the distance.

A replayed experiment must give the record the run logged, field for field (the end states' digests, the
contacts with their impulses, moved objects, the cause, the view change), in the scene and in the control world;
its distance must lie within the bound that the run's recorded CPU explains (DISTANCE_BOUNDS)."""

from __future__ import annotations

import json
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Sequence

from ..errors import InvalidArgumentError, ScpIOError
from ..runs.files import read_trial_log, software_versions
from ..runs.reference import (
    ReplayFindings,
    differences,
    pin_reference,
    read_reference,
    read_run_file,
    sample_units,
    verdict_differences,
)
from .analysis import analyse
from .estimate import DofEstimate
from .experiment import ExperimentRecord
from .run import RunParameters, build_distance, build_model, build_runner, read_finished_trials, run_thresholds

KIND = "scp"
KEPT_FILES = ("run.json", "calibration.json", "experiments.jsonl")
# |replayed distance - logged distance| <= bound x the run's calibration scale (the median distance between views
# of unrelated starts; the default threshold is 0.05 of it). fp32 VGG16 features are computed by kernels that the
# CPU's instruction set picks: on the CPU the run recorded (model, flags and torch's capability alike) they are
# batch- and order-invariant (measured: 0 difference), the slack covers thread-count-dependent reductions; on
# another CPU the last bits may move (measured: 0 between an AVX-512 Xeon and an AVX2 EPYC, 3.8e-6 = 6e-7 of the
# scale between two Xeons at 0.11). Either bound is far below the threshold: a commute verdict can change only for
# a distance within the bound of the threshold.
DISTANCE_BOUNDS = {"same CPU": 1e-6, "other CPU": 1e-4}
# Fields of an experiment record that the replay does not compare exactly: the distance (within its bound).
NOT_EXACT = ("distance",)
# The order a mismatch lists an experiment's differing fields in: what tells most first.
FIELD_ORDER = ("state_digests", "cause", "moved_objects", "base_moved", "robot_differs", "distance", "identical_images",
               "view_change")


def _field_rank(difference: str) -> int:
    return next((i for i, name in enumerate(FIELD_ORDER) if difference.startswith(name)), len(FIELD_ORDER))


@dataclass
class Recomputed:
    """A run's analysis recomputed from its records (analysis.analyse), at its threshold and sweep."""

    estimates: list[DofEstimate]
    analysis: dict[str, Any]
    threshold: float
    sweep: list[float]
    dof_names: list[str]
    trials: int

    def claim(self, name: str) -> dict[str, Any]:
        """The paired test of one ordering claim on the SCP (claims.paired_tests)."""
        return next(c for c in self.analysis["paired_tests"] if c["claim"] == name)

    @property
    def scp(self) -> dict[str, float]:
        return {e.name: e.scp for e in self.estimates}


def _calibration_scale(directory: Path) -> float:
    path = directory / "calibration.json"
    if not path.is_file():
        raise ScpIOError(f"'{directory}': no calibration.json (the run's distance scale)")
    return float(json.loads(path.read_text())["scale"])


def only_dofs(trials: dict[int, list[ExperimentRecord]], dofs: Sequence[str]) -> dict[int, list[ExperimentRecord]]:
    """Each trial's records of the named DOFs only, their DOF indices renumbered in that order."""
    return {t: [replace(r, dof=list(dofs).index(r.dof_name)) for r in sorted(records, key=lambda r: r.dof)
                if r.dof_name in dofs] for t, records in trials.items()}


def recompute(directory: str | Path, *, trials: int | None = None, dofs: Sequence[str] | None = None) -> Recomputed:
    """The analysis of an SCP run's logged trials with this code (trials: only the first that many, as a run
    with fewer trials would have had them; dofs: only these DOFs of the run, in this order, as a run of them alone
    would have had them: every experiment depends on the run seed, trial and DOF alone)."""
    directory = Path(directory)
    stored = read_run_file(directory)
    p = RunParameters.from_stored(stored["parameters"])
    finished, controls = read_finished_trials(directory / "experiments.jsonl", p.control)
    if trials is not None:
        finished = {t: r for t, r in finished.items() if t < trials}
        controls = {t: r for t, r in controls.items() if t < trials}
    if dofs is not None:
        logged = {r.dof_name for records in finished.values() for r in records}
        if not set(dofs) <= logged:
            raise InvalidArgumentError(f"dofs: {sorted(set(dofs) - logged)} not among the run's DOFs "
                                       f"({', '.join(sorted(logged))})")
        finished, controls = only_dofs(finished, dofs), only_dofs(controls, dofs)
    if not finished:
        raise ScpIOError(f"'{directory}': no finished trial in experiments.jsonl")
    first = finished[min(finished)]
    names = [r.dof_name for r in sorted(first, key=lambda r: r.dof)]
    threshold, sweep = run_thresholds(p, _calibration_scale(directory))
    estimates, analysis = analyse(finished, controls, names, threshold, sweep, p.control,
                                  stored.get("resolved", {}).get("control_model_fingerprint"))
    return Recomputed(estimates, analysis, threshold, sweep, names, len(finished))


def verdicts(recomputed: Recomputed) -> dict[str, Any]:
    """What a reference pins: the threshold, every analysis section without the per-experiment lists (the
    distances and control records, which the log holds)."""
    analysis = json.loads(json.dumps(recomputed.analysis))  # a copy, in JSON's types
    for row in analysis["dofs"]:
        row.pop("distances")
    if analysis["control"] is not None:
        analysis["control"].pop("experiments")
    return {"threshold": recomputed.threshold, "sweep": recomputed.sweep, "trials": recomputed.trials, **analysis}


def check_verdicts(directory: str | Path) -> Recomputed:
    """Recomputes a reference's verdicts; ReplayMismatchError naming each one that differs from the pinned."""
    directory = Path(directory)
    pinned = read_reference(directory)["verdicts"]
    recomputed = recompute(directory)
    verdict_differences(directory.name, pinned, verdicts(recomputed))
    return recomputed


def pin(directory: str | Path, description: str, provenance: dict[str, Any]) -> Path:
    """Makes a finished SCP run directory a reference (runs.reference.pin_reference)."""
    directory = Path(directory)
    return pin_reference(directory, kind=KIND, description=description, verdicts=verdicts(recompute(directory)),
                         keep=KEPT_FILES, provenance=provenance)


def _logged(directory: Path, control: str) -> tuple[dict[tuple[int, int], dict], dict[tuple[int, int], dict]]:
    """The records as experiments.jsonl holds them (not as this code would derive their causes again), by (trial,
    DOF): the scene's and the control's."""
    read_finished_trials(directory / "experiments.jsonl", control)  # the log's checks (its control, whole lines)
    scene, alone = {}, {}
    for line in read_trial_log(directory / "experiments.jsonl").values():
        scene.update({(r["trial"], r["dof"]): r for r in line["records"]})
        if line.get("control"):
            alone.update({(r["trial"], r["dof"]): r for r in line["control"]["records"]})
    return scene, alone


def distance_bound(stored_software: dict[str, Any]) -> tuple[str, float]:
    """Which bound of DISTANCE_BOUNDS applies: the run's recorded CPU and torch CPU capability against this
    machine's."""
    here = software_versions()
    same = all(stored_software.get(key) == here.get(key) for key in ("cpu", "torch_cpu_capability"))
    kind = "same CPU" if same else "other CPU"
    return kind, DISTANCE_BOUNDS[kind]


def _by_dof(logged: dict[tuple[int, int], dict]) -> dict[int, list[tuple[int, int]]]:
    """A run's logged (trial, DOF) experiments grouped by DOF: the groups a replay sample covers."""
    groups: dict[int, list[tuple[int, int]]] = {}
    for key in logged:
        groups.setdefault(key[1], []).append(key)
    return groups


def _simulate(model: Any, p: RunParameters, threads: int, experiments: Sequence[tuple[int, int]]) -> list[Any]:
    """The given (trial, DOF) experiments of a run with parameters p, simulated on the model."""
    runner = build_runner(model, p, threads)
    try:
        return runner.run_experiments(p.seed, list(experiments))
    finally:
        runner.close()


def replay(directory: str | Path, *, seed: int | None = None, fraction: float | None = None,
           minimum: int | None = None, threads: int = 0, experiments: Sequence[tuple[int, int]] | None = None
           ) -> ReplayFindings:
    """Replays a fixed sample of an SCP run's experiments (runs.reference.sample_units over (trial, DOF), grouped
    by DOF; or the experiments given) and compares each with its logged record; ReplayMismatchError names every
    experiment that differs. Returns what was checked."""
    directory = Path(directory)
    stored = read_run_file(directory)
    p = RunParameters.from_stored(stored["parameters"])
    logged, logged_control = _logged(directory, p.control)
    if experiments is None:
        groups = _by_dof(logged)
        options = {k: v for k, v in (("seed", seed), ("fraction", fraction), ("minimum", minimum)) if v is not None}
        experiments = sample_units(groups, **options)  # type: ignore[assignment]
    findings = ReplayFindings(directory.name, units_total=len(logged) + len(logged_control))
    model = build_model(p)
    findings.check_fingerprint(stored, model.fingerprint)
    bound_kind, bound = distance_bound(stored.get("software", {}))
    scale = _calibration_scale(directory)
    findings.measures.update({"compared": "every field: end-state digests, contacts, moved objects, cause, view "
                                          "change; distances within the bound",
                              "distance_bound": bound * scale, "distance_bound_rule": f"{bound:g} x calibration "
                              f"scale {scale:.6g} ({bound_kind}: {stored.get('software', {}).get('cpu', 'not recorded')})",
                              "largest_distance_difference": 0.0})
    simulated = _simulate(model, p, threads, experiments)
    distance = build_distance(p)
    for trial in simulated:
        worlds = [("scene", trial, logged)]
        if trial.control is not None:
            worlds.append(("control", trial.control, logged_control))
        for world, part, log in worlds:
            replayed = distance.distances(part.first, part.second)
            for record, d in zip(part.records, replayed):
                record.distance = float(d)
                expected = log[(record.trial, record.dof)]
                got = record.to_json()
                found = differences({k: v for k, v in expected.items() if k not in NOT_EXACT},
                                    {k: v for k, v in got.items() if k not in NOT_EXACT})
                gap = abs(got["distance"] - expected["distance"])
                findings.measures["largest_distance_difference"] = max(
                    findings.measures["largest_distance_difference"], gap)
                if not gap <= bound * scale:
                    found.append(f"distance: expected {expected['distance']!r}, got {got['distance']!r} "
                                 f"(|difference| {gap:.3g} > bound {bound * scale:.3g}, {bound_kind})")
                findings.unit(f"trial {record.trial}, DOF {record.dof_name} ({world} world)",
                              sorted(found, key=_field_rank))
    findings.raise_if_any()
    return findings


@dataclass
class ReplayedDecision:
    """One replayed experiment's distance and commute decision (at the run's own threshold), in one world."""

    trial: int
    dof: str
    world: str  # "scene" or "control"
    distance: float
    commutes: bool


def replay_sample(directory: str | Path, *, per_dof: int = 1, seed: int | None = None) -> list[tuple[int, int]]:
    """A fixed sample of an SCP run's (trial, DOF index) experiments, per_dof from each DOF (runs.reference's
    sample_units), for replaying it under other physics (replay_under)."""
    directory = Path(directory)
    stored = read_run_file(directory)
    logged, _ = _logged(directory, RunParameters.from_stored(stored["parameters"]).control)
    groups = _by_dof(logged)
    options = {"seed": seed} if seed is not None else {}
    return sample_units(groups, fraction=1e-9, minimum=per_dof * len(groups), **options)  # type: ignore[return-value]


def replay_under(directory: str | Path, experiments: Sequence[tuple[int, int]], *, threads: int = 0,
                 **model_changes: Any) -> list[ReplayedDecision]:
    """Replays the given experiments of an SCP run with its model options changed (e.g. solver, physics_dt,
    steps_per_action): each experiment's distance, with the run's own distance, and its commute decision at the
    run's own threshold, in the scene and, with a control, in the control world. Nothing is compared with the
    log: the physics differs (what a solver setting changes in what the SCP reads)."""
    directory = Path(directory)
    stored = read_run_file(directory)
    p = RunParameters.from_stored(stored["parameters"])
    p = p.changed(**model_changes)
    threshold, _ = run_thresholds(p, _calibration_scale(directory))
    simulated = _simulate(build_model(p), p, threads, experiments)
    distance = build_distance(p)
    decisions = []
    for trial in simulated:
        for world, part in [("scene", trial)] + ([("control", trial.control)] if trial.control is not None else []):
            for record, d in zip(part.records, distance.distances(part.first, part.second)):
                decisions.append(ReplayedDecision(record.trial, record.dof_name, world, float(d),
                                                  bool(float(d) <= threshold)))
    return decisions
