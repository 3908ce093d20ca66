"""SC-experiments for object discovery on the engine: per trial one sampled start state and one experiment per
chosen DOF from it, with the segment-id images, and what each reading of them concludes. The scoring data of
each experiment (which bodies the robot touched, which objects ended elsewhere) is kept apart from the sensing
and can be withheld: the readings never see it."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from ..engine.model import Model
from ..engine.options import SamplerOptions
from ..engine.renderer import Renderer
from ..engine.world import World
from ..engine.pool import BatchResult, Pool
from ..engine.starts import sample_trial_starts
from ..errors import InvalidArgumentError
from ..sc.experiment import angle_between, sample_sequence
from .rgb_evidence import rgb_regions
from .attribution import attribute_regions
from .evidence import (
    Interaction,
    SelfModel,
    Sensed,
    SensedExperiment,
    baseline_evidence,
    interaction_evidence,
    sc_evidence,
    seen_segments,
)

# Scoring only: an object "moved" in a branch when it ended this far from its start pose.
MOVED_POSITION_M = 0.01
MOVED_ANGLE_RAD = np.radians(5.0)
CONTACTS_PER_BRANCH = 64


MAX_GAIN_ERROR = 0.5  # beyond this the self-model is not miscalibrated but wrong


def check_gain_error(error: Any) -> None:
    if isinstance(error, bool) or not isinstance(error, (int, float)) or not abs(error) <= MAX_GAIN_ERROR:
        raise InvalidArgumentError(f"self_model_gain_error: expected a fraction in [-{MAX_GAIN_ERROR}, "
                                   f"{MAX_GAIN_ERROR}] (0.02: the robot believes its joints move 2 % farther than "
                                   f"they do), got {error!r}")


@dataclass(frozen=True)
class Sensing:
    """What the robot's sensing side has and assumes: the conditions that change the readings, never the
    simulation. gain_error: its belief of how far a velocity command moves a joint is off by this fraction (F1).
    rgb_only: it reads colours alone, without segment ids or a self-mask (F3)."""

    gain_error: float = 0.0
    rgb_only: bool = False

    def __post_init__(self) -> None:
        check_gain_error(self.gain_error)
        if not isinstance(self.rgb_only, bool):
            raise InvalidArgumentError(f"rgb_only: expected True or False, got {self.rgb_only!r}")


def arm_dofs(model: Model) -> list[int]:
    """The DOFs that move the gripper (the deepest link) and not the camera: an arm's joints, which leave the
    view still, so that what changes in it is the world."""
    return [d for d in range(model.dof_count)
            if model.gripper_body_id in model.dof_links[d] and model.camera_body_id not in model.dof_links[d]]


def self_model(model: Model) -> SelfModel:
    arm = set(arm_dofs(model))
    return SelfModel(frozenset(range(1, model.robot_link_count + 1)),
                     {d: frozenset(model.dof_links[d]) for d in range(model.dof_count)},
                     frozenset(d for d in range(model.dof_count) if d not in arm and (
                         model.camera_body_id in model.dof_links[d] or not model.fixed_base)),
                     {d: (info.lower, info.upper) for d, info in enumerate(model.dofs) if info.has_limits})


# Each reading of one experiment, by the name its evidence is stored under.
READINGS = (("sc", sc_evidence), ("baseline", baseline_evidence), ("interaction", interaction_evidence))


@dataclass
class TrialRecord:
    """One trial as stored: the readings' conclusions per experiment and, unless withheld, its scoring data."""

    trial: int
    seen: list[int]
    experiments: list[dict[str, Any]]

    def to_json(self) -> dict[str, Any]:
        return {"trial": self.trial, "seen": self.seen, "experiments": self.experiments}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> "TrialRecord":
        return cls(int(data["trial"]), [int(s) for s in data["seen"]], list(data["experiments"]))


@dataclass
class SimulatedTrials:
    trials: list[int]
    starts: np.ndarray
    values: np.ndarray
    result: BatchResult


