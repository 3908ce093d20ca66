"""The SCP-guided RL experiment (scpcore.rl) as a resumable run: its outputs, a resume that reruns nothing, and the
setup it pins (a resume on another setup is refused by name, as for the other runs)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import scpcore

pytest.importorskip("stable_baselines3")

from scpcore.rl.experiment import RlExperiment, RlParameters, random_subset, rl_setup, select_dofs  # noqa: E402


def scp_file(directory: Path, model: scpcore.Model) -> tuple[Path, dict[str, float]]:
    """A hand-written scp.json: five DOFs below SCP 1."""
    scp_values = dict(zip(model.dof_names, [0.1, 0.1, 1.0, 0.8, 0.9, 1.0, 0.95, 1.0, 1.0, 1.0]))
    path = directory / "scp.json"
    path.write_text(json.dumps({"threshold": 0.1, "dofs": [{"name": n, "scp": v} for n, v in scp_values.items()]}))
    return path, scp_values


def test_a_resumed_experiment_on_another_setup_is_refused_by_name_before_any_run(tmp_path: Path) -> None:
    model = scpcore.Model("fetch", "apartment")
    path, _ = scp_file(tmp_path, model)
    parameters = RlParameters.quick_version(steps=1024, envs=4, scp=str(path), threads=1)
    experiment = RlExperiment(tmp_path / "rl", parameters)
    experiment.pin(rl_setup(model), trials_done=0)
    stored = json.loads((tmp_path / "rl" / "run.json").read_text())
    assert stored["resolved"]["model_fingerprint"] == model.fingerprint
    stored["resolved"]["torch"] = "0.0.1"
    (tmp_path / "rl" / "run.json").write_text(json.dumps(stored))
    with pytest.raises(scpcore.ProvenanceError, match=r"torch was '0.0.1' when the run started"):
        RlExperiment(tmp_path / "rl", resume=True).run()
    assert not (tmp_path / "rl" / "runs.jsonl").exists()  # refused before the first PPO run
    with pytest.raises(scpcore.InvalidArgumentError, match="already holds a run"):
        RlExperiment(tmp_path / "rl", parameters)


@pytest.mark.slow  # about 2 minutes of PPO
def test_the_quick_rl_experiment_writes_its_outputs_and_resumes_without_rerunning(tmp_path: Path) -> None:
    model = scpcore.Model("fetch", "apartment")
    path, scp_values = scp_file(tmp_path, model)
    assert select_dofs(json.loads(path.read_text())) == [n for n, v in scp_values.items() if v < 1.0]
    assert random_subset(model.dof_names, 5, 3) == random_subset(model.dof_names, 5, 3)

    parameters = RlParameters.quick_version(steps=1024, envs=4, scp=str(path), threads=2)
    summary = RlExperiment(tmp_path / "rl", parameters).run()
    for name in ("rl.json", "rl.csv", "rl.png", "runs.jsonl", "run.json"):
        assert (tmp_path / "rl" / name).stat().st_size > 0, name
    assert summary["conditions"]["scp"] == [n for n, v in scp_values.items() if v < 1.0]
    assert all(len(dofs) == 5 for dofs in summary["conditions"]["random"].values())
    assert {c: summary["table"][c]["runs"] for c in ("all", "scp", "random")} == {"all": 2, "scp": 2, "random": 2}
    rows = (tmp_path / "rl" / "rl.csv").read_text().splitlines()
    assert len(rows) == 7 and rows[0].startswith("condition,seed,dofs,final_success,gain,auc")
    for run in summary["runs"]["all"].values():  # what the run learned over its first interval
        assert run["gain"] == pytest.approx(run["final_success"] - run["success_curve"][0])
    again = RlExperiment(tmp_path / "rl", resume=True).run()
    assert (tmp_path / "rl" / "runs.jsonl").read_text().count("\n") == 6  # nothing rerun
    assert again["table"]["all"]["auc"] == summary["table"]["all"]["auc"]
    assert json.loads((tmp_path / "rl" / "run.json").read_text())["resolved"] == rl_setup(model)
