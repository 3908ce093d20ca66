"""Robot descriptions, mesh files and a scene that tests write themselves: binary STL and OBJ cubes, a fixed-base
arm, a workbench scene for it."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np


def cube_triangles(half: float) -> tuple[np.ndarray, list[tuple[int, int, int]]]:
    """Vertices and outward-wound triangles of a cube of edge 2 * half centred on the origin."""
    vertices = np.array([[x, y, z] for x in (-half, half) for y in (-half, half) for z in (-half, half)])
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    triangles = []
    for a, b, c, d in quads:
        triangles += [(a, b, c), (a, c, d)]
    return vertices, triangles


def write_binary_stl(path: Path, half: float) -> Path:
    vertices, triangles = cube_triangles(half)
    with open(path, "wb") as handle:
        handle.write(b"scpcore test cube".ljust(80, b"\0"))
        handle.write(struct.pack("<I", len(triangles)))
        for triangle in triangles:
            handle.write(struct.pack("<3f", 0.0, 0.0, 0.0))
            for index in triangle:
                handle.write(struct.pack("<3f", *vertices[index]))
            handle.write(b"\0\0")
    return path


def write_obj(path: Path, half: float) -> Path:
    vertices, triangles = cube_triangles(half)
    lines = [f"v {x} {y} {z}" for x, y, z in vertices] + [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in triangles]
    path.write_text("\n".join(lines) + "\n")
    return path


INERTIA = '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/>'

# A fixed-base arm beside the conftest table (top at z 0.65, red box at (0.85, 0.35) up to z 0.85): `reach`
# swings a 1.05 m arm horizontally at z 0.75, through the box; `turn` swings a 0.2 m arm at z 1.0, which reaches
# nothing. Both are continuous, so joint limits play no part; the camera looks down at the table from behind.
TWO_JOINT_ARM = f"""<?xml version="1.0"?>
<robot name="two_joint_arm">
  <link name="world"/>
  <joint name="mount" type="fixed"><parent link="world"/><child link="column"/><origin xyz="0 0 0"/></joint>
  <link name="column">
    <inertial><mass value="5"/>{INERTIA}</inertial>
    <visual><origin xyz="0 0 0.35"/><geometry><box size="0.1 0.1 0.7"/></geometry></visual>
    <collision><origin xyz="0 0 0.35"/><geometry><box size="0.1 0.1 0.7"/></geometry></collision>
  </link>
  <joint name="reach" type="continuous">
    <parent link="column"/><child link="long_arm"/><origin xyz="0 0 0.75"/><axis xyz="0 0 1"/>
    <limit effort="200" velocity="4.0"/>
  </joint>
  <link name="long_arm">
    <inertial><origin xyz="0.5 0 0"/><mass value="1"/>{INERTIA}</inertial>
    <visual><origin xyz="0.55 0 0"/><geometry><box size="1.0 0.04 0.04"/></geometry></visual>
    <collision><origin xyz="0.55 0 0"/><geometry><box size="1.0 0.04 0.04"/></geometry></collision>
  </link>
  <joint name="turn" type="continuous">
    <parent link="column"/><child link="short_arm"/><origin xyz="0 0 1.0"/><axis xyz="0 0 1"/>
    <limit effort="200" velocity="4.0"/>
  </joint>
  <link name="short_arm">
    <inertial><origin xyz="0.1 0 0"/><mass value="0.5"/>{INERTIA}</inertial>
    <visual><origin xyz="0.12 0 0"/><geometry><box size="0.16 0.04 0.04"/></geometry></visual>
    <collision><origin xyz="0.12 0 0"/><geometry><box size="0.16 0.04 0.04"/></geometry></collision>
  </link>
  <joint name="camera_mount" type="fixed">
    <parent link="column"/><child link="eye"/><origin xyz="-0.5 0 1.6" rpy="0 0.75 0"/>
  </joint>
  <link name="eye"/>
</robot>
"""


def mesh_robot(collision: str, visual: str) -> str:
    """A mobile robot whose only body is one mesh (collision and visual given as <mesh .../> elements)."""
    return f"""<robot name="mesh_bot">
  <link name="body">
    <inertial><mass value="2"/>{INERTIA}</inertial>
    <visual><geometry>{visual}</geometry></visual>
    <collision><geometry>{collision}</geometry></collision>
  </link>
  <joint name="spin" type="continuous">
    <parent link="body"/><child link="flag"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit effort="5" velocity="1"/>
  </joint>
  <link name="flag">
    <inertial><mass value="0.1"/>{INERTIA}</inertial>
    <visual><origin xyz="0.05 0 0"/><geometry><box size="0.1 0.01 0.05"/></geometry></visual>
  </link>
  <joint name="camera_mount" type="fixed"><parent link="body"/><child link="eye"/>
    <origin xyz="-1.0 0 0.3" rpy="0 0.2 0"/></joint>
  <link name="eye"/>
