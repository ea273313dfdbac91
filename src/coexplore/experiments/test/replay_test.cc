// Replay of recorded sequences: the pixel and frame conventions on a known
// scene, the map against OctoMap's exact insert of the same frames, the
// planning schedule, the skip counts and the outputs.
#include "coexplore/experiments/replay.h"

#include <gtest/gtest.h>
#include <octomap/octomap.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "coexplore/base/test/test_util.h"
#include "coexplore/experiments/test/replay_test_util.h"
#include "coexplore/io/depth_png.h"
#include "coexplore/io/map_writers.h"
#include "coexplore/sensor/frames.h"
#include "coexplore/sim/ray_scene.h"
#include "coexplore/sim/simulated_camera.h"
#include "coexplore/sim/world.h"

namespace coexplore {
namespace {
namespace fs = std::filesystem;
using testing::every_pixel_config;
using testing::expect_error;
using testing::PlaneAhead;
using testing::TempDir;
using testing::write_sequence;

// The TUM convention spelled out: X = (u - cx) Z / fx, Y = (v - cy) Z / fy.
Eigen::Vector3d tum_point(const Intrinsics& k, int u, int v, double z) {
  return {(u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z};
}

// A camera at p looking along world +y (image right = world +x, image down =
// world -z) sees four planes, one per image quadrant, at known depths: the
// occupied cells are exactly the cells of the TUM back-projection.
TEST(Replay, PixelsBackProjectWithTheTumConventionInTheOpticalFrame) {
  TempDir tmp;
  ReplayConfig c = every_pixel_config({-4, -1, -4}, {4, 5, 4}, 0.1);
  const Intrinsics k = c.engine.map.robot.camera.intrinsics();
  c.max_pose_gap = 1.0;
  // Off the cell grid, so that no back-projected point lies near a cell face.
  const Eigen::Isometry3d pose = camera_pose_from_yaw({0.0311, 0.05, 0.0311}, M_PI / 2);
  DepthImage d{k.width, k.height, {}};
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) d.depth.push_back(u < k.cx ? (v < k.cy ? 2.0f : 3.2f) : (v < k.cy ? 2.6f : 3.8f));
  write_sequence(tmp / "human", k, {{0.0, pose}}, {{0.0, d}});
  write_sequence(tmp / "robot", k, {{0.0, pose}, {1.0, pose}}, {{0.5, d}});
  const ReplayResult r = run_replay(c, read_sequence(tmp / "human"), read_sequence(tmp / "robot"));
  const OccupancyGrid& map = r.explorer->map();
  const GridGeometry& g = map.geometry();
  std::set<int64_t> expected;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d w = pose * tum_point(k, u, v, d.at(u, v));
      expected.insert(g.linear(g.cell_of(w)));
      // The quadrants in the world: left of the image is -x, its top is +z.
      EXPECT_EQ(w.x() < 0.0311, u < k.cx);
      EXPECT_EQ(w.z() > 0.0311, v < k.cy);
      EXPECT_NEAR(w.y(), 0.05 + d.at(u, v), 1e-5);
    }
  }
  std::set<int64_t> occupied;
  for (int64_t i = 0; i < map.num_cells(); ++i)
    if (map.state(i) == CellState::kOccupied) occupied.insert(i);
  EXPECT_EQ(occupied, expected);
  EXPECT_EQ(r.counts["human"]["fused"], 1);
  EXPECT_EQ(r.counts["robot"]["fused"], 1);
}

// A few frames of a simulated room: a human view and robot frames stamped
// between the 30 Hz pose samples, so every robot pose is interpolated.
struct SyntheticRecording {
  World world = make_builtin_world("single_wall");
  Intrinsics k{64, 48, 32.0, 32.0, 31.5, 23.5};
  std::vector<double> robot_stamps;
};

Eigen::Isometry3d robot_pose_at(double t) {
  return camera_pose_from_yaw(Eigen::Vector3d(1.0 + 0.4 * t, -7.5 + 0.3 * t, 1.9 + 0.05 * t), M_PI / 2 - 0.3 * t);
}

SyntheticRecording write_synthetic(const fs::path& dir) {
  SyntheticRecording s;
  const RayScene scene(s.world.mesh);
  const SimulatedCamera human(DepthCamera(s.k, 0.0, 10.0, 1)), robot(DepthCamera(s.k, 0.0, 5.0, 1));
  write_sequence(dir / "human", s.k, {{0.0, s.world.human_pose}}, {{0.0, human.render_depth(scene, s.world.human_pose)}});
  std::vector<std::pair<double, Eigen::Isometry3d>> poses;
  for (int j = 0; j <= 90; ++j) poses.emplace_back(j / 30.0, robot_pose_at(j / 30.0));
  std::vector<std::pair<double, DepthImage>> frames;
  for (int f = 0; f < 25; ++f) {
    const double t = 0.013 + f * 0.1;
    frames.emplace_back(t, robot.render_depth(scene, robot_pose_at(t)));
    s.robot_stamps.push_back(t);
  }
  write_sequence(dir / "robot", s.k, poses, frames);
  return s;
}

