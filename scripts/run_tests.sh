#!/usr/bin/env bash
# The test command: installs everything (scripts/bootstrap.sh), builds and runs the C++ unit tests (ctest),
# then runs the Python test suite (all but the tests marked slow) against the package installed in .venv.
set -euo pipefail
cd "$(dirname "$0")/.."
started=$(date +%s)
# One compiler name for pip's build (scikit-build-core picks g++) and the ctest build (CMake would pick c++), so
# that ccache serves the second from the first.
export CXX="${CXX:-g++}"
SCPCORE_EXTRAS=test,rl,ray,bench bash scripts/bootstrap.sh
installed=$(date +%s)
cmake -S . -B build/ctest -G Ninja -DSCPCORE_BUILD_TESTS=ON -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/ctest
ctest --test-dir build/ctest --output-on-failure -j "$(nproc)"
built=$(date +%s)
trap 'echo "test command: install $((installed - started)) s, C++ build and ctest $((built - installed)) s, pytest $(($(date +%s) - built)) s (budget: 600 s in all)"' EXIT
# Run from the tests folder so the installed package (not the source tree) is imported. The long-running tests and
# the replays of the reference runs (marked slow) are left to CI (.ci/run); the full reruns of the studies the
# references stand for (marked study) run only with SCPCORE_TESTS=all, which runs everything here. The tests run
# in one process per core (pytest-xdist, idle workers taking queued tests): they share no files or ports, and
# most are single-threaded Python. The C++ test programs run side by side too (ctest -j).
marker=(-m "not slow and not study")
[[ "${SCPCORE_TESTS:-}" == all ]] && marker=()
cd tests && ../.venv/bin/python -m pytest -q -p no:cacheprovider -n auto --dist worksteal --durations=10 "${marker[@]}" .
