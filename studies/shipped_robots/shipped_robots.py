"""Robots nobody here wrote, as their packages ship them: a 30-trial SCP run each of Stretch (hello-robot-stretch-urdf,
SE3 with the DW3 wrist and SG3 gripper, head camera), pybullet_data's husky (expanded by xacro; camera on the base,
offset forward and up) and r2d2 (head camera; the joint-limit margin at 0, which its gripper needs).
Results in studies/shipped_robots/results/<robot>/ (each with its index.html) and shipped_robots.md.
Run from the repository root with the test extra installed: python studies/shipped_robots/shipped_robots.py
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pybullet_data
import stretch_urdf

from scpcore import __version__
from scpcore.sc.run import RunParameters, ScpRun

OUT = Path("studies/shipped_robots/results")


def installed_path(text: str) -> str:
    """A warning's file path from the package's install folder on (site-packages/...), not this machine's."""
    return re.sub(r"/\S*/site-packages/", "site-packages/", text)


def husky_urdf() -> Path:
    """husky.urdf expanded by xacro beside a link to its meshes (the file as shipped is a xacro template)."""
    source = Path(pybullet_data.getDataPath()) / "husky" / "husky.urdf"
    folder = Path("build") / "shipped_robots" / "husky"  # not committed: it links to the installed meshes
    folder.mkdir(parents=True, exist_ok=True)
    xacro = Path(sys.executable).parent / "xacro"
    text = subprocess.run([str(xacro) if xacro.exists() else "xacro", str(source)], check=True, capture_output=True,
                          text=True).stdout
    (folder / "husky.urdf").write_text(text)
    link = folder / "meshes"
    if link.is_symlink():  # an earlier run's, perhaps into another environment
        link.unlink()
    link.symlink_to(source.parent / "meshes")
    return folder / "husky.urdf"


def main() -> None:
    stretch = Path(stretch_urdf.__file__).parent / "SE3" / "stretch_description_SE3_eoa_wrist_dw3_tool_sg3.urdf"
    runs = {
        "stretch": RunParameters.of(robot=str(stretch), camera_link="camera_link", trials=30, drives="urdf"),
        "husky": RunParameters.of(robot=str(husky_urdf()), camera_link="base_link",
                                  camera_offset=[0.5, 0.0, 0.4, 0.0, 0.0, 0.0], trials=30, drives="urdf"),
        "r2d2": RunParameters.of(robot=str(Path(pybullet_data.getDataPath()) / "r2d2.urdf"), camera_link="head",
                                 joint_limit_margin_s=0.0, trials=30, drives="urdf"),
    }
    lines = [f"# Shipped robots (scpcore {__version__}), 30 trials, apartment, VGG16, empty control", ""]
    for name, parameters in runs.items():
        directory = OUT / name
        if not (directory / "scp.json").is_file():
            resume = (directory / "run.json").is_file()
            ScpRun(directory, None if resume else parameters, resume=resume).run()
        summary = json.loads((directory / "scp.json").read_text())
        lines += [f"## {name}: {len(summary['dofs'])} DOFs", "", "| DOF | SCP [95 % CI] | environmental | intrinsic | main cause |",
                  "| --- | --- | --- | --- | --- |"]
        control = {row["dof"]: row for row in summary["control"]["dofs"]}
        for dof in summary["dofs"]:
            row = control[dof["name"]]
            lines.append(f"| {dof['name']} | {dof['scp']:.2f} [{dof['ci95'][0]:.2f}, {dof['ci95'][1]:.2f}] | "
                         f"{row['environmental']['rate']:.2f} | {row['intrinsic']['rate']:.2f} | {dof['main_cause']} |")
        agreement = summary["scp_vs_contact"]
        tau = "undefined" if agreement["tau"] is None else \
            f"{agreement['tau']:+.3f} [{agreement['ci95'][0]:+.3f}, {agreement['ci95'][1]:+.3f}]"
        lines += ["", f"- Kendall tau-b (SCP, fraction of experiments without scene contact): {tau}",
                  f"- threshold {summary['threshold']:.4g}, weights {summary['weights']['kind']}"]
        lines += [f"- model warning: {installed_path(w)}" for w in summary["model_warnings"]] + \
                 [f"- result warning: {w}" for w in summary["warnings"]] + [""]
    (OUT / "shipped_robots.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
