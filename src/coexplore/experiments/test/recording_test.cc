// A recorded trial replayed: the same map cell for cell, the same primitive
// at every plan and the same time series; from the poses alone (no
// state.txt) the same map and the recorded states approximated.
#include <gtest/gtest.h>

#include <cmath>

#include "coexplore/base/test/test_util.h"
#include "coexplore/experiments/replay.h"
#include "coexplore/experiments/trial.h"

namespace coexplore {
namespace {
namespace fs = std::filesystem;
using testing::expect_error;
using testing::TempDir;

// A small robot camera (106 x 60 images) and a human walking past the wall,
// sending a view every 5 s: a short trial with several views.
TrialConfig recorded_config() {
  TrialConfig c;
  c.duration_s = 20;
  c.robot.camera = DepthCamera::FromFov(212, 120, 87.0 * M_PI / 180, 58.0 * M_PI / 180, 0.1, 5.0, 2);
  HumanWalk walk;
  walk.waypoints = {{-4, -6.5}, {-5.2, -1.5}};
  walk.speed = 0.4;
  c.human_walks[""] = walk;
  c.human_view_interval_s = 5;
  return c;
}

ReplayResult replay(const fs::path& dir) {
  return run_replay(load_replay_config(dir / "config.yaml"), read_sequence(dir / "human"), read_sequence(dir / "robot"));
}

void expect_same_map(const OccupancyGrid& a, const OccupancyGrid& b) {
  ASSERT_EQ(a.num_cells(), b.num_cells());
  int64_t differ = 0;
  for (int64_t i = 0; i < a.num_cells(); ++i) {
    differ += a.log_odds(i) != b.log_odds(i) || a.observed(i) != b.observed(i) || a.roi(i) != b.roi(i) ||
              a.distance(i) != b.distance(i);
  }
  EXPECT_EQ(differ, 0);
  EXPECT_EQ(a.map_entropy_bits(), b.map_entropy_bits());
  EXPECT_EQ(a.roi_entropy_bits(), b.roi_entropy_bits());
}

TEST(Recording, ReplayingARecordedTrialGivesItsMapAndEveryChoice) {
  TempDir tmp;
  const World world = load_world("single_wall");
  const TrialOutcome trial = run_trial(world, "oavi", 4, recorded_config(), tmp / "rec");
  for (const char* f : {"config.yaml", "human/camera.yaml", "human/depth.txt", "human/groundtruth.txt",
                        "robot/camera.yaml", "robot/depth.txt", "robot/groundtruth.txt", "robot/state.txt"}) {
    EXPECT_TRUE(fs::exists(tmp / "rec" / f)) << f;
  }
  const ReplayResult r = replay(tmp / "rec");
  expect_same_map(r.explorer->map(), *trial.map);
  EXPECT_EQ(r.explorer->roi_views().size(), 4u);  // t = 0, 5, 10, 15
  EXPECT_EQ(r.counts["robot"]["fused"], 200);
  ASSERT_EQ(r.plans.size(), trial.plans.size());
  ASSERT_EQ(r.plans.size(), 20u);
  for (size_t i = 0; i < r.plans.size(); ++i) {
    EXPECT_EQ(r.plans[i].t, trial.plans[i].t);
    EXPECT_EQ(r.plans[i].chosen, trial.plans[i].chosen) << "plan " << i;
    EXPECT_EQ(r.plans[i].outcome, trial.plans[i].outcome) << "plan " << i;
    EXPECT_EQ(r.plans[i].score, trial.plans[i].score) << "plan " << i;
  }
  EXPECT_EQ(r.counts["plans"]["from_recorded_state"], 20);
  ASSERT_EQ(r.series.size(), trial.series.size());
  for (size_t i = 0; i < r.series.size(); ++i) {
    const TimeSeriesRow &a = r.series[i], &b = trial.series[i];
    EXPECT_EQ(a.t, b.t);
    EXPECT_EQ(a.roi_entropy, b.roi_entropy) << a.t;
    EXPECT_EQ(a.map_entropy, b.map_entropy) << a.t;
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.yaw, b.yaw);
  }

