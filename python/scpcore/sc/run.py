"""An SCP run: n trials (one sampled start state each, one SC-experiment per DOF from it), distances, and the
per-DOF estimates. Results are written as they are computed; a run can be resumed after an interruption and
gives the numbers an uninterrupted run would.

Run directory:
  run.json           parameters (a resumed run takes them from here) and the setup they resolved to (pinned:
                     a resume on another setup is refused unless forced, and then recorded)
  calibration.json   distance scale from views of unrelated start states (sets the default thresholds)
  experiments.jsonl  one line per finished trial, with every experiment's record and distance
  scp.json, scp.csv, scp.png, sweep.png   written when all trials are done
  index.html, examples/                  the run's page (tables, figures, replayed example experiments)
"""

from __future__ import annotations

import json
import math
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any, Callable, Iterator

import numpy as np

from .. import __version__
from ..distances import check_distance, make_distance
from ..engine.model import Model
from ..engine.model_spec import MODEL_PRESETS, ModelSpec, split_model_settings
from ..engine.options import SamplerOptions
from ..engine.pool import DEFAULT_SETTLE_S
from ..engine.starts import StartSamplingError, sampler_options
from ..errors import InvalidArgumentError, ScpIOError
from ..runs.files import read_trial_log, software_versions, write_json
from ..runs.run import ResumableRun, with_drives_of_before
from .analysis import Trials, analyse
from .diagnostics import result_warnings
from .estimate import DEFAULT_FRACTION, SWEEP_FRACTIONS, DofEstimate, calibrated_thresholds
from .examples import replay_examples
from .experiment import CONTROLS, ExperimentRecord, ExperimentRunner, SimulatedTrial, check_action_scale, check_control
from .page import write_scp_page
from .report import write_reports

CALIBRATION_PAIRS = 16


@dataclass
class RunParameters:
    """Every setting of an SCP run (`scp-bench run`): the model's robot, scene and physics, the trials and
    sequence length, the image distance and threshold, the starts and the controls; recorded in run.json, so that
    a run replays from its parameters alone."""

    # The model: robot, scene, camera and physics (every option of engine.model_spec, with what it accepts). An SCP
    # run reproduces the paper, so its preset drives as the paper's simulator did (MODEL_PRESETS).
    model: ModelSpec = MODEL_PRESETS["scp_run"]
    trials: int = 30
    length: int = 10
    seed: int = 0
    features: str = "vgg16"
    vgg_weights: str | None = None
    layer: str = "pool5"
    device: str = "auto"
    precision: str = "auto"
    threshold: float | None = None  # absolute; None: DEFAULT_FRACTION x calibration scale
    sweep: list[float] | None = None  # absolute; None: SWEEP_FRACTIONS x calibration scale
    backend: str = "auto"
    threads: int = 0  # engine worker threads (0: one per core); results do not depend on it
    starts: str = "furniture"  # start-state distribution: "furniture" (beside furniture, facing it) or "reach"
    settle_s: float = DEFAULT_SETTLE_S  # longest hold after a branch's last action before its image
    # Every trial also runs in a control world (experiment.CONTROLS): "empty" (the floor only), "static" (no
    # movable objects) or "none".
    control: str = "empty"
    action_scale: float = 1.0  # action values uniform in [-action_scale, action_scale]
    # Per DOF name, a further scale (an RL environment's grip-limited scales, scpcore.envs.scales); None: 1 each.
    dof_action_scales: dict[str, float] | None = None
    start_attempts: int | None = None  # the sampler's max_attempts (None: the start distribution's)
    joint_limit_margin_s: float | None = None  # the sampler's joint-limit margin (None: the distribution's)

    @classmethod
    def of(cls, **settings: Any) -> "RunParameters":
        """Parameters from flat settings: the run's own by name, and any model option (robot="jackrabbot",
        solver="direct", ...) applied to the SCP run's preset (or to model=, where given)."""
        spec, rest = split_model_settings(settings, MODEL_PRESETS["scp_run"])
        return cls(model=spec, **rest)

    def changed(self, **settings: Any) -> "RunParameters":
        """A copy with these settings changed, model options among them (as of takes them)."""
        spec, rest = split_model_settings(settings, self.model)
        return replace(self, model=spec, **rest)

    @classmethod
    def from_stored(cls, stored: dict[str, Any]) -> "RunParameters":
        """A run's parameters as run.json keeps them: the model nested (0.21 on), or its options among the others
        (before), where runs from before the drive profiles (0.13) drove "urdf"."""
        return cls.of(**(stored if "model" in stored else with_drives_of_before(stored)))

    def validate(self) -> None:
        """InvalidArgumentError, naming the parameter and what it accepts, for the first value out of range."""
        if self.trials < 1:
            raise InvalidArgumentError(f"trials must be >= 1, got {self.trials}")
        if self.length < 2:
            raise InvalidArgumentError(f"length must be >= 2 (a permutation needs two actions), got {self.length}")
        if not 0 <= self.seed < 2**63:
            raise InvalidArgumentError(f"seed must lie in [0, 2**63), got {self.seed}")
        if not isinstance(self.model, ModelSpec):
            raise InvalidArgumentError(f"model: expected a ModelSpec, got {type(self.model).__name__}")
        check_distance(self.features)
        if self.threshold is not None and not (math.isfinite(self.threshold) and self.threshold >= 0):
            raise InvalidArgumentError(f"threshold (--threshold): expected a finite number >= 0, got {self.threshold}")
        if self.sweep is not None and (len(self.sweep) < 2 or
                                       any(not (math.isfinite(t) and t >= 0) for t in self.sweep)):
            raise InvalidArgumentError(f"sweep (--sweep): expected at least two finite thresholds >= 0, got "
                                       f"{self.sweep}")
        self.sampler_options()  # checks starts, start_attempts and joint_limit_margin_s
        if not (isinstance(self.settle_s, (int, float)) and 0 <= self.settle_s <= 60):
            raise InvalidArgumentError(f"settle_s: expected seconds in [0, 60], got {self.settle_s!r}")
        check_control(self.control)
        check_action_scale(self.action_scale)

    def sampler_options(self) -> SamplerOptions:
        """The start sampler's options these parameters ask for (starts, start_attempts, joint_limit_margin_s)."""
        return sampler_options(self.starts, start_attempts=self.start_attempts,
                               joint_limit_margin_s=self.joint_limit_margin_s)


