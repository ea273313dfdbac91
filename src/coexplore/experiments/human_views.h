#pragma once
// What a trial with more than one human view measures: for each view, the
// ROI cells it added that the human could not see (its hidden new ROI) and
// how fast the robot observes them; and how much of the time the robot
// spends inside the newest view's frustum (does it follow the attention?).

#include <Eigen/Geometry>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "coexplore/map/occupancy_grid.h"
#include "coexplore/map/roi_frustum.h"

namespace coexplore {

/// The top-down footprint of a view's ROI frustum: apex, the two far
/// corners' midpoints (left, right), apex again, as [x, y] pairs.
nlohmann::json roi_footprint_xy(const RoiFrustum& frustum);

/// Views whose hidden new ROI has fewer cells than this are listed but not
/// averaged: halving a handful of cells says nothing about the robot.
inline constexpr int64_t kMinHiddenNewCells = 100;

class HumanViewTracker {
 public:
  /// Call just before a view is added: remembers which cells are ROI already.
  void before_view(const OccupancyGrid& map);
  /// Call just after it: its new ROI cells still unknown after its own scan
  /// are the ones the robot has to explore.
  void after_view(const OccupancyGrid& map, double t, const Eigen::Isometry3d& world_from_camera,
                  const RoiFrustum& frustum, int64_t roi_marked);
  /// One simulated second: the robot at `robot`.
  void add_second(const OccupancyGrid& map, double t, const Eigen::Vector3d& robot);

  /// Per view: t, position, yaw, roi_marked, hidden_new_cells, half_time_s
  /// (seconds from the view until half its hidden new cells were observed,
  /// -1: never), observed_fraction (at the last second) and fov_xy; plus the
  /// means over the later views with at least kMinHiddenNewCells hidden cells
  /// and the fraction of seconds spent inside the newest view's frustum.
  nlohmann::json to_json() const;

 private:
  struct View {
    double t;
    Eigen::Vector3d position;
    double yaw;
    int64_t roi_marked;
    int64_t hidden;                 // hidden new cells at the view
    std::vector<int64_t> unknown;   // those still unknown
    double half_time = -1.0;
    nlohmann::json fov;
  };
  std::vector<uint8_t> roi_before_;
  std::vector<View> views_;
  std::vector<RoiFrustum> frusta_;
  int64_t seconds_ = 0, inside_latest_ = 0;
};

}  // namespace coexplore
