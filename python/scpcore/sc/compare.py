"""scp-bench compare: SCP runs over several robot / scene / scene-seed combinations, and how far their
conclusions agree: the per-DOF SCP of every run, and Kendall's tau-b between the SCP rankings of every two runs
that share DOFs (the same robot in two scenes, or with the objects moved)."""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from ..errors import InvalidArgumentError
from ..stats import bootstrap_tau_independent
from .experiment import ExperimentRecord
from .analysis import commute_matrix
from .run import RunParameters, ScpRun, build_model

MIN_SHARED_DOFS = 3  # fewer shared DOFs make a rank correlation meaningless
TAU_RESAMPLES = 2000


@dataclass(frozen=True)
class Combination:
    robot: str
    scene: str
    scene_seed: int = 0

    @classmethod
    def parse(cls, text: str) -> Combination:
        """'robot:scene' or 'robot:scene:scene_seed'; robot and scene are bundled names or file paths."""
        parts = text.split(":")
        if len(parts) not in (2, 3) or not all(parts[:2]):
            raise InvalidArgumentError(f"run '{text}': expected ROBOT:SCENE or ROBOT:SCENE:SCENE_SEED")
        seed = 0
        if len(parts) == 3:
            try:
                seed = int(parts[2])
            except ValueError:
                raise InvalidArgumentError(f"run '{text}': scene seed '{parts[2]}' is not an integer") from None
        return cls(parts[0], parts[1], seed)

    @property
    def label(self) -> str:
        name = f"{Path(self.robot).stem}/{Path(self.scene).stem}"
        return f"{name}#{self.scene_seed}" if self.scene_seed else name

    @property
    def directory_name(self) -> str:
        return self.label.replace("/", "_").replace("#", "_scene")


DEFAULT_COMBINATIONS = (Combination("fetch", "apartment"), Combination("fetch", "office"),
                        Combination("jackrabbot", "apartment"), Combination("jackrabbot", "office"))


@dataclass
class RunScp:
    label: str
    directory: str
    dofs: list[str]
    scp: list[float]          # at the run's threshold
    threshold: float
    weights: str              # which VGG16 weights (or none) the distances used
    commutes: list[list[bool]] = field(default_factory=list, repr=False)  # (trials, dofs) at the threshold


@dataclass
class RankAgreement:
    first: str
    second: str
    shared_dofs: list[str]
    tau: float | None         # None: fewer than MIN_SHARED_DOFS shared DOFs
    ci95: list[float | None] = field(default_factory=lambda: [None, None])  # bootstrap over each run's trials


@dataclass
class Comparison:
    runs: list[RunScp]
    agreements: list[RankAgreement]

    def to_json(self) -> dict:
        runs = [{k: v for k, v in asdict(r).items() if k != "commutes"} for r in self.runs]
        return {"runs": runs, "agreements": [asdict(a) for a in self.agreements]}


def rank_agreements(runs: Sequence[RunScp]) -> list[RankAgreement]:
    agreements = []
    for i, first in enumerate(runs):
        for second in runs[i + 1:]:
            shared = [d for d in first.dofs if d in second.dofs]
            tau, interval = None, [None, None]
            if len(shared) >= MIN_SHARED_DOFS:
                a = np.array(first.commutes, dtype=float)[:, [first.dofs.index(d) for d in shared]]
                b = np.array(second.commutes, dtype=float)[:, [second.dofs.index(d) for d in shared]]
                value, (low, high), _ = bootstrap_tau_independent(a, b, resamples=TAU_RESAMPLES, seed=0)
                if not math.isnan(value):
                    tau = value
                    interval = [None if math.isnan(low) else low, None if math.isnan(high) else high]
            agreements.append(RankAgreement(first.label, second.label, shared, tau, interval))
    return agreements


def summary_commutes(summary: dict[str, Any]) -> np.ndarray:
    """(trials, dofs) booleans of a finished run's scp.json: did each trial's experiment on each DOF commute at
    the run's threshold. A run missing experiments (unfinished) is refused."""
    dofs = len(summary["dofs"])
    by_trial: dict[int, list[ExperimentRecord]] = {}
    for experiment in summary["experiments"]:
        by_trial.setdefault(experiment["trial"], []).append(ExperimentRecord.from_json(experiment))
    if any(len(records) != dofs for records in by_trial.values()):
        raise InvalidArgumentError("scp.json: a trial is missing experiments (is the run finished?)")
    return commute_matrix(by_trial, dofs, summary["threshold"])


def _check_stored_parameters(directory: Path, parameters: RunParameters) -> None:
    """Refuses a directory that holds a run with other parameters (none: nothing to check)."""
    run_file = directory / "run.json"
    if not run_file.exists():
        return
    stored = asdict(RunParameters.from_stored(json.loads(run_file.read_text())["parameters"]))
    wanted = asdict(parameters)
    differing = sorted(k for k in wanted if stored[k] != wanted[k])
    differing += sorted(f"model.{k}" for k in wanted["model"] if stored["model"][k] != wanted["model"][k])
    differing = [k for k in differing if k != "model"]
    if differing:
        raise InvalidArgumentError(f"'{directory}' holds a run with other parameters ({', '.join(differing)}); "
                                   "choose another --out")


def _run_one(label: str, directory: Path, parameters: RunParameters, progress: bool, executor: Any) -> RunScp:
    """Runs (or resumes, or reuses when finished) the run in directory; refuses one with other parameters."""
    if (directory / "run.json").exists():
        _check_stored_parameters(directory, parameters)
        if not (directory / "scp.json").exists():
            ScpRun(directory, resume=True, progress=progress, executor=executor).run()
    else:
        ScpRun(directory, parameters, progress=progress, executor=executor).run()
    summary = json.loads((directory / "scp.json").read_text())
    dofs = [d["name"] for d in summary["dofs"]]
    commutes = summary_commutes(summary)
    return RunScp(label=label, directory=str(directory), dofs=dofs, scp=[d["scp"] for d in summary["dofs"]],
                  threshold=summary["threshold"], weights=summary["weights"]["kind"], commutes=commutes.tolist())


def compare(directory: str | Path, combinations: Sequence[Combination], base: RunParameters,
            progress: bool = True, executor: Any = None) -> Comparison:
    """One run per combination in directory/<robot>_<scene>[_sceneN], each with base's other parameters; with
    executor (scpcore.cluster.RayExecutor), each run's trials are spread over the cluster's actors in turn."""
    if len(combinations) < 2:
        raise InvalidArgumentError("compare needs at least two runs")
    labels = [c.label for c in combinations]
    if len(set(labels)) != len(labels):
        raise InvalidArgumentError(f"a run is listed twice: {labels}")
    directory = Path(directory)
    planned = []
    for combination in combinations:  # every run's parameters, robot and scene checked before the first runs
        parameters = base.changed(robot=combination.robot, scene=combination.scene,
                                  scene_seed=combination.scene_seed)
        parameters.validate()
        build_model(parameters)
        run_directory = directory / combination.directory_name
        _check_stored_parameters(run_directory, parameters)
        planned.append((combination.label, run_directory, parameters))
    runs = [_run_one(label, run_directory, parameters, progress, executor)
            for label, run_directory, parameters in planned]
    return Comparison(runs, rank_agreements(runs))
