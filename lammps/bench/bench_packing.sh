#!/usr/bin/env bash
# Cost of pair style pendular on a dem packing at rest (a benchmark, not a test): the state is
# exported with `dem export --format lammps` (its spheres, dt, skin and walls as frictionless
# fix wall/gran planes) and run in one process on one rank, alternating ROUNDS times:
# gran/hooke/history (the export's mean stiffness), pendular with capillarity off (dem's
# k_n = kn_per_diameter × (r_i + r_j)) and pendular wet (bridges form at the contacts at the
# first step). Prints the loop and pair times per variant and M particle-steps/s.
# usage: bench_packing.sh BUILD_DIR STATE TABLE [suction=25000] [theta=10] [steps=1000] [rounds=3]
#   e.g. bench_packing.sh build runs/paper/dense_A/final.state \
#          runs/paper/tables/bridges_uc25kPa_theta10_gap0.1_w40.h5
set -eu
build=$1 state=$2 table=$3 suction=${4:-25000} theta=${5:-10} steps=${6:-1000} rounds=${7:-3}
here=$(cd "$(dirname "$0")" && pwd)
lmp=$build/lammps/lmp_pendular dem=$build/dem/dem
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$dem" export "$state" --format lammps -o "$work/packing.data" > /dev/null
atoms=$(awk '/ atoms$/ { print $1; exit }' "$work/packing.data")
run() {  # style
  local out
  out=$("$lmp" -in "$here/bench_packing.in" -var setup "$work/packing.in" \
    -var data "$work/packing.data" -var style "$1" -var table "$table" -var suction "$suction" \
    -var theta "$theta" -var steps "$steps" -log none 2>&1) || { echo "$out" >&2; exit 1; }
  echo "$out" | awk -v s="$1" -v a="$atoms" -v n="$steps" '/^Loop time of/ { t = $4 }
    /^Pair  *\|/ { printf "%-13s loop %.3f s (%.2f M particle-steps/s), pair %s s\n", s, t,
        a * n / t / 1e6, $5 }'
}
echo "N = $atoms spheres, $steps steps, $rounds rounds, u_c = $suction Pa, theta = $theta"
for ((k = 1; k <= rounds; ++k)); do
  echo "--- round $k"
  run gran
  run pendular_dry
  run pendular_wet
done
