"""SCP runs: the identity permutation, results written as they come, resume after a kill, outputs, errors."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import scpcore
from scipy import stats
from scpcore.distances import PixelDistance, Vgg16Distance
from scpcore.engine.binding import ffi
from scpcore.sc.experiment import ExperimentRunner, sample_sequence
from scpcore.sc.report import redraw_figures
from scpcore.sc.run import RunParameters, ScpRun

FAST = dict(features="pixel", trials=5, length=4, dofs=["shoulder_pan_joint", "wrist_flex_joint"], seed=3)


def test_the_identity_permutation_commutes_with_distance_exactly_zero(apartment: scpcore.Model) -> None:
    runner = ExperimentRunner(apartment)
    start = runner.start(0, 0)
    for dof in (0, 4, 9):
        values, _ = sample_sequence(0, 0, dof, 10)
        record, a, b = runner.compare(start, dof, values, np.arange(10))
        assert record.identical_images and record.state_commutes
        assert Vgg16Distance(precision="fp32").distances(a[None], b[None])[0] == 0.0
        assert PixelDistance().distances(a[None], b[None])[0] == 0.0


@pytest.mark.parametrize("length", [3, 4])
def test_sampled_permutations_are_uniform_over_the_non_identity_ones(length: int) -> None:
    counts: dict[tuple[int, ...], int] = {}
    others = math.factorial(length) - 1
    for trial in range(100 * others):
        _, permutation = sample_sequence(11, trial, trial % 7, length)
        counts[tuple(permutation.tolist())] = counts.get(tuple(permutation.tolist()), 0) + 1
    assert tuple(range(length)) not in counts and len(counts) == others
    assert stats.chisquare(list(counts.values())).pvalue > 1e-3


def test_sampled_permutations_are_never_the_identity() -> None:
    for trial in range(50):
        values, permutation = sample_sequence(1, trial, 0, 2)
        assert permutation.tolist() == [1, 0]
        assert np.all(np.abs(values) <= 1.0)


def summary_numbers(directory: Path) -> tuple[list, list]:
    summary = json.loads((directory / "scp.json").read_text())
    return summary["dofs"], summary["experiments"]


def test_a_run_writes_its_outputs_and_every_distance(tmp_path: Path) -> None:
    result = ScpRun(tmp_path / "run", RunParameters.of(**FAST), progress=False).run()
    for name in ("scp.json", "scp.csv", "scp.png", "sweep.png", "experiments.jsonl", "calibration.json"):
        assert (tmp_path / "run" / name).is_file(), name
    dofs, experiments = summary_numbers(tmp_path / "run")
    assert [d["name"] for d in dofs] == FAST["dofs"]
    assert all(len(d["distances"]) == FAST["trials"] for d in dofs)
    assert len(experiments) == FAST["trials"] * 2
    summary = result.summary
    assert summary["weights"] == {"kind": "none"} and summary["software"]["scpcore"] == scpcore.__version__
    assert summary["software"]["cpu"] and "torch_cpu_capability" in summary["software"]
    # run.json records every option the model was made with, read from the C struct (defaults included).
    recorded = json.loads((tmp_path / "run" / "run.json").read_text())["model_options"]
    assert list(recorded) == [name for name, _ in ffi.typeof("scp_model_options").fields]
    assert recorded["generalized_softness"] == 1e-3 and recorded["solver"] == "sequential_impulse"
    assert recorded["robot_path"] == "assets/robots/fetch.urdf" and summary["model_options"] == recorded
    # The figures drawn again from scp.json alone are the run's own, byte for byte.
    drawn = {name: (tmp_path / "run" / name).read_bytes() for name in ("scp.png", "sweep.png")}
    for name in drawn:
        (tmp_path / "run" / name).unlink()
    redraw_figures(tmp_path / "run")
    assert {name: (tmp_path / "run" / name).read_bytes() for name in drawn} == drawn
    assert len(summary["sweep"]) == 11 and summary["sweep"][-1] / summary["sweep"][0] == pytest.approx(100.0)
    stability = summary["sweep_stability"]
    assert len(stability["tau_vs_default"]) == 11 and stability["thresholds"] == summary["sweep"]
    csv_lines = (tmp_path / "run" / "scp.csv").read_text().splitlines()
    assert csv_lines[0].startswith("dof,trials,commuting,scp,ci95_low,ci95_high,state_scp")
    assert len(csv_lines) == 3


def test_a_trial_log_records_each_trial_once_across_reopening(tmp_path: Path) -> None:
    """A unit rerun after its actor was presumed lost hands in a second result: the log keeps the first."""
    from scpcore.runs.files import TrialLog, read_trial_log

    path = tmp_path / "trials.jsonl"
    with TrialLog(path, []) as log:
        assert log.record({"trial": 4, "value": "first"})
        assert not log.record({"trial": 4, "value": "rerun"})
        assert log.record({"trial": 1, "value": "first"})
    with TrialLog(path, read_trial_log(path)) as log:  # as a resumed run opens it
        assert not log.record({"trial": 1, "value": "rerun"})
        assert log.record({"trial": 2, "value": "first"})
    assert {t: d["value"] for t, d in read_trial_log(path).items()} == {4: "first", 1: "first", 2: "first"}
    assert path.read_text().count("\n") == 3


@pytest.mark.slow  # a killed and a whole run, 45 s
def test_resume_after_a_kill_gives_the_uninterrupted_result(tmp_path: Path) -> None:
    reference = tmp_path / "reference"
    ScpRun(reference, RunParameters.of(**FAST), progress=False).run()

    interrupted = tmp_path / "interrupted"
    command = [sys.executable, "-m", "scpcore.cli", "run", "--features", "pixel", "--trials", "5", "--length", "4",
               "--dofs", "shoulder_pan_joint,wrist_flex_joint", "--seed", "3", "--out", str(interrupted)]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    log = interrupted / "experiments.jsonl"
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline and (not log.exists() or log.read_text().count("\n") < 2):
        time.sleep(0.05)
    process.send_signal(signal.SIGKILL)
    process.wait()
    finished = log.read_text().count("\n")
    assert 2 <= finished < 5, "the kill must land mid-run for this test to mean anything"
    assert not (interrupted / "scp.json").exists()

    resumed = subprocess.run(command[:-2] + ["--out", str(interrupted), "--resume"], capture_output=True, text=True,
                             timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    assert summary_numbers(interrupted) == summary_numbers(reference)
    assert log.read_text().count("\n") == 5  # nothing repeated, nothing lost


def test_a_run_refuses_to_overwrite_and_resume_needs_a_run(tmp_path: Path) -> None:
    ScpRun(tmp_path / "run", RunParameters.of(**{**FAST, "trials": 1}), progress=False).run()
    with pytest.raises(scpcore.InvalidArgumentError, match="already holds a run"):
        ScpRun(tmp_path / "run", RunParameters.of(**FAST))
    with pytest.raises(scpcore.InvalidArgumentError, match="holds no run"):
        ScpRun(tmp_path / "empty", resume=True)


def test_a_resume_whose_setup_changed_is_refused_naming_the_field_unless_forced(tmp_path: Path) -> None:
    directory = tmp_path / "run"
    ScpRun(directory, RunParameters.of(**{**FAST, "trials": 1}), progress=False).run()
    run_file = directory / "run.json"
    stored = json.loads(run_file.read_text())
    pinned = dict(stored["resolved"])
    assert pinned["model_fingerprint"] and pinned["gl_renderer"] and pinned["scpcore_version"] == scpcore.__version__
    stored["resolved"]["gl_renderer"] = "another renderer"  # as if resumed on a machine with another GL
    run_file.write_text(json.dumps(stored))
    with pytest.raises(scpcore.ProvenanceError, match="gl_renderer was 'another renderer'"):
        ScpRun(directory, resume=True, progress=False).run()
    ScpRun(directory, resume=True, force=True, progress=False).run()
    overrides = json.loads(run_file.read_text())["overrides"]
    assert overrides[0]["changes"] == [{"field": "gl_renderer", "was": "another renderer",
                                        "now": pinned["gl_renderer"]}]
    with pytest.raises(scpcore.InvalidArgumentError, match="--force only applies to --resume"):
        ScpRun(tmp_path / "other", RunParameters.of(**FAST), force=True)


def test_an_unwritable_output_directory_is_a_clear_error(tmp_path: Path) -> None:
    blocked = tmp_path / "file"
    blocked.write_text("not a directory")
    with pytest.raises(scpcore.ScpIOError, match="cannot write to output directory"):
        ScpRun(blocked / "run", RunParameters.of(**FAST))


def test_a_run_with_a_bad_robot_scene_dof_or_weights_file_writes_nothing(tmp_path: Path) -> None:
    for change, error in (({"robot": str(tmp_path / "missing.urdf")}, scpcore.InvalidArgumentError),
                          ({"scene": str(tmp_path / "missing.json")}, scpcore.InvalidArgumentError),
                          ({"dofs": ["no_such_joint"]}, scpcore.InvalidArgumentError),
                          ({"features": "vgg16", "vgg_weights": str(tmp_path / "missing.pth")}, scpcore.ScpError)):
        with pytest.raises(error):
            ScpRun(tmp_path / "run", RunParameters.of(**{**FAST, **change}))
        assert not (tmp_path / "run").exists(), change


@pytest.mark.parametrize("change, message", [
    ({"trials": 0}, "trials"), ({"length": 1}, "length"), ({"features": "sift"}, "features"),
    ({"sweep": [1.0]}, "sweep"), ({"threshold": float("inf")}, r"threshold \(--threshold\): expected a finite"),
    ({"threshold": float("nan")}, "threshold"), ({"sweep": [0.1, float("inf")]}, r"sweep \(--sweep\)"),
    ({"start_attempts": 0}, r"--start-attempts"), ({"joint_limit_margin_s": -1.0}, "--joint-limit-margin"),
    ({"starts": "nowhere"}, r"starts \(--starts\)"),
])
def test_bad_run_parameters_are_named(tmp_path: Path, change: dict, message: str) -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match=message):
        ScpRun(tmp_path / "run", RunParameters.of(**{**FAST, **change}))


@pytest.mark.slow  # 12 s: the test command's budget; the CLI's other tests stay in it
def test_the_command_line_run_prints_the_table(tmp_path: Path) -> None:
    from scpcore import cli

    out = tmp_path / "cli"
    result = subprocess.run([sys.executable, "-m", "scpcore.cli", "run", "--features", "pixel", "--trials", "2",
                             "--length", "3", "--dofs", "torso_lift_joint,r_wheel_joint", "--out", str(out)],
                            capture_output=True, text=True, timeout=300, env={**os.environ})
    assert result.returncode == 0, result.stderr
    assert "DOF" in result.stdout and "torso_lift" in result.stdout and "main cause" in result.stdout
    assert "drives paper, robot variant igibson" in result.stdout.splitlines()[0]  # the default, named
    assert "Drives: paper, robot variant igibson" in (out / "index.html").read_text()
    assert "2/2" in result.stderr and "trials" in result.stderr  # the progress bar, finished
    assert cli.main(["run", "--out", str(out), "--trials", "2"]) == 2  # refuses to overwrite, as an error message


def test_a_run_on_the_direct_solver_pins_it_and_its_model_in_run_json_and_an_unknown_solver_is_refused(
        tmp_path: Path) -> None:
    parameters = RunParameters.of(**{**FAST, "trials": 2, "solver": "direct"})
    result = ScpRun(tmp_path / "run", parameters, progress=False).run()
    assert result.summary["parameters"]["model"]["solver"] == "direct"
    pinned = json.loads((tmp_path / "run" / "run.json").read_text())
    assert pinned["parameters"]["model"]["solver"] == "direct"
    assert RunParameters.from_stored(pinned["parameters"]) == parameters
    direct = scpcore.Model("fetch", "apartment", dofs=FAST["dofs"], solver="direct", drives=parameters.model.drives)
    assert pinned["resolved"]["model_fingerprint"] == direct.fingerprint
    assert direct.fingerprint != scpcore.Model("fetch", "apartment", dofs=FAST["dofs"],
                                               drives=parameters.model.drives).fingerprint
    with pytest.raises(scpcore.InvalidArgumentError, match="solver"):
        RunParameters.of(**{**FAST, "solver": "pgs"}).validate()
