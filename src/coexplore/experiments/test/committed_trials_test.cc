// The paper study's committed trials (docs/results/paper_sim/trials.csv, and
// the whole-box study before it, docs/results/paper_sim_whole_box/) reproduced
// bit for bit by today's code: the same config, world, objective and seed give
// the same row, wall-clock columns aside. A change that moves any trajectory
// of either study fails here.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "coexplore/experiments/aggregate.h"
#include "coexplore/experiments/study_config.h"
#include "coexplore/experiments/trial.h"

namespace coexplore {
namespace {

const std::filesystem::path kRoot = COEXPLORE_SOURCE_DIR;

std::vector<std::string> split(const std::string& row) {
  std::vector<std::string> out;
  std::stringstream ss(row);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  return out;
}

// The committed row of (env, objective, seed) in docs/results/<study>/trials.csv.
std::string committed_row(const std::string& study, const std::string& env, const std::string& objective, int seed) {
  std::ifstream in(kRoot / "docs/results" / study / "trials.csv");
  const std::string prefix = env + "," + objective + "," + std::to_string(seed) + ",";
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) return line;
  return "";
}

// Every column but the wall-clock ones: plan_ms_mean, plan_ms_std, wall_s.
std::vector<std::string> deterministic_columns(const std::string& row) {
  const std::vector<std::string> header = split(kTrialsCsvHeader);
  std::vector<std::string> cols = split(row), out;
  for (size_t i = 0; i < cols.size() && i < header.size(); ++i)
    if (header[i] != "plan_ms_mean" && header[i] != "plan_ms_std" && header[i] != "wall_s") out.push_back(cols[i]);
  return out;
}

struct Case {
  const char* study;  ///< docs/results/<study>/, run with configs/<study>.yaml
  const char* env;
  const char* objective;
  int seed;
  friend void PrintTo(const Case& c, std::ostream* os) { *os << c.env << "/" << c.objective << "/" << c.seed; }
};

class CommittedTrials : public ::testing::TestWithParam<Case> {};

TEST_P(CommittedTrials, SameRowAsTheCommittedStudy) {
  const Case c = GetParam();
  const StudyConfig config = load_study_config(kRoot / "configs" / (std::string(c.study) + ".yaml"));
  const std::string committed = committed_row(c.study, c.env, c.objective, c.seed);
  ASSERT_FALSE(committed.empty()) << c.env << "/" << c.objective << "/" << c.seed;
  const TrialOutcome o = run_trial(load_world(c.env), c.objective, c.seed, config.trial);
  EXPECT_EQ(deterministic_columns(trials_csv_row(o.summary)), deterministic_columns(committed))
      << "ours:      " << trials_csv_row(o.summary) << "\ncommitted: " << committed;
}

INSTANTIATE_TEST_SUITE_P(PaperSim, CommittedTrials,
                         ::testing::Values(Case{"paper_sim", "room_small_two_walls", "csqmi", 3},
                                           Case{"paper_sim", "cave", "oavi", 5},
                                           Case{"paper_sim", "room_small_single_wall", "roi_csqmi", 0},
                                           Case{"paper_sim", "room_small_multiple_obstacles", "oavi", 17},
                                           Case{"paper_sim_whole_box", "two_walls", "csqmi", 3},
                                           Case{"paper_sim_whole_box", "single_wall", "roi_csqmi", 0}),
                         [](const auto& info) {
                           return std::string(info.param.study) + "_" + info.param.env + "_" + info.param.objective + "_" +
                                  std::to_string(info.param.seed);
                         });

}  // namespace
}  // namespace coexplore
