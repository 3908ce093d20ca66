"""How often exploration alone moves the push object: a uniformly random policy from each pilot start.

HER relabels goals with where the object ended up, so it only teaches pushing from episodes in which the object
moved; an exploration policy that never touches the object leaves every relabelled goal at the object's start.
This reads, for each pilot start (the ladder's fixed starts, protocol_v3_environment.md section 3), the fraction
of 50-action episodes of uniform random actions in [-1, 1] in which the object moved at least 1 cm and at least
5 cm (the success radius), and the success rate, beside the same for the zero action (the control: what the
physics alone does to the object):

    python studies/rl/push_exploration.py [--task push_clear] [--starts 100,101,102,103] [--episodes 200]
                                          [--out studies/rl/results/v3/ladder/push_clear_exploration.json]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

RESULTS = Path(__file__).parent / "results" / "v3" / "ladder"


def moved_fractions(task: str, start: int, episodes: int, policy: str) -> dict[str, Any]:
    """One start, `episodes` episodes of `policy` ("random" or "zero"): how far the object went, and success."""
    from scpcore.engine.starts import START_DISTRIBUTIONS
    from scpcore.envs.batch import EnvBatch
    from scpcore.envs.gym import engine_seed, goal_observations
    from scpcore.rl.learner import EPISODE_STEPS
    from scpcore.rl.parameters import RlParameters
    from scpcore.stats import wilson_interval

    p = RlParameters.of(task=task, library="sbx", envs_per_learner=8, solver="generalized")
    model = p.make_model()
    dofs = list(model.dof_names)
    batch = EnvBatch(model, episodes, task=p.task, reward_type=p.reward_type, dofs=dofs, max_steps=EPISODE_STEPS,
                     num_threads=1, sampler=START_DISTRIBUTIONS[p.starts], action_scales=p.scales_of(model, dofs),
                     start_bank_size=1, start_bank_seed=p.start_bank_seed(start), **p.task_sizing())
    # The exploration goals are not the evaluation's: seeds from 3,000,000 on.
    state, _ = batch.reset([engine_seed(3_000_000 + j) for j in range(episodes)])
    first = goal_observations(batch, state)["achieved_goal"].copy()
    generator = np.random.default_rng(start)
    for _ in range(EPISODE_STEPS):
        if policy == "random":
            actions = generator.uniform(-1.0, 1.0, size=(episodes, len(dofs)))
        else:
            actions = np.zeros((episodes, len(dofs)))
        result = batch.step(actions)
        state = result.observations
    moved = np.linalg.norm(goal_observations(batch, state)["achieved_goal"] - first, axis=1)
    batch.close()
    out: dict[str, Any] = {"start": start, "policy": policy, "episodes": episodes,
                           "median_moved_m": float(np.median(moved))}
    for name, count in (("moved_1cm", int((moved >= 0.01).sum())), ("moved_5cm", int((moved >= 0.05).sum())),
                        ("success", int(result.success.sum()))):
        low, high = wilson_interval(count, episodes)
        out[name] = {"count": count, "fraction": count / episodes, "wilson95": [low, high]}
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--task", default="push_clear", choices=("push_clear", "push"))
    parser.add_argument("--starts", default="100,101,102,103")
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args(argv)
    from scpcore.runs.files import software_versions

    rows = []
    for start in (int(s) for s in args.starts.split(",")):
        for policy in ("random", "zero"):
            row = moved_fractions(args.task, start, args.episodes, policy)
            rows.append(row)
            print(f"start {start} {policy:6s}: moved >= 1 cm {row['moved_1cm']['fraction']:.3f}, >= 5 cm "
                  f"{row['moved_5cm']['fraction']:.3f}, success {row['success']['fraction']:.3f}, median moved "
                  f"{row['median_moved_m'] * 100:.2f} cm", file=sys.stderr)
    out = args.out or RESULTS / f"{args.task}_exploration.json"
    out.write_text(json.dumps({"task": args.task, "rows": rows, "software": software_versions()}, indent=1) + "\n")
    print(out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
