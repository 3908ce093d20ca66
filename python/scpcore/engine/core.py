"""Model (immutable robot + scene + physics options), World (mutable simulation) and Renderer (off-screen
camera), thin objects over the C handles. Arrays cross the boundary without copies, after dtype and shape
checks; every failure raises a typed scpcore error carrying the engine's message."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from ..errors import InvalidArgumentError
from . import assets
from .binding import OwnedHandle, check, ffi, lib

__all__ = ["Model", "World", "Renderer", "DofInfo", "SamplerOptions", "BODY_KINDS", "JOINT_TYPES", "GL_BACKENDS",
           "SCENE_CONTENTS", "ACTION_INTERFACES", "SOLVERS", "CONTACT_DTYPE", "PhysicsCounters", "task_names"]

BODY_KINDS = {0: "robot_link", 1: "static", 2: "movable"}
JOINT_TYPES = {0: "revolute", 1: "continuous", 2: "prismatic"}
GL_BACKENDS = {"auto": 0, "egl": 1, "osmesa": 2}
# Which scene elements a model keeps (scp_scene_content): every one, the static ones (movable objects removed),
# or the floor alone. The reduced scenes are the controls of an SC-experiment.
SCENE_CONTENTS = {"all": 0, "static": 1, "floor": 2}
# How each island's constraint rows are solved (scp_solver_kind).
SOLVERS = {"sequential_impulse": 0, "direct": 1}
# What an action commands (scp_action_interface): a velocity target, or a displacement of the commanded position.
ACTION_INTERFACES = {"velocity": 0, "position": 1}
# How the joints are driven (scp_drive_profile): the robot file's own drives, the simulator the SCP paper used
# (pybullet's velocity control at its default force of 100,000), or the real robot's controllers (docs/drives.md).
DRIVE_PROFILES = {"urdf": 0, "paper": 1, "real": 2}
# One scp_contact: a pair that touched, when it first did (physics step), whether it is support (a wheel or
# caster on the floor) and its largest impulse (N s).
CONTACT_DTYPE = np.dtype([("body_a", "<i4"), ("body_b", "<i4"), ("first_step", "<i4"), ("support", "<i4"),
                          ("max_impulse", "<f8")], align=True)
if CONTACT_DTYPE.itemsize != ffi.sizeof("scp_contact"):
    raise ImportError(f"scp_contact is {ffi.sizeof('scp_contact')} bytes in C but {CONTACT_DTYPE.itemsize} in numpy")


@dataclass(frozen=True)
class DofInfo:
    name: str
    type: str
    has_limits: bool
    lower: float
    upper: float
    max_velocity: float
    max_effort: float
    body_id: int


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


@dataclass(frozen=True)
class PhysicsCounters:
    """What physics steps cost (scp_physics_counters): solver rows and iterations summed over island solves, and
    seconds per stage of a step."""
    steps: int
    island_solves: int
    iterations: int
    contact_rows: int
    friction_rows: int
    joint_rows: int
    collision_s: float
    setup_s: float
    iterate_s: float
    step_s: float
    solver_fallbacks: int

    @classmethod
    def from_struct(cls, out: Any) -> "PhysicsCounters":
        return cls(int(out.steps), int(out.island_solves), int(out.iterations), int(out.contact_rows),
                   int(out.friction_rows), int(out.joint_rows), float(out.collision_s), float(out.setup_s),
                   float(out.iterate_s), float(out.step_s), int(out.solver_fallbacks))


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


def _checked_array(value: Any, dtype: np.dtype, shape: tuple[int, ...], name: str) -> np.ndarray:
    """An output array the C side may write into: exact dtype, shape, C order, writeable."""
    if not isinstance(value, np.ndarray):
        raise InvalidArgumentError(f"{name}: expected a numpy array, got {type(value).__name__}")
    if value.dtype != dtype:
        raise InvalidArgumentError(f"{name}: expected dtype {np.dtype(dtype).name}, got {value.dtype.name}")
    if value.shape != shape:
        raise InvalidArgumentError(f"{name}: expected shape {shape}, got {value.shape}")
    if not value.flags.c_contiguous or not value.flags.writeable:
        raise InvalidArgumentError(f"{name}: must be C-contiguous and writeable")
    return value


def _pointer(array: np.ndarray, ctype: str) -> Any:
    return ffi.cast(ctype, ffi.from_buffer(array, require_writable=array.flags.writeable))


class Model(OwnedHandle):
    """An immutable robot + scene + physics options; shareable by many worlds and renderers.

    robot and scene are bundled names ("fetch", "apartment") or file paths; scene=None gives a bare floor.
    scene_content keeps "all" of the scene, its "static" elements (no movable objects) or its "floor" alone;
    actions chooses what an action value commands ("velocity" targets or "position" displacements, see
    scp_action_interface). drives picks how the joints are driven: "urdf" (the robot file's drives), "paper"
    (the paper's simulator, with its robot variant where the robot has one) or "real" (the real robot's
    controllers, for robots with a description of them); see docs/drives.md. grip_link and grip_offset (m, in
    that link's frame) set the grip point the RL tasks measure the gripper by; by default the robot's grip
    description (<robot>.grip.json beside the file) or the deepest link's origin. Model.with_scene_content gives
    the same robot and physics with less of the scene.
    """

    _kind = "model"

    def __init__(
        self,
        robot: str | Path = "fetch",
        scene: str | Path | None = "apartment",
        *,
        camera_link: str = "eyes",
        dofs: Sequence[str] | None = None,
        physics_dt: float | None = None,
        steps_per_action: int | None = None,
        solver: str = "sequential_impulse",
        solver_iterations: int | None = None,
        solver_residual: float | None = None,
        solver_warm_start: float | None = None,
        solver_motor_sweeps: int | None = None,
        friction_cfm: float | None = None,
        contact_cfm: float | None = None,
        gravity: float | None = None,
        motor_effort_scale: float | None = None,
        self_collision: bool | None = None,
        scene_seed: int = 0,
        fixed_base: bool | None = None,
        base_pose: Sequence[float] | None = None,
        scene_content: str = "all",
        actions: str = "velocity",
        camera_offset: Sequence[float] | None = None,
        drives: str = "urdf",
        grip_link: str | None = None,
        grip_offset: Sequence[float] | None = None,
    ) -> None:
        self._arguments = {k: v for k, v in locals().items() if k not in ("self", "__class__")}
        if scene_content not in SCENE_CONTENTS:
            raise InvalidArgumentError(f"scene_content: expected one of {', '.join(SCENE_CONTENTS)}, "
                                       f"got {scene_content!r}")
        if actions not in ACTION_INTERFACES:
            raise InvalidArgumentError(f"actions: expected one of {', '.join(ACTION_INTERFACES)}, got {actions!r}")
        if solver not in SOLVERS:
            raise InvalidArgumentError(f"solver: expected one of {', '.join(SOLVERS)}, got {solver!r}")
        if drives not in DRIVE_PROFILES:
            raise InvalidArgumentError(f"drives: expected one of {', '.join(DRIVE_PROFILES)}, got {drives!r}")
        self.drives = drives
        self.scene_content = scene_content
        self.actions = actions
        self.robot_path = assets.robot_path(robot)
        self.scene_path = assets.scene_path(scene) if scene is not None else None
        options = ffi.new("scp_model_options*")
        lib.scp_model_options_default(options)
        keep = [ffi.new("char[]", str(self.robot_path).encode()), ffi.new("char[]", camera_link.encode())]
        options.robot_path = keep[0]
        options.camera_link = keep[1]
        if self.scene_path is not None:
            keep.append(ffi.new("char[]", str(self.scene_path).encode()))
            options.scene_path = keep[-1]
        if dofs is not None:
            if isinstance(dofs, str):
                raise InvalidArgumentError("dofs: expected a sequence of joint names, got one string")
            keep.append(ffi.new("char[]", ",".join(dofs).encode()))
            options.dofs = keep[-1]
        for field, value in (
            ("physics_dt", physics_dt),
            ("steps_per_action", steps_per_action),
            ("solver_iterations", solver_iterations),
            ("solver_residual", solver_residual),
            ("solver_warm_start", solver_warm_start),
            ("solver_motor_sweeps", solver_motor_sweeps),
            ("friction_cfm", friction_cfm),
            ("contact_cfm", contact_cfm),
            ("gravity", gravity),
            ("motor_effort_scale", motor_effort_scale),
        ):
            if value is not None:
                setattr(options, field, value)
        if self_collision is not None:
            options.self_collision = 1 if self_collision else 0
        if not isinstance(scene_seed, int) or not 0 <= scene_seed < 2**64:
            raise InvalidArgumentError(f"scene_seed: expected an integer in [0, 2**64), got {scene_seed!r}")
        options.scene_seed = scene_seed
        self.scene_seed = scene_seed
        if fixed_base is not None:
            options.fixed_base = 1 if fixed_base else 0
        if base_pose is not None:
            pose = np.asarray(base_pose, dtype=np.float64)
            if pose.shape != (4,):
                raise InvalidArgumentError(f"base_pose: expected (x, y, z, yaw), got {base_pose!r}")
            for i in range(4):
                options.base_pose[i] = float(pose[i])
        if camera_offset is not None:
            offset = np.asarray(camera_offset, dtype=np.float64)
            if offset.shape != (6,):
                raise InvalidArgumentError(f"camera_offset: expected (x, y, z, roll, pitch, yaw), got {camera_offset!r}")
            for i in range(6):
                options.camera_offset[i] = float(offset[i])
        self.camera_offset = tuple(float(options.camera_offset[i]) for i in range(6))
        if grip_offset is not None and grip_link is None:
            raise InvalidArgumentError("grip_offset: given without grip_link (the link it is measured in)")
        if grip_link is not None:
            keep.append(ffi.new("char[]", str(grip_link).encode()))
            options.grip_link = keep[-1]
            offset = np.asarray(grip_offset if grip_offset is not None else (0.0, 0.0, 0.0), dtype=np.float64)
            if offset.shape != (3,):
                raise InvalidArgumentError(f"grip_offset: expected (x, y, z) in m, got {grip_offset!r}")
            for i in range(3):
                options.grip_offset[i] = float(offset[i])
        options.scene_content = SCENE_CONTENTS[scene_content]
        options.action_interface = ACTION_INTERFACES[actions]
        options.solver = SOLVERS[solver]
        options.drives = DRIVE_PROFILES[drives]
        self.solver = solver
        self.physics_dt = float(options.physics_dt)
        self.steps_per_action = int(options.steps_per_action)
        out = ffi.new("scp_model**")
        check(lib.scp_model_create(options, out))
        self._own(out[0], lib.scp_model_free)
        info = ffi.new("scp_model_info*")
        check(lib.scp_model_get_info(self._handle, info))
        self.dof_count = int(info.dof_count)
        self.body_count = int(info.body_count)
        self.robot_link_count = int(info.robot_link_count)
        self.object_count = int(info.object_count)
        self.static_count = int(info.static_count)
        self.fixed_base = bool(info.fixed_base)
        self.camera_body_id = int(info.camera_body_id)
        self.state_size = int(info.state_size)
        self.room_count = int(info.room_count)
        self.root_body_id = int(info.root_body_id)
        self.gripper_body_id = int(info.gripper_body_id)  # the deepest link: what reach starts put near a target
        # The grip point (where the RL tasks measure the gripper): a point fixed in one link, and where it came from.
        self.grip_body_id = int(info.grip_body_id)
        self.grip_offset = tuple(float(info.grip_offset[i]) for i in range(3))
        self.grip_source = ffi.string(lib.scp_model_grip_source(self._handle)).decode()
        self.fingerprint = f"{int(info.fingerprint):016x}"  # robot, scene and physics options, hashed
        self.robot_fingerprint = f"{int(info.robot_fingerprint):016x}"  # the same without the scene
        # What the engine filled in for what the robot file leaves out, and movable joints it left out of the DOFs.
        self.warnings = [ffi.string(lib.scp_model_warning(self._handle, i)).decode()
                         for i in range(int(info.warning_count))]
        # The robot variant the drive profile loaded ("" for none) and what its numbers rest on.
        self.robot_variant = ffi.string(lib.scp_model_robot_variant(self._handle)).decode()
        self.drive_notes = [ffi.string(lib.scp_model_drive_note(self._handle, i)).decode()
                            for i in range(lib.scp_model_drive_note_count(self._handle))]
        self.dof_names = [ffi.string(lib.scp_model_dof_name(self._handle, d)).decode() for d in range(self.dof_count)]
        self.body_names = [""] + [
            ffi.string(lib.scp_model_body_name(self._handle, b)).decode() for b in range(1, self.body_count + 1)
        ]
        self.body_categories = [""] + [
            ffi.string(lib.scp_model_body_category(self._handle, b)).decode() for b in range(1, self.body_count + 1)
        ]
        kind = ffi.new("scp_body_kind*")
        self.body_kinds = [""]
        for b in range(1, self.body_count + 1):
            check(lib.scp_model_get_body_kind(self._handle, b, kind))
            self.body_kinds.append(BODY_KINDS[int(kind[0])])
        body_id = ffi.new("int32_t*")
        self.object_body_ids = []
        for i in range(self.object_count):
            check(lib.scp_model_object_body_id(self._handle, i, body_id))
            self.object_body_ids.append(int(body_id[0]))
        mass = ffi.new("double*")
        self.body_masses = [0.0]  # kg per body id: objects' from the scene, links' from the URDF, 0 for statics
        for b in range(1, self.body_count + 1):
            check(lib.scp_model_get_body_mass(self._handle, b, mass))
            self.body_masses.append(float(mass[0]))
        self.dofs = [self._dof_info(d) for d in range(self.dof_count)]
        self.dof_links = [self._dof_links(d) for d in range(self.dof_count)]
        self.never_colliding_link_pairs = self._never_colliding_link_pairs()
        # Scene elements that change on a schedule of simulated time whatever the robot does (a scene file's
        # "schedule"): static by ground truth. body_schedules: "none", "colour", "slide" or "swing" per body id.
        self.scheduled_body_ids = self._scheduled_body_ids()
        self.body_schedules = [""] + [
            ffi.string(lib.scp_model_body_schedule(self._handle, b)).decode() for b in range(1, self.body_count + 1)
        ]

    def grip_point(self, dof_positions: Sequence[float] | np.ndarray) -> np.ndarray:
        """The grip point (x, y, z, m) in the root link's frame with the DOFs at dof_positions (one per DOF, other
        joints at zero): the robot file's forward kinematics, no simulation."""
        positions = np.ascontiguousarray(dof_positions, dtype=np.float64)
        if positions.shape != (self.dof_count,):
            raise InvalidArgumentError(f"dof_positions: expected {self.dof_count} values (one per DOF), got shape "
                                       f"{positions.shape}")
        out = np.empty(3)
        check(lib.scp_model_grip_point(self._handle, ffi.cast("const double*", ffi.from_buffer(positions)),
                                       positions.size, ffi.cast("double*", ffi.from_buffer(out))))
        return out

    def _dof_links(self, dof: int) -> list[int]:
        """Body ids of the robot links the DOF moves (its child link and all below it)."""
        count = ffi.new("size_t*")
        buffer = ffi.new("int32_t[]", self.robot_link_count)
        check(lib.scp_model_get_dof_links(self._handle, dof, buffer, self.robot_link_count, count))
        return [int(buffer[i]) for i in range(int(count[0]))]

    def _never_colliding_link_pairs(self) -> list[tuple[int, int]]:
        """Robot link pairs (body ids, first < second) that never collide: touching in the zero pose, or on the
        two sides of one moving joint."""
        count = ffi.new("size_t*")
        check(lib.scp_model_get_never_colliding_pairs(self._handle, ffi.NULL, 0, count))
        pairs = np.empty((count[0], 2), dtype=np.int32)
        check(lib.scp_model_get_never_colliding_pairs(self._handle, ffi.cast("int32_t*", ffi.from_buffer(pairs)),
                                                      count[0], count))
        return [(int(a), int(b)) for a, b in pairs]

    def _scheduled_body_ids(self) -> list[int]:
        count = ffi.new("size_t*")
        check(lib.scp_model_get_scheduled_bodies(self._handle, ffi.NULL, 0, count))
        buffer = ffi.new("int32_t[]", max(int(count[0]), 1))
        check(lib.scp_model_get_scheduled_bodies(self._handle, buffer, count[0], count))
        return [int(buffer[i]) for i in range(int(count[0]))]

    def _dof_info(self, index: int) -> DofInfo:
        info = ffi.new("scp_dof_info*")
        check(lib.scp_model_get_dof_info(self._handle, index, info))
        return DofInfo(
            name=self.dof_names[index],
            type=JOINT_TYPES[int(info.type)],
            has_limits=bool(info.has_limits),
            lower=float(info.lower),
            upper=float(info.upper),
            max_velocity=float(info.max_velocity),
            max_effort=float(info.max_effort),
            body_id=int(info.body_id),
        )

    def with_scene_content(self, scene_content: str) -> "Model":
        """The same robot, physics and scene file with only some of its elements ("all", "static" or "floor"):
        a control world that takes this model's robot states (World.set_robot_state)."""
        return Model(**{**self._arguments, "scene_content": scene_content})

    @property
    def object_names(self) -> list[str]:
        return [self.body_names[b] for b in self.object_body_ids]

    def dof_index(self, name: str) -> int:
        out = ffi.new("int32_t*")
        check(lib.scp_model_find_dof(self.handle, name.encode(), out))
        return int(out[0])

    def body_id(self, name: str) -> int:
        out = ffi.new("int32_t*")
        check(lib.scp_model_find_body(self.handle, name.encode(), out))
        return int(out[0])



class World(OwnedHandle):
    """A mutable simulation of a Model. One thread at a time."""

    _kind = "world"

    def __init__(self, model: Model) -> None:
        self.model = model
        out = ffi.new("scp_world**")
        check(lib.scp_world_create(model.handle, out))
        self._own(out[0], lib.scp_world_free)
        self._state = np.empty(model.state_size, dtype=np.uint8)

    def reset(self) -> None:
        check(lib.scp_world_reset(self.handle))

    def step(self, actions: Sequence[float] | np.ndarray) -> None:
        """One action per DOF in [-1, 1], each held for steps_per_action physics steps."""
        try:
            values = np.ascontiguousarray(actions, dtype=np.float64)
        except (TypeError, ValueError) as error:
            raise InvalidArgumentError(f"actions: expected {self.model.dof_count} numbers ({error})") from None
        if values.shape != (self.model.dof_count,):
            raise InvalidArgumentError(
                f"actions: expected shape ({self.model.dof_count},) (one value per DOF), got {values.shape}"
            )
        check(lib.scp_world_step(self.handle, ffi.cast("const double*", ffi.from_buffer(values)), values.size))

    def get_state(self) -> bytes:
        """The flat, self-contained state. Also drops contact caches, so the world continues exactly as a
        world restored from these bytes would."""
        check(lib.scp_world_get_state(self.handle, _pointer(self._state, "uint8_t*"), self._state.size))
        return self._state.tobytes()

    def set_state(self, state: bytes | bytearray | memoryview | np.ndarray) -> None:
        if isinstance(state, np.ndarray):
            if state.dtype != np.uint8 or state.ndim != 1:
                raise InvalidArgumentError(f"state: expected a 1-D uint8 array, got {state.dtype} {state.shape}")
            state = np.ascontiguousarray(state)
        elif not isinstance(state, (bytes, bytearray, memoryview)):
            raise InvalidArgumentError(f"state: expected bytes, got {type(state).__name__}")
        buffer = ffi.from_buffer(state)
        check(lib.scp_world_set_state(self.handle, ffi.cast("const uint8_t*", buffer), len(buffer)))

    def set_robot_state(self, source: Model, state: bytes | bytearray | memoryview) -> None:
        """Put the robot where a state of another model of the same robot (same robot_fingerprint, e.g. the
        scene this world's model is a control of) has it: time, base, joints and drives. Objects go where this
        model's scene puts them, at rest."""
        if not isinstance(source, Model):
            raise InvalidArgumentError(f"source: expected a Model, got {type(source).__name__}")
        if not isinstance(state, (bytes, bytearray, memoryview)):
            raise InvalidArgumentError(f"state: expected bytes, got {type(state).__name__}")
        buffer = ffi.from_buffer(state)
        check(lib.scp_world_set_robot_state(self.handle, source.handle, ffi.cast("const uint8_t*", buffer),
                                            len(buffer)))

    def sample_start(self, seed: int, options: SamplerOptions | None = None) -> bytes:
        """Put the world into the start state drawn from seed; returns that state."""
        if not isinstance(seed, (int, np.integer)) or not 0 <= int(seed) < 2**64:
            raise InvalidArgumentError(f"seed: expected an integer in [0, 2**64), got {seed!r}")
        c_options = sampler_options_struct(options or SamplerOptions())
        check(lib.scp_world_sample_start(self.handle, int(seed), c_options))
        return self.get_state()

    def joint_positions(self) -> np.ndarray:
        out = np.empty(self.model.dof_count, dtype=np.float64)
        check(lib.scp_world_get_joint_positions(self.handle, _pointer(out, "double*"), out.size))
        return out

    def joint_velocities(self) -> np.ndarray:
        out = np.empty(self.model.dof_count, dtype=np.float64)
        check(lib.scp_world_get_joint_velocities(self.handle, _pointer(out, "double*"), out.size))
        return out

    def body_pose(self, body: int | str) -> np.ndarray:
        """[x, y, z, qx, qy, qz, qw] of a body's frame, by id or name."""
        body_id = self.model.body_id(body) if isinstance(body, str) else int(body)
        out = np.empty(7, dtype=np.float64)
        check(lib.scp_world_get_body_pose(self.handle, body_id, _pointer(out, "double*"), 7))
        return out

    def deepest_penetration(self, include_support: bool = True) -> tuple[float, int, int]:
        """(depth in m, body a, body b): the deepest overlap of two bodies in the last collision pass; (0, 0, 0)
        when nothing overlaps. include_support=False leaves out the robot's wheels and casters on the floor."""
        depth = ffi.new("double*")
        a, b = ffi.new("int32_t*"), ffi.new("int32_t*")
        check(lib.scp_world_get_deepest_penetration(self.handle, 1 if include_support else 0, depth, a, b))
        return float(depth[0]), int(a[0]), int(b[0])

    def object_poses(self) -> np.ndarray:
        """(object_count, 7) poses of the movable objects, in Model.object_body_ids order."""
        out = np.empty((self.model.object_count, 7), dtype=np.float64)
        check(lib.scp_world_get_object_poses(self.handle, _pointer(out, "double*"), out.size))
        return out

    def contacts(self) -> list[tuple[int, int]]:
        """Body-id pairs (a < b) touching after the last physics step."""
        count = ffi.new("size_t*")
        check(lib.scp_world_get_contacts(self.handle, ffi.NULL, 0, count))
        pairs = np.empty((int(count[0]), 2), dtype=np.int32)
        if pairs.size:
            check(lib.scp_world_get_contacts(self.handle, _pointer(pairs, "int32_t*"), len(pairs), count))
        return [(int(a), int(b)) for a, b in pairs[: int(count[0])]]

    def settle(self, max_steps: int) -> int:
        """Hold every DOF still until each acceleration-limited drive has reached its commanded position, at
        most max_steps physics steps; returns the steps taken (0 for a robot without such drives). A model with
        scheduled elements (Model.scheduled_body_ids) always takes max_steps, so branches end at one time."""
        if not isinstance(max_steps, (int, np.integer)) or not 0 <= int(max_steps) < 2**31:
            raise InvalidArgumentError(f"max_steps: expected an integer >= 0, got {max_steps!r}")
        out = ffi.new("int32_t*")
        check(lib.scp_world_settle(self.handle, int(max_steps), out))
        return int(out[0])

    def contact_log(self) -> np.ndarray:
        """Every pair (a robot link and a scene element or another link) that touched since the log was last
        cleared (by set_state, sample_start, reset or clear_contact_log), as a CONTACT_DTYPE array sorted by
        body ids: body_a, body_b, first_step (physics steps since the clear), support (1: a wheel or caster on
        the floor), max_impulse (N s)."""
        count = ffi.new("size_t*")
        check(lib.scp_world_get_contact_log(self.handle, ffi.NULL, 0, count))
        out = np.zeros(int(count[0]), dtype=CONTACT_DTYPE)
        if out.size:
            check(lib.scp_world_get_contact_log(self.handle, ffi.cast("scp_contact*", ffi.from_buffer(out)),
                                                out.size, count))
        return out

    def clear_contact_log(self) -> None:
        check(lib.scp_world_clear_contact_log(self.handle))

    def effort_saturated(self) -> np.ndarray:
        """(dof_count,) bool: the DOF's drive gave its full effort in some physics step since the log's clear."""
        out = np.zeros(self.model.dof_count, dtype=np.uint8)
        check(lib.scp_world_get_effort_saturated(self.handle, _pointer(out, "uint8_t*"), out.size))
        return out.astype(bool)

    @property
    def time(self) -> float:
        return float(lib.scp_world_time(self.handle))

    def physics_counters(self) -> PhysicsCounters:
        """Solver rows, iterations and stage times of the steps since creation or reset_physics_counters()."""
        out = ffi.new("scp_physics_counters*")
        check(lib.scp_world_get_physics_counters(self.handle, out))
        return PhysicsCounters.from_struct(out)

    def reset_physics_counters(self) -> None:
        lib.scp_world_reset_physics_counters(self.handle)



class Renderer(OwnedHandle):
    """The robot camera's off-screen view. backend: "auto" (SCP_GL or EGL, then OSMesa), "egl" or "osmesa"; an
    option left None is scp_renderer_options_default's (128 x 128 pixels, 90 degrees vertical)."""

    _kind = "renderer"

    def __init__(
        self,
        model: Model,
        *,
        width: int | None = None,
        height: int | None = None,
        fov_y_deg: float | None = None,
        near_clip: float | None = None,
        far_clip: float | None = None,
        backend: str = "auto",
    ) -> None:
        self.model = model
        options = renderer_options(c_defaults("scp_renderer_options"), width=width, height=height,
                                   fov_y_deg=fov_y_deg, near_clip=near_clip, far_clip=far_clip, backend=backend)
        out = ffi.new("scp_renderer**")
        check(lib.scp_renderer_create(model.handle, options, out))
        self._own(out[0], lib.scp_renderer_free)
        info = ffi.new("scp_renderer_info*")
        check(lib.scp_renderer_get_info(self._handle, info))
        self.width, self.height = int(info.width), int(info.height)
        self.backend = {v: k for k, v in GL_BACKENDS.items()}[int(info.backend)]
        self.gl_vendor = ffi.string(info.gl_vendor).decode()
        self.gl_renderer = ffi.string(info.gl_renderer).decode()
        self.gl_version = ffi.string(info.gl_version).decode()

    def render(
        self, world: World, out: np.ndarray | None = None, body_ids: np.ndarray | bool = False
    ) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
        """RGB image (height, width, 3) uint8, row 0 at the top; with body_ids=True (or an (height, width)
        int32 array to fill) also the per-pixel body id (0 = nothing)."""
        shape = (self.height, self.width)
        rgb = np.empty(shape + (3,), np.uint8) if out is None else _checked_array(out, np.uint8, shape + (3,), "out")
        ids: np.ndarray | None = None
        if body_ids is True:
            ids = np.empty(shape, np.int32)
        elif isinstance(body_ids, np.ndarray):
            ids = _checked_array(body_ids, np.int32, shape, "body_ids")
        elif body_ids is not False:
            raise InvalidArgumentError("body_ids: expected True, False or an int32 array")
        if world.model.state_size != self.model.state_size or world.model.body_names != self.model.body_names:
            raise InvalidArgumentError("render: the world was built from another model than the renderer")
        check(
            lib.scp_render(
                self.handle,
                world.handle,
                _pointer(rgb, "uint8_t*"),
                rgb.size,
                _pointer(ids, "int32_t*") if ids is not None else ffi.NULL,
                ids.size if ids is not None else 0,
            )
        )
        return (rgb, ids) if ids is not None else rgb

