"""The pre-registered replication of object discovery (README, "Object discovery: pre-registered replication"):
scene seeds x layouts x trials per condition, every method scoring the same objects, and the paired comparison
of SC with the strongest baseline, clustered by scene.

Conditions F0, F1 (gain error 2 % and 5 %) and F3 (RGB only) change only the sensing side, so one simulation of
a scene is read under each of them; F2 (scheduled distractors) changes the scene and is a simulation of its own.

Directory: run.json (the parameters), scenes/<layout>_<seed>__<group>.json (one per scene and simulation group
when all its conditions are read: each condition's scored objects, scores and runtime; a rerun skips the files
already there) and, when every scene is done, replication.json and replication.md (the tables)."""

from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable

from .. import __version__
from ..engine.model import Model
from ..engine.pool import DEFAULT_SETTLE_S
from ..errors import InvalidArgumentError
from ..runs.files import software_versions, write_json
from .classify import METHODS
from .discover import _rollouts, choose_dofs, discovery_setup, simulations, trial_batches
from .distractors import distractor_scene
from .paired import (
    PairedObject,
    class_metric,
    interval_excludes_zero,
    paired_comparison,
    paired_metric_difference,
    paired_objects,
)
from .result import summarise
from .rollouts import Sensing, TrialRecord

# The sensing conditions read from the plain scene's simulation, and the scene condition.
SENSING_CONDITIONS = {"F0": Sensing(), "F1_gain_2pct": Sensing(gain_error=0.02),
                      "F1_gain_5pct": Sensing(gain_error=0.05), "F3_rgb_only": Sensing(rgb_only=True)}
SCENE_CONDITIONS = ("F2_distractors",)
CONDITIONS = tuple(SENSING_CONDITIONS) + SCENE_CONDITIONS
BASELINES = ("baseline", "interaction")
SUBSET = "touched"


@dataclass
class ReplicationParameters:
    robot: str = "fetch"
    layouts: list[str] = field(default_factory=lambda: ["apartment", "office"])
    scene_seeds: list[int] = field(default_factory=lambda: list(range(1, 11)))
    trials: int = 100
    seed: int = 0
    starts: str = "reach"
    conditions: list[str] = field(default_factory=lambda: list(CONDITIONS))
    threads: int = 0

    def check(self) -> None:
        unknown = [c for c in self.conditions if c not in CONDITIONS]
        if unknown or not self.conditions:
            raise InvalidArgumentError(f"conditions: expected some of {', '.join(CONDITIONS)}, got {self.conditions}")
        if not self.layouts or not self.scene_seeds:
            raise InvalidArgumentError("layouts, scene_seeds: at least one of each is needed")
        if not isinstance(self.trials, int) or self.trials < 1:
            raise InvalidArgumentError(f"trials: expected an integer >= 1, got {self.trials!r}")


def scene_name(layout: str, scene_seed: int) -> str:
    return f"{Path(layout).stem}_{scene_seed}"


def _read_conditions(model: Model, p: ReplicationParameters, sensings: dict[str, Sensing]) -> dict[str, Any]:
    """One simulation of a scene, read under each sensing condition: scored objects, scores and seconds."""
    rollouts = _rollouts(model, choose_dofs(model, None), length=10, starts=p.starts, settle_s=DEFAULT_SETTLE_S,
                         threads=p.threads, backend="auto", scoring=True, sensing=Sensing())
    records: dict[str, list[TrialRecord]] = {name: [] for name in sensings}
    read_s = {name: 0.0 for name in sensings}
    started = time.perf_counter()
    try:
        for simulated in simulations(rollouts, p.seed, trial_batches(list(range(p.trials)))):
            for name, sensing in sensings.items():
                t0 = time.perf_counter()
                records[name].extend(rollouts.read(simulated, sensing))
                read_s[name] += time.perf_counter() - t0
        setup = discovery_setup(model, rollouts)
    finally:
        rollouts.close()
    total = time.perf_counter() - started
    out = {}
    for name in sensings:
        discovery = summarise(model, records[name], scoring=True)
        out[name] = {"objects": discovery.objects(), "scores": discovery.scores,
                     "seconds": {"read": round(read_s[name], 2), "scene_total": round(total, 2)}}
    return {"conditions": out, "setup": setup}


