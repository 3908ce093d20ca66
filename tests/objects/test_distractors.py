"""Condition F2: the distractor variant of a scene schedules what the pre-registration says (every fixture, half
the furniture), leaves every element immovable by ground truth and everything else as it was, and is the same
file each time."""

from __future__ import annotations

import json

import pytest

import scpcore
from scpcore.engine.assets import scene_path
from scpcore.objects import DiscoveryParameters, distractor_scene
from scpcore.objects.distractors import PERIOD_RANGE_S, add_schedules


@pytest.mark.parametrize("layout", ["apartment", "office"])
def test_the_variant_schedules_every_fixture_and_half_the_furniture_and_nothing_else(layout: str) -> None:
    scene = json.loads(scene_path(layout).read_text())
    variant = add_schedules(scene)
    assert scene == json.loads(scene_path(layout).read_text())  # the input is left as it was
    furniture = [e for e in variant["elements"] if e["category"] == "furniture"]
    assert sum("schedule" in e for e in furniture) == round(len(furniture) / 2)
    for original, changed in zip(scene["elements"], variant["elements"]):
        assert {k: v for k, v in changed.items() if k != "schedule"} == original
        if original["category"] == "fixture":
            kind = "swing" if "tap" in original["name"] else "colour"
            assert changed["schedule"]["kind"] == kind
        if original["category"] not in ("fixture", "furniture"):
            assert "schedule" not in changed
        if "schedule" in changed:
            assert PERIOD_RANGE_S[0] <= changed["schedule"]["period_s"] <= PERIOD_RANGE_S[1]
            if changed["schedule"]["kind"] == "colour" and "colour" in original:
                assert changed["schedule"]["colour"] == [round(1 - c, 4) for c in original["colour"]]


def test_scheduled_distractors_are_immovable_by_ground_truth_and_the_variant_is_one_file() -> None:
    path = distractor_scene("apartment")
    assert distractor_scene("apartment") == path
    model = scpcore.Model("fetch", path)
    plain = scpcore.Model("fetch", "apartment")
    assert len(model.scheduled_body_ids) == 13 and plain.scheduled_body_ids == []
    assert all(model.body_kinds[b] == "static" for b in model.scheduled_body_ids)
    assert model.object_count == plain.object_count and model.body_names == plain.body_names
    assert DiscoveryParameters.of(distractors=True).build_model().scheduled_body_ids == model.scheduled_body_ids


def test_a_bad_distractors_option_is_refused_by_name() -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="distractors: expected True or False"):
        DiscoveryParameters.of(distractors="yes").build_model()  # type: ignore[arg-type]
