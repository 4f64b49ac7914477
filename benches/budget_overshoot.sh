#!/usr/bin/env bash
# How far `c3c plan --timeout` overshoots its budget, measured as wall-clock time of the whole
# command (reading, grounding, search, re-validation) on problems that time out:
#   - 200 small movables (a 40 m x 40 m yard, generated here): grounding alone takes longer
#     than every budget below, so the deadline is met inside grounding;
#   - tests/explain/narrow-door.c3: a doorway narrower than the robot; the search runs until
#     the deadline, met inside sampling and contract loops.
# Usage: benches/budget_overshoot.sh [C3C_BINARY]   (default: target/debug/c3c)
set -euo pipefail
cd "$(dirname "$0")/.."
c3c=${1:-target/debug/c3c}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
many="$tmp/many-movables-200.c3"
{
  echo "(define (problem many-movables-200)"
  echo "  (:domain minitaur)"
  echo "  (:world"
  echo "    (surface ground :z 0 :polygon ((0 0) (40 0) (40 40) (0 40)))"
  n=0
  for i in $(seq 0 19); do
    for j in $(seq 0 9); do
      x=$(awk -v i="$i" 'BEGIN { printf "%.2f", 3 + i * 1.8 }')
      y=$(awk -v j="$j" 'BEGIN { printf "%.2f", 3 + j * 3.5 }')
      echo "    (movable m$n :on ground :z 0.3 :pose ($x $y 0) :box (0.3 0.3))"
      n=$((n + 1))
    done
  done
  echo "    (static goal :on ground :z 0.5 :pose (38 38 0) :box (1.5 1.5))"
  echo "    (robot minitaur :on ground :pose (1 1 0) :radius 0.25 :max-jump-height 0.5 :max-jump-distance 1.5))"
  echo "  (:goal (= (on minitaur) goal)))"
} > "$many"
printf '%-22s %-7s %8s %9s %9s\n' problem mode budget_s wall_s overshoot
for problem in "$many" tests/explain/narrow-door.c3; do
  for mode in global local; do
    for budget in 0.5 2 5; do
      start=$(date +%s.%N)
      status=0
      "$c3c" plan domains/minitaur.c3 "$problem" --contracts "$mode" --timeout "$budget" \
        > "$tmp/out.txt" 2>&1 || status=$?
      end=$(date +%s.%N)
      if [ "$status" -ne 1 ] || ! grep -q "timeout after" "$tmp/out.txt"; then
        echo "unexpected outcome (exit $status) for $problem $mode $budget:" >&2
        head -5 "$tmp/out.txt" >&2
        exit 1
      fi
      awk -v p="$(basename "$problem" .c3)" -v m="$mode" -v b="$budget" -v s="$start" -v e="$end" \
        'BEGIN { w = e - s; printf "%-22s %-7s %8.1f %9.3f %8.1f%%\n", p, m, b, w, 100 * (w - b) / b }'
    done
  done
done
