#!/usr/bin/env bash
# The main job: builds coexplore (installing what it needs), fuses the bundled
# example observation into a map, then runs the quick study (configs/quick.yaml:
# every environment and objective, 2 seeds, 90 s) and says where its report is.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
out=${1:-out}
./build/src/coexplore/cli/coexplore map --config examples/simple_scene/config.yaml \
  --human examples/simple_scene/human.yaml --robot examples/simple_scene/robot.yaml --out "$out/example_map"
echo "main: example map in $out/example_map (map.bt opens in octovis, cells.ply in MeshLab, stats.json)"
./build/src/coexplore/cli/coexplore study --config configs/quick.yaml --out "$out/quick_study"
echo "main: quick study report: $out/quick_study/report.md"
echo "main: figures: $out/quick_study/fig_entropy_*.png, fig_trajectories.png, fig_planning_time.png"
