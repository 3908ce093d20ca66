"""Colours and diffuse textures from mesh files (OBJ with MTL, COLLADA, glTF with an embedded image) and from
scene parts, rendered deterministically; a fixed camera looks at one panel 1.5 m ahead."""

from __future__ import annotations

import base64
import io
import json
from pathlib import Path

import numpy as np
import pytest
import scpcore
from PIL import Image
from robot_files import INERTIA

# A post welded to the world with its camera link 1 m up, looking along +x.
CAMERA_POST = f"""<robot name="camera_post">
  <link name="world"/>
  <joint name="mount" type="fixed"><parent link="world"/><child link="post"/></joint>
  <link name="post"><inertial><mass value="5"/>{INERTIA}</inertial>
    <visual><origin xyz="-0.3 0 0.5"/><geometry><box size="0.05 0.05 1.0"/></geometry></visual></link>
  <joint name="pan" type="revolute"><parent link="post"/><child link="eyes"/><origin xyz="0 0 1.0"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="5" velocity="1"/></joint>
  <link name="eyes"><inertial><mass value="0.2"/>{INERTIA}</inertial></link>
</robot>
"""
RED, BLUE, GREEN = (220, 30, 30), (30, 40, 220), (30, 200, 40)
HALVES = np.concatenate([np.full((8, 8, 3), RED, np.uint8), np.full((8, 8, 3), BLUE, np.uint8)], axis=1)


def scene_with(tmp_path: Path, part: dict, **element: object) -> Path:
    """A floor and one panel 1.5 m ahead of the camera (a furniture element with the given part)."""
    scene = {"schema": "scpcore-scene/1", "name": "panel", "rooms": [{"name": "r", "min": [-3, -3], "max": [3, 3]}],
             "elements": [{"name": "floor", "category": "floor", "pos": [0, 0, -0.05],
                           "parts": [{"shape": "box", "size": [6, 6, 0.1]}]},
                          {"name": "panel", "category": "furniture", "pos": [1.5, 0, 1.0], "parts": [part],
                           **element}]}
    path = tmp_path / "panel.json"
    path.write_text(json.dumps(scene))
    return path


def view(tmp_path: Path, scene: Path) -> np.ndarray:
    urdf = tmp_path / "camera_post.urdf"
    urdf.write_text(CAMERA_POST)
    model = scpcore.Model(urdf, scene)
    world = scpcore.World(model)
    world.reset()
    with scpcore.Renderer(model) as renderer:
        first = renderer.render(world)
        assert renderer.render(world).tobytes() == first.tobytes()  # rendered alike every time
    return first


def hue(pixel: np.ndarray) -> str:
    return ("red", "green", "blue")[int(np.argmax(pixel))]


def write_png(path: Path, pixels: np.ndarray) -> Path:
    Image.fromarray(pixels).save(path)
    return path


def square_obj(path: Path, material: str | None, uvs: bool) -> Path:
    """A 1 m square facing -x (towards the camera), centred on its origin, optionally with a material."""
    lines = [f"mtllib {path.stem}.mtl"] if material else []
    lines += ["v 0 -0.5 -0.5", "v 0 0.5 -0.5", "v 0 0.5 0.5", "v 0 -0.5 0.5"]
    if uvs:
        lines += ["vt 1 0", "vt 0 0", "vt 0 1", "vt 1 1"]
    if material:
        lines.append(f"usemtl {material}")
    lines += ["f 1/1 4/4 3/3 2/2", "f 1/1 3/3 2/2"][:1] if uvs else ["f 1 4 3 2"]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_a_scene_part_shows_its_texture_one_image_per_texture_size(tmp_path: Path) -> None:
    write_png(tmp_path / "halves.png", HALVES)
    # A 0.1 m thick panel, 1 m wide in y, centred: with texture_size 1 the face spans one image from its middle
    # (coordinates -0.5 to 0.5, repeating), so one side is the image's red half and the other its blue one.
    image = view(tmp_path, scene_with(tmp_path, {"shape": "box", "size": [0.1, 1.0, 1.0], "colour": [1, 1, 1],
                                                 "texture": "halves.png", "texture_size": 1.0}))
    left, right = image[64, 52], image[64, 76]
    assert {hue(left), hue(right)} == {"red", "blue"}
    flat = view(tmp_path, scene_with(tmp_path, {"shape": "box", "size": [0.1, 1.0, 1.0], "colour": [1, 1, 1]}))
    assert hue(flat[64, 52]) == hue(flat[64, 76])  # the checker alone: grey on both sides


def test_an_element_texture_is_every_parts_unless_a_part_has_its_own(tmp_path: Path) -> None:
    write_png(tmp_path / "green.png", np.full((4, 4, 3), GREEN, np.uint8))
    image = view(tmp_path, scene_with(tmp_path, {"shape": "box", "size": [0.1, 1.0, 1.0], "colour": [1, 1, 1]},
                                      texture="green.png"))
    assert hue(image[64, 64]) == "green"


def test_an_obj_material_colour_shows_over_the_scene_colour(tmp_path: Path) -> None:
    (tmp_path / "square.mtl").write_text("newmtl leaf\nKd 0.1 0.8 0.2\n")
    square_obj(tmp_path / "square.obj", "leaf", uvs=False)
    image = view(tmp_path, scene_with(tmp_path, {"shape": "mesh", "file": "square.obj", "colour": [0.9, 0.1, 0.1]}))
    assert hue(image[64, 64]) == "green"
    square_obj(tmp_path / "plain.obj", None, uvs=False)  # no material: the scene's colour
    image = view(tmp_path, scene_with(tmp_path, {"shape": "mesh", "file": "plain.obj", "colour": [0.9, 0.1, 0.1]}))
    assert hue(image[64, 64]) == "red"


