#!/bin/sh
# `bridgegen table --scene` (CTest bridgegen.cli_table_scene*):
#   table_scene_test.sh BRIDGEGEN DEM SOURCE_DIR
# 1. The slice of scene_slice.toml written by bridgegen is the table `dem tables` generates for
#    the same scene: same axes, nodes, attributes and, at a few points, the same lookups.
# 2. Options that the scene sets are refused (exit 2, naming the option); --threads is allowed.
# 3. A dry scene (no [capillary]) is refused with exit 2.
set -u
bridgegen=$1
dem=$2
src=$3
scene=$src/scene_slice.toml
fail() {
  echo "FAIL: $*"
  exit 1
}

rm -rf table_scene && mkdir table_scene && cd table_scene || fail "cannot make table_scene/"

"$bridgegen" table --scene "$scene" -o slice.h5 --threads 2 > out.txt || fail "bridgegen table --scene failed"
cat out.txt
grep -q "theta = 20 deg" out.txt || fail "no theta in the report"
"$dem" tables "$scene" -o dem -j2 || fail "dem tables failed"
"$bridgegen" info slice.h5 | tail -n +3 > info_bridgegen.txt || fail "info slice.h5"
"$bridgegen" info dem/bridge_table.h5 | tail -n +3 > info_dem.txt || fail "info dem/bridge_table.h5"
grep -q "table theta = 20 deg" info_bridgegen.txt || fail "not the scene's contact angle"
diff info_bridgegen.txt info_dem.txt || fail "the two tables differ (axes, nodes or attributes)"
printf 'ratio,theta,suction,gap\n1.0,20,3.5,0.05\n1.2,20,4.2,-0.005\n1.28,20,4.4,0.0\n' > points.csv
"$bridgegen" query --table slice.h5 --input points.csv > query_bridgegen.csv || fail "query slice.h5"
"$bridgegen" query --table dem/bridge_table.h5 --input points.csv > query_dem.csv || fail "query dem"
test "$(grep -c ',ok,' query_bridgegen.csv)" -eq 3 || fail "lookups in the scene's range are not ok: $(cat query_bridgegen.csv)"
cmp query_bridgegen.csv query_dem.csv || fail "the two tables give different lookups"

for option in "--ratio-max 5" "--suction-max 100" "--theta 10" "--gap-nodes 16" "--preset fine" \
              "--rel-tol 1e-10"; do
  # shellcheck disable=SC2086
  "$bridgegen" table --scene "$scene" -o refused.h5 $option 2> err.txt
  rc=$?
  cat err.txt
  test $rc -eq 2 || fail "$option with --scene: exit $rc, expected 2"
  grep -q -- "${option%% *} cannot be combined with --scene" err.txt || fail "$option: message"
  test ! -e refused.h5 || fail "$option: a file was written"
done

printf '[sample]\ncount = 10\n[[stage]]\ntype = "save"\nfile = "x.state"\n' > dry.toml
"$bridgegen" table --scene dry.toml -o dry.h5 2> err.txt
rc=$?
cat err.txt
test $rc -eq 2 || fail "dry scene: exit $rc, expected 2"
grep -q "no \[capillary\] section" err.txt || fail "dry scene: message"
test ! -e dry.h5 || fail "dry scene: a file was written"
echo "ok"
