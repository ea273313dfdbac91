// heatmap subcommand: the paper's 2D numerical example (figures 3 and 4).
// Computes every objective over the 100 x 100 grid (objective/heatmap2d.h),
// writes the CSVs atomically and renders the PNGs with python/heatmap_figures.py.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "coexplore/base/atomic_file.h"
#include "coexplore/base/config_file.h"
#include "coexplore/cli/figures.h"
#include "coexplore/experiments/heatmap2d.h"

namespace coexplore::cli {
namespace {

namespace fs = std::filesystem;

struct HeatmapOptions {
  std::string config;
  std::string out;
  std::string python = "/usr/bin/python3";  // Debian's, which has matplotlib
  std::string plot_script;
  bool no_plots = false;
};

// The plotting script: --plot-script, else python/heatmap_figures.py found from the executable.
fs::path find_plot_script(const HeatmapOptions& o) {
  if (!o.plot_script.empty()) return o.plot_script;
  if (auto s = find_python_script("heatmap_figures.py")) return *s;
  throw std::runtime_error("python/heatmap_figures.py not found; pass --plot-script PATH or --no-plots");
}

void run_heatmap(const HeatmapOptions& o) {
  Heatmap2DParams params;
  if (!o.config.empty()) {
    ConfigFile file(o.config);
    params = parse_heatmap2d_params(file);
  }
  const Heatmap2D h = compute_heatmap2d(params);
  const fs::path dir(o.out);
  fs::create_directories(dir);
  AtomicFileSet files;  // all CSVs appear together or none
  for (const auto& [name, text] : heatmap2d_csv_files(h)) {
    files.stage(dir / name, [&text](std::ostream& s) { s << text; });
  }
  files.commit();
  fmt::print("heatmap: {} x {} grid, {} beams of {} m, wrote CSVs to {}\n", h.width, h.height,
             params.objective.resolved_planar_beams(params.resolution), params.objective.max_range, dir.string());
  if (o.no_plots) return;
  const fs::path script = find_plot_script(o);
  run_python_script(o.python, script, {dir.string()});
  fmt::print("heatmap: wrote PNGs to {}\n", dir.string());
}

}  // namespace

void register_heatmap_command(CLI::App& app) {
  auto opts = std::make_shared<HeatmapOptions>();
  CLI::App* cmd = app.add_subcommand(
      "heatmap", "The paper's 2D example (figs. 3-4): every objective at every non-occupied cell");
  cmd->add_option("--config", opts->config, "YAML with optional 'heatmap' and 'objective' sections")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opts->out, "Output folder for the CSVs and PNGs")->required();
  cmd->add_option("--python", opts->python, "Python interpreter with matplotlib")->capture_default_str();
  cmd->add_option("--plot-script", opts->plot_script, "Path to python/heatmap_figures.py");
  cmd->add_flag("--no-plots", opts->no_plots, "Write the CSVs only");
  cmd->callback([opts] { run_heatmap(*opts); });
}

}  // namespace coexplore::cli
