#!/usr/bin/env bash
# The whole test suite on a fresh machine: provisions libtorch if missing, then runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/bootstrap-libtorch.sh
# Tests that need ../shared/reference and do not find it pass without checking anything (outside
# CI); cargo hides their notices, so they are listed here after the run.
skips="$(mktemp)"; trap 'rm -f "$skips"' EXIT
IKNET_BENCH_SKIP_LOG="$skips" cargo test --release --all-targets "$@"
if [ -s "$skips" ]; then
  echo "reference data missing: $(sort -u "$skips" | wc -l) tests checked nothing (set IKNET_BENCH_REFERENCE):"
  sort -u "$skips" | sed 's/^/  /'
else
  echo "reference data: found by every test that needs it"
fi
