"""SC-experiments: from one start state, play an action sequence on one DOF and a permutation of it, and keep
both final camera images and what the simulator knows about the two outcomes.

Randomness is derived from (run seed, trial, DOF) alone, so any experiment can be recomputed on its own: that is
what makes interrupted runs resumable with identical results."""

from __future__ import annotations

import hashlib
import math
from dataclasses import asdict, dataclass, field
from typing import Any, Sequence

import numpy as np

from ..engine.model import Model
from ..engine.options import SamplerOptions
from ..engine.renderer import Renderer
from ..engine.world import World
from ..engine.pool import DEFAULT_SETTLE_S, BatchResult, Pool
from ..engine.starts import sample_trial_start, sample_trial_starts
from ..errors import InvalidArgumentError

# Tolerances of the state-space reference (the simulator's view of "did anything end differently").
POSITION_TOLERANCE_M = 1e-3
ANGLE_TOLERANCE_RAD = np.radians(1.0)
JOINT_TOLERANCE = 1e-3  # rad or m
# Controls of an SC-experiment: the same robot start, sequences and permutations played again in the scene with
# less in it (Model.with_scene_content), so that what the scene adds can be told from what the robot does alone.
# "empty" keeps the floor only, "static" removes the movable objects.
CONTROLS = {"none": None, "empty": "floor", "static": "static"}


