#include "coexplore/ros/bag_frames.h"

#include <gtest/gtest.h>
#include <fmt/format.h>
#include <rosbag/bag.h>

#include <cstring>
#include <random>

#include "coexplore/ros/conversions.h"
#include "coexplore/ros/test/lockstep_bag.h"
#include "coexplore/ros/test/ros_test_util.h"
#include "coexplore/sensor/frames.h"

namespace coexplore::ros1 {
namespace {

DepthImage image_of(float z) { return DepthImage{848, 480, std::vector<float>(848 * 480, z)}; }

class BagFramesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    body_camera_.linear() = body_R_camera();
    rosbag::Bag bag(path_.string(), rosbag::bagmode::Write);
    auto statics = testing::tf_message(body_camera_, 0.0, "base_link", "robot_optical");
    bag.write("/tf_static", stamp(0.1), statics);
    bag.write("/tf", stamp(0.5), testing::tf_message(human_, 0.5, "map", "human_optical"));
    for (int k = 1; k <= 2; ++k) bag.write("/tf", stamp(k), testing::tf_message(body(k), k, "map", "base_link"));
    write_frame(bag, "/human", 0.5, "human_optical", 4.0f, DepthCamera::D455(10.0, 4), /*info_first=*/true);
    write_frame(bag, "/robot", 1.0, "robot_optical", 2.0f, DepthCamera::D455(5.0, 8), false);
    write_frame(bag, "/robot", 1.5, "robot_optical", 2.5f, DepthCamera::D455(5.0, 8), true);   // pose interpolated
    write_frame(bag, "/robot", 2.0, "robot_optical", 3.0f, DepthCamera::D455(5.0, 8), false);
    write_frame(bag, "/robot", 3.0, "robot_optical", 1.0f, DepthCamera::D455(5.0, 8), false);  // past the tf: dropped
    sensor_msgs::CameraInfo lonely = info_from_camera(DepthCamera::D455(5.0, 8));
    lonely.header.stamp = stamp(3.5);
    bag.write("/robot/camera_info", stamp(3.5), lonely);
    bag.close();
  }

  Eigen::Isometry3d body(double k) const {
    Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
    b.linear() = Eigen::AngleAxisd(0.3 * k, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    b.translation() = Eigen::Vector3d(k, -2.0, 1.5);
    return b;
  }

  void write_frame(rosbag::Bag& bag, const std::string& ns, double t, const std::string& frame, float z,
                   const DepthCamera& camera, bool info_first) {
    sensor_msgs::Image image = image_from_depth(image_of(z));
    sensor_msgs::CameraInfo info = info_from_camera(camera);
    image.header.stamp = info.header.stamp = stamp(t);
    image.header.frame_id = info.header.frame_id = frame;
    if (info_first) bag.write(ns + "/camera_info", stamp(t), info);
    bag.write(ns + "/depth", stamp(t + 0.01), image);
    if (!info_first) bag.write(ns + "/camera_info", stamp(t + 0.02), info);
  }

  testing::TempDir dir_;
  std::filesystem::path path_ = dir_ / "run.bag";
  Eigen::Isometry3d body_camera_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d human_ = camera_pose_from_yaw({0.0, -9.0, 1.85}, M_PI / 2);
};

TEST_F(BagFramesTest, ReadsPairedFramesWithTheirPosesInOrder) {
  const MapConfig sensors = testing::sim_config().map;
  std::vector<std::pair<LiveStream, DepthFrame>> frames;
  const BagReport r = for_each_bag_frame(path_, {}, sensors, [&](LiveStream s, const DepthFrame& f) {
    frames.emplace_back(s, f);
  });
  EXPECT_EQ(r.human, 1);
  EXPECT_EQ(r.robot, 3);
  EXPECT_EQ(r.dropped_no_pose, 1);
  EXPECT_EQ(r.unmatched, 1);
  EXPECT_EQ(r.bad, 0);
  EXPECT_EQ(r.human_stream.frames, 1);
  EXPECT_EQ(r.robot_stream.dropped_no_pose, 1);
  EXPECT_EQ(r.robot_stream.unmatched, 1);
  EXPECT_EQ(r.human_stream.unmatched, 0);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[0].first, LiveStream::kHuman);
  EXPECT_EQ(frames[0].second.t, 0.5);
  EXPECT_TRUE(frames[0].second.world_from_camera.isApprox(human_, 1e-12));
  EXPECT_EQ(frames[0].second.camera.max_range(), sensors.human.camera.max_range());
  EXPECT_EQ(frames[0].second.depth.at(10, 10), 4.0f);
  const double times[3] = {1.0, 1.5, 2.0};
  for (int i = 0; i < 3; ++i) {
    const DepthFrame& f = frames[i + 1].second;
    EXPECT_EQ(frames[i + 1].first, LiveStream::kRobot);
    EXPECT_EQ(f.t, times[i]);
    EXPECT_EQ(f.camera.downsample(), sensors.robot.camera.downsample());
    EXPECT_EQ(f.depth.at(400, 200), 2.0f + 0.5f * i);
  }
  // At a recorded stamp the pose is map <- base_link <- camera exactly; between
  // two, tf2 interpolates (linear in position).
  EXPECT_TRUE(frames[1].second.world_from_camera.isApprox(body(1) * body_camera_, 1e-12));
  EXPECT_TRUE(frames[3].second.world_from_camera.isApprox(body(2) * body_camera_, 1e-12));
  EXPECT_NEAR(frames[2].second.world_from_camera.translation().x(), 1.5, 1e-12);
}