class DiscoveryRollouts:
    """Runs the trials of an object-discovery run as batches on the engine's worker threads; the start views on
    one world and renderer."""

    def __init__(self, model: Model, *, dofs: Sequence[int], length: int, sampler: SamplerOptions,
                 settle_steps: int, num_threads: int = 0, backend: str = "auto", width: int | None = None,
                 height: int | None = None, scoring: bool = True, sensing: Sensing = Sensing()) -> None:
        if not dofs:
            raise InvalidArgumentError("dofs: object discovery needs at least one DOF")
        if sensing.rgb_only and not scoring:
            raise InvalidArgumentError("rgb_only: the regions an RGB-only reading finds are told apart only by the "
                                       "scorer (it attributes each to a scene body), so it needs scoring=True")
        self.model = model
        self.dofs = list(dofs)
        self.length = length
        self.sampler = sampler
        self.settle_steps = settle_steps
        self.scoring = scoring
        self.sensing = sensing
        self.body = self_model(model)
        self.action_s = model.physics_dt * model.steps_per_action
        self.world = World(model)
        self.renderer = Renderer(model, width=width, height=height, backend=backend)
        self.pool = Pool(model, num_threads=num_threads, width=width, height=height, backend=backend)

    def start_view(self, start: np.ndarray) -> tuple[Sensed, np.ndarray]:
        """What the robot senses at a start state, and (scoring only) the objects' poses there."""
        self.world.set_state(start)
        rgb, ids = self.renderer.render(self.world, body_ids=True)
        return Sensed(rgb, ids, self.world.joint_positions()), self.world.object_poses()

    def simulate(self, run_seed: int, trials: Sequence[int]) -> "SimulatedTrials":
        """The engine's part: start states and both branches of every experiment, with their images."""
        starts = sample_trial_starts(self.pool, self.sampler, run_seed, trials)
        plans = [sample_sequence(run_seed, t, d, self.length) for t in trials for d in self.dofs]
        values = np.stack([v for v, _ in plans])
        permutations = np.stack([p for _, p in plans])
        result = self.pool.run(starts, np.repeat(np.arange(len(trials)), len(self.dofs)),
                               np.tile(np.array(self.dofs), len(trials)), values, permutations,
                               settle_steps=self.settle_steps, body_ids=True, action_frames=True,
                               contacts_per_branch=CONTACTS_PER_BRANCH if self.scoring else 0)
        return SimulatedTrials(list(trials), starts, values, result)

    def read(self, simulated: "SimulatedTrials", sensing: Sensing | None = None) -> list[TrialRecord]:
        """The robot's part: each reading of each experiment, from what it sensed (and, apart, the scoring), under
        the rollouts' sensing or another (one simulation read under several conditions)."""
        sensing = sensing or self.sensing
        if sensing.rgb_only and not self.scoring:
            raise InvalidArgumentError("rgb_only: needs rollouts with scoring=True")
        per_trial = len(self.dofs)
        result, values = simulated.result, simulated.values
        records = []
        for i, trial in enumerate(simulated.trials):
            start, start_objects = self.start_view(simulated.starts[i])
            experiments, id_images = [], [start.ids]
            for k, dof in enumerate(self.dofs):
                e = i * per_trial + k
                sensed = self._sensed(result, e, dof, values[e], start, sensing.gain_error)
                id_images.extend(end.ids for end in sensed.ends)
                entry: dict[str, Any] = {"dof": self.model.dof_names[dof]}
                for name, reading in READINGS:
                    if sensing.rgb_only:
                        entry[name] = self._rgb_reading(sensed, name)
                        continue
                    evidence = reading(sensed, self.body)
                    entry[name] = {"movable": evidence.movable, "immovable": evidence.immovable,
                                   "view_changed": evidence.view_changed}
                if self.scoring:
                    entry.update(self._scoring(result, e, start_objects))
                experiments.append(entry)
            records.append(TrialRecord(trial, sorted(seen_segments(id_images, self.body.link_ids)), experiments))
        return records

    def run_trials(self, run_seed: int, trials: Sequence[int]) -> list[TrialRecord]:
        return self.read(self.simulate(run_seed, trials))

    def _rgb_reading(self, sensed: SensedExperiment, method: str) -> dict[str, Any]:
        """An RGB-only reading's regions, attributed to scene bodies by the scorer: movable evidence only."""
        movable: set[int] = set()
        regions, view_changed = 0, False
        for first, second, found in rgb_regions(sensed, method, self.body):
            regions += found.count
            view_changed = view_changed or found.view_changed
            movable.update(attribute_regions(found.labels, found.count, first.ids, second.ids, self.body.link_ids))
        return {"movable": sorted(movable), "immovable": [], "view_changed": view_changed, "regions": regions}

    def _sensed(self, result: BatchResult, e: int, dof: int, values: np.ndarray, start: Sensed,
                gain_error: float) -> SensedExperiment:
        assert result.body_ids is not None and result.action_images is not None
        assert result.action_body_ids is not None and result.action_joint_positions is not None
        assert result.action_effort_saturated is not None
        ends = tuple(Sensed(result.images[e, b], result.body_ids[e, b], result.joint_positions[e, b]) for b in (0, 1))
        during = tuple(Interaction(tuple(Sensed(result.action_images[e, b, k], result.action_body_ids[e, b, k],
                                                result.action_joint_positions[e, b, k]) for k in range(self.length)),
                                   tuple(bool(v) for v in result.action_effort_saturated[e, b])) for b in (0, 1))
        # A miscalibrated self-model believes each joint moves (1 + error) times as far as it does under a
        # velocity command; the simulation does not see it, only the commanded travel the readings use.
        travel = float(values.sum()) * self.model.dofs[dof].max_velocity * self.action_s * (1.0 + gain_error)
        return SensedExperiment(dof, travel, start, ends,  # type: ignore[arg-type]
                                (bool(result.reached_limit[e, 0]), bool(result.reached_limit[e, 1])),
                                during)  # type: ignore[arg-type]

    def _scoring(self, result: BatchResult, e: int, start_objects: np.ndarray) -> dict[str, list[int]]:
        """Bodies the robot touched in either branch (support left out) and objects that ended elsewhere."""
        touched: set[int] = set()
        moved: set[int] = set()
        for b in (0, 1):
            for contact in result.branch_contacts(e, b):
                if not contact["support"] and int(contact["body_b"]) > self.model.robot_link_count:
                    touched.add(int(contact["body_b"]))
            end = result.object_poses[e, b]
            shifted = (np.linalg.norm(end[:, :3] - start_objects[:, :3], axis=1) > MOVED_POSITION_M) | \
                      (angle_between(end[:, 3:], start_objects[:, 3:]) > MOVED_ANGLE_RAD)
            moved.update(self.model.object_body_ids[i] for i in np.flatnonzero(shifted))
        return {"touched": sorted(touched), "moved": sorted(moved)}

    def close(self) -> None:
        self.pool.close()
        self.renderer.close()
        self.world.close()
