#include "coexplore/engine/explorer.h"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "coexplore/io/map_writers.h"
#include "coexplore/base/atomic_file.h"

namespace coexplore {
namespace {

bool finite_pose(const Eigen::Isometry3d& pose) { return pose.matrix().allFinite(); }

// A rotation block within float rounding of orthonormal with determinant +1.
bool rigid(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d r = pose.linear();
  return (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         std::fabs(r.determinant() - 1.0) < 1e-6;
}

ScanOptions scan_options_for(const SensorConfig& sensor, double d_max, bool update_distance) {
  ScanOptions o = sensor.scan_options(d_max);
  o.update_distance = o.update_distance && update_distance;
  return o;
}

nlohmann::json totals_json(int64_t frames, int64_t points, int64_t rays, int64_t hits, int64_t no_return) {
  return {{"frames", frames}, {"points", points}, {"rays", rays}, {"hits", hits}, {"no_return", no_return}};
}

}  // namespace

Explorer::Explorer(const ExplorerConfig& config, std::string_view objective)
    : config_((config.validate(), config)),
      geometry_(config.map.grid.geometry()),
      map_(std::make_unique<OccupancyGrid>(geometry_, config.map.robot.model)),
      integrator_(geometry_),
      objective_(make_objective(objective, config.objective, config.map.robot.camera, geometry_)),
      planner_(geometry_, config.planner) {
  // Eq. 1 only for an objective that reads the distance (or when asked).
  const bool distance = config_.always_update_distance || objective_->reads_distance();
  const double d_max = config_.map.robot.camera.max_range();
  human_scan_ = scan_options_for(config_.map.human, d_max, distance);
  robot_scan_ = scan_options_for(config_.map.robot, d_max, distance);
}

Explorer::~Explorer() = default;

void Explorer::check_time(double t, const char* call) const {
  if (!std::isfinite(t)) throw std::invalid_argument(fmt::format("{}: time stamp is not finite ({})", call, t));
  if (last_t_ && t < *last_t_) {
    throw std::invalid_argument(
        fmt::format("{}: time stamp {} s is older than the last input ({} s)", call, t, *last_t_));
  }
}

void Explorer::check_pose(const Eigen::Isometry3d& pose, const char* call) const {
  if (!finite_pose(pose)) throw std::invalid_argument(fmt::format("{}: the pose is not finite", call));
  if (!rigid(pose)) throw std::invalid_argument(fmt::format("{}: the pose's rotation is not a rotation", call));
  const Eigen::Vector3d p = pose.translation();
  if (!geometry_.contains(p)) {
    throw std::invalid_argument(fmt::format("{}: the camera at ({}, {}, {}) lies outside the map [{}, {}, {}] - [{}, {}, {}]",
                                            call, p.x(), p.y(), p.z(), geometry_.min().x(), geometry_.min().y(),
                                            geometry_.min().z(), geometry_.max().x(), geometry_.max().y(),
                                            geometry_.max().z()));
  }
}

std::span<const Eigen::Vector3f> Explorer::to_world(const Eigen::Isometry3d& pose,
                                                    std::span<const Eigen::Vector3f> points, PointFrame frame,
                                                    const char* call) {
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw std::invalid_argument(fmt::format("{}: point {} of {} is not finite", call, i, points.size()));
    }
  }
  if (frame == PointFrame::kWorld) return points;
  const Eigen::Isometry3f f = pose.cast<float>();
  world_.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) world_[i] = f * points[i];
  return world_;
}

FrameReport Explorer::fuse(double t, const Eigen::Isometry3d& pose, std::span<const Eigen::Vector3f> world,
                           const ScanOptions& options, SensorTotals& totals) {
  FrameReport r;
  r.points = static_cast<int64_t>(world.size());
  r.scan = integrator_.integrate(*map_, pose.translation(), world, options);
  last_t_ = t;
  ++totals.frames;
  totals.points += r.points;
  totals.rays += r.scan.rays;
  totals.hits += r.scan.hits;
  totals.no_return += r.scan.no_return;
  return r;
}

FrameReport Explorer::human_view(double t, const Eigen::Isometry3d& pose, const DepthCamera& camera,
                                 std::span<const Eigen::Vector3f> world) {
  // Built before anything changes, so that a bad view leaves the map as it was.
  RoiFrustum frustum(camera, pose, camera.max_range(), config_.map.human.fov_fraction, geometry_.is_planar());
  const int64_t marked = mark_roi(*map_, frustum);
  roi_views_.push_back(std::move(frustum));
  FrameReport r = fuse(t, pose, world, human_scan_, human_totals_);
  r.roi_marked = marked;
  return r;
}

