#!/usr/bin/env bash
# Cost of pair style pendular in LAMMPS (a benchmark, not a test): on the lattice packing of
# examples/make_lattice.in (N = n^3 spheres, about half the neighbours touching, 0.2 m/s), in
# one process, alternating the variants ROUNDS times (the machine drifts):
#   pendular with capillarity off against gran/hooke/history (same k_n, k_t, μ), one rank;
#   pendular wet against dry, one rank; pendular wet on 1 and 2 ranks.
# Prints the loop and pair times per variant (wall, and CPU: wall x LAMMPS's CPU use) and
# M particle-steps/s (N × steps / loop time).
# usage: bench_pendular.sh BUILD_DIR [n=16] [steps=2000] [rounds=3]
set -eu
build=$1 n=${2:-16} steps=${3:-2000} rounds=${4:-3}
here=$(cd "$(dirname "$0")" && pwd)
lmp=$build/lammps/lmp_pendular bridgegen=$build/bridgegen/bridgegen
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
"$bridgegen" table -o "$work/t.h5" --theta 10 --ratio-max 1.6 --ratio-nodes 6 --suction-min 50 \
  --suction-max 400 --suction-nodes 8 --gap-nodes 40 --threads 2 > /dev/null 2>&1
"$lmp" -in "$here/../examples/make_lattice.in" -var data "$work/lattice.data" -var n "$n" \
  -log none > /dev/null
atoms=$((n * n * n))
run() {  # style ranks
  local out
  out=$(mpirun --oversubscribe -np "$2" "$lmp" -in "$here/bench.in" -var data "$work/lattice.data" \
    -var style "$1" -var table "$work/t.h5" -var steps "$steps" -log none 2>&1)
  # LAMMPS's "% CPU use" (CPU over wall time, per rank): on a shared machine the CPU time of the
  # loop, wall x CPU use, is the steadier figure.
  echo "$out" | awk -v s="$1" -v r="$2" -v a="$atoms" -v n="$steps" '/^Loop time of/ { t = $4 }
    /% CPU use/ { c = t * $1 / 100
      printf "%-13s ranks %d: loop %.3f s (%.3f M particle-steps/s), CPU %.3f s per rank\n", s, r,
        t, a * n / t / 1e6, c }
    /^Pair  *\|/ { printf "%-13s ranks %d: pair %s s (avg), CPU %.3f s per rank\n", s, r, $5,
        $5 * c / t }'
}
echo "N = $atoms spheres, $steps steps, $rounds rounds"
for ((k = 1; k <= rounds; ++k)); do
  echo "--- round $k"
  run gran 1
  run pendular_dry 1
  run pendular_wet 1
  run pendular_wet 2
done
