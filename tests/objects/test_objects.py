"""Object discovery (scpcore.objects): on a small bench a welded two-joint arm tells the light box it can push
from the static block it is stopped by, and says nothing of a crate out of its reach; the answer does not depend
on threads, interruption, or whether the scoring data exists; bad input is refused before anything is written."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import scpcore
from claim_checks import check_discovery_tells_movable_from_immovable
from robot_files import BENCH_SCENE
from scpcore.objects import DiscoveryParameters, DiscoveryRun, discover
from scpcore.objects.evidence import (
    Interaction,
    SelfModel,
    SensedExperiment,
    Sensed,
    baseline_evidence,
    interaction_evidence,
    moved_segments,
)

TRIALS = 40


def predictions(discovery, method: str = "sc") -> dict[str, str]:
    return {o["name"]: o[method]["predicted"] for o in discovery.objects()}


@pytest.fixture(scope="module")
def reference(bench: scpcore.Model):
    return discover(bench, trials=TRIALS, starts="anywhere", threads=2)


def test_the_light_box_is_movable_the_static_block_immovable_and_the_unreached_crate_unknown(reference) -> None:
    found = {o["name"]: o for o in reference.objects()}
    assert found["box"]["sc"]["predicted"] == "movable"
    assert found["block"]["sc"]["predicted"] == "immovable"
    assert found["far_crate"]["sc"]["predicted"] == "unknown"
    assert found["far_crate"]["seen"] and not found["far_crate"]["touched"]
    assert found["box"]["touched"] and found["box"]["moved_experiments"] > 0  # physics agrees it was pushed
    assert found["block"]["touched"] and found["block"]["truth"] == "immovable"
    assert reference.scores["sc"]["touched"]["movable"]["precision"] == 1.0
    # The interaction baseline reaches the same calls from the views during the pushes and the effort sense.
    assert found["box"]["interaction"]["predicted"] == "movable"
    assert found["block"]["interaction"]["predicted"] == "immovable"


@pytest.mark.slow  # three discoveries, 25 s
def test_the_classification_is_the_same_at_one_two_and_four_threads(bench: scpcore.Model, reference) -> None:
    expected = [t.to_json() for t in reference.trials]
    for threads in (1, 4):
        again = discover(bench, trials=TRIALS, starts="anywhere", threads=threads)
        assert [t.to_json() for t in again.trials] == expected
        assert again.objects() == reference.objects()


def test_withholding_the_scoring_data_leaves_the_output_unchanged(bench: scpcore.Model, reference) -> None:
    blind = discover(bench, trials=TRIALS, starts="anywhere", threads=2, scoring=False)
    assert blind.truths is None and blind.scores is None
    assert all("touched" not in e and "moved" not in e for t in blind.trials for e in t.experiments)
    sensing_only = [{**t.to_json(), "experiments": [{k: v for k, v in e.items() if k not in ("touched", "moved")}
                                                    for e in t.experiments]} for t in reference.trials]
    assert [t.to_json() for t in blind.trials] == sensing_only
    seen = {o["segment_id"]: o for o in reference.objects() if o["seen"]}
    for record in blind.objects():
        for method in ("sc", "baseline"):
            assert record[method] == seen[record["segment_id"]][method]


class Interrupted(Exception):
    pass


@pytest.mark.slow  # two discoveries, 14 s
def test_a_resumed_run_classifies_as_an_uninterrupted_one(tmp_path: Path, bench_files, reference) -> None:
    parameters = DiscoveryParameters.of(robot=str(bench_files[0]), scene=str(bench_files[1]), trials=TRIALS,
                                        starts="anywhere", threads=2, fixed_base=True)

    def stop_after_ten(trial: int) -> None:
        if trial == 9:
            raise Interrupted

    with pytest.raises(Interrupted):
        DiscoveryRun(tmp_path / "run", parameters, progress=False, on_trial=stop_after_ten).run()
    assert (tmp_path / "run" / "trials.jsonl").read_text().count("\n") == 10
    assert not (tmp_path / "run" / "objects.json").exists()
    discovery, summary = DiscoveryRun(tmp_path / "run", resume=True, progress=False).run()
    assert summary["runtime"]["trials_run_now"] == TRIALS - 10
    assert discovery.objects() == reference.objects()
    stored = json.loads((tmp_path / "run" / "objects.json").read_text())
    assert stored["objects"] == reference.objects()
    # SC against each baseline on the same touched objects: the scores' own movable F1s, and McNemar's counts of
    # the objects only one of the two got right.
    touched = [o for o in stored["objects"] if o["touched"] and o["truth"] in ("movable", "immovable")]
    for comparison in stored["comparisons"]["touched"]:
        second = comparison["second"]
        assert comparison["objects"] == len(touched)
        for key, method in (("f1_first", "sc"), ("f1_second", second)):
            assert comparison[key] == pytest.approx(stored["scores"][method]["touched"]["movable"]["f1"])
        only_sc = sum(o["sc"]["predicted"] == o["truth"] != o[second]["predicted"] for o in touched)
        only_baseline = sum(o[second]["predicted"] == o["truth"] != o["sc"]["predicted"] for o in touched)
        assert (comparison["mcnemar"]["only_first_right"], comparison["mcnemar"]["only_second_right"]) == (
            only_sc, only_baseline)
    assert [c["second"] for c in stored["comparisons"]["touched"]] == ["baseline", "interaction"]
    rows = (tmp_path / "run" / "objects.csv").read_text().splitlines()
    assert len(rows) == 1 + len(reference.objects()) and rows[0].startswith("segment_id,name,category,truth")
    assert (tmp_path / "run" / "objects.png").stat().st_size > 10_000


def sensed(ids: np.ndarray) -> Sensed:
    palette = np.array([[200, 200, 220], [40, 40, 40], [90, 60, 30], [20, 90, 200], [180, 40, 40]], np.uint8)
    return Sensed(palette[ids], ids.astype(np.int32), np.zeros(1))


def test_a_moved_object_explains_the_change_not_the_surface_it_uncovered() -> None:
    before = np.full((64, 64), 2)  # a table top
    before[:, 48:] = 4             # a wall behind it
    after = before.copy()
    before[20:30, 20:30] = 3       # a mug on the table
    after[20:30, 26:36] = 3        # pushed 6 pixels
    moved, view_changed = moved_segments(sensed(before), sensed(after), frozenset({1}))
    assert moved == [3] and not view_changed


def test_a_view_swayed_by_one_pixel_shows_nothing_moved_and_a_turned_view_is_no_evidence() -> None:
    scene = np.full((64, 64), 2)
    scene[:, 40:] = 4
    scene[20:30, 20:30] = 3
    swayed = np.roll(scene, 1, axis=1)
    assert moved_segments(sensed(scene), sensed(swayed), frozenset({1})) == ([], False)
    turned = np.roll(scene, 4, axis=1)
    assert moved_segments(sensed(scene), sensed(turned), frozenset({1})) == ([], True)


def test_what_the_robot_itself_covers_in_either_view_is_not_evidence() -> None:
    before = np.full((64, 64), 2)
    before[20:30, 20:30] = 3
    after = before.copy()
    after[15:35, 15:35] = 1  # the arm now covers the mug
    assert moved_segments(sensed(before), sensed(after), frozenset({1})) == ([], False)


def sensed_at(ids: np.ndarray, joint: float) -> Sensed:
    view = sensed(ids)
    return Sensed(view.rgb, view.ids, np.array([joint]))


ARM = SelfModel(frozenset({1}), {0: frozenset({1})}, frozenset(), {0: (-1.0, 1.0)})


def interaction(start: np.ndarray, frames: list[np.ndarray], saturated: list[bool], joints: list[float],
                commanded: float) -> SensedExperiment:
    """Both branches alike (the interaction reading reads each alone): a start, one view per action, the end."""
    views = tuple(sensed_at(f, j) for f, j in zip(frames, joints))
    branch = Interaction(views, tuple(saturated))
    return SensedExperiment(0, commanded, sensed_at(start, 0.0), (views[-1], views[-1]), (False, False),
                            (branch, branch))


def test_the_interaction_baseline_sees_an_object_that_moved_and_came_back() -> None:
    table = np.full((64, 64), 2)
    table[:, 48:] = 4        # a wall behind (an edge that a moved camera would move too)
    table[20:30, 20:30] = 3  # a mug
    nudged = table.copy()
    nudged[20:30, 20:30] = 2
    nudged[20:30, 26:36] = 3
    experiment = interaction(table, [table, nudged, table], [False] * 3, [0.1, 0.2, 0.3], 0.3)
    assert interaction_evidence(experiment, ARM).movable == [3]
    assert baseline_evidence(experiment, ARM).movable == []  # start and end views are the same


def test_a_held_back_action_is_immovable_evidence_away_from_a_joint_limit_only() -> None:
    scene = np.full((64, 64), 2)
    scene[10:40, 10:50] = 4   # a wall
    scene[30:40, 25:35] = 1   # the arm against it, from below
    held = interaction(scene, [scene, scene], [False, True], [0.1, 0.1], 0.5)
    assert interaction_evidence(held, ARM).immovable == [4]
    free = interaction(scene, [scene, scene], [False, False], [0.1, 0.1], 0.5)
    assert interaction_evidence(free, ARM).immovable == []
    at_limit = interaction(scene, [scene, scene], [False, True], [0.1, 0.9995], 0.5)
    assert interaction_evidence(at_limit, ARM).immovable == []


def write_bench(tmp_path: Path, elements: list[dict], name: str) -> Path:
    path = tmp_path / f"{name}.json"
    path.write_text(json.dumps({**BENCH_SCENE, "elements": elements}))
    return path


@pytest.mark.slow  # two discoveries, 12 s
def test_a_self_model_gain_error_changes_what_the_robot_reads_not_what_happened(bench: scpcore.Model,
                                                                                reference) -> None:
    biased = discover(bench, trials=TRIALS, starts="anywhere", threads=2, self_model_gain_error=0.05)
    for calibrated, miscalibrated in zip(reference.trials, biased.trials):
        assert [{k: e[k] for k in ("dof", "touched", "moved")} for e in calibrated.experiments] == \
            [{k: e[k] for k in ("dof", "touched", "moved")} for e in miscalibrated.experiments]
    # The baseline compares each end with where the joint "should" be: a free motion now looks held back.
    def immovable_calls(discovery, method: str) -> int:
        return sum(len(e[method]["immovable"]) for t in discovery.trials for e in t.experiments)
    assert immovable_calls(biased, "baseline") > immovable_calls(reference, "baseline")
    # SC compares the two ends with each other; the commanded travel only picks which branch was held.
    assert immovable_calls(biased, "sc") == immovable_calls(reference, "sc")
    # The interaction baseline reads the effort the drive gave, not the commanded travel.
    assert immovable_calls(biased, "interaction") == immovable_calls(reference, "interaction")


def test_bad_input_is_refused_by_name_and_nothing_is_written(tmp_path: Path, bench_files) -> None:
    urdf = str(bench_files[0])
    no_movables = write_bench(tmp_path, BENCH_SCENE["elements"][:2], "no_movables")
    out = tmp_path / "out"
    cases = [
        (dict(scene=str(no_movables)), scpcore.InvalidArgumentError, "no movable objects"),
        (dict(trials=0), scpcore.InvalidArgumentError, "trials: expected an integer >= 1"),
        (dict(dofs=["wrist"]), scpcore.InvalidArgumentError, "unknown DOF 'wrist'.*shoulder, elbow"),
        (dict(self_model_gain_error=0.7), scpcore.InvalidArgumentError,
         r"self_model_gain_error: expected a fraction in \[-0.5, 0.5\].*got 0.7"),
        (dict(self_model_gain_error=float("nan")), scpcore.InvalidArgumentError, "self_model_gain_error.*got nan"),
    ]
    for change, error, message in cases:
        parameters = DiscoveryParameters.of(**{**dict(robot=urdf, scene=str(bench_files[1]), starts="anywhere",
                                                   fixed_base=True), **change})
        with pytest.raises(error, match=message):
            DiscoveryRun(out, parameters, progress=False)
        assert not out.exists()
    massless = [dict(e) for e in BENCH_SCENE["elements"]]
    del massless[2]["mass"]
    heavy_fixture = [dict(e) for e in BENCH_SCENE["elements"]] + [
        {"name": "bolted_lamp", "category": "fixture", "mass": 1.0, "pos": [0, 1, 0],
         "parts": [{"shape": "cylinder", "radius": 0.05, "length": 0.3}]}]
    for elements, message in ((massless, r"elements\[2\]: an object needs 'mass'"),
                              (heavy_fixture, r"elements\[4\].mass: only category 'object' has a mass")):
        scene = write_bench(tmp_path, elements, "wrong_truth")
        with pytest.raises(scpcore.ParseError, match=message):
            DiscoveryRun(out, DiscoveryParameters.of(robot=urdf, scene=str(scene), fixed_base=True), progress=False)
        assert not out.exists()
    with pytest.raises(scpcore.InvalidArgumentError, match="no movable objects"):
        discover(scpcore.Model(urdf, no_movables, fixed_base=True), trials=2, starts="anywhere")


def test_a_fixture_is_a_static_element_that_looks_like_an_object(tmp_path: Path, bench_files) -> None:
    elements = [dict(e) for e in BENCH_SCENE["elements"]] + [
        {"name": "bolted_lamp", "category": "fixture", "pos": [0.2, 0.7, 0], "colour": [0.9, 0.9, 0.5],
         "parts": [{"shape": "cylinder", "radius": 0.05, "length": 0.3, "offset": [0, 0, 0.15]}]}]
    model = scpcore.Model(bench_files[0], write_bench(tmp_path, elements, "fixture"), fixed_base=True)
    lamp = model.body_id("bolted_lamp")
    assert model.body_categories[lamp] == "fixture" and model.body_kinds[lamp] == "static"
    assert model.body_masses[lamp] == 0.0 and model.body_masses[model.body_id("box")] == 0.3


@pytest.mark.study  # the rerun of reference fetch_apartment_discovery_seed2026 (test_reference_discovery.py)
def test_fetch_in_the_apartment_tells_movable_from_immovable_on_what_it_touched() -> None:
    """Bundled Fetch, reach starts, run seed 2026, 120 trials. Measured with 0.6.0 (SC method, touched objects):
    movable F1 0.75 [0.53, 0.91], immovable precision 1.00 (13 predicted), with 22 movable objects (14 moved, 8
    touched and never moved) and 16 immovable ones touched. Asserted with margin; the scene must offer at least 10
    touchable objects of each kind."""
    check_discovery_tells_movable_from_immovable(discover(scpcore.Model("fetch", "apartment"), trials=120, seed=2026))


def test_the_command_line_prints_both_methods_and_refuses_a_second_run_in_one_directory(
        tmp_path: Path, bench_files, capsys: pytest.CaptureFixture[str]) -> None:
    from scpcore.cli import main

    arguments = ["objects", "--robot", str(bench_files[0]), "--scene", str(bench_files[1]), "--fixed-base",
                 "--starts", "anywhere", "--trials", "6", "--out", str(tmp_path / "cli")]
    assert main(arguments) == 0
    printed = capsys.readouterr().out
    assert "6 trials, 12 SC-experiments on shoulder, elbow from anywhere starts" in printed
    assert "SC method                  movable" in printed and "single-sequence baseline   immovable" in printed
    assert "On all objects seen:" in printed
    assert "SC against the single-sequence baseline on the same" in printed
    assert "SC against the interaction baseline on the same" in printed and "(bootstrap over objects)" in printed
    assert main(arguments) == 2
    assert "already holds a run" in capsys.readouterr().err
    assert main(["objects", "--out", str(tmp_path / "cli"), "--resume"]) == 0
