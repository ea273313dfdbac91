#pragma once
// Each subcommand registers itself on the application and runs when chosen.

#include <CLI/CLI.hpp>

namespace coexplore::cli {

void register_map_command(CLI::App& app);

}  // namespace coexplore::cli