class Replication:
    """Runs (or continues) a replication into a directory; a rerun skips the scenes already written."""

    def __init__(self, directory: str | Path, parameters: ReplicationParameters | None = None,
                 progress: Callable[[str], None] = print) -> None:
        self.directory = Path(directory)
        stored = self.directory / "run.json"
        if stored.exists():
            saved = ReplicationParameters(**json.loads(stored.read_text())["parameters"])
            if parameters is not None and asdict(parameters) != asdict(saved):
                raise InvalidArgumentError(f"{self.directory}: holds a replication with other parameters; "
                                           "use another directory")
            parameters = saved
        self.parameters = parameters or ReplicationParameters()
        self.parameters.check()
        self.progress = progress
        (self.directory / "scenes").mkdir(parents=True, exist_ok=True)
        if not stored.exists():
            write_json(stored, {"parameters": asdict(self.parameters), "scpcore_version": __version__,
                                "software": software_versions()})

    def groups(self) -> dict[str, dict[str, Sensing]]:
        """The simulations each scene needs, by name, with the sensing conditions each is read under."""
        p = self.parameters
        out: dict[str, dict[str, Sensing]] = {}
        sensings = {c: SENSING_CONDITIONS[c] for c in p.conditions if c in SENSING_CONDITIONS}
        if sensings:
            out["sensing"] = sensings
        if "F2_distractors" in p.conditions:
            out["F2_distractors"] = {"F2_distractors": Sensing()}
        return out

    def scene_file(self, layout: str, scene_seed: int, group: str) -> Path:
        return self.directory / "scenes" / f"{scene_name(layout, scene_seed)}__{group}.json"

    def run_scene(self, layout: str, scene_seed: int, group: str) -> dict[str, Any]:
        """One simulation of one scene, read under its group's conditions (from the file if already done)."""
        p = self.parameters
        path = self.scene_file(layout, scene_seed, group)
        if path.exists():
            return json.loads(path.read_text())
        scene: str | Path = layout
        if group == "F2_distractors":
            scene = distractor_scene(layout, self.directory / "scenes" / f"{Path(layout).stem}_distractors.json")
        read = _read_conditions(Model(p.robot, scene, scene_seed=scene_seed), p, self.groups()[group])
        result = {"layout": layout, "scene_seed": scene_seed, "group": group, **read}
        write_json(path, result)
        return result

    def run(self, groups: list[str] | None = None) -> dict[str, Any] | None:
        """Runs the named simulation groups (default: all) on every scene; writes and returns the summary once
        every group of every scene is done, else None."""
        p = self.parameters
        known = self.groups()
        chosen = list(known) if groups is None else groups
        unknown = [g for g in chosen if g not in known]
        if unknown:
            raise InvalidArgumentError(f"groups: expected some of {', '.join(known)}, got {unknown}")
        started = time.perf_counter()
        for group in chosen:
            for layout in p.layouts:
                for scene_seed in p.scene_seeds:
                    t0 = time.perf_counter()
                    done = self.scene_file(layout, scene_seed, group).exists()
                    self.run_scene(layout, scene_seed, group)
                    if not done:
                        self.progress(f"{group} {scene_name(layout, scene_seed)}: {time.perf_counter() - t0:.0f} s")
        files = [self.scene_file(layout, seed, group) for group in known for layout in p.layouts
                 for seed in p.scene_seeds]
        if not all(f.exists() for f in files):
            return None
        scenes: dict[str, dict[str, Any]] = {}
        for path in files:
            data = json.loads(path.read_text())
            key = scene_name(data["layout"], data["scene_seed"])
            scenes.setdefault(key, {"layout": data["layout"], "scene_seed": data["scene_seed"], "conditions": {}})
            scenes[key]["conditions"].update(data["conditions"])
        summary = summarise_replication(list(scenes.values()), p.conditions)
        summary["parameters"] = asdict(p)
        summary["seconds_this_call"] = round(time.perf_counter() - started, 1)
        write_json(self.directory / "replication.json", summary)
        (self.directory / "replication.md").write_text(format_table(summary) + "\n")
        return summary


