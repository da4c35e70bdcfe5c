#!/usr/bin/env bash
# Installs the Debian 12 packages the engine needs, and only those that are missing.
# Idempotent: a second run installs nothing. Needs root (or sudo) only when something is missing.
set -euo pipefail
PKGS=(
  cmake g++ make
  libeigen3-dev libhdf5-dev hdf5-tools libgtest-dev
  libopenvdb-dev libopenvdb-tools libtbb-dev libblosc-dev libimath-dev libboost-iostreams-dev
  libtomlplusplus-dev libcli11-dev
  python3 python3-numpy python3-h5py python3-matplotlib python3-openvdb
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PKGS[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get -o DPkg::Lock::Timeout=600 update -qq
$SUDO apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends "${missing[@]}"
