"""The SCP under the generalized solver against the default, per robot (protocol.md, "SCP under it").

Usage: python studies/generalized_solver/scp_under_solvers.py [--results DIR] [--generalized SUFFIX]

Reads the finished runs ROBOT_sequential_impulse and ROBOT_SUFFIX (default ROBOT_generalized; scp-bench run ... --control empty) and
prints, per robot: each DOF's SCP with its Wilson interval and its environmental rate under both solvers;
Kendall's tau-b between the two solvers' per-DOF SCPs with a percentile bootstrap over trials (trial t under one
solver paired with trial t under the other: the same start seed); each claim's verdict under both; and the
protocol's call (agreement: the interval above 0.5 and no verdict differs). Writes comparison_SUFFIX.json
beside them.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from scpcore.sc.compare import summary_commutes
from scpcore.stats import bootstrap_tau

SOLVERS = ("sequential_impulse", "generalized")
AGREEMENT_TAU = 0.5


def verdicts(summary: dict[str, Any]) -> dict[str, bool]:
    found = {f"SCP: {test['claim']}": bool(test["holds"]) for test in summary["paired_tests"]}
    control = summary.get("control") or {}
    for test in (control.get("claims") or {}).get("environmental", []):
        found[f"environmental part: {test['claim']}"] = bool(test["holds"])
    torso = [d for d in summary["dofs"] if "torso" in d["name"]]
    if torso:
        found["torso lift always commutes"] = torso[0]["commuting"] == torso[0]["trials"]
    return found


def compare(robot: str, results: Path, generalized: str) -> dict[str, Any]:
    folders = {"sequential_impulse": "sequential_impulse", "generalized": generalized}
    summaries = {solver: json.loads((results / f"{robot}_{folders[solver]}" / "scp.json").read_text())
                 for solver in SOLVERS}
    names = [d["name"] for d in summaries[SOLVERS[0]]["dofs"]]
    if names != [d["name"] for d in summaries[SOLVERS[1]]["dofs"]]:
        raise SystemExit(f"scp_under_solvers: {robot}'s runs have different DOFs")
    matrices = [summary_commutes(summaries[solver]) for solver in SOLVERS]
    tau, interval, defined = bootstrap_tau(matrices[0], matrices[1])
    per_dof = []
    for index, name in enumerate(names):
        row: dict[str, Any] = {"dof": name}
        for solver in SOLVERS:
            dof = summaries[solver]["dofs"][index]
            environmental = summaries[solver]["control"]["dofs"][index]["environmental"]
            row[solver] = {"scp": dof["scp"], "ci95": dof["ci95"], "environmental": environmental["rate"],
                           "environmental_ci95": environmental["ci95"]}
        per_dof.append(row)
    found = {solver: verdicts(summaries[solver]) for solver in SOLVERS}
    differing = sorted(claim for claim in found[SOLVERS[0]] if found[SOLVERS[0]][claim] != found[SOLVERS[1]].get(claim))
    agreement = bool(np.isfinite(interval[0]) and interval[0] > AGREEMENT_TAU and not differing)
    return {"robot": robot, "generalized_runs": f"{robot}_{generalized}", "trials": summaries[SOLVERS[0]]["parameters"]["trials"], "dofs": per_dof,
            "tau": tau, "tau_ci95": list(interval), "defined_resamples": defined, "verdicts": found,
            "differing_verdicts": differing, "agreement": agreement}


def print_report(report: dict[str, Any]) -> None:
    print(f"{report['robot']}: {report['trials']} trials per DOF, the default (sequential impulse) against the "
          f"generalized solver")
    print(f"  {'DOF':<22} {'SCP default':>20} {'SCP generalized':>20} {'env. default':>13} {'env. generalized':>17}")
    for row in report["dofs"]:
        a, b = row["sequential_impulse"], row["generalized"]
        print(f"  {row['dof']:<22} {a['scp']:5.2f} [{a['ci95'][0]:.2f}, {a['ci95'][1]:.2f}]   "
              f"{b['scp']:5.2f} [{b['ci95'][0]:.2f}, {b['ci95'][1]:.2f}] {a['environmental']:13.2f} "
              f"{b['environmental']:17.2f}")
    low, high = report["tau_ci95"]
    print(f"  Kendall tau-b of the per-DOF SCPs: {report['tau']:+.3f} [{low:+.3f}, {high:+.3f}] (bootstrap over trials, "
          f"{report['defined_resamples']} defined resamples)")
    for claim, held in report["verdicts"]["sequential_impulse"].items():
        other = report["verdicts"]["generalized"].get(claim)
        print(f"  {claim}: default {'holds' if held else 'not shown'}, generalized "
              f"{'holds' if other else 'not shown'}{'' if held == other else '  <- differs'}")
    print(f"  call: {'agreement' if report['agreement'] else 'no agreement'} (rule: tau-b interval above "
          f"{AGREEMENT_TAU} and no verdict differs)")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", type=Path, default=Path(__file__).parent / "results" / "scp")
    parser.add_argument("--generalized", default="generalized",
                        help="the generalized runs' folder suffix (default: generalized; the first default's runs: "
                             "generalized_softness1e-6)")
    args = parser.parse_args(argv)
    reports = [compare(robot, args.results, args.generalized) for robot in ("fetch", "jackrabbot")]
    for report in reports:
        print_report(report)
    out = args.results / f"comparison_{args.generalized}.json"
    out.write_text(json.dumps(reports, indent=1))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
