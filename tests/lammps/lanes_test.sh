#!/usr/bin/env bash
# The force loops of ordinary steps (touching pairs in dem's SIMD lanes; wet: their bridges
# looked up first) against the output-step loops (scalar, with the tallies), dry and wet:
# 1,000 steps of the lattice packing with thermo every step (the scalar loop throughout) and
# every 1,000 steps (the lane loop in between) must end in the same positions, velocities,
# forces and torques, and have the same forces and torques every 111 steps (the lane loop's in
# the second run), bit for bit, on 1 and 2 ranks.
# usage: lanes_test.sh LMP_PENDULAR MPIRUN EXAMPLES_DIR TABLE
set -eu
lmp=$1 mpirun=$2 examples=$3 table=$4
here=$(dirname "$0")
"$lmp" -in "$examples/make_lattice.in" -var data lattice.data -log none > make.out
for wet in 0 1; do
  mode=$([ $wet = 0 ] && echo dry || echo wet)
  for n in 1 2; do
    for every in 1 1000; do
      run=${mode}_np${n}_every$every
      "$mpirun" --oversubscribe -np $n "$lmp" -in "$here/lanes.in" -var data lattice.data \
        -var wet $wet -var table "$table" -var every $every -var out $run.dump -log none \
        > $run.out 2>&1 || { cat $run.out; exit 1; }
    done
    # The last thermo row: step, pressure, σ^cont xx yy zz, bridges, contacts.
    read -r bridges contacts < <(awk '/^ *Step/ {on = 1; next} /^Loop time/ {on = 0} on {last = $0} END {print last}' \
      ${mode}_np${n}_every1000.out | awk '{print $6, $7}')
    echo "$mode, $n rank(s): $bridges bridges, $contacts contacts at step 1000"
    if ! awk -v c="$contacts" 'BEGIN {exit !(c > 100)}'; then
      echo "FAIL: too few contacts ($contacts) for the comparison to mean anything"
      exit 1
    fi
    # Wet: bridges apart too (more bridges than contacts), the lane loop's scalar path.
    if [ $mode = wet ] && ! awk -v b="$bridges" -v c="$contacts" 'BEGIN {exit !(b > c)}'; then
      echo "FAIL: no bridge apart ($bridges bridges, $contacts contacts)"
      exit 1
    fi
    # Past the dump's 9 header lines: every atom's state; and the forces every 111 steps.
    if ! cmp <(tail -n +10 ${mode}_np${n}_every1.dump) <(tail -n +10 ${mode}_np${n}_every1000.dump) ||
      ! cmp ${mode}_np${n}_every1.dump.forces ${mode}_np${n}_every1000.dump.forces
    then
      echo "FAIL: $mode, $n rank(s): the lane loop's state differs from the scalar loop's"
      exit 1
    fi
  done
done
echo "lane and scalar loops agree bit for bit, dry and wet"
