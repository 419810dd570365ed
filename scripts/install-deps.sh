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
