#!/usr/bin/env bash
# Installs the Debian 12 packages vantage needs (run as root; idempotent: skips what is present).
set -euo pipefail
pkgs=(
  build-essential cmake pkg-config git clang-format
  libeigen3-dev libembree-dev libtbb-dev liboctomap-dev libsuitesparse-dev
  libassimp-dev libtinyxml2-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libpng-dev libssl-dev libgtest-dev libgmock-dev libbenchmark-dev
  libpcl-dev libflann-dev liblz4-dev libopenmpi-dev openmpi-bin
  python3 python3-numpy python3-scipy python3-matplotlib python3-pil python3-pytest python3-venv time
  # The sanitizer build and the fuzz targets (scripts/sanitize.sh, tests/fuzz): clang with its
  # ASan/UBSan/libFuzzer runtimes; ninja builds it a little faster than make
  clang libclang-rt-14-dev ninja-build
  # ROS 1 from Debian's own archive (the node in ros/ and its rostest; PLATFORM-NOTES.md)
  ros-core-dev rosbash catkin python3-rostest python3-rosbag librosbag-dev
  libactionlib-dev python3-actionlib libmove-base-msgs-dev python3-move-base-msgs
  libnav-msgs-dev python3-nav-msgs libsensor-msgs-dev python3-sensor-msgs
  libgeometry-msgs-dev python3-geometry-msgs libvisualization-msgs-dev
  python3-visualization-msgs libstd-srvs-dev python3-std-srvs libtf2-ros-dev python3-tf2-ros
)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#pkgs[@]} packages present"
elif [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}; run this script as root (or: sudo apt-get install ${missing[*]})" >&2
  exit 1
else
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# roslaunch needs localhost to resolve (PLATFORM-NOTES.md).
if ! getent hosts localhost > /dev/null && [ "$(id -u)" -eq 0 ]; then
  echo "127.0.0.1 localhost" >> /etc/hosts
fi

# Python: a virtual environment of Debian's Python 3 that sees its numpy, scipy, matplotlib and
# pytest, with nanobind and scikit-build-core from PyPI (Debian 12 has neither). The build finds
# it (scripts/build.sh); `pip install .` needs only the last two.
cd "$(dirname "$0")/.."
venv_pkgs=(nanobind==3.1.0 scikit-build-core==1.2.0)
if [ ! -x .venv/bin/python ]; then
  /usr/bin/python3 -m venv --system-site-packages .venv
fi
if ! .venv/bin/python -c "import nanobind, scikit_build_core" 2> /dev/null; then
  echo "install-deps: installing ${venv_pkgs[*]} into .venv (PyPI)"
  if ! .venv/bin/pip install -q "${venv_pkgs[@]}"; then
    if [ "${VANTAGE_NO_PYTHON:-0}" = 1 ]; then
      echo "install-deps: no nanobind (PyPI unreachable?): the Python module and the ROS tests are left out (VANTAGE_NO_PYTHON=1)" >&2
    else
      echo "install-deps: could not install ${venv_pkgs[*]} from PyPI; without network, set VANTAGE_NO_PYTHON=1 to build without the Python module (and the ROS tests, whose camera uses it)" >&2
      exit 1
    fi
  fi
fi
