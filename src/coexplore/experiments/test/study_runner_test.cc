// The study runner's bookkeeping with a stand-in trial: resume, shards, merge,
// folders holding another study, and independence from the job count.
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>

#include "coexplore/experiments/aggregate.h"
#include "coexplore/experiments/study.h"
#include "coexplore/experiments/study_runner.h"

namespace coexplore {
namespace {
namespace fs = std::filesystem;

StudyPlan small_plan() {
  StudyPlan p;
  p.environments = {"a", "b"};
  p.objectives = {"csqmi", "oavi"};
  p.seeds = 3;
  p.duration_s = 5;
  return p;
}

// A deterministic stand-in trial whose numbers depend only on its key.
TrialSummary fake_trial(const TrialKey& k, const fs::path& dir, std::atomic<int>* calls) {
  if (calls) ++*calls;
  std::vector<TimeSeriesRow> rows;
  const double base = 100.0 + 10.0 * (k.env == "b") + static_cast<double>(k.seed);
  for (int t = 0; t <= 5; ++t) rows.push_back({double(t), base - t * (k.objective == "oavi" ? 8 : 3), 1000.0 - t, 0, 0, 0, 0, 1.0});
  std::ofstream(dir / "timeseries.csv") << timeseries_csv(rows);
  TrialSummary s;
  s.env = k.env;
  s.objective = k.objective;
  s.seed = k.seed;
  s.duration_s = 5;
  s.roi_entropy_initial = rows.front().roi_entropy;
  s.roi_entropy_final = rows.back().roi_entropy;
  s.map_entropy_initial = 1000;
  s.map_entropy_final = 995;
  return s;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("coexplore_study_test_" + name);
  fs::remove_all(d);
  return d;
}

const nlohmann::json kConfig = to_json(small_plan());

TEST(ShardTest, ParsesAndRejects) {
  const Shard s = Shard::Parse("2/3");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  EXPECT_TRUE(s.contains(1));
  EXPECT_FALSE(s.contains(2));
  for (const char* bad : {"3/2", "0/2", "1/0", "a/b", "1", "1/2x", "-1/2", ""}) {
    EXPECT_THROW(Shard::Parse(bad), std::invalid_argument) << bad;
  }
}

TEST(StudyRunnerTest, ResumesWithoutRerunningFinishedTrials) {
  const fs::path dir = fresh_dir("resume");
  const StudyPlan plan = small_plan();
  const std::string fp = claim_study_dir(dir, kConfig);
  std::atomic<int> calls{0};
  StudyRunOptions opt;
  opt.jobs = 2;
  opt.progress = false;
  int failures_left = 4;  // the first run "dies" after some trials
  std::mutex mu;
  EXPECT_THROW(run_study_trials(dir, plan, fp, opt,
                                [&](const TrialKey& k, const fs::path& d) {
                                  {
                                    std::lock_guard l(mu);
                                    if (k.seed == 2 && failures_left-- > 0) throw std::runtime_error("killed");
                                  }
                                  return fake_trial(k, d, &calls);
                                }),
               std::runtime_error);
  const int first = calls.load();
  EXPECT_EQ(first, 8);  // 12 trials, the 4 with seed 2 failed
  const auto again = run_study_trials(dir, plan, fp, opt, [&](const TrialKey& k, const fs::path& d) {
    return fake_trial(k, d, &calls);
  });
  EXPECT_EQ(again.already_done, 8u);
  EXPECT_EQ(again.ran, 4u);
  EXPECT_EQ(calls.load(), 12);
  EXPECT_EQ(load_trials(dir, plan).size(), 12u);
}

// The unclean cases of a resume, one trial each: a summary of another study,
// a corrupt summary, a series without a summary, and a killed writer's
// temporaries. Each is run again; the finished trials are not.
TEST(StudyRunnerTest, ResumeRerunsEveryTrialThatIsNotCleanlyFinished) {
  const fs::path dir = fresh_dir("unclean");
  const StudyPlan plan = small_plan();
  const std::string fp = claim_study_dir(dir, kConfig);
  StudyRunOptions opt;
  opt.jobs = 2;
  opt.progress = false;
  std::atomic<int> calls{0};
  auto trial = [&](const TrialKey& k, const fs::path& d) { return fake_trial(k, d, &calls); };
  run_study_trials(dir, plan, fp, opt, trial);
  ASSERT_EQ(calls.load(), 12);
  const fs::path t = dir / "trials";
  // a/csqmi/seed_000: finished by another study (same key, other fingerprint).
  nlohmann::json other = nlohmann::json::parse(std::ifstream(t / "a/csqmi/seed_000/summary.json"));
  other["fingerprint"] = "0123456789abcdef";
  std::ofstream(t / "a/csqmi/seed_000/summary.json") << other.dump();
  // a/oavi/seed_001: a corrupt summary.
  std::ofstream(t / "a/oavi/seed_001/summary.json") << "{\"env\": \"a\", \"objec";
  // b/csqmi/seed_002: killed after its series, before its summary.
  fs::remove(t / "b/csqmi/seed_002/summary.json");
  std::ofstream(t / "b/csqmi/seed_002/timeseries.csv") << "stale series";
  // b/oavi/seed_000: killed while writing map.bt and the series.
  fs::remove(t / "b/oavi/seed_000/summary.json");
  const fs::path stale1 = t / "b/oavi/seed_000/.map.bt.tmp-999999999-3";
  const fs::path stale2 = t / "b/oavi/seed_000/.timeseries.csv.tmp-999999999-4";
  const fs::path stale3 = dir / ".trials.csv.tmp-999999999-5";
  for (const fs::path& p : {stale1, stale2, stale3}) std::ofstream(p) << "half";

  const auto again = run_study_trials(dir, plan, fp, opt, trial);
  EXPECT_EQ(again.already_done, 8u);
  EXPECT_EQ(again.ran, 4u);
  EXPECT_EQ(calls.load(), 16);
  for (const fs::path& p : {stale1, stale2, stale3}) EXPECT_FALSE(fs::exists(p)) << p;
  for (const char* k : {"a/csqmi/seed_000", "a/oavi/seed_001", "b/csqmi/seed_002", "b/oavi/seed_000"}) {
    const auto s = read_finished_trial(t / k);
    ASSERT_TRUE(s) << k;
    EXPECT_EQ(s->fingerprint, fp) << k;
  }
  EXPECT_EQ(read_timeseries_csv(t / "b/csqmi/seed_002/timeseries.csv").size(), 6u);
  EXPECT_EQ(load_trials(dir, plan).size(), 12u);
}

// A shard that a SIGKILL left with temporaries in a finished trial's folder:
// the merge copies the trial's files, not the temporaries.
TEST(StudyRunnerTest, MergeSkipsTemporaries) {
  const StudyPlan plan = small_plan();
  StudyRunOptions opt;
  opt.progress = false;
  const fs::path shard = fresh_dir("tmpshard");
  run_study_trials(shard, plan, claim_study_dir(shard, kConfig), opt,
                   [](const TrialKey& k, const fs::path& d) { return fake_trial(k, d, nullptr); });
  const fs::path tdir = shard / "trials/a/oavi/seed_001";
  std::ofstream(tdir / ".map.bt.tmp-999999999-7") << "half";
  std::ofstream(tdir / ".timeseries.csv.tmp-999999999-8") << "half";
  const fs::path merged = fresh_dir("tmpmerged");
  merge_studies({shard}, merged);
  std::vector<std::string> names;
  for (const auto& f : fs::directory_iterator(merged / "trials/a/oavi/seed_001")) names.push_back(f.path().filename());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"summary.json", "timeseries.csv"}));
  EXPECT_EQ(load_trials(merged, plan).size(), 12u);
}

