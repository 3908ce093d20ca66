"""How far the exact solution of one wheel-driven second moves with the time step, under each solver.

Usage: python studies/generalized_solver/pivot_steps.py [--json studies/generalized_solver/results/pivot_steps.json]

Fetch on a bare floor turns about its right wheel for 1 s (the left wheel driven at action 1, the rest held): the
kind of motion whose end pose decides the accuracy table's base and yaw percentiles. Played under the default
(sequential impulse, 50 warm iterations), sequential impulse converged (residual 1e-14, 1000 cold iterations),
the direct solver and the generalized solver, at 1/240, 1/480, 1/960, 1/1920 and 1/3840 s, and the converged
solve with a friction box on the robot's contacts (friction_shape="box", the generalized solver's friction).
Each end pose is given with its distance from the reference's (converged, 1/960 s) and from the same solver's
at 1/3840 s. An exploratory measurement: it decides nothing.
"""

from __future__ import annotations

import argparse
import json
import platform
from pathlib import Path

import numpy as np
import scpcore
from scpcore.bench.creep import yaw
from scpcore.runs.files import software_versions

STEPS = (240, 480, 960, 1920, 3840)
CONVERGED = {"solver_iterations": 1000, "solver_residual": 1e-14, "solver_warm_start": 0.0}
SOLVERS = {
    "default (sequential impulse, 50 warm)": {},
    "sequential impulse, converged": CONVERGED,
    "sequential impulse, converged, friction box": {**CONVERGED, "friction_shape": "box"},
    "direct": {"solver": "direct"},
    "generalized": {"solver": "generalized"},
}
REFERENCE = ("sequential impulse, converged", 960)


def pivot(options: dict[str, object], rate: int) -> dict[str, float]:
    model = scpcore.Model("fetch", None, physics_dt=1.0 / rate, steps_per_action=rate // 10, **options)
    world = scpcore.World(model)
    actions = np.zeros(model.dof_count)
    actions[model.dof_index("l_wheel_joint")] = 1.0
    for _ in range(10):
        world.step(actions)
    pose = world.body_pose(model.root_body_id)
    return {"x": float(pose[0]), "y": float(pose[1]), "yaw": yaw(pose),
            "left_wheel_rad": float(world.joint_positions()[model.dof_index("l_wheel_joint")])}


def apart(a: dict[str, float], b: dict[str, float]) -> tuple[float, float]:
    """Base distance (mm) and yaw difference (mrad)."""
    turned = abs(np.angle(np.exp(1j * (a["yaw"] - b["yaw"]))))
    return float(np.hypot(a["x"] - b["x"], a["y"] - b["y"]) * 1e3), float(turned * 1e3)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", default=str(Path(__file__).parent / "results" / "pivot_steps.json"))
    args = parser.parse_args(argv)
    poses = {name: {rate: pivot(options, rate) for rate in STEPS} for name, options in SOLVERS.items()}
    reference = poses[REFERENCE[0]][REFERENCE[1]]
    print(f"scpcore {scpcore.__version__}: Fetch turning about its right wheel for 1 s on a bare floor; distances "
          f"from the converged solve at 1/960 s (the accuracy reference's setting) and from the same solver at "
          f"1/3840 s, base mm / yaw mrad")
    rows = []
    for name, by_rate in poses.items():
        for rate, pose in by_rate.items():
            to_reference = apart(pose, reference)
            to_finest = apart(pose, by_rate[STEPS[-1]])
            rows.append({"solver": name, "rate": rate, **pose, "to_reference_mm": to_reference[0],
                         "to_reference_mrad": to_reference[1], "to_own_finest_mm": to_finest[0],
                         "to_own_finest_mrad": to_finest[1]})
            print(f"  {name:<44} 1/{rate:<5} x {pose['x']:+.4f} y {pose['y']:+.4f} yaw {pose['yaw']:+.4f} "
                  f"left wheel {pose['left_wheel_rad']:6.3f} rad   to reference {to_reference[0]:5.1f} mm "
                  f"{to_reference[1]:6.1f} mrad   to own 1/{STEPS[-1]} {to_finest[0]:5.1f} mm {to_finest[1]:6.1f} mrad")
    Path(args.json).write_text(json.dumps({"scpcore": scpcore.__version__, "software": software_versions(),
                                           "machine": platform.machine(),
                                           "reference": {"solver": REFERENCE[0], "rate": REFERENCE[1]},
                                           "rows": rows}, indent=1))
    print(f"  wrote {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
