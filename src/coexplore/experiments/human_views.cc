#include "coexplore/experiments/human_views.h"

#include <cmath>

#include "coexplore/map/entropy.h"

#include "coexplore/sensor/frames.h"

namespace coexplore {

nlohmann::json roi_footprint_xy(const RoiFrustum& roi) {
  const auto& v = roi.vertices();
  nlohmann::json fov = nlohmann::json::array();
  for (int i : {0, 1, 2, 0}) fov.push_back({v[i].x(), v[i].y()});
  fov[1] = {0.5 * (v[1].x() + v[4].x()), 0.5 * (v[1].y() + v[4].y())};
  fov[2] = {0.5 * (v[2].x() + v[3].x()), 0.5 * (v[2].y() + v[3].y())};
  return fov;
}

void HumanViewTracker::update(const OccupancyGrid& map, double t) {
  for (View& v : views_) {
    // Drop the cells observed by now; the list only shrinks.
    size_t keep = 0;
    for (int64_t i : v.unknown)
      if (!map.observed(i)) v.unknown[keep++] = i;
    v.unknown.resize(keep);
    const int64_t left = v.hidden - v.seen_by_human;
    if (v.half_time < 0 && left > 0 && 2 * static_cast<int64_t>(keep) <= left) v.half_time = t - v.t;
  }
}

void HumanViewTracker::count_robot_observations(const OccupancyGrid& map) {
  observed_.resize(static_cast<size_t>(map.num_cells()), 0);
  for (int64_t i = 0; i < map.num_cells(); ++i) {
    if (observed_[i] || !map.observed(i)) continue;
    observed_[i] = 1;
    ++robot_new_;
    robot_new_in_latest_ += !latest_.empty() && latest_[i];
  }
}

void HumanViewTracker::before_view(const OccupancyGrid& map, double t) {
  update(map, t);  // what the robot observed until this view
  count_robot_observations(map);
  roi_before_.resize(static_cast<size_t>(map.num_cells()));
  for (int64_t i = 0; i < map.num_cells(); ++i) roi_before_[i] = map.roi(i);
}

void HumanViewTracker::after_view(const OccupancyGrid& map, double t, const Eigen::Isometry3d& world_from_camera,
                                  const RoiFrustum& frustum, int64_t roi_marked) {
  // Hidden cells of earlier views that this view's own scan observed are the
  // human's doing, not the robot's: they leave those views' counts.
  for (View& v : views_) {
    size_t keep = 0;
    for (int64_t i : v.unknown)
      if (!map.observed(i)) v.unknown[keep++] = i;
    v.seen_by_human += static_cast<int64_t>(v.unknown.size() - keep);
    v.unknown.resize(keep);
  }
  View v{t, world_from_camera.translation(), camera_yaw(world_from_camera), roi_marked, 0, 0, {}, -1.0,
         roi_footprint_xy(frustum)};
  for (int64_t i = 0; i < map.num_cells(); ++i) {
    if (map.roi(i) && !roi_before_[i] && !map.observed(i)) v.unknown.push_back(i);
  }
  v.hidden = static_cast<int64_t>(v.unknown.size());
  views_.push_back(std::move(v));
  frusta_.push_back(frustum);
  // The newest view's region, and the human's own observations (not the robot's).
  const GridGeometry& g = map.geometry();
  const Eigen::AlignedBox3d box = frustum.bounds();
  latest_.assign(static_cast<size_t>(map.num_cells()), 0);
  for (int64_t i = 0; i < map.num_cells(); ++i) {
    const Eigen::Vector3d c = g.center(i);
    latest_[i] = box.contains(c) && frustum.contains(c);
    if (map.observed(i)) observed_[i] = 1;
    if (views_.size() == 1 && map.roi(i)) first_roi_.push_back(i);
  }
}

void HumanViewTracker::add_second(const OccupancyGrid& map, double t, const Eigen::Vector3d& robot) {
  update(map, t);
  count_robot_observations(map);
  first_roi_entropy_ = 0.0;
  for (int64_t i : first_roi_) first_roi_entropy_ += binary_entropy_log_odds(map.log_odds(i));
  if (!frusta_.empty()) {
    ++seconds_;
    inside_latest_ += frusta_.back().contains(robot);
  }
}

nlohmann::json HumanViewTracker::to_json() const {
  nlohmann::json views = nlohmann::json::array();
  double sum = 0.0;
  int64_t counted = 0, halved = 0;
  for (size_t j = 0; j < views_.size(); ++j) {
    const View& v = views_[j];
    const int64_t left = v.hidden - v.seen_by_human;  // the robot's to explore
    const double observed = left > 0 ? 1.0 - double(v.unknown.size()) / double(left) : 1.0;
    views.push_back({{"t", v.t},
                     {"x", v.position.x()},
                     {"y", v.position.y()},
                     {"z", v.position.z()},
                     {"yaw", v.yaw},
                     {"roi_marked", v.roi_marked},
                     {"hidden_new_cells", v.hidden},
                     {"seen_by_later_views", v.seen_by_human},
                     {"half_time_s", v.half_time},
                     {"robot_observed_fraction", observed},
                     {"fov_xy", v.fov}});
    if (j == 0 || left < kMinHiddenNewCells) continue;
    ++counted;
    if (v.half_time >= 0) {
      ++halved;
      sum += v.half_time;
    }
  }
  return {{"human_views", views},
          {"new_roi_views", counted},
          {"new_roi_halved", halved},
          {"new_roi_half_time_s_mean", halved > 0 ? sum / double(halved) : -1.0},
          {"time_in_latest_view_fraction", seconds_ > 0 ? double(inside_latest_) / double(seconds_) : 0.0},
          {"robot_observations_in_latest_view_fraction",
           robot_new_ > 0 ? double(robot_new_in_latest_) / double(robot_new_) : 0.0},
          {"first_view_roi_entropy_bits", first_roi_entropy_}};
}

}  // namespace coexplore
