#!/usr/bin/env bash
# Installs dependencies, builds, and runs the test suite with CTest.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$@"
# Style: every C++ source in .clang-format's layout, and clang-tidy with .clang-tidy over the
# modules' translation units, warnings as errors (scripts/lint.sh; about 4 minutes on 2 cores).
BUILD_DIR="${BUILD_DIR:-$root/build}" "$root/scripts/lint.sh"
# Sanitizer builds: HDF5's own leaks on corrupt files are not the project's (tests/sanitizer/).
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/tests/sanitizer/lsan.supp}"
ctest --test-dir "${BUILD_DIR:-$root/build}" --output-on-failure -j"$(nproc)"
