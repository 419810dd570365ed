#!/usr/bin/env bash
# 1, 2 and 4 ranks (oversubscribed; 2 also with newton off) run the wet lattice example 1,000
# steps: same bridge counts (created, ruptured, now), positions and velocities equal to
# round-off, atoms migrating across the ranks' boundary.
# usage: decomposition_test.sh LMP_PENDULAR MPIRUN EXAMPLES_DIR TABLE
set -eu
lmp=$1 mpirun=$2 examples=$3 table=$4
"$lmp" -in "$examples/make_lattice.in" -var data lattice.data -log none > make_lattice.out
for n in 1 2 4; do
  "$mpirun" --oversubscribe -np $n "$lmp" -in "$examples/wet_lattice.in" -var data lattice.data \
    -var table "$table" -var out np$n.dump -log none > np$n.out 2>&1 || { cat np$n.out; exit 1; }
done
# Without Newton's third law across ranks (each rank computes its cross pairs, counts them half).
"$mpirun" --oversubscribe -np 2 "$lmp" -in "$examples/wet_lattice.in" -var data lattice.data \
  -var table "$table" -var out np2_newton_off.dump -var newton off -log none > np2_newton_off.out \
  2>&1 || { cat np2_newton_off.out; exit 1; }
# 2 ranks split the box (16 mm) at z = 8 mm.
python3 "$(dirname "$0")/compare_dumps.py" lattice.data 0.008 np1.out np1.dump np2.out np2.dump \
  np4.out np4.dump np2_newton_off.out np2_newton_off.dump
