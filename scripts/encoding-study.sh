#!/usr/bin/env bash
# The input-encoding study of README (IK networks): every architecture x seeds x {quaternion,
# rot6d}, trained with one recipe, evaluated on a seeded synthetic test set (5,000 poses, dataset
# seed 777) and on the real recording (rows within the joint limits; evaluation only), plus where
# the answers' total pitch lies for the poses beyond +-pi (scripts/workspace_tail.py).
#
#   ./scripts/encoding-study.sh [OUT_DIR] [SAMPLES] [EPOCHS] [SEEDS]
#   defaults: /tmp/encoding-study, 20000, 30 (the zoo's budget recipe), "1 2 3"
#
# Prints one Markdown row per model. Training is byte-reproducible per seed; about 15 s per
# Improved/Focused member and 40 s per Original one on an idle core with the budget recipe.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-/tmp/encoding-study}"; samples="${2:-20000}"; epochs="${3:-30}"; seeds="${4:-1 2 3}"
./scripts/bootstrap-libtorch.sh
cargo build --release --quiet
bin=target/release/iknet-bench
reference="${IKNET_BENCH_REFERENCE:-../shared/reference}/iknet_upstream"
mkdir -p "$out"
$bin dataset generate --samples 5000 --seed 777 --out "$out/test.csv" > /dev/null
recording=""
if [ -f "$reference/joint_states.csv" ]; then
  $bin dataset import-ros2 --kinematics-pose "$reference/kinematics_pose.csv" \
    --joint-states "$reference/joint_states.csv" --out "$out/recording.csv" > /dev/null
  recording="$out/recording.csv"
else
  echo "note: no recording at $reference (set IKNET_BENCH_REFERENCE); recording column left empty" >&2
fi
field() { sed -n "s/.*$1 \([0-9.]*\).*/\1/p" | head -1; }
echo "| network | seed | encoding | synthetic median mm | synthetic p95 mm | limit violations % | recording median mm | pitch beyond ±π: on the truth's side | 2π away |"
echo "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |"
for arch in improved focused original; do for seed in $seeds; do for enc in quaternion rot6d; do
  m="$out/$arch-s$seed-$enc"
  [ -f "$m/model.json" ] || $bin train --arch "$arch" --seed "$seed" --samples "$samples" --epochs "$epochs" \
    --input-encoding "$enc" --out "$m" --no-progress > "$m.train.log" 2>&1
  syn=$($bin eval --solver "$m" --data "$out/test.csv" 2>&1 | sed -n '1,5p')
  median=$(echo "$syn" | grep 'position error' | field median)
  p95=$(echo "$syn" | grep 'position error' | field p95)
  viol=$(echo "$syn" | grep 'violations' | sed -n 's/.*violations: \([0-9.]*\)%.*/\1/p')
  rec=""
  if [ -n "$recording" ]; then
    rec=$($bin eval --solver "$m" --data "$recording" 2>&1 | sed -n '/within the joint limits/,$p' | grep 'position error' | field median)
  fi
  $bin ik --solver "$m" --input "$out/test.csv" --out "$m.ik.csv" > /dev/null
  tail=$(python3 scripts/workspace_tail.py "$m.ik.csv" "$out/test.csv" | sed -n '/rows with/,$p')
  near=$(echo "$tail" | { grep "truth's pitch" || true; } | awk '{for(i=1;i<=NF;i++) if ($i ~ /%$/) {print $i; exit}}')
  alias=$(echo "$tail" | { grep "same rotation" || true; } | awk '{for(i=1;i<=NF;i++) if ($i ~ /%$/) {print $i; exit}}')
  echo "| $arch | $seed | $enc | $median | $p95 | $viol | $rec | ${near:-0%} | ${alias:-0%} |"
done; done; done
