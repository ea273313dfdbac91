#pragma once
// `coexplore replay --bag`: a ROS 1 bag as the replay's input
// (experiments/replay.h), so that the one replay driver runs over it with the
// same outputs as over two sequences. No ROS type appears in this header, so
// the command-line tool includes it without the ROS headers.

#include <filesystem>

#include "coexplore/experiments/replay.h"
#include "coexplore/ros/bag_frames.h"

namespace coexplore::ros1 {

/// The bag's human and robot frames (BagFrames: poses from its /tf, cameras
/// from its camera infos with the config's ranges and downsampling), each
/// stream in stamp order. The robot's planning poses are its frames' camera
/// poses (the bag's odometry is not read), without state.txt or plans.txt.
/// Frames without a transform, unpaired or unconvertible messages are
/// counted (skipped_no_transform, skipped_unpaired, skipped_bad_message).
/// Throws std::runtime_error naming the bag: not a readable bag, a topic it
/// does not hold (its topics listed), a stream none of whose images has a
/// transform.
ReplayInput bag_replay_input(const std::filesystem::path& bag, const BagTopics& topics, const ReplayConfig& config);

}  // namespace coexplore::ros1
