"""Object discovery: which of the objects a robot can reach it can move, from SC-experiments read through its
own sensors, scored against the scene's truth. `discover` runs it in memory (a notebook); `DiscoveryRun` runs it
into a directory that a kill does not lose and `--resume` continues.

Run directory:
  run.json       parameters and the setup they resolved to (a resume on another setup is refused unless forced)
  trials.jsonl   one line per finished trial: each experiment's evidence (both readings) and scoring data
  objects.json, objects.csv, objects.png   written when all trials are done
"""

from __future__ import annotations

import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Callable, Iterator, Sequence

from .. import __version__
from ..engine.model import Model
from ..engine.model_spec import MODEL_PRESETS, ModelSpec, split_model_settings
from ..engine.options import SamplerOptions
from ..engine.pool import DEFAULT_SETTLE_S
from ..engine.starts import sampler_options
from ..errors import InvalidArgumentError
from ..runs.files import progress_bar, software_versions
from ..runs.run import ResumableRun, with_drives_of_before
from .distractors import distractor_scene
from .report import start_views, write_outputs
from .result import Discovery, summarise
from .rollouts import DiscoveryRollouts, Sensing, SimulatedTrials, TrialRecord, arm_dofs

DEFAULT_TRIALS = 300
BATCH_TRIALS = 4  # trials per engine call: enough experiments to keep the worker threads busy


def choose_dofs(model: Model, names: Sequence[str] | None) -> list[int]:
    """The named DOFs, or the arm's (those that move the gripper and not the camera)."""
    if names is None:
        dofs = arm_dofs(model)
        if not dofs:
            raise InvalidArgumentError("dofs: the robot has no DOF that moves its gripper without moving its camera; "
                                       f"name the DOFs to use (one of {', '.join(model.dof_names)})")
        return dofs
    if isinstance(names, str) or not names:
        raise InvalidArgumentError("dofs: expected a non-empty list of DOF names")
    chosen = []
    for name in names:
        if name not in model.dof_names:
            raise InvalidArgumentError(f"dofs: unknown DOF '{name}'; the robot's DOFs are {', '.join(model.dof_names)}")
        chosen.append(model.dof_names.index(name))
    return chosen


def check_scene(model: Model) -> None:
    """Movable and immovable scores need both kinds in the scene."""
    if model.object_count == 0:
        raise InvalidArgumentError(f"scene: '{model.scene_path}' has no movable objects (category 'object'); "
                                   "object discovery needs some to score 'movable'")


def _rollouts(model: Model, dofs: list[int], *, length: int, sampler: SamplerOptions, settle_s: float,
              threads: int, backend: str, scoring: bool, sensing: Sensing) -> DiscoveryRollouts:
    if not (isinstance(length, int) and length >= 2):
        raise InvalidArgumentError(f"length: expected an integer >= 2 (a permutation needs two actions), got {length!r}")
    if not (isinstance(settle_s, (int, float)) and 0 <= settle_s <= 60):
        raise InvalidArgumentError(f"settle_s: expected seconds in [0, 60], got {settle_s!r}")
    return DiscoveryRollouts(model, dofs=dofs, length=length, sampler=sampler,
                             settle_steps=int(round(settle_s / model.physics_dt)), num_threads=threads,
                             backend=backend, scoring=scoring, sensing=sensing)


def trial_batches(todo: list[int]) -> list[list[int]]:
    """The trials in engine calls of BATCH_TRIALS (on a cluster, one work unit each)."""
    return [todo[first:first + BATCH_TRIALS] for first in range(0, len(todo), BATCH_TRIALS)]


def discovery_setup(model: Model, rollouts: DiscoveryRollouts) -> dict[str, Any]:
    """What a discovery run's results depend on beyond its parameters (pinned in run.json; cluster actors must
    match it)."""
    return {"scpcore_version": __version__, "model_fingerprint": model.fingerprint,
            "gl_backend": rollouts.renderer.backend, "gl_renderer": rollouts.renderer.gl_renderer}


def discovery_rollouts(p: "DiscoveryParameters", model: Model, threads: int) -> DiscoveryRollouts:
    sampler = sampler_options(p.starts, start_attempts=p.start_attempts, joint_limit_margin_s=p.joint_limit_margin_s)
    return _rollouts(model, choose_dofs(model, p.dofs), length=p.length, sampler=sampler, settle_s=p.settle_s,
                     threads=threads, backend=p.backend, scoring=True,
                     sensing=Sensing(p.self_model_gain_error, p.rgb_only))


