"""Rendering through the Python front: both GL backends, body ids, reproducible bytes, backend choice."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
import scpcore


@pytest.mark.parametrize("backend", ["egl", "osmesa"])
def test_each_backend_renders_a_non_blank_view_of_the_apartment(apartment: scpcore.Model, backend: str) -> None:
    world = scpcore.World(apartment)
    world.sample_start(5)
    with scpcore.Renderer(apartment, backend=backend) as renderer:
        assert renderer.backend == backend
        assert renderer.gl_renderer not in ("", "?")  # GL_RENDERER was read from the context
        rgb, ids = renderer.render(world, body_ids=True)
    assert rgb.shape == (128, 128, 3) and rgb.dtype == np.uint8
    assert len(np.unique(rgb.reshape(-1, 3), axis=0)) > 50
    assert len(np.unique(ids)) >= 3
    assert apartment.body_id("floor") in ids


@pytest.mark.parametrize("backend", ["egl", "osmesa"])
def test_the_same_state_gives_the_same_image_bytes(apartment: scpcore.Model, backend: str) -> None:
    world = scpcore.World(apartment)
    start = world.sample_start(6)
    renderer = scpcore.Renderer(apartment, backend=backend)
    first = renderer.render(world).tobytes()
    world.step(np.full(10, 0.8))
    assert renderer.render(world).tobytes() != first
    world.set_state(start)
    assert renderer.render(world).tobytes() == first
    assert scpcore.Renderer(apartment, backend=backend).render(world).tobytes() == first


def test_body_ids_name_the_robot_links_and_the_object_in_view(table_model: scpcore.Model) -> None:
    world = scpcore.World(table_model)
    rgb, ids = scpcore.Renderer(table_model).render(world, body_ids=True)
    seen = {table_model.body_names[i] for i in np.unique(ids) if i}
    assert {"table", "box", "gripper_link", "wrist_flex_link", "floor"} <= seen
    assert "head_tilt_link" not in seen
    box_pixels = ids == table_model.body_id("box")
    red = rgb[box_pixels].astype(int)
    assert (red[:, 0] > red[:, 1] + 40).mean() > 0.9  # the box is red where the ids say it is


def test_render_fills_caller_buffers_in_place(apartment: scpcore.Model) -> None:
    world = scpcore.World(apartment)
    world.sample_start(2)
    renderer = scpcore.Renderer(apartment, width=64, height=48)
    out = np.zeros((48, 64, 3), np.uint8)
    ids = np.zeros((48, 64), np.int32)
    rgb, returned_ids = renderer.render(world, out=out, body_ids=ids)
    assert rgb is out and returned_ids is ids and out.any() and ids.any()


def run_with_gl(value: str) -> subprocess.CompletedProcess[str]:
    code = "import scpcore; print(scpcore.Renderer(scpcore.Model('fetch', None)).backend)"
    return subprocess.run([sys.executable, "-c", code], env={**os.environ, "SCP_GL": value},
                          capture_output=True, text=True, timeout=120)


def test_the_scp_gl_variable_picks_the_backend() -> None:
    assert run_with_gl("osmesa").stdout.strip() == "osmesa"
    assert run_with_gl("egl").stdout.strip() == "egl"
    bad = run_with_gl("vulkan")
    assert bad.returncode != 0 and "SCP_GL='vulkan'" in bad.stderr
