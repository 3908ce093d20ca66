"""Model: an immutable robot + scene + physics options over its C handle, shareable by many worlds and renderers;
its DOFs (DofInfo), bodies, grip point and forward kinematics."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from ..errors import InvalidArgumentError
from . import assets
from .binding import OwnedHandle, check, ffi, lib
from .model_spec import ModelSpec, model_options_record
from .options import BODY_KINDS, JOINT_TYPES

__all__ = ["Model", "DofInfo"]


def _shown_path(text: str) -> str:
    """A bundled file as "assets/..." (the same on every machine), any other as given."""
    path, bundled = Path(text), assets.assets_dir()
    return f"assets/{path.relative_to(bundled)}" if path.is_relative_to(bundled) else text


@dataclass(frozen=True)
class DofInfo:
    """One DOF's joint, as Model.dofs lists them: name, type ("revolute", "continuous", "prismatic"), limits
    (rad or m, when has_limits), max_velocity (what an action of 1 commands), max_effort (after
    motor_effort_scale) and the body id of the joint's child link."""

    name: str
    type: str
    has_limits: bool
    lower: float
    upper: float
    max_velocity: float
    max_effort: float
    body_id: int


class Model(OwnedHandle):
    """An immutable robot + scene + physics options; shareable by many worlds and renderers.

    robot and scene are bundled names ("fetch", "apartment") or file paths; scene=None gives a bare floor.
    scene_content keeps "all" of the scene, its "static" elements (no movable objects) or its "floor" alone;
    actions chooses what an action value commands ("velocity" targets or "position" displacements, see
    scp_action_interface). drives picks how the joints are driven: "urdf" (the robot file's drives), "paper"
    (the paper's simulator, with its robot variant where the robot has one) or "real" (the real robot's
    controllers, for robots with a description of them); see docs/drives.md. grip_link and grip_offset (m, in
    that link's frame) set the grip point the RL tasks measure the gripper by; by default the robot's grip
    description (<robot>.grip.json beside the file) or the deepest link's origin. friction_shape="box" bounds
    each friction direction of every contact on its own where sequential impulse gives the robot's contacts a
    circle (scp_friction_shape; the other solvers always use a box). Model.with_scene_content gives
    the same robot and physics with less of the scene.
    """

    _kind = "model"

    def __init__(self, robot: str | Path | None = None, scene: str | Path | None | object = ..., *,
                 spec: Any = None, **options: Any) -> None:
        """robot and scene as ModelSpec's (omitted: spec's, or 'fetch' and 'apartment'); spec: a ModelSpec to start
        from (default: every option at its default); options: any other ModelSpec field, by name, changed from
        spec (model_option_table() lists them, with what each accepts)."""
        spec = ModelSpec() if spec is None else spec
        if robot is not None:
            options["robot"] = robot
        if scene is not ...:
            options["scene"] = scene
        self.spec = spec.replace(**options)
        self.robot_path = assets.robot_path(self.spec.robot)
        self.scene_path = assets.scene_path(self.spec.scene) if self.spec.scene is not None else None
        self.drives = self.spec.drives
        self.scene_content = self.spec.scene_content
        self.actions = self.spec.actions
        self.friction_shape = self.spec.friction_shape
        self.solver = self.spec.solver
        self.scene_seed = self.spec.scene_seed
        options_struct = ffi.new("scp_model_options*")
        lib.scp_model_options_default(options_struct)
        keep: list[Any] = []
        files = {"robot": self.robot_path, "scene": self.scene_path}
        self.spec.fill(options_struct, keep, lambda name, value: str(files.get(name) or value))
        self.camera_offset = self.spec.camera_offset
        self.physics_dt = self.spec.physics_dt
        self.steps_per_action = self.spec.steps_per_action
        # Every option the model is made with, defaults included (run.json records it).
        self.options = model_options_record(options_struct, shown_path=_shown_path)
        out = ffi.new("scp_model**")
        check(lib.scp_model_create(options_struct, out))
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
        return Model(spec=self.spec.replace(scene_content=scene_content))

    @property
    def object_names(self) -> list[str]:
        """The movable objects' names, in object order (as object_body_ids)."""
        return [self.body_names[b] for b in self.object_body_ids]

    def dof_index(self, name: str) -> int:
        """The index of the DOF driven by the joint called name, in the model's DOF order (InvalidArgumentError
        naming it when it is not a DOF)."""
        out = ffi.new("int32_t*")
        check(lib.scp_model_find_dof(self.handle, name.encode(), out))
        return int(out[0])

    def body_id(self, name: str) -> int:
        """The body id of the link or scene element called name (InvalidArgumentError naming it when there is none)."""
        out = ffi.new("int32_t*")
        check(lib.scp_model_find_body(self.handle, name.encode(), out))
        return int(out[0])
