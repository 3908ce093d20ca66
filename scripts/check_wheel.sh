#!/usr/bin/env bash
# CI's check of the repaired wheel (scripts/build_wheel.sh): installed into clean virtual environments, outside
# this checkout, it loads the engine with numpy and cffi alone, and with its dependencies it runs a short SCP run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build_wheel.sh
wheel=$(ls "$PWD"/dist/wheelhouse/scpcore-*.whl)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "wheel: $(basename "$wheel"), $(du -k "$wheel" | cut -f1) KiB"

python3 -m venv "$work/engine-only"
"$work/engine-only/bin/python" -m pip install --quiet numpy cffi
"$work/engine-only/bin/python" -m pip install --quiet --no-deps "$wheel"
(cd "$work" && "$work/engine-only/bin/python" - <<'PY'
import scpcore
model = scpcore.Model("fetch", "apartment")
world = scpcore.World(model)
world.sample_start(1)
world.step([0.5] * model.dof_count)
with scpcore.Renderer(model) as renderer:
    image = renderer.render(world)
assert image.shape == (128, 128, 3) and image.std() > 0
print(f"engine from the wheel with numpy and cffi only: {scpcore.library_path}; {model.dof_count} DOFs rendered")
PY
)

python3 -m venv "$work/full"
"$work/full/bin/python" -m pip install --quiet "torch==2.13.0"
"$work/full/bin/python" -m pip install --quiet "$wheel"
(cd "$work" && "$work/full/bin/scp-bench" run --trials 3 --features pixel --control none --out "$work/run" | tail -3)
test -s "$work/run/scp.json"
echo "short SCP run from the wheel: ok"
