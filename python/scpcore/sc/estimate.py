"""SCP estimation: commuting counts per DOF, 95 % Wilson intervals, the threshold sweep and its calibration."""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from ..errors import InvalidArgumentError
from ..stats import wilson_interval
from .experiment import ExperimentRecord

# Thresholds are fractions of the calibration scale (median distance between views of unrelated start states):
# a geometric grid spanning 100x (the paper's 20 to 100 spans 5x), so that a run shows how far its ranking of
# the DOFs holds, and a default in its middle.
SWEEP_FRACTIONS = tuple(float(f) for f in np.geomspace(0.005, 0.5, 11))
DEFAULT_FRACTION = 0.05


@dataclass(frozen=True)
class DofEstimate:
    name: str
    trials: int
    commuting: int
    scp: float
    interval: tuple[float, float]
    state_scp: float
    causes: dict[str, int]  # causes among the experiments that did not sensory-commute (ExperimentRecord.cause)
    sweep: list[float]  # SCP at each sweep threshold
    contact_fraction: float = float("nan")  # experiments in which the robot touched the scene (not support)

    @property
    def main_cause(self) -> str:
        return max(self.causes.items(), key=lambda item: (item[1], item[0]))[0] if self.causes else "-"


def estimate(records: Iterable[ExperimentRecord], dof_names: Sequence[str], threshold: float,
             sweep: Sequence[float]) -> list[DofEstimate]:
    """SCP per DOF: the fraction of its experiments with distance <= threshold."""
    by_dof: dict[int, list[ExperimentRecord]] = {d: [] for d in range(len(dof_names))}
    for record in records:
        by_dof[record.dof].append(record)
    estimates = []
    for dof, name in enumerate(dof_names):
        group = by_dof[dof]
        distances = np.array([r.distance for r in group], dtype=np.float64)
        if np.isnan(distances).any():
            raise InvalidArgumentError(f"DOF {name}: an experiment has no distance yet")
        n = len(group)
        commuting = int((distances <= threshold).sum())
        causes = Counter(r.cause() for r, d in zip(group, distances) if d > threshold)
        estimates.append(DofEstimate(
            name=name, trials=n, commuting=commuting, scp=commuting / n if n else float("nan"),
            interval=wilson_interval(commuting, n),
            state_scp=sum(r.state_commutes for r in group) / n if n else float("nan"),
            causes=dict(sorted(causes.items())),
            sweep=[float((distances <= t).mean()) if n else float("nan") for t in sweep],
            contact_fraction=sum(r.touched_scene for r in group) / n if n else float("nan"),
        ))
    return estimates


def calibrated_thresholds(scale: float) -> tuple[float, list[float]]:
    """(default threshold, sweep) from the calibration scale."""
    if not (scale > 0 and math.isfinite(scale)):
        raise InvalidArgumentError(f"calibration scale must be positive, got {scale}")
    return DEFAULT_FRACTION * scale, [f * scale for f in SWEEP_FRACTIONS]
