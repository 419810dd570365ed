#!/usr/bin/env bash
# Dry and wet DEM throughput on the bench packings, robust to a shared machine: the dem_bench
# cases run as interleaved repetitions (--benchmark_enable_random_interleaving) and each case
# reports its best repetition; then the wet/dry cost per size and thread count.
#   bash scripts/bench_dem.sh [BUILD_DIR] [REPETITIONS] [SIZES]
# e.g. bash scripts/bench_dem.sh build 5 '1000|5000|20000'   (DEM_BENCH_LARGE=1 adds 100000)
set -euo pipefail
build=${1:-build}
reps=${2:-5}
sizes=${3:-5000|20000}
bench="$build/bench/dem/dem_bench"
[[ -x "$bench" ]] || { echo "no $bench: build with -DPENDULAR_BUILD_BENCH=ON" >&2; exit 1; }
"$bench" --benchmark_filter="N:($sizes)/threads:(1|2)/uc_kPa:(0/wet_margin:0|25)/" \
  --benchmark_repetitions="$reps" --benchmark_enable_random_interleaving=true 2>/dev/null |
  grep '^BM_' | grep -v '_mean\|_median\|_stddev\|_cv' |
  sed -E 's|^BM_DenseStep/N:([0-9]+)/threads:([0-9])/uc_kPa:([0-9]+)/.*Mps=([0-9.]+).*|\1 \2 \3 \4|' |
  awk '{ k = $1 " " $2; v = $4;
         if ($3 == 0) { if (v > dry[k]) dry[k] = v } else { if (v > wet[k]) wet[k] = v } }
       END { printf "%8s %7s %12s %14s %8s\n", "N", "threads", "dry M p-s/s", "wet 25 kPa", "wet/dry";
             for (k in dry) { split(k, a, " ");
               printf "%8d %7d %12.2f %14.2f %8.2f\n", a[1], a[2], dry[k], wet[k], dry[k] / wet[k] } }' |
  sort -n -k1 -k2
