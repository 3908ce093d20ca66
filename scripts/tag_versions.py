"""Tags each version bump: for every commit that changed `version = ...` in pyproject.toml, an annotated tag
v<version> on that commit, so that a result naming a version can be found in the history (results also record
their exact commit: scpcore.runs.files.source_provenance). Existing tags are left alone; a tag that points
elsewhere than its bump is reported, not moved.

    python scripts/tag_versions.py [--check]

--check tags nothing and exits 1 when a bump has no tag."""

from __future__ import annotations

import argparse
import re
import subprocess
import sys

VERSION = re.compile(r'^version = "([^"]+)"', re.MULTILINE)


def git(*arguments: str) -> str:
    return subprocess.run(["git", *arguments], check=True, capture_output=True, text=True).stdout


def version_bumps() -> list[tuple[str, str]]:
    """(version, commit) for each commit that set a new version, oldest first."""
    commits = git("log", "--reverse", "--format=%H", "-G", r"^version = ", "--", "pyproject.toml").split()
    bumps: list[tuple[str, str]] = []
    for commit in commits:
        found = VERSION.search(git("show", f"{commit}:pyproject.toml"))
        if found and (not bumps or bumps[-1][0] != found.group(1)):
            bumps.append((found.group(1), commit))
    return bumps


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="tag nothing; exit 1 if a bump has no tag")
    args = parser.parse_args()
    # Each tag's commit: an annotated tag's target (%(*objectname)), a lightweight tag's own object.
    commits_of = {}
    listing = git("for-each-ref", "refs/tags", "--format=%(refname:short) %(objectname) %(*objectname)")
    for line in listing.splitlines():
        name, own, *target = line.split()
        commits_of[name] = target[0] if target else own
    missing = 0
    for version, commit in version_bumps():
        name = f"v{version}"
        if name in commits_of:
            if commits_of[name] != commit:
                print(f"{name}: tagged on {commits_of[name][:10]}, the bump is {commit[:10]} (left as it is)")
            continue
        missing += 1
        if args.check:
            print(f"{name}: no tag (bump {commit[:10]})")
        else:
            git("tag", "-a", name, commit, "-m", f"scpcore {version}: the commit that set the version")
            print(f"{name}: tagged {commit[:10]}")
    return 1 if args.check and missing else 0


if __name__ == "__main__":
    sys.exit(main())
