#!/usr/bin/env bash
# Installs the Debian 12 packages FELT builds against, only those still missing.
set -euo pipefail
# ccache: rebuilds on this machine compile only what changed (the presets use it);
# clang-format: scripts/check-format.sh, run by CI.
packages=(cmake ninja-build g++ pkg-config ccache clang-format
  pybind11-dev python3-dev python3-numpy python3-pytest
  libopenvdb-dev libtbb-dev libblosc-dev libboost-iostreams-dev libfftw3-dev
  libopenexr-dev libimath-dev libpng-dev libcli11-dev libgtest-dev libbenchmark-dev)
# scripts/fuzz.sh builds the libFuzzer targets with clang: FELT_DEPS_FUZZ=1 adds it.
if [ "${FELT_DEPS_FUZZ:-0}" = 1 ]; then packages+=(clang libclang-rt-14-dev); fi
# The peers felt_bench measures against (P3: OpenVDB AX): FELT_DEPS_PEERS=1 adds them.
if [ "${FELT_DEPS_PEERS:-0}" = 1 ]; then packages+=(libopenvdb-ax-dev); fi

# Installs those of the given packages that are missing (with apt-get, as root).
install_missing() {
  local missing=() p sudo_cmd=""
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -gt 0 ] || return 0
  echo "installing: ${missing[*]}" >&2
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq &&
    DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

install_missing "${packages[@]}"
# The farm test starts a Slurm cluster on this machine (tests/cli/farm_slurm.sh); without
# these packages it is skipped, so a failure here is a warning, not the end of set-up.
install_missing slurm-wlm munge || echo "warning: could not install slurm-wlm and munge: the Slurm farm test will be skipped" >&2
