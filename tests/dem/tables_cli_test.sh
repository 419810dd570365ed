#!/bin/sh
# `dem tables` (CTest dem.cli_tables): tables_cli_test.sh DEM BRIDGEGEN SOURCE_DIR
# 1. A wet scene's slice is generated into --output DIR, holds the scene's contact angle and
#    gives ok lookups in the scene's (r, s) range; a second run reads the same file.
# 2. A dry scene (no [capillary]) is refused with exit 2 and writes no table.
set -u
dem=$1
bridgegen=$2
scene=$3/scene_slice.toml
fail() {
  echo "FAIL: $*"
  exit 1
}

rm -rf tables_cli && mkdir tables_cli && cd tables_cli || fail "cannot make tables_cli/"

"$dem" tables "$scene" --output slice -j2 > out.txt || fail "dem tables failed"
cat out.txt
grep -q "slice/bridge_table.h5: generated" out.txt || fail "no generated table in the report"
grep -q "theta = 20 deg" out.txt || fail "not the scene's contact angle in the report"
"$bridgegen" info slice/bridge_table.h5 > info.txt || fail "bridgegen info refuses the slice"
grep -q "table theta = 20 deg" info.txt || fail "the file holds no table at the scene's angle"
# Radii 10-13 um, u_c = 25 kPa, gamma = 0.073 N/m: r in [1, 1.3], s in [3.42, 4.45].
printf 'ratio,theta,suction,gap\n1.0,20,3.5,0.05\n1.2,20,4.2,-0.005\n1.28,20,4.4,0.0\n' > points.csv
"$bridgegen" query --table slice/bridge_table.h5 --input points.csv > query.csv ||
  fail "bridgegen query on the slice"
test "$(grep -c ',ok,' query.csv)" -eq 3 || fail "lookups in the scene's range: $(cat query.csv)"
"$dem" tables "$scene" --output slice -j2 > again.txt || fail "dem tables (second run) failed"
grep -q "slice/bridge_table.h5: read" again.txt || fail "the second run did not read the file"

printf '[sample]\ncount = 10\n[[stage]]\ntype = "save"\nfile = "x.state"\n' > dry.toml
"$dem" tables dry.toml --output dry 2> err.txt
rc=$?
cat err.txt
test $rc -eq 2 || fail "dry scene: exit $rc, expected 2"
grep -q "no \[capillary\] section" err.txt || fail "dry scene: message"
test ! -e dry/bridge_table.h5 || fail "dry scene: a table was written"
echo "ok"
