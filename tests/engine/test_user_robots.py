"""A user's own robots: URDF meshes (binary STL, OBJ, package:// paths), fixed-base arms, the bundled JackRabbot,
and clear errors for robot files that cannot be used."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scpcore
from robot_files import TWO_JOINT_ARM, mesh_robot, write_binary_stl, write_obj
from scpcore.sc.run import RunParameters, ScpRun


def test_jackrabbot_has_its_nine_dofs_in_order_kinovas_arm_limits_and_its_head_camera() -> None:
    model = scpcore.Model("jackrabbot", "apartment")
    assert model.dof_names == ["left_wheel", "right_wheel", "pan_joint", "tilt_joint"] + \
        [f"m1n6s200_joint_{i}" for i in range(1, 6)]
    assert not model.fixed_base
    # Kinova's MICO limits (kinova-ros m1n6s200.xacro), not the 2000 N m placeholders; the head's public ones.
    limits = {d.name: (d.max_effort, d.max_velocity) for d in model.dofs}
    assert [limits[f"m1n6s200_joint_{i}"][0] for i in range(1, 6)] == [40, 80, 40, 20, 20]
    assert [limits[f"m1n6s200_joint_{i}"][1] for i in range(1, 6)] == [0.6283] * 3 + [0.8378] * 2
    assert limits["pan_joint"] == limits["tilt_joint"] == (60, 6.597)
    head = [model.dofs[model.dof_names.index(n)] for n in ("pan_joint", "tilt_joint")]
    assert all(model.camera_body_id in model.dof_links[model.dof_names.index(d.name)] for d in head)
    world = scpcore.World(model)
    world.reset()
    eyes = world.body_pose(model.camera_body_id)
    np.testing.assert_allclose(eyes[:3], [0.224, 0.0, 1.024], atol=2e-3)  # robots.md 3b, base at the origin
    np.testing.assert_allclose(np.abs(eyes[3:]), [0, 0, 0, 1], atol=1e-3)   # looking along +x, level


@pytest.mark.parametrize("kind", ["stl", "obj"])
def test_a_mesh_collider_holds_the_robot_at_the_mesh_height(tmp_path: Path, kind: str) -> None:
    mesh = (write_binary_stl if kind == "stl" else write_obj)(tmp_path / f"cube.{kind}", 0.1)
    urdf = tmp_path / "bot.urdf"
    urdf.write_text(mesh_robot(f'<mesh filename="{mesh.name}"/>', f'<mesh filename="{mesh.name}"/>'))
    model = scpcore.Model(urdf, None, camera_link="eye")
    world = scpcore.World(model)
    world.reset()
    for _ in range(10):
        world.step(np.zeros(1))
    # The cube's bottom (0.1 below its centre) rests on the floor top at z = 0: the hull collides.
    assert world.body_pose(1)[2] == pytest.approx(0.1, abs=3e-3)
    _, ids = scpcore.Renderer(model).render(world, body_ids=True)
    assert (ids == model.body_id("body")).sum() > 200  # the mesh is drawn


def test_mesh_scale_and_package_paths_are_honoured(tmp_path: Path) -> None:
    package = tmp_path / "my_robot_description"
    (package / "meshes").mkdir(parents=True)
    (package / "urdf").mkdir()
    write_obj(package / "meshes" / "cube.obj", 0.1)
    urdf = package / "urdf" / "bot.urdf"
    urdf.write_text(mesh_robot('<mesh filename="package://my_robot_description/meshes/cube.obj" scale="1 1 2"/>',
                               '<mesh filename="../meshes/cube.obj" scale="1 1 2"/>'))
    world = scpcore.World(scpcore.Model(urdf, None, camera_link="eye"))
    world.reset()
    for _ in range(10):
        world.step(np.zeros(1))
    assert world.body_pose(1)[2] == pytest.approx(0.2, abs=3e-3)  # z scaled by 2: half height 0.2


def test_unreadable_and_missing_meshes_are_named(tmp_path: Path) -> None:
    (tmp_path / "junk.stl").write_text("this is not a mesh")
    urdf = tmp_path / "bad.urdf"
    urdf.write_text(mesh_robot('<mesh filename="junk.stl"/>', '<box size="0.1 0.1 0.1"/>'))
    with pytest.raises(scpcore.ParseError, match=r"bad.urdf:\d+: link 'body': mesh 'junk.stl': cannot read mesh"):
        scpcore.Model(urdf, None, camera_link="eye")
    urdf.write_text(mesh_robot('<box size="0.1 0.1 0.1"/>', '<mesh filename="nowhere.obj"/>'))
    with pytest.raises(scpcore.ScpIOError, match=r"mesh 'nowhere.obj': cannot open mesh file '.*nowhere.obj'"):
        scpcore.Model(urdf, None, camera_link="eye")
    urdf.write_text(mesh_robot('<mesh filename="package://absent_pkg/m.stl"/>', '<box size="0.1 0.1 0.1"/>'))
    with pytest.raises(scpcore.ScpIOError, match="package 'absent_pkg' not found"):
        scpcore.Model(urdf, None, camera_link="eye")


def test_a_missing_camera_link_an_unknown_dof_and_no_actuated_joint_are_errors(tmp_path: Path) -> None:
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(TWO_JOINT_ARM)
    with pytest.raises(scpcore.InvalidArgumentError, match=r"camera link 'head' is not a link of .*arm.urdf"):
        scpcore.Model(urdf, None, camera_link="head")
    with pytest.raises(scpcore.InvalidArgumentError, match=r"unknown DOF 'elbow'.*movable joints: reach, turn"):
        scpcore.Model(urdf, None, camera_link="eye", dofs=["reach", "elbow"])
    frozen = tmp_path / "frozen.urdf"
    frozen.write_text(TWO_JOINT_ARM.replace('type="continuous"', 'type="fixed"'))
    with pytest.raises(scpcore.InvalidArgumentError, match="no actuated"):
        scpcore.Model(frozen, None, camera_link="eye")
    # After all that, a good model still loads in this process.
    assert scpcore.Model(urdf, None, camera_link="eye", dofs=["turn"]).dof_names == ["turn"]


def test_a_fixed_base_arm_stays_bolted_where_its_urdf_puts_it(tmp_path: Path, table_scene_path: Path) -> None:
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(TWO_JOINT_ARM)
    model = scpcore.Model(urdf, table_scene_path, camera_link="eye")
    assert model.fixed_base
    world = scpcore.World(model)
    for seed in range(3):
        world.sample_start(seed)
        for value in (1.0, -1.0, 0.5):
            world.step(np.array([value, -value]))
        np.testing.assert_allclose(world.body_pose(model.body_id("column")), [0, 0, 0, 0, 0, 0, 1], atol=1e-9)


def test_the_arm_joint_that_reaches_the_box_commutes_less(tmp_path: Path, table_scene_path: Path) -> None:
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(TWO_JOINT_ARM)
    parameters = RunParameters.of(robot=str(urdf), scene=str(table_scene_path), camera_link="eye", trials=40,
                                  seed=7, features="pixel", drives="urdf")  # the robot file's drives, tracked
    result = ScpRun(tmp_path / "run", parameters, progress=False).run()
    scp = {e.name: e for e in result.estimates}
    assert scp["turn"].scp == 1.0  # nothing in its reach: its sequences always end alike
    assert scp["reach"].scp < 0.9, scp["reach"]
    # Without the box both joints commute exactly (velocity motors integrate): the box makes the difference.
    assert scp["reach"].causes and set(scp["reach"].causes) == {"moved object"}, scp["reach"].causes
    reach = {row["dof"]: row for row in result.summary["control"]["dofs"]}["reach"]  # the empty control says so too
    assert reach["intrinsic"]["count"] == 0 and reach["reverse"]["count"] == 0
    assert reach["environmental"]["count"] == 40 - scp["reach"].commuting and reach["mcnemar"]["p"] < 0.05


def test_the_command_line_runs_a_user_urdf_with_its_camera_link_and_dofs(tmp_path: Path, table_scene_path: Path,
                                                                         capsys) -> None:
    from scpcore.cli import main

    urdf = tmp_path / "arm.urdf"
    urdf.write_text(TWO_JOINT_ARM)
    out = tmp_path / "run"
    assert main(["run", "--robot", str(urdf), "--camera-link", "eye", "--scene", str(table_scene_path),
                 "--dofs", "turn", "--trials", "2", "--features", "pixel", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "arm in table: 2 trials x 1 DOFs" in printed and "turn" in printed
    assert main(["run", "--robot", str(urdf), "--camera-link", "lens", "--out", str(tmp_path / "bad")]) == 2
    assert "camera link 'lens' is not a link" in capsys.readouterr().err
