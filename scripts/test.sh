#!/usr/bin/env bash
# Sets up and runs every test: install what is missing, check the formatting, build, ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/check-format.sh
./scripts/build.sh
cd build
ctest --output-on-failure -j"$(nproc)" "$@"
