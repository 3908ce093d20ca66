"""The accuracy comparison of benchmarks/solver_accuracy.py and studies/convergence: the same SC-experiments
(throughput.make_plan's plan, Fetch in the apartment) played under one setting of the model, and how far their
branch ends land from another setting's: base position and yaw, the joints with limits, the objects, and the commute
decisions of the end views (pixel distance, threshold COMMUTE_FRACTION x the median distance between views of
different starts: the pipeline's calibration rule on this plan)."""

from __future__ import annotations

import platform
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scpcore

from ..distances import PixelDistance
from ..engine.pool import Pool
from .throughput import make_plan, restamped

__all__ = ["COMMUTE_FRACTION", "ERROR_KEYS", "AccuracyPlan", "accuracy_plan", "cpu_model", "play", "play_mujoco",
           "yaw", "percentiles", "p90", "group_p90s", "distances", "commute_threshold", "commutes"]

COMMUTE_FRACTION = 0.05  # of the calibration scale, as scpcore.sc.estimate.DEFAULT_FRACTION
ERROR_KEYS = ("base_mm", "yaw_mrad", "joints_mrad_or_mm", "objects_mm")


def cpu_model() -> str:
    """The processor's name: the timings (not the errors) depend on it."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


@dataclass
class AccuracyPlan:
    """The accuracy plan's experiments and their starts (sampled and settled under the default model), with the
    masks the comparisons group by."""

    model: scpcore.Model
    plan: dict[str, np.ndarray]
    starts: np.ndarray
    held: np.ndarray    # per DOF: a joint with limits (the continuous ones are left out of the joints' distance)
    wheels: np.ndarray  # per branch end (experiment-major, two each): its experiment drives a wheel

    @property
    def groups(self) -> dict[str, np.ndarray]:
        return {"all": np.ones_like(self.wheels), "wheel experiments": self.wheels,
                "other experiments": ~self.wheels}


def accuracy_plan(experiments: int, seed: int, threads: int = 1) -> AccuracyPlan:
    """throughput.make_plan's plan for Fetch in the apartment, its starts sampled on a pool."""
    model = scpcore.Model("fetch", "apartment")
    plan = make_plan(model, experiments, seed)
    with Pool(model, num_threads=threads) as pool:
        starts = pool.sample_starts(plan["seeds"])
    held = np.array([d.type != "continuous" for d in model.dofs])
    wheel_dofs = [model.dof_index("r_wheel_joint"), model.dof_index("l_wheel_joint")]
    return AccuracyPlan(model, plan, starts, held, np.repeat(np.isin(plan["dofs"], wheel_dofs), 2))


def play(options: dict[str, object], starts: np.ndarray, plan: dict[str, np.ndarray],
         threads: int = 1) -> dict[str, object]:
    """The plan's experiments from starts (re-stamped for this model) under Model("fetch", "apartment", **options):
    end states, end views and what the solver did."""
    model = scpcore.Model("fetch", "apartment", **options)
    stamped = restamped(starts, model)
    with Pool(model, num_threads=threads) as pool:
        result = pool.run(stamped, plan["start_index"], plan["dofs"], plan["values"], plan["permutations"])
        counters = pool.physics_counters()
    return {"base": result.base_poses, "objects": result.object_poses, "joints": result.joint_positions,
            "images": result.images, "model": model,
            "iterations_per_solve": counters.iterations / max(1, counters.island_solves),
            "fallback_share": counters.solver_fallbacks / max(1, counters.island_solves),
            "unconverged_share": counters.unconverged_solves / max(1, counters.island_solves),
            "physics_us_per_step": counters.step_s / max(1, counters.steps) * 1e6,
            "physics_ms_per_experiment": counters.step_s / len(plan["dofs"]) * 1e3}


def play_mujoco(model: scpcore.Model, starts: np.ndarray, plan: dict[str, np.ndarray],
                dt: float) -> dict[str, object]:
    """The plan's experiments on the benchmark's fair MuJoCo peer (peers.MujocoPeer: the same URDF, scene and
    starts) at step dt with 0.1 s actions: end states in play's layout (no images)."""
    from .peers import MujocoPeer, start_poses

    peer = MujocoPeer(model, dt=dt)
    peer.rendering = False
    try:
        peer.prepare(start_poses(model, starts))
        ends: dict[str, list[list[np.ndarray]]] = {"base": [], "joints": [], "objects": []}
        for i in range(len(plan["dofs"])):
            start, dof = int(plan["start_index"][i]), int(plan["dofs"][i])
            branches = []
            for values in (plan["values"][i], plan["values"][i][plan["permutations"][i]]):
                peer.branch(start, dof, values)
                branches.append(peer.end_state())
            for key in ends:
                ends[key].append([branch[key] for branch in branches])
    finally:
        peer.close()
    return {key: np.array(values) for key, values in ends.items()}


def yaw(poses: np.ndarray) -> np.ndarray:
    x, y, z, w = (poses[..., i] for i in range(3, 7))
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def percentiles(values: np.ndarray) -> dict[str, float]:
    return {"median": float(np.median(values)), "p90": float(np.percentile(values, 90)), "max": float(values.max())}


def p90(values: np.ndarray) -> float:
    """The 90th percentile (nan for no values: a group with no experiments)."""
    return float(np.percentile(values, 90)) if len(values) else float("nan")


def group_p90s(figures: dict[str, np.ndarray], groups: dict[str, np.ndarray]) -> dict[str, dict[str, float]]:
    """Each distance's 90th percentile (ERROR_KEYS) over the branch ends of each group (AccuracyPlan.groups)."""
    return {group: {key: p90(figures[key][mask]) for key in ERROR_KEYS} for group, mask in groups.items()}


def distances(run: dict[str, object], reference: dict[str, object], held_joints: np.ndarray) -> dict[str, np.ndarray]:
    base, ref_base = run["base"], reference["base"]
    joint_error = np.abs(run["joints"] - reference["joints"])[..., held_joints]
    return {"base_mm": np.linalg.norm(base[..., :2] - ref_base[..., :2], axis=-1).ravel() * 1e3,
            "yaw_mrad": np.abs(np.angle(np.exp(1j * (yaw(base) - yaw(ref_base))))).ravel() * 1e3,
            "joints_mrad_or_mm": joint_error.max(axis=-1).ravel() * 1e3,
            "objects_mm": np.linalg.norm(run["objects"][..., :3] - reference["objects"][..., :3],
                                         axis=-1).max(axis=-1).ravel() * 1e3}


def commute_threshold(reference: dict[str, object], start_index: np.ndarray) -> float:
    """COMMUTE_FRACTION x the median pixel distance between the reference's first end views of experiments
    from different starts (each experiment against the next one with another start)."""
    first, second = [], []
    for i in range(len(start_index)):
        others = np.nonzero(start_index != start_index[i])[0]
        later = others[others > i]
        if len(later):
            first.append(reference["images"][i, 0])
            second.append(reference["images"][later[0], 0])
    if not first:
        raise ValueError("the plan needs experiments from at least two starts")
    return COMMUTE_FRACTION * float(np.median(PixelDistance().distances(np.stack(first), np.stack(second))))


def commutes(run: dict[str, object], threshold: float) -> np.ndarray:
    images = run["images"]
    return PixelDistance().distances(images[:, 0], images[:, 1]) <= threshold
