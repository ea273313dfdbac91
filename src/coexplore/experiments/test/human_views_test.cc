// The moving-human metrics on a hand-made map: which cells are a view's
// hidden new ROI, whose observation counts for the robot, the half times and
// the time spent inside the newest view.
#include "coexplore/experiments/human_views.h"

#include <gtest/gtest.h>

#include "coexplore/sensor/frames.h"

namespace coexplore {
namespace {

struct Scene {
  GridGeometry geom{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4, 2, 2), 0.1};
  OccupancyGrid map{geom};
  DepthCamera camera = DepthCamera::FromFov(8, 6, 1.2, 1.0, 0.1, 3.5, 1);

  // A view from (x, 1, 1) along +x: marks its frustum, then "scans" the cells
  // nearer than x + near (they become observed).
  int64_t view(HumanViewTracker& tracker, double t, double x, double near) {
    const Eigen::Isometry3d pose = camera_pose_from_yaw({x, 1.0, 1.0}, 0.0);
    tracker.before_view(map, t);
    const RoiFrustum f(camera, pose, camera.max_range(), 1.0);
    const int64_t marked = mark_roi(map, f);
    for (int64_t i = 0; i < map.num_cells(); ++i)
      if (geom.center(i).x() < x + near && f.contains(geom.center(i))) map.add_log_odds(i, -0.4f);
    tracker.after_view(map, t, pose, f, marked);
    return marked;
  }
  // The robot observes the first n unknown ROI cells (index order).
  void observe_roi(int64_t n) {
    for (int64_t i = 0; i < map.num_cells() && n > 0; ++i)
      if (map.roi(i) && !map.observed(i)) map.add_log_odds(i, -0.4f), --n;
  }
  int64_t unknown_roi() const {
    int64_t n = 0;
    for (int64_t i = 0; i < map.num_cells(); ++i) n += map.roi(i) && !map.observed(i);
    return n;
  }
};

TEST(HumanViews, HalfTimesCountTheRobotsObservationsOnly) {
  Scene s;
  HumanViewTracker tracker;
  s.view(tracker, 0.0, 0.05, 1.0);
  const int64_t hidden0 = s.unknown_roi();
  ASSERT_GT(hidden0, 200);
  // Only a cell outside every frustum observed yet; the robot outside.
  s.map.add_log_odds(s.geom.linear(s.geom.cell_of({3.95, 0.05, 0.05})), -0.4f);
  tracker.add_second(s.map, 1.0, {3.9, 1.9, 1.9});
  s.observe_roi(hidden0 / 2);
  tracker.add_second(s.map, 2.0, {1.0, 1.0, 1.0});  // half observed, robot inside
  // A second view further on: its scan observes what is left of the first
  // view's hidden cells nearer than 2.6 m; those are the human's, not the robot's.
  s.view(tracker, 5.0, 1.0, 1.6);
  const int64_t hidden1 = s.unknown_roi();
  tracker.add_second(s.map, 6.0, {0.5, 1.9, 0.1});
  s.observe_roi(hidden1);
  tracker.add_second(s.map, 9.0, {0.5, 1.9, 0.1});
  const nlohmann::json j = tracker.to_json();
  ASSERT_EQ(j["human_views"].size(), 2u);
  const nlohmann::json& v0 = j["human_views"][0];
  const nlohmann::json& v1 = j["human_views"][1];
  EXPECT_EQ(v0["hidden_new_cells"], hidden0);
  EXPECT_EQ(v0["half_time_s"], 2.0);
  EXPECT_GT(v0["seen_by_later_views"].get<int64_t>(), 0);
  EXPECT_EQ(v0["robot_observed_fraction"], 1.0);
  EXPECT_EQ(v1["hidden_new_cells"], hidden1 - (hidden0 - hidden0 / 2 - v0["seen_by_later_views"].get<int64_t>()));
  EXPECT_EQ(v1["seen_by_later_views"], 0);
  EXPECT_EQ(v1["half_time_s"], 4.0);  // observed by t = 9, the view at t = 5
  EXPECT_DOUBLE_EQ(v1["x"].get<double>(), 1.0);
  EXPECT_NEAR(v1["yaw"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(j["new_roi_views"], 1);  // the later view only
  EXPECT_EQ(j["new_roi_halved"], 1);
  EXPECT_EQ(j["new_roi_half_time_s_mean"], 4.0);
  // Inside the newest frustum at t = 2 only (at 6 the robot is beside it).
  EXPECT_DOUBLE_EQ(j["time_in_latest_view_fraction"].get<double>(), 1.0 / 4.0);
  // Every cell the robot observed lay in the newest view's frustum but the one.
  const double in_latest = j["robot_observations_in_latest_view_fraction"];
  EXPECT_GT(in_latest, 0.5);
  EXPECT_LT(in_latest, 1.0);
}

TEST(HumanViews, AViewThatHalvesNothingStaysUnhalved) {
  Scene s;
  HumanViewTracker tracker;
  s.view(tracker, 0.0, 0.05, 0.5);
  s.view(tracker, 30.0, 0.05, 0.5);  // the same view again: nothing new
  tracker.add_second(s.map, 31.0, {3.9, 0.1, 0.1});
  const nlohmann::json j = tracker.to_json();
  EXPECT_EQ(j["human_views"][1]["hidden_new_cells"], 0);
  EXPECT_EQ(j["human_views"][0]["half_time_s"], -1.0);
  EXPECT_EQ(j["new_roi_views"], 0);
  EXPECT_EQ(j["new_roi_half_time_s_mean"], -1.0);
  EXPECT_EQ(j["time_in_latest_view_fraction"], 0.0);
  // One region: the first view's ROI entropy is the map's ROI entropy.
  EXPECT_NEAR(j["first_view_roi_entropy_bits"].get<double>(), s.map.roi_entropy_bits(), 1e-6);
  EXPECT_GT(s.map.roi_entropy_bits(), 100.0);
}

}  // namespace
}  // namespace coexplore
