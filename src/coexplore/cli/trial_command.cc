// coexplore trial: one simulated trial of the study, written to a folder.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <optional>

#include "coexplore/cli/commands.h"
#include "coexplore/cli/validators.h"
#include "coexplore/base/atomic_file.h"
#include "coexplore/objective/params.h"
#include "coexplore/experiments/study_config.h"
#include "coexplore/experiments/trial.h"

namespace coexplore::cli {

void register_trial_command(CLI::App& app) {
  struct Options {
    std::string env, objective, config, out, record;
    uint64_t seed = 0;
    double duration = 0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("trial", "Run one simulated trial (robot start and noise from the seed)");
  sub->add_option("--env", opt->env, "Environment: a built-in name or a world YAML")->required();
  sub->add_option("--objective", opt->objective, "csqmi, roi_csqmi or oavi")->required();
  sub->add_option("--seed", opt->seed, "Seed of the robot's start position and sensor noise")->check(whole_number());
  CLI::Option* duration =
      sub->add_option("--duration", opt->duration, "Simulated seconds (default: the config's, 600)")
          ->check(positive_number());
  sub->add_option("--config", opt->config, "Study config YAML (trial, robot, human, objective, planning)");
  sub->add_option("--out", opt->out, "Output folder")->required();
  sub->add_option("--record", opt->record,
                  "Also record the frames as TUM-layout sequences: DIR/human, DIR/robot (compressed 16-bit PNGs, "
                  "about 45 KB per simulated second in the paper's worlds). The recorded run fuses the recorded "
                  "images with robot_extra_downsample 1: its own run, not the unrecorded trial of this seed");
  sub->callback([opt, duration] {
    check_objective_name(opt->objective);
    StudyConfig cfg = load_study_config_or_default(
        opt->config.empty() ? std::nullopt : std::optional<std::filesystem::path>(opt->config));
    if (duration->count() > 0) cfg.trial.duration_s = opt->duration;
    if (!opt->record.empty() && cfg.trial.robot_sim.extra_downsample != 1) {
      // A recording holds whole camera images, which cannot carry a subsampling
      // of their pixels: the recorded trial integrates every downsampled pixel.
      spdlog::warn("trial: --record integrates every robot pixel the camera's downsample keeps "
                   "(trial.robot_extra_downsample {} -> 1): more rays, a slower trial and a different run",
                   cfg.trial.robot_sim.extra_downsample);
      cfg.trial.robot_sim.extra_downsample = 1;
    }
    if (!opt->record.empty()) {
      spdlog::info("trial: the recorded run is its own run: it fuses the recorded 16-bit depth images, not the "
                   "simulator's points, so it differs from the unrecorded trial of seed {} (compare a replay with "
                   "this run's outputs)",
                   opt->seed);
    }
    const World world = load_world(opt->env);
    spdlog::info("trial: {} / {} / seed {} for {} s", world.name, opt->objective, opt->seed, cfg.trial.duration_s);
    TrialOutcome o = run_trial(world, opt->objective, opt->seed, cfg.trial, opt->record);
    std::filesystem::create_directories(opt->out);
    write_trial_outputs(o, opt->out);
    write_file_atomic(std::filesystem::path(opt->out) / "summary.json", to_json(o.summary).dump(2) + "\n");
    spdlog::info("trial: ROI entropy {:.0f} -> {:.0f} bits, map entropy {:.0f} -> {:.0f} bits, {} collisions, "
                 "plan {:.2f} ms, wall {:.1f} s; written to {}",
                 o.summary.roi_entropy_initial, o.summary.roi_entropy_final, o.summary.map_entropy_initial,
                 o.summary.map_entropy_final, o.summary.collisions, o.summary.plan_ms_mean, o.summary.wall_s, opt->out);
    if (!opt->record.empty()) {
      spdlog::info("trial: recorded to {}/human and {}/robot; replay: coexplore replay --config {}/config.yaml "
                   "--human {}/human --robot {}/robot --out OUT",
                   opt->record, opt->record, opt->record, opt->record, opt->record);
    }
  });
}

}  // namespace coexplore::cli
