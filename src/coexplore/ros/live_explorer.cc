#include "coexplore/ros/live_explorer.h"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace coexplore {
namespace {

// Stream times are compared with this slack: stamps come as whole
// nanoseconds, so t = k / rate is off by up to a nanosecond.
constexpr double kTimeSlack = 1e-6;

}  // namespace

std::vector<Eigen::Vector3f> occupied_cell_centres(const OccupancyGrid& grid) {
  std::vector<Eigen::Vector3f> out;
  for (int64_t i = 0; i < grid.num_cells(); ++i)
    if (grid.state(i) == CellState::kOccupied) out.push_back(grid.geometry().center(i).cast<float>());
  return out;
}

std::vector<Eigen::Vector3f> roi_cell_centres(const OccupancyGrid& grid) {
  std::vector<Eigen::Vector3f> out;
  for (int64_t i = 0; i < grid.num_cells(); ++i)
    if (grid.roi(i)) out.push_back(grid.geometry().center(i).cast<float>());
  return out;
}

RobotState state_from_camera_pose(double t, const Eigen::Isometry3d& pose,
                                  const std::optional<std::pair<double, Eigen::Isometry3d>>& earlier) {
  const auto heading = [](const Eigen::Isometry3d& p) {
    const Eigen::Vector3d z = p.linear().col(2);  // the optical axis
    return std::atan2(z.y(), z.x());
  };
  RobotState s = RobotState::At(pose.translation(), heading(pose));
  if (earlier && t > earlier->first) {
    const double dt = t - earlier->first;
    const Eigen::Vector3d v = (pose.translation() - earlier->second.translation()) / dt;
    s.v_x = v.dot(Eigen::Vector3d(std::cos(s.yaw), std::sin(s.yaw), 0.0));
    s.v_z = v.z();
    s.yaw_rate = std::remainder(s.yaw - heading(earlier->second), 2.0 * M_PI) / dt;
  }
  return s;
}

void LiveOptions::validate() const {
  if (!(tracking_tolerance_m >= 0 && std::isfinite(tracking_tolerance_m))) {
    throw std::invalid_argument(fmt::format("tracking_tolerance must be >= 0 m, got {}", tracking_tolerance_m));
  }
  if (!(stats_period_s >= 0 && std::isfinite(stats_period_s))) {
    throw std::invalid_argument(fmt::format("stats period must be >= 0 s, got {}", stats_period_s));
  }
  if (max_deferred_frames < 0) {
    throw std::invalid_argument(fmt::format("max_deferred_frames must be >= 0, got {}", max_deferred_frames));
  }
}

LiveExplorer::LiveExplorer(const ExplorerConfig& config, std::string_view objective, LiveOptions options)
    : explorer_(config, objective), options_((options.validate(), options)) {}

bool LiveExplorer::stamp_is_new(LiveStream stream, double t, FrameResult& r) {
  if (!std::isfinite(t)) return true;  // the engine says what is wrong with it
  std::optional<double>& last = last_taken_t_[static_cast<int>(stream)];
  if (last && !(t > *last)) {
    r.fate = FrameFate::kRejected;
    r.error = fmt::format("its stamp ({} s) is not later than the last {} frame's ({} s): stamp each image (and its "
                          "transform) with the time it was taken",
                          t, stream == LiveStream::kHuman ? "human" : "robot", *last);
    ++counters_.rejected;
    return false;
  }
  last = t;
  return true;
}

FrameResult LiveExplorer::human_view(const DepthFrame& f) {
  FrameResult r;
  if (!stamp_is_new(LiveStream::kHuman, f.t, r)) return r;
  try {
    r.report = explorer_.add_human_view(f.t, f.world_from_camera, f.depth, f.camera);
    ++counters_.human_fused;
  } catch (const std::exception& e) {
    r.fate = FrameFate::kRejected;
    r.error = e.what();
    ++counters_.rejected;
  }
  for (; !deferred_.empty() && !explorer_.roi_views().empty(); deferred_.pop_front()) fuse_robot(deferred_.front());
  return r;
}

