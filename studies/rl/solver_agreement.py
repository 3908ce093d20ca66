"""Which solver the v3 RL environments step with (protocol_v3_environment.md, section 1): the experiment's SCP
ranking run under the generalized solver against the same run under sequential impulse, and the generalized
solver's creep under the environments' drives.

    python studies/rl/solver_agreement.py run --solver generalized        # the ranking run under a solver
    python studies/rl/solver_agreement.py compare [--default DIR]         # the rule's call

`run` makes results/v3/solver/scp_SOLVER with scp_ranking_parameters (the environments' drives, solver and grip
scales); resumable. `compare` reads that folder's scp_generalized and --default (default: scp_sequential_impulse
there) and prints each DOF's SCP, Kendall's tau-b with its bootstrap interval, conditions (b) and (c) at k = 4
under each, the creep figures and the call; writes agreement.json beside them."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

RESULTS = Path(__file__).parent / "results" / "v3" / "solver"
ROOT = Path(__file__).resolve().parents[2]  # the repository, which the report's paths are relative to
AGREEMENT_TAU = 0.5   # rule 1
TIE_SCP = 0.98        # rule 3: DOFs at or above it under both solvers may swap in (c)
K = 4                 # v2's k


def settings_of(summary: dict[str, Any]) -> dict[str, Any]:
    from scpcore.runs.files import stored_settings

    return stored_settings(summary["parameters"])


def ranking_parameters(solver: str) -> Any:
    from scpcore.rl.experiment import scp_ranking_parameters
    from scpcore.rl.parameters import RlParameters

    return scp_ranking_parameters(RlParameters.of(task="push", solver=solver))


def run(solver: str) -> None:
    from scpcore.sc.run import ScpRun

    directory = RESULTS / f"scp_{solver}"
    resume = (directory / "run.json").is_file()
    ScpRun(directory, None if resume else ranking_parameters(solver), resume=resume, progress=True).run()


def compare(default: Path, generalized: Path) -> dict[str, Any]:
    import scpcore
    from scpcore.bench.creep import creep
    from scpcore.rl.selection import ranked
    from scpcore.sc.compare import summary_commutes
    from scpcore.stats import bootstrap_tau

    summaries = {"default": json.loads((default / "scp.json").read_text()),
                 "generalized": json.loads((generalized / "scp.json").read_text())}
    names = [d["name"] for d in summaries["default"]["dofs"]]
    if names != [d["name"] for d in summaries["generalized"]["dofs"]]:
        raise SystemExit("solver_agreement: the runs have different DOFs")
    tau, interval, defined = bootstrap_tau(summary_commutes(summaries["default"]),
                                           summary_commutes(summaries["generalized"]))
    scp = {run: {d["name"]: float(d["scp"]) for d in summary["dofs"]} for run, summary in summaries.items()}
    low = {run: ranked(values, names, K, lowest=True) for run, values in scp.items()}
    high = {run: ranked(values, names, K, lowest=False) for run, values in scp.items()}
    swapped = sorted(set(high["default"]) ^ set(high["generalized"]))
    creep_figures = creep(scpcore.Model("fetch", "apartment", drives="urdf", solver="generalized"))
    rules = {
        "1 tau-b interval above 0.5": bool(np.isfinite(interval[0]) and interval[0] > AGREEMENT_TAU),
        "2 condition (b) the same set": set(low["default"]) == set(low["generalized"]),
        "3 condition (c) the same set up to ties at >= 0.98": all(
            min(scp["default"][n], scp["generalized"][n]) >= TIE_SCP for n in swapped),
        "4 creep within bounds": bool(creep_figures["within_bounds"]),
    }
    def shown(path: Path) -> str:
        resolved = path.resolve()
        return str(resolved.relative_to(ROOT)) if resolved.is_relative_to(ROOT) else str(path)

    return {"default_run": shown(default), "generalized_run": shown(generalized),
            "trials": summaries["default"]["parameters"]["trials"],
            "solvers": {run: settings_of(summary)["solver"] for run, summary in summaries.items()},
            "dofs": [{"dof": n, **{run: {"scp": scp[run][n], "ci95": summaries[run]["dofs"][i]["ci95"]}
                                   for run in summaries}} for i, n in enumerate(names)],
            "tau": tau, "tau_ci95": list(interval), "defined_resamples": defined,
            "scp_low": low, "scp_high": high, "scp_high_differing": swapped, "creep_generalized": creep_figures,
            "rules": rules, "generalized": all(rules.values())}


def print_report(report: dict[str, Any]) -> None:
    print(f"{report['trials']} trials per DOF; default run {report['default_run']} "
          f"({report['solvers']['default']}), generalized run {report['generalized_run']}")
    print(f"  {'DOF':<22} {'SCP default':>20} {'SCP generalized':>20}")
    for row in report["dofs"]:
        a, b = row["default"], row["generalized"]
        print(f"  {row['dof']:<22} {a['scp']:5.3f} [{a['ci95'][0]:.2f}, {a['ci95'][1]:.2f}]   "
              f"{b['scp']:5.3f} [{b['ci95'][0]:.2f}, {b['ci95'][1]:.2f}]")
    low, high = report["tau_ci95"]
    print(f"  Kendall tau-b: {report['tau']:+.3f} [{low:+.3f}, {high:+.3f}] ({report['defined_resamples']} defined "
          "resamples)")
    for condition in ("scp_low", "scp_high"):
        print(f"  {condition}: default {', '.join(report[condition]['default'])}; generalized "
              f"{', '.join(report[condition]['generalized'])}")
    figures = report["creep_generalized"]
    print(f"  creep under the generalized solver: hold {figures['hold_mm']:.3f} mm, swing {figures['swing_mm']:.3f} "
          f"mm, yaw {max(figures['hold_yaw_mrad'], figures['swing_yaw_mrad']):.3f} mrad")
    for rule, held in report["rules"].items():
        print(f"  rule {rule}: {'yes' if held else 'NO'}")
    print(f"  call: the v3 environments step with the "
          f"{'generalized solver' if report['generalized'] else 'task solvers of v2'}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", required=True)
    run_parser = commands.add_parser("run")
    run_parser.add_argument("--solver", required=True, choices=("sequential_impulse", "generalized"))
    compare_parser = commands.add_parser("compare")
    compare_parser.add_argument("--default", type=Path, default=RESULTS / "scp_sequential_impulse")
    args = parser.parse_args(argv)
    if args.command == "run":
        run(args.solver)
        return 0
    report = compare(args.default, RESULTS / "scp_generalized")
    print_report(report)
    from scpcore.runs.files import software_versions

    report["software"] = software_versions()
    report["command"] = " ".join(["python", "studies/rl/solver_agreement.py", *(argv or sys.argv[1:])])
    (RESULTS / "agreement.json").write_text(json.dumps(report, indent=1))
    print(f"wrote {RESULTS / 'agreement.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
