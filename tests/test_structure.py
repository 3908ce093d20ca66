"""The package's structure: every module imports on its own, in an interpreter that holds no scpcore module
(third-party packages preloaded), and no module imports another that imports it back (function-local and type-checking
imports count too: they hide a cycle, they do not remove it). Importing a name from a package's own __init__ (its
version, its re-exports) is not an edge."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import scpcore

PACKAGE = Path(scpcore.__file__).resolve().parent


def modules() -> dict[str, Path]:
    """Every module of the package: the .py files in folders that are packages (the installed benchmarks/ folder
    holds scripts, not a package)."""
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
