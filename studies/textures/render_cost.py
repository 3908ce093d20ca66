"""What rendering costs with textures: renders per second at 128 x 128 of Fetch's sampled start views, for an
older scpcore (its library and Python package, given by path) on the flat apartment against this one on the flat
and on the textured apartment, measured side by side: rounds interleave the configurations, each in a process
of its own (one process loads one scpcore), and medians over rounds are compared.

Usage: python studies/textures/render_cost.py --before-python OLD/python --before-library OLD/build/libscpcore.so
       [--rounds 7] [--renders 200] [--backend auto] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

# Runs in the configuration's own process: prints renders per second over `renders` renders of 8 start views.
MEASURE = """
import json, sys, time
import scpcore
scene, renders, backend = sys.argv[1], int(sys.argv[2]), sys.argv[3]
model = scpcore.Model("fetch", scene)
world = scpcore.World(model)
states = [world.sample_start(seed) for seed in range(8)]
with scpcore.Renderer(model, backend=backend) as renderer:
    for state in states:  # warm-up: first draws compile and upload
        world.set_state(state)
        renderer.render(world)
    elapsed = 0.0
    for index in range(renders):
        world.set_state(states[index % len(states)])
        started = time.perf_counter()
        renderer.render(world)
        elapsed += time.perf_counter() - started
    print(json.dumps({"renders_per_s": renders / elapsed, "version": scpcore.__version__,
                      "gl_renderer": renderer.gl_renderer, "backend": renderer.backend}))
"""


def measure(python_path: str | None, library: str | None, scene: str, renders: int, backend: str) -> dict:
    environment = dict(os.environ)
    if python_path:
        environment["PYTHONPATH"] = python_path
    if library:
        environment["SCPCORE_LIBRARY"] = library
    result = subprocess.run([sys.executable, "-c", MEASURE, scene, str(renders), backend], env=environment,
                            capture_output=True, text=True, check=True)
    return json.loads(result.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--before-python", required=True, help="the older scpcore's python/ folder")
    parser.add_argument("--before-library", required=True, help="the older scpcore's libscpcore.so")
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--renders", type=int, default=200)
    parser.add_argument("--backend", default="auto")
    parser.add_argument("--json", default=None)
    args = parser.parse_args(argv)
    configurations = {
        "before, flat": (args.before_python, args.before_library, "apartment"),
        "this, flat": (os.environ.get("PYTHONPATH"), os.environ.get("SCPCORE_LIBRARY"), "apartment"),
        "this, textured": (os.environ.get("PYTHONPATH"), os.environ.get("SCPCORE_LIBRARY"), "apartment_textured"),
    }
    samples: dict[str, list[float]] = {name: [] for name in configurations}
    described: dict[str, dict] = {}
    for _ in range(args.rounds):
        for name, (python_path, library, scene) in configurations.items():
            result = measure(python_path, library, scene, args.renders, args.backend)
            samples[name].append(result["renders_per_s"])
            described[name] = {k: result[k] for k in ("version", "gl_renderer", "backend")}
    medians = {name: statistics.median(values) for name, values in samples.items()}
    from scpcore.runs.files import cpu_description, software_versions  # this version's, as its runs record it

    report = {"software": software_versions(), "machine": {"cpu": cpu_description(), "cores": os.cpu_count()},
              "rounds": args.rounds, "renders_per_round": args.renders, "configurations": described,
              "renders_per_s": samples, "median_renders_per_s": medians,
              "ratios": {"this flat / before flat": medians["this, flat"] / medians["before, flat"],
                         "this textured / this flat": medians["this, textured"] / medians["this, flat"],
                         "this textured / before flat": medians["this, textured"] / medians["before, flat"]}}
    for name, value in medians.items():
        print(f"{name:<16} {value:8.1f} renders/s  (scpcore {described[name]['version']}, "
              f"{described[name]['backend']}: {described[name]['gl_renderer']})")
    for name, value in report["ratios"].items():
        print(f"{name:<28} {value:.3f}")
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
