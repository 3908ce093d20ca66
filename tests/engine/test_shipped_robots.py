"""Robots as their packages ship them (hello-robot-stretch-urdf, pybullet_data's husky and r2d2; skipped where a
package is not installed, CI installs them) and the small URDFs that stand for them: loader defaults as model
warnings, the camera offset, and the start sampler's refusal."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path
from xml.etree import ElementTree

import pytest
import scpcore
from scpcore.sc.run import RunParameters, ScpRun
from robot_files import INERTIA
from scpcore.engine.starts import StartSamplingError

# A mobile base whose camera link sits at the base's centre (inside its box) and a link on a fixed joint at the
# pose an offset gives: the offset view and that link's view are one camera.
OFFSET = (0.3, 0.05, 0.4, 0.0, 0.2, 0.1)
OFFSET_BOX_ROBOT = f"""<robot name="offset_box">
  <link name="base"><inertial><origin xyz="0 0 0.15"/><mass value="20"/>{INERTIA}</inertial>
    <visual><origin xyz="0 0 0.15"/><geometry><box size="0.5 0.4 0.3"/></geometry></visual>
    <collision><origin xyz="0 0 0.15"/><geometry><box size="0.5 0.4 0.3"/></geometry></collision></link>
  <link name="lens"/>
  <joint name="lens_joint" type="fixed"><parent link="base"/><child link="lens"/>
    <origin xyz="{OFFSET[0]} {OFFSET[1]} {OFFSET[2]}" rpy="{OFFSET[3]} {OFFSET[4]} {OFFSET[5]}"/></joint>
  <link name="flag"><inertial><mass value="0.5"/>{INERTIA}</inertial>
    <visual><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.05 0.05"/></geometry></visual></link>
  <joint name="flag_joint" type="revolute"><parent link="base"/><child link="flag"/><origin xyz="0.1 0 0.35"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="20" velocity="1"/></joint>
