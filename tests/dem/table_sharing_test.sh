#!/usr/bin/env bash
# dem and the bridge table of a wet scene (docs/reliability.md "Tables"), from the test build
# directory (fixture/prep.state and fixture_wet/bridges.h5 of the CTest fixtures):
#   shared     three `dem tables` started together on one missing capillary.table: one
#              generates it, the others wait and use it (saying so); all exit 0, no temporary
#              file is left. CTest runs it with and without HDF5_USE_FILE_LOCKING=FALSE.
#   accuracy   on the fixture's table with its stated accuracy set far below its true one:
#              `dem tables --check` exits 1 naming the errors, and a wet `dem run` stops with
#              exit 1 at its first output row, naming the identity residual
# usage: table_sharing_test.sh CASE DEM PYTHON SOURCE_DIR
set -u
case_name=$1 dem=$2 python=$3 src=$4
fail() { echo "FAIL: $*"; exit 1; }
# Its own directory per variant (CTest may run both at once).
work=table_sharing_$case_name${HDF5_USE_FILE_LOCKING:+_locking_$HDF5_USE_FILE_LOCKING}
rm -rf "$work" && mkdir "$work" || fail "cannot make $work"

case $case_name in
shared)
  sed "s|^table = .*|table = \"$work/shared/bridges.h5\"|" "$src/small_wet.toml" >"$work/scene.toml"
  for k in 1 2 3; do
    "$dem" tables "$work/scene.toml" -j1 >"$work/out$k" 2>"$work/err$k" &
    pids[$k]=$!
  done
  for k in 1 2 3; do
    wait "${pids[$k]}" || fail "dem tables $k exited $?: $(tail -3 "$work/err$k")"
  done
  cat "$work"/err*
  generated=$(cat "$work"/out* | grep -c ": generated$")
  [ "$generated" -eq 1 ] || fail "$generated processes generated the table, expected 1"
  used=$(cat "$work"/err* | grep -c "using $work/shared/bridges.h5")
  [ "$used" -eq 2 ] || fail "$used processes said they use the other's table, expected 2"
  ls "$work/shared" | grep -q partial && fail "temporary files left: $(ls "$work/shared")"
  ;;
accuracy)
  "$python" -c "import h5py" 2>/dev/null || { echo "SKIP: $python has no h5py (python3-h5py)"; exit 77; }
  cp fixture_wet/bridges.h5 "$work/bridges.h5" || fail "no fixture table"
  "$python" "$src/../bridgegen/tamper_table.py" "$work/bridges.h5" accuracy_tiny || fail "h5py"
  sed "s|^table = .*|table = \"$work/bridges.h5\"|" "$src/small_wet.toml" >"$work/scene.toml"
  "$dem" tables "$work/scene.toml" --check 50 -j2 >"$work/out" 2>"$work/err"
  rc=$?
  cat "$work/err"
  [ $rc -eq 1 ] || fail "dem tables --check exited $rc, expected 1"
  grep -q "force error .* is above .*10 x the stated 1.00e-15" "$work/err" || fail "no force error"
  "$dem" run "$work/scene.toml" -o "$work/run" --quiet -j2 >"$work/run_out" 2>"$work/run_err"
  rc=$?
  cat "$work/run_err"
  [ $rc -eq 1 ] || fail "dem run exited $rc, expected 1"
  grep -q "identity residual of the bridges is .* above" "$work/run_err" || fail "no identity message"
  ;;
*) fail "unknown case $case_name" ;;
esac
echo "ok: $case_name"
