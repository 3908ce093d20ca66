"""The model options declared once (the engine's option table, scp_model_option_get_info): every header field is in
it, its choices are the header's enumerations, the engine refuses what it does not accept naming the field, and the
fingerprints hash exactly the options the table says they do."""

from __future__ import annotations

import math

import pytest

from scpcore.engine import assets
from scpcore.engine.binding import ffi, lib
from scpcore.engine.model import Model
from scpcore.engine.model_spec import MODEL_PRESETS, ModelSpec, model_option_table
from scpcore.errors import InvalidArgumentError

TABLE = model_option_table()


def engine_error(**changes: object) -> str:
    """The engine's message for a scp_model_options with these C fields set (fetch, bare floor)."""
    options = ffi.new("scp_model_options*")
    lib.scp_model_options_default(options)
    keep = [ffi.new("char[]", str(assets.robot_path("fetch")).encode())]
    options.robot_path = keep[0]
    for name, value in changes.items():
        if isinstance(value, tuple):
            for i, number in enumerate(value):
                getattr(options, name)[i] = number
        else:
            setattr(options, name, value)
    out = ffi.new("scp_model**")
    if lib.scp_model_create(options, out) == 0:
        lib.scp_model_free(out[0])
        return ""
    return ffi.string(lib.scp_last_error()).decode()


def test_the_table_declares_every_field_of_the_header_once():
    header_fields = [name for name, _ in ffi.typeof("scp_model_options").fields]
    c_names = [option.c_name for option in TABLE.values()]
    assert sorted(c_names) == sorted(header_fields)
    assert len(set(c_names)) == len(c_names)
    assert list(ModelSpec.__dataclass_fields__) == list(TABLE)


def test_each_refused_choice_names_the_constants_of_its_header_enumeration():
    choices = [option for option in TABLE.values() if option.kind == "choice"]
    assert {option.c_name for option in choices} >= {"solver", "drives", "action_interface", "scene_content",
                                                      "friction_shape"}
    for option in choices:
        message = engine_error(**{option.c_name: len(option.choices)})
        assert message.startswith(f"options.{option.c_name}: expected "), message
        prefix = ffi.string(_info(option.c_name).enum_prefix).decode()
        for name, number in option.choices.items():
            assert f"{prefix}{name.upper()} ({number})" in message, message


def _info(c_name: str):
    info = ffi.new("scp_model_option_info*")
    for index in range(lib.scp_model_option_count()):
        lib.scp_model_option_get_info(index, info)
        if ffi.string(info.name).decode() == c_name:
            return info
    raise KeyError(c_name)


def test_a_number_outside_its_declared_range_is_refused_by_the_engine_naming_the_field():
    checked = 0
    for option in TABLE.values():
        if option.kind not in ("real", "integer"):
            continue
        outside = [math.nan] if option.kind == "real" else []
        if math.isfinite(option.maximum):
            outside.append(option.maximum + (1 if option.kind == "integer" else abs(option.maximum) * 0.5 + 1e-3))
        outside.append(option.minimum if option.minimum_open else option.minimum - (1 if option.kind == "integer"
                                                                                   else abs(option.minimum) + 1e-3))
        for value in outside:
            if not math.isfinite(value) and option.kind == "integer":
                continue
            if option.sentinel is not None and value == option.sentinel:
                continue
            message = engine_error(**{option.c_name: int(value) if option.kind == "integer" else value})
            assert message.startswith(f"options.{option.c_name}: expected "), (option.c_name, value, message)
            checked += 1
        # Its default, and each end of an inclusive range, is accepted.
        top = option.maximum if math.isfinite(option.maximum) else 1
        assert engine_error(**{option.c_name: int(top) if option.kind == "integer" else top}) == ""
    assert checked >= 25


def test_an_array_element_outside_its_range_is_refused_by_index():
    message = engine_error(camera_offset=(0.0, 0.0, 0.0, 0.0, 11.0, 0.0))
    assert message.startswith("options.camera_offset[4]: expected a number in [-10, 10]"), message
    message = engine_error(grip_offset=(0.0, math.inf, 0.0), grip_link=ffi.new("char[]", b"wrist_roll_link"))
    assert message.startswith("options.grip_offset[1]: expected a finite number"), message


def test_the_contact_compliance_also_takes_the_solvers_default_and_nothing_else_below_zero():
    assert engine_error(contact_stiffness=-1.0) == ""
    assert "or -1 (SCP_CONTACT_STIFFNESS_SOLVER_DEFAULT)" in engine_error(contact_stiffness=-0.5)


def test_the_python_spec_converts_types_and_names_the_option_it_refuses():
    with pytest.raises(InvalidArgumentError, match="^solver: expected one of sequential_impulse, direct, generalized"):
        ModelSpec(solver="pgs")
    with pytest.raises(InvalidArgumentError, match="^dofs: expected a sequence of joint names"):
        ModelSpec(dofs="torso_lift_joint")
    with pytest.raises(InvalidArgumentError, match="^nonsense: not a model option"):
        ModelSpec().replace(nonsense=1)
    assert ModelSpec(physics_dt=None).physics_dt == TABLE["physics_dt"].default  # None: the default
    assert ModelSpec(camera_offset=[0, 0, 1, 0, 0, 0]).camera_offset == (0.0, 0.0, 1.0, 0.0, 0.0, 0.0)


