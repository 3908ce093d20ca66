"""The files every resumable run keeps: atomic JSON writes, an append-only log of finished trials that survives a
kill, the software versions and the progress bar."""

from __future__ import annotations

import functools
import json
import os
import platform
import subprocess
import sys
from pathlib import Path
from typing import Any, Iterable

import numpy as np
from tqdm import tqdm

from .. import __version__
from ..errors import ScpIOError


def progress_bar(total: int, done: int) -> tqdm:
    """Trials done, rate and time left on stderr; a line every 10 s when stderr is a log, not a terminal."""
    terminal = sys.stderr.isatty()
    return tqdm(total=total, initial=done, unit="trials", file=sys.stderr, dynamic_ncols=terminal,
                mininterval=0.5 if terminal else 10.0)


def stored_settings(parameters: dict[str, Any]) -> dict[str, Any]:
    """A run's stored parameters with its model's options among the run's own, by name: runs from 0.21 on nest
    them under "model" (a ModelSpec), earlier runs kept them flat."""
    return {**{key: value for key, value in parameters.items() if key != "model"}, **(parameters.get("model") or {})}


def write_json(path: Path, data: Any) -> None:
    """Written whole or not at all (a temporary file renamed over the old one)."""
    temporary = path.with_suffix(path.suffix + ".tmp")
    temporary.write_text(json.dumps(data, indent=1))
    os.replace(temporary, path)


def prepare_directory(directory: Path) -> None:
    try:
        directory.mkdir(parents=True, exist_ok=True)
        probe = directory / ".write_test"
        probe.write_text("")
        probe.unlink()
    except OSError as error:
        raise ScpIOError(f"cannot write to output directory '{directory}': {error.strerror or error}") from None


def read_trial_log(path: Path) -> dict[int, dict[str, Any]]:
    """Finished trials of a JSON-lines log (one object with a "trial" number per line); a line cut short by a kill
    is dropped and the file trimmed to the last whole line."""
    finished: dict[int, dict[str, Any]] = {}
    if not path.exists():
        return finished
    raw = path.read_bytes()
    keep = raw.rfind(b"\n") + 1
    if keep != len(raw):
        with open(path, "r+b") as handle:
            handle.truncate(keep)
    for number, line in enumerate(raw[:keep].splitlines(), 1):
        try:
            data = json.loads(line)
            finished[int(data["trial"])] = data
        except (ValueError, KeyError, TypeError) as error:
            raise ScpIOError(f"{path}:{number}: unreadable trial record ({error})") from None
    return finished


class TrialLog:
    """The append side of a run's trial log: each trial on disk, once, before record() returns. A second result
    for a trial already recorded (a unit rerun after its cluster actor was presumed lost) is dropped."""

    def __init__(self, path: Path, recorded: Iterable[int]) -> None:
        self.recorded = set(recorded)
        self._file = open(path, "a")

    def record(self, data: dict[str, Any]) -> bool:
        """Appends data (with its "trial" number) and fsyncs; False, writing nothing, when that trial is in."""
        trial = int(data["trial"])
        if trial in self.recorded:
            return False
        self._file.write(json.dumps(data) + "\n")
        self._file.flush()
        os.fsync(self._file.fileno())
        self.recorded.add(trial)
        return True

    def close(self) -> None:
        self._file.close()

    def __enter__(self) -> "TrialLog":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


# The instruction-set extensions that change which kernels numpy and torch pick (and so the last bits of a
# VGG16 distance): machines of one class differ in them.
_CPU_FLAGS = ("avx2", "avx512f", "avx512_bf16", "avx512_fp16", "amx_tile", "amx_bf16")


def cpu_description() -> str:
    """The CPU's model name and which of _CPU_FLAGS it has, e.g. "Intel(R) Xeon(R) ... (avx2 avx512f)"."""
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return platform.processor() or platform.machine()
    first_processor = text.split("\n\n", 1)[0]
    fields = {key.strip(): value.strip() for key, _, value in
              (line.partition(":") for line in first_processor.splitlines())}
    name = fields.get("model name") or platform.machine()
    flags = set(fields.get("flags", "").split())
    return f"{name} ({' '.join(f for f in _CPU_FLAGS if f in flags) or 'none of ' + ' '.join(_CPU_FLAGS)})"


# Written next to the package by the build (CMakeLists.txt) from the git checkout the wheel was built from.
BUILD_PROVENANCE = "provenance.json"


@functools.lru_cache(maxsize=None)
def source_provenance() -> dict[str, str]:
    """The git commit scpcore's code came from and whether the checkout had uncommitted changes to tracked files
    ("clean", "modified"): read from git where the package runs from a checkout (PYTHONPATH=python), else from
    the provenance the build recorded; "unknown" where neither says."""
    package = Path(__file__).resolve().parent.parent

    def git(*arguments: str) -> str | None:
        try:
            done = subprocess.run(["git", "-C", str(package), *arguments], capture_output=True, text=True,
                                  timeout=10)
        except (OSError, subprocess.SubprocessError):
            return None
        return done.stdout.strip() if done.returncode == 0 else None

    inside = git("rev-parse", "--show-prefix")
    # A checkout's own python/scpcore (not a virtual environment's copy inside some other repository).
    if inside is not None and inside.rstrip("/").endswith("python/scpcore"):
        commit = git("rev-parse", "HEAD")
        changes = git("status", "--porcelain", "--untracked-files=no")
        if commit and changes is not None:
            return {"commit": commit, "tree": "modified" if changes else "clean", "from": "git"}
    try:
        recorded = json.loads((package / BUILD_PROVENANCE).read_text())
        return {"commit": str(recorded["commit"]), "tree": str(recorded["tree"]), "from": "build"}
    except (OSError, ValueError, KeyError, TypeError):
        return {"commit": "unknown", "tree": "unknown", "from": "none"}


def software_versions(extra: dict[str, str] | None = None) -> dict[str, str]:
    provenance = source_provenance()
    versions = {"scpcore": __version__, "scpcore_commit": provenance["commit"], "scpcore_tree": provenance["tree"],
                "numpy": np.__version__, "python": platform.python_version(),
                "platform": platform.platform(), "cpu": cpu_description()}
    try:
        import torch

        versions["torch"] = torch.__version__
        versions["torch_cpu_capability"] = torch.backends.cpu.get_cpu_capability()
    except ImportError:
        pass
    versions.update(extra or {})
    return versions
