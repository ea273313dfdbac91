// coexplore replay: recorded human and robot frames (two TUM-layout
// sequences, or a ROS 1 bag in a build with the ROS layer) streamed through
// the engine; writes the plans, the time series and the map.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "coexplore/cli/commands.h"
#include "coexplore/cli/validators.h"
#include "coexplore/experiments/replay.h"
#include "coexplore/objective/params.h"
#if COEXPLORE_HAVE_ROS
#include "coexplore/ros/bag_replay.h"
#endif

namespace coexplore::cli {
namespace {

struct ReplayArgs {
  std::string config, human, robot, objective, out, bag;
  std::string human_topic = "/human/depth", robot_topic = "/robot/depth", world_frame = "map";
  double depth_scale = 0.001;
};

// "3 fused of 5 (skipped: 2 pose_gap)": a stream's counts, whatever its source skips for.
std::string stream_summary(const nlohmann::json& c) {
  const std::string skipped = skipped_summary(c);
  return fmt::format("{} fused of {}{}", c["fused"].get<int64_t>(), c["frames"].get<int64_t>(),
                     skipped.empty() ? "" : " (skipped: " + skipped + ")");
}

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
  std::optional<Sequence> human, robot;  // the input reads their images as it goes
  ReplayInput input;
  if (!args.bag.empty()) {
#if COEXPLORE_HAVE_ROS
    ros1::BagTopics topics;
    topics.human = args.human_topic;
    topics.robot = args.robot_topic;
    topics.world_frame = args.world_frame;
    topics.depth_scale = args.depth_scale;
    input = ros1::bag_replay_input(args.bag, topics, config);
#else
    throw std::runtime_error(args.bag + ": --bag needs the ROS layer, and this build has none "
                                        "(configure with -DCOEXPLORE_ROS=ON)");
#endif
  } else {
    human.emplace(read_sequence(args.human));
    robot.emplace(read_sequence(args.robot));
    input = sequence_replay_input(config, *human, *robot);
  }
  ProgressThrottle throttle;
  const ReplayResult r = run_replay(config, input, [&](size_t done, size_t total, double t) {
    if (throttle.due()) {
      spdlog::info("replay: {:.0f}% at t = {:.1f} s ({} of {} events)", 100.0 * double(done) / double(total), t,
                   done, total);
    }
  });
  write_replay_outputs(r, args.out);
  const nlohmann::json& c = r.counts;
  spdlog::info("replay ({}): human views {}; robot frames {}, {} of them older than the first view", config.objective,
               stream_summary(c["human"]), stream_summary(c["robot"]), c["robot"]["deferred_to_first_view"].get<int64_t>());
  const nlohmann::json& p = c["plans"];
  spdlog::info("replay: {} plans{} ({} from state.txt, {} from poses; {} not planned: {} without a pose, {} from an "
               "invalid state); ROI entropy {:.0f} bits, map entropy {:.0f} bits; written to {}",
               p["rows"].get<int64_t>(), p["at_recorded_stamps"].get<bool>() ? " at plans.txt's stamps" : "",
               p["from_recorded_state"].get<int64_t>(), p["from_poses"].get<int64_t>(),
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
  CLI::App* cmd = app.add_subcommand("replay", "stream recorded human and robot frames (TUM-layout sequences or a "
                                               "ROS 1 bag) through the engine: plans, time series and map");
  cmd->add_option("--config", args->config, "YAML config: grid, human, robot (+ objective, planning, replay)")
      ->required();
  CLI::Option* human = cmd->add_option("--human", args->human, "the human's sequence folder (its frames mark the ROI)");
  CLI::Option* robot = cmd->add_option("--robot", args->robot, "the robot's sequence folder");
  CLI::Option* bag = cmd->add_option("--bag", args->bag,
                                     "a ROS 1 bag instead of the sequences: depth images, camera infos and /tf "
                                     "(builds with the ROS layer)");
  human->excludes(bag);
  robot->excludes(bag);
  cmd->add_option("--human-topic", args->human_topic,
                  "the human's depth image topic in the bag (default /human/depth, its camera info the sibling "
                  "camera_info)")
      ->needs(bag);
  cmd->add_option("--robot-topic", args->robot_topic, "the robot's depth image topic in the bag (default /robot/depth)")
      ->needs(bag);
  cmd->add_option("--world-frame", args->world_frame, "the bag's world frame (default map)")->needs(bag);
  cmd->add_option("--depth-scale", args->depth_scale, "metres per unit of a 16UC1 image in the bag (default 0.001)")
      ->check(positive_number())
      ->needs(bag);
  cmd->add_option("--objective", args->objective, "csqmi, roi_csqmi or oavi (default: the config's, else oavi)");
  cmd->add_option("--out", args->out, "output folder: plans.csv, timeseries.csv, map.bt, cells.ply, stats.json")
      ->required();
  cmd->callback([args, human, robot, bag] {
    if (bag->count() == 0 && (human->count() == 0 || robot->count() == 0)) {
      throw std::runtime_error("replay: give --human and --robot (two sequence folders), or --bag");
    }
    run_replay_command(*args);
  });
}

}  // namespace coexplore::cli
