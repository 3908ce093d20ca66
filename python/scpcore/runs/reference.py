"""Reference runs: a finished run committed once (its run.json, calibration and trial log, no images) with the
verdicts it reached pinned in reference.json, so that a check can replay a fixed sample of its experiments and
recompute its verdicts from the committed records instead of rerunning the study. What differs is named: the
reference, the experiment and the field.

This module holds what every kind of run shares: which units a replay samples, how a replay's findings are
collected, and how pinned values are compared. The kinds (sc.replay, objects.replay) say what a unit is."""

from __future__ import annotations

import json
import math
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Hashable, Iterable, Sequence

import numpy as np

from ..errors import InvalidArgumentError, ReplayMismatchError, ScpIOError
from .files import software_versions, write_json
from .run import RUN_FILE

REFERENCE_FILE = "reference.json"
# A replay covers at least this fraction of a reference's experiments, and at least this many.
SAMPLE_FRACTION = 0.1
SAMPLE_MINIMUM = 40
SAMPLE_SEED = 36
# Pinned floating-point verdicts (p-values, rates, intervals, tau) are recomputed from the same records by the same
# arithmetic; they may differ only by the last bits of a library's summation order.
VERDICT_TOLERANCE = 1e-12
# A mismatch message lists the first LISTED_UNITS differing units with at most LISTED_PER_UNIT differences each,
# and a verdict mismatch the first LISTED_DIFFERENCES differences.
LISTED_UNITS = 5
LISTED_PER_UNIT = 4
LISTED_DIFFERENCES = 12


def sample_units(groups: dict[Hashable, Sequence[Hashable]], *, seed: int = SAMPLE_SEED,
                 fraction: float = SAMPLE_FRACTION, minimum: int = SAMPLE_MINIMUM) -> list[Hashable]:
    """A fixed sample of units that covers every group (e.g. (trial, DOF) experiments grouped by DOF): from each
    group max(ceil(fraction x its size), ceil(minimum / groups)) units, or all of them, drawn by one seeded
    generator in the groups' order; sorted."""
    if not groups or any(len(units) == 0 for units in groups.values()):
        raise InvalidArgumentError("sample_units: expected at least one group, none of them empty")
    if not (0 < fraction <= 1) or minimum < 1:
        raise InvalidArgumentError(f"sample_units: fraction in (0, 1] and minimum >= 1, got {fraction}, {minimum}")
    rng = np.random.default_rng(seed)
    per_group_floor = math.ceil(minimum / len(groups))
    chosen: list[Hashable] = []
    for key in sorted(groups, key=str):
        units = sorted(groups[key], key=str)
        count = min(len(units), max(math.ceil(fraction * len(units)), per_group_floor))
        chosen.extend(units[i] for i in sorted(rng.choice(len(units), size=count, replace=False)))
    return sorted(set(chosen), key=str)


def differences(expected: Any, got: Any, path: str = "", tolerance: float = 0.0) -> list[str]:
    """Where two JSON values differ, as "path: expected X, got Y" lines; numbers (not booleans) within
    tolerance (absolute) count as equal, NaN equals NaN."""
    if isinstance(expected, dict) and isinstance(got, dict):
        found = []
        for key in list(expected) + [k for k in got if k not in expected]:
            where = f"{path}.{key}" if path else str(key)
            if key not in got:
                found.append(f"{where}: expected {_short(expected[key])}, missing")
            elif key not in expected:
                found.append(f"{where}: not expected, got {_short(got[key])}")
            else:
                found.extend(differences(expected[key], got[key], where, tolerance))
        return found
    if isinstance(expected, list) and isinstance(got, list):
        if len(expected) != len(got):
            return [f"{path}: expected {len(expected)} entries, got {len(got)} ({_short(expected)} vs {_short(got)})"]
        return [d for i, (a, b) in enumerate(zip(expected, got)) for d in differences(a, b, f"{path}[{i}]", tolerance)]
    if _is_number(expected) and _is_number(got):
        a, b = float(expected), float(got)
        if (math.isnan(a) and math.isnan(b)) or a == b or abs(a - b) <= tolerance:
            return []
        return [f"{path}: expected {expected!r}, got {got!r} (difference {b - a:+.3g})"]
    if expected == got and type(expected) is type(got):
        return []
    return [f"{path}: expected {_short(expected)}, got {_short(got)}"]


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _short(value: Any, limit: int = 160) -> str:
    text = json.dumps(value)
    return text if len(text) <= limit else text[:limit - 3] + "..."


