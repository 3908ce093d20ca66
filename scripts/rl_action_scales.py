"""Writes assets/rl/action_scales.json: the grip-limited action scales (scpcore.envs.scales) of the bundled robots
in the apartment, for the drive profile the registered RL environments take (urdf), both action interfaces and
the three solvers, on reach starts; each entry keeps the per-start displacements the median was taken over, so that a
test can replay a few of them.

    python scripts/rl_action_scales.py [--only fetch/apartment/urdf/velocity/direct/reach] [--missing]

Deterministic: a rerun writes the same file (about a minute an entry)."""

from __future__ import annotations

import argparse
import json



def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", default=None, help="one table key")
    parser.add_argument("--missing", action="store_true", help="only the entries the table lacks")
    args = parser.parse_args()

    import scpcore
    from scpcore.envs import scales

    path = scales.table_path()
    table = json.loads(path.read_text()) if path.is_file() else {}
    entries = dict(table.get("entries", {}))
    for robot in ("fetch", "jackrabbot"):
        for actions in ("velocity", "position"):
            for solver in ("direct", "sequential_impulse", "generalized"):
                model = scpcore.Model(robot, "apartment", drives="urdf", actions=actions, solver=solver)
                key = scales.table_key(model, "reach")
                if (args.only and key != args.only) or (args.missing and key in entries):
                    continue
                entries[key] = scales.measure_action_scales(model, "reach")
                values = entries[key]["scales"].values()
                names = list(model.dof_names)
                print(key, " ".join(f"{n}={v:.3f}" for n, v in zip(names, values)), flush=True)
                write(path, entries, scpcore.__version__, scales.TABLE_VERSION)  # resumable: one entry at a time
    print(f"wrote {path}")
    return 0


def write(path, entries: dict, version: str, table_version: int) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    document = {"version": table_version, "scpcore": version,
                "rule": ("scale_d = min(1, grip_step_m / median over the start bank's first scale_starts entries of "
                         "the grip point's displacement under one full action on DOF d alone, +1 or -1, whichever "
                         "moves it farther; the other DOFs held; measured after the action and 5 held actions more; "
                         "a DOF whose scaled median exceeds grip_step_m by more than 5 % refined by "
                         "grip_step_m / scaled median, at most 3 rounds (scpcore.envs.scales)"),
                "written_by": "python scripts/rl_action_scales.py",
                "entries": dict(sorted(entries.items()))}
    path.write_text(json.dumps(document, indent=1) + "\n")


if __name__ == "__main__":
    raise SystemExit(main())
