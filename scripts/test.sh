#!/usr/bin/env bash
# Sets up and runs every test: install what is missing, check the formatting, build, ctest.
# Each step's wall time is printed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$(date +%s)
./scripts/install-deps.sh
t1=$(date +%s)
./scripts/check-format.sh
t2=$(date +%s)
./scripts/build.sh
t3=$(date +%s)
cd build
rc=0
ctest --output-on-failure -j"$(nproc)" "$@" || rc=$?
t4=$(date +%s)
echo "== test: install-deps $((t1 - t0)) s, format $((t2 - t1)) s, build $((t3 - t2)) s, ctest $((t4 - t3)) s"
exit $rc
