#!/usr/bin/env bash
# Style checks of the C++ sources, read-only (nothing is rewritten):
# - clang-format --dry-run -Werror over every tracked .cpp, .hpp, .h and .inc (.clang-format);
# - clang-tidy with .clang-tidy over the translation units of the libraries (bridgegen/, tables/,
#   dem/, csv/, common/) and the headers they include, warnings as errors, from the compilation
#   database of a configured build (scripts/build.sh writes build/compile_commands.json).
# Usage: scripts/lint.sh [format|tidy] (both by default). Exit 0 when clean, 1 on findings.
# Environment: BUILD_DIR (build/), LINT_JOBS (nproc), CLANG_FORMAT, CLANG_TIDY (Debian's 14).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
jobs=${LINT_JOBS:-$(nproc)}
clang_format=${CLANG_FORMAT:-clang-format-14}
clang_tidy=${CLANG_TIDY:-clang-tidy-14}
what=${1:-all}
cd "$root"
status=0

if [[ $what == all || $what == format ]]; then
  mapfile -t sources < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.inc')
  if ! "$clang_format" --dry-run -Werror "${sources[@]}"; then
    echo "lint: clang-format: the files above differ from .clang-format's layout" >&2
    status=1
  fi
fi

if [[ $what == all || $what == tidy ]]; then
  database=$build/compile_commands.json
  if [[ ! -f $database ]]; then
    echo "lint: $database is missing: configure a build first (scripts/build.sh)" >&2
    exit 1
  fi
  # The modules' own translation units, as the database lists them (tests and benchmarks are
  # not checked: gtest's and benchmark's macros trip the naming rules).
  mapfile -t units < <(python3 - "$database" "$root" <<'PY'
import json, os, sys
database, root = sys.argv[1], sys.argv[2]
seen = set()
for entry in json.load(open(database)):
    path = os.path.normpath(os.path.join(entry["directory"], entry["file"]))
    rel = os.path.relpath(path, root)
    if rel.split(os.sep)[0] in ("bridgegen", "tables", "dem", "csv", "common") and rel not in seen:
        seen.add(rel)
        print(rel)
PY
)
  log=$(mktemp)
  trap 'rm -f "$log"' EXIT
  # One clang-tidy per unit, $jobs at a time; headers under the modules are checked where
  # they are included (each finding is reported once below).
  if ! printf '%s\n' "${units[@]}" |
      xargs -P "$jobs" -n 1 "$clang_tidy" -p "$build" --quiet --use-color=false \
        --header-filter="^$root/(bridgegen|tables|dem|csv|common)/" --warnings-as-errors='*' \
        >"$log" 2>&1; then
    status=1
  fi
  findings=$(grep -E '^[^ ]+:[0-9]+:[0-9]+: (warning|error):' "$log" | sort -u || true)
  if [[ -n $findings ]]; then
    echo "$findings"
    echo "lint: clang-tidy: $(wc -l <<<"$findings") finding(s) in ${#units[@]} translation units" >&2
    status=1
  elif ((status != 0)); then
    cat "$log" >&2
    echo "lint: clang-tidy failed (see above)" >&2
  fi
fi
exit $status
