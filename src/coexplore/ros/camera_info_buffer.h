#pragma once
// The camera_info messages of one depth stream, so that an image finds its
// own (the one with its stamp) or, when the stamps never match, the newest:
// a depth camera's intrinsics do not change while it runs.

#include <sensor_msgs/CameraInfo.h>

#include <cstddef>
#include <deque>
#include <stdexcept>

namespace coexplore::ros1 {

class CameraInfoBuffer {
 public:
  /// Holds the newest `capacity` messages (> 0; throws std::invalid_argument otherwise).
  explicit CameraInfoBuffer(size_t capacity = 100) : capacity_(capacity) {
    if (capacity == 0) throw std::invalid_argument("CameraInfoBuffer: capacity must be > 0");
  }

  /// Adds a message (null ones are ignored); the oldest goes when full.
  void add(const sensor_msgs::CameraInfoConstPtr& info) {
    if (!info) return;
    infos_.push_back(info);
    if (infos_.size() > capacity_) infos_.pop_front();
  }
  /// The newest message stamped `stamp`, or null.
  sensor_msgs::CameraInfoConstPtr at(const ros::Time& stamp) const {
    for (auto it = infos_.rbegin(); it != infos_.rend(); ++it)
      if ((*it)->header.stamp == stamp) return *it;
    return nullptr;
  }
  /// The newest message, or null.
  sensor_msgs::CameraInfoConstPtr latest() const { return infos_.empty() ? nullptr : infos_.back(); }
  bool empty() const { return infos_.empty(); }
  size_t size() const { return infos_.size(); }

 private:
  std::deque<sensor_msgs::CameraInfoConstPtr> infos_;
  size_t capacity_;
};

}  // namespace coexplore::ros1