FrameResult LiveExplorer::robot_frame(const DepthFrame& f) {
  if (std::isfinite(f.t) && (!robot_handled_t_ || f.t > *robot_handled_t_)) robot_handled_t_ = f.t;
  FrameResult r;
  if (!stamp_is_new(LiveStream::kRobot, f.t, r)) return r;
  if (!explorer_.roi_views().empty()) return fuse_robot(f);
  // The engine fuses robot frames only once an ROI exists.
  ++counters_.robot_deferred;
  deferred_.push_back(f);
  if (deferred_.size() > static_cast<size_t>(options_.max_deferred_frames)) {
    deferred_.pop_front();
    ++counters_.robot_dropped_before_view;
  }
  r.fate = FrameFate::kDeferred;
  return r;
}

FrameResult LiveExplorer::fuse_robot(const DepthFrame& f) {
  FrameResult r;
  try {
    r.report = explorer_.add_robot_frame(f.t, f.world_from_camera, f.depth, f.camera);
    ++counters_.robot_fused;
    frame_drives_plan(f);
  } catch (const std::exception& e) {
    r.fate = FrameFate::kRejected;
    r.error = e.what();
    ++counters_.rejected;
  }
  return r;
}

void LiveExplorer::frame_drives_plan(const DepthFrame& f) {
  std::optional<std::pair<double, Eigen::Isometry3d>> earlier;
  if (last_fused_) earlier.emplace(last_fused_->t, last_fused_->world_from_camera);
  last_fused_.emplace(DepthFrame{f.t, f.world_from_camera, DepthImage{}, f.camera});
  if (odometry_seen_) return;
  if (pending_ || !next_plan_t_ || f.t >= *next_plan_t_ - kTimeSlack) {
    pending_ = Pending{f.t, state_from_camera_pose(f.t, f.world_from_camera, earlier)};
  }
}

void LiveExplorer::frame_dropped(LiveStream stream, double t, DropReason reason) {
  if (reason == DropReason::kBadMessage) ++counters_.bad_messages;
  else if (stream == LiveStream::kHuman) ++counters_.human_dropped_no_pose;
  else ++counters_.robot_dropped_no_pose;
  if (stream == LiveStream::kRobot && std::isfinite(t) && (!robot_handled_t_ || t > *robot_handled_t_)) {
    robot_handled_t_ = t;
  }
}

void LiveExplorer::odometry(double t, const RobotState& measured) {
  if (!std::isfinite(t)) return;
  odometry_seen_ = true;
  if (!last_odometry_t_ || t > *last_odometry_t_) last_odometry_t_ = t;
  if (pending_ || !next_plan_t_ || t >= *next_plan_t_ - kTimeSlack) pending_ = Pending{t, measured};
}

std::string LiveExplorer::waiting_for() const {
  if (explorer_.roi_views().empty()) {
    return deferred_.empty() ? "no human view yet"
                             : fmt::format("no human view yet ({} robot frames wait for it)", deferred_.size());
  }
  if (!pending_) {
    if (!odometry_seen_ && !last_fused_) return "no robot frame or odometry yet";
    const std::optional<double> reached = odometry_seen_ ? last_odometry_t_ : robot_handled_t_;
    if (!next_plan_t_ || !reached) return "";
    return fmt::format("the next plan is due at t = {:.3f} s ({} has reached t = {:.3f} s)", *next_plan_t_,
                       odometry_seen_ ? "the odometry" : "the robot stream", *reached);
  }
  if (plan_ready()) return "";
  return robot_handled_t_ ? fmt::format("the plan at t = {:.3f} s waits for the robot frames up to t = {:.3f} s "
                                        "(the robot stream has reached t = {:.3f} s)",
                                        pending_->t, pending_->t - explorer_.config().planner.mapping_period(),
                                        *robot_handled_t_)
                          : fmt::format("the plan at t = {:.3f} s waits for a robot frame", pending_->t);
}

