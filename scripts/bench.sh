#!/usr/bin/env bash
# The main job on a fresh machine: provisions libtorch if missing, then runs the benchmark.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/bootstrap-libtorch.sh
cargo run --release -- bench "$@"