FrameReport Explorer::add_human_view(double t, const Eigen::Isometry3d& pose, std::span<const Eigen::Vector3f> points,
                                     PointFrame frame) {
  constexpr const char* kCall = "add_human_view";
  check_time(t, kCall);
  check_pose(pose, kCall);
  return human_view(t, pose, config_.map.human.camera, to_world(pose, points, frame, kCall));
}

FrameReport Explorer::add_human_view(double t, const Eigen::Isometry3d& pose, const DepthImage& depth,
                                     const DepthCamera& camera) {
  constexpr const char* kCall = "add_human_view";
  check_time(t, kCall);
  check_pose(pose, kCall);
  world_ = camera.depth_to_points(depth, pose, config_.map.human.no_return);
  return human_view(t, pose, camera, world_);
}

FrameReport Explorer::add_robot_frame(double t, const Eigen::Isometry3d& pose, std::span<const Eigen::Vector3f> points,
                                      PointFrame frame) {
  constexpr const char* kCall = "add_robot_frame";
  if (roi_views_.empty()) throw std::logic_error("add_robot_frame: no human view yet (add_human_view first)");
  check_time(t, kCall);
  check_pose(pose, kCall);
  return fuse(t, pose, to_world(pose, points, frame, kCall), robot_scan_, robot_totals_);
}

FrameReport Explorer::add_robot_frame(double t, const Eigen::Isometry3d& pose, const DepthImage& depth,
                                      const DepthCamera& camera) {
  constexpr const char* kCall = "add_robot_frame";
  if (roi_views_.empty()) throw std::logic_error("add_robot_frame: no human view yet (add_human_view first)");
  check_time(t, kCall);
  check_pose(pose, kCall);
  world_ = camera.depth_to_points(depth, pose, config_.map.robot.no_return);
  return fuse(t, pose, world_, robot_scan_, robot_totals_);
}

Plan Explorer::plan(double t, const RobotState& state) {
  if (roi_views_.empty()) throw std::logic_error("plan: no human view yet (add_human_view first)");
  check_time(t, "plan");
  Plan p;
  p.t = t;
  p.result = planner_.plan(*map_, state, *objective_);  // validates the state
  if (p.result.chosen < p.result.num_forward) p.library_index = p.result.chosen;
  const MotionPrimitive& chosen = p.result.chosen_primitive();
  const double dt = config_.planner.mapping_period();
  const int64_t samples = static_cast<int64_t>(std::floor(chosen.duration() / dt + 1e-9));
  p.trajectory.reserve(static_cast<size_t>(samples) + 1);
  for (int64_t k = 0; k <= samples; ++k) {
    const double offset = static_cast<double>(k) * dt;
    const RobotState s = chosen.state_at(offset);
    p.trajectory.push_back({t + offset, s.position, s.yaw, s.world_velocity()});
  }
  committed_ = std::make_unique<MotionPrimitive>(chosen);
  committed_t_ = t;
  last_t_ = t;
  ++plans_;
  return p;
}

RobotState Explorer::reference_state(double t) const {
  if (!committed_) throw std::logic_error("reference_state: no plan yet");
  return committed_->state_at(t - committed_t_);
}

bool Explorer::roi_contains(const Eigen::Vector3d& p) const {
  for (const RoiFrustum& f : roi_views_)
    if (f.contains(p)) return true;
  return false;
}

nlohmann::json Explorer::stats() const {
  nlohmann::json j = map_stats_json(*map_);
  j["objective"] = std::string(objective_->name());
  j["human_views"] = totals_json(human_totals_.frames, human_totals_.points, human_totals_.rays, human_totals_.hits,
                                 human_totals_.no_return);
  j["robot_frames"] = totals_json(robot_totals_.frames, robot_totals_.points, robot_totals_.rays, robot_totals_.hits,
                                  robot_totals_.no_return);
  j["plans"] = plans_;
  return j;
}

void Explorer::save(const std::filesystem::path& dir, const nlohmann::json& extra) const {
  nlohmann::json s = stats();
  for (auto it = extra.begin(); it != extra.end(); ++it) s[it.key()] = it.value();
  write_map_outputs(*map_, s, dir);
}

void Explorer::reset() {
  map_ = std::make_unique<OccupancyGrid>(geometry_, config_.map.robot.model);
  integrator_ = ScanIntegrator(geometry_);
  roi_views_.clear();
  committed_.reset();
  committed_t_ = 0.0;
  last_t_.reset();
  human_totals_ = {};
  robot_totals_ = {};
  plans_ = 0;
}

}  // namespace coexplore