bool LiveExplorer::plan_ready() const {
  if (!pending_ || explorer_.roi_views().empty()) return false;
  if (!explorer_.committed()) return true;  // the first plan needs only the human's view
  const double needed = pending_->t - explorer_.config().planner.mapping_period();
  return robot_handled_t_ && *robot_handled_t_ >= needed - kTimeSlack;
}

RobotState LiveExplorer::planning_state(double t, const RobotState& measured, bool& from_odometry) const {
  from_odometry = false;
  if (explorer_.committed()) {
    const RobotState reference = explorer_.reference_state(t);
    if ((reference.position - measured.position).norm() <= options_.tracking_tolerance_m) return reference;
  }
  from_odometry = true;
  RobotState s = measured;
  s.a_x = s.a_z = s.yaw_accel = 0.0;
  return s;
}

std::optional<Plan> LiveExplorer::plan_if_due(bool force) {
  if (!pending_ || explorer_.roi_views().empty()) return std::nullopt;
  const bool ready = plan_ready();
  if (!ready && !force) return std::nullopt;
  const Pending p = *pending_;
  pending_.reset();
  bool from_odometry = false;
  const RobotState state = planning_state(p.t, p.measured, from_odometry);
  Plan plan = explorer_.plan(p.t, state);
  next_plan_t_ = p.t + explorer_.config().planner.planning_period();
  ++counters_.plans;
  if (!ready) ++counters_.plans_on_stale_map;
  if (from_odometry) ++counters_.plans_from_odometry;
  last_plan_ = {{"t", plan.t},
                {"outcome", to_string(plan.outcome())},
                {"library_index", plan.library_index},
                {"score", std::isfinite(plan.score()) ? nlohmann::json(plan.score()) : nlohmann::json(nullptr)},
                {"plan_ms", plan.planning_ms()}};
  return plan;
}

nlohmann::json LiveExplorer::counters_json() const {
  const Counters& c = counters_;
  return {{"human_fused", c.human_fused},
          {"robot_fused", c.robot_fused},
          {"rejected", c.rejected},
          {"bad_messages", c.bad_messages},
          {"robot_deferred_to_first_view", c.robot_deferred},
          {"robot_dropped_before_view", c.robot_dropped_before_view},
          {"human_dropped_no_pose", c.human_dropped_no_pose},
          {"robot_dropped_no_pose", c.robot_dropped_no_pose},
          {"plans", c.plans},
          {"plans_on_stale_map", c.plans_on_stale_map},
          {"plans_from_odometry", c.plans_from_odometry}};
}

nlohmann::json LiveExplorer::stats_json(double t) const {
  nlohmann::json j = explorer_.stats();
  j["t"] = t;
  j["live"] = counters_json();
  j["last_plan"] = last_plan_;
  return j;
}

std::optional<nlohmann::json> LiveExplorer::stats_if_due(double t) {
  // Periods are counted from t = 0, so that a late frame (t a little before
  // the last stats) never shifts them; a clock that went back by more than a
  // period (a restarted simulation) starts them again.
  const double period = options_.stats_period_s;
  const auto bin = [&](double x) { return period > 0 ? std::floor(x / period + kTimeSlack) : x; };
  if (last_stats_t_ && bin(t) <= bin(*last_stats_t_) && t >= *last_stats_t_ - period) return std::nullopt;
  last_stats_t_ = t;
  return stats_json(t);
}

void LiveExplorer::save(const std::filesystem::path& dir) const {
  explorer_.save(dir, {{"live", counters_json()}, {"last_plan", last_plan_}});
}

void LiveExplorer::reset() {
  explorer_.reset();
  counters_ = {};
  robot_handled_t_.reset();
  next_plan_t_.reset();
  last_stats_t_.reset();
  pending_.reset();
  odometry_seen_ = false;
  last_odometry_t_.reset();
  last_fused_.reset();
  deferred_.clear();
  last_taken_t_[0].reset();
  last_taken_t_[1].reset();
  last_plan_ = nullptr;
}

}  // namespace coexplore