def default_run_directory(parameters: RunParameters) -> Path:
    """scp_runs/ROBOT_SCENE (file stems for paths), with _sceneN when the objects are moved and _reach for reach
    starts."""
    spec = parameters.model
    robot, scene = Path(spec.robot).stem, Path(spec.scene).stem
    suffix = f"_scene{spec.scene_seed}" if spec.scene_seed else ""
    suffix += "_reach" if parameters.starts == "reach" else ""
    suffix += "_position" if spec.actions == "position" else ""
    suffix += "_direct" if spec.solver == "direct" else ""
    suffix += f"_{spec.drives}" if spec.drives != MODEL_PRESETS["scp_run"].drives else ""
    return Path("scp_runs") / f"{robot}_{scene}{suffix}"


@dataclass
class RunResult:
    """A finished SCP run: its directory, each DOF's estimate (SCP and interval), the threshold, the threshold
    sweep and the summary written to scp.json."""

    directory: Path
    estimates: list[DofEstimate]
    threshold: float
    sweep: list[float]
    summary: dict[str, Any] = field(default_factory=dict)


def trial_records(data: dict[str, Any], control: str) -> tuple[list[ExperimentRecord], list[ExperimentRecord]]:
    """A logged trial's scene records and (with a control) its control records."""
    scene = [ExperimentRecord.from_json(r) for r in data["records"]]
    if CONTROLS[control] is None:
        return scene, []
    logged = data.get("control") or {}
    if logged.get("control") != control:
        raise ScpIOError(f"trial {data['trial']}: logged with control {logged.get('control', 'none')!r}, the run "
                         f"has control {control!r}")
    return scene, [ExperimentRecord.from_json(r) for r in logged["records"]]


def read_finished_trials(path: Path, control: str) -> tuple[Trials, Trials]:
    """Finished trials from experiments.jsonl (a line cut short by a kill is dropped): the scene's records and
    the control's (empty without a control), by trial."""
    scene: Trials = {}
    controls: Trials = {}
    try:
        for trial, data in read_trial_log(path).items():
            scene[trial], controls[trial] = trial_records(data, control)
    except (KeyError, TypeError) as error:
        raise ScpIOError(f"{path}: unreadable experiment record ({error})") from None
    return scene, (controls if CONTROLS[control] is not None else {})


def run_thresholds(p: RunParameters, scale: float) -> tuple[float, list[float]]:
    """The run's threshold and sweep: those given, else the calibrated defaults of its distance scale."""
    default_threshold, default_sweep = calibrated_thresholds(scale)
    threshold = p.threshold if p.threshold is not None else default_threshold
    return threshold, sorted(p.sweep) if p.sweep is not None else default_sweep


