#include "coexplore/experiments/study_runner.h"

#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <fmt/format.h>
#include <fstream>
#include <mutex>
#include <stdexcept>

#include "coexplore/base/atomic_file.h"

namespace coexplore {
namespace fs = std::filesystem;

std::string fingerprint_of(const std::string& text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

std::string claim_study_dir(const fs::path& dir, const nlohmann::json& config) {
  const std::string fp = fingerprint_of(config.dump());
  const fs::path marker = dir / "study.json";
  if (fs::exists(marker)) {
    std::ifstream in(marker);
    nlohmann::json existing;
    try {
      existing = nlohmann::json::parse(in);
    } catch (const std::exception&) {
      throw std::invalid_argument(fmt::format("{} is not a study record; refusing to use {}",
                                              marker.string(), dir.string()));
    }
    if (existing.value("fingerprint", "") != fp) {
      throw std::invalid_argument(fmt::format(
          "{} holds a different study (fingerprint {} != {}: another config, or settings resolved by another "
          "version of coexplore); choose another --out",
          dir.string(), existing.value("fingerprint", "?"), fp));
    }
    return fp;
  }
  if (fs::exists(dir) && !fs::is_directory(dir)) {
    throw std::invalid_argument(fmt::format("{} exists and is not a folder", dir.string()));
  }
  if (fs::exists(dir / "trials")) {
    throw std::invalid_argument(fmt::format("{} holds trials but no study.json; choose another --out",
                                            dir.string()));
  }
  fs::create_directories(dir);
  write_file_atomic(marker, nlohmann::json{{"fingerprint", fp}, {"config", config}}.dump(2) + "\n");
  return fp;
}

StudyRunReport run_study_trials(const fs::path& dir, const StudyPlan& plan, const std::string& fingerprint,
                                const StudyRunOptions& options, const TrialFunction& run_trial) {
  const auto start = std::chrono::steady_clock::now();
  StudyRunReport report;
  std::vector<TrialKey> pending;
  const auto all = plan.trials();
  for (size_t i = 0; i < all.size(); ++i) {
    if (!options.shard.contains(i)) continue;
    ++report.in_slice;
    const auto done = read_finished_trial(dir / "trials" / all[i].relative_dir());
    if (done && done->fingerprint == fingerprint) {
      ++report.already_done;
    } else {
      pending.push_back(all[i]);
    }
  }
  // What a killed run was writing is stale: its trials run again from scratch.
  int stale = remove_stale_temporaries(dir);
  for (const TrialKey& key : pending) stale += remove_stale_temporaries(dir / "trials" / key.relative_dir());
  if (stale > 0 && options.progress) spdlog::info("study: removed {} temporaries a killed run left", stale);
  if (options.progress) {
    spdlog::info("study: {} trials in this slice, {} already finished, {} to run", report.in_slice,
                 report.already_done, pending.size());
  }
  const int jobs = options.jobs > 0 ? options.jobs : tbb::this_task_arena::max_concurrency();
  std::atomic<size_t> finished{0};
  std::mutex mu;
  std::string first_error;
  size_t failures = 0;
  tbb::task_arena arena(jobs);
  arena.execute([&] {
    tbb::parallel_for(size_t{0}, pending.size(), [&](size_t i) {
      const TrialKey& key = pending[i];
      const fs::path tdir = dir / "trials" / key.relative_dir();
      try {
        fs::create_directories(tdir);
        TrialSummary s = run_trial(key, tdir);
        s.fingerprint = fingerprint;
        write_file_atomic(tdir / "summary.json", to_json(s).dump(2) + "\n");
      } catch (const std::exception& e) {
        std::lock_guard lock(mu);
        if (failures++ == 0) first_error = fmt::format("{}: {}", key.relative_dir(), e.what());
        spdlog::error("study: trial {} failed: {}", key.relative_dir(), e.what());
      }
      const size_t n = ++finished;
      if (options.progress) {
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double eta = el / n * (pending.size() - n);
        std::lock_guard lock(mu);
        spdlog::info("study: {}/{} trials done ({} finished earlier), elapsed {:.0f} s, ETA {:.0f} s",
                     n + report.already_done, report.in_slice, report.already_done, el, eta);
      }
    }, tbb::simple_partitioner());
  });
  report.ran = pending.size() - failures;
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (failures > 0) {
    throw std::runtime_error(fmt::format("{} of {} trials failed; first: {}", failures, pending.size(), first_error));
  }
  return report;
}

}  // namespace coexplore
