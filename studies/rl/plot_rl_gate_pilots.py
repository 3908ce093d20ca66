"""The RL experiment's gate pilots in one figure: evaluation success and median final goal distance against
training steps for each pilot log of a folder (one JSON line per checkpoint, as studies/rl/rl_pilot.py (before 0.14 scripts/rl_gate_pilot.py) prints
them), beside two references measured on the same 100 held-out starts: holding every DOF still, and the gate.

    python studies/rl/plot_rl_gate_pilots.py studies/rl/results/v1_gate_pilots [--measure-hold-still]
    python studies/rl/plot_rl_gate_pilots.py studies/rl/results/v2 --each   # LOG.png beside each LOG.jsonl

--measure-hold-still runs the zero-action policy on the held-out starts and stores hold_still.json in the folder
(the figure reads it from there).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any


def read_pilot(path: Path) -> dict[str, Any]:
    """A pilot log: its learner line, its checkpoint lines (in step order) and the command that ran it."""
    pilot: dict[str, Any] = {"name": path.stem, "checkpoints": []}
    for line in path.read_text().splitlines():
        if not line.startswith("{"):
            continue
        record = json.loads(line)
        if "learner" in record:
            pilot["learner"] = record["learner"]
            pilot["task"], pilot["rung"] = record.get("task"), record.get("rung")
            pilot["dof_count"] = len(record.get("dofs", []))
            pilot["seed"] = record.get("seed")
            pilot["command"] = record.get("command", "")
        elif "step" in record:
            pilot["checkpoints"].append(record)
    pilot["checkpoints"].sort(key=lambda c: c["step"])
    return pilot


def measure_hold_still(folder: Path) -> dict[str, Any]:
    """Success and median final distance of zero actions on the gate's held-out starts."""
    import numpy as np

    import scpcore
    from scpcore.engine.starts import START_DISTRIBUTIONS
    from scpcore.envs.gym import engine_seed, goal_observations
    from scpcore.envs.batch import EnvBatch
    from scpcore.rl.learner import EPISODE_STEPS
    from scpcore.rl.parameters import RlParameters

    p = RlParameters()
    model = scpcore.Model(p.model_spec.robot, p.model_spec.scene)
    batch = EnvBatch(model, p.eval_starts, task=p.task, reward_type=p.reward_type, max_steps=EPISODE_STEPS,
                     sampler=START_DISTRIBUTIONS["reach"])
    state, _ = batch.reset([engine_seed(p.eval_seed + j) for j in range(p.eval_starts)])
    start = goal_observations(batch, state)
    for _ in range(EPISODE_STEPS):
        result = batch.step(np.zeros((p.eval_starts, batch.action_size)))
    end = goal_observations(batch, result.observations)
    figures = {
        "eval_success": float(result.success.mean()),
        "eval_distance_m": float(np.median(np.linalg.norm(end["achieved_goal"] - end["desired_goal"], axis=1))),
        "start_distance_m": float(np.median(np.linalg.norm(start["achieved_goal"] - start["desired_goal"], axis=1))),
        "starts": p.eval_starts, "eval_seed": p.eval_seed, "scpcore": scpcore.__version__}
    batch.close()
    (folder / "hold_still.json").write_text(json.dumps(figures, indent=1) + "\n")
    return figures


def label(pilot: dict[str, Any]) -> str:
    learner = pilot.get("learner", {})
    arch = "x".join(str(n) for n in learner.get("net_arch", []))
    return (f"{learner.get('algorithm', '?').upper()} {arch}, tau {learner.get('tau')}, "
            f"{learner.get('n_critics')} critic(s), {pilot['checkpoints'][-1]['step'] // 1000}k steps")


