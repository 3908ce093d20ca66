"""A post-hoc analysis of the drive-profile study, NOT registered in studies/drives/protocol.md: JackRabbot's claims
on the seven DOFs the paper's simulator drove (wheels and arm joints 1-5), recomputed from the registered runs'
records with the registered decision rules. The registered runs drove JackRabbot's nine bundled DOFs (head pan and
tilt included), which the 0.7.0 runs, made before the head was a DOF, did not have; every SC-experiment depends
only on its run seed, trial and DOF, so dropping two DOFs leaves the other seven's experiments as they are.

    python studies/drives/drives_posthoc.py [--runs scp_runs/drives_study] [--results studies/drives/results]

Writes posthoc_jackrabbot_7dofs.json and .md beside the claims table and prints the markdown."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from scpcore.sc.replay import recompute

ROOT = Path(__file__).resolve().parents[2]
PAPER_DOFS = ["left_wheel", "right_wheel"] + [f"m1n6s200_joint_{i}" for i in range(1, 6)]
PROFILES = ["urdf", "paper", "real"]


def claims_on_paper_dofs(directory: Path) -> dict[str, Any]:
    control = recompute(directory, dofs=PAPER_DOFS).analysis["control"]
    claims = control["claims"]
    return {kind: {c["claim"]: {"max_p_holm": c["max_p_holm"], "holds": c["holds"]} for c in claims[kind]}
            for kind in ("scp", "environmental")} | {
        "tau_environmental_contact": control["environmental_vs_contact"]}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", default="scp_runs/drives_study")
    parser.add_argument("--results", default=str(ROOT / "studies" / "drives" / "results"))
    args = parser.parse_args()
    runs, results = Path(args.runs), Path(args.results)
    table: dict[str, dict[str, Any]] = {}
    for profile in PROFILES:
        for directory in sorted((runs / profile).glob("jackrabbot_*_velocity")):
            if (directory / "scp.json").is_file():
                table.setdefault(profile, {})[directory.name] = claims_on_paper_dofs(directory)
    lines = ["## Post hoc (not registered): JackRabbot's claims on the paper's seven DOFs", "",
             "The registered runs' records restricted to the wheels and arm joints 1-5, the registered rules applied: "
             "runs where the claim holds, for the SCP / for its environmental part (empty-control runs).", "",
             "| claim | " + " | ".join(table) + " |", "| --- |" + " --- |" * len(table)]
    for claim in ("wheels below every other DOF", "shoulder group below hand group"):
        cells = []
        for profile, per_run in table.items():
            counts = [sum(run[kind].get(claim, {}).get("holds", False) for run in per_run.values())
                      for kind in ("scp", "environmental")]
            cells.append(f"{counts[0]}/{len(per_run)} / {counts[1]}/{len(per_run)}")
        lines.append(f"| {claim} | " + " | ".join(cells) + " |")
    text = "\n".join(lines) + "\n"
    (results / "posthoc_jackrabbot_7dofs.json").write_text(json.dumps(table, indent=1))
    (results / "posthoc_jackrabbot_7dofs.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
