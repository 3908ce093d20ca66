"""The SCP-guided RL experiment (scpcore.rl): how each condition picks its DOFs, the pre-registered statistics, and
the experiment as a resumable run (its outputs, a resume that reruns nothing, a resume on another setup refused by
name)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import scpcore

pytest.importorskip("stable_baselines3")
pytest.importorskip("sb3_contrib")

from scpcore.rl.experiment import RlExperiment, RlParameters, rl_setup  # noqa: E402
from scpcore.rl.learner import learner_class, train_and_evaluate  # noqa: E402
from scpcore.rl.report import summarise, verdicts  # noqa: E402
from scpcore.rl.selection import choose_conditions, gripper_speeds, random_subset, ranked  # noqa: E402

from rl_files import SCP_VALUES, scp_file  # noqa: E402


def test_each_condition_takes_its_k_dofs_by_its_own_rule_with_ties_broken_by_one_fixed_order() -> None:
    names = [f"d{i}" for i in range(10)]
    values = dict(zip(names, SCP_VALUES))
    assert ranked(values, names, 3, lowest=True) == ["d0", "d1", "d3"]
    highest = ranked(values, names, 3, lowest=False)  # five DOFs tie at 1.0: the fixed order picks three
    assert len(highest) == 3 and all(values[n] == 1.0 for n in highest)
    assert ranked(values, names, 3, lowest=False) == highest
    speeds = dict(zip(names, [0.0, 0.5, 0.1, 0.9, 0.2, 0.8, 0.3, 0.7, 0.4, 0.6]))
    chosen = choose_conditions(names, values, speeds, 3, seeds=4)
    assert chosen["kinematic"] == ["d3", "d5", "d7"] and chosen["all"] == names
    assert len({tuple(v) for v in chosen["random"].values()}) > 1  # a new subset per seed
    assert random_subset(names, 3, 2) == random_subset(names, 3, 2) == chosen["random"]["2"]


def test_the_gripper_speed_ranks_the_arm_above_the_wrist_roll(apartment: scpcore.Model) -> None:
    """The kinematic heuristic measured with the engine: rolling the wrist about the gripper's own axis barely
    moves the gripper link's origin; the shoulder swings it."""
    speeds = gripper_speeds(apartment, starts=3, first_seed=20, threads=2)
    assert set(speeds) == set(apartment.dof_names)
    assert speeds["shoulder_pan_joint"] > 5 * speeds["wrist_roll_joint"]
    assert speeds["shoulder_pan_joint"] > 0.1  # m/s


def record(condition: str, seed: int, success: list[float]) -> dict:
    return {"trial": seed, "condition": condition, "seed": seed, "dofs": ["d0"], "checkpoints": [1, 2],
            "eval_success": success, "auc": float(np.mean(success)), "seconds": 1.0}


def test_a_failed_gate_leaves_every_contrast_unread_and_a_passed_one_reads_the_tests() -> None:
    conditions = {c: ["d0"] for c in ("all", "scp_low", "scp_high", "kinematic")} | {"random": {"0": ["d0"]}}
    p = RlParameters.of(seeds=8)
    rng = np.random.default_rng(1)
    runs = []
    for seed in range(8):
        runs.append(record("all", seed, [0.5, 0.9]))
        runs.append(record("scp_low", seed, list(0.5 + 0.3 + rng.normal(0, 0.02, 2))))
        runs.append(record("scp_high", seed, list(0.5 + rng.normal(0, 0.02, 2))))
        runs.append(record("kinematic", seed, list(0.8 + rng.normal(0, 0.005, 2))))
        runs.append(record("random", seed, list(rng.uniform(0, 1, 2))))
    summary = summarise(p, conditions, runs)
    assert summary["gate"]["passed"] and summary["gate"]["final_success"] == pytest.approx(0.9)
    assert summary["verdicts"]["scp_low - scp_high"] == "better"
    assert summary["verdicts"]["scp_low - kinematic"] == "equivalent"
    assert summary["contrasts"]["scp_low - all"]["wilcoxon_p"] == pytest.approx(2 / 256)  # 8 of 8, exact
    failed = dict(summary["gate"], passed=False)
    assert set(verdicts(failed, summary["contrasts"]).values()) == {"inconclusive (the gate failed)"}


