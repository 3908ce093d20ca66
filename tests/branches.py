"""Plans of SC-experiment branches and how one world plays them one after the other: the reference that batches
on the engine's threads are compared with byte for byte."""

from __future__ import annotations

import numpy as np
import scpcore


def plan(model: scpcore.Model, count: int, length: int = 6) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(4)
    dofs = rng.integers(0, model.dof_count, count)
    values = rng.uniform(-1.0, 1.0, (count, length))
    permutations = np.stack([rng.permutation(length) for _ in range(count)])
    start_index = np.arange(count) % 2
    return start_index, dofs, values, permutations


def play_branches(world: scpcore.World, starts: np.ndarray, start_index, dofs, values, permutations):
    """Plays every branch of the plan in one world, one after the other; yields after each."""
    for i in range(len(dofs)):
        for order in (np.arange(values.shape[1]), permutations[i]):
            world.set_state(starts[start_index[i]].tobytes())
            for value in values[i][order]:
                actions = np.zeros(world.model.dof_count)
                actions[dofs[i]] = value
                world.step(actions)
            yield


def one_by_one(model: scpcore.Model, starts: np.ndarray, start_index, dofs, values, permutations):
    world, renderer = scpcore.World(model), scpcore.Renderer(model)
    states, images = [], []
    for _ in play_branches(world, starts, start_index, dofs, values, permutations):
        states.append(np.frombuffer(world.get_state(), np.uint8))
        images.append(renderer.render(world))
    return np.stack(states).reshape(len(dofs), 2, -1), np.stack(images).reshape(len(dofs), 2, 128, 128, 3)
