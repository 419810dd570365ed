#!/bin/sh
# `dem tables` (CTest dem.cli_tables): tables_cli_test.sh DEM BRIDGEGEN SOURCE_DIR
# 1. A wet scene's slice is generated into the file --output FILE names (and nowhere else),
#    holds the scene's contact angle and gives ok lookups in the scene's (r, s) range; a
#    second run reads the same file.
# 2. --output naming a directory, or a file in a directory that does not exist, is refused
#    with exit 2 and a message naming --output, and writes no table.
# 3. A dry scene (no [capillary]) is refused with exit 2 and writes no table.
set -u
dem=$1
bridgegen=$2
scene=$3/scene_slice.toml
fail() {
  echo "FAIL: $*"
  exit 1
}

rm -rf tables_cli && mkdir tables_cli && cd tables_cli || fail "cannot make tables_cli/"

mkdir slice
"$dem" tables "$scene" --output slice/scene.h5 -j2 > out.txt || fail "dem tables failed"
cat out.txt
grep -q "slice/scene.h5: generated" out.txt || fail "no generated table in the report"
test -f slice/scene.h5 || fail "no table at the --output path"
# (besides its advisory lock file, scene.h5.lock)
test "$(ls slice | grep -v '^scene.h5.lock$')" = "scene.h5" || fail "other files in slice/: $(ls slice)"
test ! -e dem-output || fail "a table written to the default directory"
grep -q "theta = 20 deg" out.txt || fail "not the scene's contact angle in the report"
"$bridgegen" info slice/scene.h5 > info.txt || fail "bridgegen info refuses the slice"
grep -q "table theta = 20 deg" info.txt || fail "the file holds no table at the scene's angle"
# Radii 10-13 um, u_c = 25 kPa, gamma = 0.073 N/m: r in [1, 1.3], s in [3.42, 4.45].
printf 'ratio,theta,suction,gap\n1.0,20,3.5,0.05\n1.2,20,4.2,-0.005\n1.28,20,4.4,0.0\n' > points.csv
"$bridgegen" query --table slice/scene.h5 --input points.csv > query.csv ||
  fail "bridgegen query on the slice"
test "$(grep -c ',ok,' query.csv)" -eq 3 || fail "lookups in the scene's range: $(cat query.csv)"
"$dem" tables "$scene" --output slice/scene.h5 -j2 > again.txt || fail "dem tables (second run) failed"
grep -q "slice/scene.h5: read" again.txt || fail "the second run did not read the file"

# A bad --output path: exit 2, a message naming --output and the reason, no table written.
refused() {  # refused PATH EXPECTED_REASON
  "$dem" tables "$scene" --output "$1" -j2 > /dev/null 2> err.txt
  rc=$?
  cat err.txt
  test $rc -eq 2 || fail "--output $1: exit $rc, expected 2"
  grep -q -- "--output '$1'" err.txt || fail "--output $1: the message does not name --output"
  grep -q "$2" err.txt || fail "--output $1: the message does not say '$2'"
}
mkdir empty_dir
refused empty_dir "is a directory"
test -z "$(ls empty_dir)" || fail "--output DIR: a file was written into it"
refused missing_dir/scene.h5 "directory 'missing_dir' does not exist"
test ! -e missing_dir || fail "--output missing_dir/scene.h5: the directory was created"

printf '[sample]\ncount = 10\n[[stage]]\ntype = "save"\nfile = "x.state"\n' > dry.toml
"$dem" tables dry.toml --output dry.h5 2> err.txt
rc=$?
cat err.txt
test $rc -eq 2 || fail "dry scene: exit $rc, expected 2"
grep -q "no \[capillary\] section" err.txt || fail "dry scene: message"
test ! -e dry.h5 || fail "dry scene: a table was written"
echo "ok"
