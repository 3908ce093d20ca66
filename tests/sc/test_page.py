"""A run's index.html: its tables, figures and replayed example SC-experiments, checked in a real browser
(Debian's headless Chromium; elsewhere the browser test skips, saying so)."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from scpcore.sc.run import RunParameters, ScpRun

PARAMETERS = dict(features="pixel", trials=6, length=4, dofs=["r_wheel_joint", "torso_lift_joint", "wrist_flex_joint"],
                  seed=3, control="none")


@pytest.fixture(scope="module")
def run_directory(tmp_path_factory: pytest.TempPathFactory) -> Path:
    directory = tmp_path_factory.mktemp("page") / "run"
    ScpRun(directory, RunParameters.of(**PARAMETERS), progress=False).run()
    return directory


def test_the_page_shows_the_table_the_figures_and_replayed_examples(run_directory: Path) -> None:
    text = (run_directory / "index.html").read_text()
    summary = json.loads((run_directory / "scp.json").read_text())
    for dof in summary["dofs"]:
        assert f"<td>{dof['name']}</td><td>{dof['scp']:.3f}</td>" in text
    sources = re.findall(r'<img src="([^"]+)"', text)
    assert {"scp.png", "sweep.png"} <= set(sources)
    assert all((run_directory / source).is_file() for source in sources)
    examples = [s for s in sources if s.startswith("examples/")]
    # The wheel never commutes in these trials and the torso always does: one example each; the wrist both.
    commuting = {d["name"]: d["commuting"] for d in summary["dofs"]}
    expected = sum((c > 0) + (c < 6) for c in commuting.values())
    assert len(examples) == expected >= 3
    # Each replay reproduces its logged experiment exactly: the captions say so.
    assert len(re.findall(r"<figcaption>[^<]*\(replay exact\)", text)) == len(examples)
    strip = np.asarray(Image.open(run_directory / examples[0]))
    assert strip.shape == (256, 2 * (3 * 128 + 8), 3)


def test_the_page_loads_every_image_in_headless_chromium(run_directory: Path) -> None:
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        pytest.skip("no chromium on this machine (CI installs Debian's): the page was not checked in a browser")
    dom = subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu", "--dump-dom",
                          "--virtual-time-budget=10000", (run_directory / "index.html").as_uri()],
                         capture_output=True, text=True, timeout=120).stdout
    loaded = re.search(r'data-images-loaded="(\d+)/(\d+)"', dom)
    assert loaded is not None, "the page's image count did not run"
    assert int(loaded.group(1)) == int(loaded.group(2)) >= 5
