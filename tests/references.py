"""The committed reference runs (results/reference/, made by scripts/make_references.py) that the statistical tests
read instead of rerunning their studies."""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

REFERENCE_ROOT = Path(__file__).resolve().parent.parent / "results" / "reference"


def reference(name: str) -> Path:
    """A reference's folder; a missing one fails the test that needs it (it must be committed)."""
    directory = REFERENCE_ROOT / name
    assert (directory / "reference.json").is_file(), (
        f"reference '{name}' is not in {REFERENCE_ROOT}: python scripts/make_references.py --only {name}")
    return directory


def references(kind: str) -> list[str]:
    """The names of the committed references of one kind ("scp" or "objects")."""
    return sorted(path.parent.name for path in REFERENCE_ROOT.glob("*/reference.json")
                  if json.loads(path.read_text())["kind"] == kind)


@lru_cache(maxsize=None)
def recomputed(name: str):
    """An SCP reference's analysis recomputed from its records with the current code (scpcore.sc.replay.recompute),
    once per session for the tests that read it."""
    from scpcore.sc.replay import recompute

    return recompute(reference(name))
