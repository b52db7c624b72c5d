#!/usr/bin/env bash
# The ROS tests' inputs beside the default world's bake (the office_bundle test): a small model
# store of two primitives (a 7.5 cm cube and a bottle-sized cylinder), and the world with a cube on the meeting table
# for the camera to render (the bake's map has no cube, as a map made before the object arrived).
# usage: prepare.sh OUT VANTAGE_BINARY SOURCE_DIR
set -euo pipefail
out=$1 v=$2 src=$3
mkdir -p "$out"
"$v" train "$src/maps/objects.yaml" --only wood_cube_7_5cm,beer --azimuths 8 \
  --distances 1.0,1.4,1.9,2.6 --heights 1.0 --test-scenes 2 -q -o "$out/models" --force > /dev/null
sed 's|^start_poses:|  - {name: target_cube, class: "object:cube", box: {size: [0.075, 0.075, 0.075]}, pose: [9.95, 5.6, 0.7975, 0, 0, 0.3]}\n\nstart_poses:|' \
  "$src/maps/office.yaml" > "$out/office_with_cube.yaml"
grep -q target_cube "$out/office_with_cube.yaml"
echo "prepared $out: models (cube, water_bottle), office_with_cube.yaml"
