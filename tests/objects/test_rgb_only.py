"""Condition F3, RGB only: the readings see colours and joints, never a segment id or a self-mask; what changed
is delimited by connected regions, which only the scorer attributes to scene bodies; and on the bench SC still
finds the box it pushes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scpcore
from scpcore.objects import discover
from scpcore.objects.attribution import attribute_regions
from scpcore.objects.evidence import Sensed
from scpcore.objects.rgb_evidence import RgbView, changed_regions, rgb_view
from scpcore.objects.rollouts import Sensing

PALETTE = np.array([[200, 200, 220], [40, 40, 40], [90, 60, 30], [20, 90, 200], [180, 40, 40]], np.uint8)


def view(ids: np.ndarray) -> RgbView:
    return RgbView(PALETTE[ids], np.zeros(1))


def table_with_mug(column: int) -> np.ndarray:
    ids = np.full((64, 64), 2)
    ids[:, 48:] = 4
    ids[20:30, column:column + 10] = 3
    return ids


def test_a_view_without_segmentation_carries_no_ids() -> None:
    sensed = Sensed(PALETTE[table_with_mug(20)], table_with_mug(20).astype(np.int32), np.zeros(1))
    assert not hasattr(rgb_view(sensed), "ids")


def test_a_pushed_mug_changes_what_it_left_and_what_it_covered_and_both_are_attributed_to_the_mug() -> None:
    before, after = table_with_mug(20), table_with_mug(26)
    regions = changed_regions(view(before), view(after))
    assert regions.count == 2 and not regions.view_changed  # the strip the mug covers in both views is unchanged
    changed = regions.labels > 0
    # (a pixel matches within one pixel of itself, so each region loses its rim)
    assert changed[21:29, 21:25].all() and changed[21:29, 31:35].all() and not changed[20:30, 27:29].any()
    assert not changed[:, :18].any() and not changed[:, 38:].any()
    # Each region is half mug, half table: the mug's pixels overlap it far better than the table's.
    assert attribute_regions(regions.labels, regions.count, before, after, frozenset({1})) == [3]


def test_a_region_mostly_of_the_robot_is_no_object_and_a_turned_view_gives_no_regions() -> None:
    before = table_with_mug(20)
    after = before.copy()
    after[40:60, 5:25] = 1  # the arm swung into view
    regions = changed_regions(view(before), view(after))
    assert regions.count == 1
    assert attribute_regions(regions.labels, regions.count, before, after, frozenset({1})) == []
    turned = changed_regions(view(before), view(np.roll(before, 4, axis=1)))
    assert turned.count == 0 and turned.view_changed


@pytest.mark.slow  # 25 s
def test_rgb_only_readings_find_the_pushed_box_and_make_no_immovable_call(bench: scpcore.Model) -> None:
    found = discover(bench, trials=30, starts="anywhere", threads=2, rgb_only=True)
    objects = {o["name"]: o for o in found.objects()}
    assert objects["box"]["sc"]["predicted"] == "movable"
    for trial in found.trials:
        for experiment in trial.experiments:
            for method in ("sc", "baseline", "interaction"):
                assert experiment[method]["immovable"] == [] and "regions" in experiment[method]
    # The simulation is the one the segment readings see.
    plain = discover(bench, trials=30, starts="anywhere", threads=2)
    assert [[{k: e[k] for k in ("touched", "moved")} for e in t.experiments] for t in found.trials] == \
        [[{k: e[k] for k in ("touched", "moved")} for e in t.experiments] for t in plain.trials]


def test_bad_sensing_options_are_refused_by_name(bench: scpcore.Model, tmp_path: Path) -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="rgb_only: the regions .* needs scoring=True"):
        discover(bench, trials=1, rgb_only=True, scoring=False)
    with pytest.raises(scpcore.InvalidArgumentError, match="rgb_only: expected True or False"):
        Sensing(rgb_only="yes")  # type: ignore[arg-type]
    with pytest.raises(scpcore.InvalidArgumentError, match="self_model_gain_error: expected a fraction"):
        Sensing(gain_error=0.9)
