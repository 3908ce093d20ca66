"""How far an object-discovery experiment moves a robot's gripper, and how often it touches anything: the first
branch of each experiment of a discovery's first trials (the same starts, DOFs and sequences as the run), played
on one world. A diagnostic for a robot whose discovery finds little (docs/objects.md, JackRabbot).

  python studies/objects/discovery_reach_diagnostic.py [--robot jackrabbot] [--trials 30] [--length 10]
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

import scpcore
from scpcore.engine.starts import START_DISTRIBUTIONS, start_seed
from scpcore.objects.discover import choose_dofs
from scpcore.sc.experiment import sample_sequence


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robot", default="jackrabbot")
    parser.add_argument("--scene", default="apartment")
    parser.add_argument("--trials", type=int, default=30)
    parser.add_argument("--length", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    model = scpcore.Model(args.robot, args.scene)
    world = scpcore.World(model)
    dofs = choose_dofs(model, None)
    travel, touched = [], 0
    for trial in range(args.trials):
        start = world.sample_start(start_seed(args.seed, trial), START_DISTRIBUTIONS["reach"])
        for dof in dofs:
            values, _ = sample_sequence(args.seed, trial, dof, args.length)
            world.set_state(start)
            before = world.body_pose(model.gripper_body_id)[:3]
            for value in values:
                actions = np.zeros(model.dof_count)
                actions[dof] = value
                world.step(actions)
            travel.append(float(np.linalg.norm(world.body_pose(model.gripper_body_id)[:3] - before)))
            touched += any(not c["support"] and c["body_b"] > model.robot_link_count for c in world.contact_log())
    travel_array = np.array(travel)
    print(f"{args.robot} in {args.scene}, {args.trials} reach starts x {len(dofs)} arm DOFs, {args.length} actions: "
          f"gripper travel median {np.median(travel_array) * 100:.1f} cm (quartiles "
          f"{np.percentile(travel_array, 25) * 100:.1f}-{np.percentile(travel_array, 75) * 100:.1f}), "
          f"touched something in {touched} of {len(travel)} first branches")
    return 0


if __name__ == "__main__":
    sys.exit(main())
