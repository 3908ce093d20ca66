"""Bad input raises a clear, typed error naming the input, and the process survives it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import scpcore


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def test_a_malformed_urdf_names_file_and_line(tmp_path: Path) -> None:
    urdf = write(tmp_path / "broken.urdf", '<?xml version="1.0"?>\n<robot name="r">\n  <link name="a">\n</robot>\n')
    with pytest.raises(scpcore.ParseError, match=rf"{urdf}:\d+: malformed XML"):
        scpcore.Model(urdf, None)


def test_a_urdf_joint_to_a_missing_link_points_at_the_joint_line(tmp_path: Path) -> None:
    urdf = write(tmp_path / "dangling.urdf", "\n".join([
        '<robot name="r">',
        '  <link name="a"/>',
        '  <joint name="j" type="fixed"><parent link="a"/><child link="nowhere"/></joint>',
        "</robot>",
    ]))
    with pytest.raises(scpcore.ParseError, match=rf"{urdf}:3:"):
        scpcore.Model(urdf, None)


def test_a_urdf_joint_loop_is_rejected_even_when_another_link_is_the_root(tmp_path: Path) -> None:
    mass = '<inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>'
    urdf = write(tmp_path / "loop.urdf", "\n".join([
        '<robot name="r">',
        f'  <link name="base">{mass}</link>',
        f'  <link name="upper">{mass}</link>',
        f'  <link name="lower">{mass}</link>',
        '  <joint name="j" type="fixed"><parent link="upper"/><child link="lower"/></joint>',
        '  <joint name="k" type="fixed"><parent link="lower"/><child link="upper"/></joint>',
        "</robot>",
    ]))
    with pytest.raises(scpcore.ParseError, match=rf"{urdf}:\d+: joints '.', '.' form a loop"):
        scpcore.Model(urdf, None)


def test_an_unknown_joint_is_named_with_the_valid_ones() -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="unknown DOF 'elbow_joint'.*elbow_flex_joint"):
        scpcore.Model("fetch", None, dofs=["elbow_joint"])
    with pytest.raises(scpcore.InvalidArgumentError, match="unknown DOF 'hip'"):
        scpcore.Model("fetch", None).dof_index("hip")


def test_unknown_robots_scenes_and_missing_files_are_named() -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="unknown robot 'r2d2'.*fetch"):
        scpcore.Model("r2d2", None)
    with pytest.raises(scpcore.InvalidArgumentError, match="/no/such/room.json"):
        scpcore.Model("fetch", "/no/such/room.json")


def test_a_robot_file_no_loader_reads_is_named_with_the_extensions_known(tmp_path: Path) -> None:
    assert scpcore.assets.robot_extensions()[0] == ".urdf"
    assert {"fetch", "jackrabbot"} <= set(scpcore.assets.bundled_robots())
    robot = write(tmp_path / "robot.unknown_format", scpcore.assets.robot_path("fetch").read_text())
    with pytest.raises(scpcore.InvalidArgumentError, match=r"no loader for its extension \(known: \.urdf"):
        scpcore.Model(robot, None)


def test_a_scene_with_a_bad_field_is_named_by_its_path(tmp_path: Path) -> None:
    scene = write(tmp_path / "bad.json", '{"schema": "scpcore-scene/1", "elements": [{"name": "x", '
                  '"category": "object", "mass": 1, "pos": [0, 0], "parts": [{"shape": "sphere", "radius": 0.1}]}]}')
    with pytest.raises(scpcore.ParseError, match=r"bad.json: elements\[0\].pos: expected 3 numbers"):
        scpcore.Model("fetch", scene)


def test_nan_infinite_and_out_of_range_actions_are_rejected(apartment: scpcore.Model) -> None:
    world = scpcore.World(apartment)
    before = world.get_state()
    for value, message in ((np.nan, "not finite"), (np.inf, "not finite"), (1.5, r"outside \[-1, 1\]")):
        actions = np.zeros(10)
        actions[4] = value
        with pytest.raises(scpcore.InvalidArgumentError, match=rf"actions\[4\] \(shoulder_lift_joint\).*{message}"):
            world.step(actions)
    assert world.get_state() == before  # nothing was simulated


def test_a_wrong_action_length_or_shape_is_rejected(apartment: scpcore.Model) -> None:
    world = scpcore.World(apartment)
    with pytest.raises(scpcore.InvalidArgumentError, match=r"expected shape \(10,\)"):
        world.step(np.zeros(9))
    with pytest.raises(scpcore.InvalidArgumentError, match=r"expected shape \(10,\)"):
        world.step(np.zeros((2, 5)))
    with pytest.raises(scpcore.InvalidArgumentError, match="actions"):
        world.step(["fast"] * 10)


def test_output_buffers_of_the_wrong_dtype_or_shape_are_rejected(apartment: scpcore.Model) -> None:
    world, renderer = scpcore.World(apartment), scpcore.Renderer(apartment)
    with pytest.raises(scpcore.InvalidArgumentError, match="dtype uint8"):
        renderer.render(world, out=np.zeros((128, 128, 3), np.float32))
    with pytest.raises(scpcore.InvalidArgumentError, match=r"shape \(128, 128, 3\)"):
        renderer.render(world, out=np.zeros((128, 128), np.uint8))
    with pytest.raises(scpcore.InvalidArgumentError, match="C-contiguous"):
        renderer.render(world, out=np.zeros((128, 128, 3, 2), np.uint8)[..., 0])
    with pytest.raises(scpcore.InvalidArgumentError, match="dtype int32"):
        renderer.render(world, body_ids=np.zeros((128, 128), np.int64))


def test_truncated_corrupt_and_foreign_states_are_refused(apartment: scpcore.Model) -> None:
    world = scpcore.World(apartment)
    good = world.sample_start(1)
    with pytest.raises(scpcore.StateError, match="expected .* bytes"):
        world.set_state(good[:-16])
    with pytest.raises(scpcore.StateError, match="bad magic"):
        world.set_state(b"\x00" * len(good))
    corrupt = bytearray(good)
    corrupt[40:48] = np.array([np.nan]).tobytes()
    with pytest.raises(scpcore.StateError, match="checksum"):
        world.set_state(bytes(corrupt))
    foreign = scpcore.World(scpcore.Model("fetch", None)).get_state()
    with pytest.raises(scpcore.StateError, match="another model"):
        world.set_state(foreign)
    with pytest.raises(scpcore.InvalidArgumentError, match="expected bytes"):
        world.set_state("not a state")  # type: ignore[arg-type]
    assert world.get_state() == good  # the refused states changed nothing


def test_an_unknown_gl_backend_name_is_rejected(apartment: scpcore.Model) -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="backend"):
        scpcore.Renderer(apartment, backend="directx")
    with pytest.raises(scpcore.InvalidArgumentError, match="width and height"):
        scpcore.Renderer(apartment, width=0)


SURVIVAL_SCRIPT = """
import pathlib, tempfile, numpy as np, scpcore
folder = pathlib.Path(tempfile.mkdtemp())
(folder / "junk.stl").write_text("not a mesh")
fetch = scpcore.assets.robot_path("fetch").read_text()
(folder / "mesh.urdf").write_text(fetch.replace('<sphere radius="0.03"/>', '<mesh filename="junk.stl"/>', 1))
(folder / "gone.urdf").write_text(fetch.replace('<sphere radius="0.03"/>', '<mesh filename="gone.obj"/>', 1))
(folder / "scene.json").write_text('{"schema": "scpcore-scene/1", "elements": [{"name": 3}]}')
model = scpcore.Model("fetch", None)
world = scpcore.World(model)
attempts = [
    lambda: scpcore.Model(folder / "mesh.urdf", None),
    lambda: scpcore.Model(folder / "gone.urdf", None),
    lambda: scpcore.Model("fetch", folder / "scene.json"),
    lambda: scpcore.Model("fetch", None, camera_link="nose"),
    lambda: scpcore.Model("/nonexistent.urdf", None),
    lambda: scpcore.Model("fetch", None, dofs=["nope"]),
    lambda: world.step(np.full(10, np.nan)),
    lambda: world.step(np.zeros(3)),
    lambda: world.set_state(b"garbage"),
    lambda: world.set_state(world.get_state()[:-1]),
    lambda: scpcore.Renderer(model, width=-5),
    lambda: world.body_pose(10**6),
    lambda: world.sample_start(-1),
]
for attempt in attempts:
    try:
        attempt()
    except scpcore.ScpError:
        pass
    else:
        raise SystemExit("an invalid input was accepted")
world.step(np.zeros(10))
print("survived", len(attempts))
"""


def test_the_process_survives_every_bad_input() -> None:
    result = subprocess.run([sys.executable, "-c", SURVIVAL_SCRIPT], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "survived 13"
