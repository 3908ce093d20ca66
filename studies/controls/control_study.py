"""The control study (its protocol: studies/controls/protocol.md): SCP runs with the empty control for the decomposition
(Fetch and JackRabbot, apartment, furniture and reach starts, seeds 0 and 2026, velocity and position actions),
the sensitivity to action scale and sequence length, and one 400-trial run; then a compact summary of every run
(studies/controls/results/study.json, study.md and each run's scp.csv).

    python studies/controls/control_study.py [--part decomposition|sensitivity|static|power|all] [--refresh]
    python studies/controls/control_study.py --part profiles --drives urdf|paper|real [--refresh]

--part profiles is the drive-profile study (its protocol: studies/drives/protocol.md): under one
drive profile, the velocity-action decomposition runs (empty control, both seeds), the static-control runs
(seed 0) and the 400-trial run; its summary goes to studies/drives/results/<profile>.

Finished runs in --out are reused, interrupted ones resumed, so the study can be stopped and started again; from a
clean clone (no --out yet) it reruns every run. --refresh recomputes the summaries with this code from the run
directories of an earlier rerun (they hold the trial logs and images, and are not committed)."""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from scpcore.runs.files import stored_settings
from scpcore.stats import wilson_interval
from scpcore.sc.run import RunParameters, ScpRun

ROOT = Path(__file__).resolve().parents[2]


def profile_runs(drives: str) -> dict[str, RunParameters]:
    """The drive-profile study's runs under one profile (studies/drives/protocol.md), cheapest first."""
    base = RunParameters.of(scene="apartment", control="empty", actions="velocity", drives=drives)
    runs: dict[str, RunParameters] = {}
    for seed in (0, 2026):
        for robot in ("fetch", "jackrabbot"):
            for starts in ("furniture", "reach"):
                runs[f"{robot}_{starts}_s{seed}_velocity"] = base.changed(robot=robot, starts=starts, seed=seed)
    for robot in ("fetch", "jackrabbot"):
        for starts in ("furniture", "reach"):
            runs[f"{robot}_{starts}_s0_velocity_static"] = base.changed(robot=robot, starts=starts, seed=0,
                                                                   control="static")
    runs["fetch_reach_s0_velocity_400"] = base.changed(robot="fetch", starts="reach", seed=0, trials=400)
    return runs


def planned_runs(part: str, drives: str | None = None) -> dict[str, RunParameters]:
    if part == "profiles":
        if drives is None:
            raise SystemExit("--part profiles needs --drives")
        return profile_runs(drives)
    base = RunParameters.of(scene="apartment", control="empty", drives="urdf")  # 0.7.0's runs: the robot files' drives
    runs: dict[str, RunParameters] = {}
    if part in ("decomposition", "all"):
        for robot in ("fetch", "jackrabbot"):
            for starts in ("furniture", "reach"):
                for seed in (0, 2026):
                    for actions in ("velocity", "position"):
                        runs[f"{robot}_{starts}_s{seed}_{actions}"] = base.changed(robot=robot, starts=starts,
                                                                              seed=seed, actions=actions)
    if part in ("sensitivity", "all"):
        fetch = base.changed(robot="fetch", starts="furniture", seed=0, actions="velocity")
        for scale in (0.1, 0.3):
            runs[f"fetch_furniture_s0_velocity_scale{scale}"] = fetch.changed(action_scale=scale)
        for length in (5, 20):
            runs[f"fetch_furniture_s0_velocity_length{length}"] = fetch.changed(length=length)
        runs.setdefault("fetch_furniture_s0_velocity", fetch)
    if part in ("static", "all"):
        for robot in ("fetch", "jackrabbot"):
            for starts in ("furniture", "reach"):
                runs[f"{robot}_{starts}_s0_velocity_static"] = base.changed(robot=robot, starts=starts, seed=0,
                                                                       actions="velocity", control="static")
    if part in ("power", "all"):
        runs["fetch_reach_s0_velocity_400"] = base.changed(robot="fetch", starts="reach", seed=0,
                                                      actions="velocity", trials=400)
    return runs


def run_one(directory: Path, parameters: RunParameters, refresh: bool) -> dict[str, Any]:
    """A finished run's summary (recomputed from its trial log with this code when refresh), else the run."""
    if (directory / "scp.json").is_file() and not refresh:
        return json.loads((directory / "scp.json").read_text())
    started = time.perf_counter()
    resume = (directory / "run.json").is_file()
    run = ScpRun(directory, None if resume else parameters, resume=resume, progress=True)
    summary = run.run().summary
    print(f"{directory.name}: {time.perf_counter() - started:.0f} s", file=sys.stderr, flush=True)
    return summary


