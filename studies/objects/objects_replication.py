"""The pre-registered replication of object discovery (README, "Object discovery against its baselines"): every
condition on every scene, the paired comparison and the predictions. Resumable: rerun the same command and the
scenes already written are kept.

  python studies/objects/objects_replication.py [--out studies/objects/results] [--scene-seeds 1-10] [--trials 100]
"""

from __future__ import annotations

import argparse
import sys
import time

from scpcore.objects.replication import CONDITIONS, Replication, ReplicationParameters


def seeds(text: str) -> list[int]:
    if "-" in text:
        first, last = (int(v) for v in text.split("-"))
        return list(range(first, last + 1))
    return [int(v) for v in text.split(",")]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default="studies/objects/results")
    parser.add_argument("--robot", default="fetch")
    parser.add_argument("--layouts", default="apartment,office")
    parser.add_argument("--scene-seeds", default="1-10", type=seeds)
    parser.add_argument("--trials", type=int, default=100)
    parser.add_argument("--conditions", default=",".join(CONDITIONS))
    parser.add_argument("--threads", type=int, default=0)
    parser.add_argument("--groups", default=None,
                        help="only these simulations: sensing (F0, F1, F3) and/or F2_distractors (default: all)")
    args = parser.parse_args()
    parameters = ReplicationParameters(robot=args.robot, layouts=args.layouts.split(","),
                                       scene_seeds=args.scene_seeds, trials=args.trials,
                                       conditions=args.conditions.split(","), threads=args.threads)
    started = time.perf_counter()
    replication = Replication(args.out, parameters, progress=lambda line: print(line, flush=True))
    summary = replication.run(args.groups.split(",") if args.groups else None)
    if summary is None:
        print(f"not every scene is done yet (rerun without --groups); {time.perf_counter() - started:.0f} s this call")
        return 0
    print((replication.directory / "replication.md").read_text())
    print(f"{summary['scenes']} scenes; {time.perf_counter() - started:.0f} s this call", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
