#!/usr/bin/env bash
# Installs the Debian 12 packages vantage needs (run as root; idempotent: skips what is present).
set -euo pipefail
pkgs=(
  build-essential cmake pkg-config git clang-format
  libeigen3-dev libembree-dev libtbb-dev liboctomap-dev libsuitesparse-dev
  libassimp-dev libtinyxml2-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libpng-dev libssl-dev libgtest-dev libgmock-dev libbenchmark-dev
  libpcl-dev libflann-dev liblz4-dev
  python3 python3-numpy python3-scipy time
)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#pkgs[@]} packages present"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}; run this script as root (or: sudo apt-get install ${missing[*]})" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
