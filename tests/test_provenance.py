"""Results name the commit they were made from: the software versions every run records carry the git commit of
scpcore's code and whether the checkout differed from it."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

from scpcore.runs.files import software_versions, source_provenance

REPOSITORY = Path(__file__).resolve().parent.parent


def test_the_software_versions_name_the_commit_the_package_was_built_or_run_from() -> None:
    head = subprocess.run(["git", "-C", str(REPOSITORY), "rev-parse", "HEAD"], capture_output=True, text=True)
    if head.returncode != 0:
        pytest.skip("the tests do not lie in a git checkout")
    provenance = source_provenance()
    versions = software_versions()
    assert re.fullmatch(r"[0-9a-f]{40}", versions["scpcore_commit"]), versions
    assert versions["scpcore_tree"] in ("clean", "modified")
    # The package under test is this checkout's: run from it (git) or built from it (the wheel's record). A wheel
    # built before the last commit names its own commit, which must then be an ancestor of this one.
    if provenance["from"] == "git":
        assert versions["scpcore_commit"] == head.stdout.strip()
    else:
        assert provenance["from"] == "build"
        ancestor = subprocess.run(["git", "-C", str(REPOSITORY), "merge-base", "--is-ancestor",
                                   versions["scpcore_commit"], "HEAD"])
        assert ancestor.returncode == 0, f"{versions['scpcore_commit']} is not in this checkout's history"
