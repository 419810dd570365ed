#!/usr/bin/env bash
# Installs the Debian packages the project builds and runs with (idempotent: a
# machine that already has them skips apt entirely).
set -euo pipefail
packages=(
  cmake g++ make git pkg-config
  libsundials-dev libeigen3-dev libhdf5-dev libgsl-dev
  libcli11-dev libfmt-dev libtomlplusplus-dev libxxhash-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-matplotlib python3-h5py
  python3-dev python3-pybind11 pybind11-dev python3-pytest
  # Yade (about 1 GB installed with its dependencies): the capillary-file test runs its
  # capillary law on files from `bridgegen export-yade`; the test skips without it.
  yade
  clang-format-14 clang-tidy-14
  # lammps/ (optional module): Debian's LAMMPS, MPI, and dpkg-dev to unpack its source package
  lammps liblammps-dev python3-lammps openmpi-bin libopenmpi-dev dpkg-dev xz-utils
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# LAMMPS's -dev package lacks some headers a pair style with history needs (neigh_request.h,
# fix_neigh_history.h, fix_dummy.h, ...) and the fmt it bundles: they come from Debian's source
# package of the installed version, unpacked (headers only) outside the repository. A deb-src
# entry for the same archive as the binary packages is added when none exists.
lammps_version=$(dpkg-query -W -f='${source:Version}' lammps 2>/dev/null || true)
lammps_cache=${PENDULAR_LAMMPS_CACHE:-/var/cache/pendular/lammps-source}
if [ -n "$lammps_version" ] && [ ! -f "$lammps_cache/$lammps_version/src/neigh_request.h" ]; then
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  if ! apt-get indextargets 2>/dev/null | grep -q '^Identifier: Sources'; then
    if [ -f /etc/apt/sources.list.d/debian.sources ]; then
      sed -e 's/^Types: deb$/Types: deb-src/' /etc/apt/sources.list.d/debian.sources |
        $sudo_cmd tee /etc/apt/sources.list.d/pendular-deb-src.sources >/dev/null
    elif [ -f /etc/apt/sources.list ]; then
      grep '^deb ' /etc/apt/sources.list | sed -e 's/^deb /deb-src /' |
        $sudo_cmd tee /etc/apt/sources.list.d/pendular-deb-src.list >/dev/null
    fi
    $sudo_cmd apt-get update -qq
  fi
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  (cd "$tmp" && apt-get source -qq --download-only "lammps=$lammps_version" >/dev/null 2>&1)
  tar -xJf "$tmp"/lammps_*.orig.tar.xz -C "$tmp" --wildcards --no-wildcards-match-slash \
    'lammps-*/src/*.h' 'lammps-*/src/*/*.h'
  $sudo_cmd mkdir -p "$lammps_cache/$lammps_version"
  $sudo_cmd rm -rf "$lammps_cache/$lammps_version/src"
  $sudo_cmd mv "$tmp"/lammps-*/src "$lammps_cache/$lammps_version/src"
  echo "LAMMPS headers of $lammps_version in $lammps_cache/$lammps_version/src"
fi
