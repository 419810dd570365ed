#!/usr/bin/env bash
# Installs dependencies, builds, and runs the test suite with CTest.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$@"
# Style first: every C++ source in .clang-format's layout (a few seconds; scripts/lint.sh).
"$root/scripts/lint.sh" format
ctest --test-dir "${BUILD_DIR:-$root/build}" --output-on-failure -j"$(nproc)"
