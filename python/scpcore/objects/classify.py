"""From per-experiment evidence to one class per segment. Seeing a settled object move is conclusive (nothing
else moves it); pressing on a segment that did not give is circumstantial (the arm may have pressed on
something else next to it in the image), so:
  movable    at least one experiment showed the segment moving;
  immovable  none did, and at least one showed the arm held back against it;
  unknown    seen, but no experiment said anything about it.
The score is the fraction of the segment's evidence that said movable."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

from .rollouts import TrialRecord

METHODS = ("sc", "baseline")
CLASSES = ("movable", "immovable", "unknown")


@dataclass
class Prediction:
    segment: int
    predicted: str
    score: float | None        # movable evidence / all evidence; None without evidence
    movable_evidence: int      # experiments that showed it moving
    immovable_evidence: int    # experiments that showed the arm held back against it


def classify(trials: Iterable[TrialRecord], method: str) -> dict[int, Prediction]:
    """One prediction per segment seen in any trial, from the named reading's evidence."""
    if method not in METHODS:
        raise ValueError(f"method: expected one of {METHODS}, got {method!r}")
    seen: set[int] = set()
    movable: dict[int, int] = {}
    immovable: dict[int, int] = {}
    for trial in trials:
        seen.update(trial.seen)
        for experiment in trial.experiments:
            evidence = experiment[method]
            for segment in evidence["movable"]:
                movable[segment] = movable.get(segment, 0) + 1
            for segment in evidence["immovable"]:
                immovable[segment] = immovable.get(segment, 0) + 1
    predictions = {}
    for segment in sorted(seen | set(movable) | set(immovable)):
        m, i = movable.get(segment, 0), immovable.get(segment, 0)
        predicted = "movable" if m else "immovable" if i else "unknown"
        predictions[segment] = Prediction(segment, predicted, m / (m + i) if m + i else None, m, i)
    return predictions