</robot>
"""


def seven_joint_arm(name: str, root_inertial: bool) -> str:
    """A table-top arm in the manner of pybullet_data's franka_panda/panda.urdf (root with an inertial) and
    kuka_iiwa/model.urdf (root without one): no "world" link, seven revolute joints alternating about z and y,
    0.9 m from base to flange. The flange link is named "eyes", the default camera link."""
    inertia = '<inertia ixx="0.005" iyy="0.005" izz="0.005" ixy="0" ixz="0" iyz="0"/>'
    root = f'<inertial><mass value="4"/>{inertia}</inertial>' if root_inertial else ""
    links = [f"""  <link name="link0">{root}
    <visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.08" length="0.1"/></geometry></visual>
    <collision><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.08" length="0.1"/></geometry></collision>
  </link>"""]
    joints = []
    for index in range(1, 8):
        child = "eyes" if index == 7 else f"link{index}"
        parent = "link0" if index == 1 else f"link{index - 1}"
        axis = "0 0 1" if index % 2 else "0 1 0"
        offset = 0.1 if index == 1 else 0.13
        joints.append(f"""  <joint name="joint{index}" type="revolute"><parent link="{parent}"/><child link="{child}"/>
    <origin xyz="0 0 {offset}"/><axis xyz="{axis}"/><limit lower="-2.8" upper="2.8" effort="60" velocity="2.0"/>
  </joint>""")
        links.append(f"""  <link name="{child}"><inertial><origin xyz="0 0 0.06"/><mass value="1.2"/>{inertia}</inertial>
    <visual><origin xyz="0 0 0.065"/><geometry><cylinder radius="0.04" length="0.1"/></geometry></visual>
    <collision><origin xyz="0 0 0.065"/><geometry><cylinder radius="0.04" length="0.1"/></geometry></collision>
  </link>""")
    return f'<?xml version="1.0"?>\n<robot name="{name}">\n' + "\n".join(links + joints) + "\n</robot>\n"


def two_joint_arm() -> str:
    """A table-less SCARA-like arm for object discovery: a post, two links swinging about z at 0.25 m height
    (0.4 m and 0.35 m long) with a "hand" at the tip (the deepest link), and a camera ("eyes") on a mast 1.2 m up, looking down at 50 degrees over the
    workspace in +x. The base is meant to be welded with fixed_base."""
    inertia = '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/>'

    def box_link(name: str, size: str, centre: str, mass: float) -> str:
        shape = f'<origin xyz="{centre}"/><geometry><box size="{size}"/></geometry>'
        return (f'  <link name="{name}"><inertial><origin xyz="{centre}"/><mass value="{mass}"/>{inertia}</inertial>\n'
                f"    <visual>{shape}</visual><collision>{shape}</collision></link>")

    links = [box_link("base", "0.16 0.16 0.2", "0 0 0.1", 5.0),
             box_link("upper", "0.4 0.06 0.06", "0.2 0 0", 1.0),
             box_link("fore", "0.35 0.05 0.05", "0.175 0 0", 0.8),
             '  <link name="hand"/>', '  <link name="mast"/>', '  <link name="eyes"/>']
    limit = '<limit lower="-2.6" upper="2.6" effort="40" velocity="1.5"/>'
    joints = [
        f'  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>'
        f'<origin xyz="0 0 0.25"/><axis xyz="0 0 1"/>{limit}</joint>',
        f'  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>'
        f'<origin xyz="0.4 0 0"/><axis xyz="0 0 1"/>{limit}</joint>',
        '  <joint name="hand_joint" type="fixed"><parent link="fore"/><child link="hand"/>'
        '<origin xyz="0.35 0 0"/></joint>',
        '  <joint name="mast_joint" type="fixed"><parent link="base"/><child link="mast"/>'
        '<origin xyz="-0.3 0 1.2"/></joint>',
        '  <joint name="camera_joint" type="fixed"><parent link="mast"/><child link="eyes"/>'
        '<origin rpy="0 0.87 0"/></joint>',
    ]
    return '<?xml version="1.0"?>\n<robot name="scara">\n' + "\n".join(links + joints) + "\n</robot>\n"


# A workbench for two_joint_arm welded at the origin: a static block it is stopped by, a light box it can push,
# a crate out of its reach (object discovery and the environments' tests).
BENCH_SCENE = {
    "schema": "scpcore-scene/1",
    "name": "workbench",
    "rooms": [{"name": "lab", "min": [-2, -2], "max": [4, 2]}],
    "elements": [
        {"name": "floor", "category": "floor", "pos": [1, 0, 0], "colour": [0.55, 0.5, 0.45],
         "parts": [{"shape": "box", "size": [6, 4, 0.1], "offset": [0, 0, -0.05]}]},
        {"name": "block", "category": "furniture", "pos": [0.55, -0.4, 0], "colour": [0.6, 0.3, 0.2],
         "parts": [{"shape": "box", "size": [0.2, 0.2, 0.4], "offset": [0, 0, 0.2]}]},
        {"name": "box", "category": "object", "mass": 0.3, "pos": [0.55, 0.4, 0.15], "colour": [0.2, 0.4, 0.8],
         "parts": [{"shape": "box", "size": [0.14, 0.14, 0.3]}]},
        {"name": "far_crate", "category": "object", "mass": 2.0, "pos": [2.6, 0.3, 0.15], "colour": [0.3, 0.7, 0.3],
         "parts": [{"shape": "box", "size": [0.3, 0.3, 0.3]}]},
    ],
}
