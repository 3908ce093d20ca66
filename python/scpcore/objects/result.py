"""What a discovery found, from its trial records: each method's prediction for every segment seen and, unless the
scoring data is withheld, the scene's truth and the scores."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..engine.model import Model
from .classify import METHODS, Prediction, classify
from .rollouts import TrialRecord
from .scoring import ObjectTruth, object_truths, score


@dataclass
class Discovery:
    """What a discovery found: per method the prediction for every segment seen, and (unless the scoring data was
    withheld) the truth and the scores."""

    model: Model
    trials: list[TrialRecord]
    predictions: dict[str, dict[int, Prediction]]
    truths: dict[int, ObjectTruth] | None = None
    scores: dict[str, dict[str, Any]] | None = None
    seen: set[int] = field(default_factory=set)

    def objects(self) -> list[dict[str, Any]]:
        """One record per scene element (without scoring data, per segment seen), both methods."""
        bodies = sorted(self.truths) if self.truths is not None else sorted(self.seen)
        records = []
        for body in bodies:
            record: dict[str, Any] = {"segment_id": body, "name": self.model.body_names[body],
                                      "seen": body in self.seen}
            for method in METHODS:
                p = self.predictions[method].get(body)
                record[method] = {"predicted": p.predicted if p else "unknown",
                                  "score": None if p is None or p.score is None else round(p.score, 6),
                                  "evidence_experiments": (p.movable_evidence + p.immovable_evidence) if p else 0,
                                  "movable_evidence": p.movable_evidence if p else 0,
                                  "immovable_evidence": p.immovable_evidence if p else 0}
            if self.truths is not None:
                t = self.truths[body]
                record.update({"category": t.category, "truth": t.truth, "mass_kg": t.mass,
                               "touched": t.touched_experiments > 0, "touched_experiments": t.touched_experiments,
                               "moved_experiments": t.moved_experiments})
            records.append(record)
        return records


def summarise(model: Model, trials: list[TrialRecord], scoring: bool) -> Discovery:
    predictions = {method: classify(trials, method) for method in METHODS}
    seen = {s for trial in trials for s in trial.seen}
    discovery = Discovery(model, trials, predictions, seen=seen)
    if scoring:
        discovery.truths = object_truths(model, trials)
        discovery.scores = {method: score(discovery.truths, predictions[method], seen) for method in METHODS}
    return discovery
