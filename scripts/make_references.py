"""Makes the reference runs that the statistical tests replay (results/reference/, see its README.md): each is a
run of the project's own classes (ScpRun, DiscoveryRun) on fixed parameters, kept without images, with its
verdicts pinned in reference.json.

    python scripts/make_references.py                 # makes the missing ones, resumes an interrupted one
    python scripts/make_references.py --regenerate all   # after a change that alters physics, sampling or distances
    python scripts/make_references.py --regenerate fetch_apartment_seed0 --only fetch_apartment_seed0

Resumable: an interrupted run resumes where it stopped when the command is given again (without --regenerate).
A regenerated reference prints which of its pinned verdicts changed. The checkout must be clean (the references
name the commit that made them) unless --allow-dirty."""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import time
from dataclasses import asdict
from pathlib import Path
from typing import Any

from scpcore.objects import DiscoveryParameters, DiscoveryRun
from scpcore.objects import replay as objects_replay
from scpcore.runs.reference import REFERENCE_FILE, differences
from scpcore.sc import replay as scp_replay
from scpcore.sc.run import RunParameters, ScpRun

ROOT = Path(__file__).resolve().parent.parent
# The paper's simulator drove JackRabbot's wheels and five arm joints and held its head still.
PAPER_JACKRABBOT_DOFS = ["left_wheel", "right_wheel"] + [f"m1n6s200_joint_{i}" for i in range(1, 6)]
SEEDS = (2026, 0, 1)  # fixed before any of them was run with the paired tests (0.6.0)

# name -> (kind, parameters, what the tests read from it)
REFERENCES: dict[str, tuple[str, Any, str]] = {
    **{f"fetch_apartment_seed{seed}": (
        "scp", RunParameters.of(trials=40, seed=seed, control="none", drives="urdf"),
        "Fetch in the apartment, 40 trials, VGG16: torso lift always commutes, the wheels below every other DOF, "
        "the shoulder group never significantly above the hand group; its first 30 trials (seed 2026) against "
        "the office") for seed in SEEDS},
    **{f"jackrabbot_apartment_seed{seed}": (
        "scp", RunParameters.of(robot="jackrabbot", trials=40, seed=seed, control="none", dofs=PAPER_JACKRABBOT_DOFS,
                              drives="urdf"),
        "JackRabbot in the apartment with the paper's seven DOFs, 40 trials, VGG16: the same conclusions as Fetch")
        for seed in SEEDS},
    "fetch_office_seed2026": (
        "scp", RunParameters.of(scene="office", trials=30, seed=2026, control="none", drives="urdf"),
        "Fetch in the office, 30 trials, VGG16: ranks its DOFs as in the apartment"),
    "fetch_wheels_empty_control": (
        "scp", RunParameters.of(features="pixel", trials=20, seed=11, control="empty", drives="urdf",
                                dofs=["r_wheel_joint", "l_wheel_joint", "torso_lift_joint"]),
        "Fetch's wheels and torso with the empty control, 20 trials, pixel distance: the wheels fail without a "
        "world, the torso never does"),
    "fetch_apartment_discovery_seed2026": (
        "objects", DiscoveryParameters.of(trials=120, seed=2026),
        "object discovery with the bundled Fetch in the apartment, reach starts, 120 trials: movable and "
        "immovable objects told apart on what the robot touched"),
}


def git(*arguments: str) -> str:
    return subprocess.run(["git", "-C", str(ROOT), *arguments], capture_output=True, text=True,
                          check=True).stdout.strip()


def provenance(name: str, kind: str, parameters: Any) -> dict[str, Any]:
    return {"commit": git("rev-parse", "HEAD"),
            "tree_clean": not git("status", "--porcelain", "--", ".", f":!{relative_out}"),
            "command": f"python scripts/make_references.py --only {name}", "kind": kind,
            "parameters": asdict(parameters)}