  // The poses alone: the same frames, so the same map; the states from the
  // poses and their neighbours come close to the recorded ones.
  fs::remove(tmp / "rec/robot/state.txt");
  const ReplayResult p = replay(tmp / "rec");
  expect_same_map(p.explorer->map(), *trial.map);
  ASSERT_EQ(p.plans.size(), trial.plans.size());
  EXPECT_EQ(p.counts["plans"]["from_poses"], 20);
  int same = 0;
  for (size_t i = 0; i < p.plans.size(); ++i) {
    EXPECT_EQ(p.plans[i].x, trial.plans[i].x);
    EXPECT_NEAR(std::remainder(p.plans[i].yaw - trial.plans[i].yaw, 2 * M_PI), 0.0, 1e-9);
    same += p.plans[i].chosen == trial.plans[i].chosen;
  }
  std::printf("choices from the poses alone: %d of %zu as recorded\n", same, p.plans.size());
  RecordProperty("same_choices_from_poses", same);
}

// Planning at 4 Hz with mapping at 10 Hz: the trial plans at the first
// mapping step of each planning period (0, 0.3, 0.5, 0.8, ...), and the
// recording's plans.txt makes the replay plan at exactly those times.
TEST(Recording, PlanTimesOfAFractionalRateRatioReplayExactly) {
  TempDir tmp;
  const World world = load_world("single_wall");
  TrialConfig c = recorded_config();
  c.duration_s = 6;
  c.human_walks.clear();
  c.human_view_interval_s = 0;
  c.planner.planning_rate_hz = 4.0;
  const TrialOutcome trial = run_trial(world, "roi_csqmi", 1, c, tmp / "rec");
  ASSERT_EQ(trial.plans.size(), 24u);
  EXPECT_EQ(trial.plans[1].t, 0.3);
  EXPECT_EQ(trial.plans[2].t, 0.5);
  EXPECT_TRUE(fs::exists(tmp / "rec/robot/plans.txt"));
  const ReplayResult r = replay(tmp / "rec");
  expect_same_map(r.explorer->map(), *trial.map);
  EXPECT_TRUE(r.counts["plans"]["at_recorded_stamps"].get<bool>());
  ASSERT_EQ(r.plans.size(), trial.plans.size());
  int best = 0;
  for (size_t i = 0; i < r.plans.size(); ++i) {
    const PlanRow &a = r.plans[i], &b = trial.plans[i];
    EXPECT_EQ(a.t, b.t);
    EXPECT_EQ(a.chosen, b.chosen) << "plan " << i;
    EXPECT_EQ(a.outcome, b.outcome) << "plan " << i;
    EXPECT_TRUE(a.score == b.score || (std::isnan(a.score) && std::isnan(b.score))) << "plan " << i;
    best += b.outcome == "best";
  }
  std::printf("outcomes: %d of %zu best\n", best, r.plans.size());
  EXPECT_GE(best, 6);
  EXPECT_EQ(r.counts["plans"]["from_recorded_state"], 24);
  // Without plans.txt the replay plans at 0.25 s steps, between the recorded states.
  fs::remove(tmp / "rec/robot/plans.txt");
  const ReplayResult p = replay(tmp / "rec");
  ASSERT_GT(p.plans.size(), 1u);
  EXPECT_EQ(p.plans[1].t, 0.25);
  EXPECT_FALSE(p.counts["plans"]["at_recorded_stamps"].get<bool>());
}

// The recorded trial fuses the recorded images, so it is its own run: it
// starts as the plain trial of its seed, and its map stays close to it.
TEST(Recording, ARecordedTrialStartsAsThePlainOne) {
  TempDir tmp;
  const World world = load_world("single_wall");
  TrialConfig c = recorded_config();
  c.duration_s = 5;
  const TrialOutcome plain = run_trial(world, "roi_csqmi", 2, c);
  const TrialOutcome rec = run_trial(world, "roi_csqmi", 2, c, tmp / "rec");
  EXPECT_EQ(plain.series.front().x, rec.series.front().x);  // the same start
  EXPECT_EQ(plain.plans.front().chosen, rec.plans.front().chosen);
  EXPECT_NEAR(rec.summary.map_entropy_final, plain.summary.map_entropy_final, 0.01 * plain.summary.map_entropy_final);
}

TEST(Recording, RefusesWhatItCannotRecordAndLeavesNothingBehind) {
  TempDir tmp;
  const World world = load_world("single_wall");
  TrialConfig c = recorded_config();
  c.duration_s = 2;
  c.robot_sim.extra_downsample = 4;
  expect_error<std::invalid_argument>([&] { run_trial(world, "oavi", 0, c, tmp / "a"); },
                                      "robot_extra_downsample is 4");
  c.robot_sim.extra_downsample = 1;
  testing::write_text(tmp / "full", "x");
  fs::create_directory(tmp / "b");
  testing::write_text(tmp / "b/file", "x");
  expect_error<std::invalid_argument>([&] { run_trial(world, "oavi", 0, c, tmp / "b"); }, "not an empty folder");
  expect_error<std::invalid_argument>([&] { run_trial(world, "oavi", 0, c, tmp / "full"); }, "not an empty folder");
  // A trial that fails midway (a walk through the wall) leaves no recording.
  c.human_walks[""].waypoints = {{0, 0}};
  expect_error<std::invalid_argument>([&] { run_trial(world, "oavi", 0, c, tmp / "c"); }, "the human's walk passes");
  EXPECT_FALSE(fs::exists(tmp / "c"));
  size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(tmp.path())) ++entries;
  EXPECT_EQ(entries, 2u);  // full and b: no staging folder left
  fs::create_directory(tmp / "d");  // an empty folder is fine
  c.human_walks.clear();
  EXPECT_NO_THROW(run_trial(world, "oavi", 0, c, tmp / "d"));
  EXPECT_TRUE(fs::exists(tmp / "d/robot/depth.txt"));
}

}  // namespace
}  // namespace coexplore
