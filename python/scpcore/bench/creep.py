"""The base-creep protocols: a robot holding still, and an arm swinging at full speed in free space, for ten
seconds from sampled starts; the base should stay where it was (it is held by wheel friction, not welded).

tests/engine/test_base_holds.py asserts the bounds below for the default model; benchmarks/solver_accuracy.py
reports the same figures for every solver setting it measures.
"""

from __future__ import annotations

import numpy as np
import scpcore

SECONDS = 10.0
IDLE_BOUND_M = 0.05e-3
IDLE_YAW_BOUND_RAD = 0.0005
SWING_BOUND_M = 0.1e-3
FETCH_ARM = ["shoulder_pan_joint", "shoulder_lift_joint", "upperarm_roll_joint", "elbow_flex_joint",
             "wrist_flex_joint"]


def yaw(pose: np.ndarray) -> float:
    x, y, z, w = pose[3:]
    return float(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))


def hold_or_swing(world: scpcore.World, joint: str | None) -> tuple[float, float]:
    """Base displacement (m) and yaw change (rad) over SECONDS, holding still or swinging one joint at full
    speed, reversing every 0.5 s (an even number of reversals: the joint ends where it began)."""
    model = world.model
    start = world.body_pose(model.root_body_id)
    actions = np.zeros(model.dof_count)
    for k in range(int(round(SECONDS / 0.1))):
        actions[:] = 0.0
        if joint is not None:
            actions[model.dof_index(joint)] = 1.0 if (k // 5) % 2 == 0 else -1.0
        world.step(actions)
    end = world.body_pose(model.root_body_id)
    return float(np.linalg.norm(end[:2] - start[:2])), abs(yaw(end) - yaw(start))


def touched_only_the_floor(world: scpcore.World) -> bool:
    return bool(world.contact_log()["support"].all())


def creep(model: scpcore.Model, seeds: tuple[int, ...] = (0, 1)) -> dict[str, float | int | bool]:
    """Worst hold and free-swing displacements (mm) and yaw changes (mrad) over the seeds, Fetch's arm joints
    swung one at a time (swings that met anything but the floor are left out and counted), and whether every
    figure is within the test bounds."""
    world = scpcore.World(model)
    hold_mm = hold_yaw = swing_mm = swing_yaw = 0.0
    free_swings = 0
    for seed in seeds:
        world.sample_start(seed)
        moved, turned = hold_or_swing(world, None)
        hold_mm, hold_yaw = max(hold_mm, moved * 1e3), max(hold_yaw, turned * 1e3)
        for joint in FETCH_ARM:
            world.sample_start(seed)
            moved, turned = hold_or_swing(world, joint)
            if touched_only_the_floor(world):
                free_swings += 1
                swing_mm, swing_yaw = max(swing_mm, moved * 1e3), max(swing_yaw, turned * 1e3)
    within = (hold_mm < IDLE_BOUND_M * 1e3 and swing_mm < SWING_BOUND_M * 1e3
              and max(hold_yaw, swing_yaw) < IDLE_YAW_BOUND_RAD * 1e3)
    return {"hold_mm": hold_mm, "hold_yaw_mrad": hold_yaw, "swing_mm": swing_mm, "swing_yaw_mrad": swing_yaw,
            "free_swings": free_swings, "within_bounds": bool(within)}