</robot>
"""


def stretch_urdfs() -> list[Path]:
    package = pytest.importorskip("stretch_urdf")
    return sorted(Path(package.__file__).parent.glob("*/*.urdf"))


def pybullet_data_path() -> Path:
    return Path(pytest.importorskip("pybullet_data").getDataPath())


def test_the_camera_offset_is_the_view_of_a_link_at_that_pose(tmp_path: Path) -> None:
    urdf = tmp_path / "offset_box.urdf"
    urdf.write_text(OFFSET_BOX_ROBOT)
    offset = scpcore.Model(urdf, "apartment", camera_link="base", camera_offset=OFFSET)
    linked = scpcore.Model(urdf, "apartment", camera_link="lens")
    plain = scpcore.Model(urdf, "apartment", camera_link="base")
    assert offset.camera_offset == OFFSET and plain.camera_offset == (0.0,) * 6
    views = []
    for model in (offset, linked, plain):
        world = scpcore.World(model)
        world.sample_start(3)
        with scpcore.Renderer(model) as renderer:
            views.append(renderer.render(world))
    assert views[0].tobytes() == views[1].tobytes()
    assert views[0].tobytes() != views[2].tobytes()
    with pytest.raises(scpcore.InvalidArgumentError, match="camera_offset"):
        scpcore.Model(urdf, None, camera_link="base", camera_offset=(0, 0, float("nan"), 0, 0, 0))
    with pytest.raises(scpcore.InvalidArgumentError, match="camera_offset: expected"):
        scpcore.Model(urdf, None, camera_link="base", camera_offset=(1, 2, 3))


@pytest.mark.slow  # 14 s: every URDF of the package (the test command's budget; CI runs it)
def test_every_urdf_of_the_stretch_package_loads_with_its_defaults_named() -> None:
    urdfs = stretch_urdfs()
    assert len(urdfs) == 13
    for urdf in urdfs:
        model = scpcore.Model(urdf, "apartment", camera_link="camera_link")
        assert model.dof_names[:3] == ["joint_right_wheel", "joint_left_wheel", "joint_lift"], urdf.name
        assert len(model.dof_names) >= 10, urdf.name
        assert any("continuous joint 'joint_right_wheel' has no <limit>" in w for w in model.warnings), urdf.name
        assert any("an inertia that is not positive definite" in w for w in model.warnings), urdf.name
        # Every movable joint is a DOF or named in a warning that says why not (the fingers of some grippers).
        movable = [j.get("name") for j in ElementTree.parse(urdf).getroot().iter("joint") if j.get("type") != "fixed"]
        left_out = [j for j in movable if j not in model.dof_names]
        assert all(any(f"joint '{j}' is not a DOF" in w for w in model.warnings) for j in left_out), urdf.name


@pytest.mark.slow  # a Stretch run of 249 meshes, 45 s
def test_stretch_runs_an_scp_run_from_the_package_as_shipped(tmp_path: Path) -> None:
    urdf = next(u for u in stretch_urdfs() if u.name == "stretch_description_SE3_eoa_wrist_dw3_tool_sg3.urdf")
    result = ScpRun(tmp_path / "run", RunParameters.of(
        robot=str(urdf), camera_link="camera_link", trials=2, features="pixel", control="none"), progress=False).run()
    assert [e.name for e in result.estimates][:2] == ["joint_right_wheel", "joint_left_wheel"]
    assert all(e.trials == 2 for e in result.estimates)
    assert any("finger" in w for w in result.summary["model_warnings"])


def test_husky_refuses_its_xacro_template_at_the_expression_and_loads_once_expanded(tmp_path: Path) -> None:
    husky = pybullet_data_path() / "husky" / "husky.urdf"
    with pytest.raises(scpcore.ParseError, match=r"husky.urdf:97: <origin> attribute 'rpy' holds the xacro "
                                                 r"expression '\$\(optenv HUSKY_IMU_RPY.*run|expand it first"):
        scpcore.Model(husky, None, camera_link="base_link")
    beside = Path(sys.executable).parent / "xacro"  # installed into this environment, which may not be on PATH
    xacro = str(beside) if beside.exists() else shutil.which("xacro")
    if xacro is None:
        pytest.skip("xacro is not installed")
    expanded = tmp_path / "husky.urdf"
    expanded.write_text(subprocess.run([xacro, str(husky)], check=True, capture_output=True, text=True).stdout)
    (tmp_path / "meshes").symlink_to(husky.parent / "meshes")
    model = scpcore.Model(expanded, "apartment", camera_link="base_link", camera_offset=(0.5, 0, 0.4, 0, 0, 0))
    assert model.dof_names == ["front_left_wheel", "front_right_wheel", "rear_left_wheel", "rear_right_wheel"]
    assert not model.fixed_base and model.body_names[model.root_body_id] == "base_footprint"  # massless, fixed on
    assert sum("has no <limit>" in w for w in model.warnings) == 4
    result = ScpRun(tmp_path / "run", RunParameters.of(
        robot=str(expanded), camera_link="base_link", camera_offset=[0.5, 0, 0.4, 0, 0, 0], trials=3,
        features="pixel", control="none"), progress=False).run()
    assert len(result.estimates) == 4


@pytest.mark.slow  # 5000 refused draws and a run at margin 0, 17 s
def test_r2d2s_pinned_gripper_refusal_names_the_margin_option_and_the_run_seed_and_leaves_no_run(
        tmp_path: Path) -> None:
    r2d2 = pybullet_data_path() / "r2d2.urdf"
    out = tmp_path / "r2d2"
    parameters = RunParameters.of(robot=str(r2d2), camera_link="head", trials=2, features="pixel",
                                       control="none", seed=4)
    with pytest.raises(StartSamplingError) as refused:
        ScpRun(out, parameters, progress=False).run()
    message = str(refused.value)
    assert "DOF 'gripper_extension' has less range than twice the joint-limit margin" in message
    assert "(--joint-limit-margin 0)" in message and "most often 'gripper_pole' with 'head'" in message
    assert message.endswith("[a calibration view of run seed 4]")
    assert not out.exists()
    parameters.joint_limit_margin_s = 0.0
    result = ScpRun(out, parameters, progress=False).run()
    assert len(result.estimates) == 8


def test_the_view_command_takes_dofs_and_names_the_trial_it_could_not_start(tmp_path: Path, capsys) -> None:
    from scpcore.cli import main

    r2d2 = str(pybullet_data_path() / "r2d2.urdf")
    assert main(["view", "--robot", r2d2, "--camera-link", "head", "--out", str(tmp_path / "v.png")]) == 2
    assert "[trial 0 of run seed 0]" in capsys.readouterr().err
    assert main(["view", "--robot", r2d2, "--camera-link", "head", "--dofs", "head_swivel",
                 "--out", str(tmp_path / "v.png")]) == 0
    assert "1 DOFs" in capsys.readouterr().out


@pytest.mark.slow  # two runs in subprocesses, 40 s
def test_an_interrupted_run_stops_with_one_line_naming_the_resume_command(tmp_path: Path) -> None:
    out = tmp_path / "run"
    process = subprocess.Popen([sys.executable, "-m", "scpcore.cli", "run", "--trials", "12", "--features", "pixel",
                                "--control", "none", "--out", str(out)], stderr=subprocess.PIPE, text=True)
    log = out / "experiments.jsonl"
    for _ in range(600):  # up to 60 s for a first trial on a loaded machine
        if log.is_file() and log.read_bytes().count(b"\n") >= 1:
            break
        try:
            process.wait(0.1)
            break
        except subprocess.TimeoutExpired:
            pass
    process.send_signal(2)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    last = err.strip().splitlines()[-1]
    assert last.startswith("scp-bench: interrupted with ") and "Traceback" not in err
    assert last.endswith(f"continue with: scp-bench run --resume --out {out}")
    kept = log.read_bytes().count(b"\n")
    assert 1 <= kept < 12
    from scpcore.cli import main

    assert main(["run", "--resume", "--out", str(out)]) == 0  # the command it named goes on from there
    assert log.read_bytes().count(b"\n") == 12
