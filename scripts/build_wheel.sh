#!/usr/bin/env bash
# Builds scpcore's wheel and repairs it with auditwheel: the C++ engine's shared libraries (Bullet, urdfdom,
# Assimp, ...) are copied into the wheel, so that it installs on Linux machines without them (glibc 2.35 or
# newer, x86_64). OpenGL is not vendored: the engine opens the machine's EGL or OSMesa at run time.
# Output: dist/wheelhouse/scpcore-VERSION-py3-none-manylinux_2_35_x86_64.whl. Needs the build packages that
# scripts/bootstrap.sh installs; runs in a virtual environment of its own (build/wheel-tools).
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv build/wheel-tools
tools=build/wheel-tools/bin
export PATH="$PWD/$tools:$PATH"  # auditwheel runs patchelf from PATH
"$tools/python" -m pip install --quiet --upgrade pip
"$tools/python" -m pip install --quiet build auditwheel patchelf scikit-build-core
rm -rf dist/raw dist/wheelhouse
"$tools/python" -m pip wheel --quiet --no-deps --no-build-isolation --wheel-dir dist/raw .
"$tools/auditwheel" repair --plat manylinux_2_35_x86_64 --wheel-dir dist/wheelhouse dist/raw/scpcore-*.whl
ls -l dist/wheelhouse
