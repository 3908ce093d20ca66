"""Scenes: the bundled office layout, the scene randomisation seed, and validation messages that name the field."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import scpcore


def settled_poses(model: scpcore.Model, seconds: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Object poses in a sampled start state (the robot touches nothing) and `seconds` of holding still later."""
    world = scpcore.World(model)
    world.sample_start(0)
    before = world.object_poses().copy()
    for _ in range(int(seconds / 0.1)):
        world.step(np.zeros(model.dof_count))
    return before, world.object_poses()


def test_the_office_is_a_second_furnished_layout() -> None:
    model = scpcore.Model("fetch", "office")
    categories = model.body_categories
    assert model.room_count == 4
    assert categories.count("furniture") >= 12 and model.object_count >= 30
    # Every object rests where the file puts it: after the sampler's settling nothing has moved by 5 mm.
    world = scpcore.World(model)
    world.reset()
    file_poses = world.object_poses().copy()
    for seed in range(3):
        world.sample_start(seed)
        moved = np.linalg.norm(world.object_poses()[:, :3] - file_poses[:, :3], axis=1)
        assert moved.max() < 0.005, [model.object_names[i] for i in np.flatnonzero(moved >= 0.005)]


def test_a_scene_seed_moves_the_objects_reproducibly_and_keeps_them_on_their_surfaces() -> None:
    worlds = {}
    for seed in (0, 3, 3, 4):
        model = scpcore.Model("fetch", "apartment", scene_seed=seed)
        world = scpcore.World(model)
        world.reset()
        worlds.setdefault(seed, []).append(world.object_poses().copy())
    file_poses, moved, again, other = worlds[0][0], worlds[3][0], worlds[3][1], worlds[4][0]
    assert moved.tobytes() == again.tobytes()  # same seed, same placement
    shift = np.linalg.norm(moved[:, :2] - file_poses[:, :2], axis=1)
    assert (shift > 0.01).mean() > 0.8  # most objects moved
    assert np.abs(moved - other).max() > 0.01  # another seed, another placement
    np.testing.assert_allclose(moved[:, 2], file_poses[:, 2], atol=1e-9)  # same support heights
    # Clear placements: objects placed on their surfaces stay put (no overlap pushed anything away).
    before, after = settled_poses(scpcore.Model("fetch", "apartment", scene_seed=3))
    assert np.linalg.norm(after[:, :3] - before[:, :3], axis=1).max() < 0.005


def test_states_of_models_with_different_scene_seeds_are_not_interchangeable() -> None:
    first = scpcore.World(scpcore.Model("fetch", "apartment", scene_seed=1))
    second = scpcore.World(scpcore.Model("fetch", "apartment", scene_seed=2))
    with pytest.raises(scpcore.StateError):
        second.set_state(first.sample_start(0))


def test_a_negative_scene_seed_is_rejected() -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="scene_seed"):
        scpcore.Model("fetch", "apartment", scene_seed=-1)


@pytest.mark.parametrize(("edit", "message"), [
    (lambda s: s["elements"][1].update(category="shelf"), r"elements\[1\].category"),
    (lambda s: s["elements"][2].pop("mass"), r"elements\[2\].*mass"),
    (lambda s: s["elements"][1]["parts"][0].update(size=[1, 2]), r"elements\[1\].parts\[0\].size: expected 3"),
    (lambda s: s["elements"][2]["parts"][0].update(colour=[2, 0, 0]), r"elements\[2\].parts\[0\].colour"),
    (lambda s: s.update(schema="other/2"), r"schema"),
    (lambda s: s["elements"][0].update(colour="red"), r"elements\[0\].colour"),
    (lambda s: s["elements"][2].update(weight=3), r"elements\[2\]: unknown field 'weight'"),
])
def test_scene_errors_name_the_bad_field(tmp_path: Path, edit, message: str) -> None:
    from conftest import TABLE_SCENE

    scene = json.loads(json.dumps(TABLE_SCENE))
    edit(scene)
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(scene))
    with pytest.raises(scpcore.ParseError, match=rf"scene.json: .*{message}"):
        scpcore.Model("fetch", path)


def test_a_scene_that_is_not_json_names_the_line(tmp_path: Path) -> None:
    path = tmp_path / "broken.json"
    path.write_text('{\n "schema": "scpcore-scene/1",\n "elements": [\n')
    with pytest.raises(scpcore.ParseError, match=r"broken.json:4:1: malformed JSON"):
        scpcore.Model("fetch", path)