// A bag rewritten after it was indexed is refused at the next image, by name,
// instead of rosbag reading it at the offsets of the old file.
TEST_F(BagFramesTest, ABagChangedAfterIndexingIsRefusedAtTheNextImage) {
  const BagFrames frames(path_, {}, testing::sim_config().map);
  ASSERT_GE(frames.frames().size(), 2u);
  EXPECT_EQ(frames.load(0).depth.width, 848);
  testing::write_text(path_, testing::read_text(path_) + "trailing bytes");
  try {
    frames.load(1);
    FAIL() << "a changed bag was read";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path_.string() + ": image "), std::string::npos) << m;
    EXPECT_NE(m.find("no longer reads: the bag changed since it was indexed"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST_F(BagFramesTest, OtherTopicsAndAMissingFile) {
  BagTopics topics;
  topics.robot = "robot/none";  // no such topic: only the human view
  const BagReport r = for_each_bag_frame(path_, topics, testing::sim_config().map, [](LiveStream, const DepthFrame&) {});
  EXPECT_EQ(r.human, 1);
  EXPECT_EQ(r.robot, 0);
  EXPECT_EQ(camera_info_topic("robot/depth"), "/robot/camera_info");
  EXPECT_EQ(camera_info_topic("/a/b/image_rect"), "/a/b/camera_info");
  testing::write_text(dir_ / "not.bag", "hello");
  try {
    for_each_bag_frame(dir_ / "not.bag", {}, testing::sim_config().map, [](LiveStream, const DepthFrame&) {});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not.bag"), std::string::npos) << e.what();
  }
}

// ---- hostile bags ----------------------------------------------------------

// A small valid bag: a human view and three robot frames of a 16 x 12 camera.
std::string small_bag(const std::filesystem::path& path,
                      rosbag::compression::CompressionType compression = rosbag::compression::Uncompressed) {
  const DepthCamera cam(Intrinsics{16, 12, 8.0, 8.0, 7.5, 5.5}, 0.1, 5.0);
  rosbag::Bag bag(path.string(), rosbag::bagmode::Write);
  bag.setCompression(compression);
  for (int k = 0; k <= 3; ++k) {
    const std::string ns = k == 0 ? "/human" : "/robot";
    const std::string frame = k == 0 ? "human_optical" : "robot_optical";
    const double t = 1.0 + k;
    bag.write("/tf", stamp(t), testing::tf_message(camera_pose_from_yaw({0.1 * k, -9.0, 1.85}, M_PI / 2), t, "map", frame));
    sensor_msgs::Image image = image_from_depth(DepthImage{16, 12, std::vector<float>(16 * 12, 2.0f + k)});
    sensor_msgs::CameraInfo info = info_from_camera(cam);
    image.header.stamp = info.header.stamp = stamp(t);
    image.header.frame_id = info.header.frame_id = frame;
    bag.write(ns + "/camera_info", stamp(t), info);
    bag.write(ns + "/depth", stamp(t), image);
  }
  bag.close();
  return testing::read_text(path);
}

// Reads `path`; a failure must be a std::runtime_error naming the file on one
// line (anything else, or a crash, fails the test). Returns whether it read.
bool reads_or_names_the_file(const std::filesystem::path& path) {
  try {
    for_each_bag_frame(path, {}, testing::sim_config().map, [](LiveStream, const DepthFrame&) {});
    return true;
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path.string()), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    return false;
  }
}

TEST(BagFramesHostile, TruncatedAndCorruptBagsAreNamedErrorsNeverCrashes) {
  testing::TempDir dir;
  const std::string good = small_bag(dir / "good.bag");
  ASSERT_TRUE(reads_or_names_the_file(dir / "good.bag"));
  const std::filesystem::path bad = dir / "bad.bag";
  int refused = 0, cases = 0;
  // Truncated anywhere: inside the magic, a record header, a chunk, the index.
  for (size_t n : {size_t{0}, size_t{5}, size_t{13}, size_t{20}, size_t{4096}, good.size() / 3, good.size() / 2,
                   good.size() - 200, good.size() - 30, good.size() - 1}) {
    SCOPED_TRACE("truncated to " + std::to_string(n));
    testing::write_text(bad, good.substr(0, n));
    refused += !reads_or_names_the_file(bad);
    ++cases;
  }
  EXPECT_EQ(refused, cases) << "a truncated bag was read as whole";
  // Bytes overwritten anywhere (seeded): lengths, op codes, counts and data that lie.
  std::mt19937_64 rng(17);
  for (int i = 0; i < 200; ++i) {
    std::string b = good;
    const size_t at = std::uniform_int_distribution<size_t>(13, b.size() - 1)(rng);
    b[at] = static_cast<char>(std::uniform_int_distribution<int>(0, 255)(rng));
    if (i % 3 == 0 && at + 4 <= b.size()) std::memset(&b[at], 0xff, 4);  // a uint32 length of 4 GB
    SCOPED_TRACE("byte " + std::to_string(at));
    testing::write_text(bad, b);
    reads_or_names_the_file(bad);
  }
}

TEST(BagFramesHostile, CompressedBagsReadAndTheirCorruptionsAreNamed) {
  testing::TempDir dir;
  for (const auto compression : {rosbag::compression::LZ4, rosbag::compression::BZ2}) {
    const std::string good = small_bag(dir / "good.bag", compression);
    std::vector<std::pair<LiveStream, double>> seen;
    for_each_bag_frame(dir / "good.bag", {}, testing::sim_config().map,
                       [&](LiveStream s, const DepthFrame& f) { seen.emplace_back(s, f.depth.at(3, 3)); });
    ASSERT_EQ(seen.size(), 4u);
    EXPECT_EQ(seen[3].second, 5.0f);
    std::mt19937_64 rng(23);
    for (int i = 0; i < 60; ++i) {
      std::string b = good;
      b[std::uniform_int_distribution<size_t>(13, b.size() - 1)(rng)] ^= 0x5a;
      testing::write_text(dir / "bad.bag", b);
      reads_or_names_the_file(dir / "bad.bag");
    }
  }
}

// The records of bag bytes b in [from, to): where each starts, its op, where
// its data length and data lie (bag format 2.0).
struct RecordAt {
  size_t pos, data_len_at, data_at, data_len;
  char op;
};
std::vector<RecordAt> records(const std::string& b, size_t from, size_t to) {
  std::vector<RecordAt> out;
  for (size_t p = from; p + 8 <= to;) {
    uint32_t header_len, data_len;
    std::memcpy(&header_len, &b[p], 4);
    std::memcpy(&data_len, &b[p + 4 + header_len], 4);
    const std::string header = b.substr(p + 4, header_len);
    out.push_back({p, p + 4 + header_len, p + 8 + header_len, data_len, header[header.find("op=") + 3]});
    p += 8 + header_len + data_len;
  }
  return out;
}
RecordAt first(const std::vector<RecordAt>& rs, char op) {
  for (const RecordAt& r : rs)
    if (r.op == op) return r;
  throw std::logic_error("no such record");
}

// Lengths and offsets rosbag trusts inside a chunk: each lie would make it read
// outside its buffer (an index entry naming byte 2^31 of its chunk: SIGSEGV).
TEST(BagFramesHostile, LyingLengthsAndOffsetsAreRefusedBeforeRosbagReadsThem) {
  testing::TempDir dir;
  const std::string good = small_bag(dir / "good.bag");
  const std::vector<RecordAt> top = records(good, 13, good.size());
  const RecordAt chunk = first(top, 0x05);
  const RecordAt index = first(top, 0x04);
  const RecordAt message = first(records(good, chunk.data_at, chunk.data_at + chunk.data_len), 0x02);
  auto lie = [&](size_t at, uint32_t value, const std::string& needle) {
    std::string b = good;
    std::memcpy(&b[at], &value, 4);
    testing::write_text(dir / "lie.bag", b);
    try {
      for_each_bag_frame(dir / "lie.bag", {}, testing::sim_config().map, [](LiveStream, const DepthFrame&) {});
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("lie.bag: corrupt ROS 1 bag: "), std::string::npos) << e.what();
    }
  };
  const uint32_t in_chunk = static_cast<uint32_t>(message.pos - chunk.data_at);
  lie(index.data_at + 8, 0x7ffffff0u, "index entry 0 names byte 2147483632 of its chunk, where no message record starts");
  lie(index.data_at + 8, in_chunk + 1, fmt::format("names byte {} of its chunk", in_chunk + 1));
  lie(message.data_len_at, 0x7fffffffu, fmt::format("in the chunk, at its byte {}: data length 2147483647", in_chunk));
  lie(message.pos, 0x7fffffffu, "header length 2147483647 runs past the end");
  lie(chunk.data_len_at, 0x7fffffffu, "data length 2147483647 runs past the end");
  lie(chunk.data_len_at, 100, "an uncompressed chunk of 100 bytes says");
}

