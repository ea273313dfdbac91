#include "coexplore/experiments/study.h"

#include <spdlog/spdlog.h>

#include <fmt/format.h>
#include <fstream>

#include "coexplore/base/atomic_file.h"
#include "coexplore/experiments/aggregate.h"
#include "coexplore/experiments/report.h"
#include "coexplore/experiments/trial.h"

namespace coexplore {
namespace fs = std::filesystem;

namespace {

StudyPlan plan_from_record(const nlohmann::json& record) { return plan_from_json(record.at("config")); }

}  // namespace

nlohmann::json read_study_record(const fs::path& dir) {
  std::ifstream in(dir / "study.json");
  if (!in) throw std::invalid_argument(fmt::format("{} holds no study (no study.json)", dir.string()));
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    throw std::invalid_argument(fmt::format("{}/study.json is malformed", dir.string()));
  }
}

StudyRunReport run_study(const StudyConfig& config, const fs::path& dir, const StudyRunOptions& options) {
  // Everything is checked before anything is written: the plan, every world.
  config.plan.validate();
  // Worlds are built once and shared read-only by the trials, each named by
  // its key, which the trials' summaries then carry.
  std::map<std::string, World> worlds;
  for (const auto& env : config.plan.environments) {
    World w = load_world(config.world_source(env));
    w.name = env;
    worlds.emplace(env, std::move(w));
  }
  const std::string fp = claim_study_dir(dir, config.resolved);
  const StudyRunReport report = run_study_trials(
      dir, config.plan, fp, options, [&](const TrialKey& key, const fs::path& tdir) {
        TrialOutcome o = run_trial(worlds.at(key.env), key.objective, key.seed, config.trial);
        write_trial_outputs(o, tdir);
        return o.summary;
      });
  const std::string note =
      options.shard.count > 1
          ? fmt::format("This folder holds shard {}/{}; merge the shards (`coexplore study merge`) for the full report.",
                        options.shard.index, options.shard.count)
          : "";
  finalize_study(dir, config.plan, note);
  return report;
}

void merge_studies(const std::vector<fs::path>& dirs, const fs::path& out) {
  if (dirs.empty()) throw std::invalid_argument("study merge needs at least one study folder");
  const nlohmann::json first = read_study_record(dirs.front());
  for (const auto& d : dirs) {
    const nlohmann::json r = read_study_record(d);
    if (r.at("fingerprint") != first.at("fingerprint")) {
      throw std::invalid_argument(fmt::format("{} holds a different study than {} (fingerprint {} != {})", d.string(),
                                              dirs.front().string(), r.at("fingerprint").dump(),
                                              first.at("fingerprint").dump()));
    }
  }
  const StudyPlan plan = plan_from_record(first);
  const std::string fp = claim_study_dir(out, first.at("config"));
  size_t copied = 0;
  for (const auto& d : dirs) {
    if (fs::equivalent(d, out)) continue;
    for (const auto& key : plan.trials()) {
      const fs::path src = d / "trials" / key.relative_dir();
      const auto s = read_finished_trial(src);
      if (!s || s->fingerprint != fp) continue;
      const fs::path dst = out / "trials" / key.relative_dir();
      if (read_finished_trial(dst)) continue;  // already merged
      fs::create_directories(dst);
      // summary.json last, so an interrupted merge never shows a half-copied
      // trial; a killed writer's temporaries are not the trial's.
      for (const auto& f : fs::directory_iterator(src)) {
        const std::string name = f.path().filename().string();
        if (name != "summary.json" && f.is_regular_file() && !is_temporary_name(name))
          fs::copy_file(f.path(), dst / name, fs::copy_options::overwrite_existing);
      }
      const fs::path tmp = temporary_path_for(dst / "summary.json");
      fs::copy_file(src / "summary.json", tmp, fs::copy_options::overwrite_existing);
      fs::rename(tmp, dst / "summary.json");
      ++copied;
    }
  }
  spdlog::info("study merge: {} trials copied into {}", copied, out.string());
  finalize_study(out, plan);
}

void finalize_study(const fs::path& dir, const StudyPlan& plan, const std::string& note) {
  const auto trials = load_trials(dir, plan);
  const auto groups = aggregate(trials, plan);
  write_aggregates(dir, trials, groups);
  write_report(dir, plan, groups, check_claims(groups, plan.duration_s), trials.size(), note);
}

}  // namespace coexplore
