#!/usr/bin/env bash
# The main job on the built-in default world: install what is missing, build, map
# maps/office.yaml into out/office.bt, bake it into out/office_bundle (containers, viewpoints,
# visibility, strengths, heatmaps), describe both, plan the next view from start pose A and
# simulate a whole search with its path plot; then the depth camera: render the Kinect frame of
# one view (a mug-sized cylinder on a desk, nguyen2012 noise), observe the container cells it shows
# and segment the object on the desk; then recognition: train a model store on the catalogue
# (a quick one: 12 bearings, 4 test scenes per object), recognise the objects of a frame with it,
# and simulate a search that stops when the mug is recognised.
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
# The depth camera at the view plan chooses from pose B, with a mug-sized cylinder on a desk.
./build/tools/vantage render maps/office.yaml --pose 1.05,7.25,5.4978 --bundle out/office_bundle \
  --object cylinder:0.04x0.1@2.2,6.0 --noise nguyen2012 --seed 1 \
  -o out/office_frame.pcd --preview out/office_frame.png --depth-png out/office_depth.png --force
./build/tools/vantage observe out/office_bundle --cloud out/office_frame.pcd --pose 1.05,7.25,5.4978 \
  --write-explored out/office_explored.npy --plot out/office_observed.png --force
./build/tools/vantage recognize out/office_frame.pcd --pose 1.05,7.25,5.4978 --bundle out/office_bundle \
  --labels out/office_segments.pcd --force
./build/tools/vantage sim out/office_bundle --start 1.0,1.0,0 --sensor rendered --world maps/office.yaml --noise nguyen2012
# Recognition needs the object meshes of ../shared/data/objects; without them, the catalogue's
# primitives (two cubes and a bottle-sized cylinder).
only=()
[ -d ../shared/data/objects ] || only=(--only wood_cube_5cm,wood_cube_7_5cm,beer)
./build/tools/vantage train maps/objects.yaml -o out/models "${only[@]}" --azimuths 12 --test-scenes 4 --force
object=mug; cls=mug
[ -d ../shared/data/objects ] || { object=beer; cls=water_bottle; }
./build/tools/vantage render maps/office.yaml --pose 1.05,7.25,5.4978 --bundle out/office_bundle \
  --object "$object@2.2,6.0" --object wood_cube_7_5cm@2.0,5.75 --noise nguyen2012 --seed 2 \
  -o out/office_objects.pcd --force
./build/tools/vantage recognize out/office_objects.pcd --pose 1.05,7.25,5.4978 --bundle out/office_bundle \
  --models out/models --labels out/office_objects_labels.pcd --force
./build/tools/vantage sim out/office_bundle --start 1.0,1.0,0 --sensor rendered --world maps/office.yaml \
  --find "$cls" --models out/models --plot out/office_find.png
echo "demo: heatmaps of viewpoint strength in out/office_bundle/heatmap_*.png (fused: heatmap_fused.png);"
echo "demo: the search path in out/office_search.png; the rendered frame in out/office_frame.png"
echo "demo: (PCD: out/office_frame.pcd), the cells it showed in out/office_observed.png;"
echo "demo: the model store in out/models (pr_curves.png, confusion.png), the search that found"
echo "demo: the object in out/office_find.png"
