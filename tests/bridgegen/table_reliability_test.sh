#!/usr/bin/env bash
# Table files under faults (docs/reliability.md "Tables"), through the bridgegen CLI:
#   full_disk   a table write on a full disk exits 1 with the OS error, leaves nothing behind
#               (a small tmpfs if mounting is permitted, else the ENOSPC LD_PRELOAD shim; exit
#               77, skipped, if neither works)
#   partial     `info` and `query` on a temporary file say it is an unfinished generation
#   parallel    three `bridgegen table` writing one new path at once all succeed, the table
#               reads, no temporary file is left
#   tamper      tables rewritten with h5py are refused: by their digests, and with the digests
#               removed (as an older file) by the physics self-check
# usage: table_reliability_test.sh CASE BRIDGEGEN SHIM PYTHON SCRIPT_DIR
set -u
case_name=$1 bridgegen=$2 shim=$3 python=$4 here=$5
work=$(mktemp -d "${TMPDIR:-/tmp}/table_reliability.XXXXXX")
cleanup() {
  if mountpoint -q "$work/small" 2>/dev/null; then umount "$work/small"; fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
small_table() { "$bridgegen" table -o "$1" --ratio-nodes 4 --suction-nodes 8 --gap-nodes 8 --threads 2 >/dev/null 2>&1; }

case $case_name in
full_disk)
  mkdir -p "$work/small"
  target="$work/small/t.h5"
  env=()
  if mount -t tmpfs -o size=256k tmpfs "$work/small" 2>/dev/null; then
    echo "full disk: a 256 kB tmpfs"
  elif ldd "$bridgegen" | grep -q libasan; then
    echo "SKIP: cannot mount a tmpfs, and the shim cannot go under AddressSanitizer"; exit 77
  elif [ -f "$shim" ]; then
    echo "full disk: ENOSPC after 64 kB through $shim"
    env=(LD_PRELOAD="$shim" ENOSPC_SHIM_PATH="$work/small/")
  else
    echo "SKIP: cannot mount a tmpfs and no shim"; exit 77
  fi
  env "${env[@]}" "$bridgegen" table -o "$target" --preset coarse --threads 2 >"$work/out" 2>"$work/err"
  rc=$?
  cat "$work/err" | tail -2
  [ $rc -eq 1 ] || fail "exit code $rc, expected 1"
  grep -q "cannot write bridge table file '$target'" "$work/err" || fail "no message naming the file"
  grep -q "No space left on device" "$work/err" || fail "no OS error in the message"
  [ ! -e "$target" ] || fail "a file was left at $target"
  ls "$work/small" | grep -q partial && fail "a temporary file was left: $(ls "$work/small")"
  ;;
partial)
  small_table "$work/t.h5" || fail "cannot generate"
  for name in t.h5.partial t.h5.partial.4242.deadbeef; do
    cp "$work/t.h5" "$work/$name"
    "$bridgegen" info "$work/$name" >/dev/null 2>"$work/err" && fail "info read $name"
    grep -q "temporary file of a table generation that did not finish" "$work/err" ||
      fail "info: $(cat "$work/err")"
    "$bridgegen" query --table "$work/$name" --ratio 1.5 --theta 10 --suction 1 --gap 0.01 \
      >/dev/null 2>"$work/err" && fail "query read $name"
    grep -q "did not finish" "$work/err" || fail "query: $(cat "$work/err")"
  done
  ;;
parallel)
  for k in 1 2 3; do
    "$bridgegen" table -o "$work/shared.h5" --ratio-nodes 4 --suction-nodes 16 --gap-nodes 8 \
      --threads 1 >"$work/out$k" 2>"$work/err$k" &
    pids[$k]=$!
  done
  for k in 1 2 3; do
    wait "${pids[$k]}" || fail "writer $k exited $?: $(tail -2 "$work/err$k")"
  done
  "$bridgegen" info "$work/shared.h5" >/dev/null || fail "the shared table does not read"
  ls "$work" | grep -q partial && fail "temporary files left: $(ls "$work")"
  ;;
tamper)
  "$python" -c "import h5py" 2>/dev/null || { echo "SKIP: $python has no h5py (python3-h5py)"; exit 77; }
  small_table "$work/good.h5" || fail "cannot generate"
  "$bridgegen" info "$work/good.h5" >/dev/null || fail "the honest table is refused"
  cp "$work/good.h5" "$work/old.h5"
  "$python" "$here/tamper_table.py" "$work/old.h5" none --drop-digests || fail "h5py"
  "$bridgegen" info "$work/old.h5" >"$work/out" || fail "a table without digests is refused"
  grep -q "no content digests" "$work/out" || fail "no note on the missing digests"
  "$python" "$here/tamper_table.py" "$work/good.h5" all || fail "h5py"
  for mode in force_x2 force_negated volume_x2 rupture_gap_x2; do
    for drop in "" .nodigests; do
      bad="$work/good.h5.$mode$drop.h5"
      [ -f "$bad" ] || fail "no $bad"
      "$bridgegen" info "$bad" >/dev/null 2>"$work/err" && fail "$mode$drop was accepted"
      expected="does not match its content digest"
      [ -n "$drop" ] && expected="fails the physics self-check"
      grep -q "$expected" "$work/err" || fail "$mode$drop: $(cat "$work/err")"
      echo "$mode ${drop:-(digests kept)}: $(sed 's/.*: group/group/' "$work/err" | cut -c1-150)"
    done
  done
  ;;
*) fail "unknown case $case_name" ;;
esac
echo "ok: $case_name"
