"""What a cluster actor builds for one kind of run, and how it computes one work unit: the same functions the
run uses in a single process, on the actor's own model, engine threads, GL contexts and network."""

from __future__ import annotations

from typing import Any


class ScpTrials:
    """An SCP run's trials: a unit is one trial (every DOF's SC-experiment from one start state, with distances),
    returned as experiments.jsonl stores it."""

    def __init__(self, parameters: dict[str, Any], threads: int) -> None:
        from ..scp import RunParameters, build_distance, build_model, build_runner, resolved_setup

        self.parameters = RunParameters(**parameters)
        self.model = build_model(self.parameters)
        self.distance = build_distance(self.parameters)
        self.runner = build_runner(self.model, self.parameters, threads)
        self.setup = resolved_setup(self.model, self.distance, self.runner.renderer)

    def run(self, trial: int) -> dict[str, Any]:
        from ..scp import trial_record

        return trial_record(trial, self.runner.run_trial(self.parameters.seed, trial), self.distance)

    def close(self) -> None:
        self.runner.close()


JOBS = {"scp": ScpTrials}
