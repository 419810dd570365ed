#!/usr/bin/env bash
# One bad-input case of pair style pendular: runs lmp_pendular (under $LAUNCH, e.g. mpirun -np 2)
# on two spheres with the given pair_style arguments and requires a LAMMPS error (exit 1, not a
# signal) whose message contains EXPECTED. EXPECTED "OK" requires a clean run instead. The
# environment may set UNITS, D2 (the second sphere's diameter, m) and X2 (its x, m); X2_AFTER
# moves the second sphere there after the run, then runs 2 steps without a setup (the first of
# them an ordinary step: the lane loops).
# usage: bad_input.sh LMP_PENDULAR NAME EXPECTED "PRE-COMMANDS" "PAIR_STYLE ARGS" [ATOM_STYLE]
set -u
lmp=$1 name=$2 expected=$3 pre=$4 style=$5 atom_style=${6:-sphere}
input="bad_input_$name.in" log="bad_input_$name.out"
cat > "$input" <<IN
units ${UNITS:-si}
atom_style $atom_style
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -0.004 0.006 -0.004 0.004 -0.004 0.004
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single ${X2:-0.0022} 0 0
$( [ "$atom_style" = sphere ] && echo "set atom 1 diameter 2e-3 density 2500" )
$( [ "$atom_style" = sphere ] && echo "set atom 2 diameter ${D2:-2.4e-3} density 2500" )
$( [ "$atom_style" = sphere ] || echo "mass 1 1.0" )
$pre
pair_style $style
pair_coeff * *
timestep 1e-7
run 1
$( [ -n "${X2_AFTER:-}" ] && printf 'set atom 2 x %s\nrun 2 pre no post no\n' "$X2_AFTER" )
IN
${LAUNCH:-} "$lmp" -in "$input" -log none > "$log" 2>&1
rc=$?
cat "$log"
if [ "$expected" = OK ]; then
  [ $rc -eq 0 ] || { echo "FAIL: expected a clean run, exit $rc"; exit 1; }
  exit 0
fi
[ $rc -eq 1 ] || { echo "FAIL: expected exit 1 (a LAMMPS error), got $rc"; exit 1; }
grep -q "ERROR" "$log" || { echo "FAIL: no LAMMPS ERROR line"; exit 1; }
grep -qF -- "$expected" "$log" || { echo "FAIL: the message lacks: $expected"; exit 1; }
echo "ok: $name"
