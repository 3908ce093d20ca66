"""Arms without a "world" link, as pybullet_data ships them (franka_panda, kuka_iiwa): loaded as free bodies by
default, as pybullet does, and welded to the world with fixed_base (pybullet's useFixedBase), where the sampler
mounts them on a furniture top near an edge."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import scpcore
from robot_files import seven_joint_arm
from scpcore.engine import assets
from scpcore.sc.run import RunParameters, ScpRun


def write_arm(tmp_path: Path, name: str, root_inertial: bool) -> Path:
    path = tmp_path / f"{name}.urdf"
    path.write_text(seven_joint_arm(name, root_inertial))
    return path


def swing(world: scpcore.World, dof: int, value: float, actions: int) -> None:
    command = np.zeros(world.model.dof_count)
    command[dof] = value
    for _ in range(actions):
        world.step(command)


def test_an_arm_whose_root_has_no_mass_is_refused_as_mobile_and_loads_with_a_fixed_base(tmp_path: Path) -> None:
    urdf = write_arm(tmp_path, "iiwa_like", root_inertial=False)
    with pytest.raises(scpcore.ParseError, match="positive mass, on it or on a link fixed to it .*fixed_base"):
        scpcore.Model(urdf, "apartment")
    model = scpcore.Model(urdf, "apartment", fixed_base=True)
    assert model.fixed_base and model.dof_count == 7


def test_a_free_arm_is_pushed_by_its_own_swing_and_a_fixed_one_does_not_move(tmp_path: Path) -> None:
    urdf = write_arm(tmp_path, "panda_like", root_inertial=True)
    free = scpcore.World(scpcore.Model(urdf, None))
    welded = scpcore.World(scpcore.Model(urdf, None, fixed_base=True, base_pose=(0.5, -0.2, 0.0, 0.3)))
    for world in (free, welded):
        world.reset()
    start = welded.body_pose(welded.model.root_body_id)
    free_start = free.body_pose(free.model.root_body_id)
    assert np.allclose(start[:3], (0.5, -0.2, 0.0))
    for world in (free, welded):
        swing(world, 1, 1.0, 8)  # joint2 (about y) swings the 0.8 m arm over
        swing(world, 0, 1.0, 8)
    free_end = free.body_pose(free.model.root_body_id)
    assert np.linalg.norm(free_end[:3] - free_start[:3]) > 1e-3  # the free arm's base slid or tipped
    assert np.array_equal(welded.body_pose(welded.model.root_body_id), start)


def test_a_base_pose_is_refused_for_a_mobile_robot(tmp_path: Path) -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="base_pose: only for a fixed-base robot"):
        scpcore.Model("fetch", None, base_pose=(1.0, 0.0, 0.0, 0.0))


def furniture_boxes() -> list[tuple[np.ndarray, np.ndarray]]:
    """Bounding boxes of the apartment's furniture, from the scene file (unrotated boxes, checked)."""
    scene = json.loads(assets.scene_path("apartment").read_text())
    boxes = []
    for element in scene["elements"]:
        if element["category"] != "furniture":
            continue
        assert "yaw_deg" not in element and all(p["shape"] == "box" and "rpy_deg" not in p for p in element["parts"])
        corners = [np.add(element["pos"], p.get("offset", [0, 0, 0])) + sign * np.array(p["size"]) / 2
                   for p in element["parts"] for sign in (-1, 1)]
        boxes.append((np.min(corners, axis=0), np.max(corners, axis=0)))
    return boxes


def test_the_sampler_mounts_a_fixed_arm_on_a_furniture_top_near_an_edge(tmp_path: Path) -> None:
    model = scpcore.Model(write_arm(tmp_path, "panda_like", root_inertial=True), "apartment", fixed_base=True)
    world = scpcore.World(model)
    boxes = furniture_boxes()
    placements = set()
    for seed in range(6):
        world.sample_start(seed)
        base = world.body_pose(model.root_body_id)
        placements.add(tuple(np.round(base[:2], 3)))
        # The base's collision starts at its origin: 1 mm above the top of the furniture it stands on.
        under = [(low, high) for low, high in boxes
                 if low[0] <= base[0] <= high[0] and low[1] <= base[1] <= high[1] and abs(base[2] - high[2] - 0.001) < 1e-6]
        assert under, (seed, base)
        low, high = under[0]
        edge_distance = min(base[0] - low[0], high[0] - base[0], base[1] - low[1], high[1] - base[1])
        assert 0.08 <= edge_distance <= 0.08 + 0.5, (seed, edge_distance)  # footprint + the sampler's gap
    assert len(placements) == 6


def test_an_scp_run_takes_a_fixed_base_arm(tmp_path: Path) -> None:
    urdf = write_arm(tmp_path, "panda_like", root_inertial=True)
    parameters = RunParameters.of(robot=str(urdf), fixed_base=True, features="pixel", trials=2, length=3)
    result = ScpRun(tmp_path / "run", parameters, progress=False).run()
    assert [e.name for e in result.estimates] == [f"joint{i}" for i in range(1, 8)]
    assert all(r["base_moved"] is False for r in result.summary["experiments"])
