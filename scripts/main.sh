#!/usr/bin/env bash
# The main job: builds coexplore (installing what it needs) and fuses the
# bundled example observation into a map.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
out=${1:-out/example_map}
./build/src/coexplore/cli/coexplore map --config examples/simple_scene/config.yaml \
  --human examples/simple_scene/human.yaml --out "$out"
echo "main: map written to $out (map.bt opens in octovis, cells.ply in MeshLab, stats.json)"
