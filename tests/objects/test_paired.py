"""The paired statistics of two discovery methods, on hand-made objects whose answers are known."""

from __future__ import annotations

import json

import numpy as np
import pytest

import scpcore
from scpcore.objects.paired import (PairedObject, interval_excludes_zero, paired_comparison,
                                    paired_objects)
from scpcore.objects.scoring import precision_recall_f1


def scene(cluster: str, calls: list[tuple[str, str, str]]) -> list[PairedObject]:
    return [PairedObject(cluster, truth, first, second) for truth, first, second in calls]


def test_identical_methods_differ_by_exactly_zero_and_mcnemar_has_nothing_to_count() -> None:
    objects = [o for c in range(5) for o in scene(str(c), [("movable", "movable", "movable"),
                                                           ("immovable", "movable", "movable"),
                                                           ("movable", "immovable", "immovable")])]
    result = paired_comparison(objects)
    assert result["f1_difference"] == 0.0 and result["f1_difference_ci95"] == [0.0, 0.0]
    assert result["mcnemar"] == {"only_first_right": 0, "only_second_right": 0, "p": 1.0}
    assert not interval_excludes_zero(result)


def test_pooled_f1_of_each_method_is_the_hand_computed_one() -> None:
    # 4 movable, 2 immovable. First: 3 of the movable right, one immovable called movable: F1 = 6 / (4 + 4).
    # Second: 2 of the movable right, no false call: F1 = 4 / (2 + 4).
    objects = scene("a", [("movable", "movable", "movable"), ("movable", "movable", "movable"),
                          ("movable", "movable", "immovable"), ("movable", "unknown", "unknown"),
                          ("immovable", "movable", "immovable"), ("immovable", "immovable", "immovable")])
    result = paired_comparison(objects)
    assert result["f1_first"] == pytest.approx(0.75) and result["f1_second"] == pytest.approx(4 / 6)
    assert result["f1_difference"] == pytest.approx(0.75 - 4 / 6)
    assert result["mcnemar"]["only_first_right"] == 1 and result["mcnemar"]["only_second_right"] == 1


def test_the_bootstrap_resamples_scenes_not_objects() -> None:
    # One scene: every resample draws that scene whole, so the interval is the point; an object-level bootstrap
    # would spread it.
    objects = scene("only", [("movable", "movable", "immovable"), ("movable", "movable", "movable"),
                             ("immovable", "immovable", "movable"), ("movable", "immovable", "movable")])
    result = paired_comparison(objects)
    assert result["clusters"] == 1
    assert result["f1_difference_ci95"] == [pytest.approx(result["f1_difference"])] * 2


def test_a_consistent_advantage_over_many_scenes_excludes_zero_and_a_balanced_one_does_not() -> None:
    better = [o for c in range(10) for o in scene(str(c), [("movable", "movable", "immovable"),
                                                           ("movable", "movable", "movable"),
                                                           ("immovable", "immovable", "immovable")])]
    result = paired_comparison(better)
    assert result["f1_difference"] > 0 and interval_excludes_zero(result)
    assert result["mcnemar"]["only_first_right"] == 10 and result["mcnemar"]["p"] == pytest.approx(2 * 0.5 ** 10)
    # Half the scenes favour each method by the same margin: the interval straddles 0.
    balanced = [o for c in range(10) for o in scene(str(c), [
        ("movable", "movable", "immovable") if c % 2 else ("movable", "immovable", "movable"),
        ("movable", "movable", "movable"), ("immovable", "immovable", "immovable")])]
    result = paired_comparison(balanced)
    assert result["f1_difference"] == pytest.approx(0.0) and not interval_excludes_zero(result)
    assert result["mcnemar"]["p"] == 1.0


@pytest.mark.slow  # two discoveries, 12 s
def test_two_discoveries_pair_their_touched_objects_and_reproduce_each_methods_pooled_f1(tmp_path) -> None:
    from robot_files import BENCH_SCENE, two_joint_arm
    from scpcore.objects import discover

    urdf, scene = tmp_path / "scara.urdf", tmp_path / "workbench.json"
    urdf.write_text(two_joint_arm())
    scene.write_text(json.dumps(BENCH_SCENE))
    model = scpcore.Model(str(urdf), str(scene), fixed_base=True)
    runs = {f"seed {s}": discover(model, trials=20, starts="anywhere", threads=2, seed=s).objects() for s in (0, 1)}
    objects = [o for name, records in runs.items() for o in paired_objects(records, name)]
    touched = [r for records in runs.values() for r in records
               if r["touched"] and r["truth"] in ("movable", "immovable")]
    assert len(objects) == len(touched) > 0 and {o.cluster for o in objects} == set(runs)
    result = paired_comparison(objects)
    truth = np.array([r["truth"] for r in touched], dtype=object)
    for method, key in (("sc", "f1_first"), ("baseline", "f1_second")):
        predicted = np.array([r[method]["predicted"] for r in touched], dtype=object)
        assert result[key] == pytest.approx(precision_recall_f1(truth, predicted, "movable")[2])  # the scores' F1
    assert result["clusters"] == 2
    with pytest.raises(scpcore.InvalidArgumentError, match="subset: expected 'touched' or 'seen', got 'all'"):
        paired_objects(runs["seed 0"], "x", subset="all")


def test_bad_input_is_refused_by_name() -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="no objects"):
        paired_comparison([])
    with pytest.raises(scpcore.InvalidArgumentError, match="truth must be one of movable, immovable, got 'door'"):
        paired_comparison(scene("x", [("door", "movable", "movable")]))
    with pytest.raises(scpcore.InvalidArgumentError, match="resamples: expected at least 100"):
        paired_comparison(scene("x", [("movable", "movable", "movable")]), resamples=10)


def test_a_class_metric_is_pooled_over_objects_and_a_single_scene_interval_is_its_point() -> None:
    from scpcore.objects.paired import class_metric

    # First's movable calls: 3, of which 2 right; its immovable calls: 2, both right.
    objects = scene("a", [("movable", "movable", "immovable"), ("movable", "movable", "immovable"),
                          ("immovable", "movable", "immovable"), ("immovable", "immovable", "immovable"),
                          ("immovable", "immovable", "movable"), ("movable", "unknown", "movable")])
    precision = class_metric(objects, "first", "movable", "precision")
    assert precision["value"] == pytest.approx(2 / 3) and precision["ci95"] == [pytest.approx(2 / 3)] * 2
    assert class_metric(objects, "first", "immovable", "precision")["value"] == 1.0
    assert class_metric(objects, "second", "movable", "recall")["value"] == pytest.approx(1 / 3)


def test_a_paired_metric_difference_is_first_minus_second_and_resamples_whole_scenes() -> None:
    from scpcore.objects.paired import paired_metric_difference

    # In every scene first calls one immovable object movable, second does not: precision 1/2 against 1.
    objects = [o for c in range(8) for o in scene(str(c), [("movable", "movable", "movable"),
                                                          ("immovable", "movable", "immovable")])]
    difference = paired_metric_difference(objects, "movable", "precision")
    assert difference["value"] == pytest.approx(-0.5) and difference["ci95"] == [pytest.approx(-0.5)] * 2
    assert difference["resamples_undefined"] == 0