def longest_of_each_learner(pilots: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One line per (learner, seed): the longest pilot, when the shorter ones are its first checkpoints (a longer
    run repeats a shorter one's training step for step); pilots that disagree are all kept."""
    kept: list[dict[str, Any]] = []
    for pilot in sorted(pilots, key=lambda p: -p["checkpoints"][-1]["step"]):
        same = [k for k in kept if k.get("learner") == pilot.get("learner") and k.get("seed") == pilot.get("seed")]
        figures = {(c["step"], c["eval_success"], c["eval_distance_m"]) for c in pilot["checkpoints"]}
        longer = {(c["step"], c["eval_success"], c["eval_distance_m"]) for k in same for c in k["checkpoints"]}
        if not same or not figures <= longer:
            kept.append(pilot)
    return sorted(kept, key=lambda p: p["name"])


def plot(folder: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pilots = longest_of_each_learner([read_pilot(path) for path in sorted(folder.glob("*.jsonl"))])
    hold = json.loads((folder / "hold_still.json").read_text())
    figure, (success_axis, distance_axis) = plt.subplots(1, 2, figsize=(11, 4.2))
    for pilot in pilots:
        steps = [c["step"] for c in pilot["checkpoints"]]
        success_axis.plot(steps, [c["eval_success"] for c in pilot["checkpoints"]], marker="o", markersize=3,
                          label=label(pilot))
        distance_axis.plot(steps, [c["eval_distance_m"] for c in pilot["checkpoints"]], marker="o", markersize=3,
                           label=label(pilot))
    success_axis.axhline(0.8, color="black", linestyle="--", linewidth=1, label="the gate (0.8)")
    success_axis.axhline(hold["eval_success"], color="grey", linestyle=":", linewidth=1.5,
                         label=f"holding still ({hold['eval_success']:.2f})")
    distance_axis.axhline(hold["eval_distance_m"], color="grey", linestyle=":", linewidth=1.5,
                          label=f"holding still ({hold['eval_distance_m']:.2f} m)")
    distance_axis.axhline(0.05, color="black", linestyle="--", linewidth=1, label="success radius (0.05 m)")
    success_axis.set(xlabel="training steps", ylabel="evaluation success (100 held-out starts)", ylim=(-0.03, 1.0),
                     title="Gate pilots: Fetch, every DOF, reach_point (sparse)")
    highest = max(c["eval_distance_m"] for pilot in pilots for c in pilot["checkpoints"])
    # Headroom above the lines for the legend.
    distance_axis.set(xlabel="training steps", ylabel="median final goal distance, m", ylim=(0.0, 1.45 * highest),
                      title="How far the deterministic policy ends from the goal")
    success_axis.legend(fontsize=7, loc="upper left")
    distance_axis.legend(fontsize=7, loc="upper right")
    figure.tight_layout()
    out = folder / "gate.png"
    figure.savefig(out, dpi=110)
    return out


def plot_each(path: Path) -> Path:
    """One pilot log's own figure beside it (LOG.png): evaluation success and median final goal distance against
    training steps, titled with its task, rung, DOFs and learner."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pilot = read_pilot(path)
    steps = [c["step"] for c in pilot["checkpoints"]]
    figure, (success_axis, distance_axis) = plt.subplots(1, 2, figsize=(11, 4.2))
    success_axis.plot(steps, [c["eval_success"] for c in pilot["checkpoints"]], marker="o", markersize=3)
    distance_axis.plot(steps, [c["eval_distance_m"] for c in pilot["checkpoints"]], marker="o", markersize=3)
    distance_axis.axhline(0.05, color="black", linestyle="--", linewidth=1, label="success radius (0.05 m)")
    success_axis.set(xlabel="training steps", ylabel="evaluation success (100 held-out goals)", ylim=(-0.03, 1.0))
    distance_axis.set(xlabel="training steps", ylabel="median final goal distance, m", ylim=(0.0, None))
    distance_axis.legend(fontsize=7, loc="upper right")
    figure.suptitle(f"{pilot['name']}: {pilot.get('task')}, rung {pilot.get('rung')}, {pilot.get('dof_count')} DOFs; "
                    f"{label(pilot)}", fontsize=9)
    figure.tight_layout()
    out = path.with_suffix(".png")
    figure.savefig(out, dpi=110)
    plt.close(figure)
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folder", type=Path)
    parser.add_argument("--measure-hold-still", action="store_true")
    parser.add_argument("--each", action="store_true", help="one figure per log, beside it, instead of gate.png")
    args = parser.parse_args()
    if args.each:
        for path in sorted(args.folder.glob("*.jsonl")):
            print(plot_each(path))
        return 0
    if args.measure_hold_still:
        print(json.dumps(measure_hold_still(args.folder)))
    print(plot(args.folder))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
