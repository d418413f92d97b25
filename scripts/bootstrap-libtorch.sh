#!/usr/bin/env bash
# Provision libtorch 2.13.0 (what tch 0.26 links against) into <repo>/.libtorch, from PyPI wheels.
#
# Why PyPI wheels: tch's own `download-libtorch` feature fetches from a host that is not a package
# registry, which many research clusters (and our CI) cannot reach. The `torch` wheel carries the full
# C++ libtorch under torch/lib and torch/include.
#
# Skipped when the user already provides libtorch (LIBTORCH or LIBTORCH_USE_PYTORCH set) or when
# .libtorch/torch is already complete. Wheels are cached in ${XDG_CACHE_HOME:-~/.cache}/iknet-bench/wheels
# so that a second clone (CI clones afresh every run) installs without downloading 1.2 GB again.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
target="$repo/.libtorch"
marker="$target/.iknet-bench-complete"

if [[ -n "${LIBTORCH:-}" || -n "${LIBTORCH_USE_PYTORCH:-}" ]]; then
  echo "bootstrap-libtorch: using the libtorch you provide (LIBTORCH=${LIBTORCH:-} LIBTORCH_USE_PYTORCH=${LIBTORCH_USE_PYTORCH:-})"
  exit 0
fi
if [[ -f "$marker" ]]; then
  exit 0
fi

python="${PYTHON:-python3}"
cache="${XDG_CACHE_HOME:-$HOME/.cache}/iknet-bench/wheels"
mkdir -p "$cache"
pkgs=(torch==2.13.0 nvidia-cuda-runtime==13.0.96 nvidia-cuda-cupti==13.0.85)

echo "bootstrap-libtorch: installing libtorch 2.13.0 into $target (wheel cache: $cache)"
# Download into our cache only what is not there yet (pip skips files it already has).
if ! "$python" -m pip install --no-deps --no-index --find-links "$cache" --target "$target.partial" \
      --quiet "${pkgs[@]}" 2>/dev/null; then
  rm -rf "$target.partial"
  "$python" -m pip download --no-deps --dest "$cache" --quiet "${pkgs[@]}"
  "$python" -m pip install --no-deps --no-index --find-links "$cache" --target "$target.partial" \
      --quiet "${pkgs[@]}"
fi
# Install into a temporary folder and rename, so an interrupted bootstrap never looks complete.
rm -rf "$target"
mv "$target.partial" "$target"
test -f "$target/torch/lib/libtorch_cpu.so" || { echo "bootstrap-libtorch: torch/lib/libtorch_cpu.so missing after install" >&2; exit 1; }
touch "$marker"
echo "bootstrap-libtorch: done ($(du -sh "$target" | cut -f1))"
