"""World: a mutable simulation of a Model over its C handle (state vectors, actions, contacts, object poses, the
solver's counters). Arrays cross the boundary without copies, after dtype and shape checks."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from ..errors import InvalidArgumentError
from .binding import OwnedHandle, check, ffi, lib, pointer
from .model import Model
from .options import SamplerOptions, sampler_options_struct

__all__ = ["World", "CONTACT_DTYPE", "PhysicsCounters"]

# One scp_contact: a pair that touched, when it first did (physics step), whether it is support (a wheel or
# caster on the floor) and its largest impulse (N s).
CONTACT_DTYPE = np.dtype([("body_a", "<i4"), ("body_b", "<i4"), ("first_step", "<i4"), ("support", "<i4"),
                          ("max_impulse", "<f8")], align=True)
if CONTACT_DTYPE.itemsize != ffi.sizeof("scp_contact"):
    raise ImportError(f"scp_contact is {ffi.sizeof('scp_contact')} bytes in C but {CONTACT_DTYPE.itemsize} in numpy")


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
    unconverged_solves: int

    @classmethod
    def from_struct(cls, out: Any) -> "PhysicsCounters":
        """The counters of a filled scp_physics_counters struct."""
        return cls(int(out.steps), int(out.island_solves), int(out.iterations), int(out.contact_rows),
                   int(out.friction_rows), int(out.joint_rows), float(out.collision_s), float(out.setup_s),
                   float(out.iterate_s), float(out.step_s), int(out.solver_fallbacks),
                   int(out.unconverged_solves))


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
        """Back to the model's initial configuration (scp_world_reset): the robot at the origin with its joints at 0
        (clamped into limits), the objects where the scene puts them, all at rest."""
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
        check(lib.scp_world_get_state(self.handle, pointer(self._state, "uint8_t*"), self._state.size))
        return self._state.tobytes()

    def set_state(self, state: bytes | bytearray | memoryview | np.ndarray) -> None:
        """Restores a state from get_state (bytes or a 1-D uint8 array) bit for bit; StateError when it is
        truncated, corrupt or from another model."""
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
        """(dof_count,) float64: each DOF's joint position (rad or m), in the model's DOF order."""
        out = np.empty(self.model.dof_count, dtype=np.float64)
        check(lib.scp_world_get_joint_positions(self.handle, pointer(out, "double*"), out.size))
        return out

    def joint_velocities(self) -> np.ndarray:
        """(dof_count,) float64: each DOF's joint velocity (rad/s or m/s), in the model's DOF order."""
        out = np.empty(self.model.dof_count, dtype=np.float64)
        check(lib.scp_world_get_joint_velocities(self.handle, pointer(out, "double*"), out.size))
        return out

    def body_pose(self, body: int | str) -> np.ndarray:
        """[x, y, z, qx, qy, qz, qw] of a body's frame, by id or name."""
        body_id = self.model.body_id(body) if isinstance(body, str) else int(body)
        out = np.empty(7, dtype=np.float64)
        check(lib.scp_world_get_body_pose(self.handle, body_id, pointer(out, "double*"), 7))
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
        check(lib.scp_world_get_object_poses(self.handle, pointer(out, "double*"), out.size))
        return out

    def contacts(self) -> list[tuple[int, int]]:
        """Body-id pairs (a < b) touching after the last physics step."""
        count = ffi.new("size_t*")
        check(lib.scp_world_get_contacts(self.handle, ffi.NULL, 0, count))
        pairs = np.empty((int(count[0]), 2), dtype=np.int32)
        if pairs.size:
            check(lib.scp_world_get_contacts(self.handle, pointer(pairs, "int32_t*"), len(pairs), count))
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
        """Empties the contact log (contact_log()) and the effort-saturation flags without touching the state."""
        check(lib.scp_world_clear_contact_log(self.handle))

    def effort_saturated(self) -> np.ndarray:
        """(dof_count,) bool: the DOF's drive gave its full effort in some physics step since the log's clear."""
        out = np.zeros(self.model.dof_count, dtype=np.uint8)
        check(lib.scp_world_get_effort_saturated(self.handle, pointer(out, "uint8_t*"), out.size))
        return out.astype(bool)

    @property
    def time(self) -> float:
        """The world's simulated time, s: part of its state (set_state restores it; scp_world_time)."""
        return float(lib.scp_world_time(self.handle))

    def physics_counters(self) -> PhysicsCounters:
        """Solver rows, iterations and stage times of the steps since creation or reset_physics_counters()."""
        out = ffi.new("scp_physics_counters*")
        check(lib.scp_world_get_physics_counters(self.handle, out))
        return PhysicsCounters.from_struct(out)

    def reset_physics_counters(self) -> None:
        """Sets the physics counters to zero."""
        lib.scp_world_reset_physics_counters(self.handle)
