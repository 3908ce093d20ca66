"""The model options as the engine declares them (scp_model_option_get_info: kind, accepted values, how each is
hashed), and ModelSpec, one frozen value holding every one of them: built from that table, the header's fields
and scp_model_options_default, so that a new option reaches Python without a line here. ModelSpec.fill writes
it into the C struct; the engine checks the values (one check, one message, in C)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import PurePath
from typing import Any, Callable, Sequence

from ..errors import InvalidArgumentError
from .binding import check, ffi, lib
from .options import enum_names

__all__ = ["ModelOption", "model_option_table", "model_options_record", "ModelSpec", "PYTHON_NAMES", "MODEL_PRESETS",
           "take_model_options", "split_model_settings"]

OPTION_KINDS = enum_names("scp_option_kind", "SCP_OPTION_")
_KIND_NAMES = {number: name for name, number in OPTION_KINDS.items()}
FINGERPRINTS = {number: name for name, number in enum_names("scp_option_fingerprint", "SCP_OPTION_").items()}

# Where the Python name of an option is not its C field's: a robot and a scene are bundled names or paths (not
# only paths), and Model's keyword has always been "actions".
PYTHON_NAMES = {"robot_path": "robot", "scene_path": "scene", "action_interface": "actions"}
# The package's own defaults where C has none to give: C requires a robot file and defaults to a bare floor.
_PYTHON_DEFAULTS = {"robot": "fetch", "scene": "apartment"}


@dataclass(frozen=True)
class ModelOption:
    """One scp_model_options field as the engine declares it (scp_model_option_info), with its Python name, its
    default (scp_model_options_default's, in Python form) and, for a choice, its values by name (read from the
    header's enumeration through cffi)."""

    c_name: str
    name: str
    kind: str  # "text", "real", "integer", "seed", "switch", "choice" or "reals"
    length: int
    minimum: float
    maximum: float
    minimum_open: bool
    split: int
    rest_minimum: float
    rest_maximum: float
    sentinel: float | None
    choices: dict[str, int]
    unit: str
    required: bool
    fingerprint: str  # "not_hashed", "hashed_contents", "hashed_robot" or "hashed_scene"
    hashed_since_start: bool
    before: float
    default: Any

    def accepted(self) -> str:
        """What the engine accepts, in words (the CLI's help)."""
        if self.kind == "choice":
            return "one of " + ", ".join(self.choices)
        if self.kind == "switch":
            return "on or off"
        if self.kind in ("text", "seed"):
            return "text" if self.kind == "text" else "an integer in [0, 2**64)"
        low = "(" if self.minimum_open else "["
        text = f"{low}{self.minimum:g}, {self.maximum:g}]"
        if self.kind == "reals":
            text = f"{self.length} numbers, the first {self.split} in {text}" + (
                f", the rest in [{self.rest_minimum:g}, {self.rest_maximum:g}]" if self.split < self.length else "")
        if self.sentinel is not None:
            text += f", or {self.sentinel:g} (the engine's choice)"
        return text + (f" ({self.unit})" if self.unit else "")


def _python_form(kind: str, value: Any, length: int, choices: dict[str, int]) -> Any:
    """A field of a filled scp_model_options in Python form: text decoded (NULL: None), an array as a tuple, a
    choice by name."""
    if kind == "text":
        return None if value == ffi.NULL else ffi.string(value).decode()
    if kind == "reals":
        return tuple(float(value[i]) for i in range(length))
    if kind == "choice":
        return next(name for name, number in choices.items() if number == value)
    if kind == "switch":
        return bool(value)
    return float(value) if kind == "real" else int(value)


def _read_table() -> dict[str, ModelOption]:
    defaults = ffi.new("scp_model_options*")
    lib.scp_model_options_default(defaults)
    field_types = dict(ffi.typeof("scp_model_options").fields)
    table: dict[str, ModelOption] = {}
    info = ffi.new("scp_model_option_info*")
    for index in range(lib.scp_model_option_count()):
        check(lib.scp_model_option_get_info(index, info))
        c_name = ffi.string(info.name).decode()
        kind = _KIND_NAMES[int(info.kind)]
        choices = (enum_names(ffi.string(info.enum_type).decode(), ffi.string(info.enum_prefix).decode())
                   if kind == "choice" else {})
        name = PYTHON_NAMES.get(c_name, c_name)
        default = _python_form(kind, getattr(defaults, c_name), int(info.length), choices)
        table[name] = ModelOption(
            c_name=c_name, name=name, kind=kind, length=int(info.length), minimum=float(info.minimum),
            maximum=float(info.maximum), minimum_open=bool(info.minimum_open), split=int(info.split),
            rest_minimum=float(info.rest_minimum), rest_maximum=float(info.rest_maximum),
            sentinel=float(info.sentinel) if info.has_sentinel else None, choices=choices,
            unit=ffi.string(info.unit).decode(), required=bool(info.required),
            fingerprint=FINGERPRINTS[int(info.fingerprint)], hashed_since_start=bool(info.hashed_since_start),
            before=float(info.before), default=_PYTHON_DEFAULTS.get(name, default))
    missing = set(field_types) - {option.c_name for option in table.values()}
    if missing:
        raise InvalidArgumentError(f"scp_model_options: fields {sorted(missing)} are not in the engine's option table")
    return table


_TABLE = _read_table()


def model_options_record(options: Any, shown_path: Callable[[str], str] = str) -> dict[str, Any]:
    """Every field of a filled scp_model_options by its C name, in the header's order, as a run records what its
    model was made with (run.json's model_options): each in Python form, arrays as lists, switches 0 or 1;
    shown_path(text) gives how a file path is written (a bundled file relative to the assets, say)."""
    by_c_name = {option.c_name: option for option in _TABLE.values()}
    record: dict[str, Any] = {}
    for c_name, _ in ffi.typeof("scp_model_options").fields:
        option = by_c_name[c_name]
        value = _python_form(option.kind, getattr(options, c_name), option.length, option.choices)
        if option.kind == "reals":
            value = list(value)
        elif option.kind == "switch":
            value = int(value)  # as the C field holds it (0 or 1), as runs have always recorded it
        elif value is not None and c_name.endswith("_path"):
            value = shown_path(value)
        record[c_name] = value
    return record


def model_option_table() -> dict[str, ModelOption]:
    """Every model option by its Python name, in the order the engine's table lists them (the fingerprints')."""
    return dict(_TABLE)


def _python_type(option: ModelOption) -> Any:
    return {"text": "str | None", "real": "float", "integer": "int", "seed": "int", "switch": "bool",
            "choice": "str", "reals": "tuple[float, ...]"}[option.kind]


def _converted(option: ModelOption, value: Any) -> Any:
    """value in the option's Python form (None: the default, but for text options, where None says "none"), or
    InvalidArgumentError naming the option (the engine checks ranges)."""
    def refuse(expected: str) -> InvalidArgumentError:
        return InvalidArgumentError(f"{option.name}: expected {expected}, got {value!r}")

    if value is None and option.kind != "text":
        return option.default  # None: the engine's default (for a text option None is a value: none given)
    if option.kind == "text":
        if option.c_name == "dofs" and value is not None:
            if isinstance(value, str) or not all(isinstance(name, str) for name in value):
                raise refuse("a sequence of joint names")
            return tuple(value)
        if value is not None and not isinstance(value, (str, PurePath)):
            raise refuse("a name or a path")
        return None if value is None else str(value)
    if option.kind == "choice":
        if value not in option.choices:
            raise refuse("one of " + ", ".join(option.choices))
        return value
    if option.kind == "switch":
        if not isinstance(value, (bool, int)) or value not in (0, 1):
            raise refuse("True or False")
        return bool(value)
    if option.kind in ("integer", "seed"):
        if isinstance(value, bool) or not isinstance(value, int) or (option.kind == "seed" and
                                                                     not 0 <= value < 2**64):
            raise refuse("an integer in [0, 2**64)" if option.kind == "seed" else "an integer")
        return value
    if option.kind == "real":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise refuse("a number")
        return float(value)
    try:
        numbers = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise refuse(f"{option.length} numbers") from None
    if len(numbers) != option.length:
        raise refuse(f"{option.length} numbers")
    return numbers


def _spec_class() -> type:
    fields = [(name, _python_type(option), dataclasses.field(default=option.default))
              for name, option in _TABLE.items()]
    namespace: dict[str, Any] = {
        "__doc__": "Every model option, by its Python name (model_option_table()), each at scp_model_options_default's "
                   "value unless given (robot and scene: 'fetch' and 'apartment'). Frozen: replace() gives a "
                   "changed copy. Values are converted on creation (InvalidArgumentError naming the option); the "
                   "engine checks their ranges when a Model is made.",
        "__post_init__": _post_init,
        "replace": _replace,
        "changed": _changed,
        "fill": _fill,
    }
    return dataclasses.make_dataclass("ModelSpec", fields, namespace=namespace, frozen=True)


def _post_init(self: Any) -> None:
    for name, option in _TABLE.items():
        object.__setattr__(self, name, _converted(option, getattr(self, name)))


def _replace(self: Any, **changes: Any) -> Any:
    """A copy with these options changed (InvalidArgumentError for a name that is no option)."""
    unknown = set(changes) - set(_TABLE)
    if unknown:
        raise InvalidArgumentError(f"{', '.join(sorted(unknown))}: not a model option (options: "
                                   f"{', '.join(_TABLE)})")
    return dataclasses.replace(self, **changes)


def _changed(self: Any) -> dict[str, Any]:
    """The options not at their defaults, by Python name."""
    return {name: getattr(self, name) for name, option in _TABLE.items() if getattr(self, name) != option.default}


def _fill(self: Any, options: Any, keep: list[Any], resolve: Callable[[str, str], str]) -> None:
    """Writes every option into a scp_model_options; the strings it allocates are appended to keep (they must
    outlive the call that reads them); resolve(name, value) turns a text option's value into what C takes (a
    bundled robot or scene name into its file)."""
    for name, option in _TABLE.items():
        value = getattr(self, name)
        if option.kind == "text":
            if value is None:
                setattr(options, option.c_name, ffi.NULL)
                continue
            text = ",".join(value) if option.c_name == "dofs" else resolve(name, value)
            keep.append(ffi.new("char[]", text.encode()))
            setattr(options, option.c_name, keep[-1])
        elif option.kind == "choice":
            setattr(options, option.c_name, option.choices[value])
        elif option.kind == "switch":
            setattr(options, option.c_name, 1 if value else 0)
        elif option.kind == "reals":
            array = getattr(options, option.c_name)
            for i, number in enumerate(value):
                array[i] = number
        else:
            setattr(options, option.c_name, value)


ModelSpec: Any = _spec_class()

# Where run kinds differ today, one visible place: an SCP run reproduces the paper, so it drives as the paper's
# simulator did (studies/drives/protocol.md, "The default profile"); object discovery and the RL environments
# drive with the robot file's own drives.
MODEL_PRESETS: dict[str, Any] = {
    "scp_run": ModelSpec(drives="paper"),
    "discovery": ModelSpec(),
    "environment": ModelSpec(),
}


def take_model_options(settings: dict[str, Any], leave_out: Sequence[str] = ()) -> tuple[dict[str, Any],
                                                                                       dict[str, Any]]:
    """The model options among flat settings (but those left out, which are the run kind's own) and the other
    settings; None for an option is "not given", but for a text option, where it is a value."""
    rest = dict(settings)
    changes = {name: rest.pop(name) for name in list(rest) if name in _TABLE and name not in leave_out}
    return {name: value for name, value in changes.items() if value is not None or _TABLE[name].kind == "text"}, rest


def split_model_settings(settings: dict[str, Any], preset: Any, leave_out: Sequence[str] = ()) -> tuple[Any,
                                                                                                        dict[str, Any]]:
    """A run kind's settings given flat (keyword arguments, or parameters stored before they held a ModelSpec,
    0.21): the model options among them (take_model_options) applied to preset (a "model" entry, a ModelSpec or
    its dict, replaces preset), and the other settings as given."""
    changes, rest = take_model_options(_restated(settings), leave_out)
    model = rest.pop("model", None)
    spec = preset if model is None else model if isinstance(model, ModelSpec) else ModelSpec(**_restated(model))
    return spec.replace(**changes), rest


# The options 0.21 stated per step (a constraint force mixing at 1/240 s), by the option that states them in
# physical units since 0.22; at 1/240 s with the default time constant the two are the same physics (a model of
# 0.21 at another step had rows that 0.22 does not make).
_PER_STEP_OPTIONS = {"friction_cfm": "friction_stiffness", "contact_cfm": "contact_stiffness"}


def _restated(options: dict[str, Any]) -> dict[str, Any]:
    """options with a per-step option of 0.21 replaced by its stiffness (mixing 0: rigid; the solver's-default
    sentinel -1 stays)."""
    if not any(name in options for name in _PER_STEP_OPTIONS):
        return options
    restated = dict(options)
    # The per-step values were stated at the default step, which the default time constant reproduces exactly.
    step_and_time_constant = _TABLE["physics_dt"].default + _TABLE["constraint_time_constant"].default
    for old, new in _PER_STEP_OPTIONS.items():
        if old not in restated:
            continue
        mixing = restated.pop(old)
        restated[new] = (mixing if mixing is None or mixing <= 0.0 else
                         1.0 / (mixing * step_and_time_constant))
    return restated
