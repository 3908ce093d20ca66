"""Writes the fuzz targets' seed corpus (cpp/fuzz/corpus/<target>/), from the library on SCPCORE_LIBRARY or the
installed package. Run again when the state layout changes: python cpp/fuzz/make_seeds.py"""

from __future__ import annotations

import json
from pathlib import Path

import scpcore

HERE = Path(__file__).resolve().parent
INERTIA = '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/>'
# A mobile base with one arm joint and a camera link named "eyes" (the model's default camera link).
SMALL_ROBOT = f"""<?xml version="1.0"?>
<robot name="seed">
  <link name="base"><inertial><mass value="10"/>{INERTIA}</inertial>
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.4 0.4 0.2"/></geometry></collision></link>
  <joint name="lift" type="prismatic"><parent link="base"/><child link="mast"/><origin xyz="0 0 0.2"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="0.3" effort="100" velocity="0.1"/></joint>
  <link name="mast"><inertial><mass value="1"/>{INERTIA}</inertial>
    <collision><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision></link>
  <joint name="pan" type="revolute"><parent link="mast"/><child link="eyes"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="5" velocity="1"/></joint>
  <link name="eyes"><inertial><mass value="0.2"/>{INERTIA}</inertial>
    <visual><geometry><sphere radius="0.05"/></geometry></visual></link>
</robot>
"""
SMALL_SCENE = {
    "schema": "scpcore-scene/1",
    "rooms": [{"name": "room", "min": [-2, -2], "max": [2, 2]}],
    "elements": [
        {"name": "floor", "category": "floor", "pos": [0, 0, 0],
         "parts": [{"shape": "box", "size": [4, 4, 0.02], "offset": [0, 0, -0.01]}]},
        {"name": "table", "category": "furniture", "pos": [1.2, 0, 0],
         "parts": [{"shape": "box", "size": [0.6, 0.6, 0.7], "offset": [0, 0, 0.35]}]},
        {"name": "cup", "category": "object", "pos": [1.1, 0, 0.75], "mass": 0.2,
         "parts": [{"shape": "cylinder", "radius": 0.04, "length": 0.1}]},
    ],
}


def write(target: str, name: str, data: bytes) -> None:
    folder = HERE / "corpus" / target
    folder.mkdir(parents=True, exist_ok=True)
    (folder / name).write_bytes(data)


def main() -> None:
    world = scpcore.World(scpcore.Model("fetch", "apartment"))
    state = world.sample_start(0)
    write("fuzz_state", "raw_start", b"\x00" + state)
    write("fuzz_state", "sealed_start", b"\x01" + state[32:])
    write("fuzz_model", "small_robot", b"\x00" + SMALL_ROBOT.encode())
    write("fuzz_model", "small_scene", b"\x01" + json.dumps(SMALL_SCENE).encode())
    write("fuzz_batch", "two_experiments", bytes([2, 3, 0]) + bytes(range(1, 61)))
    write("fuzz_batch", "one_experiment", bytes([1, 2, 1]) + bytes(40))


if __name__ == "__main__":
    main()
