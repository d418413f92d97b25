#!/usr/bin/env bash
# The training-speed anchor, measured in one run: PyTorch eager and this project's `train` step
# (forward, FK pose loss and gradient, backward, Adam) for the three IKNet architectures, batch
# 128, one intra-op thread, on the same 20k-sample dataset (`dataset generate`, whose poses the
# Python FK must reproduce). PyTorch: median of 300 timed steps after 50 warm-up
# (scripts/anchor_training.py); ours: criterion median of `benchmarks/training.rs`
# (group training_step_batch128). Prints a Markdown table (also written to $ANCHOR_OUT when set).
# The machine is usually shared: run it a few times and take the median.
# PyTorch comes from the cached torch wheel (scripts/bootstrap-libtorch.sh downloads it) in a
# virtualenv at ${XDG_CACHE_HOME:-~/.cache}/iknet-bench/venv-torch. PyPI's Linux torch wheel is the
# CUDA build, so the first run also fetches its CUDA dependency wheels from PyPI (about 3 GB,
# needed only to import torch; everything runs on the CPU).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/bootstrap-libtorch.sh
cache="${XDG_CACHE_HOME:-$HOME/.cache}/iknet-bench"
venv="$cache/venv-torch"
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c 'import torch' 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --find-links "$cache/wheels" 'torch==2.13.0'
fi
out="${ANCHOR_OUT:-}"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
cargo build --release --quiet
target/release/iknet-bench dataset generate --samples 20000 --seed 1 --out "$tmp/data.csv" > /dev/null
"$venv/bin/python" scripts/anchor_training.py robots/open_manipulator_x/open_manipulator_x.urdf "$tmp/data.csv" > "$tmp/torch.json"
cargo bench --quiet --bench training -- training_step_batch128 > "$tmp/criterion.log" 2>&1 || { cat "$tmp/criterion.log"; exit 1; }
"$venv/bin/python" - "$tmp/torch.json" target/criterion/training_step_batch128 "$out" <<'PY'
import json, os, sys
torch = json.load(open(sys.argv[1]))
lines = [
    f"PyTorch {torch['torch']} eager vs iknet-bench `train` step: batch {torch['batch']}, Adam, FK pose loss, "
    f"{torch['threads']} intra-op thread; PyTorch median of {torch['steps']} steps, ours criterion median.",
    "",
    "| architecture | pytorch ms/step | ours ms/step | pytorch / ours |",
    "| --- | ---: | ---: | ---: |",
]
for arch, row in torch["archs"].items():
    est = json.load(open(os.path.join(sys.argv[2], arch, "new", "estimates.json")))
    ours = est["median"]["point_estimate"] / 1e6
    lines.append(f"| {arch} | {row['median_ms']:.2f} | {ours:.2f} | {row['median_ms'] / ours:.2f} |")
text = "\n".join(lines) + "\n"
print(text, end="")
if sys.argv[3]:
    os.makedirs(os.path.dirname(sys.argv[3]) or ".", exist_ok=True)
    open(sys.argv[3], "w").write(text)
PY
