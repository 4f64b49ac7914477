#!/usr/bin/env bash
# The scenario generators: the time `c3c gen known` takes per world at 10, 40 and 100
# obstacles and `c3c gen namo` at 50 and 100 movables (seeds 0..SEEDS-1; no planning), then
# the planning time of `gen namo` worlds with NAMO movables, global contracts, one planner
# seed per world (the issue's target: under 5 s median at 50 movables).
# Usage: benches/generators.sh [C3C_BINARY]   (default: target/release/c3c)
# Environment: SEEDS (5), NAMO (50 movables), TIMEOUT (60 s per run), JOBS (1),
# OUT (bench-out/generators: the namo worlds, runs.csv and summary.json of `c3c bench`).
set -euo pipefail
cd "$(dirname "$0")/.."
c3c=${1:-target/release/c3c}
seeds=${SEEDS:-5}
movables=${NAMO:-50}
limit=${TIMEOUT:-60}
jobs=${JOBS:-1}
out=${OUT:-bench-out/generators}
mkdir -p "$out/worlds"
now() { date +%s.%N; }
for n in 10 40 100; do
  t0=$(now)
  for s in $(seq 0 $((seeds - 1))); do "$c3c" gen known --obstacles "$n" --seed "$s" -o /dev/null; done
  t1=$(now)
  awk -v a="$t0" -v b="$t1" -v n="$n" -v k="$seeds" \
    'BEGIN { printf "gen known --obstacles %3d: %.3f s per world (%d seeds, process start included)\n", n, (b - a) / k, k }'
done
for m in 50 100; do
  t0=$(now)
  for s in $(seq 0 $((seeds - 1))); do "$c3c" gen namo --movables "$m" --seed "$s" -o /dev/null; done
  t1=$(now)
  awk -v a="$t0" -v b="$t1" -v m="$m" -v k="$seeds" \
    'BEGIN { printf "gen namo --movables %3d:  %.3f s per world (%d seeds, process start included)\n", m, (b - a) / k, k }'
done
for s in $(seq 0 $((seeds - 1))); do
  "$c3c" gen namo --movables "$movables" --seed "$s" -o "$out/worlds/namo-$movables-$s.c3"
done
"$c3c" bench domains/minitaur.c3 "$out"/worlds/namo-"$movables"-*.c3 --seeds 1 --contracts global \
  --timeout "$limit" --jobs "$jobs" --csv "$out/runs.csv" --json "$out/summary.json" --quiet \
  >/dev/null
# Columns of runs.csv: problem 2, status 11, planning_time_s 12, node_expansions 13.
tail -n +2 "$out/runs.csv" | sort -t, -k12,12g | awk -F, -v m="$movables" -v limit="$limit" '
  { t[NR] = ($11 == "solved") ? $12 : limit; solved += ($11 == "solved");
    printf "  %-16s %-9s %8.3f s %6d expansions\n", $2, $11, $12, $13 }
  END { n = NR; med = n % 2 ? t[(n + 1) / 2] : (t[n / 2] + t[n / 2 + 1]) / 2;
        printf "gen namo --movables %d planned (global): %d/%d solved, median %.3f s (unsolved at the %s s limit)\n", m, solved, n, med, limit }'