def test_the_verdicts_read_better_worse_equivalent_undecided_and_a_failed_gate_from_hand_made_runs() -> None:
    """The pre-registered reading on runs made by hand: scp_low far above scp_high (better), far below all
    (worse), within 0.01 of kinematic (equivalent), and against random's noise (undecided); the same runs with
    condition all below the gate read nothing."""
    conditions = {c: ["d0"] for c in ("all", "scp_low", "scp_high", "kinematic")} | {"random": {"0": ["d0"]}}
    p = RlParameters.of(seeds=8)
    rng = np.random.default_rng(3)

    def runs(all_success: float) -> list[dict]:
        made = []
        for seed in range(8):
            made.append(record("all", seed, [all_success, all_success]))
            made.append(record("scp_low", seed, list(0.6 + rng.normal(0, 0.01, 2))))
            made.append(record("scp_high", seed, list(0.2 + rng.normal(0, 0.01, 2))))
            made.append(record("kinematic", seed, list(0.6 + rng.normal(0, 0.005, 2))))
            made.append(record("random", seed, list(rng.uniform(0.1, 1.0, 2))))
        return made

    passed = summarise(p, conditions, runs(0.95))
    assert passed["gate"]["passed"]
    assert passed["verdicts"] == {"scp_low - all": "worse", "scp_low - scp_high": "better",
                                  "scp_low - kinematic": "equivalent", "scp_low - random": "undecided"}
    failed = summarise(p, conditions, runs(0.5))
    assert not failed["gate"]["passed"]
    assert set(failed["verdicts"].values()) == {"inconclusive (the gate failed)"}


@pytest.mark.slow  # SAC for two short runs
def test_a_failed_gate_read_first_runs_no_other_condition(tmp_path: Path) -> None:
    """gate_first: condition all runs for every seed, its gate is read, and below it nothing else runs."""
    from rl_files import SHORTEST

    path, _ = scp_file(tmp_path, RlParameters().make_model())
    parameters = RlParameters.quick_version(scp=str(path), threads=1, gate_first=True, gate_success=1.0,
                                            **{**SHORTEST, "eval_starts": 1})
    summary = RlExperiment(tmp_path / "rl", parameters).run()
    runs = [json.loads(line) for line in (tmp_path / "rl" / "runs.jsonl").read_text().splitlines()]
    assert sorted((r["condition"], r["seed"]) for r in runs) == [("all", 0), ("all", 1)]
    assert not summary["gate"]["passed"]
    assert set(summary["verdicts"].values()) == {"inconclusive (the gate failed)"}
    assert summary["table"]["scp_low"]["runs"] == 0


def test_a_resumed_experiment_on_another_setup_is_refused_by_name_before_any_run(tmp_path: Path) -> None:
    model = RlParameters().make_model()  # the experiment's own: the robot file's drives, the task's solver
    path, _ = scp_file(tmp_path, model)
    parameters = RlParameters.quick_version(scp=str(path))
    experiment = RlExperiment(tmp_path / "rl", parameters)
    experiment.pin(rl_setup(model), trials_done=0, model_options=model.options)
    stored = json.loads((tmp_path / "rl" / "run.json").read_text())
    assert stored["resolved"]["model_fingerprint"] == model.fingerprint
    stored["resolved"]["torch"] = "0.0.1"
    (tmp_path / "rl" / "run.json").write_text(json.dumps(stored))
    with pytest.raises(scpcore.ProvenanceError, match=r"torch was '0.0.1' when the run started"):
        RlExperiment(tmp_path / "rl", resume=True).run()
    assert not (tmp_path / "rl" / "runs.jsonl").exists()  # refused before the first run
    with pytest.raises(scpcore.InvalidArgumentError, match="already holds a run"):
        RlExperiment(tmp_path / "rl", parameters)
    with pytest.raises(scpcore.InvalidArgumentError, match="k: expected 1 <= k < 10"):
        RlExperiment(tmp_path / "other", RlParameters.quick_version(k=10))


