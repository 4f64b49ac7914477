#!/usr/bin/env bash
# How far `c3c plan --timeout`, `c3c run --timeout` and `c3c bench --timeout` overshoot their
# budget, measured as wall-clock time of the whole command (reading, grounding, the proofs,
# search, re-validation; for `run`, the first plan's, which counts from the start of the
# command; for `bench`, one run, whose problem's compile gets the run's limit too) on problems
# that time out:
#   - 200 small movables (a 40 m x 40 m yard, generated here): grounding alone takes longer
#     than every budget below, so the deadline is met inside grounding;
#   - tests/explain/narrow-door.c3: a doorway narrower than the robot; the search runs until
#     the deadline, met inside sampling and contract loops.
# Usage: benches/budget_overshoot.sh [C3C_BINARY]   (default: target/debug/c3c)
# Columns: the command, the problem, the mode, the budget, the wall-clock time, the overshoot.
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
printf '%-6s %-22s %-7s %8s %9s %9s\n' command problem mode budget_s wall_s overshoot
measure() { # command problem mode budget: runs it, prints a row
  local cmd=$1 problem=$2 mode=$3 budget=$4 status=0 start end
  start=$(date +%s.%N)
  case $cmd in
    plan)
      "$c3c" plan domains/minitaur.c3 "$problem" --contracts "$mode" --timeout "$budget" \
        > "$tmp/out.txt" 2>&1 || status=$?
      if [ "$status" -ne 1 ] || ! grep -q "timeout after" "$tmp/out.txt"; then
        echo "unexpected outcome (exit $status) for plan $problem $mode $budget:" >&2
        head -5 "$tmp/out.txt" >&2
        exit 1
      fi
      ;;
    run)
      # The first plan times out, so the run ends without moving (exit 1).
      "$c3c" run domains/minitaur.c3 "$problem" --contracts "$mode" --timeout "$budget" \
        > "$tmp/out.txt" 2>&1 || status=$?
      if [ "$status" -ne 1 ]; then
        echo "unexpected outcome (exit $status) for run $problem $mode $budget:" >&2
        head -5 "$tmp/out.txt" >&2
        exit 1
      fi
      ;;
    bench)
      "$c3c" bench domains/minitaur.c3 "$problem" --contracts "$mode" --timeout "$budget" \
        --seeds 1 --jobs 1 --quiet > "$tmp/out.txt" 2>&1 || status=$?
      if [ "$status" -ne 0 ]; then
        echo "unexpected outcome (exit $status) for bench $problem $mode $budget:" >&2
        head -5 "$tmp/out.txt" >&2
        exit 1
      fi
      ;;
  esac
  end=$(date +%s.%N)
  awk -v c="$cmd" -v p="$(basename "$problem" .c3)" -v m="$mode" -v b="$budget" -v s="$start" -v e="$end" \
    'BEGIN { w = e - s; printf "%-6s %-22s %-7s %8.1f %9.3f %8.1f%%\n", c, p, m, b, w, 100 * (w - b) / b }'
}
for cmd in plan run bench; do
  for problem in "$many" tests/explain/narrow-door.c3; do
    for mode in global local; do
      for budget in 0.5 2 5; do
        measure "$cmd" "$problem" "$mode" "$budget"
      done
    done
  done
done
