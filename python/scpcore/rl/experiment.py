"""The SCP-guided RL experiment (`scp-bench rl`): PPO on a world-changing task with (a) every DOF, (b) the DOFs an
SCP run selects (those that did not commute in every experiment: SCP below 1 at the run's threshold), and (c) a
random subset of the same size, new for each seed (the control that separates "SCP chose the right DOFs" from
"fewer DOFs are easier"). Every (condition, seed) run is appended to runs.jsonl as it finishes; a resumed
experiment skips the finished ones and must run on the setup it started on (runs.run.ResumableRun).

Run directory:
  run.json         parameters, the setup they resolved to (version, model, torch, stable-baselines3; pinned), the
                   SCP source and the DOFs of each condition
  scp/             the SCP run that chose the DOFs (unless --scp named one)
  runs.jsonl       one line per finished run: its episodes (end step, return, success)
  rl.json, rl.csv, rl.png   written when all runs are done
"""

from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any, Callable, Iterator

import numpy as np

from .. import __version__
from ..engine.core import Model
from ..engine.starts import START_DISTRIBUTIONS
from ..errors import InvalidArgumentError
from ..runs.run import ResumableRun
from .parameters import CONDITIONS, PPO_GAMMA, PPO_STEPS_PER_ENV, SCP_CUTOFF, Episodes, RlParameters
from .report import summarise, write_outputs


def select_dofs(scp_summary: dict[str, Any]) -> list[str]:
    """Condition (b): the DOFs whose SCP is below SCP_CUTOFF in the SCP run."""
    return [d["name"] for d in scp_summary["dofs"] if d["scp"] < SCP_CUTOFF]


def random_subset(names: list[str], size: int, seed: int) -> list[str]:
    rng = np.random.default_rng([seed, 7])
    return [names[i] for i in sorted(rng.choice(len(names), size=size, replace=False))]


@dataclass(frozen=True)
class RlUnit:
    """One PPO run of the experiment (its runs.jsonl key, condition, seed and acting DOFs)."""

    key: int
    condition: str
    seed: int
    dofs: tuple[str, ...]


def rl_setup(model: Model) -> dict[str, Any]:
    """What an RL run's results depend on beyond the parameters (cluster actors must match it)."""
    import stable_baselines3
    import torch

    return {"scpcore_version": __version__, "model_fingerprint": model.fingerprint,
            "torch": torch.__version__, "stable_baselines3": stable_baselines3.__version__}


def run_unit(model: Model, parameters: "RlParameters", unit: RlUnit) -> dict[str, Any]:
    """One run as runs.jsonl stores it, in this process or on a cluster actor."""
    started = time.perf_counter()
    episodes = train(model, parameters, list(unit.dofs), unit.seed)
    return {"trial": unit.key, "condition": unit.condition, "seed": unit.seed, **asdict(episodes),
            "seconds": round(time.perf_counter() - started, 1)}


def train(model: Model, parameters: RlParameters, dofs: list[str], seed: int) -> Episodes:
    """One PPO run (stable-baselines3, its default MLP policy) on the engine's vector environment, observations
    and rewards normalised by running statistics (VecNormalize), as stable-baselines3's zoo sets PPO up for
    continuous control: the observation mixes radians, unbounded wheel angles and metres."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from ..envs.sb3 import Sb3VecEnv

    torch.set_num_threads(1)  # the engine's threads do the simulation; a tiny MLP gains nothing from more
    env = VecMonitor(Sb3VecEnv(model, parameters.envs, task=parameters.task, dofs=dofs,
                               max_steps=parameters.max_steps, seed=1_000_000 * (seed + 1),
                               num_threads=parameters.threads, sampler=START_DISTRIBUTIONS["reach"],
                               goal_range_m=tuple(parameters.goal_range_m)), info_keywords=("is_success",))
    # VecMonitor inside: the episodes recorded carry the task's own (unnormalised) returns.
    env = VecNormalize(env, gamma=PPO_GAMMA)
    episodes = Episodes()

    class Record(BaseCallback):
        def _on_step(self) -> bool:
            for info in self.locals["infos"]:
                if "episode" in info:
                    episodes.end_steps.append(int(self.num_timesteps))
                    episodes.returns.append(float(info["episode"]["r"]))
                    episodes.successes.append(bool(info["is_success"]))
            return True

    learner = PPO("MlpPolicy", env, n_steps=PPO_STEPS_PER_ENV, batch_size=256, gamma=PPO_GAMMA, seed=seed,
                  device="cpu", verbose=0)
    learner.learn(parameters.steps, callback=Record())
    env.close()
    return episodes


class RlRuns:
    """How a cluster actor computes an RL experiment's units: a unit is one (condition, seed) run (RlUnit),
    returned as runs.jsonl stores it. The actor's threads step its vector env; the results do not depend on them."""

    def __init__(self, parameters: dict[str, Any], threads: int) -> None:
        self.parameters = replace(RlParameters.from_stored(parameters), threads=threads)
        self.model = Model(self.parameters.robot, self.parameters.scene)
        self.setup = rl_setup(self.model)

    def run(self, unit: RlUnit) -> dict[str, Any]:
        return run_unit(self.model, self.parameters, unit)


