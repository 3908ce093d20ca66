"""scp-bench: the command line. Subcommands: run (the SCP of every DOF of a robot in a scene, with a threshold
sweep, plots and raw data), objects (which objects the robot can move, from SC-experiments), compare (several robot / scene runs and the rank agreement of their SCPs), view
(render what the robot's camera sees in a sampled start state and report what the engine loaded) and bench
(the throughput benchmark against pybullet and MuJoCo)."""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
import threading
import time
from collections import Counter
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from . import __version__, library_path
from .distances import DISTANCES
from .distances.vgg16 import DEVICES, PRECISIONS
from .engine import assets
from .engine.model import Model
from .engine.model_spec import MODEL_PRESETS, ModelSpec, model_option_table
from .engine.options import GL_BACKENDS
from .engine.renderer import Renderer
from .engine.world import World
from .engine.starts import START_DISTRIBUTIONS, sample_trial_start, sampler_options
from .errors import InvalidArgumentError, ScpError
from .objects.discover import DEFAULT_TRIALS
from .sc.experiment import CONTROLS
from .runs.files import stored_settings
from .sc.run import RunParameters


def _save_png(image: np.ndarray, path: Path, scale: int) -> None:
    from PIL import Image

    picture = Image.fromarray(image)
    if scale > 1:
        picture = picture.resize((image.shape[1] * scale, image.shape[0] * scale), Image.NEAREST)
    path.parent.mkdir(parents=True, exist_ok=True)
    picture.save(path)


def _yaw_deg(quaternion: np.ndarray) -> float:
    x, y, z, w = quaternion
    return float(np.degrees(np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))))


def _format_range(dof) -> str:
    unit = "m" if dof.type == "prismatic" else "rad"
    return f"[{dof.lower:+.3f}, {dof.upper:+.3f}] {unit}" if dof.has_limits else "unlimited"


def command_view(args: argparse.Namespace) -> int:
    started = time.perf_counter()
    model = Model(spec=_model_spec(args, MODEL_PRESETS["discovery"]))
    sampler = sampler_options(args.starts, start_attempts=args.start_attempts,
                              joint_limit_margin_s=args.joint_limit_margin)
    for warning in model.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    world = World(model)
    state = sample_trial_start(world, sampler, args.seed, 0)
    renderer = Renderer(model, width=args.width, height=args.height, fov_y_deg=args.fov, backend=args.backend)
    rgb, ids = renderer.render(world, body_ids=True)

    print(f"scpcore {__version__} (library {library_path})")
    print(f"robot  {model.robot_path.name}: {model.robot_link_count} links, {model.dof_count} DOFs"
          f"{', fixed base' if model.fixed_base else ', mobile base'}, camera link "
          f"'{model.body_names[model.camera_body_id]}'")
    print(f"  {'#':>2}  {'DOF':<22} {'type':<11} {'range':<26} {'max vel':>8} {'max effort':>10}")
    for index, dof in enumerate(model.dofs):
        print(f"  {index:>2}  {dof.name:<22} {dof.type:<11} {_format_range(dof):<26} "
              f"{dof.max_velocity:>8.3f} {dof.max_effort:>10.2f}")
    counts = Counter(model.body_categories[1:])
    scene_name = model.scene_path.name if model.scene_path else "bare floor"
    print(f"scene  {scene_name}: {model.room_count} rooms, {counts['floor']} floor, {counts['wall']} walls, "
          f"{counts['furniture']} furniture, {counts['fixture']} fixtures, {counts['object']} movable objects")
    print(f"GL     {renderer.backend}: {renderer.gl_renderer}; OpenGL {renderer.gl_version}")
    base = world.body_pose(model.root_body_id)
    print(f"start  seed {args.seed}: base at ({base[0]:.2f}, {base[1]:.2f}) m, heading {_yaw_deg(base[3:]):.0f} deg; "
          f"state {len(state)} bytes")
    seen = Counter(int(i) for i in ids.ravel() if i)
    listed = ", ".join(f"{model.body_names[b]} {100.0 * n / ids.size:.0f}%" for b, n in seen.most_common(8))
    print(f"view   {renderer.width}x{renderer.height}, {args.fov:g} deg vertical; most of the image: {listed}")
    out = Path(args.out or f"{Path(model.spec.robot).stem}_view.png")
    _save_png(rgb, out, args.scale)
    print(f"wrote  {out} ({time.perf_counter() - started:.1f} s)")
    return 0


