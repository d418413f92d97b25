#!/usr/bin/env bash
# The whole test suite on a fresh machine: provisions libtorch if missing, then runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/bootstrap-libtorch.sh
cargo test --release --all-targets "$@"
