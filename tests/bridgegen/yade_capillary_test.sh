#!/bin/sh
# Exports capillary files for theta = 0 and 30 degrees with `bridgegen export-yade` (Yade's
# historical grid and radius ratios) and runs yade_capillary_check.py in a headless Yade on
# them. Exits 77 (CTest: skipped) when Yade is not installed.
# Usage: yade_capillary_test.sh BRIDGEGEN SOURCE_DIR [REPORT_CSV]
set -eu
bridgegen=$1
source_dir=$2
if ! command -v yade >/dev/null 2>&1; then
  echo "yade is not installed (Debian package yade): skipped"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bridgegen" export-yade --theta 0 --output "$work/theta0" --quiet
"$bridgegen" export-yade --theta 30 --output "$work/theta30" --quiet
BRIDGEGEN=$bridgegen YADE_FILES_0=$work/theta0 YADE_FILES_30=$work/theta30 \
  REPORT_CSV=${3:-} yade -n -x "$source_dir/yade_capillary_check.py"
