#include "coexplore/ros/bag_replay.h"

#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "coexplore/base/parse_util.h"

namespace coexplore::ros1 {
namespace {

// One stream of the bag as a replay stream, frames in stamp order.
ReplayStream bag_stream(const std::shared_ptr<const BagFrames>& bag, LiveStream which, const std::string& topic) {
  const BagReport::Stream& n = which == LiveStream::kHuman ? bag->report().human_stream : bag->report().robot_stream;
  ReplayStream out;
  out.source = fmt::format("{}:{}", bag->path().string(), rooted_topic(topic));
  out.total = n.frames + n.dropped_no_pose + n.unmatched + n.bad;
  out.skipped = {{"skipped_no_transform", n.dropped_no_pose}, {"skipped_unpaired", n.unmatched},
                 {"skipped_bad_message", n.bad}};
  const std::vector<BagFrames::Entry>& all = bag->frames();
  for (size_t i = 0; i < all.size(); ++i) {
    const BagFrames::Entry& e = all[i];
    if (e.stream == which) out.frames.push_back({StampedPose{e.t, e.position, e.orientation}, e.number, i});
  }
  std::stable_sort(out.frames.begin(), out.frames.end(),
                   [](const ReplayFrame& a, const ReplayFrame& b) { return a.pose.t < b.pose.t; });
  out.read = [bag](const ReplayFrame& f) {
    DepthFrame frame = bag->load(f.key);
    return ReplayImage{std::move(frame.depth), frame.camera};
  };
  return out;
}

}  // namespace

ReplayInput bag_replay_input(const std::filesystem::path& path, const BagTopics& topics, const ReplayConfig& config) {
  const auto bag = std::make_shared<const BagFrames>(path, topics, config.engine.map);
  const auto listed = bag->topics();
  for (const std::string& t : {rooted_topic(topics.human), rooted_topic(topics.robot)}) {
    const bool held = std::any_of(listed.begin(), listed.end(), [&](const auto& p) { return p.first == t; });
    if (held) continue;
    // The bag's own names, escaped and at most 20 of them: one line whatever it holds.
    constexpr size_t kListed = 20;
    std::string names;
    for (size_t i = 0; i < std::min(listed.size(), kListed); ++i) {
      names += fmt::format("{}{} ({})", i ? ", " : "", io_detail::printable(listed[i].first, 200),
                           io_detail::printable(listed[i].second, 200));
    }
    if (listed.size() > kListed) names += fmt::format(" and {} more", listed.size() - kListed);
    throw std::runtime_error(fmt::format("{}: no messages on {} (the bag holds: {})", path.string(), t,
                                         names.empty() ? "nothing" : names));
  }
  ReplayInput in;
  in.human = bag_stream(bag, LiveStream::kHuman, topics.human);
  in.robot = bag_stream(bag, LiveStream::kRobot, topics.robot);
  for (const ReplayStream* s : {&in.human, &in.robot}) {
    if (s->frames.empty() && s->total > 0 && s->skipped["skipped_no_transform"].get<int64_t>() == s->total) {
      throw std::runtime_error(fmt::format("{}: none of its {} frames has a transform from '{}' to its frame in the "
                                           "bag's /tf and /tf_static",
                                           s->source, s->total, topics.world_frame));
    }
  }
  // The robot's planning poses: one sample per stamp (a repeated stamp keeps its first frame's).
  std::vector<StampedPose> poses;
  for (const ReplayFrame& f : in.robot.frames)
    if (poses.empty() || f.pose.t > poses.back().t) poses.push_back(f.pose);
  in.robot_poses = PoseStream(std::move(poses));
  if (!in.robot.frames.empty()) in.robot_camera = bag->frames()[in.robot.frames.front().key].camera;
  return in;
}

}  // namespace coexplore::ros1