def test_an_obj_texture_from_its_mtl_is_drawn_by_its_texture_coordinates(tmp_path: Path) -> None:
    write_png(tmp_path / "halves.png", HALVES)
    (tmp_path / "square.mtl").write_text("newmtl printed\nKd 1 1 1\nmap_Kd halves.png\n")
    obj = square_obj(tmp_path / "square.obj", "printed", uvs=True)
    obj.write_text(obj.read_text().replace("f 1/1 4/4 3/3 2/2\n", "f 1/1 4/4 3/3\nf 1/1 3/3 2/2\n"))
    image = view(tmp_path, scene_with(tmp_path, {"shape": "mesh", "file": "square.obj"}))
    assert {hue(image[64, 52]), hue(image[64, 76])} == {"red", "blue"}


def test_a_gltf_texture_embedded_in_the_file_is_drawn(tmp_path: Path) -> None:
    png = io.BytesIO()
    Image.fromarray(np.full((4, 4, 3), BLUE, np.uint8)).save(png, format="PNG")
    positions = np.array([[0, -0.5, -0.5], [0, 0.5, -0.5], [0, 0.5, 0.5], [0, -0.5, 0.5]], np.float32)
    uvs = np.array([[1, 1], [0, 1], [0, 0], [1, 0]], np.float32)
    indices = np.array([0, 3, 2, 0, 2, 1], np.uint16)
    blob = positions.tobytes() + uvs.tobytes() + indices.tobytes()
    gltf = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
        "textures": [{"source": 0}],
        "images": [{"uri": "data:image/png;base64," + base64.b64encode(png.getvalue()).decode()}],
        "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64,"
                     + base64.b64encode(blob).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                        {"buffer": 0, "byteOffset": 80, "byteLength": 12}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                       "min": [0, -0.5, -0.5], "max": [0, 0.5, 0.5]},
                      {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                      {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}]}
    (tmp_path / "square.gltf").write_text(json.dumps(gltf))
    image = view(tmp_path, scene_with(tmp_path, {"shape": "mesh", "file": "square.gltf", "colour": [0.9, 0.1, 0.1]}))
    assert hue(image[64, 64]) == "blue"


def test_a_collada_material_colour_shows(tmp_path: Path) -> None:
    dae = (Path(__file__).parent / "data" / "square.dae").read_text()
    (tmp_path / "square.dae").write_text(dae)
    image = view(tmp_path, scene_with(tmp_path, {"shape": "mesh", "file": "square.dae", "colour": [0.9, 0.1, 0.1]}))
    assert hue(image[64, 64]) == "green"


def test_a_urdf_material_texture_is_drawn_on_its_visual(tmp_path: Path) -> None:
    write_png(tmp_path / "blue.png", np.full((4, 4, 3), BLUE, np.uint8))
    urdf = CAMERA_POST.replace("</robot>", """  <joint name="board_mount" type="fixed"><parent link="post"/><child link="board"/>
    <origin xyz="1.5 0 1.0"/></joint>
  <link name="board"><visual><geometry><box size="0.1 1 1"/></geometry>
    <material name="printed"><color rgba="1 1 1 1"/><texture filename="blue.png"/></material></visual></link>
</robot>""")
    (tmp_path / "board.urdf").write_text(urdf)
    model = scpcore.Model(tmp_path / "board.urdf", None)
    world = scpcore.World(model)
    world.reset()
    with scpcore.Renderer(model) as renderer:
        assert hue(renderer.render(world)[64, 64]) == "blue"


def test_a_missing_or_broken_texture_is_named_with_its_field(tmp_path: Path) -> None:
    with pytest.raises(scpcore.ParseError, match=r"elements\[1\].parts\[0\].texture.*nowhere.png"):
        scpcore.Model("fetch", scene_with(tmp_path, {"shape": "box", "size": [1, 1, 1], "texture": "nowhere.png"}))
    (tmp_path / "broken.png").write_bytes(b"not an image")
    with pytest.raises(scpcore.ParseError, match="not an image stb_image reads"):
        scpcore.Model("fetch", scene_with(tmp_path, {"shape": "box", "size": [1, 1, 1], "texture": "broken.png"}))
    with pytest.raises(scpcore.ParseError, match="texture_size.*positive"):
        scpcore.Model("fetch", scene_with(tmp_path, {"shape": "box", "size": [1, 1, 1], "texture_size": 0}))


def test_the_textured_apartment_is_the_apartment_with_a_texture_on_every_element() -> None:
    flat, textured = scpcore.Model("fetch", "apartment"), scpcore.Model("fetch", "apartment_textured")
    assert textured.body_names == flat.body_names and textured.body_categories == flat.body_categories
    assert textured.body_masses == flat.body_masses
    scene = json.loads(textured.scene_path.read_text())
    assert all("texture" in element for element in scene["elements"])
    views = []
    for model in (flat, textured):
        world = scpcore.World(model)
        world.sample_start(4)
        with scpcore.Renderer(model) as renderer:
            views.append(renderer.render(world, body_ids=True))
    (flat_rgb, flat_ids), (textured_rgb, textured_ids) = views
    assert flat_ids.tobytes() == textured_ids.tobytes()  # the same start, the same bodies in view
    assert flat_rgb.tobytes() != textured_rgb.tobytes()
