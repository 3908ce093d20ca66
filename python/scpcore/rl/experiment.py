"""The SCP-guided RL experiment (`scp-bench rl`), pre-registered in README: SAC + HER (scpcore.rl.learner) on a
goal-conditioned task (reach_point by default) with (a) every DOF, (b) the k lowest-SCP DOFs of an SCP run on the
task's own start distribution (reach starts), (c) the k highest-SCP DOFs, (d) the k DOFs that move the gripper
fastest (scpcore.rl.selection.gripper_speeds), (e) k random DOFs, new for each seed. Each run is evaluated with the
deterministic policy on the same held-out fresh starts at every checkpoint; its AUC is the mean success over the
checkpoints. Every (condition, seed) run is appended to runs.jsonl as it finishes; a resumed experiment skips the
finished ones and must run on the setup it started on (runs.run.ResumableRun).

Run directory:
  run.json         parameters, the setup they resolved to (version, model, torch, stable-baselines3; pinned), the
                   SCP source, the gripper speeds and the DOFs of each condition
  scp/             the SCP run that ranks the DOFs (unless --scp named one)
  runs.jsonl       one line per finished run: its checkpoints' evaluation success and distance
  rl.json, rl.csv, rl.png   written when all runs are done
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Callable, Iterator

from .. import __version__
from ..engine.model import Model
from ..errors import InvalidArgumentError
from ..runs.files import software_versions
from ..runs.run import ResumableRun
from .learner import limit_jax_to_one_thread, train_and_evaluate
from .parameters import CONDITIONS, RlParameters
from .report import summarise, write_outputs
from .selection import choose_conditions, gripper_speeds


@dataclass(frozen=True)
class RlUnit:
    """One run of the experiment (its runs.jsonl key, condition, seed and acting DOFs)."""

    key: int
    condition: str
    seed: int
    dofs: tuple[str, ...]


def scp_ranking_parameters(p: RlParameters) -> Any:
    """The SCP run that ranks the DOFs: the scene's SCP on reach starts (no control), under the environments'
    drives, solver and grip-limited action scales (the table's entry for that solver), so that SCP is measured on
    the physics and the actions the learner has. (Until 0.18 the run took sequential impulse and its scales
    whatever the task's solver: v2's ranking was made so.)"""
    from ..envs.scales import action_scales_for
    from ..sc.run import RunParameters

    scales = None
    if p.action_scales == "grip":
        model = p.make_model()
        scales = dict(zip(model.dof_names, action_scales_for(model, None, "reach")))
    return RunParameters.of(model=p.model_spec, trials=p.scp_trials, features=p.scp_features, starts="reach",
                            threads=0, control="none", dof_action_scales=scales)


def rl_setup(model: Model, library: str = "sb3") -> dict[str, Any]:
    """What an RL run's results depend on beyond the parameters (cluster actors must match it): with sbx's
    learners also sbx's, jax's and flax's versions."""
    import sb3_contrib
    import stable_baselines3
    import torch

    setup = {"scpcore_version": __version__, "model_fingerprint": model.fingerprint, "torch": torch.__version__,
             "stable_baselines3": stable_baselines3.__version__, "sb3_contrib": sb3_contrib.__version__}
    if library == "sbx":
        limit_jax_to_one_thread()  # before jax's first import
        import flax
        import jax
        import sbx

        setup.update(sbx=sbx.__version__, jax=jax.__version__, flax=flax.__version__)
    return setup


def run_unit(model: Model, parameters: RlParameters, unit: RlUnit, tensorboard: Path | None = None) -> dict[str, Any]:
    """One run as runs.jsonl stores it, in this process or on a cluster actor; tensorboard: the folder for its
    TensorBoard events (None on cluster actors, whose files would stay on their machines)."""
    logged = (tensorboard, f"{unit.condition}_seed{unit.seed}") if tensorboard is not None else None
    record = train_and_evaluate(model, parameters, list(unit.dofs), unit.seed, tensorboard=logged)
    return {"trial": unit.key, "condition": unit.condition, "seed": unit.seed, "dofs": list(unit.dofs), **record}


class RlRuns:
    """How a cluster actor computes an RL experiment's units: a unit is one (condition, seed) run (RlUnit),
    returned as runs.jsonl stores it. The actor's threads step its envs; the results do not depend on them."""

    def __init__(self, parameters: dict[str, Any], threads: int) -> None:
        self.parameters = replace(RlParameters.from_stored(parameters), threads=max(1, threads))
        self.model = self.parameters.make_model()
        self.setup = rl_setup(self.model, self.parameters.library)

    def run(self, unit: RlUnit) -> dict[str, Any]:
        return run_unit(self.model, self.parameters, unit)


class RlExperiment(ResumableRun[RlParameters]):
    LOG_NAME = "runs.jsonl"

    def __init__(self, directory: str | Path, parameters: RlParameters | None = None, *, resume: bool = False,
                 force: bool = False, progress: Callable[[str], None] | None = None, executor: Any = None) -> None:
        """progress: called with a line of news at each run's start and end. force: resume even where the setup
        (version, model, torch, stable-baselines3) differs from the experiment's start (recorded in run.json).
        executor: a scpcore.cluster.RayExecutor to run the runs (and the SCP run ranking the DOFs) on a Ray
        cluster, one run per actor at a time (None: in this process)."""
        super().__init__(directory, parameters, resume=resume, force=force, executor=executor, progress=False,
                         from_stored=RlParameters.from_stored)
        self.report = progress or (lambda message: None)
        self.model = self.parameters.make_model()
        self.parameters.validate(len(self.model.dof_names))
        if self.parameters.scp is not None:
            self._given_scp(Path(self.parameters.scp))  # refused before anything is written
        self.create()
        self.conditions: dict[str, Any] = self.stored("conditions") or {}

    def _scp_values(self) -> tuple[str, dict[str, float], float]:
        p = self.parameters
        if p.scp is not None:
            scp_path = Path(p.scp)
            return str(scp_path), *self._given_scp(scp_path)
        else:
            from ..sc.run import ScpRun

            scp_directory = self.directory / "scp"
            scp_path = scp_directory / "scp.json"
            if not scp_path.is_file():
                self.report(f"SCP run ({p.scp_trials} trials, {p.scp_features} features, reach starts) to rank "
                            "the DOFs")
                resume = (scp_directory / "run.json").is_file()
                ScpRun(scp_directory, None if resume else scp_ranking_parameters(p),
                       resume=resume, progress=False, executor=self.executor).run()
        return str(scp_path), *self._given_scp(scp_path)

    def _given_scp(self, scp_path: Path) -> tuple[dict[str, float], float]:
        """The SCP per DOF and the threshold of an scp.json, checked against this robot's DOFs."""
        if not scp_path.is_file():
            raise InvalidArgumentError(f"scp (--scp): no scp.json at '{scp_path}'")
        try:
            summary = json.loads(scp_path.read_text())
            dofs, threshold = summary["dofs"], float(summary["threshold"])
        except (ValueError, KeyError, TypeError):
            raise InvalidArgumentError(f"scp (--scp): '{scp_path}' is not an scp.json of scp-bench run") from None
        names = list(self.model.dof_names)
        if [d["name"] for d in dofs] != names:
            raise InvalidArgumentError(f"scp (--scp): '{scp_path}' is for DOFs {[d['name'] for d in dofs]}, not "
                                       f"this robot's {names}")
        return {d["name"]: float(d["scp"]) for d in dofs}, threshold

    def _choose_conditions(self) -> None:
        p = self.parameters
        source, scp_values, threshold = self._scp_values()
        self.report(f"gripper speeds per DOF over {p.kinematic_starts} reach_point starts")
        speeds = gripper_speeds(self.model, p.kinematic_starts, p.eval_seed + 10_000_000, threads=p.threads)
        names = list(self.model.dof_names)
        self.conditions = {**choose_conditions(names, scp_values, speeds, p.k, p.seeds), "scp_source": source,
                           "scp_threshold": threshold, "scp_values": scp_values, "gripper_speeds_m_s": speeds}
        self.store("conditions", self.conditions)

    def dofs_of(self, condition: str, seed: int) -> list[str]:
        chosen = self.conditions[condition]
        return chosen[str(seed)] if condition == "random" else chosen

    def _local_runs(self, todo: list[RlUnit]) -> Iterator[dict[str, Any]]:
        for unit in todo:
            self.report(f"run {unit.condition} seed {unit.seed}: {', '.join(unit.dofs)}")
            yield run_unit(self.model, self.parameters, unit, tensorboard=self.directory / "tensorboard")

    def _run(self) -> dict[str, Any]:
        p = self.parameters
        setup = rl_setup(self.model, p.library)
        finished = self.finished_records()
        self.pin(setup, trials_done=len(finished), model_options=self.model.options)
        if not self.conditions:
            self._choose_conditions()
        started = time.perf_counter()
        # Seed-major, so that an interrupted experiment holds whole sets of conditions to compare by seed.
        units = [RlUnit(index * 1000 + seed, condition, seed, tuple(self.dofs_of(condition, seed)))
                 for seed in range(p.seeds) for index, condition in enumerate(CONDITIONS)]

        def keep(record: dict[str, Any]) -> None:
            finished[record["trial"]] = record
            self.report(f"finished {record['condition']} seed {record['seed']}: AUC {record['auc']:.2f}, final "
                        f"success {record['eval_success'][-1]:.2f} ({record['seconds']:.0f} s)")

        def run_units(batch: list[RlUnit]) -> None:
            todo = [unit for unit in batch if unit.key not in finished]
            if self.executor and todo:
                self.report(f"{len(todo)} runs on {self.executor.actor_count} Ray actors")
            self.execute(job=RlRuns, setup=setup, units=todo, local=self._local_runs,
                         records_of=lambda record: [record], keep=keep, finished=finished,
                         total=len(CONDITIONS) * p.seeds, pending=len(todo))

        if p.gate_first:
            # The gate first: condition all for every seed; the other conditions only if it passes, so that a
            # task the learner cannot learn spends no budget on contrasts that would not be read.
            run_units([unit for unit in units if unit.condition == "all"])
            gate = summarise(p, self.conditions, list(finished.values()))["gate"]
            if gate["passed"]:
                run_units(units)
            else:
                self.report(f"gate failed: condition all's final success {gate['final_success']:.2f} < "
                            f"{p.gate_success}; the other conditions are not run")
        else:
            run_units(units)
        summary = summarise(p, self.conditions, list(finished.values()))
        summary["executor"] = self.executor_description(p.threads)
        summary["model_options"] = self.model.options
        summary["software"] = software_versions(setup)
        summary["runtime_s_this_session"] = round(time.perf_counter() - started, 1)
        write_outputs(self.directory, summary)
        return summary
