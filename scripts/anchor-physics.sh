#!/usr/bin/env bash
# The physics anchor, measured in one run: MuJoCo and this project's rapier world step the same arm
# (our URDF) among the same five obstacles (static seed 1 index 1, exported with `scene --json`),
# single thread, dt = 1/240 s, holding the start joints. Prints both step rates and their ratio.
# MuJoCo comes from PyPI into a cached virtualenv (${XDG_CACHE_HOME:-~/.cache}/iknet-bench/venv-mujoco).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/bootstrap-libtorch.sh
venv="${XDG_CACHE_HOME:-$HOME/.cache}/iknet-bench/venv-mujoco"
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c 'import mujoco' 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet 'mujoco>=3.2'
fi
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
cargo build --release --quiet
target/release/iknet-bench scene --suite static --seed 1 --index 1 --solver analytic --json "$tmp/scene.json" > /dev/null
"$venv/bin/python" scripts/anchor_mujoco.py robots/open_manipulator_x/open_manipulator_x.urdf "$tmp/scene.json" > "$tmp/mujoco.json"
cargo bench --quiet --bench physics_step -- physics_step_5_obstacles > "$tmp/criterion.log" 2>&1 || { cat "$tmp/criterion.log"; exit 1; }
"$venv/bin/python" - "$tmp/mujoco.json" target/criterion/physics_step_5_obstacles/new/estimates.json <<'PY'
import json, sys
mj = json.load(open(sys.argv[1]))
ours = 1e9 / json.load(open(sys.argv[2]))["median"]["point_estimate"]
print(f"scene: {mj['scene']}, {mj['obstacles']} obstacles, {mj['dof']} dof, dt 1/240 s, one thread")
print(f"mujoco {mj['version']} (implicitfast): {mj['steps_per_s']:,.0f} steps/s (median of {len(mj['steps_per_s_runs'])} runs {mj['steps_per_s_runs']})")
print(f"iknet-bench (rapier, criterion median): {ours:,.0f} steps/s")
print(f"ratio mujoco / ours: {mj['steps_per_s'] / ours:.2f}")
PY
