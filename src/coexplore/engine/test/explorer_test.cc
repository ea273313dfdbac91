#include "coexplore/engine/explorer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "coexplore/sensor/frames.h"

namespace coexplore {
namespace {

// A 12 x 12 x 4 m box at 0.3 m with a wall 8 m in front of a camera at
// (2, 6, 1.5) looking along +x.
ExplorerConfig small_config() {
  ExplorerConfig c;
  c.map.grid.min = {0, 0, 0};
  c.map.grid.max = {12, 12, 4};
  c.map.grid.resolution = 0.3;
  c.map.human.camera = DepthCamera::D455(6.0, 16);
  c.map.robot.camera = DepthCamera::D455(5.0, 16);
  c.objective.max_range = 5.0;
  return c;
}

const Eigen::Vector3d kHuman{2.0, 6.0, 1.5};

// Camera-frame points of a wall at distance `depth` ahead, one per used pixel.
std::vector<Eigen::Vector3f> wall_points(const DepthCamera& camera, double depth) {
  std::vector<Eigen::Vector3f> pts;
  const auto& k = camera.intrinsics();
  for (int v = 0; v < k.height; v += camera.downsample())
    for (int u = 0; u < k.width; u += camera.downsample()) pts.push_back(camera.back_project(u, v, depth).cast<float>());
  return pts;
}

struct MapSnapshot {
  std::vector<float> log_odds, distance;
  std::vector<uint8_t> flags;
  double map_bits, roi_bits;
};

MapSnapshot snapshot(const OccupancyGrid& m) {
  return {std::vector<float>(m.log_odds_data(), m.log_odds_data() + m.num_cells()),
          std::vector<float>(m.distance_data(), m.distance_data() + m.num_cells()),
          std::vector<uint8_t>(m.flags_data(), m.flags_data() + m.num_cells()), m.map_entropy_bits(),
          m.roi_entropy_bits()};
}

void expect_same(const MapSnapshot& a, const MapSnapshot& b) {
  EXPECT_EQ(a.log_odds, b.log_odds);
  EXPECT_EQ(a.distance, b.distance);
  EXPECT_EQ(a.flags, b.flags);
  EXPECT_EQ(a.map_bits, b.map_bits);
  EXPECT_EQ(a.roi_bits, b.roi_bits);
}

class ExplorerTest : public ::testing::Test {
 protected:
  ExplorerConfig config = small_config();
  Explorer ex{config, "oavi"};
  Eigen::Isometry3d human = camera_pose_from_yaw(kHuman, 0.0);
  void view() { ex.add_human_view(0.0, human, wall_points(config.map.human.camera, 4.0)); }
};

TEST_F(ExplorerTest, HumanViewMarksRoiAndFusesTheScan) {
  const FrameReport r = ex.add_human_view(0.0, human, wall_points(config.map.human.camera, 4.0));
  EXPECT_GT(r.roi_marked, 0);
  EXPECT_EQ(ex.map().counts().roi, r.roi_marked);
  EXPECT_EQ(r.points, r.scan.rays);
  EXPECT_GT(r.scan.hits, r.points / 2);  // returns at 4 m depth inside the box (the rest fall below its floor)
  // The wall cell straight ahead is occupied, the cell halfway free.
  const GridGeometry& g = ex.map().geometry();
  EXPECT_EQ(ex.map().state(g.linear(g.cell_of(kHuman + Eigen::Vector3d(4.05, 0, 0)))), CellState::kOccupied);
  EXPECT_EQ(ex.map().state(g.linear(g.cell_of(kHuman + Eigen::Vector3d(2.0, 0, 0)))), CellState::kFree);
  EXPECT_TRUE(ex.roi_contains(kHuman + Eigen::Vector3d(3.0, 0, 0)));
  EXPECT_FALSE(ex.roi_contains(kHuman - Eigen::Vector3d(1.0, 0, 0)));
}

TEST_F(ExplorerTest, CameraAndWorldFramePointsGiveTheSameMap) {
  Explorer other(config, "oavi");
  const auto cam = wall_points(config.map.human.camera, 4.0);
  std::vector<Eigen::Vector3f> world;
  for (const auto& p : cam) world.push_back((human.cast<float>() * p));
  ex.add_human_view(0.0, human, cam, PointFrame::kCamera);
  other.add_human_view(0.0, human, world, PointFrame::kWorld);
  expect_same(snapshot(ex.map()), snapshot(other.map()));
}

TEST_F(ExplorerTest, DepthImageViewEqualsItsPoints) {
  const DepthCamera& cam = config.map.human.camera;
  DepthImage img{cam.intrinsics().width, cam.intrinsics().height, {}};
  img.depth.assign(static_cast<size_t>(img.width) * img.height, 4.0f);
  Explorer other(config, "oavi");
  ex.add_human_view(0.0, human, img, cam);
  other.add_human_view(0.0, human, cam.depth_to_points(img, human, config.map.human.no_return), PointFrame::kWorld);
  expect_same(snapshot(ex.map()), snapshot(other.map()));
}

TEST_F(ExplorerTest, SecondHumanViewAddsItsFrustumToTheRoi) {
  view();
  const int64_t first = ex.map().counts().roi;
  const Eigen::Isometry3d turned = camera_pose_from_yaw(kHuman, M_PI / 2);
  const FrameReport r = ex.add_human_view(1.0, turned, wall_points(config.map.human.camera, 3.0));
  EXPECT_GT(r.roi_marked, 0);
  EXPECT_EQ(ex.map().counts().roi, first + r.roi_marked);
  ASSERT_EQ(ex.roi_views().size(), 2u);
  EXPECT_TRUE(ex.roi_contains(kHuman + Eigen::Vector3d(3.0, 0, 0)));  // the first view
  EXPECT_TRUE(ex.roi_contains(kHuman + Eigen::Vector3d(0, 2.5, 0)));  // the second
}

TEST_F(ExplorerTest, PlanCommitsToTheChosenPrimitiveAndSamplesIt) {
  view();
  const RobotState start = RobotState::At(kHuman + Eigen::Vector3d(0.5, 0, 0), 0.0);
  const Plan p = ex.plan(0.0, start);
  ASSERT_GE(p.result.chosen, 0);
  EXPECT_EQ(p.result.candidates.size(), static_cast<size_t>(p.result.num_forward) + 3);
  if (p.outcome() == PlanOutcome::kBest || p.outcome() == PlanOutcome::kUninformative) {
    EXPECT_EQ(p.library_index, p.result.chosen);
  } else {
    EXPECT_EQ(p.library_index, -1);
  }
  // Samples at the mapping period over the whole primitive, from the start state.
  const double T = p.chosen().duration();
  ASSERT_EQ(p.trajectory.size(), static_cast<size_t>(std::lround(T * config.planner.mapping_rate_hz)) + 1);
  EXPECT_EQ(p.trajectory.front().position, start.position);
  EXPECT_DOUBLE_EQ(p.trajectory.back().t, T);
  EXPECT_EQ(p.trajectory.back().position, p.chosen().end_state().position);
  // The reference state follows the committed primitive.
  ASSERT_NE(ex.committed(), nullptr);
  EXPECT_EQ(ex.reference_state(0.7).position, p.chosen().state_at(0.7).position);
  EXPECT_EQ(ex.stats()["plans"], 1);
}

TEST_F(ExplorerTest, TrajectoryReachesThePrimitivesEndAndTheRobotHoversAfterIt) {
  ExplorerConfig c = config;
  c.planner.primitives.duration = 2.05;  // not a whole number of 0.1 s periods
  Explorer odd(c, "oavi");
  odd.add_human_view(0.0, human, wall_points(c.map.human.camera, 4.0));
  const Plan p = odd.plan(3.0, RobotState::At(kHuman + Eigen::Vector3d(0.5, 0, 0), 0.0));
  ASSERT_EQ(p.trajectory.size(), 22u);  // 3.0, 3.1, ..., 5.0 and the end at 5.05
  EXPECT_DOUBLE_EQ(p.trajectory[10].t, 4.0);
  EXPECT_DOUBLE_EQ(p.trajectory.back().t, 3.0 + 2.05);
  EXPECT_EQ(p.trajectory.back().position, p.chosen().end_state().position);
  EXPECT_EQ(odd.reference_state(4.5).position, p.chosen().state_at(1.5).position);
  const RobotState after = odd.reference_state(9.0);
  EXPECT_EQ(after.position, p.chosen().end_state().position);
  EXPECT_EQ(after.yaw, p.chosen().end_state().yaw);
  EXPECT_EQ(after.v_x, 0.0);
  EXPECT_EQ(after.yaw_rate, 0.0);
  // A time that is not finite has no reference state (NaN would read as the hover).
  for (double t : {NAN, INFINITY, -INFINITY}) EXPECT_THROW((void)odd.reference_state(t), std::invalid_argument) << t;
}

TEST_F(ExplorerTest, RobotFrameOrPlanBeforeAnyHumanViewIsRefused) {
  const auto pts = wall_points(config.map.robot.camera, 3.0);
  EXPECT_THROW(ex.add_robot_frame(0.0, human, pts), std::logic_error);
  EXPECT_THROW(ex.plan(0.0, RobotState::At(kHuman, 0.0)), std::logic_error);
  EXPECT_THROW((void)ex.reference_state(0.0), std::logic_error);
  for (double t : {NAN, INFINITY, -INFINITY}) EXPECT_THROW((void)ex.reference_state(t), std::invalid_argument) << t;
  EXPECT_EQ(ex.map().counts().unknown, ex.map().num_cells());
}

// Every bad input throws a message naming it and leaves the map as it was.
TEST_F(ExplorerTest, BadInputThrowsAndLeavesTheMapUnchanged) {
  view();
  const auto pts = wall_points(config.map.robot.camera, 3.0);
  ex.add_robot_frame(5.0, human, pts);
  const MapSnapshot before = snapshot(ex.map());
  auto expect_refused = [&](auto&& call, const std::string& needle) {
    try {
      call();
      ADD_FAILURE() << "expected an exception containing '" << needle << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    expect_same(before, snapshot(ex.map()));
  };
  expect_refused([&] { ex.add_robot_frame(4.0, human, pts); }, "older than the last robot frame (5 s)");
  expect_refused([&] { ex.add_human_view(-1.0, human, pts); }, "older than the last human view (0 s)");
  ex.plan(5.0, RobotState::At(kHuman + Eigen::Vector3d(0.5, 0, 0), 0.0));
  expect_refused([&] { ex.plan(4.0, RobotState::At(kHuman, 0.0)); }, "older than the last plan (5 s)");
  // The streams keep their own clocks: a frame stamped before the last plan is fused.
  Explorer late(config, "oavi");
  late.add_human_view(0.0, human, pts);
  late.plan(2.0, RobotState::At(kHuman + Eigen::Vector3d(0.5, 0, 0), 0.0));
  EXPECT_NO_THROW(late.add_robot_frame(1.9, human, pts));
  // A depth camera of another range than the configured sensor's would turn its
  // zero pixels into hits: refused.
  const DepthCamera short_cam = DepthCamera::D455(3.0, 16);
  DepthImage img{short_cam.intrinsics().width, short_cam.intrinsics().height, {}};
  img.depth.assign(static_cast<size_t>(img.width) * img.height, 0.0f);
  expect_refused([&] { ex.add_robot_frame(6.0, human, img, short_cam); }, "differs from the configured sensor's (5 m)");
  expect_refused([&] { ex.add_human_view(6.0, human, img, short_cam); }, "differs from the configured sensor's (6 m)");
  expect_refused([&] { ex.add_robot_frame(std::nan(""), human, pts); }, "not finite");
  Eigen::Isometry3d outside = camera_pose_from_yaw({-1.0, 6.0, 1.5}, 0.0);
  expect_refused([&] { ex.add_robot_frame(6.0, outside, pts); }, "outside the map");
  expect_refused([&] { ex.add_human_view(6.0, outside, pts); }, "outside the map");
  Eigen::Isometry3d nan_pose = human;
  nan_pose.translation().x() = std::numeric_limits<double>::quiet_NaN();
  expect_refused([&] { ex.add_robot_frame(6.0, nan_pose, pts); }, "pose is not finite");
  Eigen::Isometry3d sheared = human;
  sheared.linear()(0, 1) += 0.01;
  expect_refused([&] { ex.add_robot_frame(6.0, sheared, pts); }, "not a rotation");
  auto bad = pts;
  bad[7].y() = std::numeric_limits<float>::infinity();
  expect_refused([&] { ex.add_robot_frame(6.0, human, bad); }, "point 7");
  expect_refused([&] { ex.add_human_view(6.0, human, bad); }, "point 7");
  expect_refused([&] { ex.plan(6.0, RobotState::At({-5, 6, 1.5}, 0.0)); }, "outside");
  // A refused call does not advance the clock either.
  EXPECT_EQ(ex.last_time(), 5.0);  // the newest input, over every stream
  EXPECT_EQ(ex.roi_views().size(), 1u);
  // A recorded quaternion with four decimals is a rotation within the tolerance.
  Eigen::Isometry3d recorded = human;
  recorded.linear() = Eigen::Quaterniond(0.5001, -0.5, 0.5, -0.5).toRotationMatrix();
  EXPECT_NO_THROW(ex.add_robot_frame(6.0, recorded, pts));
}

TEST_F(ExplorerTest, ResetForgetsEverything) {
  view();
  ex.plan(0.0, RobotState::At(kHuman + Eigen::Vector3d(0.5, 0, 0), 0.0));
  const MapSnapshot first = snapshot(ex.map());
  ex.reset();
  EXPECT_EQ(ex.map().counts().unknown, ex.map().num_cells());
  EXPECT_EQ(ex.map().counts().roi, 0);
  EXPECT_EQ(ex.committed(), nullptr);
  EXPECT_TRUE(ex.roi_views().empty());
  EXPECT_FALSE(ex.last_time().has_value());
  EXPECT_EQ(ex.stats()["human_views"]["frames"], 0);
  EXPECT_EQ(ex.stats()["plans"], 0);
  EXPECT_THROW(ex.plan(0.0, RobotState::At(kHuman, 0.0)), std::logic_error);
  // The same view after a reset builds the same map as the first time.
  view();
  expect_same(first, snapshot(ex.map()));
}

// With skip_nonfinite_points a frame's NaN/inf points are dropped and counted
// (stats' skipped_nonfinite) rather than refused, and the map is the one the
// finite points alone build; observations counts the views and frames fused.
TEST(ExplorerStats, SkipNonfinitePointsDropsAndCountsThem) {
  ExplorerConfig c = small_config();
  c.skip_nonfinite_points = true;
  Explorer skipping(c, "oavi"), clean(small_config(), "oavi");
  const Eigen::Isometry3d pose = camera_pose_from_yaw(kHuman, 0.0);
  const std::vector<Eigen::Vector3f> pts = wall_points(c.map.human.camera, 4.0);
  std::vector<Eigen::Vector3f> holes = pts;
  holes.insert(holes.begin() + 3, Eigen::Vector3f(NAN, 0, 1));
  holes.push_back(Eigen::Vector3f(0, INFINITY, 1));
  for (Explorer* ex : {&skipping, &clean}) {
    const std::vector<Eigen::Vector3f>& in = ex == &skipping ? holes : pts;
    const FrameReport r = ex->add_human_view(0.0, pose, in);
    EXPECT_EQ(r.points, int64_t(pts.size()));
    EXPECT_EQ(r.scan.skipped_nonfinite, ex == &skipping ? 2 : 0);
    ex->add_robot_frame(1.0, pose, in);
  }
  expect_same(snapshot(clean.map()), snapshot(skipping.map()));
  const nlohmann::json s = skipping.stats(), t = clean.stats();
  EXPECT_EQ(s["skipped_nonfinite"], 4);
  EXPECT_EQ(t["skipped_nonfinite"], 0);
  EXPECT_EQ(s["observations"], 2);
  EXPECT_EQ(s["human_views"], t["human_views"]);  // the finite points only
  EXPECT_THROW(clean.add_robot_frame(2.0, pose, holes), std::invalid_argument);  // off: refused
}

TEST(ExplorerConfigTest, UnknownObjectiveIsRefused) {
  EXPECT_THROW(Explorer(small_config(), "entropy"), std::invalid_argument);
}

}  // namespace
}  // namespace coexplore

namespace coexplore {
namespace {

// The map owns the clamping bounds and the objectives ask it: raising
// robot.occupancy.p_min in a config makes the cells missed four times
// certain free (0.4^4 odds reach p = 0.165 < 0.2), so they stop adding
// information, while the default bound (0.1192) leaves them uncertain.
TEST(ExplorerOwnership, RobotPMinSetsWhatTheObjectiveTreatsAsCertain) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "coexplore_engine_pmin";
  std::filesystem::create_directories(dir);
  const std::string grid = "grid: {min: [0, 0, 0], max: [12, 12, 4], resolution: 0.3}\n";
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  const ExplorerConfig plain = load_explorer_config(write("plain.yaml", grid));
  const ExplorerConfig raised = load_explorer_config(write("raised.yaml", grid + "robot: {occupancy: {p_min: 0.2}}\n"));
  EXPECT_EQ(raised.map.human.model.p_min, 0.2);  // the human follows the map's one range
  double scores[2];
  int64_t clamped[2];
  int k = 0;
  for (const ExplorerConfig* c : {&plain, &raised}) {
    Explorer ex(*c, "csqmi");
    const Eigen::Isometry3d pose = camera_pose_from_yaw(kHuman, 0.0);
    const auto far = wall_points(DepthCamera::D455(6.0, 16), 30.0);  // no returns: misses only
    ex.add_human_view(0.0, pose, far);
    for (int f = 1; f <= 3; ++f) ex.add_robot_frame(f, pose, far);
    clamped[k] = 0;
    for (int64_t i = 0; i < ex.map().num_cells(); ++i) clamped[k] += ex.map().at_free_clamp(i);
    scores[k++] = ex.objective().score(ex.map(), pose);
  }
  EXPECT_EQ(clamped[0], 0);
  EXPECT_GT(clamped[1], 100);
  EXPECT_LT(scores[1], scores[0]);
  // A human bound that contradicts the map's is refused.
  EXPECT_THROW(load_explorer_config(write("bad.yaml", grid + "human: {occupancy: {p_min: 0.3}}\n")),
               std::invalid_argument);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace coexplore

namespace coexplore {
namespace {

TEST(ExplorerConfigTest, ObjectiveRangeMustBeTheRobots) {
  ExplorerConfig c = small_config();
  c.objective.max_range = 4.0;
  try {
    c.validate();
    ADD_FAILURE() << "a 4 m objective range beside a 5 m robot range was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("objective.max_range (4 m) must equal robot.max_range (5 m)"),
              std::string::npos)
        << e.what();
  }
  c.map.robot.camera = DepthCamera::D455(4.0, 16);
  EXPECT_NO_THROW(c.validate());
}

}  // namespace
}  // namespace coexplore
