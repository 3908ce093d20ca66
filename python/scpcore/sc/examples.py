"""Example SC-experiments for a run's page: per DOF the first trial whose experiment commuted and the first whose
did not, replayed from their start states (the engine replays bit-exactly, so the replay shows the logged
experiment: its distance is recomputed and compared) and drawn as start view | first order | permuted order."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .experiment import ExperimentRecord, ExperimentRunner

SCALE = 2  # each 128 x 128 view drawn at twice its size


@dataclass
class Example:
    dof: str
    trial: int
    commutes: bool
    distance: float          # as logged
    replayed_distance: float  # of the replay's images (equal when the replay is exact)
    cause: str
    cause_bodies: str
    image: str               # the PNG, relative to the run directory


def chosen_records(records: Sequence[ExperimentRecord], dof_names: Sequence[str],
                   threshold: float) -> list[ExperimentRecord]:
    """Per DOF, in DOF order: the first (by trial) commuting record and the first non-commuting one, where any."""
    chosen = []
    for dof in range(len(dof_names)):
        mine = sorted((r for r in records if r.dof == dof), key=lambda r: r.trial)
        for commutes in (True, False):
            first = next((r for r in mine if (r.distance <= threshold) == commutes), None)
            if first is not None:
                chosen.append(first)
    return chosen


def replay_examples(directory: Path, runner: ExperimentRunner, distance: Any, run_seed: int,
                    records: Sequence[ExperimentRecord], threshold: float) -> list[Example]:
    """Replays the chosen records on the runner and writes examples/<dof>_<trial>.png in the run directory."""
    from PIL import Image

    folder = directory / "examples"
    folder.mkdir(exist_ok=True)
    examples = []
    for record in chosen_records(records, runner.model.dof_names, threshold):
        start = runner.start(run_seed, record.trial)
        start_view = runner.start_image(run_seed, record.trial)
        _, first, second = runner.compare(start, record.dof, np.asarray(record.sequence),
                                          np.asarray(record.permutation), trial=record.trial)
        replayed = float(distance.distances(first[None], second[None])[0])
        gap = np.full((start_view.shape[0], 4, 3), 255, dtype=np.uint8)
        strip = np.concatenate([start_view, gap, first, gap, second], axis=1)
        name = f"{record.dof_name}_trial{record.trial}.png"
        Image.fromarray(strip).resize((strip.shape[1] * SCALE, strip.shape[0] * SCALE), Image.NEAREST).save(
            folder / name)
        cause, bodies = record.explain()
        examples.append(Example(record.dof_name, record.trial, record.distance <= threshold, record.distance,
                                replayed, cause, bodies, f"examples/{name}"))
    return examples