// The reference: OctoMap's insertPointCloud (discretize off) of every
// non-zero pixel, back-projected here and posed by Eigen's lerp and slerp of
// the two bracketing samples, read from the files with plain streams.
std::vector<std::pair<double, std::vector<double>>> read_rows(const fs::path& file) {
  std::vector<std::pair<double, std::vector<double>>> rows;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double t;
    ss >> t;
    std::vector<double> v;
    for (double x; ss >> x;) v.push_back(x);
    rows.emplace_back(t, v);
  }
  return rows;
}

void octomap_insert(octomap::OcTree& tree, const fs::path& seq, const Intrinsics& k, double max_range) {
  const auto gt = read_rows(seq / "groundtruth.txt");
  std::ifstream list(seq / "depth.txt");
  std::string line;
  while (std::getline(list, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double t;
    std::string name;
    ss >> t >> name;
    size_t i = 0;
    while (i + 1 < gt.size() && gt[i + 1].first <= t) ++i;
    const size_t j = std::min(i + 1, gt.size() - 1);
    const double s = j == i ? 0.0 : (t - gt[i].first) / (gt[j].first - gt[i].first);
    const auto& a = gt[i].second;
    const auto& b = gt[j].second;
    const Eigen::Quaterniond qa(a[6], a[3], a[4], a[5]), qb(b[6], b[3], b[4], b[5]);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = qa.normalized().slerp(s, qb.normalized()).toRotationMatrix();
    pose.translation() = (1 - s) * Eigen::Vector3d(a[0], a[1], a[2]) + s * Eigen::Vector3d(b[0], b[1], b[2]);
    const DepthImage d = read_depth_png(seq / name, 0.0002);
    octomap::Pointcloud cloud;
    for (int v = 0; v < k.height; ++v) {
      for (int u = 0; u < k.width; ++u) {
        if (d.at(u, v) <= 0) continue;
        const Eigen::Vector3d p = pose * tum_point(k, u, v, d.at(u, v));
        cloud.push_back(float(p.x()), float(p.y()), float(p.z()));
      }
    }
    const Eigen::Vector3d o = pose.translation();
    tree.insertPointCloud(cloud, octomap::point3d(float(o.x()), float(o.y()), float(o.z())), max_range, false, false);
  }
}

TEST(Replay, MapEqualsOctomapFedTheSameFrames) {
  TempDir tmp;
  const SyntheticRecording s = write_synthetic(tmp.path());
  ReplayConfig c = every_pixel_config({-15, -15, 0}, {15, 15, 10}, 0.2);  // min a multiple of 0.2
  c.engine.map.robot.camera = DepthCamera(s.k, 0.0, 5.0, 1);
  c.engine.map.human.camera = DepthCamera(s.k, 0.0, 10.0, 1);
  const ReplayResult r = run_replay(c, read_sequence(tmp / "human"), read_sequence(tmp / "robot"));
  octomap::OcTree ref(0.2);
  const OccupancyModel m;
  ref.setProbHit(m.p_hit);
  ref.setProbMiss(m.p_miss);
  ref.setClampingThresMin(m.p_min);
  ref.setClampingThresMax(m.p_max);
  octomap_insert(ref, tmp / "human", s.k, 10.0);
  octomap_insert(ref, tmp / "robot", s.k, 5.0);
  // Ours as an OcTree (each observed cell's log-odds at its centre), leaf by leaf.
  std::unique_ptr<octomap::OcTree> ours = to_octree(r.explorer->map());
  ref.expand();
  ours->expand();
  int64_t ref_leaves = 0, same_state = 0, same_log_odds = 0, ours_leaves = 0;
  for (auto it = ref.begin_leafs(); it != ref.end_leafs(); ++it) {
    ++ref_leaves;
    const octomap::OcTreeNode* n = ours->search(it.getKey());
    if (!n) continue;
    same_state += ours->isNodeOccupied(n) == ref.isNodeOccupied(*it);
    same_log_odds += std::fabs(n->getLogOdds() - it->getLogOdds()) < 1e-4f;
  }
  for (auto it = ours->begin_leafs(); it != ours->end_leafs(); ++it) ++ours_leaves;
  ASSERT_GT(ref_leaves, 5000);
  std::printf("OctoMap: %ld cells, same state %ld, same log-odds %ld; ours %ld cells\n", long(ref_leaves),
              long(same_state), long(same_log_odds), long(ours_leaves));
  // As map/test/octomap_agreement_test.cc: only OctoMap's float rounding may
  // move a ray past a cell edge.
  EXPECT_GE(double(same_state) / double(ref_leaves), 0.999);
  EXPECT_GE(double(same_log_odds) / double(ref_leaves), 0.999);
  EXPECT_NEAR(double(ours_leaves), double(ref_leaves), 0.001 * double(ref_leaves));
  // Every frame was fused, and the plans came at 1 Hz from the first robot frame.
  EXPECT_EQ(r.counts["robot"]["fused"], 25);
  ASSERT_EQ(r.plans.size(), 3u);  // 0.013, 1.013, 2.013 (the last frame: 2.413)
  EXPECT_DOUBLE_EQ(r.plans[2].t, 2.013);
  EXPECT_EQ(r.counts["plans"]["from_poses"], 3);
  EXPECT_EQ(r.series.size(), 3u);
  EXPECT_NEAR(r.plans[1].x, robot_pose_at(1.013).translation().x(), 1e-3);  // the recorded pose, interpolated
  for (const PlanRow& p : r.plans) EXPECT_NE(p.outcome, "invalid_state") << p.t;
}

TEST(Replay, FramesOutsideThePosesOrBeyondTheGapAreSkippedAndCounted) {
  PlaneAhead s;
  s.write("human", {1.0}, {0.5, 1.0, 1.5});
  // Poses at 1.0-1.2 and 2.0-2.2 (a gap between), frames before, in, between and after.
  s.write("robot", {1.0, 1.1, 1.2, 2.0, 2.1, 2.2}, {0.9, 1.04, 1.24, 1.5, 2.13, 2.3});
  const ReplayResult r = s.replay("human", "robot");
  EXPECT_EQ(r.counts["human"]["fused"], 1);
  EXPECT_EQ(r.counts["human"]["skipped_outside_poses"], 2);
  EXPECT_EQ(r.counts["robot"]["fused"], 3);  // 1.04, 1.24 (0.04 from a sample), 2.13
  EXPECT_EQ(r.counts["robot"]["skipped_outside_poses"], 2);
  EXPECT_EQ(r.counts["robot"]["skipped_pose_gap"], 1);
  // Plans at 1.04 and 2.04 (1 Hz from the first robot frame).
  ASSERT_EQ(r.plans.size(), 2u);
  EXPECT_EQ(r.stats()["replay"]["robot"]["skipped_pose_gap"], 1);
  s.config.max_pose_gap = 0.5;  // a wider gap admits the frame in between
  EXPECT_EQ(s.replay("human", "robot").counts["robot"]["fused"], 4);
}

TEST(Replay, BadInputNamesTheProblemAndWritesNothing) {
  PlaneAhead s;
  s.write("human", {0.0}, {0.0});
  s.write("early", {0.0}, {0.5});
  expect_error<std::runtime_error>([&] { s.replay("early", "human"); },
                                   "early/depth.txt: none of its 1 frames has a pose inside the grid (max_pose_gap "
                                   "0.05 s; skipped: 1 outside_poses)");
  expect_error<std::runtime_error>([&] { s.replay("human", "early"); }, "early/depth.txt: none of its 1 frames");
  // A corrupt image mid-sequence: an error naming it, and no output.
  s.write("robot2", {0.0, 1.0}, {0.0, 1.0});
  testing::write_text(s.tmp / "robot2/depth/000001.png", "garbage");
  expect_error<std::runtime_error>([&] { write_replay_outputs(s.replay("human", "robot2"), s.tmp / "out"); },
                                   "000001.png: not a PNG");
  EXPECT_FALSE(fs::exists(s.tmp / "out"));
}

// Robot frames older than the first human view wait for it, then go in with
// their own stamps: every frame is fused, and planning starts at the view.
TEST(Replay, RobotFramesBeforeTheFirstViewAreFusedAfterIt) {
  PlaneAhead s;
  s.write("human", {2.0}, {2.0});
  s.write("robot", {0.0, 1.0, 2.0, 3.0}, {0.0, 1.0, 2.0, 3.0});
  s.config.max_pose_gap = 1.0;
  const ReplayResult r = s.replay("human", "robot");
  EXPECT_EQ(r.counts["robot"]["fused"], 4);
  EXPECT_EQ(r.counts["robot"]["deferred_to_first_view"], 2);
  ASSERT_EQ(r.plans.size(), 2u);  // at 2 and 3
  EXPECT_EQ(r.plans.front().t, 2.0);
  EXPECT_EQ(r.explorer->stats()["robot_frames"]["frames"], 4);
}

TEST(Replay, WritesEveryOutputWithThePlansHeader) {
  PlaneAhead s;
  s.write("human", {0.0}, {0.0});
  s.write("robot", {0.0, 3.0}, {0.0, 2.0});
  s.config.max_pose_gap = 5.0;
  write_replay_outputs(s.replay("human", "robot"), s.tmp / "out");
  for (const char* f : {"plans.csv", "timeseries.csv", "map.bt", "cells.ply", "stats.json"}) {
    EXPECT_TRUE(fs::exists(s.tmp / "out" / f)) << f;
  }
  const std::string plans = testing::read_text(s.tmp / "out/plans.csv");
  EXPECT_EQ(plans.substr(0, plans.find('\n')), "t,x,y,z,yaw,chosen,outcome,score,plan_ms");
  EXPECT_EQ(std::count(plans.begin(), plans.end(), '\n'), 4);  // header + plans at 0, 1, 2
  const std::string series = testing::read_text(s.tmp / "out/timeseries.csv");
  EXPECT_EQ(series.substr(0, series.find('\n')), kTimeSeriesHeader);
}

TEST(ReplayConfig, ReadsTheMapConfigPlusReplayKeys) {
  TempDir tmp;
  const std::string grid = "grid: {min: [0, 0, 0], max: [3, 3, 3], resolution: 0.3}\n";
  testing::write_text(tmp / "a.yaml", grid + "replay: {objective: csqmi, max_pose_gap: 0.1}\nsim: {}\n");
  const ReplayConfig a = load_replay_config(tmp / "a.yaml");
  EXPECT_EQ(a.objective, "csqmi");
  EXPECT_EQ(a.max_pose_gap, 0.1);
  EXPECT_TRUE(a.objective_camera_from_sequence);
  testing::write_text(tmp / "b.yaml", grid + "robot: {camera: d455}\n");
  const ReplayConfig b = load_replay_config(tmp / "b.yaml");
  EXPECT_FALSE(b.objective_camera_from_sequence);
  EXPECT_EQ(b.objective, "oavi");
  EXPECT_EQ(b.max_pose_gap, 0.05);
  testing::write_text(tmp / "c.yaml", grid + "replay: {objective: best}\n");
  expect_error<std::invalid_argument>([&] { load_replay_config(tmp / "c.yaml"); }, "replay.objective");
  testing::write_text(tmp / "d.yaml", grid + "replay: {max_pose_gap: -1}\n");
  expect_error<std::invalid_argument>([&] { load_replay_config(tmp / "d.yaml"); }, "replay.max_pose_gap");
  testing::write_text(tmp / "e.yaml", grid + "replay: {speed: 2}\n");
  expect_error<std::invalid_argument>([&] { load_replay_config(tmp / "e.yaml"); }, "speed: unknown key");
  testing::write_text(tmp / "f.yaml", grid + "extra: 1\n");
  expect_error<std::invalid_argument>([&] { load_replay_config(tmp / "f.yaml"); }, "extra");
}

TEST(RecordedRobotState, PoseAndNeighbouringVelocitiesOrTheRecordedState) {
  // Flying +x at 0.5 m/s while turning at 0.2 rad/s, sampled at 10 Hz.
  std::vector<StampedPose> samples;
  auto pose = [](double t) { return camera_pose_from_yaw({0.5 * t, 1.0, 2.0 + 0.1 * t}, 0.2 * t); };
  for (int j = 0; j <= 10; ++j) {
    const Eigen::Quaterniond q(pose(j / 10.0).linear());
    samples.push_back(make_stamped_pose(j / 10.0, pose(j / 10.0).translation(), q.x(), q.y(), q.z(), q.w()));
  }
  const PoseStream poses(samples);
  const std::optional<ReplayState> state = recorded_robot_state(poses, {}, 0.5, 0.05);
  ASSERT_TRUE(state);
  EXPECT_EQ(state->source, StateSource::kPoses);
  const RobotState* s = &state->state;
  EXPECT_NEAR(s->position.x(), 0.25, 1e-12);
  EXPECT_NEAR(s->yaw, 0.1, 1e-12);
  EXPECT_NEAR(s->v_x, 0.5 * std::cos(0.1), 1e-9);  // the heading is 0.1 rad off +x
  EXPECT_NEAR(s->v_z, 0.1, 1e-9);
  EXPECT_NEAR(s->yaw_rate, 0.2, 1e-9);
  EXPECT_EQ(s->a_x, 0.0);
  EXPECT_FALSE(recorded_robot_state(poses, {}, 1.5, 0.05));
  StampedState rec;
  rec.t = 0.5;
  rec.state = RobotState::At({7, 8, 9}, 3.0);
  rec.state.a_x = 0.25;
  const std::optional<ReplayState> r = recorded_robot_state(poses, {rec}, 0.5 + 1e-9, 0.05);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->source, StateSource::kStateFile);
  EXPECT_EQ(r->state.position, Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(r->state.a_x, 0.25);
}

}  // namespace
}  // namespace coexplore
