#!/usr/bin/env bash
# Installs what scpcore needs on a fresh Debian 12 machine, then the Python package (with its tests' extras)
# into the virtual environment .venv: .venv/bin/scp-bench, .venv/bin/python.
# Used by README.md's two commands and by .ci/run. Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config
  ccache                 # the engine is compiled by pip and again for ctest and the wheel: each source once
  libbullet-dev          # physics (double-precision build, pkg-config bullet-float64)
  liburdfdom-dev         # URDF parsing (brings TinyXML and console_bridge)
  libassimp-dev          # mesh files referenced by URDFs (OBJ, STL, COLLADA)
  libeigen3-dev          # geometry and inertia maths
  nlohmann-json3-dev     # scene JSON
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri   # EGL headers and Mesa's surfaceless EGL driver
  libosmesa6 libosmesa6-dev                            # OSMesa off-screen backend
  libgtest-dev           # C++ unit tests
  libstb-dev             # decoding mesh and scene textures (PNG, JPEG, ...): stb_image, as pybullet uses
)
missing=()
for package in "${packages[@]}"; do
  dpkg -s "$package" >/dev/null 2>&1 || missing+=("$package")
done
if ((${#missing[@]})); then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Everything Python goes into a virtual environment of its own, .venv in this checkout: no system Python is
# written to (Debian's own refuses pip: externally-managed-environment), and a second checkout gets its own.
# Debian's python3 makes one only with python3-venv.
if ! python3 -c 'import ensurepip, venv' >/dev/null 2>&1; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends python3-venv
fi
[[ -x .venv/bin/python ]] || python3 -m venv .venv
python=.venv/bin/python
"$python" -m pip install --quiet --upgrade pip
# torch first and pinned: 2.13.0 has a CPU wheel on this machine class's local disk; an unpinned torch would
# pull a multi-GB CUDA build.
"$python" -m pip install --quiet "torch==2.13.0"
# Extras after torch, so that none of them pulls another torch: test (pytest and the shipped robots the tests
# load) always; the test command adds rl (gymnasium, stable-baselines3), ray and bench (pybullet and MuJoCo, the
# benchmark peers whose set-up the tests check) through SCPCORE_EXTRAS (CI's slow stage adds rl-jax, sbx on jax).
"$python" -m pip install --quiet ".[${SCPCORE_EXTRAS:-test}]"
