"""The package's structure: every module imports on its own, in an interpreter that holds no scpcore module
(third-party packages preloaded); each floor (a subpackage, or a top-level module) imports only the floors FLOORS
lets it; and no module imports another that imports it back (function-local and type-checking imports count too:
they hide a cycle, they do not remove it). Importing a name from a package's own __init__ (its version, its
re-exports) is not an edge."""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

import scpcore

PACKAGE = Path(scpcore.__file__).resolve().parent


def modules() -> dict[str, Path]:
    """Every module of the package: the .py files in folders that are packages."""
    found = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        folders = path.relative_to(PACKAGE).parent.parts
        if not all((PACKAGE.joinpath(*folders[:depth + 1]) / "__init__.py").is_file() for depth in range(len(folders))):
            continue
        parts = ("scpcore",) + path.relative_to(PACKAGE).with_suffix("").parts
        found[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return found


def imports_of(name: str, path: Path, known: dict[str, Path]) -> set[str]:
    """The scpcore modules (not packages) a module imports anywhere in its text."""
    is_package = path.name == "__init__.py"
    here = name.split(".") if is_package else name.split(".")[:-1]
    targets: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = here[:len(here) - node.level + 1] if node.level else []
            module = ".".join(base + ([node.module] if node.module else [])) if node.level else (node.module or "")
            for alias in node.names:
                candidate = f"{module}.{alias.name}"
                targets.add(candidate if candidate in known else module)
        elif isinstance(node, ast.Import):
            targets.update(alias.name for alias in node.names)
    packages = {n for n, p in known.items() if p.name == "__init__.py"}
    return {t for t in targets if t in known and t not in packages and t != name}


# Which floor may import which: a floor is a subpackage of scpcore or one of its top-level modules ("scpcore" is the
# package's __init__, its re-exports). Listed from the bottom up; each may import only floors listed before it.
FLOORS: dict[str, set[str]] = {
    "errors": set(),
    "stats": {"errors"},                      # the studies' statistics: numpy and SciPy only
    "engine": {"errors"},                     # the C library's binding and its Python face
    "scpcore": {"errors", "engine"},
    "distances": {"errors", "engine"},        # image distances by name
    "runs": {"errors"},                       # resumable runs, files, pages: no kind of run
    "cluster": {"errors"},                    # Ray: computes units through the job class a run names
    "envs": {"errors", "engine"},             # RL environments on the engine's vector env
    "sc": {"errors", "stats", "engine", "distances", "runs"},
    "objects": {"errors", "stats", "engine", "distances", "runs", "sc"},
    "rl": {"errors", "stats", "engine", "envs", "runs", "sc"},
    "bench": {"errors", "stats", "engine", "distances", "runs", "sc"},  # scp-bench bench and its peers (runs: the
    # software block its results record)
    "cli": {"errors", "stats", "engine", "scpcore", "distances", "runs", "cluster", "envs", "sc", "objects", "rl",
            "bench"},
}


def floor_of(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "scpcore"


def floor_violations(graph: dict[str, set[str]]) -> list[str]:
    """Each import from one floor into another that FLOORS does not allow, as 'module -> module'."""
    return [f"{name} -> {target}" for name, targets in sorted(graph.items()) for target in sorted(targets)
            if floor_of(target) != floor_of(name) and floor_of(target) not in FLOORS[floor_of(name)]]


def test_the_floor_table_is_an_order_from_the_bottom_up() -> None:
    seen: set[str] = set()
    for floor, allowed in FLOORS.items():
        assert allowed <= seen, f"{floor} may import {sorted(allowed - seen)}, which come after it"
        seen.add(floor)


def test_each_floor_imports_only_the_floors_below_it_that_the_table_allows() -> None:
    known = modules()
    assert {floor_of(name) for name in known} == set(FLOORS), "a floor missing from FLOORS, or listed but gone"
    graph = {name: imports_of(name, path, known) for name, path in known.items()}
    assert not floor_violations(graph), "imports against FLOORS: " + "; ".join(floor_violations(graph))
    # The check sees a planted import against the table (engine reaching up into rl).
    planted = {**graph, "scpcore.engine.model": graph["scpcore.engine.model"] | {"scpcore.rl.parameters"}}
    assert floor_violations(planted) == ["scpcore.engine.model -> scpcore.rl.parameters"]


def test_no_module_imports_one_that_imports_it_back() -> None:
    known = modules()
    graph = {name: imports_of(name, path, known) for name, path in known.items()}
    state: dict[str, str] = {}
    cycles: list[list[str]] = []

    def visit(node: str, trail: list[str]) -> None:
        state[node] = "open"
        for target in sorted(graph[node]):
            if state.get(target) == "open":
                cycles.append(trail[trail.index(target):] + [target] if target in trail else [node, target])
            elif target not in state:
                visit(target, trail + [target])
        state[node] = "done"

    for name in sorted(graph):
        if name not in state:
            visit(name, [name])
    assert not cycles, "import cycles: " + "; ".join(" -> ".join(c) for c in cycles)
    assert len(graph) > 40  # the walk saw the whole package


# Each module is imported in a child forked from an interpreter that has imported the third-party packages the
# package uses and nothing of scpcore: what "on its own" asks (no module relies on another of scpcore having been
# imported first) without paying torch's import once per module.
_IMPORT_EACH = """
import importlib, os, sys
for package in ("numpy", "cffi", "torch", "scipy.stats", "matplotlib.pyplot", "PIL.Image", "tqdm", "gymnasium",
                "stable_baselines3", "sb3_contrib", "ray"):
    try:
        importlib.import_module(package)
    except ImportError:
        pass
assert not any(m == "scpcore" or m.startswith("scpcore.") for m in sys.modules)
running = {}


def reap():
    pid, status = os.wait()
    name = running.pop(pid)
    if status != 0:
        print(f"{name}: exit status {status}", flush=True)


for name in sys.argv[1:]:
    if len(running) >= (os.cpu_count() or 1):
        reap()
    pid = os.fork()
    if pid == 0:
        try:
            importlib.import_module(name)
        except BaseException as error:
            print(f"{name}: {type(error).__name__}: {error}", flush=True)
            os._exit(1)
        os._exit(0)
    running[pid] = name
while running:
    reap()
"""


def test_every_module_imports_on_its_own() -> None:
    names = sorted(modules())
    result = subprocess.run([sys.executable, "-c", _IMPORT_EACH, *names], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert not result.stdout.strip(), result.stdout
    assert len(names) > 40


# The C++ layers, from the bottom up, and the layers each may include (CMakeLists.txt links them in this order);
# only render may include GL, EGL or OSMesa headers.
CPP_SOURCES = Path(__file__).resolve().parent.parent / "cpp" / "src"
CPP_LAYERS: dict[str, set[str]] = {
    "common": set(),
    "model": {"common"},
    "physics": {"common", "model"},
    "render": {"common", "model", "physics"},
    "batch": {"common", "model", "physics", "render"},
    "envs": {"common", "model", "physics", "batch"},
    "capi": {"common", "model", "physics", "render", "batch", "envs"},
}
GL_HEADER = re.compile(r'#include\s*<(GL|EGL|KHR)/')
LAYER_INCLUDE = re.compile(r'#include\s*"([a-z_]+)/')


def cpp_include_violations(sources: Path) -> list[str]:
    """Each #include of a layer CPP_LAYERS does not allow, or of a GL header outside render, as 'file: include'."""
    found = []
    for path in sorted(sources.rglob("*")):
        if path.suffix not in (".h", ".cpp"):
            continue
        layer = path.relative_to(sources).parts[0]
        for line in path.read_text().splitlines():
            included = LAYER_INCLUDE.match(line.strip())
            if included and included.group(1) in CPP_LAYERS and included.group(1) != layer and \
                    included.group(1) not in CPP_LAYERS[layer]:
                found.append(f"{path.relative_to(sources)}: {line.strip()}")
            if GL_HEADER.match(line.strip()) and layer != "render":
                found.append(f"{path.relative_to(sources)}: {line.strip()}")
    return found


def test_each_cpp_layer_includes_only_the_layers_below_it_and_only_render_includes_gl(tmp_path: Path) -> None:
    if not CPP_SOURCES.is_dir():
        pytest.skip("the tests do not lie beside the C++ sources")
    assert {p.name for p in CPP_SOURCES.iterdir() if p.is_dir()} == set(CPP_LAYERS)
    seen: set[str] = set()
    for layer, allowed in CPP_LAYERS.items():
        assert allowed <= seen, f"{layer} may include {sorted(allowed - seen)}, which come after it"
        seen.add(layer)
    assert not cpp_include_violations(CPP_SOURCES), "\n".join(cpp_include_violations(CPP_SOURCES))
    # The check sees a planted include of GL in physics and of envs in model.
    (tmp_path / "physics").mkdir()
    (tmp_path / "physics" / "world.cpp").write_text('#include <GL/glcorearb.h>\n#include "physics/world.h"\n')
    (tmp_path / "model").mkdir()
    (tmp_path / "model" / "model.h").write_text('#include "envs/task.h"\n')
    assert cpp_include_violations(tmp_path) == ['model/model.h: #include "envs/task.h"',
                                                "physics/world.cpp: #include <GL/glcorearb.h>"]
