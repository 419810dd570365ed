#!/usr/bin/env bash
# A dry style's force loop on ordinary steps (touching pairs in dem's SIMD lanes) against its
# output-step loop (scalar, with the tallies): 400 steps of the dry lattice packing with thermo
# every step (the scalar loop throughout) and every 400 steps (the lane loop in between) must
# end in the same positions, velocities, forces and torques, bit for bit, on 1 and 2 ranks.
# usage: dry_lanes_test.sh LMP_PENDULAR MPIRUN EXAMPLES_DIR
set -eu
lmp=$1 mpirun=$2 examples=$3
here=$(dirname "$0")
"$lmp" -in "$examples/make_lattice.in" -var data dry_lattice.data -log none > dry_make.out
for n in 1 2; do
  for every in 1 400; do
    "$mpirun" --oversubscribe -np $n "$lmp" -in "$here/dry_lanes.in" -var data dry_lattice.data \
      -var every $every -var out dry_np${n}_every$every.dump -log none > dry_np${n}_every$every.out \
      2>&1 || { cat dry_np${n}_every$every.out; exit 1; }
  done
  # The last thermo row: step, pressure, σ^cont xx yy zz, contacts.
  contacts=$(awk '/^ *Step/ {getline; last = $0} END {print last}' dry_np${n}_every400.out |
    awk '{print $6}')
  echo "$n rank(s): $contacts contacts at step 400"
  if ! awk -v c="$contacts" 'BEGIN {exit !(c > 100)}'; then
    echo "FAIL: too few contacts ($contacts) for the comparison to mean anything"
    exit 1
  fi
  # Past the dump's 9 header lines: every atom's state.
  if ! cmp <(tail -n +10 dry_np${n}_every1.dump) <(tail -n +10 dry_np${n}_every400.dump); then
    echo "FAIL: $n rank(s): the lane loop's state differs from the scalar loop's"
    exit 1
  fi
done
echo "lane and scalar loops agree bit for bit"
