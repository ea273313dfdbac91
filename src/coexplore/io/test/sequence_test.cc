// TUM-layout sequences: reading valid folders, the writer's round trip, and
// every malformed input the reader must refuse with a FILE:LINE message.
#include "coexplore/io/sequence.h"

#include <gtest/gtest.h>

#include "coexplore/base/test/test_util.h"
#include "coexplore/io/depth_png.h"

namespace coexplore {
namespace {
namespace fs = std::filesystem;
using testing::expect_error;
using testing::TempDir;
using testing::write_text;

const char* const kCamera = "width: 4\nheight: 3\nfx: 2.5\nfy: 2.5\ncx: 1.5\ncy: 1.0\ndepth_scale: 0.001\n";

// A valid 3-frame sequence in `dir`; the images hold 1000 + frame units.
void write_valid(const fs::path& dir) {
  fs::create_directories(dir / "depth");
  write_text(dir / "camera.yaml", kCamera);
  write_text(dir / "depth.txt",
             "# depth maps\n# timestamp filename\n10.0 depth/a.png\n10.1 depth/b.png  # a comment\n\n10.2 depth/c.png\n");
  write_text(dir / "groundtruth.txt",
             "# timestamp tx ty tz qx qy qz qw\n"
             "9.95 0 0 0 0 0 0 1\n10.05 1 2 3 0 0 0.7071 0.7071\r\n10.25 1 2 3 0 0 0.7071 0.7071\n");
  int k = 0;
  for (const char* name : {"a", "b", "c"}) {
    std::vector<uint16_t> v(12, static_cast<uint16_t>(1000 + k++));
    v[5] = 0;
    write_depth_png(dir / "depth" / (std::string(name) + ".png"), 4, 3, v);
  }
}

TEST(Sequence, ReadsAValidFolder) {
  TempDir tmp;
  write_valid(tmp.path());
  const Sequence s = read_sequence(tmp.path());
  EXPECT_EQ(s.camera.intrinsics.width, 4);
  EXPECT_EQ(s.camera.intrinsics.cy, 1.0);
  EXPECT_EQ(s.camera.depth_scale, 0.001);
  ASSERT_EQ(s.frames.size(), 3u);
  EXPECT_EQ(s.frames[1].t, 10.1);
  EXPECT_EQ(s.frames[1].line, 4);
  EXPECT_EQ(s.frames[2].file, tmp.path() / "depth/c.png");
  ASSERT_EQ(s.poses.size(), 3u);
  EXPECT_EQ(s.poses.samples()[1].position, Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(s.poses.samples()[1].orientation.norm(), 1.0, 1e-15);
  const DepthImage d = s.read_depth(s.frames[2]);
  EXPECT_FLOAT_EQ(d.at(0, 0), 1.002f);
  EXPECT_EQ(d.at(1, 1), 0.0f);  // 0 stays no return
}

TEST(Sequence, WriterRoundTripsStampsPosesAndDepthExactly) {
  TempDir tmp;
  SequenceCamera cam;
  cam.intrinsics = {5, 4, 3.3, 3.1, 2.2, 1.7};
  cam.depth_scale = 0.0002;
  SequenceWriter w(tmp / "seq", cam);
  std::vector<StampedPose> written;
  for (int k = 0; k < 4; ++k) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::AngleAxisd(0.1 + 0.7 * k, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    pose.translation() = Eigen::Vector3d(0.1 * k, 1.0 / 3.0, -2.0 / 7.0 * k);
    written.push_back(w.add_pose(k / 10.0, pose));
    EXPECT_LT((written.back().isometry().matrix() - pose.matrix()).cwiseAbs().maxCoeff(), 1e-15);
    DepthImage d{5, 4, std::vector<float>(20, 1.23456f + k)};
    d.depth[3] = 0.0f;
    w.add_depth(k / 10.0, d);
  }
  EXPECT_THROW(w.add_pose(0.2, Eigen::Isometry3d::Identity()), std::invalid_argument);  // not later
  EXPECT_THROW(w.add_depth(0.5, DepthImage{4, 4, std::vector<float>(16, 1.0f)}), std::invalid_argument);
  w.finish();
  const Sequence s = read_sequence(tmp / "seq");
  EXPECT_EQ(s.camera.intrinsics.fx, 3.3);
  EXPECT_EQ(s.camera.depth_scale, 0.0002);
  ASSERT_EQ(s.poses.size(), 4u);
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(s.poses.samples()[k].t, written[k].t);
    EXPECT_EQ(s.poses.samples()[k].position, written[k].position);
    EXPECT_EQ(s.poses.samples()[k].orientation.coeffs(), written[k].orientation.coeffs());
    ASSERT_EQ(s.frames[k].t, k / 10.0);
    const DepthImage d = s.read_depth(s.frames[k]);
    EXPECT_EQ(d.depth[3], 0.0f);
    // 1.23456 m in 0.2 mm units: 6173 (6172.8 rounded) -> 1.2346 m.
    EXPECT_FLOAT_EQ(d.depth[0], static_cast<float>((6173 + 5000 * k) * 0.0002));
  }
}

TEST(Sequence, DepthUnitsRoundAndRefuseOverflow) {
  EXPECT_EQ(depth_units(0.0f, 0.001), 0);
  EXPECT_EQ(depth_units(NAN, 0.001), 0);
  EXPECT_EQ(depth_units(-1.0f, 0.001), 0);
  EXPECT_EQ(depth_units(1.0004f, 0.001), 1000);
  EXPECT_EQ(depth_units(1.0006f, 0.001), 1001);
  EXPECT_EQ(depth_units(13.0f, 0.0002), 65000);
  EXPECT_THROW(depth_units(13.2f, 0.0002), std::invalid_argument);
}

// Each case edits one file of a valid folder and expects a message naming it.
struct Broken {
  const char* file;
  const char* text;
  const char* message;
};

class SequenceErrors : public ::testing::TestWithParam<Broken> {};

TEST_P(SequenceErrors, NamesTheFileLineAndProblem) {
  TempDir tmp;
  write_valid(tmp.path());
  const Broken& b = GetParam();
  write_text(tmp / b.file, b.text);
  expect_error<std::invalid_argument>([&] {
    try {
      read_sequence(tmp.path());
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(e.what());  // readers throw runtime_error, config files ConfigError
    }
  }, b.message);
}

INSTANTIATE_TEST_SUITE_P(
    Malformed, SequenceErrors,
    ::testing::Values(
        Broken{"depth.txt", "10.0 depth/a.png\n9.0 depth/b.png\n", "depth.txt:2: time stamp 9 is not later"},
        Broken{"depth.txt", "10.0 depth/a.png\n10.0 depth/b.png\n", "depth.txt:2: time stamp 10 is not later"},
        Broken{"groundtruth.txt", "1 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n", "groundtruth.txt:2: time stamp 0.5"},
        Broken{"depth.txt", "10.0 depth/missing.png\n", "depth.txt:1: "},
        Broken{"depth.txt", "10.0 depth/missing.png\n", "depth.txt:1: image "},
        Broken{"depth.txt", "10.0 depth/missing.png\n", "missing.png: no such file"},
        Broken{"depth.txt", "10.0 depth\n", "depth.txt:1: image "},
        Broken{"depth.txt", "10.0 depth\n", "depth: is a directory"},
        Broken{"depth.txt", "10.0 /etc/passwd\n", "depth.txt:1: image '/etc/passwd' is an absolute path"},
        Broken{"depth.txt", "10.0 depth/a\x01.png\n", "depth/a\\x01.png: no such file"},
        Broken{"depth.txt", "1\x02\xff depth/a.png\n", "depth.txt:1: timestamp '1\\x02\\xff' is not a number"},
        Broken{"depth.txt", "-1.7e308 depth/a.png\n1.7e308 depth/b.png\n", "depth.txt:2: time stamp 1.7e+308 is too far"},
        Broken{"groundtruth.txt", "-1.7e308 0 0 0 0 0 0 1\n1.7e308 0 0 0 0 0 0 1\n",
               "groundtruth.txt:2: time stamp 1.7e+308 is too far from the one before (-1.7e+308)"},
        Broken{"groundtruth.txt", "1 0 0 0 0 0 0 1\n1e400 0 0 0 0 0 0 1\n", "groundtruth.txt:2: timestamp '1e400' is beyond the range"},
        Broken{"depth.txt", "abc depth/a.png\n", "depth.txt:1: timestamp 'abc' is not a number"},
        Broken{"depth.txt", "10.0\n", "depth.txt:1: expected 'timestamp filename', got 1 fields"},
        Broken{"depth.txt", "# nothing\n", "lists no depth image"},
        Broken{"groundtruth.txt", "1 0 0 0 0 0 1\n", "groundtruth.txt:1: expected 8 numbers"},
        Broken{"groundtruth.txt", "1 0 0 0 0 0 0 1 9\n", "groundtruth.txt:1: expected 8 numbers"},
        Broken{"groundtruth.txt", "1 0 1.2.3 0 0 0 0 1\n", "groundtruth.txt:1: ty '1.2.3' is not a number"},
        Broken{"groundtruth.txt", "1 0 0 nan 0 0 0 1\n", "groundtruth.txt:1: tz is not finite (nan)"},
        Broken{"groundtruth.txt", "1 0 0 0 0 0 0 inf\n", "groundtruth.txt:1: qw is not finite"},
        Broken{"groundtruth.txt", "1 0 0 0 1 0 0 1\n", "groundtruth.txt:1: quaternion norm 1.41421 is not 1"},
        Broken{"groundtruth.txt", "", "holds no pose"},
        Broken{"camera.yaml", "width: 4\nheight: 3\nfx: 2.5\nfy: 2.5\ncx: 1.5\ncy: 1.0\n", "depth_scale: missing"},
        Broken{"camera.yaml", "width: 4\nheight: 3\nfx: -2.5\nfy: 2.5\ncx: 1.5\ncy: 1.0\ndepth_scale: 0.001\n",
               "camera.yaml: focal lengths must be positive, got fx -2.5 fy 2.5"},
        Broken{"camera.yaml", "width: 4\nheight: 3\nfx: 1e-300\nfy: 2.5\ncx: 1.5\ncy: 1.0\ndepth_scale: 0.001\n",
               "an image corner lies 90 degrees off the optical axis (at most 89.9)"},
        Broken{"camera.yaml", "width: 4\nheight: 3\nfx: 2.5\nfy: 2.5\ncx: 1e300\ncy: 1.0\ndepth_scale: 0.001\n",
               "off the optical axis"},
        Broken{"camera.yaml", "width: 100000\nheight: 3\nfx: 2.5e5\nfy: 2.5\ncx: 1.5\ncy: 1.0\ndepth_scale: 0.001\n",
               "camera size 100000x3 is beyond 65536 a side"},
        Broken{"camera.yaml", "width: 60000\nheight: 60000\nfx: 3e4\nfy: 3e4\ncx: 3e4\ncy: 3e4\ndepth_scale: 0.001\n",
               "or 268435456 pixels"},
        Broken{"camera.yaml", "width: 4\nheight: 3\nfx: 2.5\nfy: 2.5\ncx: 1.5\ncy: 1.0\ndepth_scale: 1e300\n",
               "depth_scale must be positive, at most 1 m per unit, got 1e+300"},
        Broken{"camera.yaml", "width: 4\nheight: 3\nfx: 2.5\nfy: 2.5\ncx: 1.5\ncy: 1.0\ndepth_scale: 0\n",
               "depth_scale must be positive"},
        Broken{"camera.yaml", "width: four\nheight: 3\nfx: 2.5\nfy: 2.5\ncx: 1.5\ncy: 1.0\ndepth_scale: 1\n",
               "width: expected an integer"},
        Broken{"camera.yaml", "width: 4\nheight: 3\nfx: 2.5\nfy: 2.5\ncx: 1.5\ncy: 1.0\ndepth_scale: 1\nk1: 0\n",
               "k1: unknown key"}));

TEST(Sequence, MissingFilesAndFolders) {
  TempDir tmp;
  expect_error<std::runtime_error>([&] { read_sequence(tmp / "nowhere"); }, "nowhere: not a sequence folder");
  for (const char* name : {"depth.txt", "groundtruth.txt"}) {
    write_valid(tmp / name);
    fs::remove(tmp / name / name);
    expect_error<std::runtime_error>([&] { read_sequence(tmp / name); }, std::string(name) + ": no such file");
  }
  write_valid(tmp / "cam");
  fs::remove(tmp / "cam" / "camera.yaml");
  expect_error<std::invalid_argument>([&] { read_sequence(tmp / "cam"); }, "camera.yaml");
}

// Links and folders where files belong: each named with the system's reason.
TEST(Sequence, LinksAndFoldersInPlaceOfFilesSayWhy) {
  TempDir tmp;
  write_valid(tmp / "loop");
  fs::remove(tmp / "loop/depth/b.png");
  fs::create_symlink("b.png", tmp / "loop/depth/b.png");  // a link to itself
  expect_error<std::runtime_error>([&] { read_sequence(tmp / "loop"); },
                                   "depth.txt:4: image " + (tmp / "loop/depth/b.png").string() +
                                       ": cannot open: Too many levels of symbolic links");
  write_valid(tmp / "dangling");
  fs::remove(tmp / "dangling/depth/c.png");
  fs::create_symlink("gone.png", tmp / "dangling/depth/c.png");
  expect_error<std::runtime_error>([&] { read_sequence(tmp / "dangling"); }, "c.png: no such file");
  write_valid(tmp / "folder");
  fs::remove(tmp / "folder/groundtruth.txt");
  fs::create_directory(tmp / "folder/groundtruth.txt");
  expect_error<std::runtime_error>([&] { read_sequence(tmp / "folder"); },
                                   "groundtruth.txt: is a directory, expected a file");
  write_valid(tmp / "self");
  fs::remove(tmp / "self/depth.txt");
  fs::create_symlink("depth.txt", tmp / "self/depth.txt");
  expect_error<std::runtime_error>([&] { read_sequence(tmp / "self"); },
                                   "depth.txt: cannot open: Too many levels of symbolic links");
  write_valid(tmp / "device");
  fs::remove(tmp / "device/depth/a.png");
  fs::create_symlink("/dev/zero", tmp / "device/depth/a.png");
  expect_error<std::runtime_error>([&] { read_sequence(tmp / "device"); }, "a.png: is not a regular file");
}

TEST(Sequence, AnImageOfTheWrongSizeOrAnUnreadableOneNamesTheFile) {
  TempDir tmp;
  write_valid(tmp.path());
  write_depth_png(tmp / "depth/b.png", 3, 3, std::vector<uint16_t>(9, 1));
  write_text(tmp / "depth/c.png", "not a png");
  const Sequence s = read_sequence(tmp.path());
  expect_error<std::runtime_error>([&] { s.read_depth(s.frames[1]); }, "b.png: image is 3x3");
  expect_error<std::runtime_error>([&] { s.read_depth(s.frames[2]); }, "c.png: not a PNG");
}

}  // namespace
}  // namespace coexplore
