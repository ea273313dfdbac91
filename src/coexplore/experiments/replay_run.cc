// The replay driver: the frames of a ReplayInput, plans and time-series rows
// merged in time order and handed to the engine (replay.h).
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <stdexcept>

#include "coexplore/experiments/replay.h"
#include "coexplore/objective/params.h"
#include "coexplore/sensor/frames.h"

namespace coexplore {
namespace {

// The order of events at one stamp.
enum Kind { kHumanView = 0, kDeferredFrame = 1, kPlan = 2, kRow = 3, kRobotFrame = 4 };

// Plan or row times: t0 + n / rate up to `end`, generated as the replay goes,
// the times in a gap of the robot's pose stream skipped (counted, not
// visited); or a recording's own stamps within [t0, end].
class Ticks {
 public:
  Ticks(double t0, double rate, double end, const PoseStream& poses, double max_gap)
      : t0_(t0), rate_(rate), end_(end), poses_(&poses), gap_(max_gap) {
    skip_gap();
  }
  Ticks(const std::vector<double>& stamps, double t0, double end)
      : end_(end), stamps_(&stamps), n_(std::lower_bound(stamps.begin(), stamps.end(), t0) - stamps.begin()) {}

  bool done() const { return !(t() <= end_); }
  double t() const { return tick(n_); }
  void next() {
    ++n_;
    skip_gap();
  }
  int64_t skipped() const { return skipped_; }

 private:
  double tick(int64_t n) const {
    if (stamps_) return n < static_cast<int64_t>(stamps_->size()) ? (*stamps_)[n] : INFINITY;
    return t0_ + static_cast<double>(n) / rate_;
  }
  // The first n > n_ whose tick is at least x (x beyond n_'s tick).
  int64_t first_from(double x) const {
    int64_t m = std::max<int64_t>(n_ + 1, static_cast<int64_t>(std::ceil((x - t0_) * rate_)));
    while (m > n_ + 1 && tick(m - 1) >= x) --m;
    while (tick(m) < x) ++m;
    return m;
  }
  void skip_gap() {
    if (stamps_) return;
    while (!done() && poses_->miss(t(), gap_) == PoseMiss::kGap) {
      // A gap has a sample after it: jump to the first tick within reach of it.
      const std::vector<StampedPose>& s = poses_->samples();
      const double now = t();
      const auto after = std::upper_bound(s.begin(), s.end(), now, [](double v, const StampedPose& p) { return v < p.t; });
      const int64_t m = first_from(after->t - gap_);
      skipped_ += std::min(m, done_at()) - n_;
      n_ = m;
    }
  }
  // The first n whose tick lies beyond `end`.
  int64_t done_at() const {
    int64_t m = first_from(end_);
    while (tick(m) <= end_) ++m;
    return m;
  }

  double t0_ = 0.0, rate_ = 1.0, end_ = 0.0;
  const PoseStream* poses_ = nullptr;
  double gap_ = 0.0;
  const std::vector<double>* stamps_ = nullptr;
  int64_t n_ = 0, skipped_ = 0;
};

// Plans and rows a recording may ask for per line it holds; beyond that (and
// a floor for short recordings) its stamps are not in seconds.
constexpr double kTicksPerLine = 100.0, kTicksFloor = 100000.0;

class ReplayRun {
 public:
  ReplayRun(const ReplayConfig& config, const ReplayInput& in);
  ReplayResult run(const ReplayProgress& progress);

 private:
  std::vector<ReplayFrame> in_grid(const ReplayStream& s, int64_t& off_grid) const;
  void check_span() const;
  Ticks plan_ticks() const;
  Ticks row_ticks() const;
  size_t count_events() const;
  void fuse(const ReplayStream& s, const ReplayFrame& f, bool is_human);
  void plan(double t);
  void row(double t);
  std::optional<ReplayState> state_at(double t);
  nlohmann::json frame_counts(const ReplayStream& s, int64_t fused, int64_t off_grid) const;
  nlohmann::json counts(const Ticks& plans, const Ticks& rows) const;

