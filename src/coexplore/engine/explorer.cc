#include "coexplore/engine/explorer.h"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "coexplore/io/map_writers.h"
#include "coexplore/base/atomic_file.h"

namespace coexplore {
namespace {

bool finite_pose(const Eigen::Isometry3d& pose) { return pose.matrix().allFinite(); }

// How far a rotation block may be from orthonormal: recorded poses carry
// quaternions to 4 decimals (|q| off by 1e-4, R^T R off by 2e-4), far from a
// shear or a scale that would distort the scan.
constexpr double kRigidTolerance = 1e-3;

double rigidity_error(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d r = pose.linear();
  return std::max((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
                  std::fabs(r.determinant() - 1.0));
}

const char* stream_name(int stream) {
  static const char* const kNames[] = {"human view", "robot frame", "plan"};
  return kNames[stream];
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

void Explorer::check_time(double t, Stream stream, const char* call) const {
  if (!std::isfinite(t)) throw std::invalid_argument(fmt::format("{}: time stamp is not finite ({})", call, t));
  const std::optional<double>& last = last_t_[stream];
  if (last && t < *last) {
    throw std::invalid_argument(fmt::format("{}: time stamp {} s is older than the last {} ({} s)", call, t,
                                            stream_name(stream), *last));
  }
}

void Explorer::check_camera(const DepthCamera& camera, const SensorConfig& sensor, const char* call) const {
  // Zero pixels become points just beyond the camera's range; the integrator
  // must read them as no-returns, so the ranges must be the same.
  if (camera.max_range() != sensor.camera.max_range()) {
    throw std::invalid_argument(fmt::format("{}: the depth camera's max range ({} m) differs from the configured "
                                            "sensor's ({} m)",
                                            call, camera.max_range(), sensor.camera.max_range()));
  }
}

void check_rigid_pose(const Eigen::Isometry3d& pose, const char* call) {
  if (!finite_pose(pose)) throw std::invalid_argument(fmt::format("{}: the pose is not finite", call));
  const double err = rigidity_error(pose);
  if (!(err <= kRigidTolerance)) {
    throw std::invalid_argument(fmt::format(
        "{}: the pose's rotation is not a rotation (off by {:.2g}; normalise the quaternion)", call, err));
  }
}

void Explorer::check_pose(const Eigen::Isometry3d& pose, const char* call) const {
  check_rigid_pose(pose, call);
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
  for (size_t i = 0; i < points.size() && !config_.skip_nonfinite_points; ++i) {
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

FrameReport Explorer::fuse(const Eigen::Isometry3d& pose, std::span<const Eigen::Vector3f> world,
                           const ScanOptions& options, SensorTotals& totals) {
  FrameReport r;
  r.scan = integrator_.integrate(*map_, pose.translation(), world, options);
  r.points = static_cast<int64_t>(world.size()) - r.scan.skipped_nonfinite;
  skipped_nonfinite_ += r.scan.skipped_nonfinite;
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
  RoiFrustum frustum(camera, pose, camera.max_range(), config_.map.human.fov_fraction_per_side(),
                     geometry_.is_planar());
  roi_views_.reserve(roi_views_.size() + 1);
  const int64_t marked = mark_roi(*map_, frustum);
  roi_views_.push_back(std::move(frustum));
  FrameReport r = fuse(pose, world, human_scan_, human_totals_);
  r.roi_marked = marked;
  last_t_[kHuman] = t;
  return r;
}

FrameReport Explorer::add_human_view(double t, const Eigen::Isometry3d& pose, std::span<const Eigen::Vector3f> points,
                                     PointFrame frame) {
  constexpr const char* kCall = "add_human_view";
  check_time(t, kHuman, kCall);
  check_pose(pose, kCall);
  return human_view(t, pose, config_.map.human.camera, to_world(pose, points, frame, kCall));
}

FrameReport Explorer::add_human_view(double t, const Eigen::Isometry3d& pose, const DepthImage& depth,
                                     const DepthCamera& camera) {
  constexpr const char* kCall = "add_human_view";
  check_time(t, kHuman, kCall);
  check_pose(pose, kCall);
  check_camera(camera, config_.map.human, kCall);
  world_ = camera.depth_to_points(depth, pose, config_.map.human.no_return);
  return human_view(t, pose, camera, world_);
}

FrameReport Explorer::add_robot_frame(double t, const Eigen::Isometry3d& pose, std::span<const Eigen::Vector3f> points,
                                      PointFrame frame) {
  constexpr const char* kCall = "add_robot_frame";
  if (roi_views_.empty()) throw std::logic_error("add_robot_frame: no human view yet (add_human_view first)");
  check_time(t, kRobot, kCall);
  check_pose(pose, kCall);
  FrameReport r = fuse(pose, to_world(pose, points, frame, kCall), robot_scan_, robot_totals_);
  last_t_[kRobot] = t;
  return r;
}

FrameReport Explorer::add_robot_frame(double t, const Eigen::Isometry3d& pose, const DepthImage& depth,
                                      const DepthCamera& camera) {
  constexpr const char* kCall = "add_robot_frame";
  if (roi_views_.empty()) throw std::logic_error("add_robot_frame: no human view yet (add_human_view first)");
  check_time(t, kRobot, kCall);
  check_pose(pose, kCall);
  check_camera(camera, config_.map.robot, kCall);
  world_ = camera.depth_to_points(depth, pose, config_.map.robot.no_return);
  FrameReport r = fuse(pose, world_, robot_scan_, robot_totals_);
  last_t_[kRobot] = t;
  return r;
}

Plan Explorer::plan(double t, const RobotState& state) {
  if (roi_views_.empty()) throw std::logic_error("plan: no human view yet (add_human_view first)");
  check_time(t, kPlan, "plan");
  Plan p;
  p.t = t;
  p.result = planner_.plan(*map_, state, *objective_);  // validates the state
  if (p.result.chosen < p.result.num_forward) p.library_index = p.result.chosen;
  const MotionPrimitive& chosen = p.result.chosen_primitive();
  const double dt = config_.planner.mapping_period();
  const double T = chosen.duration();
  const int64_t samples = static_cast<int64_t>(std::floor(T / dt + 1e-9));
  auto sample = [&](double offset) {
    const RobotState s = chosen.state_at(offset);
    p.trajectory.push_back({t + offset, s.position, s.yaw, s.world_velocity()});
  };
  p.trajectory.reserve(static_cast<size_t>(samples) + 2);
  for (int64_t k = 0; k <= samples; ++k) sample(static_cast<double>(k) * dt);
  if (T - static_cast<double>(samples) * dt > 1e-9) sample(T);  // the end, when T is not a whole number of periods
  committed_ = std::make_unique<MotionPrimitive>(chosen);
  committed_t_ = t;
  last_t_[kPlan] = t;
  ++plans_;
  return p;
}

RobotState Explorer::reference_state(double t) const {
  // NaN would fall through to the hover below and read as a valid state.
  if (!std::isfinite(t)) throw std::invalid_argument(fmt::format("reference_state: time stamp is not finite ({})", t));
  if (!committed_) throw std::logic_error("reference_state: no plan yet");
  const double offset = t - committed_t_;
  if (offset <= committed_->duration()) return committed_->state_at(offset);
  // Past the checked motion: hold its end pose at rest (a hover), never its
  // commanded velocities into space nobody checked.
  const RobotState& end = committed_->end_state();
  return RobotState::At(end.position, end.yaw);
}

std::optional<double> Explorer::last_time() const {
  std::optional<double> newest;
  for (const auto& t : last_t_)
    if (t && (!newest || *t > *newest)) newest = t;
  return newest;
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
  j["observations"] = human_totals_.frames + robot_totals_.frames;
  j["skipped_nonfinite"] = skipped_nonfinite_;
  j["plans"] = plans_;
  return j;
}

void Explorer::save(const std::filesystem::path& dir, const nlohmann::json& extra) const {
  nlohmann::json s = stats();
  for (auto it = extra.begin(); it != extra.end(); ++it) s[it.key()] = it.value();
  write_map_outputs(*map_, s, dir);
}

void Explorer::reset() {
  // Everything that can throw first, so that a failed reset changes nothing.
  auto map = std::make_unique<OccupancyGrid>(geometry_, config_.map.robot.model);
  ScanIntegrator integrator(geometry_);
  map_ = std::move(map);
  integrator_ = std::move(integrator);
  roi_views_.clear();
  committed_.reset();
  committed_t_ = 0.0;
  for (auto& t : last_t_) t.reset();
  human_totals_ = {};
  robot_totals_ = {};
  plans_ = 0;
  skipped_nonfinite_ = 0;
}

}  // namespace coexplore