def _float_list(text: str) -> list[float]:
    try:
        return [float(item) for item in text.split(",") if item.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got '{text}'") from None


# The run a command is computing, for the Ctrl-C handler.
_active_run: Any = None


def _start_or_resume(args: argparse.Namespace, run_type: type, new_run: Callable[[], tuple[str | Path, Any]],
                     **options: Any) -> tuple[Any, Any]:
    """A command's run (a runs.run.ResumableRun) and what its run() returns: with --resume the run in --out with
    its stored parameters, otherwise a new one (new_run: its directory and parameters), without --force."""
    if args.resume and not args.out:
        raise InvalidArgumentError("--resume needs --out: the directory of the run to continue")
    if args.force and not args.resume:
        raise InvalidArgumentError("--force only applies to --resume")
    global _active_run
    directory, parameters = (args.out, None) if args.resume else new_run()
    with _executor(args) as executor:
        run = run_type(directory, parameters, resume=args.resume, force=args.force, executor=executor, **options)
        _active_run = run
        if args.resume:
            print(f"resuming the run in {args.out} with its stored parameters", file=sys.stderr)
        model = getattr(run, "model", None)
        for warning in model.warnings if model is not None else []:
            print(f"warning: {warning}", file=sys.stderr)
        return run, run.run()


def _executor(args: argparse.Namespace) -> Any:
    """A RayExecutor for --ray (stopped on leaving, if it started a local cluster), else no executor."""
    if args.ray is None:
        return contextlib.nullcontext(None)
    from .cluster import RayExecutor

    return RayExecutor(None if args.ray == "local" else args.ray, actors=args.ray_actors,
                       threads_per_actor=args.ray_threads)


def _add_ray(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--ray", nargs="?", const="local", default=None, metavar="ADDRESS",
                        help="run the work units on Ray actors (needs .[ray]): 'auto', HOST:PORT or ray://HOST:PORT "
                             "of a running cluster; without ADDRESS, a local cluster on this machine")
    parser.add_argument("--ray-actors", type=int, default=None,
                        help="actors (default: the cluster's CPUs / --ray-threads)")
    parser.add_argument("--ray-threads", type=int, default=1, help="CPUs and engine threads per actor (default: 1)")


def command_run(args: argparse.Namespace) -> int:
    from .sc.claims import format_paired_tests
    from .sc.report import format_control, format_table
    from .runs.page import drives_label
    from .sc.run import RunParameters, ScpRun, default_run_directory

    started = time.perf_counter()

    def new_run() -> tuple[str | Path, RunParameters]:
        parameters = RunParameters(
            model=_model_spec(args, MODEL_PRESETS["scp_run"]), trials=args.trials, length=args.length,
            seed=args.seed, features=args.features, vgg_weights=args.vgg_weights, layer=args.layer,
            device=args.device, precision=args.precision, threshold=args.threshold, sweep=args.sweep,
            backend=args.backend, threads=args.threads, starts=args.starts, control=args.control,
            action_scale=args.action_scale, start_attempts=args.start_attempts,
            joint_limit_margin_s=args.joint_limit_margin)
        return args.out or default_run_directory(parameters), parameters

    _, result = _start_or_resume(args, ScpRun, new_run)
    summary = result.summary
    weights = summary["weights"]
    described = {"imagenet": f"ImageNet weights {weights.get('path')}", "file": f"weights file {weights.get('path')}",
                 "random": "fixed-seed random VGG16 (torchvision init; no ImageNet checkpoint found)",
                 "none": "no network"}[weights["kind"]]
    stored = stored_settings(summary["parameters"])
    moved = stored.get("scene_seed", 0)
    print(f"{Path(stored['robot']).stem} in {Path(stored['scene']).stem}"
          f"{f' (objects moved, scene seed {moved})' if moved else ''}: "
          f"{summary['parameters']['trials']} trials x {len(result.estimates)} DOFs, sequences of "
          f"{summary['parameters']['length']} actions, {summary['distance']['features']} distance ({described}), "
          f"drives {drives_label(summary)}")
    print(format_table(result.estimates, result.threshold, summary["scp_vs_contact"]))
    print(format_paired_tests(summary["paired_tests"]))
    if summary["control"] is not None:
        print()
        print(format_control(summary["control"]))
    sweep_text = ", ".join(f"{t:.3g}" for t in result.sweep)
    print(f"sweep over t = {sweep_text} (calibration scale {summary['calibration']['scale']:.4g}); see sweep.png")
    stability = summary["sweep_stability"]
    taus = ", ".join("-" if t is None else f"{t:.2f}" for t in stability["tau_vs_default"])
    print(f"ranking across the sweep: Kendall tau vs the default threshold {taus}")
    for claim, per_threshold in stability["claims"].items():
        held = sum(entry["holds"] for entry in per_threshold)
        print(f"  {claim}: holds at {held} of {len(per_threshold)} sweep thresholds")
    for warning in summary["warnings"]:
        print(f"warning: {warning}")
    print(f"wrote {result.directory}/scp.json, scp.csv, scp.png, sweep.png and index.html (the run's page) in "
          f"{time.perf_counter() - started:.0f} s")
    return 0


def command_objects(args: argparse.Namespace) -> int:
    from .objects import DiscoveryParameters, DiscoveryRun
    from .objects.report import format_summary

    started = time.perf_counter()

    def new_run() -> tuple[str | Path, DiscoveryParameters]:
        spec = _model_spec(args, MODEL_PRESETS["discovery"], leave_out=("dofs",))
        parameters = DiscoveryParameters(
            model=spec, trials=args.trials, length=args.length, seed=args.seed,
            dofs=args.dofs.split(",") if args.dofs else None, starts=args.starts, threads=args.threads,
            backend=args.backend, self_model_gain_error=args.self_model_gain_error, rgb_only=args.rgb_only,
            distractors=args.distractors, start_attempts=args.start_attempts,
            joint_limit_margin_s=args.joint_limit_margin)
        return args.out or Path("scp_runs") / f"objects_{Path(spec.robot).stem}_{Path(spec.scene).stem}", parameters

    run, (_, summary) = _start_or_resume(args, DiscoveryRun, new_run)
    p = stored_settings(summary["parameters"])
    print(f"{Path(p['robot']).stem} in {Path(p['scene']).stem}: {summary['trials']} trials, "
          f"{summary['experiments']} SC-experiments on {', '.join(summary['dofs'])} from {p['starts']} starts")
    print(format_summary(summary))
    print(f"wrote {run.directory}/objects.json, objects.csv, objects.png and index.html in "
          f"{time.perf_counter() - started:.0f} s")
    return 0


def command_rl(args: argparse.Namespace) -> int:
    from .rl.experiment import RlExperiment, RlParameters
    from .rl.report import format_table

    started = time.perf_counter()
    out = Path(args.out or ("scp_runs/rl_quick" if args.quick else "scp_runs/rl"))

    def report(message: str) -> None:
        print(f"[{time.perf_counter() - started:6.0f} s] {message}", file=sys.stderr, flush=True)

    def new_experiment() -> tuple[str | Path, RlParameters]:
        changes = {k: v for k, v in (("seeds", args.seeds), ("steps", args.steps), ("scp", args.scp),
                                     ("threads", args.threads), ("k", args.k), ("task", args.task),
                                     ("gate_success", args.gate), ("algorithm", args.algorithm),
                                     ("library", args.library), ("envs_per_learner", args.envs_per_learner),
                                     ("gradient_steps", args.gradient_steps))
                   if v is not None}
        # The model flags given; the other options stay the task's (scpcore.envs.gym.environment_preset).
        changes.update(_model_flags(args))
        return out, RlParameters.quick_version(**changes) if args.quick else RlParameters.of(**changes)

    args.out = str(out)  # an RL experiment has a default directory, so --resume needs no --out
    _, summary = _start_or_resume(args, RlExperiment, new_experiment, progress=report)
    p, chosen = stored_settings(summary["parameters"]), summary["conditions"]
    learner = f"{p.get('algorithm', 'sac').upper()} ({p.get('library', 'sb3')})"
    print(f"{learner} + HER on {p['robot']} {p['task']} ({p['reward_type']}) in {p['scene']}: {p['seeds']} seeds x "
          f"{p['steps']} environment steps per condition, k = {p['k']}; lowest SCP: {', '.join(chosen['scp_low'])}; "
          f"highest: {', '.join(chosen['scp_high'])}; fastest gripper: {', '.join(chosen['kinematic'])} "
          f"(SCP from {chosen['scp_source']})")
    print(format_table(summary))
    print(f"wrote {out}/rl.json, rl.csv, rl.png and index.html in {time.perf_counter() - started:.0f} s")
    return 0


def command_replay(args: argparse.Namespace) -> int:
    """Replays a sample of a finished run's experiments (an SCP or a discovery run, or a committed reference) and,
    for a reference, recomputes its pinned verdicts; exit 1 naming what differs."""
    from .errors import ReplayMismatchError, ScpIOError
    from .runs.reference import REFERENCE_FILE

    directory = Path(args.directory)
    if (directory / "experiments.jsonl").is_file():
        from .sc import replay as kind
    elif (directory / "trials.jsonl").is_file():
        from .objects import replay as kind  # type: ignore[no-redef]
    else:
        raise ScpIOError(f"'{directory}' holds no SCP run (experiments.jsonl) and no discovery run (trials.jsonl)")
    options = {"seed": args.seed, "fraction": args.fraction, "minimum": args.minimum, "threads": args.threads}
    try:
        if (directory / REFERENCE_FILE).is_file():
            kind.check_verdicts(directory)
            print(f"{directory}: every pinned verdict recomputed from the records as pinned")
        findings = kind.replay(directory, **{k: v for k, v in options.items() if v is not None})
    except ReplayMismatchError as error:
        print(f"scp-bench replay: {error}", file=sys.stderr)
        return 1
    line = (f"{directory}: {findings.units_replayed} of {findings.units_total} experiments replayed, each as "
            f"logged ({findings.measures['compared']})")
    if "distance_bound" in findings.measures:
        line += (f"; largest distance difference {findings.measures['largest_distance_difference']:.3g} (bound "
                 f"{findings.measures['distance_bound_rule']})")
    print(line)
    return 0


def command_compare(args: argparse.Namespace) -> int:
    from .sc.compare import DEFAULT_COMBINATIONS, Combination, compare
    from .sc.compare_report import format_comparison, write_comparison
    from .sc.run import RunParameters

    started = time.perf_counter()
    combinations = [Combination.parse(text) for text in args.runs] if args.runs else list(DEFAULT_COMBINATIONS)
    base = RunParameters(model=_model_spec(args, MODEL_PRESETS["scp_run"], COMBINATION_OPTIONS), trials=args.trials,
                         length=args.length, seed=args.seed, features=args.features, vgg_weights=args.vgg_weights,
                         device=args.device, precision=args.precision, backend=args.backend, threads=args.threads,
                         control=args.control, action_scale=args.action_scale)
    out = Path(args.out)
    with _executor(args) as executor:
        comparison = compare(out, combinations, base, progress=True, executor=executor)
    write_comparison(out, comparison)
    print(format_comparison(comparison))
    print(f"wrote {out}/compare.json, compare.csv, compare.png, index.html (runs in {out}/<run>/) in "
          f"{time.perf_counter() - started:.0f} s")
    return 0


def command_bench(bench_args: list[str]) -> int:
    """Runs scpcore.bench.throughput with the remaining arguments."""
    from .bench import throughput

    return int(throughput.main(bench_args))


def _add_run_settings(parser: argparse.ArgumentParser) -> None:
    defaults = RunParameters()  # the one place a run's defaults live
    parser.add_argument("--trials", type=int, default=defaults.trials,
                        help="start states = experiments per DOF (default: %(default)s)")
    parser.add_argument("--length", type=int, default=defaults.length,
                        help="actions per sequence (default: %(default)s)")
    parser.add_argument("--seed", type=int, default=defaults.seed, help="run seed (default: %(default)s)")
    parser.add_argument("--features", choices=list(DISTANCES), default=defaults.features)
    parser.add_argument("--vgg-weights", default=defaults.vgg_weights,
                        help="VGG16 state-dict file (default: torch hub cache, else a fixed-seed random network)")
    parser.add_argument("--device", choices=list(DEVICES), default=defaults.device)
    parser.add_argument("--precision", choices=list(PRECISIONS), default=defaults.precision)
    parser.add_argument("--backend", choices=list(GL_BACKENDS), default=defaults.backend)
    parser.add_argument("--threads", type=int, default=defaults.threads,
                        help="engine worker threads (default: one per core); results do not depend on it")
    # Checked by RunParameters.validate, whose error names the option and its choices.
    parser.add_argument("--control", default=defaults.control,
                        help=f"also run every trial in a control world: {', '.join(CONTROLS)}; empty keeps only "
                             "the floor, static removes the movable objects (default: %(default)s)")
    parser.add_argument("--action-scale", type=float, default=defaults.action_scale,
                        help="action values uniform in [-scale, scale], scale in (0, 1] (default: %(default)s)")


# What a comparison's combinations (ROBOT:SCENE[:SCENE_SEED]) give each run's model, not its flags.
COMBINATION_OPTIONS = ("robot", "scene", "scene_seed")


def _add_model_options(parser: argparse.ArgumentParser, preset: Any, leave_out: Sequence[str] = (),
                       defaults: dict[str, str] | None = None) -> None:
    """A flag for every model option (engine.model_spec, as the engine declares it) but those left out: --NAME
    with the option's type and what it accepts; a flag not given leaves preset's value (defaults: how to say a
    default that is not preset's)."""
    group = parser.add_argument_group("model", "the robot, scene, camera and physics: each option as the engine "
                                               "declares it (scpcore.engine.model_spec), checked by the engine")
    for name, option in model_option_table().items():
        if name in leave_out:
            continue
        default = getattr(preset, name)
        shown = ",".join(f"{v:g}" for v in default) if option.kind == "reals" else (
            ",".join(default) if isinstance(default, tuple) else default)
        accepted = {"robot": f"a bundled robot ({', '.join(assets.bundled_robots())}) or a robot file",
                    "scene": f"a bundled scene ({', '.join(assets.bundled_scenes())}) or a scene JSON",
                    "dofs": "comma-separated joint names"}.get(name, option.accepted())
        kind_arguments: dict[str, Any] = {
            "switch": {"action": argparse.BooleanOptionalAction},
            "real": {"type": float}, "integer": {"type": int}, "seed": {"type": int},
            "reals": {"type": _float_list, "metavar": ",".join(["X"] * option.length)},
        }.get(option.kind, {"type": _name_list} if name == "dofs" else {})
        said = (defaults or {}).get(name, "none" if shown is None else shown)
        group.add_argument("--" + name.replace("_", "-"), dest=name, default=None,
                           help=f"{accepted} (default: {said})", **kind_arguments)


def _model_flags(args: argparse.Namespace, leave_out: Sequence[str] = ()) -> dict[str, Any]:
    """The model flags that were given, by option name, each converted as ModelSpec takes it (InvalidArgumentError
    naming the flag for a value the option does not take)."""
    given = {}
    for name in model_option_table():
        value = getattr(args, name, None)
        if name in leave_out or value is None:
            continue
        try:
            given[name] = getattr(ModelSpec(**{name: value}), name)
        except InvalidArgumentError as error:
            reason = str(error).removeprefix(f"{name}: ")
            raise InvalidArgumentError(f"--{name.replace('_', '-')}: {reason}") from None
    return given


def _model_spec(args: argparse.Namespace, preset: Any, leave_out: Sequence[str] = ()) -> Any:
    """preset with the model flags that were given."""
    return preset.replace(**_model_flags(args, leave_out))


def _name_list(text: str) -> tuple[str, ...]:
    return tuple(name.strip() for name in text.split(",") if name.strip())


def _add_start_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--start-attempts", type=int, default=None,
                        help="placements the start sampler tries per start state before it gives up (default: 5000)")
    parser.add_argument("--joint-limit-margin", type=float, default=None, metavar="SECONDS",
                        help="start each DOF at least this many seconds of full-speed travel from its limits; a "
                             "DOF with less range starts at mid-range (default: 0.5)")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="scp-bench", description=__doc__)
    parser.add_argument("--version", action="version", version=f"scpcore {__version__}")
    commands = parser.add_subparsers(dest="command", required=True)

    run = commands.add_parser("run", help="estimate the SCP of every DOF (the main job)")
    _add_model_options(run, MODEL_PRESETS["scp_run"])
    _add_run_settings(run)
    run.add_argument("--threshold", type=float, default=None,
                     help="commuting threshold on the distance (default: 0.05 x the calibration scale)")
    run.add_argument("--sweep", type=_float_list, default=None,
                     help="comma-separated thresholds for the sweep (default: 11 from 0.005 to 0.5 x the scale)")
    run.add_argument("--layer", default=RunParameters().layer,
                     help="VGG16 layer whose output is compared (default: %(default)s)")
    run.add_argument("--out", default=None,
                     help="run directory (default: scp_runs/ROBOT_SCENE, e.g. scp_runs/fetch_apartment)")
    run.add_argument("--resume", action="store_true", help="continue the interrupted run in --out")
    run.add_argument("--force", action="store_true",
                     help="with --resume: go on even where the setup (weights, precision, device, renderer, model, "
                          "version) differs from the run's start; each change is recorded in run.json")
    run.add_argument("--starts", choices=list(START_DISTRIBUTIONS), default=RunParameters().starts,
                     help="start states: beside furniture, facing it (default); reach: the gripper 0.05-0.30 m "
                          "from an object, a fixture or a furniture top edge; anywhere: on free floor in a room "
                          "(a fixed base stays at its base pose)")
    _add_start_options(run)
    _add_ray(run)
    run.set_defaults(handler=command_run)

    objects = commands.add_parser("objects", help="which objects the robot can move, from SC-experiments on its "
                                                  "arm, scored against the scene's ground truth")
    # Discovery chooses its DOFs among the model's (--dofs below), so the model keeps every DOF.
    _add_model_options(objects, MODEL_PRESETS["discovery"], leave_out=("dofs",))
    objects.add_argument("--trials", type=int, default=DEFAULT_TRIALS,
                         help=f"start states, one experiment per DOF from each (default: {DEFAULT_TRIALS})")
    objects.add_argument("--length", type=int, default=10, help="actions per sequence (default: 10)")
    objects.add_argument("--seed", type=int, default=0, help="run seed (default: 0)")
    objects.add_argument("--dofs", default=None,
                         help="comma-separated joint names (default: the arm, every DOF that moves the gripper "
                              "and not the camera)")
    objects.add_argument("--starts", choices=list(START_DISTRIBUTIONS), default="reach",
                         help="start states (as for run; default: reach)")
    objects.add_argument("--backend", choices=list(GL_BACKENDS), default="auto")
    objects.add_argument("--self-model-gain-error", type=float, default=0.0, metavar="FRACTION",
                         help="condition F1: the robot believes a velocity command moves each joint this fraction "
                              "farther than it does (0.02 = 2 %%; the simulation is unchanged; default: 0)")
    objects.add_argument("--distractors", action="store_true",
                         help="condition F2: the scene's variant in which fixtures and half the furniture change "
                              "colour or swing on schedules of their own (scpcore.objects.distractors)")
    objects.add_argument("--rgb-only", action="store_true",
                         help="condition F3: the readings see colours alone, without segment ids or a self-mask "
                              "(changed regions; the scorer attributes each to a scene body)")
    objects.add_argument("--threads", type=int, default=0,
                         help="engine worker threads (default: one per core); results do not depend on it")
    objects.add_argument("--out", default=None,
                         help="run directory (default: scp_runs/objects_ROBOT_SCENE)")
    objects.add_argument("--resume", action="store_true", help="continue the interrupted run in --out")
    objects.add_argument("--force", action="store_true",
                         help="with --resume: go on where the setup (model, version, renderer) differs; recorded")
    _add_start_options(objects)
    _add_ray(objects)
    objects.set_defaults(handler=command_objects)

    rl = commands.add_parser("rl", help="SAC + HER with all DOFs, the k lowest- and highest-SCP ones, the k that move "
                                        "the gripper fastest and k random ones (the pre-registered experiment in "
                                        "README; needs .[rl])")
    rl.add_argument("--quick", action="store_true", help="a small version in minutes (2 seeds, 600 steps per run)")
    rl.add_argument("--scp", default=None, help="scp.json to rank DOFs by (default: a 200-trial SCP run on reach "
                                                "starts first)")
    rl.add_argument("--seeds", type=int, default=None, help="seeds per condition (default: 8; quick: 2)")
    rl.add_argument("--steps", type=int, default=None, help="environment steps per run (default: 30,000)")
    rl.add_argument("--k", type=int, default=None, help="DOFs per subset condition (default: 4)")
    rl.add_argument("--task", default=None, choices=("reach_point", "push"),
                    help="the goal-conditioned task (default: reach_point)")
    rl.add_argument("--gate", type=float, default=None,
                    help="condition all's final success for the contrasts to be read (default: 0.8)")
    rl.add_argument("--threads", type=int, default=None, help="engine threads per run (default: 1)")
    rl.add_argument("--algorithm", default=None, choices=("sac", "tqc", "crossq", "droq"),
                    help="the learner, each with HER 'future' (default: sac); crossq and droq need --library sbx")
    rl.add_argument("--library", default=None, choices=("sb3", "sbx"),
                    help="sb3: stable-baselines3 and sb3-contrib on torch (.[rl], the default); sbx: sbx on jax "
                         "(.[rl-jax])")
    rl.add_argument("--envs-per-learner", type=int, default=None,
                    help="environments stepped in one engine call per learner step, the gradient steps per call "
                         "matched (default: 1)")
    rl.add_argument("--gradient-steps", type=int, default=None,
                    help="gradient steps per environment step (default: 1; DroQ's paper: 20)")
    _add_model_options(rl, MODEL_PRESETS["environment"],
                       defaults={"solver": "the task's (scpcore.envs.gym.RL_SOLVERS)"})
    rl.add_argument("--out", default=None, help="directory (default: scp_runs/rl or scp_runs/rl_quick)")
    rl.add_argument("--resume", action="store_true", help="continue the experiment in --out")
    rl.add_argument("--force", action="store_true",
                    help="with --resume: go on where the setup (version, model, torch, stable-baselines3) differs; "
                         "recorded")
    _add_ray(rl)
    rl.set_defaults(handler=command_rl)

    compare = commands.add_parser("compare", help="runs over several robots / scenes and their rank agreement")
    compare.add_argument("--runs", nargs="+", default=None, metavar="ROBOT:SCENE[:SCENE_SEED]",
                         help="the runs (default: fetch and jackrabbot in the apartment and the office)")
    _add_run_settings(compare)
    _add_model_options(compare, MODEL_PRESETS["scp_run"], leave_out=COMBINATION_OPTIONS)
    compare.add_argument("--out", default="scp_runs/compare", help="directory for the runs and the summary "
                                                                   "(default: %(default)s); finished runs are reused")
    _add_ray(compare)
    compare.set_defaults(handler=command_compare)

    bench = commands.add_parser("bench", add_help=False,
                                help="throughput against pybullet and MuJoCo (needs pip install .[bench]); "
                                     "'scp-bench bench --help' lists its options")
    bench.add_argument("bench_args", nargs=argparse.REMAINDER)

    replay = commands.add_parser("replay", help="replay a fixed sample of a finished run's experiments and check "
                                                "they give what it logged (and a reference's pinned verdicts)")
    replay.add_argument("directory", help="an SCP run's or a discovery run's directory (e.g. results/reference/NAME)")
    replay.add_argument("--fraction", type=float, default=None,
                        help="at least this fraction of the experiments (default: 0.1)")
    replay.add_argument("--minimum", type=int, default=None, help="and at least this many (default: 40)")
    replay.add_argument("--seed", type=int, default=None, help="the sample's seed (default: 36)")
    replay.add_argument("--threads", type=int, default=0, help="engine worker threads (default: one per core)")
    replay.set_defaults(handler=command_replay)

    view = commands.add_parser("view", help="render the robot camera's view of a sampled start state to a PNG")
    _add_model_options(view, MODEL_PRESETS["discovery"])
    view.add_argument("--seed", type=int, default=0, help="run seed whose trial 0 start state is shown (default: 0)")
    view.add_argument("--starts", choices=list(START_DISTRIBUTIONS), default="furniture",
                      help="start-state distribution (as for run; default: furniture)")
    _add_start_options(view)
    view.add_argument("--out", default=None, help="PNG to write (default: ROBOT_view.png, e.g. fetch_view.png)")
    view.add_argument("--width", type=int, default=128)
    view.add_argument("--height", type=int, default=128)
    view.add_argument("--fov", type=float, default=90.0, help="vertical field of view in degrees (default: 90)")
    view.add_argument("--backend", choices=list(GL_BACKENDS), default="auto")
    view.add_argument("--scale", type=int, default=1, help="enlarge the PNG by this factor (nearest neighbour)")
    view.set_defaults(handler=command_view)
    return parser