def pooled_objects(scenes: list[dict[str, Any]], condition: str, first: str, second: str) -> list[PairedObject]:
    objects: list[PairedObject] = []
    for scene in scenes:
        records = scene["conditions"][condition]["objects"]
        objects += paired_objects(records, scene_name(scene["layout"], scene["scene_seed"]), SUBSET,
                                  first=first, second=second)
    return objects


def across_conditions(scenes: list[dict[str, Any]], condition: str, reference: str, method: str) -> list[PairedObject]:
    """One method's calls under two sensing conditions of the same simulation (the same objects): first is
    `condition`, second `reference`."""
    objects: list[PairedObject] = []
    for scene in scenes:
        cluster = scene_name(scene["layout"], scene["scene_seed"])
        under = paired_objects(scene["conditions"][condition]["objects"], cluster, SUBSET, first=method, second=method)
        base = paired_objects(scene["conditions"][reference]["objects"], cluster, SUBSET, first=method, second=method)
        if [o.truth for o in under] != [o.truth for o in base]:
            raise ValueError(f"{cluster}: {condition} and {reference} scored different objects")
        objects += [PairedObject(cluster, a.truth, a.first, b.first) for a, b in zip(under, base)]
    return objects


def _excludes(difference: dict[str, Any], side: str) -> bool:
    low, high = difference["ci95"]
    if low is None:
        return False
    return low > 0 if side == "above" else high < 0


def predictions(scenes: list[dict[str, Any]], conditions: list[str], summary: dict[str, Any]) -> list[dict[str, Any]]:
    """The pre-registered predictions (README), each with the measured difference and whether it held."""
    out: list[dict[str, Any]] = []
    if "F0" in conditions:
        out.append({"prediction": "F0: no difference shown between SC and the strongest baseline",
                    "measured": summary["conditions"]["F0"]["paired"][summary["conditions"]["F0"]["strongest_baseline"]]
                    ["f1_difference_ci95"], "held": summary["conditions"]["F0"]["decision"] == "no difference shown"})
    for condition in ("F1_gain_2pct", "F1_gain_5pct"):
        if condition not in conditions or "F0" not in conditions:
            continue
        for method, falls in (("baseline", True), ("sc", False), ("interaction", False)):
            difference = paired_metric_difference(across_conditions(scenes, condition, "F0", method), "immovable",
                                                  "precision")
            held = _excludes(difference, "below") if falls else not (_excludes(difference, "below") or
                                                                     _excludes(difference, "above"))
            out.append({"prediction": f"{condition}: {method}'s immovable precision "
                                      f"{'falls' if falls else 'holds'} (minus F0's, paired)",
                        "measured": difference, "held": held})
    for condition in ("F2_distractors", "F3_rgb_only"):
        if condition not in conditions:
            continue
        for baseline in BASELINES:
            difference = paired_metric_difference(pooled_objects(scenes, condition, "sc", baseline), "movable",
                                                  "precision")
            out.append({"prediction": f"{condition}: SC's movable precision above {baseline}'s (paired)",
                        "measured": difference, "held": _excludes(difference, "above")})
    return out