@dataclass
class ReplayFindings:
    """What one replay checked and found: the units replayed, the differences per unit, notes on the setup."""

    reference: str
    units_total: int
    units_replayed: int = 0
    mismatches: dict[str, list[str]] = field(default_factory=dict)  # unit label -> its differences
    setup_notes: list[str] = field(default_factory=list)  # setup differences (model fingerprint, CPU)
    measures: dict[str, Any] = field(default_factory=dict)  # the kind's figures (largest distance difference, ...)

    def check_fingerprint(self, stored: dict[str, Any], fingerprint: str) -> None:
        """Notes a model whose fingerprint differs from the one the run pinned in run.json."""
        pinned = stored.get("resolved", {}).get("model_fingerprint")
        if pinned and fingerprint != pinned:
            self.setup_notes.append(f"the model's fingerprint is {fingerprint}, the run's was {pinned} (robot, "
                                    "scene, or a model or physics option changed)")

    def unit(self, label: str, found: Iterable[str]) -> None:
        self.units_replayed += 1
        found = list(found)
        if found:
            self.mismatches[label] = found

    def raise_if_any(self) -> None:
        """ReplayMismatchError naming the reference, each differing unit (the first few) and what differed; a
        setup note alone (every unit as logged, but the model changed) is a mismatch too."""
        if not self.mismatches and not self.setup_notes:
            return
        lines = [f"reference '{self.reference}': {len(self.mismatches)} of {self.units_replayed} replayed "
                 "experiments differ from the committed run" if self.mismatches else
                 f"reference '{self.reference}': its {self.units_replayed} replayed experiments are as logged, but "
                 "the model they ran on is not the run's"]
        lines += [f"  setup: {note}" for note in self.setup_notes]
        listed = 0
        for label, found in list(self.mismatches.items())[:LISTED_UNITS]:
            lines.append(f"  {label}:")
            lines += [f"    {line}" for line in found[:LISTED_PER_UNIT]]
            if len(found) > LISTED_PER_UNIT:
                lines.append(f"    ... and {len(found) - LISTED_PER_UNIT} more fields")
            listed += 1
        if len(self.mismatches) > listed:
            lines.append(f"  ... and {len(self.mismatches) - listed} more experiments")
        lines.append("  A change that alters physics, sampling or distances regenerates the references "
                     "(python scripts/make_references.py --regenerate) in the same commit.")
        raise ReplayMismatchError("\n".join(lines))


def verdict_differences(reference: str, pinned: Any, recomputed: Any) -> None:
    """ReplayMismatchError when the verdicts recomputed from a reference's records differ from those it pins."""
    found = differences(pinned, recomputed, tolerance=VERDICT_TOLERANCE)
    if found:
        listed = "\n".join(f"  {line}" for line in found[:LISTED_DIFFERENCES])
        more = f"\n  ... and {len(found) - LISTED_DIFFERENCES} more" if len(found) > LISTED_DIFFERENCES else ""
        raise ReplayMismatchError(f"reference '{reference}': {len(found)} pinned verdicts differ when recomputed "
                                  f"from its committed records with the current code:\n{listed}{more}")


def read_reference(directory: Path) -> dict[str, Any]:
    path = directory / REFERENCE_FILE
    if not path.is_file():
        raise ScpIOError(f"'{directory}' is no reference run (no {REFERENCE_FILE}; scripts/make_references.py "
                         "writes one)")
    return json.loads(path.read_text())


def read_run_file(directory: Path) -> dict[str, Any]:
    path = directory / RUN_FILE
    if not path.is_file():
        raise ScpIOError(f"'{directory}' holds no run (no {RUN_FILE})")
    return json.loads(path.read_text())


def pin_reference(directory: Path, *, kind: str, description: str, verdicts: Any, keep: Sequence[str],
                  provenance: dict[str, Any]) -> Path:
    """Turns a finished run directory into a reference: everything but `keep` (run.json, the trial log, the
    calibration) removed, and reference.json written with the kind, the verdicts and where they came from."""
    kept = set(keep) | {REFERENCE_FILE}
    for entry in directory.iterdir():
        if entry.name not in kept:
            shutil.rmtree(entry) if entry.is_dir() else entry.unlink()
    path = directory / REFERENCE_FILE
    write_json(path, {"kind": kind, "description": description, "provenance": provenance,
                      "software": software_versions(), "verdicts": verdicts})
    return path