def test_the_presets_differ_where_run_kinds_do_and_a_run_kinds_settings_apply_to_its_preset():
    from scpcore.objects import DiscoveryParameters
    from scpcore.rl.parameters import RlParameters
    from scpcore.sc.run import RunParameters

    assert MODEL_PRESETS["scp_run"].changed() == {"drives": "paper"}
    assert MODEL_PRESETS["discovery"].changed() == {}
    assert MODEL_PRESETS["environment"].changed() == {}
    run = RunParameters.of(robot="jackrabbot", solver="direct", drives=None, trials=7)
    assert (run.trials, run.model.robot, run.model.solver, run.model.drives) == (7, "jackrabbot", "direct", "paper")
    assert RunParameters.of(scene=None).model.scene is None  # a text option's None is a value: a bare floor
    assert DiscoveryParameters.of(dofs=["wrist_roll_joint"]).model.dofs is None  # discovery chooses its DOFs
    # An RL run's model options are its task's unless given: push_clear steps with the generalized solver.
    assert RlParameters.of(task="push_clear").model_spec.solver == "generalized"
    assert RlParameters.of(task="push_clear", solver="direct").model_spec.solver == "direct"
    # Stored before 0.21, flat: the same parameters.
    flat = {"robot": "jackrabbot", "scene": "apartment", "solver": "direct", "drives": "paper", "trials": 7,
            "camera_offset": None, "fixed_base": False, "dofs": None}
    assert RunParameters.from_stored(flat) == RunParameters.of(robot="jackrabbot", solver="direct", trials=7)


def test_a_run_stored_with_the_per_step_options_of_0_21_loads_with_their_stiffnesses():
    from scpcore.sc.run import RunParameters

    stored = {"trials": 7, "model": {**MODEL_PRESETS["scp_run"].changed(), "friction_cfm": 1e-5, "contact_cfm": 1e-9}}
    loaded = RunParameters.from_stored(stored)
    assert (loaded.model.friction_stiffness, loaded.model.contact_stiffness) == (4.8e6, 4.8e10)
    flat = RunParameters.from_stored({"trials": 7, "friction_cfm": 0.0, "contact_cfm": -1.0})
    assert (flat.model.friction_stiffness, flat.model.contact_stiffness) == (0.0, -1.0)


# A second accepted value per option, to see whether the fingerprints hash it.
OTHER_VALUE = {"physics_dt": 1 / 480, "steps_per_action": 12, "solver_iterations": 20, "solver_residual": 1e-6,
               "solver_warm_start": 0.5, "solver_motor_sweeps": 2, "friction_stiffness": 4.8e7, "gravity": 9.0,
               "motor_effort_scale": 2.0, "self_collision": False, "actions": "position", "drives": "paper",
               "solver": "direct", "contact_stiffness": 4.8e9, "constraint_time_constant": 0.02,
               "friction_shape": "box", "scene_seed": 7,
               "scene_content": "static", "camera_link": "head_tilt_link", "camera_offset": (0, 0, 0.1, 0, 0, 0),
               "grip_link": "wrist_roll_link", "grip_offset": (0.1, 0, 0), "dofs": ("torso_lift_joint",)}


@pytest.mark.parametrize("name", sorted(OTHER_VALUE))
def test_the_fingerprints_hash_exactly_the_options_the_table_says(name):
    option = TABLE[name]
    # A grip offset is measured in a grip link: both models name one.
    given = {"grip_link": "wrist_roll_link"} if name == "grip_offset" else {}
    base = Model("fetch", "apartment", **given)
    changed = Model("fetch", "apartment", **given, **{name: OTHER_VALUE[name]})
    robot_hashed = option.fingerprint in ("hashed_robot", "hashed_contents")
    assert (changed.robot_fingerprint != base.robot_fingerprint) == robot_hashed, name
    assert (changed.fingerprint != base.fingerprint) == (option.fingerprint != "not_hashed"), name


def test_an_option_added_later_at_its_value_from_before_it_existed_keeps_the_fingerprint():
    base = Model("fetch", None)
    # contact_stiffness's default resolves to rigid under sequential impulse: the physics before it existed.
    assert Model("fetch", None, contact_stiffness=TABLE["contact_stiffness"].before).fingerprint == base.fingerprint
    # Softness exists only in the generalized solver; friction_shape "box" is what that solver always does.
    assert Model("fetch", None, generalized_softness=1e-4).fingerprint == base.fingerprint
    generalized = Model("fetch", None, solver="generalized")
    assert Model("fetch", None, solver="generalized", friction_shape="box").fingerprint == generalized.fingerprint
    assert Model("fetch", None, solver="generalized", generalized_softness=1e-4).fingerprint != generalized.fingerprint
    assert all(not option.hashed_since_start for option in TABLE.values()
               if option.name in ("solver", "friction_shape", "contact_stiffness", "drives"))
