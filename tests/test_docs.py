"""What README and docs name exists: every repository path they mention (in backticks or as a link) and every
`scpcore.…` Python name. A page that names a file after it moved, or a function after it was renamed, fails here."""

from __future__ import annotations

import importlib
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
# The reference pages and the studies' pages; a pre-registration (protocol*.md) is kept as it was committed, so it
# may name a path of its day.
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")),
         *sorted(p for p in (ROOT / "studies").glob("*/*.md") if not p.name.startswith("protocol"))]
TOP_FOLDERS = ("cpp/", "python/", "assets/", "scripts/", "studies/", "benchmarks/", "docs/", "tests/", "results/",
               ".ci/")
BACKTICKED = re.compile(r"`([^`\s]+)`")
LINK = re.compile(r"\]\(([^)\s#]+)(?:#[^)]*)?\)")
PYTHON_NAME = re.compile(r"^scpcore(\.[A-Za-z_][A-Za-z0-9_]*)+$(?<!\.h)(?<!\.so)(?<!\.py)(?<!\.json)")
# Placeholders a page writes for a family of paths (PROFILE/study.md, ROBOT.grip.json, <robot>_<scene>, *.csv).
PLACEHOLDER = re.compile(r"[A-Z]{3,}|[<>*{}]|\.\.\.")


def page_paths(page: Path) -> list[tuple[str, Path]]:
    """(as written, resolved) for each repository path a page names: backticked from the repository root or the
    page's folder (a study's page names its own results/), links from the page's folder."""
    text = page.read_text()
    found = []
    for token in BACKTICKED.findall(text):
        token = token.rstrip(".,:;)")
        if token.startswith(TOP_FOLDERS) and not PLACEHOLDER.search(token):
            path = token.split(":")[0]
            found.append((token, page.parent / path if (page.parent / path).exists() else ROOT / path))
    for target in LINK.findall(text):
        if not re.match(r"^[a-z]+:", target) and not PLACEHOLDER.search(target):
            found.append((target, (page.parent / target).resolve()))
    return found


def test_every_path_the_pages_name_exists() -> None:
    missing = [f"{page.relative_to(ROOT)}: {written}" for page in PAGES for written, path in page_paths(page)
               if not path.exists()]
    assert not missing, "named but not there:\n" + "\n".join(missing)


def python_name_exists(name: str) -> bool:
    parts = name.split(".")
    for split in range(len(parts), 0, -1):
        try:
            target = importlib.import_module(".".join(parts[:split]))
        except ImportError:
            continue
        for attribute in parts[split:]:
            if not hasattr(target, attribute):
                return False
            target = getattr(target, attribute)
        return True
    return False


def test_every_scpcore_name_the_pages_mention_exists() -> None:
    pytest.importorskip("stable_baselines3")  # the names of scpcore.rl and scpcore.envs.sb3 import it
    missing = [f"{page.relative_to(ROOT)}: {token}" for page in PAGES for token in BACKTICKED.findall(page.read_text())
               if PYTHON_NAME.match(token.rstrip(".,:;()")) and not python_name_exists(token.rstrip(".,:;()"))]
    assert not missing, "named but not importable:\n" + "\n".join(missing)


def test_the_check_sees_a_path_and_a_name_that_are_not_there(tmp_path: Path) -> None:
    page = tmp_path / "page.md"
    page.write_text("See `scripts/no_such_script.py` and [this](nowhere.md); `scpcore.stats.no_such_test`.")
    assert [written for written, path in page_paths(page) if not path.exists()] == ["scripts/no_such_script.py",
                                                                                    "nowhere.md"]
    assert not python_name_exists("scpcore.stats.no_such_test") and python_name_exists("scpcore.stats.holm")


def test_each_study_page_is_what_its_study_json_and_results_give() -> None:
    shallow = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--is-shallow-repository"], capture_output=True,
                             text=True)
    if shallow.returncode != 0 or shallow.stdout.strip() != "false":
        pytest.skip("the pages name commits from the history, which this checkout does not have in full")
    done = subprocess.run([sys.executable, str(ROOT / "scripts" / "study_pages.py"), "--check"], capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stdout + done.stderr


def test_the_api_reference_is_what_the_header_and_the_docstrings_give() -> None:
    pytest.importorskip("gymnasium")  # scpcore.envs and scpcore.rl's names are on the page
    done = subprocess.run([sys.executable, str(ROOT / "scripts" / "api_reference.py"), "--check"], capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stdout + done.stderr


def test_the_api_reference_refuses_an_undocumented_declaration() -> None:
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import api_reference
    finally:
        sys.path.pop(0)
    header = (ROOT / "cpp" / "include" / "scpcore" / "scpcore.h").read_text()
    documented = header.replace("#endif /* SCPCORE_SCPCORE_H */", "/* Documented. */\nint32_t scp_new_call(void);\n"
                                "#endif /* SCPCORE_SCPCORE_H */")
    assert "scp_new_call" in [e.name for e in api_reference.entries(documented)[0]]
    undocumented = header.replace("#endif /* SCPCORE_SCPCORE_H */", "\nint32_t scp_new_call(void);\n"
                                  "#endif /* SCPCORE_SCPCORE_H */")
    with pytest.raises(api_reference.UndocumentedError, match="scp_new_call"):
        api_reference.entries(undocumented)


def test_a_result_without_provenance_is_caught_unless_its_study_lists_it(tmp_path: Path) -> None:
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import study_pages
    finally:
        sys.path.pop(0)
    recorded = {"scpcore": "0.19.0", "scpcore_commit": "a" * 40, "scpcore_tree": "clean", "cpu": "AMD EPYC (avx2)"}
    results = tmp_path / "results"
    (results / "run").mkdir(parents=True)
    (results / "ceiling.json").write_text(json.dumps({"software": recorded}))
    (results / "ceiling.png").write_bytes(b"figure of ceiling.json")
    (results / "run" / "run.json").write_text(json.dumps({"software": {**recorded, "scpcore_tree": "modified"}}))
    (results / "run" / "scp.png").write_bytes(b"figure of the run")
    (results / "bench.json").write_text(json.dumps({"seconds": 1.0}))
    (results / "notes.txt").write_text("printed output")
    audit = study_pages.provenance_audit(results)
    assert [path for path, _ in audit["missing"]] == ["results/bench.json", "results/notes.txt"]
    assert [path for path, _ in audit["modified"]] == ["results/run/run.json", "results/run/scp.png"]
    assert study_pages.unlisted(audit, {"results/bench.json": "why"}) == ["results/notes.txt"]
    (results / "provenance.json").write_text(json.dumps(recorded))
    assert study_pages.provenance_audit(results)["missing"] == []