def simulations(rollouts: DiscoveryRollouts, seed: int, batches: Sequence[Sequence[int]]) -> Iterator[SimulatedTrials]:
    """Each batch of trials (trial_batches) simulated; the engine simulates the next batch (worker threads, GIL
    released) while the caller reads the images of the last."""
    if not batches:
        return
    with ThreadPoolExecutor(1) as engine:
        pending = engine.submit(rollouts.simulate, seed, list(batches[0]))
        for position in range(len(batches)):
            simulated = pending.result()
            if position + 1 < len(batches):
                pending = engine.submit(rollouts.simulate, seed, list(batches[position + 1]))
            yield simulated


def simulated_batches(rollouts: DiscoveryRollouts, seed: int,
                      batches: Sequence[Sequence[int]]) -> Iterator[list[TrialRecord]]:
    """The records of each batch of trials, read under the rollouts' sensing."""
    for simulated in simulations(rollouts, seed, batches):
        yield list(rollouts.read(simulated))


def _check_trials(trials: Any) -> None:
    if not isinstance(trials, int) or isinstance(trials, bool) or trials < 1:
        raise InvalidArgumentError(f"trials: expected an integer >= 1, got {trials!r}")


def discover(model: Model, *, trials: int = DEFAULT_TRIALS, dofs: Sequence[str] | None = None, seed: int = 0,
             length: int = 10, starts: str = "reach", threads: int = 0, backend: str = "auto",
             settle_s: float = DEFAULT_SETTLE_S, scoring: bool = True, progress: bool = False,
             self_model_gain_error: float = 0.0, rgb_only: bool = False) -> Discovery:
    """Runs `trials` SC-experiment trials (one start state each, one experiment per DOF from it) and classifies
    every segment seen. scoring=False withholds the contacts and poses from the run entirely (they are then
    neither computed nor returned); the predictions are the same either way. self_model_gain_error: the robot's
    belief of how far a velocity command moves a joint is off by this fraction (condition F1); the simulation is
    the same, only the readings' commanded travel changes. rgb_only: the readings see colours alone, without
    segment ids or a self-mask (condition F3; changed regions are attributed to bodies by the scorer, so it needs
    scoring)."""
    _check_trials(trials)
    check_scene(model)
    chosen = choose_dofs(model, dofs)
    rollouts = _rollouts(model, chosen, length=length, sampler=sampler_options(starts), settle_s=settle_s,
                         threads=threads,
                         backend=backend, scoring=scoring, sensing=Sensing(self_model_gain_error, rgb_only))
    records: list[TrialRecord] = []
    bar = progress_bar(trials, 0) if progress else None
    try:
        for batch in simulated_batches(rollouts, seed, trial_batches(list(range(trials)))):
            records.extend(batch)
            if bar:
                bar.update(len(batch))
    finally:
        rollouts.close()
        if bar:
            bar.close()
    return summarise(model, records, scoring)


@dataclass
class DiscoveryParameters:
    """Every setting of an object-discovery run (`scp-bench objects`): the model (robot, scene, camera, drives),
    the trials, sequence length and DOFs, the starts, and the conditions F1-F3; recorded with the run."""

    # The model: robot, scene, camera and physics (every option of engine.model_spec); its preset drives with the
    # robot file's own drives. Its DOFs stay every DOF: discovery chooses among them (dofs below).
    model: ModelSpec = MODEL_PRESETS["discovery"]
    trials: int = DEFAULT_TRIALS
    length: int = 10
    seed: int = 0
    dofs: list[str] | None = None  # None: the arm's DOFs
    starts: str = "reach"
    threads: int = 0
    backend: str = "auto"
    settle_s: float = DEFAULT_SETTLE_S
    self_model_gain_error: float = 0.0  # condition F1 (discover's argument of that name)
    rgb_only: bool = False  # condition F3
    distractors: bool = False  # condition F2: the scene's variant with scheduled distractors (objects.distractors)
    start_attempts: int | None = None  # the sampler's max_attempts (None: the start distribution's)
    joint_limit_margin_s: float | None = None  # the sampler's joint-limit margin (None: the distribution's)

    @classmethod
    def of(cls, **settings: Any) -> "DiscoveryParameters":
        """Parameters from flat settings: the run's own by name (dofs among them: the DOFs discovery acts on), and
        any other model option (robot="jackrabbot", drives="paper", ...) applied to the discovery preset (or to
        model=, where given)."""
        spec, rest = split_model_settings(settings, MODEL_PRESETS["discovery"], leave_out=("dofs",))
        return cls(model=spec, **rest)

    @classmethod
    def from_stored(cls, stored: dict[str, Any]) -> "DiscoveryParameters":
        """A run's parameters as run.json keeps them: the model nested (0.21 on), or its options among the others
        (before), where runs from before the drive profiles (0.13) drove "urdf"."""
        return cls.of(**(stored if "model" in stored else with_drives_of_before(stored)))

    def build_model(self) -> Model:
        """The model the discovery runs in (the distractor scene when distractors is set)."""
        if not isinstance(self.distractors, bool):
            raise InvalidArgumentError(f"distractors: expected True or False, got {self.distractors!r}")
        spec = self.model.replace(scene=distractor_scene(self.model.scene)) if self.distractors else self.model
        return Model(spec=spec)