def make(directory: Path, name: str) -> None:
    kind, parameters, description = REFERENCES[name]
    resume = (directory / "run.json").is_file()
    started = time.monotonic()
    if kind == "scp":
        ScpRun(directory, None if resume else parameters, resume=resume, progress=True).run()
        scp_replay.pin(directory, description, provenance(name, kind, parameters))
    else:
        DiscoveryRun(directory, None if resume else parameters, resume=resume, progress=True).run()
        objects_replay.pin(directory, description, provenance(name, kind, parameters))
    print(f"{name}: {'resumed and ' if resume else ''}pinned in {time.monotonic() - started:.0f} s", flush=True)


def write_index(out: Path) -> None:
    """results/reference/README.md: what each reference is, where it came from, what a test reads from it."""
    lines = ["# Reference runs", "",
             "Made by `python scripts/make_references.py` (its docstring says how to regenerate them); each folder "
             "holds the run's run.json, its trial log and calibration, and reference.json with the verdicts it "
             "reached. The statistical tests recompute those verdicts from the committed records "
             "(tests/sc/test_reference_claims.py, in the test command) and CI replays a fixed sample of each "
             "run's experiments (tests/sc/test_reference_replay.py, marked slow): physics byte-identical, "
             "distances within the bound sc/replay.py states.", "",
             "| reference | kind | made at | CPU | what it shows |", "| --- | --- | --- | --- | --- |"]
    for name in REFERENCES:
        path = out / name / REFERENCE_FILE
        if not path.is_file():
            lines.append(f"| {name} | - | not made yet | | |")
            continue
        data = json.loads(path.read_text())
        made = data["provenance"]["commit"][:10] + ("" if data["provenance"]["tree_clean"] else " (dirty)")
        lines.append(f"| [{name}]({name}/) | {data['kind']} | {made}, scpcore {data['software']['scpcore']} | "
                     f"{data['software'].get('cpu', '?')} | {data['description']} |")
    (out / "README.md").write_text("\n".join(lines) + "\n")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default=str(ROOT / "results" / "reference"))
    parser.add_argument("--only", nargs="+", choices=list(REFERENCES), help="these references only")
    parser.add_argument("--regenerate", nargs="+", metavar="NAME", help="remake these finished references ('all')")
    parser.add_argument("--allow-dirty", action="store_true", help="run on a checkout with uncommitted changes")
    arguments = parser.parse_args()
    out = Path(arguments.out)
    global relative_out
    relative_out = str(out.resolve().relative_to(ROOT)) if out.resolve().is_relative_to(ROOT) else "."
    if git("status", "--porcelain", "--", ".", f":!{relative_out}") and not arguments.allow_dirty:
        print("the checkout has uncommitted changes: the references name the commit that made them "
              "(commit first, or --allow-dirty)", file=sys.stderr)
        return 2
    names = arguments.only or list(REFERENCES)
    regenerate = set(REFERENCES if arguments.regenerate == ["all"] else arguments.regenerate or [])
    unknown = regenerate - set(REFERENCES)
    if unknown:
        print(f"--regenerate: unknown reference(s) {', '.join(sorted(unknown))}; known: {', '.join(REFERENCES)}",
              file=sys.stderr)
        return 2
    out.mkdir(parents=True, exist_ok=True)
    for name in names:
        directory = out / name
        previous = out / f"{name}.previous.json"
        if name in regenerate and (directory / REFERENCE_FILE).is_file():
            shutil.copy(directory / REFERENCE_FILE, previous)  # kept until the new one is pinned
            shutil.rmtree(directory)
        if (directory / REFERENCE_FILE).is_file():
            print(f"{name}: made (--regenerate {name} remakes it)")
            continue
        make(directory, name)
        if previous.is_file():
            changed = differences(json.loads(previous.read_text())["verdicts"],
                                  json.loads((directory / REFERENCE_FILE).read_text())["verdicts"], tolerance=1e-12)
            print(f"{name}: {len(changed)} pinned verdicts changed" + "".join(f"\n  {c}" for c in changed[:40]))
            previous.unlink()
    write_index(out)
    return 0


relative_out = "."

if __name__ == "__main__":
    sys.exit(main())
