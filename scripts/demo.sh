#!/usr/bin/env bash
# The main job on the built-in default world: install what is missing, build, map
# maps/office.yaml into out/office.bt and describe the map.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
mkdir -p out
./build/tools/vantage info maps/office.yaml
./build/tools/vantage map maps/office.yaml -o out/office.bt --force
./build/tools/vantage info out/office.bt