def sample_sequence(run_seed: int, trial: int, dof: int, length: int,
                    scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Action values uniform in [-scale, scale] (the same draws for every scale) and a permutation of their
    order other than the identity."""
    if length < 2:
        raise InvalidArgumentError(f"length: a sequence needs at least 2 actions to have a permutation, got {length}")
    check_action_scale(scale)
    rng = np.random.default_rng([run_seed, trial, dof, 1])
    values = rng.uniform(-1.0, 1.0, length) * scale
    permutation = rng.permutation(length)
    while np.array_equal(permutation, np.arange(length)):
        permutation = rng.permutation(length)
    return values, permutation


def check_action_scale(scale: float) -> None:
    if not (isinstance(scale, (int, float)) and 0 < scale <= 1):
        raise InvalidArgumentError(f"action_scale (--action-scale): expected a number in (0, 1] (actions lie in "
                                   f"[-1, 1]), got {scale!r}")


def check_control(control: str) -> None:
    if control not in CONTROLS:
        raise InvalidArgumentError(f"control (--control): expected one of {', '.join(CONTROLS)}, got {control!r}")


def angle_between(q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    dot = np.abs(np.sum(q1 * q2, axis=-1)).clip(0.0, 1.0)
    return 2.0 * np.arccos(dot)


@dataclass
class Outcome:
    """One branch's end: camera image, the simulator's state summary and what the robot touched."""

    image: np.ndarray
    object_poses: np.ndarray
    base_pose: np.ndarray
    joints: np.ndarray
    reached_limit: bool
    effort_saturated: bool  # the acting drive gave its full effort in some physics step
    contacts: np.ndarray  # CONTACT_DTYPE: the branch's contact log
    contacts_dropped: int = 0  # pairs that did not fit in the batch's contact buffer
    final_state: np.ndarray | None = None  # the world's state bytes at the branch's end


# One logged contact of a branch, as stored: [robot link, other body, other's category ("robot_link", "floor",
# "wall", "furniture" or "object"), first physics step, largest impulse (N s), 1 if support (a wheel or caster
# on the floor) else 0].
ContactEntry = list


def contact_entries(model: Model, contacts: np.ndarray) -> list[ContactEntry]:
    entries = []
    for contact in contacts:
        a, b = int(contact["body_a"]), int(contact["body_b"])
        entries.append([model.body_names[a], model.body_names[b], model.body_categories[b],
                        int(contact["first_step"]), float(contact["max_impulse"]), int(contact["support"])])
    return entries


@dataclass
class ExperimentRecord:
    trial: int
    dof: int
    dof_name: str
    sequence: list[float]
    permutation: list[int]
    identical_images: bool
    moved_objects: list[str]  # objects whose end pose differs between the branches
    base_moved: bool
    robot_differs: bool  # some joint ends more than JOINT_TOLERANCE apart
    reached_limit: bool  # the acting joint sat at a limit after some action, in either branch
    effort_saturated: bool = False  # the acting drive gave its full effort in either branch
    contacts: list[list[ContactEntry]] = field(default_factory=lambda: [[], []])  # per branch
    contacts_dropped: int = 0  # pairs left out of the log (buffer full), both branches together
    distance: float = float("nan")
    # Fraction of the camera's pixels whose colour differs between the start view and the first branch's final
    # view: whether the DOF's actions showed at all (None where not measured: control worlds, single runs).
    view_change: float | None = None
    # Per branch, the SHA-256 (first 32 hex digits) of the world's state bytes at its end: the physics outcome in
    # full, so that a replay can show it is byte-identical ([] in runs made before 0.12).
    state_digests: list[str] = field(default_factory=list)

    @property
    def state_commutes(self) -> bool:
        return not (self.moved_objects or self.base_moved or self.robot_differs)

    def scene_contacts(self) -> list[ContactEntry]:
        """Contacts of the robot with scene elements in either branch, support (wheels and casters on the
        floor) left out."""
        return [c for branch in self.contacts for c in branch if c[2] != "robot_link" and not c[5]]

    def self_contacts(self) -> list[ContactEntry]:
        return [c for branch in self.contacts for c in branch if c[2] == "robot_link"]

    @property
    def touched_scene(self) -> bool:
        return bool(self.scene_contacts())

    def cause(self) -> str:
        """The main reason the two branches differ, read from what the robot touched and the simulator's
        state, in this precedence (the first that applies): moved object, blocked by static (furniture, wall or
        floor outside the support), self-collision, joint limit, effort saturation (with a joint ending
        differently), base moved (the robot may have touched an object that did not move), none found."""
        return self.explain()[0]

    def explain(self) -> tuple[str, str]:
        """(cause, which): the cause as in cause() and the bodies it names ("" when none)."""
        scene = self.scene_contacts()
        if self.moved_objects:
            touched = {c[1] for c in scene if c[2] == "object"}
            named = sorted(self.moved_objects, key=lambda name: (name not in touched, name))
            return "moved object", ", ".join(named)
        statics = [c for c in scene if c[2] in ("floor", "wall", "furniture")]
        if statics:
            strongest = max(statics, key=lambda c: c[4])
            return "blocked by static", f"{strongest[1]} ({strongest[2]})"
        links = self.self_contacts()
        if links:
            strongest = max(links, key=lambda c: c[4])
            return "self-collision", f"{strongest[0]}-{strongest[1]}"
        if self.reached_limit:
            return "joint limit", self.dof_name
        if self.effort_saturated and self.robot_differs:  # the drive could not follow, so the pose depends on order
            return "effort saturation", self.dof_name
        if self.base_moved:
            return "base moved", ""
        return "none found", ""

    def to_json(self) -> dict[str, Any]:
        data = asdict(self)
        data["state_commutes"] = self.state_commutes
        data["touched_scene"] = self.touched_scene
        data["cause"], data["cause_bodies"] = self.explain()
        return data

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> "ExperimentRecord":
        fields = {k: data[k] for k in cls.__dataclass_fields__ if k in data}
        return cls(**fields)


def make_record(model: Model, trial: int, dof: int, values: np.ndarray, permutation: np.ndarray,
                first: Outcome, second: Outcome) -> ExperimentRecord:
    """Compares the two branches of an experiment: images, the simulator's state and the contact logs."""
    objects_a, objects_b = first.object_poses, second.object_poses
    moved = (np.linalg.norm(objects_a[:, :3] - objects_b[:, :3], axis=1) > POSITION_TOLERANCE_M) | \
            (angle_between(objects_a[:, 3:], objects_b[:, 3:]) > ANGLE_TOLERANCE_RAD)
    base_moved = bool(np.linalg.norm(first.base_pose[:3] - second.base_pose[:3]) > POSITION_TOLERANCE_M
                      or angle_between(first.base_pose[3:], second.base_pose[3:]) > ANGLE_TOLERANCE_RAD)
    return ExperimentRecord(
        trial=trial, dof=dof, dof_name=model.dof_names[dof],
        sequence=[float(v) for v in values], permutation=[int(p) for p in permutation],
        identical_images=first.image.tobytes() == second.image.tobytes(),
        moved_objects=[model.object_names[i] for i in np.flatnonzero(moved)],
        base_moved=base_moved,
        robot_differs=bool(np.abs(first.joints - second.joints).max() > JOINT_TOLERANCE),
        reached_limit=bool(first.reached_limit or second.reached_limit),
        effort_saturated=bool(first.effort_saturated or second.effort_saturated),
        contacts=[contact_entries(model, first.contacts), contact_entries(model, second.contacts)],
        contacts_dropped=first.contacts_dropped + second.contacts_dropped,
        state_digests=[state_digest(o.final_state) for o in (first, second) if o.final_state is not None],
    )


def state_digest(state: np.ndarray) -> str:
    """The first 32 hex digits of the SHA-256 of a world state's bytes."""
    return hashlib.sha256(np.ascontiguousarray(state, dtype=np.uint8).tobytes()).hexdigest()[:32]


def changed_pixel_fraction(before: np.ndarray, after: np.ndarray) -> float:
    """Fraction of pixels whose colour differs (in any channel) between two (H, W, 3) views."""
    return float(np.any(before != after, axis=2).mean())


@dataclass
class SimulatedTrial:
    """Every DOF's SC-experiment from one start state: the records (distances not yet set) and the final image
    pairs, (dofs, H, W, 3) each; with a control, the same experiments in the control world."""

    trial: int
    records: list[ExperimentRecord]
    first: np.ndarray
    second: np.ndarray
    control: "SimulatedTrial | None" = None


class ExperimentRunner:
    """Runs SC-experiments: whole trials as one batch on the engine's worker threads (num_threads, 0 = all
    cores), single experiments as a batch of one, on the same engine path; start states and their images on one
    world and renderer. With a control ("empty", "static"), every trial also plays its experiments in the
    control world: the start's robot part (World.set_robot_state), the same DOFs, values and permutations."""

    def __init__(self, model: Model, *, length: int = 10, sampler: SamplerOptions | None = None,
                 width: int | None = None, height: int | None = None, fov_y_deg: float | None = None,
                 backend: str = "auto",
                 num_threads: int = 0, settle_s: float = DEFAULT_SETTLE_S, control: str = "none",
                 action_scale: float = 1.0, dof_action_scales: dict[str, float] | None = None) -> None:
        if length < 2:
            raise InvalidArgumentError(f"length: a sequence needs at least 2 actions, got {length}")
        if not (isinstance(settle_s, (int, float)) and math.isfinite(settle_s) and 0 <= settle_s <= 60):
            raise InvalidArgumentError(f"settle_s: expected seconds in [0, 60], got {settle_s!r}")
        check_control(control)
        check_action_scale(action_scale)
        scales = dict(dof_action_scales or {})
        unknown = sorted(set(scales) - set(model.dof_names))
        if unknown:
            raise InvalidArgumentError(f"dof_action_scales: {', '.join(unknown)} not DOFs of the model")
        for scale in scales.values():
            check_action_scale(scale)
        self.model = model
        self.length = length
        self.action_scale = action_scale
        # Per DOF: action_scale times its own scale (an RL environment's, so that SCP is measured at its actions).
        self.dof_scales = [action_scale * scales.get(name, 1.0) for name in model.dof_names]
        # After the last action each branch holds still until the drives have arrived, at most this long.
        self.settle_steps = int(round(settle_s / model.physics_dt))
        self.sampler = sampler or SamplerOptions()
        camera = {"width": width, "height": height, "fov_y_deg": fov_y_deg, "backend": backend}
        self.world = World(model)
        self.renderer = Renderer(model, **camera)
        self.pool = Pool(model, num_threads=num_threads, **camera)
        self.control = control
        self.control_model: Model | None = None
        if CONTROLS[control] is not None:
            self.control_model = model.with_scene_content(CONTROLS[control])
            self.control_world = World(self.control_model)
            self.control_pool = Pool(self.control_model, num_threads=num_threads, **camera)

    def start(self, run_seed: int, trial: int) -> bytes:
        return sample_trial_start(self.world, self.sampler, run_seed, trial)

    def start_image(self, run_seed: int, trial: int) -> np.ndarray:
        self.start(run_seed, trial)
        return self.renderer.render(self.world)

    def _view(self, state: np.ndarray) -> np.ndarray:
        self.world.set_state(state)
        return self.renderer.render(self.world)

    def control_start(self, start: bytes) -> bytes:
        """The control world's start for a scene start: the same robot bytes, no objects."""
        if self.control_model is None:
            raise InvalidArgumentError("control_start: this runner has no control (control='none')")
        self.control_world.set_robot_state(self.model, start)
        return self.control_world.get_state()

    def run(self, start: bytes, run_seed: int, trial: int, dof: int) -> tuple[ExperimentRecord, np.ndarray, np.ndarray]:
        """One SC-experiment with the trial's sampled sequence: its record (distance not yet set) and the two
        final images."""
        values, permutation = sample_sequence(run_seed, trial, dof, self.length, self.dof_scales[dof])
        return self.compare(start, dof, values, permutation, trial=trial)

    def compare(self, start: bytes, dof: int, values: np.ndarray, permutation: np.ndarray, *,
                trial: int = -1) -> tuple[ExperimentRecord, np.ndarray, np.ndarray]:
        """Plays values and values[permutation] on one DOF from the same start state."""
        values = np.asarray(values, dtype=np.float64)
        permutation = np.asarray(permutation)
        if sorted(permutation.tolist()) != list(range(len(values))):
            raise InvalidArgumentError(f"permutation: expected a permutation of 0..{len(values) - 1}")
        start_state = np.frombuffer(start, dtype=np.uint8)
        result = self.pool.run(start_state[None], np.zeros(1, np.int64), np.array([dof]), values[None],
                               permutation[None], settle_steps=self.settle_steps, final_states=True)
        record = self._record(self.model, result, 0, trial, dof, values, permutation)
        record.view_change = changed_pixel_fraction(self._view(start_state), result.images[0, 0])
        return record, result.images[0, 0], result.images[0, 1]

    @staticmethod
    def _record(model: Model, result: BatchResult, experiment: int, trial: int, dof: int, values: np.ndarray,
                permutation: np.ndarray) -> ExperimentRecord:
        """The record of one experiment of a batch (distance not yet set)."""
        branches = [Outcome(result.images[experiment, b], result.object_poses[experiment, b],
                            result.base_poses[experiment, b], result.joint_positions[experiment, b],
                            bool(result.reached_limit[experiment, b]), bool(result.effort_saturated[experiment, b]),
                            result.branch_contacts(experiment, b),
                            max(0, int(result.contact_counts[experiment, b]) - result.contacts.shape[2]),
                            None if result.final_states is None else result.final_states[experiment, b])
                    for b in (0, 1)]
        return make_record(model, trial, dof, values, permutation, *branches)

    def run_trials(self, run_seed: int, trials: Sequence[int]) -> list[SimulatedTrial]:
        """Every DOF from each trial's start state (the paired design), as one batch on the worker threads (and,
        with a control, one more batch in the control world)."""
        return self.run_experiments(run_seed, [(t, d) for t in trials for d in range(self.model.dof_count)])

    def run_experiments(self, run_seed: int, experiments: Sequence[tuple[int, int]]) -> list[SimulatedTrial]:
        """The (trial, DOF) experiments given, each from its trial's start state with its sampled sequence, as one
        batch (and one in the control world); per trial in order of first appearance, a SimulatedTrial with its
        experiments in the order given. A replay of some experiments of a run gives what the run recorded."""
        position = {t: i for i, t in enumerate(dict.fromkeys(t for t, _ in experiments))}
        trials = list(position)
        starts = sample_trial_starts(self.pool, self.sampler, run_seed, trials)
        plans = [sample_sequence(run_seed, t, d, self.length, self.dof_scales[d]) for t, d in experiments]
        values = np.stack([v for v, _ in plans])
        permutations = np.stack([p for _, p in plans])
        start_index = np.array([position[t] for t, _ in experiments])
        dof_index = np.array([d for _, d in experiments])
        output = self._trials(self.model, self.pool, starts, start_index, dof_index, values, permutations, trials)
        if self.control_model is not None:
            control_starts = np.stack([np.frombuffer(self.control_start(start.tobytes()), dtype=np.uint8)
                                       for start in starts])
            controls = self._trials(self.control_model, self.control_pool, control_starts, start_index, dof_index,
                                    values, permutations, trials)
            for simulated, control in zip(output, controls):
                simulated.control = control
        return output

    def _trials(self, model: Model, pool: Pool, starts: np.ndarray, start_index: np.ndarray, dof_index: np.ndarray,
                values: np.ndarray, permutations: np.ndarray, trials: Sequence[int]) -> list[SimulatedTrial]:
        result = pool.run(starts, start_index, dof_index, values, permutations, settle_steps=self.settle_steps,
                          final_states=True)
        # The start views, from this runner's world and renderer (of the scene's model only).
        start_views = [self._view(start) for start in starts] if model is self.model else None
        output = []
        for i, trial in enumerate(trials):
            rows = np.flatnonzero(start_index == i)
            records = [self._record(model, result, row, trial, int(dof_index[row]), values[row], permutations[row])
                       for row in rows]
            if start_views is not None:
                for record, row in zip(records, rows):
                    record.view_change = changed_pixel_fraction(start_views[i], result.images[row, 0])
            output.append(SimulatedTrial(trial, records, result.images[rows, 0], result.images[rows, 1]))
        return output

    def run_trial(self, run_seed: int, trial: int) -> SimulatedTrial:
        return self.run_trials(run_seed, [trial])[0]

    def close(self) -> None:
        self.pool.close()
        self.renderer.close()
        self.world.close()
        if self.control_model is not None:
            self.control_pool.close()
            self.control_world.close()
