"""Shared fixtures: the bundled Fetch in the apartment, a tiny inline scene where the arm meets a box, the
fixed-base two-joint arm at its workbench (robot_files), and the shortest RL experiment (rl_files), run once for
every test that reads it."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import scpcore
from rl_files import SHORTEST, scp_file
from robot_files import BENCH_SCENE, two_joint_arm

TABLE_SCENE = {
    "schema": "scpcore-scene/1",
    "name": "table test",
    "rooms": [{"name": "room", "min": [-3, -3], "max": [3, 3]}],
    "elements": [
        {"name": "floor", "category": "floor", "pos": [0, 0, 0],
         "parts": [{"shape": "box", "size": [6, 6, 0.1], "offset": [0, 0, -0.05]}]},
        {"name": "table", "category": "furniture", "pos": [0.9, 0, 0], "colour": [0.6, 0.4, 0.2],
         "parts": [{"shape": "box", "size": [0.6, 1.2, 0.04], "offset": [0, 0, 0.63]}]
         + [{"shape": "box", "size": [0.05, 0.05, 0.61], "offset": [x, y, 0.305]}
            for x in (-0.25, 0.25) for y in (-0.55, 0.55)]},
        {"name": "box", "category": "object", "mass": 0.5, "pos": [0.85, 0.35, 0.75], "colour": [0.9, 0.1, 0.1],
         "parts": [{"shape": "box", "size": [0.1, 0.1, 0.2]}]},
    ],
}


@pytest.fixture(scope="session")
def apartment() -> scpcore.Model:
    return scpcore.Model("fetch", "apartment")


@pytest.fixture(scope="session")
def table_scene_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("scenes") / "table.json"
    path.write_text(json.dumps(TABLE_SCENE))
    return path


@pytest.fixture(scope="session")
def table_model(table_scene_path: Path) -> scpcore.Model:
    return scpcore.Model("fetch", table_scene_path)


@pytest.fixture(scope="session")
def bench_files(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    directory = tmp_path_factory.mktemp("bench")
    urdf, scene = directory / "scara.urdf", directory / "workbench.json"
    urdf.write_text(two_joint_arm())
    scene.write_text(json.dumps(BENCH_SCENE))
    return urdf, scene


@pytest.fixture(scope="session")
def bench(bench_files: tuple[Path, Path]) -> scpcore.Model:
    return scpcore.Model(bench_files[0], bench_files[1], fixed_base=True)


@pytest.fixture(scope="session")
def quick_rl_experiment(tmp_path_factory: pytest.TempPathFactory, apartment: scpcore.Model):
    """(directory, parameters, summary) of the quick RL experiment at its shortest, on a hand-written scp.json."""
    pytest.importorskip("stable_baselines3")
    pytest.importorskip("sb3_contrib")
    from scpcore.rl.experiment import RlExperiment, RlParameters

    directory = tmp_path_factory.mktemp("rl")
    path, _ = scp_file(directory, apartment)
    parameters = RlParameters.quick_version(scp=str(path), threads=2, **SHORTEST)
    summary = RlExperiment(directory / "rl", parameters).run()
    return directory / "rl", parameters, summary


def single_dof_actions(model: scpcore.Model, dof: str | int, value: float) -> np.ndarray:
    actions = np.zeros(model.dof_count)
    actions[model.dof_index(dof) if isinstance(dof, str) else dof] = value
    return actions
