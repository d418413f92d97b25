#!/usr/bin/env python3
"""Where in the workspace a solver's errors are (issue 14 §2, the workspace tail).

Reads the CSV that `iknet-bench ik --solver SOLVER --input DATASET --out F` writes for a dataset
with joint columns (the pose, the solver's joints as joint1..4, error_mm, ...) together with the
dataset itself (for the true joints), and prints the error distribution per bin of
  - total pitch q2 + q3 + q4 (the orientation's only non-yaw freedom),
  - |w| of the canonical quaternion (w -> 0 is where canonicalisation w >= 0 flips x, y, z),
  - distance of the true joints to the nearest joint limit,
and, for the rows whose true total pitch is beyond +-pi, where the solver's own total pitch lies:
on the truth's side (within 0.5 rad), 2*pi away (the other pitch of the *same rotation*: every
rotation encoding, quaternion or rot6d, gives both the same input), or elsewhere.
Standard library only; no tests (an analysis aid, its numbers are reported, not asserted).

usage: workspace_tail.py IK_OUT.csv DATASET.csv [--limits lo1,hi1,lo2,hi2,lo3,hi3,lo4,hi4]
"""
import csv
import math
import sys

# OpenManipulator-X URDF limits (rad), the default robot's.
DEFAULT_LIMITS = [(-math.pi * 0.9, math.pi * 0.9), (-math.pi * 0.57, math.pi * 0.5),
                  (-math.pi * 0.3, math.pi * 0.44), (-math.pi * 0.57, math.pi * 0.65)]


def quantile(xs, q):
    xs = sorted(xs)
    h = (len(xs) - 1) * q
    lo = math.floor(h)
    hi = min(lo + 1, len(xs) - 1)
    return xs[lo] + (h - lo) * (xs[hi] - xs[lo])


def table(title, keyed, edges, fmt):
    total = sum(len(v) for v in keyed.values())
    print(f"\n{title}")
    print(f"{'bin':>22} {'rows':>6} {'share':>6} {'median mm':>10} {'p95 mm':>9} {'max mm':>9} {'>20mm %':>8}")
    for i in range(len(edges) - 1):
        errs = keyed.get(i, [])
        if not errs:
            continue
        label = f"[{fmt(edges[i])}, {fmt(edges[i + 1])})"
        over = 100.0 * sum(e > 20.0 for e in errs) / len(errs)
        print(f"{label:>22} {len(errs):>6} {100.0 * len(errs) / total:>5.1f}% {quantile(errs, 0.5):>10.2f} "
              f"{quantile(errs, 0.95):>9.2f} {max(errs):>9.2f} {over:>7.1f}%")


def bin_of(v, edges):
    for i in range(len(edges) - 1):
        if edges[i] <= v < edges[i + 1]:
            return i
    return len(edges) - 2


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    limits = DEFAULT_LIMITS
    if "--limits" in argv:
        v = [float(x) for x in argv[argv.index("--limits") + 1].split(",")]
        limits = list(zip(v[0::2], v[1::2]))
    with open(argv[1]) as f:
        answers = list(csv.DictReader(f))
    with open(argv[2]) as f:
        truth = list(csv.DictReader(f))
    if len(answers) != len(truth):
        sys.exit(f"{argv[1]} has {len(answers)} rows, {argv[2]} has {len(truth)}")
    errs = [float(r["error_mm"]) for r in answers]
    print(f"{len(errs)} rows: median {quantile(errs, 0.5):.2f} mm, p95 {quantile(errs, 0.95):.2f} mm, "
          f"max {max(errs):.2f} mm")
    by_pitch, by_w, by_limit = {}, {}, {}
    pitch_edges = [k * math.pi / 4 for k in range(-6, 8)]
    w_edges = [0.0, 0.02, 0.05, 0.1, 0.2, 0.4, 0.7, 1.0001]
    limit_edges = [0.0, 0.02, 0.05, 0.1, 0.2, 0.4, 10.0]
    for a, t, e in zip(answers, truth, errs):
        q = [float(t[f"joint{k}"]) for k in range(1, 5)]
        pitch = q[1] + q[2] + q[3]
        by_pitch.setdefault(bin_of(pitch, pitch_edges), []).append(e)
        by_w.setdefault(bin_of(abs(float(a["qw"])), w_edges), []).append(e)
        margin = min(min(qk - lo, hi - qk) for qk, (lo, hi) in zip(q, limits))
        by_limit.setdefault(bin_of(max(margin, 0.0), limit_edges), []).append(e)
    table("total pitch q2+q3+q4 (units of pi)", by_pitch, pitch_edges, lambda v: f"{v / math.pi:+.2f}")
    table("|w| of the canonical quaternion", by_w, w_edges, lambda v: f"{v:.2f}")
    table("distance of the true joints to the nearest limit (rad)", by_limit, limit_edges, lambda v: f"{v:.2f}")
    print("\nrows with |true total pitch| > pi: the solver's total pitch")
    classes = {}
    for a, t, e in zip(answers, truth, errs):
        true_pitch = sum(float(t[f"joint{k}"]) for k in range(2, 5))
        if abs(true_pitch) <= math.pi:
            continue
        got = sum(float(a[f"joint{k}"]) for k in range(2, 5))
        alias = true_pitch - math.copysign(2.0 * math.pi, true_pitch)
        if abs(got - true_pitch) < 0.5:
            c = "near the truth's pitch"
        elif abs(got - alias) < 0.5:
            c = "near truth -+ 2pi (same rotation)"
        else:
            c = "elsewhere"
        classes.setdefault(c, []).append((e, got, true_pitch))
    n = sum(len(v) for v in classes.values())
    for c, rows in sorted(classes.items()):
        es = [r[0] for r in rows]
        print(f"{c:>36} {len(rows):>6} {100.0 * len(rows) / max(n, 1):>5.1f}% median {quantile(es, 0.5):>8.2f} mm "
              f"p95 {quantile(es, 0.95):>8.2f} mm")


if __name__ == "__main__":
    main(sys.argv)
