"""The scp-bench command line: the main job renders the head-camera view and reports what it loaded."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

from PIL import Image
from scpcore import cli


def test_view_writes_the_camera_png_and_reports_the_engine(tmp_path: Path, capsys) -> None:
    out = tmp_path / "view.png"
    assert cli.main(["view", "--out", str(out), "--seed", "2"]) == 0
    printed = capsys.readouterr().out
    assert Image.open(out).size == (128, 128)
    assert "10 DOFs" in printed and "torso_lift_joint" in printed
    assert "movable objects" in printed and "furniture" in printed
    assert "llvmpipe" in printed or "GL " in printed


def test_view_reports_bad_input_as_an_error_message(tmp_path: Path, capsys) -> None:
    assert cli.main(["view", "--robot", str(tmp_path / "missing.urdf"), "--out", str(tmp_path / "x.png")]) == 2
    assert "missing.urdf" in capsys.readouterr().err


def test_the_console_script_is_installed() -> None:
    script = shutil.which("scp-bench") or str(Path(sys.executable).parent / "scp-bench")
    assert Path(script).exists(), "scp-bench is not installed next to this Python or on PATH"
    result = subprocess.run([script, "--help"], capture_output=True, text=True)
    assert result.returncode == 0 and "view" in result.stdout


def test_bench_runs_the_engine_side_and_writes_its_figures(tmp_path: Path, capsys) -> None:
    out = tmp_path / "bench.json"
    assert cli.main(["bench", "--systems", "scpcore", "--experiments", "2", "--rounds", "1", "--json", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "scpcore 1 thread" in printed and "experiments/s" in printed
    import json

    figures = json.loads(out.read_text())
    assert figures["experiments"] == 2 and figures["experiments_per_s"]["scpcore 1 thread"] > 0
    assert set(figures["scpcore_stage_ms"]) >= {"restore", "physics", "render"}


def test_a_bad_value_is_refused_in_one_line_before_any_work(tmp_path: Path, capsys) -> None:
    out = tmp_path / "run"
    assert cli.main(["run", "--threshold", "inf", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "threshold (--threshold): expected a finite number >= 0, got inf" in err
    assert not out.exists()


def test_a_missing_optional_extra_is_named_in_one_line(monkeypatch, capsys) -> None:
    def needs_mujoco(arguments: list[str]) -> int:
        raise ModuleNotFoundError("No module named 'mujoco'", name="mujoco")

    monkeypatch.setattr(cli, "command_bench", needs_mujoco)
    assert cli.main(["bench"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "optional extra 'bench' (module mujoco is not installed)" in err
    assert "pip install '.[bench]'" in err


def test_rl_with_a_missing_scp_file_is_refused_and_writes_nothing(tmp_path: Path, capsys) -> None:
    out = tmp_path / "rl"
    assert cli.main(["rl", "--quick", "--scp", str(tmp_path / "missing.json"), "--out", str(out)]) == 2
    assert "scp (--scp): no scp.json at" in capsys.readouterr().err
    assert not out.exists()


def test_compare_checks_every_runs_scene_before_running_the_first(tmp_path: Path, capsys) -> None:
    out = tmp_path / "compare"
    assert cli.main(["compare", "--runs", "fetch:apartment", f"fetch:{tmp_path / 'missing.json'}", "--trials", "2",
                     "--features", "pixel", "--out", str(out)]) == 2
    assert "missing.json" in capsys.readouterr().err
    assert not (out / "fetch_apartment").exists()
