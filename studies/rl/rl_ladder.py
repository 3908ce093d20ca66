"""The v3 pilot ladder (protocol_v3_environment.md, section 3): each learner's condition (a) from the pilot starts,
the same training CPU-seconds for every learner, evaluated at fixed step counts; then the rule's pick.

    python studies/rl/rl_ladder.py run --task push_clear [--learners sac,tqc,crossq,droq] [--starts 100,101,102,103]
                                       [--budget 1200] [--out studies/rl/results/v3/ladder]
    python studies/rl/rl_ladder.py pick --task push_clear [--out ...]   # OUT/TASK_pick.json: the rule, and how near
    python studies/rl/rl_ladder.py plot --task push_clear [--out ...]   # OUT/TASK.png: success against seconds

Run it pinned to one core (`taskset -c N python ...`), one process per core. `run` appends one line per
(learner, start) to OUT/TASK.jsonl as it finishes (a rerun skips the finished ones):
every checkpoint's evaluation (100 held-out goals from the start's fixed start) with the training seconds (this
process's CPU time inside learn(), on one pinned core) spent to reach it. `pick` applies the rule: a
configuration (learner, checkpoint step) passes if its final success is >= THRESHOLD on >= PASSING of the starts;
its cost is the median over the starts of the training seconds to reach it; the cheapest passing one is taken,
ties in the order of LEARNERS."""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path
from typing import Any

RESULTS = Path(__file__).parent / "results" / "v3" / "ladder"
# The learners of section 3, as RlParameters changes (all sbx, 8 environments per call, HER "future").
LEARNERS: dict[str, dict[str, Any]] = {
    "sac": dict(algorithm="sac", tau=0.005),
    "tqc": dict(algorithm="tqc", tau=0.05, n_critics=2),
    "crossq": dict(algorithm="crossq", net_arch=()),
    "droq": dict(algorithm="droq", tau=0.005, gradient_steps=10),
}
CHECKPOINTS = (10_000, 25_000, 50_000, 100_000, 150_000, 200_000, 250_000, 300_000, 400_000, 500_000)
THRESHOLD = {"push_clear": 0.6, "push": 0.6, "reach_point": 0.8}
PASSING = 3


def parameters(task: str, learner: str) -> Any:
    from scpcore.rl.parameters import RlParameters

    return RlParameters.of(task=task, library="sbx", envs_per_learner=8, solver="generalized",
                           **LEARNERS[learner])


def run_one(task: str, learner: str, start: int, budget_s: float) -> dict[str, Any]:
    """One (learner, start): checkpoints until the training seconds reach the budget."""
    from scpcore.engine.starts import START_DISTRIBUTIONS
    from scpcore.envs.batch import EnvBatch
    from scpcore.envs.gym import engine_seed
    from scpcore.rl.learner import EPISODE_STEPS, evaluate, make_learner
    from scpcore.runs.files import software_versions

    p = parameters(task, learner)
    model = p.make_model()
    dofs = list(model.dof_names)
    p.validate(len(dofs))
    learner_object, env = make_learner(model, p, dofs, start)
    evaluation = EnvBatch(model, p.eval_starts, task=p.task, reward_type=p.reward_type, dofs=dofs,
                          max_steps=EPISODE_STEPS, num_threads=p.threads, sampler=START_DISTRIBUTIONS[p.starts],
                          action_scales=p.scales_of(model, dofs), start_bank_size=1,
                          start_bank_seed=p.start_bank_seed(start), **p.task_sizing())
    seeds = [engine_seed(p.eval_seed + j) for j in range(p.eval_starts)]
    trained_s, done, checkpoints = 0.0, 0, []
    for step in CHECKPOINTS:
        cpu = time.process_time()
        learner_object.learn(step - done, reset_num_timesteps=False)
        trained_s += time.process_time() - cpu
        done = step
        cpu = time.process_time()
        measured = evaluate(learner_object, env.normalize_obs, evaluation, seeds)
        checkpoints.append({"step": step, "train_s": round(trained_s, 1),
                            "eval_s": round(time.process_time() - cpu, 1), **measured})
        print(f"{learner} start {start}: {step} steps, {trained_s:.0f} s, success {measured['eval_success']:.2f}",
              file=sys.stderr, flush=True)
        if trained_s >= budget_s:
            break
    evaluation.close()
    env.close()
    return {"learner": learner, "start": start, "budget_s": budget_s, "parameters":
            {**vars(p), "net_arch": list(p.net_arch)}, "checkpoints": checkpoints,
            "model_fingerprint": model.fingerprint, "software": software_versions()}


