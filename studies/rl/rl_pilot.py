"""One pilot of the RL experiment's learner (scpcore.rl.learner.train_and_evaluate, rl-baselines3-zoo's FetchReach
SAC + HER by default), on one rung of the pilot ladder (issue 38), one seed, evaluated every --interval steps:

  fixed_arm   one fixed start (a bank of one, start_bank_seed 0), the 7 arm joints; evaluated from that start
              with 100 held-out goals
  bank_arm    the registered bank of 256 starts, the 7 arm joints; evaluated on 100 held-out fresh starts
  bank_all    the bank, every DOF (condition (a) of the experiment)
  fixed_all   the fixed start, every DOF (exploratory: FetchReach's own set-up, one initial state)

    python studies/rl/rl_pilot.py --rung fixed_arm [--task reach_point] [--steps 20000] [--seed 0]
        [--interval 2000] [--set name=value ...]

Prints JSON lines: the settings first, then one line per checkpoint (evaluation success, median final distance,
the base's median distance driven and |yaw| turned, the last 100 training episodes' success, seconds), then the
whole record. --set changes one RlParameters field of the learner (e.g. --set algorithm=tqc --set tau=0.05
--set net_arch=256,256,256)."""

from __future__ import annotations

import argparse
import json


LEARNER_FIELDS = ("algorithm", "learning_rate", "gamma", "batch_size", "learning_starts", "buffer_size", "net_arch",
                  "n_sampled_goal", "tau", "n_critics", "gradient_steps", "reward_type", "norm_reward", "actions")
ARM = ("shoulder_pan_joint", "shoulder_lift_joint", "upperarm_roll_joint", "elbow_flex_joint", "forearm_roll_joint",
       "wrist_flex_joint", "wrist_roll_joint")
RUNGS = {"fixed_arm": (1, ARM), "bank_arm": (256, ARM), "bank_all": (256, None), "fixed_all": (1, None)}


def learner_change(text: str) -> tuple[str, object]:
    """NAME=VALUE as the field's type: net_arch a comma list, algorithm and reward_type strings, else a number."""
    name, _, value = text.partition("=")
    if name not in LEARNER_FIELDS or not value:
        raise SystemExit(f"--set: expected NAME=VALUE with NAME one of {', '.join(LEARNER_FIELDS)}, got {text!r}")
    if name == "net_arch":
        return name, tuple(int(v) for v in value.split(","))
    if name in ("algorithm", "reward_type", "actions"):
        return name, value
    if name == "norm_reward":
        return name, value.lower() in ("1", "true", "yes")
    number = float(value)
    return name, int(number) if number.is_integer() and name != "learning_rate" and name != "tau" else number


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rung", choices=sorted(RUNGS), required=True)
    parser.add_argument("--task", default="reach_point")
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--interval", type=int, default=2000, help="steps between evaluations")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="an RlParameters field of the learner")
    args = parser.parse_args()

    import scpcore
    from scpcore.rl.learner import train_and_evaluate
    from scpcore.rl.parameters import RlParameters

    changes = dict(learner_change(text) for text in args.set)
    bank, dofs = RUNGS[args.rung]
    parameters = RlParameters.of(task=args.task, steps=args.steps, checkpoints=args.steps // args.interval,
                                 start_bank_size=bank, **changes)
    model = parameters.make_model()
    parameters.validate(len(model.dof_names))
    acting = list(dofs) if dofs is not None else list(model.dof_names)
    command = " ".join(["python studies/rl/rl_pilot.py", f"--rung {args.rung}", f"--task {args.task}",
                        f"--steps {args.steps}", f"--seed {args.seed}", f"--interval {args.interval}",
                        *(f"--set {text}" for text in args.set)])
    print(json.dumps({"rung": args.rung, "task": args.task, "dofs": acting, "start_bank_size": bank,
                      "learner": {name: getattr(parameters, name) for name in LEARNER_FIELDS}, "seed": args.seed,
                      "drives": parameters.model_spec.drives, "solver": parameters.model_spec.solver,
                      "task_sizing": parameters.task_sizing(),
                      "action_scales": parameters.scales_of(model, acting), "scpcore": scpcore.__version__,
                      "command": command}), flush=True)
    record = train_and_evaluate(model, parameters, acting, args.seed,
                                on_checkpoint=lambda figures: print(json.dumps(figures), flush=True))
    print(json.dumps(record))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
