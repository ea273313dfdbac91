// coexplore study: the paper's simulation study, resumable and shardable;
// coexplore study merge: joins shards into one study.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <optional>

#include "coexplore/cli/commands.h"
#include "coexplore/cli/figures.h"
#include "coexplore/cli/validators.h"
#include "coexplore/experiments/study.h"

namespace coexplore::cli {

void register_study_command(CLI::App& app) {
  struct Options {
    std::string config, out, shard = "1/1";
    int jobs = 0;
    std::vector<std::string> merge_dirs;
    std::string merge_out;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("study", "Run environments x objectives x seeds (resumable, shardable)");
  sub->add_option("--config", opt->config, "Study config YAML (default: the paper's study, configs/paper_sim.yaml)");
  sub->add_option("--out", opt->out, "Study folder (created; an interrupted study resumes)");
  sub->add_option("--jobs", opt->jobs, "Trials run in parallel (default: one per core)")->check(whole_number());
  sub->add_option("--shard", opt->shard, "Run only shard K of N (K/N), e.g. a Slurm array task");
  CLI::App* merge = sub->add_subcommand("merge", "Merge the folders of a sharded study into one");
  merge->add_option("dirs", opt->merge_dirs, "Shard folders")->required();
  merge->add_option("--out", opt->merge_out, "Merged study folder")->required();
  merge->callback([opt] {
    merge_studies({opt->merge_dirs.begin(), opt->merge_dirs.end()}, opt->merge_out);
    draw_study_figures(opt->merge_out);
  });
  sub->callback([opt, merge] {
    if (merge->parsed()) return;
    if (opt->out.empty()) throw std::invalid_argument("study needs --out DIR");
    StudyRunOptions run;
    run.jobs = opt->jobs;
    run.shard = Shard::Parse(opt->shard);
    const StudyConfig cfg = load_study_config_or_default(
        opt->config.empty() ? std::nullopt : std::optional<std::filesystem::path>(opt->config));
    const StudyRunReport r = run_study(cfg, opt->out, run);
    draw_study_figures(opt->out);
    spdlog::info("study: {} trials run, {} found finished, {:.1f} s; report: {}/report.md", r.ran, r.already_done,
                 r.wall_s, opt->out);
  });
}

}  // namespace coexplore::cli