def pick(records: list[dict[str, Any]], task: str) -> dict[str, Any]:
    """The rule: the cheapest (learner, step) whose final success passes on >= PASSING starts."""
    passing = []
    for learner in LEARNERS:
        runs = [r for r in records if r["learner"] == learner]
        for step in CHECKPOINTS:
            reached = [next((c for c in r["checkpoints"] if c["step"] == step), None) for r in runs]
            reached = [c for c in reached if c is not None]
            if len(reached) < PASSING:
                continue
            passed = sum(c["eval_success"] >= THRESHOLD[task] for c in reached)
            if passed >= PASSING:
                passing.append({"learner": learner, "step": step, "starts_passed": passed,
                                "cost_s": statistics.median(c["train_s"] for c in reached)})
    chosen = min(passing, key=lambda c: (c["cost_s"], list(LEARNERS).index(c["learner"])), default=None)
    return {"task": task, "threshold": THRESHOLD[task], "passing_starts": PASSING, "passing": passing,
            "chosen": chosen, "nearest": nearest(records, task), "highest_reading": highest_reading(records)}


def highest_reading(records: list[dict[str, Any]]) -> dict[str, Any] | None:
    """The highest final success any (learner, start) reached at any checkpoint (a description)."""
    readings = [{"learner": r["learner"], "start": r["start"], "step": c["step"], "train_s": c["train_s"],
                 "eval_success": c["eval_success"]} for r in records for c in r["checkpoints"]]
    return max(readings, key=lambda c: (c["eval_success"], -c["train_s"]), default=None)


def nearest(records: list[dict[str, Any]], task: str) -> list[dict[str, Any]]:
    """What each learner came nearest to passing with (a description, not part of the rule): its configuration
    with the most starts at the threshold, then the highest median final success, then the lowest cost; with the
    starts it ran and each start's success there."""
    best = []
    for learner in LEARNERS:
        runs = sorted((r for r in records if r["learner"] == learner), key=lambda r: r["start"])
        candidates = []
        for step in CHECKPOINTS:
            reached = [(r["start"], c) for r in runs for c in r["checkpoints"] if c["step"] == step]
            if not reached:
                continue
            successes = [c["eval_success"] for _, c in reached]
            candidates.append({"learner": learner, "step": step, "starts_run": len(runs),
                               "starts_passed": sum(v >= THRESHOLD[task] for v in successes),
                               "median_success": statistics.median(successes),
                               "success_by_start": {str(start): c["eval_success"] for start, c in reached},
                               "cost_s": statistics.median(c["train_s"] for _, c in reached)})
        if candidates:
            best.append(max(candidates, key=lambda c: (c["starts_passed"], c["median_success"], -c["cost_s"])))
    return best


def plot(records: list[dict[str, Any]], task: str, out: Path) -> Path:
    """Each (learner, start)'s final success against its training seconds, the rule's threshold drawn."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(6.4, 4.4))
    for record in records:
        points = record["checkpoints"]
        axes.plot([c["train_s"] for c in points], [c["eval_success"] for c in points], marker="o", markersize=3,
                  label=f"{record['learner']}, start {record['start']}")
    axes.axhline(THRESHOLD[task], color="k", linestyle="--", linewidth=0.8)
    axes.set_xlabel("training CPU-seconds (one core)")
    axes.set_ylabel("final success (100 held-out goals)")
    axes.set_ylim(-0.02, 1.02)
    axes.legend(fontsize=7)
    software = {f"{r['software']['scpcore']} at {r['software'].get('scpcore_commit', '?')[:7]} "
                f"({r['software'].get('scpcore_tree', '?')}), {r['software'].get('cpu', '?')}" for r in records}
    axes.set_title(f"{task} pilot ladder: condition (a)\nscpcore {'; '.join(sorted(software))}", fontsize=8)
    figure.tight_layout()
    path = out / f"{task}.png"
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("command", choices=("run", "pick", "plot"))
    parser.add_argument("--task", required=True, choices=tuple(THRESHOLD))
    parser.add_argument("--learners", default=",".join(LEARNERS))
    parser.add_argument("--starts", default="100,101,102,103")
    parser.add_argument("--budget", type=float, default=1200.0, help="training CPU-seconds per (learner, start)")
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    log = args.out / f"{args.task}.jsonl"
    records = [json.loads(line) for line in log.read_text().splitlines()] if log.is_file() else []
    if args.command == "pick":
        from scpcore.runs.files import software_versions

        result = {**pick(records, args.task), "software": software_versions()}
        print(json.dumps(result, indent=1))
        (args.out / f"{args.task}_pick.json").write_text(json.dumps(result, indent=1))
        return 0
    if args.command == "plot":
        print(plot(records, args.task, args.out))
        return 0
    finished = {(r["learner"], r["start"]) for r in records}
    for learner in args.learners.split(","):
        if learner not in LEARNERS:
            parser.error(f"--learners: unknown {learner!r}; expected some of {', '.join(LEARNERS)}")
        for start in (int(s) for s in args.starts.split(",")):
            if (learner, start) in finished:
                continue
            record = run_one(args.task, learner, start, args.budget)
            with log.open("a") as handle:
                handle.write(json.dumps(record) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
