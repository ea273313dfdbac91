#pragma once
// Each subcommand registers itself on the application and runs when chosen.

#include <CLI/CLI.hpp>

namespace coexplore::cli {

void register_map_command(CLI::App& app);
void register_heatmap_command(CLI::App& app);
void register_trial_command(CLI::App& app);
void register_study_command(CLI::App& app);
void register_world_command(CLI::App& app);
void register_replay_command(CLI::App& app);

}  // namespace coexplore::cli