class RlExperiment(ResumableRun[RlParameters]):
    LOG_NAME = "runs.jsonl"

    def __init__(self, directory: str | Path, parameters: RlParameters | None = None, *, resume: bool = False,
                 force: bool = False, progress: Callable[[str], None] | None = None, executor: Any = None) -> None:
        """progress: called with a line of news at each run's start and end. force: resume even where the setup
        (version, model, torch, stable-baselines3) differs from the experiment's start (recorded in run.json).
        executor: a scpcore.cluster.RayExecutor to run the PPO runs (and the SCP run choosing the DOFs) on a Ray
        cluster, one run per actor at a time (None: in this process)."""
        super().__init__(directory, parameters, resume=resume, force=force, executor=executor, progress=False,
                         from_stored=RlParameters.from_stored)
        self.report = progress or (lambda message: None)
        self.parameters.validate()
        self.model = Model(self.parameters.robot, self.parameters.scene)
        self.create()
        self.conditions: dict[str, Any] = self.stored("conditions") or {}

    def _choose_conditions(self) -> None:
        p = self.parameters
        if p.scp is not None:
            scp_path = Path(p.scp)
            if not scp_path.is_file():
                raise InvalidArgumentError(f"scp: no scp.json at '{scp_path}'")
        else:
            from ..sc.run import RunParameters, ScpRun

            scp_directory = self.directory / "scp"
            scp_path = scp_directory / "scp.json"
            if not scp_path.is_file():
                self.report(f"SCP run ({p.scp_trials} trials, {p.scp_features} features) for the DOF selection")
                resume = (scp_directory / "run.json").is_file()
                ScpRun(scp_directory, None if resume else RunParameters(
                    robot=p.robot, scene=p.scene, trials=p.scp_trials, features=p.scp_features,
                    threads=p.threads, control="none"),  # the selection reads the scene's SCP only
                    resume=resume, progress=False, executor=self.executor).run()
        summary = json.loads(scp_path.read_text())
        names = list(self.model.dof_names)
        if [d["name"] for d in summary["dofs"]] != names:
            raise InvalidArgumentError(f"scp: '{scp_path}' is for DOFs {[d['name'] for d in summary['dofs']]}, not "
                                       f"this robot's {names}")
        selected = select_dofs(summary)
        if not selected or len(selected) == len(names):
            raise InvalidArgumentError(f"scp: the SCP run selects {len(selected)} of {len(names)} DOFs; the "
                                       "experiment needs a proper subset")
        self.conditions = {"all": names, "scp": selected,
                           "random": {str(s): random_subset(names, len(selected), s) for s in range(p.seeds)},
                           "scp_source": str(scp_path), "scp_threshold": summary["threshold"],
                           "scp_values": {d["name"]: d["scp"] for d in summary["dofs"]}}
        self.store("conditions", self.conditions)

    def dofs_of(self, condition: str, seed: int) -> list[str]:
        chosen = self.conditions[condition]
        return chosen[str(seed)] if condition == "random" else chosen

    def _local_runs(self, todo: list[RlUnit]) -> Iterator[dict[str, Any]]:
        for unit in todo:
            self.report(f"run {unit.condition} seed {unit.seed}: {len(unit.dofs)} DOFs")
            yield run_unit(self.model, self.parameters, unit)

    def run(self) -> dict[str, Any]:
        p = self.parameters
        setup = rl_setup(self.model)
        finished = self.finished_records()
        self.pin(setup, trials_done=len(finished))
        if not self.conditions:
            self._choose_conditions()
        started = time.perf_counter()
        # Seed-major, so that an interrupted experiment holds whole (all, scp, random) triples to compare.
        todo = [RlUnit(index * 1000 + seed, condition, seed, tuple(self.dofs_of(condition, seed)))
                for seed in range(p.seeds) for index, condition in enumerate(CONDITIONS)
                if index * 1000 + seed not in finished]
        if self.executor and todo:
            self.report(f"{len(todo)} runs on {self.executor.actor_count} Ray actors")

        def keep(record: dict[str, Any]) -> None:
            finished[record["trial"]] = record
            self.report(f"finished {record['condition']} seed {record['seed']} ({record['seconds']:.0f} s)")

        self.execute(job=RlRuns, setup=setup, units=todo, local=self._local_runs, records_of=lambda record: [record],
                     keep=keep, finished=finished, total=len(CONDITIONS) * p.seeds, pending=len(todo))
        summary = summarise(p, self.conditions, list(finished.values()))
        summary["executor"] = self.executor_description(p.threads)
        summary["runtime_s_this_session"] = round(time.perf_counter() - started, 1)
        write_outputs(self.directory, summary)
        return summary
