"""What the engine's options are, as the C library defines them: the enumerations' names (solvers, drive
profiles, action interfaces, scene contents, GL backends, body kinds, joint types, auto-resets; read from the
header's enums through cffi, not copied), the C options structs filled by
their scp_*_default() (the one place each default lives), the start-state distribution's options, and the
environments' task names."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from ..errors import InternalError, InvalidArgumentError
from .binding import check, ffi, lib

__all__ = ["enum_names", "AUTORESETS", "BODY_KINDS", "JOINT_TYPES", "GL_BACKENDS", "SCENE_CONTENTS", "SOLVERS",
           "FRICTION_SHAPES", "ACTION_INTERFACES", "DRIVE_PROFILES", "SamplerOptions", "c_defaults", "sampler_options_struct",
           "renderer_options", "task_names", "goal_conditioned_task_names",
           "TaskRegistration", "task_registrations"]



def enum_names(c_type: str, prefix: str) -> dict[str, int]:
    """A C enumeration's values by name, read from the header through cffi (not copied): each constant with its
    prefix removed, lower case ("SCP_SOLVER_DIRECT" -> "direct"), in the order of their values."""
    elements = ffi.typeof(c_type).elements
    for number, name in elements.items():
        if not name.startswith(prefix):
            raise InternalError(f"{c_type}: constant {name} does not start with {prefix}")
    return {elements[number][len(prefix):].lower(): number for number in sorted(elements)}


BODY_KINDS = {number: name for name, number in enum_names("scp_body_kind", "SCP_BODY_").items()}
JOINT_TYPES = {number: name for name, number in enum_names("scp_joint_type", "SCP_JOINT_").items()}
GL_BACKENDS = enum_names("scp_gl_backend", "SCP_GL_")
# Which scene elements a model keeps (scp_scene_content): every one, the static ones (movable objects removed),
# or the floor alone. The reduced scenes are the controls of an SC-experiment.
SCENE_CONTENTS = enum_names("scp_scene_content", "SCP_SCENE_")
# How each island's constraint rows are solved (scp_solver_kind).
SOLVERS = enum_names("scp_solver_kind", "SCP_SOLVER_")
# The friction limit on a contact (scp_friction_shape): each solver's own (sequential impulse: a circle on the
# robot's contacts), or a box on every contact.
FRICTION_SHAPES = enum_names("scp_friction_shape", "SCP_FRICTION_")
# What an action commands (scp_action_interface): a velocity target, or a displacement of the commanded position.
ACTION_INTERFACES = enum_names("scp_action_interface", "SCP_ACTIONS_")
# How the joints are driven (scp_drive_profile): the robot file's own drives, the simulator the SCP paper used
# (pybullet's velocity control at its default force of 100,000), or the real robot's controllers (docs/drives.md).
DRIVE_PROFILES = enum_names("scp_drive_profile", "SCP_DRIVES_")
# When an ended episode restarts (scp_autoreset): at the next step call (gymnasium's), or in the step that ended it.
AUTORESETS = enum_names("scp_autoreset", "SCP_AUTORESET_")


@dataclass(frozen=True)
class TaskRegistration:
    """How a task's environments are made by name (scp_task_get_info, declared with the task in its C++ file): the
    solver they step with, their start distribution, the registered ids' sizing (EnvBatch keyword arguments,
    only those the task sets), and the ids' name, version and robots (() for every bundled robot)."""

    solver: str
    starts: str
    sizing: dict[str, Any]
    id_name: str
    id_version: int
    id_robots: tuple[str, ...]


def task_registrations() -> dict[str, TaskRegistration]:
    """Every task's registration, by task name, in the library's order."""
    solvers = {number: name for name, number in SOLVERS.items()}
    registrations = {}
    for index, name in enumerate(task_names()):
        info = ffi.new("scp_task_info*")
        check(lib.scp_task_get_info(index, info))
        sizing: dict[str, Any] = {}
        if info.object_max_distance_m > 0:
            sizing["object_max_distance_m"] = float(info.object_max_distance_m)
        if info.goal_range_m[1] > 0:
            sizing["goal_range_m"] = (float(info.goal_range_m[0]), float(info.goal_range_m[1]))
        robots = ffi.string(info.id_robots).decode()
        registrations[name] = TaskRegistration(
            solver=solvers[int(info.solver)], starts=ffi.string(info.starts).decode(), sizing=sizing,
            id_name=ffi.string(info.id_name).decode(), id_version=int(info.id_version),
            id_robots=tuple(r for r in robots.split(",") if r))
    return registrations


def task_names() -> list[str]:
    """The environments' tasks, as the library lists them (scp_task_name): what EnvBatch's task= takes."""
    return [ffi.string(lib.scp_task_name(i)).decode() for i in range(lib.scp_task_count())]


def goal_conditioned_task_names() -> list[str]:
    """The tasks that run with the sparse and dense (goal-conditioned) rewards (scp_task_goal_conditioned)."""
    return [name for i, name in enumerate(task_names()) if lib.scp_task_goal_conditioned(i) == 1]


def c_defaults(struct: str) -> Any:
    """A C options struct as its scp_*_default() fills it (scp_sampler_options: scp_sampler_options_default): the
    one place each default lives."""
    options = ffi.new(f"{struct}*")
    getattr(lib, f"{struct}_default")(options)
    return options


_SAMPLER = c_defaults("scp_sampler_options")


@dataclass(frozen=True)
class SamplerOptions:
    """Start-state distribution (docs/scp_run.md, "Start states"); every default is scp_sampler_options_default's."""

    near_furniture: bool = bool(_SAMPLER.near_furniture)
    min_gap: float = _SAMPLER.min_gap
    max_gap: float = _SAMPLER.max_gap
    yaw_noise_deg: float = _SAMPLER.yaw_noise_deg
    joint_limit_margin_s: float = _SAMPLER.joint_limit_margin_s
    settle_s: float = _SAMPLER.settle_s
    max_attempts: int = _SAMPLER.max_attempts
    # Reach starts: the gripper begins reach_min_m to reach_max_m from an object, a fixture or a furniture top edge.
    reach: bool = bool(_SAMPLER.reach)
    reach_min_m: float = _SAMPLER.reach_min_m
    reach_max_m: float = _SAMPLER.reach_max_m
    reach_objects_only: bool = bool(_SAMPLER.reach_objects_only)  # reach starts near movable objects only


def sampler_options_struct(options: SamplerOptions) -> Any:
    """The C scp_sampler_options for these options (the fields have the C names)."""
    c_options = c_defaults("scp_sampler_options")
    for name, value in asdict(options).items():
        setattr(c_options, name, int(value) if isinstance(value, bool) else value)
    return c_options


def renderer_options(options: Any, *, width: int | None = None, height: int | None = None,
                     fov_y_deg: float | None = None, near_clip: float | None = None, far_clip: float | None = None,
                     backend: str = "auto") -> Any:
    """Sets the given fields of a scp_renderer_options already filled with its defaults; None leaves the C
    default."""
    if backend not in GL_BACKENDS:
        raise InvalidArgumentError(f"backend: expected one of {sorted(GL_BACKENDS)}, got {backend!r}")
    for name, value in (("width", width), ("height", height), ("fov_y_deg", fov_y_deg), ("near_clip", near_clip),
                        ("far_clip", far_clip)):
        if value is not None:
            setattr(options, name, value)
    options.backend = GL_BACKENDS[backend]
    return options