class DiscoveryTrials:
    """How a cluster actor computes a discovery run's units: a unit is a batch of trial numbers (one engine call),
    returned as the trial records trials.jsonl stores."""

    def __init__(self, parameters: dict[str, Any], threads: int) -> None:
        self.parameters = DiscoveryParameters.from_stored(parameters)
        self.model = self.parameters.build_model()
        self.rollouts = discovery_rollouts(self.parameters, self.model, threads)
        self.setup = discovery_setup(self.model, self.rollouts)

    def run(self, trials: tuple[int, ...]) -> list[dict[str, Any]]:
        return [r.to_json() for r in self.rollouts.run_trials(self.parameters.seed, list(trials))]


class DiscoveryRun(ResumableRun[DiscoveryParameters]):
    LOG_NAME = "trials.jsonl"

    def __init__(self, directory: str | Path, parameters: DiscoveryParameters | None = None, *,
                 resume: bool = False, force: bool = False, progress: bool = True,
                 on_trial: Callable[[int], None] | None = None, executor: Any = None) -> None:
        """Checks everything (parameters, robot, scene, DOFs) before writing anything. executor: a
        scpcore.cluster.RayExecutor to run the trials on a Ray cluster (None: in this process)."""
        super().__init__(directory, parameters, resume=resume, force=force, executor=executor, progress=progress,
                         from_stored=DiscoveryParameters.from_stored)
        self.on_trial = on_trial
        p = self.parameters
        _check_trials(p.trials)
        self.model = p.build_model()
        check_scene(self.model)
        self.dofs = choose_dofs(self.model, p.dofs)
        # On a cluster the actors simulate; this process's rollouts only draw the report's start views.
        self.rollouts = discovery_rollouts(p, self.model, 1 if executor else p.threads)
        self.create()

    def _run(self) -> tuple[Discovery, dict[str, Any]]:
        p = self.parameters
        rollouts = self.rollouts
        try:
            setup = discovery_setup(self.model, rollouts)
            finished = {t: TrialRecord.from_json(d) for t, d in self.finished_records().items()}
            self.pin(setup, trials_done=len(finished), model_options=self.model.options)
            todo = [t for t in range(p.trials) if t not in finished]
            started = time.perf_counter()

            def keep(data: dict[str, Any]) -> None:
                record = TrialRecord.from_json(data)
                finished[record.trial] = record
                if self.on_trial:
                    self.on_trial(record.trial)

            def local(batches: list[tuple[int, ...]]) -> Iterator[list[dict[str, Any]]]:
                for records in simulated_batches(rollouts, p.seed, batches):
                    yield [r.to_json() for r in records]

            self.execute(job=DiscoveryTrials, setup=setup, units=[tuple(b) for b in trial_batches(todo)],
                         local=local, records_of=lambda records: records, keep=keep, finished=finished,
                         total=p.trials, pending=len(todo))
            elapsed = time.perf_counter() - started
            discovery = summarise(self.model, [finished[t] for t in sorted(finished)], scoring=True)
            views = start_views(rollouts, p.seed, list(range(min(4, p.trials))))
            summary = write_outputs(self.directory, discovery, views, {
                "parameters": asdict(p), "model_options": self.model.options, "software": software_versions(
                    {"gl_backend": rollouts.renderer.backend, "gl_renderer": rollouts.renderer.gl_renderer}),
                "resolved": setup, "dofs": [self.model.dof_names[d] for d in self.dofs],
                "runtime": {"trials_run_now": len(todo), "seconds": round(elapsed, 2),
                            "executor": self.executor_description(rollouts.pool.num_threads)}})
        finally:
            rollouts.close()
        return discovery, summary
