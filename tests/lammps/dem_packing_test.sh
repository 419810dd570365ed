#!/usr/bin/env bash
# The same packing in dem and LAMMPS: dem's wet fixture (tests/dem/small_wet.toml, 250 spheres)
# exported by dem_to_lammps, run 1,000 steps in LAMMPS (serial, and on 2 ranks) and compared
# with dem (compare_dem.py). usage: dem_packing_test.sh DEM_TO_LAMMPS LMP_PENDULAR MPIRUN
#   DEM_TEST_DIR (the build directory of tests/dem, holding fixture_wet/) SCENE
set -eu
exporter=$1 lmp=$2 mpirun=$3 dem_dir=$4 scene=$5
here=$(pwd)
steps=1000
(cd "$dem_dir" && "$exporter" "$scene" fixture_wet/wet.state "$here/dem_export" $steps)
"$lmp" -in "$(dirname "$0")/dem_packing.in" -var dir "$here/dem_export" -var steps $steps \
  -log none > dem_packing_np1.out 2>&1 || { cat dem_packing_np1.out; exit 1; }
python3 "$(dirname "$0")/compare_dem.py" dem_export dem_packing_np1.out $steps
echo "--- 2 ranks"
"$mpirun" --oversubscribe -np 2 "$lmp" -in "$(dirname "$0")/dem_packing.in" \
  -var dir "$here/dem_export" -var steps $steps -log none > dem_packing_np2.out 2>&1 ||
  { cat dem_packing_np2.out; exit 1; }
python3 "$(dirname "$0")/compare_dem.py" dem_export dem_packing_np2.out $steps
