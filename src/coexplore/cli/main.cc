// coexplore: collaborative human-robot exploration from the command line.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "coexplore/cli/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"coexplore: collaborative human-robot exploration via implicit coordination"};
  app.require_subcommand(1);
  coexplore::cli::register_map_command(app);
  coexplore::cli::register_heatmap_command(app);
  coexplore::cli::register_trial_command(app);
  coexplore::cli::register_study_command(app);
  coexplore::cli::register_world_command(app);
  coexplore::cli::register_replay_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    // Every failure ends as one line naming the problem.
    std::fprintf(stderr, "coexplore: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