def resolved_setup(runner: ExperimentRunner, distance: Any) -> dict[str, Any]:
    """What the run's parameters resolved to on this machine: every distance of one run must come from the
    same models (the scene's and the control's), network, weights, precision, device and renderer, so run.json
    pins these."""
    described = distance.describe()
    weights = described.get("weights", {})
    renderer = runner.renderer
    return {
        "scpcore_version": __version__,
        "model_fingerprint": runner.model.fingerprint,
        "control_model_fingerprint": runner.control_model.fingerprint if runner.control_model else "none",
        "features": described["features"],
        "weights_kind": weights.get("kind", "none"),
        "weights_sha256": weights.get("sha256", f"seed {weights['seed']}" if "seed" in weights else "none"),
        "precision": described.get("precision", "none"),
        "device": described.get("device", "none"),
        "gl_backend": renderer.backend,
        "gl_renderer": renderer.gl_renderer,
    }


def drive_description(model: Model) -> dict[str, Any]:
    """What a run's drives were (docs/drives.md): the profile, the robot variant it loaded and what its numbers
    rest on."""
    return {"profile": model.drives, "robot_variant": model.robot_variant or None, "notes": model.drive_notes}


def build_model(p: RunParameters) -> Model:
    return Model(spec=p.model)


def build_distance(p: RunParameters) -> Any:
    return make_distance(p.features, weights=p.vgg_weights, device=p.device, precision=p.precision, layer=p.layer)


def build_runner(model: Model, p: RunParameters, threads: int) -> ExperimentRunner:
    return ExperimentRunner(model, length=p.length, backend=p.backend, num_threads=threads,
                            sampler=p.sampler_options(), settle_s=p.settle_s, control=p.control,
                            action_scale=p.action_scale, dof_action_scales=p.dof_action_scales)


def trial_record(trial: int, simulated: SimulatedTrial, distance: Any, control: str) -> dict[str, Any]:
    """A simulated trial (ExperimentRunner.run_trial) with its distances, as experiments.jsonl stores it: the one
    form a trial takes whether it ran in this process or on a cluster actor. The control's image pairs go
    through the network in the same call as the scene's."""
    parts = [simulated] + ([simulated.control] if simulated.control is not None else [])
    distances = distance.distances(np.concatenate([part.first for part in parts]),
                                   np.concatenate([part.second for part in parts]))
    records = [record for part in parts for record in part.records]
    for record, d in zip(records, distances):
        record.distance = float(d)
    line: dict[str, Any] = {"trial": trial, "records": [r.to_json() for r in simulated.records]}
    if simulated.control is not None:
        line["control"] = {"control": control, "records": [r.to_json() for r in simulated.control.records]}
    return line


def local_trials(runner: ExperimentRunner, distance: Any, seed: int,
                 todo: list[int]) -> Iterator[dict[str, Any]]:
    """The trials' records in order; the engine simulates the next trial (worker threads, GIL released) while
    this thread computes the distances of the last."""
    if not todo:
        return
    with ThreadPoolExecutor(1) as simulator:
        pending = simulator.submit(runner.run_trial, seed, todo[0])
        for position, trial in enumerate(todo):
            simulated = pending.result()
            if position + 1 < len(todo):
                pending = simulator.submit(runner.run_trial, seed, todo[position + 1])
            yield trial_record(trial, simulated, distance, runner.control)


class ScpTrials:
    """How a cluster actor computes an SCP run's units: a unit is one trial (every DOF's SC-experiment from one
    start state, with distances), returned as experiments.jsonl stores it; the same functions as in one process,
    on the actor's own model, engine threads, GL contexts and network."""

    def __init__(self, parameters: dict[str, Any], threads: int) -> None:
        self.parameters = RunParameters.from_stored(parameters)
        self.model = build_model(self.parameters)
        self.distance = build_distance(self.parameters)
        self.runner = build_runner(self.model, self.parameters, threads)
        self.setup = resolved_setup(self.runner, self.distance)

    def run(self, trial: int) -> dict[str, Any]:
        return trial_record(trial, self.runner.run_trial(self.parameters.seed, trial), self.distance,
                            self.runner.control)


