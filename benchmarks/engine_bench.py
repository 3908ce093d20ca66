"""Engine micro-benchmark: physics steps/s, state get+set time, render frames/s per GL backend.

Usage: python benchmarks/engine_bench.py [--repeats 5] [--json out.json]

Protocol: Fetch in the apartment, start states from the engine's sampler; physics runs SC-experiment-like
single-DOF sequences (random DOF, 10 actions of 24 steps of 1/240 s, values uniform in [-1, 1]); state timing is
one get_state + one set_state; rendering is 128x128 RGB of sampled start states. Medians over repeats; these
machines are shared and noisy, so compare figures only within one run.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time

import numpy as np
import scpcore
from scpcore.runs.files import software_versions


def physics_steps_per_second(model: scpcore.Model, rounds: int) -> float:
    world = scpcore.World(model)
    rng = np.random.default_rng(0)
    steps, elapsed = 0, 0.0
    for seed in range(rounds):
        world.sample_start(seed)
        dof = int(rng.integers(model.dof_count))
        actions = np.zeros(model.dof_count)
        started = time.perf_counter()
        for value in rng.uniform(-1.0, 1.0, 10):
            actions[dof] = value
            world.step(actions)
        elapsed += time.perf_counter() - started
        steps += 10 * 24
    return steps / elapsed


def state_round_trip_us(model: scpcore.Model, count: int) -> float:
    world = scpcore.World(model)
    state = world.sample_start(0)
    started = time.perf_counter()
    for _ in range(count):
        state = world.get_state()
        world.set_state(state)
    return (time.perf_counter() - started) / count * 1e6


def render_fps(model: scpcore.Model, backend: str, frames: int) -> float:
    world = scpcore.World(model)
    renderer = scpcore.Renderer(model, backend=backend)
    out = np.empty((128, 128, 3), np.uint8)
    world.sample_start(1)
    renderer.render(world, out=out)  # warm-up: shader compilation, first allocation
    started = time.perf_counter()
    for _ in range(frames):
        renderer.render(world, out=out)
    return frames / (time.perf_counter() - started)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--json", default=None, help="also write the figures to this JSON file")
    args = parser.parse_args()

    model = scpcore.Model("fetch", "apartment")
    results: dict[str, list[float]] = {"physics_steps_per_s": [], "state_get_set_us": [], "render_fps_egl": [],
                                       "render_fps_osmesa": []}
    for _ in range(args.repeats):
        results["physics_steps_per_s"].append(physics_steps_per_second(model, rounds=4))
        results["state_get_set_us"].append(state_round_trip_us(model, count=2000))
        for backend in ("egl", "osmesa"):
            results[f"render_fps_{backend}"].append(render_fps(model, backend, frames=300))
    summary = {key: statistics.median(values) for key, values in results.items()}
    print(f"scpcore {scpcore.__version__} on {platform.processor() or platform.machine()}, "
          f"Fetch ({model.dof_count} DOFs) in the apartment ({model.object_count} movable objects), "
          f"medians of {args.repeats} repeats")
    print(f"  physics            {summary['physics_steps_per_s']:10.0f} steps/s  (1/240 s steps, 50 solver iterations)")
    print(f"  state get+set      {summary['state_get_set_us']:10.1f} us       ({model.state_size} bytes)")
    print(f"  render EGL         {summary['render_fps_egl']:10.0f} frames/s (128x128 RGB)")
    print(f"  render OSMesa      {summary['render_fps_osmesa']:10.0f} frames/s (128x128 RGB)")
    if args.json:
        with open(args.json, "w") as handle:
            json.dump({"software": software_versions(), "median": summary, "runs": results}, handle, indent=2)


if __name__ == "__main__":
    main()