def compact(name: str, summary: dict[str, Any]) -> dict[str, Any]:
    """What the study reports of one run: parameters, per-DOF SCP and decomposition, claims, agreement."""
    control = summary["control"]
    claims = control["claims"]
    stored = stored_settings(summary["parameters"])
    return {
        "run": name,
        "parameters": {**{k: stored[k] for k in ("robot", "scene", "starts", "seed", "trials", "length", "actions",
                                                 "action_scale", "control")},
                       "drives": stored.get("drives", "urdf")},
        "threshold": summary["threshold"],
        "weights": summary["weights"]["kind"],
        "dofs": [{"dof": row["dof"], **{part: {k: row[part][k] for k in ("count", "of", "rate", "ci95")}
                                        for part in ("scp_scene", "scp_control", "environmental", "reverse",
                                                     "intrinsic", "environmental_given_control")},
                  "mcnemar_p": row["mcnemar"]["p"], "contact_fraction": dof["contact_fraction"],
                  "scene_causes": dof["causes"], "control_causes": row["control_causes"]}
                 for row, dof in zip(control["dofs"], summary["dofs"])],
        "claims": {kind: [{"claim": c["claim"], "holds": c["holds"], "max_p_holm": c["max_p_holm"],
                           "pairs": [{k: p[k] for k in ("lower", "higher", "trials_higher_only", "trials_lower_only",
                                                        "p_holm")} for p in c["pairs"]]}
                          for c in claims[kind]] for kind in ("scp", "environmental")},
        "always_commutes": claims["always_commutes"],
        "scp_vs_contact": {k: summary["scp_vs_contact"][k] for k in ("tau", "ci95")},
        "environmental_vs_contact": {part: control["environmental_vs_contact"][part] for part in ("all", "arm")},
        "sweep_holds": {
            "scp": {claim: sum(e["holds"] for e in per) for claim, per in summary["sweep_stability"]["claims"].items()},
            "environmental": {claim: sum(e["holds"] for e in per) for claim, per in control["sweep"]["claims"].items()},
            "thresholds": len(summary["sweep"]),
        },
    }


def commutes_by_trial(experiments: list[dict[str, Any]], dof_names: list[str], threshold: float) -> np.ndarray:
    trials = sorted({e["trial"] for e in experiments})
    matrix = np.zeros((len(trials), len(dof_names)), dtype=bool)
    for e in experiments:
        matrix[trials.index(e["trial"]), dof_names.index(e["dof_name"])] = e["distance"] <= threshold
    return matrix


def furniture_and_objects(empty: dict[str, Any], static: dict[str, Any]) -> dict[str, Any]:
    """Per DOF, from an empty-control run and a static-control run of the same scene experiments: the failures
    due to the static elements (commutes in the empty control, not in the static one) and to the objects
    (commutes in the static control, not in the scene), each with a Wilson interval."""
    names = [d["name"] for d in empty["dofs"]]
    threshold = empty["threshold"]
    scene = commutes_by_trial(empty["experiments"], names, threshold)
    if not np.array_equal(scene, commutes_by_trial(static["experiments"], names, static["threshold"])):
        raise SystemExit("the empty- and static-control runs do not share their scene experiments")
    alone = commutes_by_trial(empty["control"]["experiments"], names, threshold)
    no_objects = commutes_by_trial(static["control"]["experiments"], names, threshold)
    trials = len(scene)

    def part(mask: np.ndarray) -> dict[str, Any]:
        count = int(mask.sum())
        return {"count": count, "rate": count / trials, "ci95": list(wilson_interval(count, trials))}

    return {"trials": trials, "dofs": [
        {"dof": name, "static_elements": part(alone[:, d] & ~no_objects[:, d]),
         "objects": part(no_objects[:, d] & ~scene[:, d]), "intrinsic": part(~alone[:, d])}
        for d, name in enumerate(names)]}


def short(dof: str) -> str:
    return dof.replace("_joint", "").replace("m1n6s200_", "")


