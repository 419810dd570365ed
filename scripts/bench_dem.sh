#!/usr/bin/env bash
# Dry and wet DEM throughput on the bench packings, robust to a shared machine: the dem_bench
# cases run as interleaved repetitions (--benchmark_enable_random_interleaving) and each case
# reports its best and its median repetition; then the wet/dry cost per size and thread count
# (of the bests and of the medians: a best picks a variant's luckiest run, so a ratio of bests
# can mislead by 20 % here; `dem_interleaved wet-dry N` gives the steadier ratio).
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
  awk '{ k = $1 " " $2; key[k] = 1; if ($3 == 0) dry[k] = dry[k] " " $4; else wet[k] = wet[k] " " $4 }
       function best(list,   n, v, i, b) { n = split(list, v, " "); b = 0;
         for (i = 1; i <= n; ++i) if (v[i] + 0 > b) b = v[i] + 0; return b }
       function median(list,   n, v, i, j, t) { n = split(list, v, " ");
         for (i = 1; i <= n; ++i) for (j = i + 1; j <= n; ++j) if (v[j] + 0 < v[i] + 0) {
           t = v[i]; v[i] = v[j]; v[j] = t }
         return n % 2 ? v[(n + 1) / 2] : 0.5 * (v[n / 2] + v[n / 2 + 1]) }
       END { printf "%8s %7s %18s %18s %14s\n", "N", "threads", "dry best / median",
               "wet best / median", "wet/dry best / median";
             for (k in key) { split(k, a, " ");
               printf "%8d %7d %8.2f / %7.2f %8.2f / %7.2f %6.2f / %6.2f\n", a[1], a[2],
                 best(dry[k]), median(dry[k]), best(wet[k]), median(wet[k]),
                 best(dry[k]) / best(wet[k]), median(dry[k]) / median(wet[k]) } }' |
  sort -n -k1 -k2
