"""The direct solver (solver="direct": each island's rows as one mixed LCP, Dantzig pivoting): batches on 1, 2 and
4 threads give the bytes of one-by-one runs, its fallbacks are counted, and an unknown solver is refused by name."""

from __future__ import annotations

import numpy as np
import pytest
import scpcore
from scpcore.engine.pool import Pool
from branches import one_by_one, plan


@pytest.fixture(scope="module")
def direct() -> scpcore.Model:
    return scpcore.Model("fetch", "apartment", solver="direct", contact_cfm=1e-9)


def test_direct_batches_match_one_by_one_runs_byte_for_byte_at_one_two_and_four_threads(direct) -> None:
    world = scpcore.World(direct)
    starts = np.stack([np.frombuffer(world.sample_start(s), np.uint8) for s in (31, 32)])
    start_index, dofs, values, permutations = plan(direct, 8)
    expected_states, expected_images = one_by_one(direct, starts, start_index, dofs, values, permutations)
    for threads in (1, 2, 4):
        with Pool(direct, num_threads=threads) as pool:
            result = pool.run(starts, start_index, dofs, values, permutations, final_states=True)
        assert np.array_equal(result.final_states, expected_states), threads
        assert np.array_equal(result.images, expected_images), threads


def test_fallbacks_are_counted_and_a_rigid_contact_falls_back_where_a_compliant_one_does_not() -> None:
    """Fetch's base on the floor has redundant contacts: with rigid normals (contact_cfm 0) the pivoting fails on
    some island solves and falls back; with 1e-9 it does not (measured: 120 of 480 and 0 of 480)."""
    counts = {}
    for cfm in (0.0, 1e-9):
        model = scpcore.Model("fetch", "apartment", solver="direct", contact_cfm=cfm)
        world = scpcore.World(model)
        world.sample_start(3)
        rng = np.random.default_rng(3)
        for _ in range(10):
            actions = np.zeros(model.dof_count)
            actions[rng.integers(model.dof_count)] = rng.uniform(-1, 1)
            world.step(actions)
        counters = world.physics_counters()
        assert counters.island_solves >= counters.steps
        counts[cfm] = counters.solver_fallbacks
    assert counts[0.0] > 0 and counts[1e-9] == 0


def test_an_unknown_solver_is_refused_by_name() -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="solver: expected one of sequential_impulse, direct"):
        scpcore.Model("fetch", None, solver="pgs")
