"""The drive-profile study's claims table (studies/drives/protocol.md) from each profile's study.json
(studies/controls/control_study.py --part profiles --drives PROFILE): per profile, each claim of the paper for the SCP and for
its environmental part, counted over the eight empty-control decomposition runs and tested on the 400-trial run, and
the 400-trial run's SCP per DOF with its Wilson interval.

    python studies/drives/drives_table.py [--results studies/drives/results]

Writes claims.md and claims.json beside the profiles' folders and prints the markdown."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any


ROOT = Path(__file__).resolve().parents[2]
PROFILES = ["urdf", "paper", "real"]
ORDERINGS = ["wheels below every other DOF", "shoulder group below hand group"]
POWER_RUN = "fetch_reach_s0_velocity_400"


def decomposition_runs(study: dict[str, Any]) -> list[dict[str, Any]]:
    return [run for name, run in sorted(study.items())
            if run["parameters"]["control"] == "empty" and run["parameters"]["trials"] == 30]


def ordering(runs: list[dict[str, Any]], claim: str, kind: str) -> dict[str, int]:
    found = [c for run in runs for c in run["claims"][kind] if c["claim"] == claim]
    return {"holds": sum(c["holds"] for c in found), "runs": len(found)}


def torso(runs: list[dict[str, Any]], kind: str) -> dict[str, int]:
    found = [c for run in runs for c in run["always_commutes"]]
    return {"holds": sum(c[f"holds_{kind}"] for c in found), "runs": len(found)}


def tau_positive(runs: list[dict[str, Any]], part: str, kind: str = "environmental") -> dict[str, int]:
    """Runs whose tau's 95 % bootstrap interval lies above 0: the environmental rate's (over all DOFs or the arm)
    or the SCP failure rate's (all DOFs only: the run summary's scp_vs_contact)."""
    entries = [run["scp_vs_contact"] if kind == "scp" else run["environmental_vs_contact"].get(part) for run in runs]
    defined = [entry for entry in entries if entry and entry.get("ci95") and entry["ci95"][0] is not None]
    return {"holds": sum(entry["ci95"][0] > 0 for entry in defined), "runs": len(defined)}


def summarise(study: dict[str, Any]) -> dict[str, Any]:
    runs = decomposition_runs(study)
    power = study.get(POWER_RUN)
    summary: dict[str, Any] = {"decomposition_runs": len(runs), "claims": {}}
    for claim in ORDERINGS:
        summary["claims"][claim] = {kind: ordering(runs, claim, kind) for kind in ("scp", "environmental")}
    claims = summary["claims"]
    claims["torso_lift_joint always commutes"] = {kind: torso(runs, kind) for kind in ("scp", "environmental")}
    claims["tau(environmental rate, contact) > 0"] = {part: tau_positive(runs, part) for part in ("all", "arm")}
    summary["claims"]["tau(SCP failure rate, contact) > 0"] = {"all": tau_positive(runs, "all", "scp")}
    if power:
        summary["power"] = {
            "claims": {kind: {c["claim"]: {"max_p_holm": c["max_p_holm"], "holds": c["holds"]}
                              for c in power["claims"][kind]} for kind in ("scp", "environmental")},
            "torso": power["always_commutes"][0] if power["always_commutes"] else None,
            "scp_vs_contact": power["scp_vs_contact"],
            "environmental_vs_contact": power["environmental_vs_contact"],
            "dofs": [{"dof": row["dof"], "scp": row["scp_scene"], "environmental": row["environmental"],
                      "intrinsic": row["intrinsic"]} for row in power["dofs"]],
        }
    return summary


def cell(count: dict[str, int]) -> str:
    return f"{count['holds']}/{count['runs']}" if count["runs"] else "-"


def interval(entry: dict[str, Any]) -> str:
    return f"{entry['rate']:.2f} [{entry['ci95'][0]:.2f}, {entry['ci95'][1]:.2f}]"


def tau_text(entry: dict[str, Any] | None) -> str:
    if not entry or entry.get("tau") is None:
        return "-"
    low, high = entry["ci95"]
    return f"{entry['tau']:+.2f} [{low:+.2f}, {high:+.2f}]" if low is not None else f"{entry['tau']:+.2f}"


def verdict(claim: dict[str, Any] | None) -> str:
    return "-" if claim is None else f"{claim['max_p_holm']:.2g}{' holds' if claim['holds'] else ''}"


def markdown(summaries: dict[str, dict[str, Any]]) -> str:
    profiles = list(summaries)
    lines = ["## Claims per drive profile", "",
             "Decomposition runs (Fetch and JackRabbot, furniture and reach starts, seeds 0 and 2026, 30 trials, empty "
             "control): the runs where each claim holds by the protocol's rule, for the SCP / for its environmental "
             "part. 400-trial run (Fetch, reach starts, seed 0): the largest Holm-adjusted p (holds below 0.05).", "",
             "| claim | " + " | ".join(f"{p}: 30-trial runs (SCP / env.) | {p}: 400 trials (SCP / env.)"
                                       for p in profiles) + " |", "| --- |" + " --- | --- |" * len(profiles)]
    for claim in ORDERINGS:
        cells = []
        for p in profiles:
            counts = summaries[p]["claims"][claim]
            power = summaries[p].get("power")
            tested = "-" if not power else " / ".join(
                verdict(power["claims"][kind].get(claim)) for kind in ("scp", "environmental"))
            cells += [f"{cell(counts['scp'])} / {cell(counts['environmental'])}", tested]
        lines.append(f"| {claim} | " + " | ".join(cells) + " |")
    cells = []
    for p in profiles:
        counts = summaries[p]["claims"]["torso_lift_joint always commutes"]
        power = summaries[p].get("power")
        torso_power = "-" if not power or not power["torso"] else (
            f"SCP {interval(power['torso']['scp'])}, env. {interval(power['torso']['environmental'])}")
        cells += [f"{cell(counts['scp'])} / {cell(counts['environmental'])}", torso_power]
    lines.append("| torso always commutes | " + " | ".join(cells) + " |")
    for part in ("all", "arm"):
        cells = []
        for p in profiles:
            counts = summaries[p]["claims"]["tau(environmental rate, contact) > 0"][part]
            power = summaries[p].get("power")
            scp = cell(summaries[p]["claims"]["tau(SCP failure rate, contact) > 0"]["all"]) if part == "all" else "-"
            cells += [f"{scp} / {cell(counts)}", "-" if not power else
                      f"{tau_text(power['scp_vs_contact']) if part == 'all' else '-'} / "
                      f"{tau_text(power['environmental_vs_contact'].get(part))}"]
        lines.append(f"| tau against contact, {part} DOFs | " + " | ".join(cells) + " |")
    lines += ["", "## The 400-trial run's SCP per DOF (95 % Wilson interval), and its environmental and intrinsic "
              "failure rates", "",
              "| DOF | " + " | ".join(f"{p}: SCP | {p}: env. / intrinsic" for p in profiles) + " |",
              "| --- |" + " --- | --- |" * len(profiles)]
    powered = [p for p in profiles if summaries[p].get("power")]
    if powered:
        for d, row in enumerate(summaries[powered[0]]["power"]["dofs"]):
            cells = []
            for p in profiles:
                power = summaries[p].get("power")
                if not power:
                    cells += ["-", "-"]
                    continue
                entry = power["dofs"][d]
                cells += [interval(entry["scp"]),
                          f"{entry['environmental']['rate']:.2f} / {entry['intrinsic']['rate']:.2f}"]
            lines.append(f"| {row['dof'].replace('_joint', '')} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--results", default=str(ROOT / "studies" / "drives" / "results"))
    results = Path(parser.parse_args().results)
    summaries = {p: summarise(json.loads((results / p / "study.json").read_text()))
                 for p in PROFILES if (results / p / "study.json").is_file()}
    if not summaries:
        raise SystemExit(f"no profile's study.json under {results}")
    text = markdown(summaries)
    (results / "claims.md").write_text(text)
    (results / "claims.json").write_text(json.dumps(summaries, indent=1))
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