def test_learner_options_out_of_range_are_refused_by_name() -> None:
    for changes, message in ((dict(algorithm="ppo"), "algorithm: expected one of sac, tqc with library 'sb3', got "
                                                     "'ppo'"),
                             (dict(algorithm="crossq"), "algorithm: expected one of sac, tqc with library 'sb3'"),
                             (dict(library="rllib"), "library: expected one of sb3, sbx, got 'rllib'"),
                             (dict(envs_per_learner=0), "envs_per_learner: at least 1, got 0"),
                             (dict(envs_per_learner=32), r"learning_starts: expected more than an episode per "
                                                        r"environment \(50 x 32 steps\)"),
                             (dict(tau=0.0), "tau: expected 0 < tau <= 1"),
                             (dict(n_critics=0), "n_critics and gradient_steps: at least 1"),
                             (dict(gradient_steps=0), "n_critics and gradient_steps: at least 1")):
        with pytest.raises(scpcore.InvalidArgumentError, match=message):
            RlParameters.of(**changes).validate(10)


def test_each_seed_trains_on_its_own_bank_the_same_in_every_condition_and_old_runs_keep_theirs() -> None:
    fixed = RlParameters()
    assert fixed.fixed_start and [fixed.start_bank_seed(s) for s in range(4)] == [0, 1, 2, 3]
    banked = RlParameters.of(start_bank_size=256)
    assert not banked.fixed_start and [banked.start_bank_seed(s) for s in range(3)] == [0, 256, 512]
    shared = RlParameters.of(start_bank_size=256, start_bank_per_seed=False)
    assert {shared.start_bank_seed(s) for s in range(8)} == {0}
    # A run stored before v2 trained every seed on the bank of seeds 0..B-1, and is read so.
    stored = {**vars(banked), "net_arch": [64, 64]}
    del stored["start_bank_per_seed"]
    assert RlParameters.from_stored(stored).start_bank_seed(5) == 0
    with pytest.raises(scpcore.InvalidArgumentError, match="start_bank_size: at least 1, got 0"):
        RlParameters.of(start_bank_size=0).validate(10)


def test_the_gradient_steps_per_call_follow_the_environments_per_call_and_droq_is_sacs_dropout_form() -> None:
    from scpcore.rl.learner import DROQ_DROPOUT, learner_arguments

    sac = learner_arguments(RlParameters.of(envs_per_learner=8, gradient_steps=2))
    assert sac["gradient_steps"] == 16 and sac["tau"] == 0.005 and "policy_delay" not in sac
    droq = learner_arguments(RlParameters.of(library="sbx", algorithm="droq", gradient_steps=20))
    assert droq["gradient_steps"] == 20 and droq["policy_delay"] == 20
    assert droq["policy_kwargs"] == dict(net_arch=[64, 64], n_critics=2, dropout_rate=DROQ_DROPOUT, layer_norm=True)
    crossq = learner_arguments(RlParameters.of(library="sbx", algorithm="crossq", net_arch=()))
    assert "tau" not in crossq and "net_arch" not in crossq["policy_kwargs"]  # no target networks; its own sizes


def test_a_run_stored_before_the_jax_learners_reads_as_stable_baselines3_with_one_environment() -> None:
    stored = {**vars(RlParameters()), "net_arch": [64, 64]}
    for field in ("library", "envs_per_learner"):
        del stored[field]
    old = RlParameters.from_stored(stored)
    assert (old.library, old.algorithm, old.envs_per_learner) == ("sb3", "sac", 1)