def summarise_replication(scenes: list[dict[str, Any]], conditions: list[str]) -> dict[str, Any]:
    """Per condition: each method's movable F1, movable precision and immovable precision (pooled over scenes,
    cluster-bootstrap intervals), the strongest baseline (the higher pooled movable F1), and SC minus it (and
    minus each baseline) paired, with McNemar; the decision rule's verdict."""
    out: dict[str, Any] = {"conditions": {}, "subset": SUBSET, "scenes": len(scenes)}
    for condition in conditions:
        entry: dict[str, Any] = {"methods": {}}
        for method in METHODS:
            objects = pooled_objects(scenes, condition, method, method)
            entry["methods"][method] = {
                "movable_f1": class_metric(objects, "first", "movable", "f1"),
                "movable_precision": class_metric(objects, "first", "movable", "precision"),
                "movable_recall": class_metric(objects, "first", "movable", "recall"),
                "immovable_precision": class_metric(objects, "first", "immovable", "precision")}
        entry["objects"] = len(pooled_objects(scenes, condition, "sc", "sc"))
        strongest = max(BASELINES, key=lambda m: entry["methods"][m]["movable_f1"]["value"])
        entry["strongest_baseline"] = strongest
        entry["paired"] = {b: paired_comparison(pooled_objects(scenes, condition, "sc", b)) for b in BASELINES}
        decisive = entry["paired"][strongest]
        entry["decision"] = ("SC better" if decisive["f1_difference_ci95"][0] > 0 else "SC worse") \
            if interval_excludes_zero(decisive) else "no difference shown"
        runtimes = [s["conditions"][condition]["seconds"] for s in scenes]
        # A sensing condition's scene_total is its simulation's, shared with the other sensing conditions.
        entry["seconds"] = {"read": round(sum(r["read"] for r in runtimes), 1),
                            "simulation_and_reads": round(sum(r["scene_total"] for r in runtimes), 1)}
        out["conditions"][condition] = entry
    out["predictions"] = predictions(scenes, conditions, out)
    return out


def _ci(metric: dict[str, Any]) -> str:
    value, (low, high) = metric["value"], metric["ci95"]
    if value != value:  # nan
        return "-"
    return f"{value:.2f} [{low:.2f}, {high:.2f}]" if low is not None else f"{value:.2f}"


def format_table(summary: dict[str, Any]) -> str:
    lines = ["| condition | objects | method | movable F1 | movable precision | immovable precision |",
             "| --- | --- | --- | --- | --- | --- |"]
    for condition, entry in summary["conditions"].items():
        for method in METHODS:
            m = entry["methods"][method]
            lines.append(f"| {condition} | {entry['objects']} | {method} | {_ci(m['movable_f1'])} | "
                         f"{_ci(m['movable_precision'])} | {_ci(m['immovable_precision'])} |")
    lines += ["", "| condition | SC minus | F1 difference [95 % CI] | McNemar (SC only right / other only right), p | "
              "decision |", "| --- | --- | --- | --- | --- |"]
    for condition, entry in summary["conditions"].items():
        for baseline in BASELINES:
            c = entry["paired"][baseline]
            low, high = c["f1_difference_ci95"]
            interval = f"[{low:+.3f}, {high:+.3f}]" if low is not None else "[-, -]"
            mark = " (strongest)" if baseline == entry["strongest_baseline"] else ""
            verdict = entry["decision"] if baseline == entry["strongest_baseline"] else ""
            mc = c["mcnemar"]
            lines.append(f"| {condition} | {baseline}{mark} | {c['f1_difference']:+.3f} {interval} | "
                         f"{mc['only_first_right']} / {mc['only_second_right']}, p = {mc['p']:.3g} | {verdict} |")
    lines += ["", "| prediction | measured [95 % CI] | held |", "| --- | --- | --- |"]
    for entry in summary["predictions"]:
        measured = entry["measured"]
        if isinstance(measured, dict):
            low, high = measured["ci95"]
            text = f"{measured['value']:+.3f} [{low:+.3f}, {high:+.3f}]" if low is not None else "undefined"
        else:
            text = f"F1 difference interval [{measured[0]:+.3f}, {measured[1]:+.3f}]" if measured[0] is not None \
                else "undefined"
        lines.append(f"| {entry['prediction']} | {text} | {'yes' if entry['held'] else 'no'} |")
    return "\n".join(lines)
