"""The solver's work: the rows it drops, warm starting, the friction limit's shape, and the links a solver or
shape would leave unsolved (refused)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scpcore
from robot_files import TWO_JOINT_ARM
from scpcore.engine.assets import robot_path


def play_pan_sweep(model: scpcore.Model) -> tuple[bytes, scpcore.PhysicsCounters]:
    world = scpcore.World(model)
    world.sample_start(12)
    world.reset_physics_counters()
    actions = np.zeros(model.dof_count)
    for value in (1.0, -1.0, 0.5, 1.0, -0.4, 0.0):
        actions[model.dof_index("shoulder_pan_joint")] = value
        world.step(actions)
    return world.get_state(), world.physics_counters()


def test_dropping_the_frictionless_caster_rows_changes_no_bit_of_the_result(tmp_path: Path) -> None:
    # With a friction of 1e-300 the casters' friction rows are kept, yet their impulses (at most 1e-300 times
    # the normal impulse) are far below the last bit of any velocity: the results must be the same bytes.
    urdf = robot_path("fetch").read_text()
    assert urdf.count('<lateral_friction value="0.0"/>') == 4
    kept = tmp_path / "fetch_caster_rows_kept.urdf"
    kept.write_text(urdf.replace('<lateral_friction value="0.0"/>', '<lateral_friction value="1e-300"/>'))
    dropped_state, dropped = play_pan_sweep(scpcore.Model("fetch", "apartment"))
    kept_state, kept_counters = play_pan_sweep(scpcore.Model(kept, "apartment"))
    assert dropped.contact_rows == kept_counters.contact_rows
    assert dropped.friction_rows < kept_counters.friction_rows == 2 * kept_counters.contact_rows
    header = 24  # magic, version, model fingerprint (the URDF text differs), size
    assert dropped_state[header:] == kept_state[header:]


def _pivot_on_one_wheel(**options: object) -> tuple[bytes, np.ndarray]:
    """Fetch on a bare floor turning about its right wheel for 1 s (the left wheel alone driven): a turn the
    wheels' contacts resist by sliding, so the friction limit's shape shows in the path."""
    model = scpcore.Model("fetch", None, **options)
    world = scpcore.World(model)
    actions = np.zeros(model.dof_count)
    actions[model.dof_index("l_wheel_joint")] = 1.0
    for _ in range(10):
        world.step(actions)
    return world.get_state()[16:], world.body_pose(model.root_body_id)


def test_a_friction_box_changes_sequential_impulse_robot_contacts_and_not_the_generalized_solver() -> None:
    circle_state, circle_pose = _pivot_on_one_wheel()
    box_state, box_pose = _pivot_on_one_wheel(friction_shape="box")
    assert np.linalg.norm(circle_pose[:2] - box_pose[:2]) > 1e-3, "the box left the turning base's path unchanged"
    generalized_state, _ = _pivot_on_one_wheel(solver="generalized")
    assert _pivot_on_one_wheel(solver="generalized", friction_shape="box")[0] == generalized_state


def test_the_friction_shape_is_part_of_the_fingerprint_only_where_it_changes_the_physics() -> None:
    def fingerprint(**options: object) -> str:
        return scpcore.Model("fetch", None, **options).fingerprint

    assert fingerprint(friction_shape="solver_default") == fingerprint()
    assert fingerprint(friction_shape="box") != fingerprint()
    assert fingerprint(solver="direct", friction_shape="box") != fingerprint(solver="direct")
    assert fingerprint(solver="generalized", friction_shape="box") == fingerprint(solver="generalized")
    # Not the bytes another option gives: the solver's value is hashed just before the shape.
    assert fingerprint(friction_shape="box") != fingerprint(solver="direct", contact_stiffness=0.0)
    assert fingerprint(friction_shape="box", contact_stiffness=4.8e10) != fingerprint(solver="direct")


@pytest.mark.parametrize(("options", "refusal"), [
    ({"solver": "direct"}, "solver direct: link short_arm .* rolling or spinning friction"),
    ({"solver": "generalized"}, "solver generalized: link short_arm .* rolling or spinning friction"),
    ({"friction_shape": "box"}, "friction_shape box: link short_arm .* rolling or spinning friction"),
])
def test_a_link_with_rolling_friction_is_refused_where_it_would_go_unsolved_naming_the_link(
        tmp_path: Path, options: dict[str, str], refusal: str) -> None:
    urdf = TWO_JOINT_ARM.replace('<link name="short_arm">',
                                 '<link name="short_arm"><contact><rolling_friction value="0.01"/></contact>')
    path = tmp_path / "rolling.urdf"
    path.write_text(urdf)
    scpcore.Model(path, None, camera_link="eye")  # sequential impulse's circle models it
    with pytest.raises(scpcore.InvalidArgumentError, match=refusal):
        scpcore.Model(path, None, camera_link="eye", **options)


def test_an_unknown_friction_shape_is_refused_naming_the_option_and_the_shapes() -> None:
    with pytest.raises(scpcore.InvalidArgumentError, match="friction_shape: expected one of solver_default, box"):
        scpcore.Model("fetch", None, friction_shape="cone")