TEST(StudyRunnerTest, RefusesAFolderHoldingAnotherStudy) {
  const fs::path dir = fresh_dir("other");
  claim_study_dir(dir, kConfig);
  const auto before = fs::last_write_time(dir / "study.json");
  EXPECT_THROW(claim_study_dir(dir, nlohmann::json{{"plan", "different"}}), std::invalid_argument);
  EXPECT_EQ(fs::last_write_time(dir / "study.json"), before);
  EXPECT_NO_THROW(claim_study_dir(dir, kConfig));
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(StudyRunnerTest, MergedShardsEqualTheUnshardedStudyWhateverTheJobs) {
  const StudyPlan plan = small_plan();
  StudyRunOptions opt;
  opt.progress = false;
  auto trial = [](const TrialKey& k, const fs::path& d) { return fake_trial(k, d, nullptr); };
  const fs::path whole = fresh_dir("whole");
  opt.jobs = 1;
  run_study_trials(whole, plan, claim_study_dir(whole, kConfig), opt, trial);
  std::vector<fs::path> shards;
  for (int k = 1; k <= 3; ++k) {
    const fs::path d = fresh_dir("shard" + std::to_string(k));
    opt.jobs = 2;
    opt.shard = Shard::Parse(fmt::format("{}/3", k));
    const auto r = run_study_trials(d, plan, claim_study_dir(d, kConfig), opt, trial);
    EXPECT_EQ(r.in_slice, 4u);
    shards.push_back(d);
  }
  const fs::path merged = fresh_dir("merged");
  merge_studies(shards, merged);
  finalize_study(whole, plan);
  EXPECT_EQ(read_text(merged / "trials.csv"), read_text(whole / "trials.csv"));
  EXPECT_EQ(read_text(merged / "summary.json"), read_text(whole / "summary.json"));
  EXPECT_EQ(read_text(merged / "curves.csv"), read_text(whole / "curves.csv"));
  EXPECT_TRUE(fs::exists(merged / "report.md"));
}

TEST(StudyRunnerTest, MergeRefusesShardsOfDifferentStudies) {
  const fs::path a = fresh_dir("ma"), b = fresh_dir("mb");
  claim_study_dir(a, kConfig);
  claim_study_dir(b, nlohmann::json{{"plan", "x"}});
  EXPECT_THROW(merge_studies({a, b}, fresh_dir("mout")), std::invalid_argument);
}

TEST(AggregateTest, GroupStatisticsMatchHandComputedValues) {
  const fs::path dir = fresh_dir("agg");
  const StudyPlan plan = small_plan();
  StudyRunOptions opt;
  opt.progress = false;
  run_study_trials(dir, plan, claim_study_dir(dir, kConfig), opt,
                   [](const TrialKey& k, const fs::path& d) { return fake_trial(k, d, nullptr); });
  const auto groups = aggregate(load_trials(dir, plan), plan);
  ASSERT_EQ(groups.size(), 4u);
  const GroupStats& g = groups[1];  // env a, oavi: seeds 0..2 -> initial 100, 101, 102
  EXPECT_EQ(g.env, "a");
  EXPECT_EQ(g.objective, "oavi");
  EXPECT_EQ(g.trials, 3u);
  EXPECT_DOUBLE_EQ(g.roi_entropy_initial.mean, 101.0);
  EXPECT_DOUBLE_EQ(g.roi_entropy_initial.std, 1.0);
  EXPECT_DOUBLE_EQ(g.roi_entropy_reduction.mean, 40.0);
  ASSERT_EQ(g.t.size(), 6u);
  EXPECT_DOUBLE_EQ(g.roi_mean[5], 61.0);
}

}  // namespace
}  // namespace coexplore
