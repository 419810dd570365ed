#!/usr/bin/env bash
# Installs dependencies, builds, and runs the project's main job on its
# built-in default: one exact bridge, its family (CSV + PNG), then the default
# 1,000-sphere packing dry and wet (capillary bridges from a generated table
# slice, the muUNSAT decomposition) along one loading path, plotted dry against
# wet (out/dem-default/stress.png). Outputs go to out/ (or $OUT_DIR).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${OUT_DIR:-$root/out}
build=${BUILD_DIR:-$root/build}
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
mkdir -p "$out"
bridgegen="$build/bridgegen/bridgegen"

echo "== bridgegen: equal glass beads, theta = 10 deg, s = u_c R1/gamma = 25, gap 0.02 R1"
"$bridgegen" solve --ratio 1 --theta 10 --suction 25 --gap 0.02 | tee "$out/bridge.json"
echo "== bridgegen: the delta1 family of r = 1.2, theta = 10 deg, s = 25"
"$bridgegen" family --ratio 1.2 --theta 10 --suction 25 --samples 200 --output "$out/family.csv"
/usr/bin/python3 "$root/scripts/plot_family.py" "$out/family.csv" "$out/family.png"

dem="$build/dem/dem"
runs="$out/dem-default"
rm -rf "$runs"
echo "== dem: the wet scene's bridge table slice (r, s range of the default packing's spheres at u_c = 25 kPa)"
mkdir -p "$runs/wet"
"$dem" tables "$root/dem/scenes/default_wet.toml" --output "$runs/wet/bridge_table.h5"
echo "== dem: default dry scene: 1,000 spheres prepared at 10 kPa, then loaded along R = 1 to 1 %"
"$dem" run "$root/dem/scenes/default.toml" --output "$runs/dry"
echo "== dem: the same packing made wet (sigma^cont held at 10 kPa), then the same loading"
"$dem" run "$root/dem/scenes/default_wet.toml" --from "$runs/dry/prepared.state" --output "$runs/wet"
echo "== dry against wet"
/usr/bin/python3 "$root/scripts/plot_default.py" "$runs"
echo "outputs in $out"
