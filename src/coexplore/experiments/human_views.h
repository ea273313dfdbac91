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

/// The hidden new ROI of each view: its new ROI cells still unknown after its
/// own scan. Cells a later view's scan observes are the human's doing and
/// leave the count; the rest are the robot's to explore.
class HumanViewTracker {
 public:
  /// Call just before the view at t is added: takes the robot's progress
  /// until then and remembers which cells are ROI already.
  void before_view(const OccupancyGrid& map, double t);
  /// Call just after it, with its pose, frustum and newly marked cell count.
  void after_view(const OccupancyGrid& map, double t, const Eigen::Isometry3d& world_from_camera,
                  const RoiFrustum& frustum, int64_t roi_marked);
  /// One simulated second: the robot at `robot`.
  void add_second(const OccupancyGrid& map, double t, const Eigen::Vector3d& robot);

  /// Per view: t, position, yaw, roi_marked, hidden_new_cells,
  /// seen_by_later_views, half_time_s (seconds from the view until the robot
  /// had observed half of its hidden cells that later views did not; -1:
  /// never), robot_observed_fraction (of those, at the last second) and
  /// fov_xy; the count of later views with at least kMinHiddenNewCells such
  /// cells (new_roi_views), how many of them were halved (new_roi_halved) and
  /// their mean half time; the fraction of seconds the robot spent inside
  /// the newest view's frustum; the fraction of the cells the robot observed
  /// first that lay inside the newest view's frustum at the time (does it
  /// look where the human looks?); and the entropy (bits) of the first view's
  /// ROI cells at the last second (the single view's ROI entropy).
  nlohmann::json to_json() const;

 private:
  struct View {
    double t;
    Eigen::Vector3d position;
    double yaw;
    int64_t roi_marked;
    int64_t hidden;               // hidden new cells at the view
    int64_t seen_by_human;        // of those, observed by a later view's scan
    std::vector<int64_t> unknown;  // those still unknown
    double half_time;
    nlohmann::json fov;
  };
  // Prunes the observed cells and notes the half times reached by t.
  void update(const OccupancyGrid& map, double t);
  // Counts the cells observed since the last call (the robot's).
  void count_robot_observations(const OccupancyGrid& map);

  std::vector<uint8_t> roi_before_;
  std::vector<View> views_;
  std::vector<RoiFrustum> frusta_;
  int64_t seconds_ = 0, inside_latest_ = 0;
  std::vector<uint8_t> observed_, latest_;  // cells observed so far; inside the newest frustum
  int64_t robot_new_ = 0, robot_new_in_latest_ = 0;
  std::vector<int64_t> first_roi_;
  double first_roi_entropy_ = 0.0;
};

}  // namespace coexplore