class ScpRun(ResumableRun[RunParameters]):
    LOG_NAME = "experiments.jsonl"

    def __init__(self, directory: str | Path, parameters: RunParameters | None = None, *, resume: bool = False,
                 force: bool = False, on_trial: Callable[[int], None] | None = None, progress: bool = True,
                 executor: Any = None) -> None:
        """force: resume even where what the parameters resolve to differs from the run's start (recorded in
        run.json under "overrides"). executor: a scpcore.cluster.RayExecutor to run the trials on a Ray cluster
        (None: in this process)."""
        super().__init__(directory, parameters, resume=resume, force=force, executor=executor, progress=progress,
                         from_stored=RunParameters.from_stored)
        self.on_trial = on_trial
        self.parameters.validate()
        p = self.parameters
        # The robot, scene, DOFs and weights are checked before anything is written: a bad one leaves no run.
        self.model, self.distance = build_model(p), build_distance(p)
        self.create()

    def _run(self) -> RunResult:
        p = self.parameters
        model, distance = self.model, self.distance
        # On a cluster the actors simulate; this process's runner only draws the calibration views.
        runner = build_runner(model, p, 1 if self.executor else p.threads)
        try:
            setup = resolved_setup(runner, distance)
            finished, controls = read_finished_trials(self.log_path, p.control)
            self.pin(setup, trials_done=len(finished), model_options=model.options)
            scale, calibration = self._calibration(runner, distance)
            todo = [t for t in range(p.trials) if t not in finished]

            def keep(result: dict[str, Any]) -> None:
                trial = int(result["trial"])
                finished[trial], control_records = trial_records(result, p.control)
                if control_records:
                    controls[trial] = control_records
                if self.on_trial:
                    self.on_trial(trial)

            self.execute(job=ScpTrials, setup=setup, units=todo,
                         local=lambda units: local_trials(runner, distance, p.seed, units),
                         records_of=lambda result: [result], keep=keep, finished=finished, total=p.trials,
                         pending=len(todo))
            renderer_info = {"gl_backend": runner.renderer.backend, "gl_renderer": runner.renderer.gl_renderer}
            threshold, sweep = run_thresholds(p, scale)
            records = [r for t in sorted(finished) for r in finished[t]]
            examples = replay_examples(self.directory, runner, distance, p.seed, records, threshold)
        finally:
            runner.close()

        estimates, analysis = analyse(finished, controls, model.dof_names, threshold, sweep, p.control,
                                      setup.get("control_model_fingerprint"))
        summary = {
            "parameters": asdict(p),
            "model_options": model.options,
            "drives": drive_description(model),
            "software": software_versions(renderer_info),
            "resolved": setup,
            "executor": self.executor_description(p.threads),
            "distance": distance.describe(),
            "weights": distance.describe()["weights"],
            "calibration": {**calibration, "default_fraction": DEFAULT_FRACTION,
                            "sweep_fractions": list(SWEEP_FRACTIONS)},
            "threshold": threshold,
            "sweep": sweep,
            "seeds": {"run": p.seed, "start_state": "numpy SeedSequence([seed, trial]) -> engine sampler",
                      "sequence": "numpy default_rng([seed, trial, dof, 1])"},
            "dofs": analysis["dofs"],
            "scp_vs_contact": analysis["scp_vs_contact"],
            "paired_tests": analysis["paired_tests"],
            "sweep_stability": analysis["sweep_stability"],
            "control": analysis["control"],
            "experiments": [r.to_json() for r in records],
            "model_warnings": model.warnings,
            "warnings": result_warnings(records, estimates),
        }
        write_reports(self.directory, summary, estimates, threshold, sweep)
        write_scp_page(self.directory, summary, estimates, threshold, examples)
        return RunResult(self.directory, estimates, threshold, sweep, summary)

    def _calibration(self, runner: ExperimentRunner, distance: Any) -> tuple[float, dict[str, Any]]:
        """Median distance between camera views of unrelated start states (seeds apart from the trials')."""
        path = self.directory / "calibration.json"
        if path.is_file():
            data = json.loads(path.read_text())
            return float(data["scale"]), data
        calibration_seed = int(np.random.SeedSequence([self.parameters.seed, 2**32]).generate_state(1)[0])
        try:
            views = [runner.start_image(calibration_seed, i) for i in range(2 * CALIBRATION_PAIRS)]
        except StartSamplingError as error:  # its seeds are the calibration's, derived from the run seed
            cause = str(error).rsplit(" [", 1)[0]
            raise StartSamplingError(f"{cause} [a calibration view of run seed {self.parameters.seed}]") from None
        first, second = np.stack(views[:CALIBRATION_PAIRS]), np.stack(views[CALIBRATION_PAIRS:])
        distances = distance.distances(first, second)
        scale = float(np.median(distances))
        data = {"scale": scale, "pairs": CALIBRATION_PAIRS, "seed": calibration_seed, "distances": distances.tolist(),
                "definition": "median distance between camera views of two independently sampled start states"}
        write_json(path, data)
        return scale, data
