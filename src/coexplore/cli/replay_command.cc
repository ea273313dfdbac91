// coexplore replay: recorded human and robot sequences (TUM layout) streamed
// through the engine; writes the plans, the time series and the map.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

#include "coexplore/cli/commands.h"
#include "coexplore/experiments/replay.h"
#include "coexplore/objective/params.h"

namespace coexplore::cli {
namespace {

struct ReplayArgs {
  std::string config, human, robot, objective, out;
};

// Progress at every tenth of the events once the replay has run for 2 s
// (short replays stay quiet).
class ProgressLog {
 public:
  void operator()(size_t done, size_t total) {
    const size_t tenth = std::max<size_t>(1, total / 10);
    if (done == total || done % tenth != 0) return;
    if (std::chrono::steady_clock::now() - start_ < std::chrono::seconds(2)) return;
    spdlog::info("replay: {:.0f}% ({} of {} events)", 100.0 * double(done) / double(total), done, total);
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

void run_replay_command(const ReplayArgs& args) {
  ReplayConfig config = load_replay_config(args.config);
  if (!args.objective.empty()) {
    check_objective_name(args.objective);
    config.objective = args.objective;
  }
  std::error_code ec;
  if (std::filesystem::exists(args.out, ec) && !std::filesystem::is_directory(args.out, ec)) {
    throw std::runtime_error(args.out + ": exists and is not a directory");
  }
  const Sequence human = read_sequence(args.human);
  const Sequence robot = read_sequence(args.robot);
  ProgressLog log;
  const ReplayResult r = run_replay(config, human, robot, [&](size_t d, size_t n) { log(d, n); });
  write_replay_outputs(r, args.out);
  const nlohmann::json& c = r.counts;
  spdlog::info("replay ({}): human {} views fused of {} ({} outside the poses, {} beyond max_pose_gap); robot {} "
               "frames fused of {} ({} outside the poses, {} beyond max_pose_gap; {} waited for the first view)",
               config.objective, c["human"]["fused"].get<int64_t>(), c["human"]["frames"].get<int64_t>(),
               c["human"]["skipped_outside_poses"].get<int64_t>(), c["human"]["skipped_pose_gap"].get<int64_t>(),
               c["robot"]["fused"].get<int64_t>(), c["robot"]["frames"].get<int64_t>(),
               c["robot"]["skipped_outside_poses"].get<int64_t>(), c["robot"]["skipped_pose_gap"].get<int64_t>(),
               c["robot"]["deferred_to_first_view"].get<int64_t>());
  const nlohmann::json& p = c["plans"];
  spdlog::info("replay: {} plans ({} from state.txt, {} from poses; {} not planned: {} without a pose, {} from an "
               "invalid state); ROI entropy {:.0f} bits, map entropy {:.0f} bits; written to {}",
               p["rows"].get<int64_t>(), p["from_recorded_state"].get<int64_t>(), p["from_poses"].get<int64_t>(),
               p["skipped_no_pose"].get<int64_t>() + p["invalid_state"].get<int64_t>(),
               p["skipped_no_pose"].get<int64_t>(), p["invalid_state"].get<int64_t>(),
               r.explorer->map().roi_entropy_bits(), r.explorer->map().map_entropy_bits(), args.out);
  if (p["invalid_state"].get<int64_t>() > 0) {
    spdlog::warn("replay: first invalid planning state: {}", p["first_invalid_state"].get<std::string>());
  }
}

}  // namespace

void register_replay_command(CLI::App& app) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* cmd = app.add_subcommand("replay", "stream recorded human and robot sequences (TUM layout) through the "
                                               "engine: plans, time series and map");
  cmd->add_option("--config", args->config, "YAML config: grid, human, robot (+ objective, planning, replay)")
      ->required();
  cmd->add_option("--human", args->human, "the human's sequence folder (its frames mark the ROI)")->required();
  cmd->add_option("--robot", args->robot, "the robot's sequence folder")->required();
  cmd->add_option("--objective", args->objective, "csqmi, roi_csqmi or oavi (default: the config's, else oavi)");
  cmd->add_option("--out", args->out, "output folder: plans.csv, timeseries.csv, map.bt, cells.ply, stats.json")
      ->required();
  cmd->callback([args] { run_replay_command(*args); });
}

}  // namespace coexplore::cli