  const ReplayConfig& config_;
  const ReplayInput& in_;
  ExplorerConfig engine_;
  int64_t human_off_grid_ = 0, robot_off_grid_ = 0;
  std::vector<ReplayFrame> human_, robot_;
  double first_view_ = 0, t0_ = 0, t_end_ = 0;
  ReplayResult out_;
  RobotState last_;  // the newest row's or plan's state: a row keeps it past the poses' end
  double last_plan_t_ = -INFINITY, last_plan_ms_ = 0.0;
  int64_t before_view_ = 0, human_fused_ = 0, robot_fused_ = 0;
  std::map<StateSource, int64_t> sources_;
  int64_t no_pose_ = 0, invalid_ = 0;
  std::map<std::string, int64_t> outcomes_;
  std::string first_invalid_;
};

ExplorerConfig engine_for(const ReplayConfig& config, const ReplayInput& in) {
  check_objective_name(config.objective);
  ExplorerConfig engine = config.engine;
  if (config.objective_camera_from_sequence && in.robot_camera) engine.map.robot.camera = *in.robot_camera;
  return engine;
}

ReplayRun::ReplayRun(const ReplayConfig& config, const ReplayInput& in)
    : config_(config), in_(in), engine_(engine_for(config, in)) {
  human_ = in_grid(in.human, human_off_grid_);
  robot_ = in_grid(in.robot, robot_off_grid_);
  first_view_ = human_.front().pose.t;
  t_end_ = robot_.back().pose.t;
  if (first_view_ > t_end_) {
    throw std::runtime_error(fmt::format("{}: the first human view (t = {}) comes after the robot's last frame "
                                         "(t = {}, {}): nothing to plan; are both on the same clock?",
                                         in.human.source, first_view_, t_end_, in.robot.source));
  }
  const StampedPose& first = robot_.front().pose;
  t0_ = std::max(first.t, first_view_);  // both streams have begun
  last_ = RobotState::At(first.position, camera_yaw(first.isometry()));
  for (const ReplayFrame& f : robot_) before_view_ += f.pose.t < first_view_;
  check_span();
}

// A stream's frames whose camera lies in the grid (the others counted): a
// recording may wander beyond the map the config sets.
std::vector<ReplayFrame> ReplayRun::in_grid(const ReplayStream& s, int64_t& off_grid) const {
  const GridGeometry grid = engine_.map.grid.geometry();
  std::vector<ReplayFrame> out;
  for (const ReplayFrame& f : s.frames) {
    if (grid.contains(f.pose.position)) out.push_back(f);
    else ++off_grid;
  }
  if (out.empty()) {
    nlohmann::json skipped = s.skipped;
    skipped["skipped_outside_grid"] = off_grid;
    throw std::runtime_error(fmt::format("{}: none of its {} frames has a pose inside the grid (max_pose_gap {} s; "
                                         "skipped: {})",
                                         s.source, s.total, config_.max_pose_gap, skipped_summary(skipped)));
  }
  return out;
}

// Refuses a span that needs far more plans and rows than the recording has
// lines: stamps in nanoseconds or microseconds, not seconds.
void ReplayRun::check_span() const {
  const double span = t_end_ - t0_;
  const double plans = in_.plan_stamps ? static_cast<double>(in_.plan_stamps->size())
                                       : std::floor(span * engine_.planner.planning_rate_hz) + 1.0;
  const double ticks = plans + std::floor(span + engine_.planner.mapping_period()) + 1.0;
  const double lines = static_cast<double>(in_.human.total + in_.robot.total) +
                       static_cast<double>(in_.robot_poses.size() + in_.robot_states.size());
  if (ticks > kTicksPerLine * lines + kTicksFloor) {
    throw std::runtime_error(fmt::format(
        "{}: the robot's frames span {:.6g} s (t = {} to {}) for {} frames and {} poses: {:.3g} plan and row "
        "times, more than {} per line the recording holds; are the stamps in seconds?",
        in_.robot.source, span, t0_, t_end_, in_.robot.total, in_.robot_poses.size(), ticks, kTicksPerLine));
  }
}

// Plans at the recording's own stamps when it lists them, else at the
// planning rate from t0 until the robot's last frame; rows every second from
// t0 until one mapping period past it.
Ticks ReplayRun::plan_ticks() const {
  if (in_.plan_stamps) return Ticks(*in_.plan_stamps, t0_, t_end_);
  return Ticks(t0_, engine_.planner.planning_rate_hz, t_end_, in_.robot_poses, config_.max_pose_gap);
}

Ticks ReplayRun::row_ticks() const {
  return Ticks(t0_, 1.0, t_end_ + engine_.planner.mapping_period() + 1e-6, in_.robot_poses, config_.max_pose_gap);
}

size_t ReplayRun::count_events() const {
  size_t n = human_.size() + robot_.size();
  for (Ticks t : {plan_ticks(), row_ticks()})
    for (; !t.done(); t.next()) ++n;
  return n;
}

void ReplayRun::fuse(const ReplayStream& s, const ReplayFrame& f, bool is_human) {
  const ReplayImage image = s.read(f);
  try {
    if (is_human) {
      out_.explorer->add_human_view(f.pose.t, f.pose.isometry(), image.depth, image.camera);
    } else {
      out_.explorer->add_robot_frame(f.pose.t, f.pose.isometry(), image.depth, image.camera);
    }
  } catch (const std::exception& err) {
    throw std::runtime_error(fmt::format("{}:{}: {}", s.source, f.line, err.what()));
  }
}

std::optional<ReplayState> ReplayRun::state_at(double t) {
  std::optional<ReplayState> s = recorded_robot_state(in_.robot_poses, in_.robot_states, t, config_.max_pose_gap);
  if (s) last_ = s->state;
  return s;
}

void ReplayRun::plan(double t) {
  const std::optional<ReplayState> state = state_at(t);
  if (!state) {
    ++no_pose_;  // a listed plan stamp where the robot has no pose
    return;
  }
  ++sources_[state->source];
  const RobotState* s = &state->state;
  PlanRow row{t, s->position.x(), s->position.y(), s->position.z(), s->yaw, -1, "", NAN, 0.0};
  try {
    const Plan p = out_.explorer->plan(t, *s);
    row.chosen = p.library_index;
    row.outcome = to_string(p.outcome());
    row.score = p.score();
    row.plan_ms = last_plan_ms_ = p.planning_ms();
    last_plan_t_ = t;
  } catch (const std::invalid_argument& err) {
    // A recorded pose the planner cannot start from (in a cell the map holds
    // occupied, outside the map): listed, not planned.
    row.outcome = "invalid_state";
    if (invalid_++ == 0) first_invalid_ = err.what();
  }
  ++outcomes_[row.outcome];
  out_.plans.push_back(row);
}

void ReplayRun::row(double t) {
  state_at(t);
  const OccupancyGrid& map = out_.explorer->map();
  out_.series.push_back({t, map.roi_entropy_bits(), map.map_entropy_bits(), last_.position.x(), last_.position.y(),
                         last_.position.z(), last_.yaw, t == last_plan_t_ ? last_plan_ms_ : 0.0});
}

ReplayResult ReplayRun::run(const ReplayProgress& progress) {
  out_.explorer = std::make_unique<Explorer>(engine_, config_.objective);
  Ticks plans = plan_ticks(), rows = row_ticks();
  const size_t total = progress ? count_events() : 0;
  size_t h = 0, r = 0, done = 0;
  for (;;) {
    // The earliest next event of the four streams, by (time, kind).
    double t = INFINITY;
    int kind = -1;
    auto offer = [&](bool has, double at, Kind k) {
      if (has && (kind < 0 || at < t || (at == t && k < kind))) t = at, kind = k;
    };
    if (h < human_.size()) offer(true, human_[h].pose.t, kHumanView);
    if (r < robot_.size()) {
      const double at = robot_[r].pose.t;
      offer(true, std::max(at, first_view_), at < first_view_ ? kDeferredFrame : kRobotFrame);
    }
    offer(!plans.done(), plans.t(), kPlan);
    offer(!rows.done(), rows.t(), kRow);
    if (kind < 0) break;
    if (kind == kHumanView) {
      fuse(in_.human, human_[h++], true);
      ++human_fused_;
    } else if (kind == kDeferredFrame || kind == kRobotFrame) {
      fuse(in_.robot, robot_[r++], false);
      ++robot_fused_;
    } else if (kind == kPlan) {
      plan(t);
      plans.next();
    } else {
      row(t);
      rows.next();
    }
    if (progress) progress(++done, total, t);
  }
  out_.counts = counts(plans, rows);
  return std::move(out_);
}

nlohmann::json ReplayRun::frame_counts(const ReplayStream& s, int64_t fused, int64_t off_grid) const {
  nlohmann::json c = {{"frames", s.total}, {"fused", fused}, {"skipped_outside_grid", off_grid}};
  c.update(s.skipped);
  return c;
}

nlohmann::json ReplayRun::counts(const Ticks& plans, const Ticks& rows) const {
  auto from = [&](StateSource s) { return sources_.count(s) ? sources_.at(s) : int64_t{0}; };
  const int64_t poses = from(StateSource::kPoses) + from(StateSource::kPosesOneSided) + from(StateSource::kPosesAtRest);
  nlohmann::json c = {{"objective", config_.objective},
                      {"max_pose_gap", config_.max_pose_gap},
                      {"t_start", t0_},
                      {"t_end", t_end_},
                      {"human", frame_counts(in_.human, human_fused_, human_off_grid_)},
                      {"robot", frame_counts(in_.robot, robot_fused_, robot_off_grid_)},
                      {"plans",
                       {{"rows", out_.plans.size()},
                        {"at_recorded_stamps", in_.plan_stamps.has_value()},
                        {"from_recorded_state", from(StateSource::kStateFile)},
                        {"from_poses", poses},
                        {"velocity_one_sided", from(StateSource::kPosesOneSided)},
                        {"velocity_at_rest", from(StateSource::kPosesAtRest)},
                        {"skipped_no_pose", no_pose_ + plans.skipped()},
                        {"invalid_state", invalid_},
                        {"first_invalid_state", first_invalid_},
                        {"outcomes", outcomes_}}},
                      {"series", {{"rows", out_.series.size()}, {"skipped_no_pose", rows.skipped()}}}};
  c["robot"]["deferred_to_first_view"] = before_view_;
  return c;
}

}  // namespace

ReplayResult run_replay(const ReplayConfig& config, const ReplayInput& input, const ReplayProgress& progress) {
  return ReplayRun(config, input).run(progress);
}

}  // namespace coexplore
