#!/usr/bin/env bash
# The main job on the built-in default world: install what is missing, build, map
# maps/office.yaml into out/office.bt, bake it into out/office_bundle (containers, viewpoints,
# visibility, strengths, heatmaps) and describe both.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
mkdir -p out
./build/tools/vantage info maps/office.yaml
./build/tools/vantage map maps/office.yaml -o out/office.bt --force
./build/tools/vantage info out/office.bt
./build/tools/vantage bake out/office.bt --semantics maps/semantics.yaml -o out/office_bundle --force
./build/tools/vantage info out/office_bundle
echo "demo: heatmaps of viewpoint strength in out/office_bundle/heatmap_*.png (fused: heatmap_fused.png)"
