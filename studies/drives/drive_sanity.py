"""Physical sanity under each drive profile (docs/drives.md): every DOF at full speed for 1 s from sampled starts,
with the deepest overlap of the robot with the scene or itself (its support on the floor left out), the deepest
overlap of any pair with the support included (while it moves, and after a 1 s hold: where it exceeds the first, a
wheel or caster in the floor), whether any object left the floor plan, and the creep of a robot holding still.

    python studies/drives/drive_sanity.py [--seeds 6] [--out studies/drives/results/sanity.json]

tests/engine/test_drive_profiles.py asserts the bound below and the floor plan on the same probe.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import scpcore

from scpcore.bench.creep import hold_or_swing
from scpcore.runs.files import software_versions

PROFILES = ["urdf", "paper", "real"]
# The deepest overlap allowed of the robot with the scene (furniture, walls, objects) or with itself while a
# drive pushes at full speed: the check of a 100,000 N m drive meeting furniture. How deep the wheels and casters
# sink into the floor (while moving and at rest) is reported per profile, not bounded: it is what the profile does
# to the robot's own support (docs/drives.md).
SCENE_PENETRATION_BOUND_M = 0.01


def floor_plan(scene: str) -> list[tuple[np.ndarray, np.ndarray]]:
    rooms = json.loads(scpcore.engine.assets.scene_path(scene).read_text())["rooms"]
    return [(np.array(room["min"], dtype=float), np.array(room["max"], dtype=float)) for room in rooms]


def on_floor_plan(point: np.ndarray, rooms: list[tuple[np.ndarray, np.ndarray]]) -> bool:
    return any(bool(np.all(point[:2] >= low - 1e-6) and np.all(point[:2] <= high + 1e-6)) for low, high in rooms)


def full_speed_probe(robot: str, scene: str, drives: str, seeds: int) -> dict[str, float | int | bool | str]:
    """Each DOF at action 1 for 240 physics steps from starts 0 .. seeds - 1, then a 240-step hold."""
    model = scpcore.Model(robot, scene, drives=drives, steps_per_action=1)
    world = scpcore.World(model)
    rooms = floor_plan(scene)
    deepest, moving_any, resting_any = (0.0, ""), 0.0, 0.0
    runs_touching_scene, objects_off_plan = 0, 0
    hold = np.zeros(model.dof_count)
    for seed in range(seeds):
        for d, dof in enumerate(model.dof_names):
            world.sample_start(seed)
            world.clear_contact_log()
            actions = np.zeros(model.dof_count)
            actions[d] = 1.0
            for _ in range(240):
                world.step(actions)
                depth, a, b = world.deepest_penetration(include_support=False)
                if depth > deepest[0]:
                    deepest = (depth, f"{model.body_names[a]} / {model.body_names[b]}, start {seed}, {dof}")
                moving_any = max(moving_any, world.deepest_penetration(include_support=True)[0])
            runs_touching_scene += bool(any(not c["support"] and model.body_kinds[c["body_b"]] != "robot_link"
                                            for c in world.contact_log()))
            for _ in range(240):
                world.step(hold)
            resting_any = max(resting_any, world.deepest_penetration(include_support=True)[0])
            objects_off_plan += sum(not (on_floor_plan(pose[:3], rooms) and pose[2] > -0.01)
                                    for pose in world.object_poses())
    return {"robot": robot, "scene": scene, "drives": drives, "starts": seeds, "runs": seeds * model.dof_count,
            "runs_touching_scene": runs_touching_scene, "deepest_penetration_m": deepest[0],
            "deepest_penetration_at": deepest[1], "deepest_any_contact_moving_m": moving_any,
            "deepest_any_contact_at_rest_m": resting_any, "objects_off_floor_plan": objects_off_plan}


def holding_still(robot: str, scene: str, drives: str, seeds: tuple[int, ...] = (0, 1)) -> dict[str, float]:
    world = scpcore.World(scpcore.Model(robot, scene, drives=drives))
    moved = turned = 0.0
    for seed in seeds:
        world.sample_start(seed)
        m, t = hold_or_swing(world, None)
        moved, turned = max(moved, m), max(turned, t)
    return {"hold_10s_base_moved_m": moved, "hold_10s_base_turned_rad": turned}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=6)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    rows = []
    for robot in ("fetch", "jackrabbot"):
        for drives in PROFILES:
            row = {**full_speed_probe(robot, "apartment", drives, args.seeds),
                   **holding_still(robot, "apartment", drives)}
            rows.append(row)
            print(json.dumps(row), flush=True)
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(json.dumps({"scpcore_version": scpcore.__version__, "software": software_versions(),
                                              "command": " ".join(sys.argv),
                                              "bounds": {"scene_penetration_m": SCENE_PENETRATION_BOUND_M},
                                              "probes": rows}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