@pytest.mark.slow  # jax's compilation and training: 15-25 s each
@pytest.mark.parametrize("algorithm", ["sac", "tqc", "crossq", "droq"])
def test_sbx_learners_train_with_hindsight_replay_on_several_environments_per_call(algorithm: str) -> None:
    pytest.importorskip("sbx")
    from scpcore.rl.learner import make_learner

    model = scpcore.Model("fetch", "apartment")
    parameters = RlParameters.of(library="sbx", algorithm=algorithm, envs_per_learner=2, steps=300, checkpoints=2,
                                 learning_starts=120, batch_size=32, eval_starts=2,
                                 gradient_steps=2 if algorithm == "droq" else 1)
    parameters.validate(len(model.dof_names))
    dofs = ["shoulder_pan_joint", "elbow_flex_joint"]
    learner, env = make_learner(model, parameters, dofs, 0)
    assert env.num_envs == 2 and learner.gradient_steps == 2 * parameters.gradient_steps
    env.close()
    record = train_and_evaluate(model, parameters, dofs, 0)
    assert record["checkpoints"] == [150, 300] and len(record["eval_success"]) == 2
    assert all(0.0 < d < 2.0 for d in record["eval_distance_m"])
    assert learner_class(algorithm, "sbx").__module__.startswith("sbx.")


@pytest.mark.slow  # TQC training, 20 s
def test_tqc_with_hindsight_replay_trains_and_reports_each_checkpoint_as_it_comes() -> None:
    model = scpcore.Model("fetch", "apartment")
    parameters = RlParameters.of(algorithm="tqc", n_critics=1, steps=300, checkpoints=2, learning_starts=100,
                                 batch_size=32, eval_starts=2, start_bank_size=4)
    parameters.validate(len(model.dof_names))
    seen: list[dict] = []
    record = train_and_evaluate(model, parameters, ["shoulder_pan_joint", "elbow_flex_joint"], 0,
                                on_checkpoint=seen.append)
    assert learner_class("tqc").__name__ == "TQC" and learner_class("sac").__name__ == "SAC"
    assert [s["step"] for s in seen] == record["checkpoints"] == [150, 300]
    assert [s["eval_success"] for s in seen] == record["eval_success"]
    assert [s["eval_distance_m"] for s in seen] == record["eval_distance_m"]
    assert all(0.0 < d < 2.0 for d in record["eval_distance_m"])


@pytest.mark.slow  # SAC for 10 short runs (the session's quick experiment, which the Ray test reads too)
def test_the_quick_rl_experiment_writes_its_outputs_and_resumes_without_rerunning(quick_rl_experiment) -> None:
    directory, _, summary = quick_rl_experiment
    model = RlParameters().make_model()
    for name in ("rl.json", "rl.csv", "rl.png", "runs.jsonl", "run.json", "index.html"):
        assert (directory / name).stat().st_size > 0, name
    # Each run's TensorBoard events, with the checkpoints' evaluation among them.
    events = sorted((directory / "tensorboard").glob("*_seed*/events.out.tfevents.*"))
    assert len(events) == 10 and all(b"eval/success" in e.read_bytes() for e in events)
    names = list(model.dof_names)
    assert summary["conditions"]["scp_low"] == [names[0], names[1], names[3], names[4]]
    assert {c: summary["table"][c]["runs"] for c in summary["table"]} == {
        "all": 2, "scp_low": 2, "scp_high": 2, "kinematic": 2, "random": 2}
    assert summary["checkpoints"] == [60, 120]
    for run in summary["runs"]["all"].values():
        assert run["auc"] == pytest.approx(np.mean(run["eval_success"]))
        assert all(0.0 <= s <= 1.0 for s in run["eval_success"]) and len(run["eval_distance_m"]) == 2
    # Seed s trains and is evaluated from the fixed start of seed s, in every condition.
    stored = [json.loads(line) for line in (directory / "runs.jsonl").read_text().splitlines()]
    assert sorted((r["seed"], r["start_bank_seed"]) for r in stored) == [(0, 0)] * 5 + [(1, 1)] * 5
    rows = (directory / "rl.csv").read_text().splitlines()
    assert len(rows) == 11 and rows[0].startswith("condition,seed,dofs,auc,final_success,success_at_60")
    again = RlExperiment(directory, resume=True).run()
    assert (directory / "runs.jsonl").read_text().count("\n") == 10  # nothing rerun
    assert again["table"]["all"]["auc"] == summary["table"]["all"]["auc"]
    assert json.loads((directory / "run.json").read_text())["resolved"] == rl_setup(model)
