"""Batches of SC-experiments on the engine's worker threads (one world and GL context each), written into
numpy buffers by one C call that releases the GIL."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from ..errors import InvalidArgumentError
from .binding import OwnedHandle, check, ffi, lib, pointer
from .model import Model
from .options import c_defaults, renderer_options, sampler_options_struct, SamplerOptions
from .world import CONTACT_DTYPE, PhysicsCounters

__all__ = ["Pool", "BatchResult", "StageTimes", "DEFAULT_SETTLE_S"]

# Longest hold after the last action of a branch before its image (drives with an acceleration limit, and every
# drive under position actions, lag behind their commanded position and arrive during it).
DEFAULT_SETTLE_S = 0.5


@dataclass
class BatchResult:
    """Per experiment and branch (0: the sequence, 1: its permutation)."""

    images: np.ndarray           # (n, 2, H, W, 3) uint8
    base_poses: np.ndarray       # (n, 2, 7)
    object_poses: np.ndarray     # (n, 2, objects, 7)
    joint_positions: np.ndarray  # (n, 2, dofs)
    reached_limit: np.ndarray    # (n, 2) bool
    effort_saturated: np.ndarray  # (n, 2) bool: the acting drive gave its full effort in some step
    contacts: np.ndarray         # (n, 2, contacts_per_branch) CONTACT_DTYPE, the first contact_counts valid
    contact_counts: np.ndarray   # (n, 2) int32: pairs that touched (more than fit when > contacts_per_branch)
    final_states: np.ndarray | None  # (n, 2, state_size) uint8 when requested
    body_ids: np.ndarray | None = None  # (n, 2, H, W) int32 when requested: per-pixel body ids of the final frames
    # When requested (action_frames): the view after each action as played, before the settle.
    action_images: np.ndarray | None = None    # (n, 2, length, H, W, 3) uint8
    action_body_ids: np.ndarray | None = None  # (n, 2, length, H, W) int32, with body_ids and action_frames
    action_effort_saturated: np.ndarray | None = None  # (n, 2, length) bool: full effort during that action
    action_joint_positions: np.ndarray | None = None  # (n, 2, length, dofs)

    def branch_contacts(self, experiment: int, branch: int) -> np.ndarray:
        """The contact log of one branch (what fitted in the buffer)."""
        count = min(int(self.contact_counts[experiment, branch]), self.contacts.shape[2])
        return self.contacts[experiment, branch, :count]


@dataclass
class StageTimes:
    """Seconds the pool's workers spent in each stage of its experiments (restore, physics, render, readout),
    summed over the threads, and the experiments run."""

    restore_s: float
    physics_s: float
    render_s: float
    readout_s: float
    experiments: int


def _int_array(values: Any, shape: tuple[int, ...], name: str) -> np.ndarray:
    array = np.ascontiguousarray(values, dtype=np.int32)
    if array.shape != shape:
        raise InvalidArgumentError(f"{name}: expected shape {shape}, got {array.shape}")
    return array


class Pool(OwnedHandle):
    """num_threads worker threads (0: one per core), each with its own world and renderer."""

    _kind = "pool"

    def __init__(self, model: Model, *, num_threads: int = 0, width: int | None = None, height: int | None = None,
                 fov_y_deg: float | None = None, backend: str = "auto") -> None:
        self.model = model
        options = c_defaults("scp_pool_options")
        options.num_threads = int(num_threads)
        renderer_options(options.renderer, width=width, height=height, fov_y_deg=fov_y_deg, backend=backend)
        out = ffi.new("scp_pool**")
        check(lib.scp_pool_create(model.handle, options, out))
        self._own(out[0], lib.scp_pool_free)
        self.width, self.height = int(options.renderer.width), int(options.renderer.height)
        self.num_threads = int(lib.scp_pool_thread_count(self._handle))

    def sample_starts(self, seeds: Sequence[int], options: SamplerOptions | None = None) -> np.ndarray:
        """(len(seeds), state_size) uint8: the start state of each seed, drawn on the worker threads."""
        seed_array = np.ascontiguousarray(seeds, dtype=np.uint64)
        if seed_array.ndim != 1 or seed_array.size == 0:
            raise InvalidArgumentError("seeds: expected a non-empty 1-D sequence of integers")
        c_options = sampler_options_struct(options or SamplerOptions())
        out = np.empty((seed_array.size, self.model.state_size), dtype=np.uint8)
        check(lib.scp_pool_sample_starts(self.handle, ffi.cast("const uint64_t*", ffi.from_buffer(seed_array)),
                                         seed_array.size, c_options, pointer(out, "uint8_t*"), out.size))
        return out

    def run(self, starts: np.ndarray, start_index: Sequence[int], dofs: Sequence[int], values: np.ndarray,
            permutations: np.ndarray, *, final_states: bool = False, settle_steps: int = 0,
            contacts_per_branch: int = 64, body_ids: bool = False, action_frames: bool = False) -> BatchResult:
        """Runs experiment i from starts[start_index[i]] on DOF dofs[i] with values[i] and values[i][perm[i]];
        each branch then settles for at most settle_steps physics steps (World.settle) before its image.
        body_ids: also return each final frame's per-pixel body ids (an instance-segmentation sensor).
        action_frames: also the view after every action (and its body ids with body_ids) and whether the acting
        drive saturated during it: a render per action, so about `length` times the rendering."""
        model = self.model
        for name, value in (("settle_steps", settle_steps), ("contacts_per_branch", contacts_per_branch)):
            if not isinstance(value, (int, np.integer)) or not 0 <= int(value) <= 1_000_000:
                raise InvalidArgumentError(f"{name}: expected an integer in [0, 1000000], got {value!r}")
        starts = np.ascontiguousarray(starts, dtype=np.uint8)
        if starts.ndim != 2 or starts.shape[1] != model.state_size:
            raise InvalidArgumentError(f"starts: expected shape (count, {model.state_size}) uint8, got {starts.shape}")
        values = np.ascontiguousarray(values, dtype=np.float64)
        if values.ndim != 2:
            raise InvalidArgumentError(f"values: expected shape (experiments, length), got {values.shape}")
        count, length = values.shape
        start_index = _int_array(start_index, (count,), "start_index")
        dof_array = _int_array(dofs, (count,), "dofs")
        permutation_array = _int_array(permutations, (count, length), "permutations")
        result = BatchResult(
            images=np.empty((count, 2, self.height, self.width, 3), np.uint8),
            base_poses=np.empty((count, 2, 7)),
            object_poses=np.empty((count, 2, model.object_count, 7)),
            joint_positions=np.empty((count, 2, model.dof_count)),
            reached_limit=np.empty((count, 2), np.uint8),
            effort_saturated=np.empty((count, 2), np.uint8),
            contacts=np.zeros((count, 2, int(contacts_per_branch)), CONTACT_DTYPE),
            contact_counts=np.zeros((count, 2), np.int32),
            final_states=np.empty((count, 2, model.state_size), np.uint8) if final_states else None,
            body_ids=np.empty((count, 2, self.height, self.width), np.int32) if body_ids else None,
        )
        if action_frames:
            result.action_images = np.empty((count, 2, length, self.height, self.width, 3), np.uint8)
            result.action_effort_saturated = np.empty((count, 2, length), np.uint8)
            result.action_joint_positions = np.empty((count, 2, length, model.dof_count))
            if body_ids:
                result.action_body_ids = np.empty((count, 2, length, self.height, self.width), np.int32)
        batch = ffi.new("scp_batch*")
        batch.experiment_count = count
        batch.start_states = ffi.cast("const uint8_t*", ffi.from_buffer(starts))
        batch.start_states_size = starts.size
        batch.start_count, batch.state_size = starts.shape
        batch.start_index = ffi.cast("const int32_t*", ffi.from_buffer(start_index))
        batch.start_index_size = start_index.size
        batch.dofs = ffi.cast("const int32_t*", ffi.from_buffer(dof_array))
        batch.dofs_size = dof_array.size
        batch.length = length
        batch.values = ffi.cast("const double*", ffi.from_buffer(values))
        batch.values_size = values.size
        batch.permutations = ffi.cast("const int32_t*", ffi.from_buffer(permutation_array))
        batch.permutations_size = permutation_array.size
        batch.settle_steps = int(settle_steps)
        batch.contacts_per_branch = int(contacts_per_branch)
        if result.contacts.size:
            batch.contacts = ffi.cast("scp_contact*", ffi.from_buffer(result.contacts))
            batch.contacts_size = result.contacts.size
        outputs = [("images", "uint8_t*"), ("base_poses", "double*"), ("joint_positions", "double*"),
                   ("reached_limit", "uint8_t*"), ("contact_counts", "int32_t*"), ("effort_saturated", "uint8_t*"),
                   ("final_states", "uint8_t*"), ("body_ids", "int32_t*"), ("action_images", "uint8_t*"),
                   ("action_body_ids", "int32_t*"), ("action_joint_positions", "double*"),
                   ("action_effort_saturated", "uint8_t*")]
        if model.object_count:
            outputs.append(("object_poses", "double*"))
        for name, ctype in outputs:  # an output left None stays NULL with size 0
            array = getattr(result, name)
            if array is not None:
                setattr(batch, name, pointer(array, ctype))
                setattr(batch, f"{name}_size", array.size)
        check(lib.scp_pool_run(self.handle, batch))
        result.reached_limit = result.reached_limit.astype(bool)
        result.effort_saturated = result.effort_saturated.astype(bool)
        if result.action_effort_saturated is not None:
            result.action_effort_saturated = result.action_effort_saturated.astype(bool)
        return result

    def stage_times(self) -> StageTimes:
        """Seconds the workers spent restoring, stepping, rendering and reading out, summed since creation or
        reset_stage_times(), and the experiments run."""
        out = ffi.new("scp_stage_times*")
        check(lib.scp_pool_get_stage_times(self.handle, out))
        return StageTimes(out.restore_s, out.physics_s, out.render_s, out.readout_s, int(out.experiments))

    def physics_counters(self) -> PhysicsCounters:
        """The workers' solver rows, iterations and physics stage times, summed (reset with the stage times)."""
        out = ffi.new("scp_physics_counters*")
        check(lib.scp_pool_get_physics_counters(self.handle, out))
        return PhysicsCounters.from_struct(out)

    def reset_stage_times(self) -> None:
        """Resets the stage times and the physics counters."""
        lib.scp_pool_reset_stage_times(self.handle)

