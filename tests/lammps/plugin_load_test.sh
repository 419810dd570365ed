#!/usr/bin/env bash
# plugin_load_test.sh LMP PLUGIN LMP_PENDULAR EXAMPLE TABLE [MPIEXEC]
# `plugin load PLUGIN` in a plain LAMMPS `lmp` built with the PLUGIN package: pair style pendular
# is listed as a plugin, and the two-spheres example (EXAMPLE) prints the same thermo rows, to the
# last digit, as lmp_pendular (the same library, registered by the driver), serially and, with
# MPIEXEC, on two ranks. Exit code 77 (CTest: skipped) when LMP is missing or has no PLUGIN
# package, as Debian's LAMMPS (configure with -DPENDULAR_LAMMPS_ROOT=a LAMMPS built with PLUGIN).
set -euo pipefail
lmp=$1 plugin=$2 driver=$3 example=$4 table=$5 mpiexec=${6:-}

if [ -z "$lmp" ] || [ ! -x "$lmp" ]; then
  echo "skipped: no LAMMPS executable lmp found next to the LAMMPS built against"
  exit 77
fi
if ! "$lmp" -h </dev/null | sed -n '/^Installed packages:/,/^List of individual style/p' |
  grep -qw PLUGIN; then
  echo "skipped: $lmp has no PLUGIN package (plugin load needs a LAMMPS built with" \
    "-DPKG_PLUGIN=on: configure with -DPENDULAR_LAMMPS_ROOT=its build tree or prefix)"
  exit 77
fi

# The thermo rows of a LAMMPS output (between each "Step" header and "Loop time").
thermo_rows() { awk '/^ *Step /{on=1; print; next} /^Loop time/{on=0} on' "$1"; }

status=0
printf 'plugin load %s\nplugin list\ninclude %s\n' "$plugin" "$example" >plugin_two_spheres.in
for ranks in 1 2; do
  launch=()
  if [ "$ranks" -gt 1 ]; then
    [ -n "$mpiexec" ] || continue
    launch=("$mpiexec" --oversubscribe -np "$ranks")
  fi
  "${launch[@]}" "$lmp" -in plugin_two_spheres.in -var table "$table" -log none \
    >plugin_np$ranks.out 2>&1 || { echo "np $ranks: lmp failed:"; tail -20 plugin_np$ranks.out; exit 1; }
  "${launch[@]}" "$driver" -in "$example" -var table "$table" -log none \
    >driver_np$ranks.out 2>&1 || { echo "np $ranks: lmp_pendular failed:"; tail -20 driver_np$ranks.out; exit 1; }
  if ! grep -q '^Loading plugin: pendular' plugin_np$ranks.out ||
    ! grep -q 'pair style plugin pendular' plugin_np$ranks.out; then
    echo "np $ranks: the plugin was not loaded:"
    head -30 plugin_np$ranks.out
    status=1
    continue
  fi
  rows=$(thermo_rows plugin_np$ranks.out | wc -l)
  if [ "$rows" -lt 10 ]; then
    echo "np $ranks: only $rows thermo rows with the plugin"
    status=1
  elif ! diff <(thermo_rows plugin_np$ranks.out) <(thermo_rows driver_np$ranks.out); then
    echo "np $ranks: the plugin's thermo rows differ from lmp_pendular's"
    status=1
  else
    echo "np $ranks: $rows thermo rows identical; $(grep 'bridge ruptured' plugin_np$ranks.out)"
  fi
  grep -q 'bridge ruptured at d = 0.0109' plugin_np$ranks.out ||
    { echo "np $ranks: no rupture at the table's d_rupt (0.0109)"; status=1; }
done
exit $status