// A compressed chunk that says it decompresses to 4 GB is refused before
// anything is allocated (a bomb of a few KB would otherwise be honoured).
TEST(BagFramesHostile, ACompressedChunkOfGigabytesIsRefusedBeforeItIsAllocated) {
  testing::TempDir dir;
  std::string b = small_bag(dir / "good.bag", rosbag::compression::BZ2);
  const RecordAt chunk = first(records(b, 13, b.size()), 0x05);
  const size_t field = b.find("size=", chunk.pos);
  ASSERT_LT(field, chunk.data_at);
  const uint32_t huge = 0xfffffff0u;
  std::memcpy(&b[field + 5], &huge, 4);
  testing::write_text(dir / "bomb.bag", b);
  try {
    for_each_bag_frame(dir / "bomb.bag", {}, testing::sim_config().map, [](LiveStream, const DepthFrame&) {});
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bomb.bag: corrupt ROS 1 bag: a bz2 chunk of 4294967280 bytes decompressed, "
                                         "more than 1073741824"),
              std::string::npos)
        << e.what();
  }
}

TEST(BagFramesHostile, ThingsThatAreNotBagsAreNamed) {
  testing::TempDir dir;
  namespace fs = std::filesystem;
  testing::write_text(dir / "empty.bag", "");
  testing::write_text(dir / "magic_only.bag", "#ROSBAG V2.0\n");
  testing::write_text(dir / "v1.bag", "#ROSRECORD V1.2\nhello");
  fs::create_directory(dir / "folder.bag");
  fs::create_symlink("loop.bag", dir / "loop.bag");
  fs::create_symlink("/dev/zero", dir / "zero.bag");
  for (const char* name : {"empty.bag", "magic_only.bag", "v1.bag", "folder.bag", "loop.bag", "zero.bag",
                           "missing.bag"}) {
    SCOPED_TRACE(name);
    EXPECT_FALSE(reads_or_names_the_file(dir / name));
  }
}

TEST(BagFramesHostile, TheVisitorsOwnErrorPassesThroughUnchanged) {
  testing::TempDir dir;
  small_bag(dir / "good.bag");
  EXPECT_THROW(for_each_bag_frame(dir / "good.bag", {}, testing::sim_config().map,
                                  [](LiveStream, const DepthFrame&) { throw std::logic_error("stop"); }),
               std::logic_error);
}

}  // namespace
}  // namespace coexplore::ros1
