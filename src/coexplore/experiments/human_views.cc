#include "coexplore/experiments/human_views.h"

#include <cmath>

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

void HumanViewTracker::before_view(const OccupancyGrid& map) {
  roi_before_.resize(static_cast<size_t>(map.num_cells()));
  for (int64_t i = 0; i < map.num_cells(); ++i) roi_before_[i] = map.roi(i);
}

void HumanViewTracker::after_view(const OccupancyGrid& map, double t, const Eigen::Isometry3d& world_from_camera,
                                  const RoiFrustum& frustum, int64_t roi_marked) {
  View v{t, world_from_camera.translation(), camera_yaw(world_from_camera), roi_marked, 0, {}, -1.0,
         roi_footprint_xy(frustum)};
  for (int64_t i = 0; i < map.num_cells(); ++i) {
    if (map.roi(i) && !roi_before_[i] && !map.observed(i)) v.unknown.push_back(i);
  }
  v.hidden = static_cast<int64_t>(v.unknown.size());
  views_.push_back(std::move(v));
  frusta_.push_back(frustum);
}

void HumanViewTracker::add_second(const OccupancyGrid& map, double t, const Eigen::Vector3d& robot) {
  for (View& v : views_) {
    if (v.unknown.empty()) continue;
    // Drop the cells observed by now; the list only shrinks.
    size_t keep = 0;
    for (int64_t i : v.unknown)
      if (!map.observed(i)) v.unknown[keep++] = i;
    v.unknown.resize(keep);
    if (v.half_time < 0 && v.hidden > 0 && 2 * static_cast<int64_t>(keep) <= v.hidden) v.half_time = t - v.t;
  }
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
    const double observed = v.hidden > 0 ? 1.0 - double(v.unknown.size()) / double(v.hidden) : 1.0;
    views.push_back({{"t", v.t},
                     {"x", v.position.x()},
                     {"y", v.position.y()},
                     {"z", v.position.z()},
                     {"yaw", v.yaw},
                     {"roi_marked", v.roi_marked},
                     {"hidden_new_cells", v.hidden},
                     {"half_time_s", v.half_time},
                     {"observed_fraction", observed},
                     {"fov_xy", v.fov}});
    if (j == 0 || v.hidden < kMinHiddenNewCells) continue;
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
          {"time_in_latest_view_fraction", seconds_ > 0 ? double(inside_latest_) / double(seconds_) : 0.0}};
}

}  // namespace coexplore
