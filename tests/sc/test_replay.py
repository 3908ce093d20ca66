"""The reference-run machinery (runs.reference, sc.replay): which experiments a replay samples, how differences
are named, and that a replay catches a changed record, a changed physics option and a changed verdict, naming the
reference, the experiment and what differed."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
import scpcore
from scpcore.runs.reference import differences, read_reference, sample_units
from scpcore.sc.replay import check_verdicts, pin, recompute, replay
from scpcore.sc.run import RunParameters, ScpRun

SMALL = RunParameters.of(features="pixel", trials=4, length=4, seed=7, control="empty",
                         dofs=["r_wheel_joint", "shoulder_pan_joint", "wrist_flex_joint"])


@pytest.fixture(scope="module")
def small_reference(tmp_path_factory: pytest.TempPathFactory) -> Path:
    directory = tmp_path_factory.mktemp("reference") / "small"
    ScpRun(directory, SMALL, progress=False).run()
    pin(directory, "a small test run", {"commit": "test", "tree_clean": True})
    return directory


@pytest.fixture
def copy_of(small_reference: Path, tmp_path: Path) -> Path:
    directory = tmp_path / "copy"
    shutil.copytree(small_reference, directory)
    return directory


def rewrite_log(directory: Path, change) -> None:
    path = directory / "experiments.jsonl"
    lines = [json.loads(line) for line in path.read_text().splitlines()]
    change(lines)
    path.write_text("".join(json.dumps(line) + "\n" for line in lines))


def test_the_sample_covers_every_group_with_at_least_the_fraction_and_the_minimum_and_is_fixed() -> None:
    groups = {dof: [(trial, dof) for trial in range(40)] for dof in range(10)}
    sample = sample_units(groups, seed=3)
    assert len(sample) == 40 and {dof for _, dof in sample} == set(range(10))
    assert sample == sample_units(groups, seed=3) and sample != sample_units(groups, seed=4)
    assert len(sample_units(groups, seed=3, fraction=0.25)) == 100  # ceil(0.25 x 40) per DOF
    few = {dof: [(trial, dof) for trial in range(3)] for dof in range(2)}
    assert len(sample_units(few)) == 6  # fewer than the minimum: all of them
    with pytest.raises(scpcore.InvalidArgumentError, match="none of them empty"):
        sample_units({0: []})


def test_differences_name_the_path_and_compare_numbers_within_the_tolerance() -> None:
    expected = {"a": [1, 2.0, {"b": "x"}], "c": True, "d": float("nan")}
    assert differences(expected, {"a": [1, 2.0 + 1e-13, {"b": "x"}], "c": True, "d": float("nan")},
                       tolerance=1e-12) == []
    found = differences(expected, {"a": [1, 2.5, {"b": "y"}], "c": 1, "e": 0})
    assert found == ["a[1]: expected 2.0, got 2.5 (difference +0.5)", 'a[2].b: expected "x", got "y"',
                     "c: expected true, got 1", "d: expected NaN, missing", "e: not expected, got 0"]


def test_a_reference_replays_and_recomputes_to_what_it_pinned(small_reference: Path) -> None:
    pinned = read_reference(small_reference)
    assert pinned["kind"] == "scp" and not (small_reference / "scp.json").exists()
    assert sorted(p.name for p in small_reference.iterdir()) == ["calibration.json", "experiments.jsonl",
                                                                  "reference.json", "run.json"]
    check_verdicts(small_reference)
    findings = replay(small_reference, threads=2)
    assert findings.units_replayed == findings.units_total == 2 * 4 * 3  # scene and control: fewer than 40
    assert findings.measures["largest_distance_difference"] == 0.0
    logged = [json.loads(line) for line in (small_reference / "experiments.jsonl").read_text().splitlines()]
    assert all(len(r["state_digests"]) == 2 for line in logged for r in line["records"] + line["control"]["records"])


def test_a_changed_end_state_is_named_with_the_reference_the_experiment_and_the_field(copy_of: Path) -> None:
    def change(lines):
        lines[2]["records"][1]["state_digests"][0] = "0" * 32
        lines[1]["control"]["records"][0]["contacts"][0][0][4] *= 1 + 1e-12

    rewrite_log(copy_of, change)
    with pytest.raises(scpcore.ReplayMismatchError) as raised:
        replay(copy_of, threads=2)
    message = str(raised.value)
    assert "reference 'copy': 2 of 24 replayed experiments differ" in message
    assert "trial 2, DOF shoulder_pan_joint (scene world):\n    state_digests[0]: expected \"0000" in message
    assert "trial 1, DOF r_wheel_joint (control world):\n    contacts[0][0][4]: expected" in message


def test_a_changed_physics_option_fails_the_replay_naming_the_model_and_the_experiments(copy_of: Path) -> None:
    stored = json.loads((copy_of / "run.json").read_text())
    stored["parameters"]["solver"] = "direct"  # the physics the replay now runs differs from the run's
    (copy_of / "run.json").write_text(json.dumps(stored))
    with pytest.raises(scpcore.ReplayMismatchError) as raised:
        replay(copy_of, threads=2)
    message = str(raised.value)
    assert "setup: the model's fingerprint is" in message and "physics option changed" in message
    assert "state_digests" in message and "trial 0, DOF r_wheel_joint (scene world)" in message


def test_a_changed_verdict_is_named_by_its_path(copy_of: Path) -> None:
    data = json.loads((copy_of / "reference.json").read_text())
    data["verdicts"]["dofs"][0]["commuting"] += 1
    (copy_of / "reference.json").write_text(json.dumps(data))
    with pytest.raises(scpcore.ReplayMismatchError, match=r"reference 'copy': 1 pinned verdicts differ .*\n"
                                                           r"  dofs\[0\]\.commuting: expected"):
        check_verdicts(copy_of)


def test_a_recomputation_of_fewer_trials_is_the_analysis_of_those_trials(small_reference: Path) -> None:
    two = recompute(small_reference, trials=2)
    assert two.trials == 2 and [e.trials for e in two.estimates] == [2, 2, 2]
    with pytest.raises(scpcore.ScpIOError, match="no finished trial"):
        recompute(small_reference, trials=0)


def test_a_recomputation_of_some_dofs_analyses_their_records_alone_in_the_order_given(small_reference: Path) -> None:
    whole = {e.name: e for e in recompute(small_reference).estimates}
    some = recompute(small_reference, dofs=["wrist_flex_joint", "r_wheel_joint"])
    assert some.dof_names == ["wrist_flex_joint", "r_wheel_joint"]
    for estimate in some.estimates:
        assert (estimate.commuting, estimate.trials, estimate.scp) == (
            whole[estimate.name].commuting, whole[estimate.name].trials, whole[estimate.name].scp)
    assert [row["dof"] for row in some.analysis["control"]["dofs"]] == some.dof_names
    with pytest.raises(scpcore.InvalidArgumentError, match=r"dofs: \['elbow_flex_joint'\] not among the run's DOFs"):
        recompute(small_reference, dofs=["elbow_flex_joint"])


def test_the_command_line_replays_a_run_and_exits_1_naming_what_differs(small_reference: Path, copy_of: Path,
                                                                         capsys: pytest.CaptureFixture[str]) -> None:
    from scpcore.cli import main

    assert main(["replay", str(small_reference), "--threads", "2"]) == 0
    printed = capsys.readouterr().out
    assert "every pinned verdict recomputed from the records as pinned" in printed
    assert "24 of 24 experiments replayed, each as logged" in printed and "largest distance difference 0" in printed
    rewrite_log(copy_of, lambda lines: lines[0]["records"][2].update(cause="moved object"))
    assert main(["replay", str(copy_of), "--threads", "2"]) == 1
    assert "trial 0, DOF wrist_flex_joint (scene world):\n    cause: expected \"moved object\"" in capsys.readouterr().err
    assert main(["replay", str(copy_of.parent)]) == 2
    assert "holds no SCP run (experiments.jsonl) and no discovery run" in capsys.readouterr().err


def test_a_model_that_changed_fails_the_replay_even_where_every_experiment_is_as_logged() -> None:
    from scpcore.runs.reference import ReplayFindings

    findings = ReplayFindings("r", units_total=4, units_replayed=4)
    findings.check_fingerprint({"resolved": {"model_fingerprint": "aaaa"}}, "aaaa")
    findings.raise_if_any()  # the same model, nothing differs
    findings.check_fingerprint({"resolved": {"model_fingerprint": "aaaa"}}, "bbbb")
    with pytest.raises(scpcore.ReplayMismatchError, match=r"reference 'r': its 4 replayed experiments are as logged, "
                                                           r"but the model .*\n  setup: the model's fingerprint is bbbb"):
        findings.raise_if_any()


def test_a_run_replayed_under_its_own_physics_gives_its_logged_distances_and_under_other_physics_other_ones(
        small_reference: Path) -> None:
    from scpcore.sc.replay import replay_sample, replay_under

    sample = replay_sample(small_reference)
    assert len({dof for _, dof in sample}) == 3 and len(sample) == 3  # one experiment per DOF
    logged = {(r["trial"], r["dof_name"]): r["distance"] for t in
              (json.loads(line) for line in (small_reference / "experiments.jsonl").read_text().splitlines())
              for r in t["records"]}
    same = replay_under(small_reference, sample)
    scene = [d for d in same if d.world == "scene"]
    assert len(scene) == 3 and len(same) == 6  # the control world too
    assert all(d.distance == pytest.approx(logged[(d.trial, d.dof)], abs=1e-9) for d in scene)
    coarser = replay_under(small_reference, sample, physics_dt=1 / 80, steps_per_action=8)
    assert [d.distance for d in coarser] != [d.distance for d in same]
