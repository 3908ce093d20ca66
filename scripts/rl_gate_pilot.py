"""The RL experiment's gate pilot: condition (a), every DOF, one seed, with the pre-registered learner and
evaluation (scpcore.rl.learner.train_and_evaluate), evaluated every 4,000 steps. The gate: a final evaluation
success >= 0.8 (README, "SCP-guided RL: the pre-registered experiment").

    python scripts/rl_gate_pilot.py [--steps 20000] [--seed 0] [--interval 4000]
"""

from __future__ import annotations

import argparse
import json


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--interval", type=int, default=4000, help="steps between evaluations")
    args = parser.parse_args()

    import scpcore
    from scpcore.rl.learner import train_and_evaluate
    from scpcore.rl.parameters import RlParameters

    parameters = RlParameters(steps=args.steps, checkpoints=args.steps // args.interval)
    model = scpcore.Model(parameters.robot, parameters.scene)
    record = train_and_evaluate(model, parameters, list(model.dof_names), args.seed)
    print(json.dumps(record))
    final = record["eval_success"][-1]
    print(f"gate: final evaluation success {final:.2f} (needs {parameters.gate_success}): "
          f"{'passed' if final >= parameters.gate_success else 'failed'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
