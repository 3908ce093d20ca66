"""Bit-exact determinism through the Python front: same state + same actions = same state and image bytes,
whatever ran before, in any world of the same model, and in another process."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import scpcore
from conftest import single_dof_actions

SWEEP = [1.0, 1.0, 0.8, 1.0, -0.3, 1.0, 1.0, 0.5]


def play(world: scpcore.World, renderer: scpcore.Renderer, dof: str, values: list[float]) -> tuple[bytes, bytes]:
    for value in values:
        world.step(single_dof_actions(world.model, dof, value))
    return world.get_state(), renderer.render(world).tobytes()


def scramble(world: scpcore.World, seed: int, count: int) -> None:
    rng = np.random.default_rng(seed)
    for _ in range(count):
        world.step(rng.uniform(-1.0, 1.0, world.model.dof_count))


def test_restore_then_replay_is_bit_identical_while_the_arm_pushes_a_box(table_model: scpcore.Model) -> None:
    world, renderer = scpcore.World(table_model), scpcore.Renderer(table_model)
    start = world.get_state()
    box_before = world.body_pose("box")
    first = play(world, renderer, "shoulder_pan_joint", SWEEP)
    assert np.linalg.norm(world.body_pose("box")[:3] - box_before[:3]) > 0.02, "the sweep must push the box"
    scramble(world, 1, 30)
    world.set_state(start)
    assert play(world, renderer, "shoulder_pan_joint", SWEEP) == first


def test_base_bumping_furniture_replays_identically_in_a_second_world(table_model: scpcore.Model) -> None:
    drive = np.zeros(table_model.dof_count)
    drive[:2] = [1.0, 0.9]
    table = table_model.body_id("table")

    def run(world: scpcore.World) -> tuple[bytes, bool]:
        bumped = False
        for _ in range(12):
            world.step(drive)
            bumped |= any(a <= table_model.robot_link_count and b == table for a, b in world.contacts())
        return world.get_state(), bumped

    first_world = scpcore.World(table_model)
    start = first_world.get_state()
    first, bumped = run(first_world)
    assert bumped, "the robot must hit the table for this test to mean anything"
    second_world = scpcore.World(table_model)
    scramble(second_world, 2, 10)
    second_world.set_state(start)
    assert run(second_world)[0] == first


def test_sampled_apartment_states_replay_identically_for_every_dof(apartment: scpcore.Model) -> None:
    world, renderer = scpcore.World(apartment), scpcore.Renderer(apartment)
    other = scpcore.World(apartment)
    rng = np.random.default_rng(7)
    for seed in range(3):
        start = world.sample_start(seed)
        for dof in apartment.dof_names:
            values = list(rng.uniform(-1.0, 1.0, 10))
            first = play(world, renderer, dof, values)
            scramble(world, seed, 3)
            world.set_state(start)
            assert play(world, renderer, dof, values) == first, dof
            other.set_state(start)
            assert play(other, renderer, dof, values) == first, dof
            world.set_state(start)


REPLAY_SCRIPT = """
import json, sys
import numpy as np
import scpcore
spec = json.loads(sys.argv[1])
model = scpcore.Model("fetch", spec["scene"], **spec["options"])
world, renderer = scpcore.World(model), scpcore.Renderer(model)
world.set_state(open(spec["state"], "rb").read())
for value in spec["values"]:
    actions = np.zeros(model.dof_count)
    actions[model.dof_index(spec["dof"])] = value
    world.step(actions)
open(spec["out"], "wb").write(world.get_state() + renderer.render(world).tobytes())
"""


@pytest.mark.parametrize("options", [{}, {"solver": "direct", "contact_stiffness": 4.8e10}, {"solver": "generalized"}],
                         ids=["default", "direct", "generalized"])
def test_a_state_written_to_a_file_replays_identically_in_a_fresh_process(tmp_path: Path, options: dict) -> None:
    model = scpcore.Model("fetch", "apartment", **options)
    world, renderer = scpcore.World(model), scpcore.Renderer(model)
    start = world.sample_start(11)
    state_file = tmp_path / "start.state"
    state_file.write_bytes(start)
    values = [0.9, -0.4, 1.0, 1.0, -1.0, 0.2, 0.7, -0.8, 0.1, 1.0]
    expected = b"".join(play(world, renderer, "shoulder_lift_joint", values))
    out = tmp_path / "replayed.bin"
    spec = {"scene": "apartment", "state": str(state_file), "dof": "shoulder_lift_joint", "values": values,
            "out": str(out), "options": options}
    subprocess.run([sys.executable, "-c", REPLAY_SCRIPT, json.dumps(spec)], check=True, timeout=300)
    assert out.read_bytes() == expected


def test_the_same_seed_gives_the_same_start_state_bytes(apartment: scpcore.Model) -> None:
    a, b = scpcore.World(apartment), scpcore.World(apartment)
    scramble(b, 3, 5)
    assert a.sample_start(99) == b.sample_start(99)
    assert a.sample_start(100) != b.sample_start(99)
