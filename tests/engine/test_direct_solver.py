"""The direct solver (solver="direct": each island's rows as one mixed LCP, Dantzig pivoting): its fallbacks are
counted, the wheels' friction compliance still stops them fighting, the base does not creep, each island is
solved on its own, its options are checked and refused by name. (Batches on 1, 2 and 4 threads against
one-by-one runs: test_batch.py; a fresh process replaying a state: test_determinism.py.)"""

from __future__ import annotations


import numpy as np
import pytest
import scpcore

from scpcore.bench.creep import IDLE_YAW_BOUND_RAD, SWING_BOUND_M, creep, hold_or_swing, touched_only_the_floor

# The start in which the shoulder pan slid the base most while the friction rows were rigid (test_base_holds.py).
WORST_PAN_START = 19


@pytest.fixture(scope="module")
def direct() -> scpcore.Model:
    return scpcore.Model("fetch", "apartment", solver="direct")  # its default contact stiffness, 4.8e10 N/m


def test_fallbacks_are_counted_and_a_rigid_contact_falls_back_where_a_compliant_one_does_not() -> None:
    """Fetch's base on the floor has redundant contacts: with rigid normals (contact stiffness 0) the pivoting
    fails on some island solves and falls back; with 4.8e10 N/m (mixing 1e-9 at 1/240 s) it does not (measured:
    120 of 480 and 0 of 480)."""
    counts = {}
    for stiffness in (0.0, 4.8e10):
        model = scpcore.Model("fetch", "apartment", solver="direct", contact_stiffness=stiffness)
        world = scpcore.World(model)
        world.sample_start(3)
        rng = np.random.default_rng(3)
        for _ in range(10):
            actions = np.zeros(model.dof_count)
            actions[rng.integers(model.dof_count)] = rng.uniform(-1, 1)
            world.step(actions)
        counters = world.physics_counters()
        assert counters.island_solves >= counters.steps
        counts[stiffness] = counters.solver_fallbacks
    assert counts[0.0] > 0 and counts[4.8e10] == 0


def test_the_friction_compliance_still_stops_the_wheels_fighting_and_without_it_the_base_slides() -> None:
    """Measured: 0.004 mm with the default friction stiffness, 1.95 mm with rigid friction rows (sequential
    impulse: 0.005 and 15.3 mm)."""
    moved = {}
    for stiffness in (None, 0.0):  # None: the model's default
        model = scpcore.Model("fetch", "apartment", solver="direct", friction_stiffness=stiffness)
        world = scpcore.World(model)
        world.sample_start(WORST_PAN_START)
        moved[stiffness], _ = hold_or_swing(world, "shoulder_pan_joint")
        assert touched_only_the_floor(world)
    compliant, rigid = moved.values()
    assert compliant < SWING_BOUND_M and rigid > 1e-3, moved


def test_the_base_does_not_creep_holding_still_or_swinging_the_arm_in_free_space(direct) -> None:
    figures = creep(direct)
    assert figures["free_swings"] >= 6, figures
    assert figures["within_bounds"], figures
    assert figures["hold_yaw_mrad"] < IDLE_YAW_BOUND_RAD * 1e3


def test_a_settle_with_every_object_awake_solves_each_island_on_its_own(direct) -> None:
    """Bullet batches small islands into one solve; a pivoting solve costs about the cube of its rows, so the
    direct solver takes each on its own (the apartment's settle: about 18 islands a step)."""
    world = scpcore.World(direct)
    world.sample_start(0)
    counters = world.physics_counters()
    assert counters.island_solves > 5 * counters.steps
    default = scpcore.World(scpcore.Model("fetch", "apartment"))
    default.sample_start(0)
    assert default.physics_counters().island_solves == default.physics_counters().steps


def test_the_direct_solvers_default_contact_stiffness_is_4_8e10_and_sequential_impulse_keeps_rigid_contacts(
        direct) -> None:
    # Equal fingerprints, equal physics: the default resolves to the value given explicitly.
    assert direct.fingerprint == scpcore.Model("fetch", "apartment", solver="direct",
                                               contact_stiffness=4.8e10).fingerprint
    default = scpcore.Model("fetch", "apartment")
    assert default.fingerprint == scpcore.Model("fetch", "apartment", contact_stiffness=0.0).fingerprint
    assert default.fingerprint != scpcore.Model("fetch", "apartment", contact_stiffness=4.8e10).fingerprint


@pytest.mark.parametrize("value", [-0.5, float("nan"), float("inf")])
def test_a_contact_stiffness_below_zero_or_not_finite_is_refused_naming_the_option(value: float) -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="contact_stiffness"):
        scpcore.Model("fetch", None, contact_stiffness=value)


def test_an_unknown_solver_is_refused_by_name() -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="solver: expected one of sequential_impulse, direct, generalized"):
        scpcore.Model("fetch", None, solver="pgs")
