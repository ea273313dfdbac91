// coexplore: collaborative human-robot exploration from the command line.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "coexplore/cli/commands.h"

namespace {

// The error contract: every failure is one line "coexplore: error: ..." and exit 1.
int fail(std::string message) {
  for (char& c : message)
    if (c == '\n' || c == '\r') c = ' ';
  std::fprintf(stderr, "coexplore: error: %s\n", message.c_str());
  return 1;
}

// "coexplore study merge": the deepest subcommand the command line reached, for "see ... --help".
std::string command_path(const CLI::App& app) {
  std::string path = app.get_name();
  for (const CLI::App* a = &app; !a->get_subcommands().empty();) {
    a = a->get_subcommands().front();
    path += " " + a->get_name();
  }
  return path;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coexplore: collaborative human-robot exploration via implicit coordination", "coexplore"};
  app.require_subcommand(1);
  coexplore::cli::register_map_command(app);
  coexplore::cli::register_heatmap_command(app);
  coexplore::cli::register_trial_command(app);
  coexplore::cli::register_study_command(app);
  coexplore::cli::register_world_command(app);
  coexplore::cli::register_replay_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help: the help text on stdout, exit 0
  } catch (const CLI::ParseError& e) {
    // A misspelt command reads as "a subcommand is required" to the library.
    if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-') {
      std::string known;
      for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; }))
        known += (known.empty() ? "" : ", ") + c->get_name();
      return fail("unknown command '" + std::string(argv[1]) + "' (commands: " + known + ")");
    }
    return fail(std::string(e.what()) + " (see " + command_path(app) + " --help)");
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return 0;
}
