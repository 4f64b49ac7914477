#!/usr/bin/env bash
# The fixed problem set of harder searches (problems/scale/: staircases of 2-3 movables,
# 30 m x 30 m worlds with 40 obstacles and 3 movables, U- and L-shaped rooms with non-box
# bodies), each planned in global mode with seeds 0..SEEDS-1, every plan re-validated.
# Prints per problem: runs solved, median and maximum planning time, median and maximum node
# expansions; then the same over all runs (an unsolved run counts with its time at the limit).
# Usage: benches/scale.sh [C3C_BINARY]   (default: target/release/c3c)
# Environment: SEEDS (10), TIMEOUT (10 s per run), JOBS (1: the times are the point),
# OUT (bench-out/scale: runs.csv and summary.json of `c3c bench`).
set -euo pipefail
cd "$(dirname "$0")/.."
c3c=${1:-target/release/c3c}
seeds=${SEEDS:-10}
limit=${TIMEOUT:-10}
jobs=${JOBS:-1}
out=${OUT:-bench-out/scale}
mkdir -p "$out"
"$c3c" bench domains/minitaur.c3 problems/scale/*.c3 --seeds "$seeds" --contracts global \
  --timeout "$limit" --jobs "$jobs" --csv "$out/runs.csv" --json "$out/summary.json" --quiet \
  >/dev/null
# Columns of runs.csv (see CSV_HEADER in crates/c3c-tools/src/bench.rs): problem 2, status 11,
# planning_time_s 12, node_expansions 13, valid 18.
tail -n +2 "$out/runs.csv" | sort -t, -k2,2 -k12,12g | awk -F, -v limit="$limit" '
function median(a, n,   b, i, j, t) {
  for (i = 1; i <= n; i++) b[i] = a[i]
  for (i = 2; i <= n; i++) { t = b[i]; for (j = i - 1; j >= 1 && b[j] > t; j--) b[j + 1] = b[j]; b[j + 1] = t }
  return n % 2 ? b[(n + 1) / 2] : (b[n / 2] + b[n / 2 + 1]) / 2
}
function flush(   m, mx, e, emx, i) {
  if (p == "") return
  mx = 0; emx = 0
  for (i = 1; i <= n; i++) { if (t[i] > mx) mx = t[i]; if (x[i] > emx) emx = x[i] }
  printf "%-20s %3d/%-3d %9.3f %9.3f %9d %9d %s\n", p, solved, n, median(t, n), mx, median(x, n), emx, (bad ? "INVALID PLANS: " bad : "")
  delete t; delete x; n = 0; solved = 0; bad = 0
}
BEGIN { printf "%-20s %7s %9s %9s %9s %9s\n", "problem", "solved", "median_s", "max_s", "med_exp", "max_exp" }
{
  if ($2 != p) { flush(); p = $2 }
  n++; N++
  time = ($11 == "solved") ? $12 : (($12 > limit) ? $12 : limit)
  t[n] = time; all[N] = time; x[n] = $13
  if ($11 == "solved") { solved++; S++ }
  if ($18 == "false") { bad++; B++ }
}
END {
  flush()
  mx = 0; for (i = 1; i <= N; i++) if (all[i] > mx) mx = all[i]
  printf "%-20s %3d/%-3d %9.3f %9.3f\n", "all", S, N, median(all, N), mx
  if (B) { printf "%d plans failed re-validation\n", B; exit 1 }
}'
