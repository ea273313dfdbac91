// map subcommand: fuses a human observation (which marks the ROI) and any robot
// observations into the shared map, and writes map.bt, cells.ply, stats.json.
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <spdlog/spdlog.h>
#include <string>
#include <vector>

#include "coexplore/cli/commands.h"
#include "coexplore/engine/explorer_config.h"
#include "coexplore/experiments/map_fusion.h"
#include "coexplore/io/observation.h"

namespace coexplore::cli {
namespace {

struct MapArgs {
  std::string config, human, out;
  std::vector<std::string> robots;
};

void run_map(const MapArgs& args) {
  // The engine's config file (what `replay` and Python's load_config take), checked whole.
  const MapConfig config = load_explorer_config(args.config).map;

  const ObservationSpec human = read_observation_file(args.human);
  std::vector<ObservationSpec> robots;
  for (const auto& r : args.robots) robots.push_back(read_observation_file(r));

  const FusedMap map = fuse_observations(config, human, robots);
  int64_t skipped = 0;
  for (const FusedObservation& o : map.observations) {
    skipped += o.report.skipped_nonfinite;
    spdlog::info("{} ({}): {} points fused ({} rays, {} hits, {} no return), {} below min range, {} non-finite "
                 "skipped{}",
                 o.file, o.sensor, o.points, o.report.rays, o.report.hits, o.report.no_return, o.below_min_range,
                 o.report.skipped_nonfinite, o.sensor == "human" ? fmt::format(", {} ROI cells marked", o.roi_marked) : "");
  }
  if (skipped > 0) spdlog::warn("skipped {} non-finite (NaN/inf) points; they were not integrated", skipped);
  write_map_outputs(map, args.out);
  const MapCounts c = map.grid().counts();
  spdlog::info("map: {} cells ({} unknown, {} free, {} occupied), {} ROI; entropy {:.1f} bits, ROI {:.1f} bits",
               map.grid().num_cells(), c.unknown, c.free, c.occupied, c.roi, map.grid().map_entropy_bits(),
               map.grid().roi_entropy_bits());
  spdlog::info("wrote {}/map.bt, cells.ply, stats.json", args.out);
}

}  // namespace

void register_map_command(CLI::App& app) {
  auto args = std::make_shared<MapArgs>();
  CLI::App* cmd = app.add_subcommand("map", "fuse a human observation (marks the ROI) and robot observations into a map");
  cmd->add_option("--config", args->config, "YAML config: grid, human and robot sensors")->required();
  cmd->add_option("--human", args->human, "the human's observation YAML (pose + cloud or depth image)")->required();
  cmd->add_option("--robot", args->robots, "a robot observation YAML (repeatable, fused in order)");
  cmd->add_option("--out", args->out, "output folder for map.bt, cells.ply, stats.json")->required();
  cmd->callback([args] { run_map(*args); });
}

}  // namespace coexplore::cli