def claims_table(runs: list[dict[str, Any]]) -> str:
    """One row per run: each claim's largest Holm-adjusted p for the SCP and for the environmental part, the
    torso's two checks and tau(environmental rate, contact) over all DOFs and over the arm."""
    def verdict(claims: list[dict[str, Any]], name: str) -> str:
        found = [c for c in claims if c["claim"] == name]
        return "-" if not found else f"{found[0]['max_p_holm']:.2g}{' holds' if found[0]['holds'] else ''}"

    def tau(entry: dict[str, Any] | None) -> str:
        if not entry or entry["tau"] is None:
            return "-"
        low, high = entry["ci95"]
        return f"{entry['tau']:+.2f} [{low:+.2f}, {high:+.2f}]" if low is not None else f"{entry['tau']:+.2f}"

    lines = ["| run | wheels lowest: SCP | wheels lowest: environmental | shoulder < hand: SCP | "
             "shoulder < hand: environmental | torso always commutes (SCP / environmental) | "
             "tau env-contact, all | tau env-contact, arm |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for run in runs:
        torso = run["always_commutes"][0] if run["always_commutes"] else None
        torso_cell = "-" if torso is None else (f"{torso['scp']['rate']:.2f} / {torso['environmental']['rate']:.2f}")
        lines.append(f"| {run['run']} | {verdict(run['claims']['scp'], 'wheels below every other DOF')} | "
                     f"{verdict(run['claims']['environmental'], 'wheels below every other DOF')} | "
                     f"{verdict(run['claims']['scp'], 'shoulder group below hand group')} | "
                     f"{verdict(run['claims']['environmental'], 'shoulder group below hand group')} | {torso_cell} | "
                     f"{tau(run['environmental_vs_contact']['all'])} | {tau(run['environmental_vs_contact']['arm'])} |")
    return "\n".join(lines) + "\n"


def condensed(runs: list[dict[str, Any]]) -> str:
    """One table per robot over its decomposition runs: per DOF and run, SCP (environmental / intrinsic)."""
    lines = []
    for robot in sorted({run["parameters"]["robot"] for run in runs}):
        mine = [r for r in runs if r["parameters"]["robot"] == robot]
        lines += [f"**{robot}**: SCP in the scene (environmental rate / intrinsic rate), 30 trials each", "",
                  "| DOF | " + " | ".join(f"{r['parameters']['starts']} {r['parameters']['seed']} "
                                          f"{r['parameters']['actions']}" for r in mine) + " |",
                  "| --- |" + " --- |" * len(mine)]
        for d, row in enumerate(mine[0]["dofs"]):
            cells = [f"{r['dofs'][d]['scp_scene']['rate']:.2f} ({r['dofs'][d]['environmental']['rate']:.2f} / "
                     f"{r['dofs'][d]['intrinsic']['rate']:.2f})" for r in mine]
            lines.append(f"| {short(row['dof'])} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


def markdown(runs: list[dict[str, Any]]) -> str:
    decomposition = [r for r in runs if r["parameters"]["trials"] == 30 and r["parameters"]["length"] == 10
                     and r["parameters"]["action_scale"] == 1.0 and r["parameters"]["control"] == "empty"]
    lines = ["## Claims per run (largest Holm-adjusted p; 'holds' below 0.05)", "", claims_table(runs),
             "## The decomposition runs at a glance", "", condensed(decomposition), "## Decomposition per run", ""]
    for run in runs:
        p = run["parameters"]
        lines.append(f"### {run['run']}")
        lines.append(f"{p['robot']}, {p['scene']}, {p['starts']} starts, seed {p['seed']}, {p['trials']} trials, "
                     f"length {p['length']}, {p['actions']} actions x {p['action_scale']}, {p['control']} control, "
                     f"{run['weights']} VGG16 weights")
        lines.append("")
        lines.append("| DOF | SCP scene | SCP control | environmental | reverse | intrinsic | McNemar p | "
                     "environmental given control | contact |")
        lines.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for row in run["dofs"]:
            cells = [f"{row[k]['rate']:.2f} [{row[k]['ci95'][0]:.2f}, {row[k]['ci95'][1]:.2f}]"
                     for k in ("scp_scene", "scp_control", "environmental", "reverse", "intrinsic")]
            given = row["environmental_given_control"]
            lines.append(f"| {short(row['dof'])} | " + " | ".join(cells) +
                         f" | {row['mcnemar_p']:.2g} | {given['count']}/{given['of']} | "
                         f"{row['contact_fraction']:.2f} |")
        lines.append("")
        for kind in ("scp", "environmental"):
            for claim in run["claims"][kind]:
                lines.append(f"- {claim['claim']}, {kind}: max Holm p = {claim['max_p_holm']:.2g}, "
                             f"{'holds' if claim['holds'] else 'not shown'}")
        for claim in run["always_commutes"]:
            lines.append(f"- {claim['claim']}: SCP {claim['scp']['rate']:.2f}, environmental rate "
                         f"{claim['environmental']['rate']:.2f}")
        sweep = run["sweep_holds"]
        for claim in sweep["scp"]:
            lines.append(f"- {claim} across the {sweep['thresholds']} sweep thresholds: holds at {sweep['scp'][claim]} "
                         f"(SCP), {sweep['environmental'].get(claim, 0)} (environmental)")
        for part in ("all", "arm"):
            entry = run["environmental_vs_contact"][part]
            if entry:
                tau = "undefined" if entry["tau"] is None else f"{entry['tau']:+.2f}"
                low, high = entry["ci95"]
                interval = f" [{low:+.2f}, {high:+.2f}]" if low is not None else ""
                lines.append(f"- tau(environmental rate, contact), {part} DOFs: {tau}{interval}")
        lines.append("")
    return "\n".join(lines)


def split_table(splits: dict[str, Any]) -> str:
    lines = []
    for name, split in sorted(splits.items()):
        lines += [f"### {name} ({split['trials']} trials)", "",
                  "| DOF | intrinsic | static elements (furniture, walls, fixtures) | objects |", "| --- | --- | --- | --- |"]
        for row in split["dofs"]:
            cells = [f"{row[k]['rate']:.2f} [{row[k]['ci95'][0]:.2f}, {row[k]['ci95'][1]:.2f}]"
                     for k in ("intrinsic", "static_elements", "objects")]
            lines.append(f"| {short(row['dof'])} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--part", choices=["decomposition", "sensitivity", "static", "power", "all", "profiles"],
                        default="all")
    parser.add_argument("--drives", choices=["urdf", "paper", "real"], default=None,
                        help="the drive profile of --part profiles")
    parser.add_argument("--power", choices=["with", "without", "only"], default="with",
                        help="--part profiles: with the 400-trial run, without it, or only it (the protocol's order "
                             "runs every profile's 30-trial runs first)")
    parser.add_argument("--out", default=None, help="where the runs go (default: scp_runs/control_study, or "
                                                     "scp_runs/drives_study/PROFILE for --part profiles)")
    parser.add_argument("--refresh", action="store_true",
                        help="recompute the summaries of finished runs from their trial logs with this code")
    parser.add_argument("--results", default=None, help="where the summary goes (default: studies/controls/results, "
                                                         "or studies/drives/results/PROFILE for --part profiles)")
    args = parser.parse_args()
    profiles = args.part == "profiles"
    out = Path(args.out or (f"scp_runs/drives_study/{args.drives}" if profiles else "scp_runs/control_study"))
    results = Path(args.results or ROOT / "studies" / (f"drives/results/{args.drives}" if profiles
                                                       else "controls/results"))
    (results / "runs").mkdir(parents=True, exist_ok=True)
    study_path = results / "study.json"
    study = json.loads(study_path.read_text()) if study_path.is_file() else {}
    summaries = {}
    planned = planned_runs(args.part, args.drives)
    if profiles and args.power != "with":
        planned = {name: p for name, p in planned.items() if (p.trials == 400) == (args.power == "only")}
    for name, parameters in planned.items():
        summaries[name] = run_one(out / name, parameters, args.refresh)
        study[name] = compact(name, summaries[name])
        shutil.copyfile(out / name / "scp.csv", results / "runs" / f"{name}.csv")
        study_path.write_text(json.dumps(study, indent=1))
    splits = {}
    for name in summaries:
        empty_name = name.removesuffix("_static")
        if name.endswith("_static") and (out / empty_name / "scp.json").is_file():
            empty = summaries.get(empty_name) or json.loads((out / empty_name / "scp.json").read_text())
            splits[empty_name] = furniture_and_objects(empty, summaries[name])
    if splits:
        (results / "furniture_and_objects.json").write_text(json.dumps(splits, indent=1))
    text = markdown([study[k] for k in sorted(study)])
    if splits:
        text += "\n## The environmental part split: static elements and objects\n\n" + split_table(splits)
    (results / "study.md").write_text(text)
    print(f"wrote {study_path} and study.md ({len(study)} runs)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