# The optional extras (pyproject.toml) by the top-level modules they bring.
EXTRA_OF_MODULE = {"pybullet": "bench", "mujoco": "bench", "gymnasium": "rl", "stable_baselines3": "rl",
                   "sb3_contrib": "rl", "tensorboard": "rl", "ray": "ray",
                   "sbx": "rl-jax", "jax": "rl-jax", "flax": "rl-jax"}


def _interrupted(args: argparse.Namespace) -> None:
    """Ctrl-C during a run: stops at once (a simulation in progress on the engine's threads is not waited for;
    every finished unit is on disk already), with one line saying how to go on."""
    run = _active_run
    if args.command == "compare":
        message = "interrupted; run the same command again to go on (finished runs are reused)"
    elif run is not None and run.discard_if_unstarted():
        message = "interrupted before the first trial finished; nothing was kept"
    elif run is not None:
        unit = "runs" if args.command == "rl" else "trials"
        message = (f"interrupted with {run.units_done()} {unit} on disk; continue with: scp-bench {args.command} "
                   f"--resume --out {run.directory}")
    else:
        message = "interrupted"
    print(f"\nscp-bench: {message}", file=sys.stderr, flush=True)
    os._exit(130)


def _missing_extra(error: ModuleNotFoundError) -> str | None:
    module = (error.name or "").split(".")[0]
    extra = EXTRA_OF_MODULE.get(module)
    if extra is None:
        return None
    return (f"this needs the optional extra '{extra}' (module {module} is not installed): pip install "
            f"'scpcore[{extra}]', or from a clone: pip install '.[{extra}]' after torch==2.13.0")


def main(argv: Sequence[str] | None = None) -> int:
    arguments = list(sys.argv[1:] if argv is None else argv)
    previous_handler = signal.getsignal(signal.SIGINT)
    try:
        if arguments[:1] == ["bench"]:  # its options belong to scpcore.bench.throughput
            return command_bench(arguments[1:])
        args = build_parser().parse_args(arguments)
        if args.command in ("run", "objects", "rl", "compare") and threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, lambda signum, frame: _interrupted(args))
        return int(args.handler(args))
    except ScpError as error:
        print(f"scp-bench: error: {error}", file=sys.stderr)
        return 2
    except ModuleNotFoundError as error:
        message = _missing_extra(error)
        if message is None:
            raise
        print(f"scp-bench: error: {message}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("\nscp-bench: interrupted", file=sys.stderr)
        return 130
    finally:
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, previous_handler)


if __name__ == "__main__":
    sys.exit(main())
