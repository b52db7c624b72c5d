#!/usr/bin/env bash
# The main job on the built-in default world: install what is missing, build, map
# maps/office.yaml into out/office.bt, bake it into out/office_bundle (containers, viewpoints,
# visibility, strengths, heatmaps), describe both, plan the next view from start pose A and
# simulate a whole search with its path plot.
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
# One search from the world's start pose A with the paper's policy, and its path plot.
./build/tools/vantage plan out/office_bundle --pose 1.0,1.0,0
./build/tools/vantage sim out/office_bundle --start 1.0,1.0,0 --policy viewpoint_time --plot out/office_search.png
echo "demo: heatmaps of viewpoint strength in out/office_bundle/heatmap_*.png (fused: heatmap_fused.png);"
echo "demo: the search path in out/office_search.png"
