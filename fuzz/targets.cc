#include "targets.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include <fmt/format.h>

#include "coexplore/base/config_file.h"
#include "coexplore/io/config.h"
#include "coexplore/io/depth_png.h"
#include "coexplore/io/observation.h"
#include "coexplore/io/point_cloud.h"
#include "coexplore/io/pose_yaml.h"
#include "coexplore/io/sequence.h"
#include "coexplore/sim/mesh_io.h"
#include "coexplore/sim/world.h"
#ifdef COEXPLORE_FUZZ_BAG
#include "coexplore/ros/bag_check.h"
#endif

namespace coexplore::fuzz {
namespace {

// YAML naming a path may only name files of the scratch folder.
bool names_a_path(std::string_view bytes) { return bytes.find('/') != std::string_view::npos; }

void ply(std::string_view b) { parse_ply(b); }
void pcd(std::string_view b) { parse_pcd(b); }
void depth_png(std::string_view b) { decode_depth_png(b, 0.001); }
void observation(std::string_view b) {
  if (!names_a_path(b)) parse_observation(ConfigFile::from_string(b));
}
void pose(std::string_view b) { parse_pose(ConfigFile::from_string(b).top_level()); }
void config(std::string_view b) {
  ConfigFile file = ConfigFile::from_string(b);
  const MapConfig c = parse_map_config(file);
  file.finish();
  c.grid.geometry();
}
void world(std::string_view b) {
  if (!names_a_path(b)) parse_world_config(ConfigFile::from_string(b));
}
void obj(std::string_view b) { load_mesh_from_memory(b, "obj"); }
#ifdef COEXPLORE_FUZZ_BAG
// A ROS 1 bag: the structure check that stands between a file and rosbag
// (which trusts the lengths and offsets it reads) walks it, chunks decompressed.
void bag(std::string_view b) {
  std::ofstream("in.bag", std::ios::binary | std::ios::trunc).write(b.data(), std::streamsize(b.size()));
  ros1::check_bag_structure("in.bag");
}
#endif

// A promise of an accepted input broken: a finding, as a crash is.
void require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "broken promise: %s\n", what);
  std::abort();
}

// depth.txt: the images it may name are the scratch folder's depth/NNNNNN.png.
void depth_list(std::string_view b) { parse_depth_list(b, "depth.txt", "."); }
// groundtruth.txt: an accepted stream interpolates to finite unit poses.
void groundtruth(std::string_view b) {
  const PoseStream s = parse_groundtruth(b, "groundtruth.txt");
  for (size_t i = 0; i + 1 < s.size() && i < 64; ++i) {
    const double a = s.samples()[i].t, c = s.samples()[i + 1].t;
    const auto p = s.at(a + 0.5 * (c - a), INFINITY);
    require(p && p->position.allFinite() && std::fabs(p->orientation.norm() - 1.0) < 1e-9, "interpolated pose");
    s.neighbours(a + 0.5 * (c - a), INFINITY);
  }
}
// camera.yaml: an accepted camera back-projects its deepest return to a finite point.
void camera(std::string_view b) {
  const SequenceCamera c = parse_sequence_camera(ConfigFile::from_string(b));
  const Intrinsics& k = c.intrinsics;
  const double pixels = double(k.width) * k.height;
  const int ds = std::max(1, int(std::ceil(std::sqrt(pixels / 4096.0))));  // a few thousand rays
  const DepthCamera cam(k, 0.0, 65535.0 * c.depth_scale + 1.0, ds);
  for (const Eigen::Vector3f& r : cam.unit_rays()) require(r.allFinite(), "unit ray");
  for (double u : {-0.5, k.width - 0.5})
    for (double v : {-0.5, k.height - 0.5}) {
      require(cam.back_project(u, v, 65535.0 * c.depth_scale).cast<float>().allFinite(), "deepest corner point");
    }
}

constexpr Target kTargets[] = {{"ply", ply},
                               {"pcd", pcd},
                               {"depth_png", depth_png},
                               {"observation", observation},
                               {"pose", pose},
                               {"config", config},
                               {"world", world},
                               {"obj", obj},
                               {"depth_list", depth_list},
                               {"groundtruth", groundtruth},
                               {"camera", camera},
#ifdef COEXPLORE_FUZZ_BAG
                               {"bag", bag},
#endif
};

std::filesystem::path scratch;

void remove_scratch() {
  std::error_code ec;
  if (!scratch.empty()) std::filesystem::remove_all(scratch, ec);
}

}  // namespace

const Target* targets(size_t& count) {
  count = std::size(kTargets);
  return kTargets;
}

const Target& target(std::string_view name) {
  for (const Target& t : kTargets)
    if (t.name == name) return t;
  std::fprintf(stderr, "no fuzz target '%.*s'\n", int(name.size()), name.data());
  std::abort();
}

void run_one(std::string_view name, std::string_view bytes) {
  const Target& t = target(name);
  try {
    t.run(bytes);
  } catch (const std::exception& e) {
    const std::string m = e.what();
    if (m.empty() || m.find('\n') != std::string::npos) {
      std::fprintf(stderr, "%.*s: error message is not one line: '%s'\n", int(name.size()), name.data(), m.c_str());
      std::abort();
    }
  }
}

void enter_scratch_dir() {
  if (!scratch.empty()) return;
  const char* tmp = std::getenv("TMPDIR");
  std::string templ = std::string(tmp && *tmp ? tmp : "/tmp") + "/coexplore_fuzz_XXXXXX";
  if (!mkdtemp(templ.data())) std::abort();
  scratch = templ;
  std::atexit(remove_scratch);
  std::filesystem::current_path(scratch);
  std::ofstream("room.obj") << "v 0 0 0\nv 4 0 0\nv 4 4 0\nv 0 4 0\nv 0 0 3\nv 4 0 3\n"
                               "f 1 2 3\nf 1 3 4\nf 1 2 6\nf 1 6 5\n";
  // The images examples/recorded_trial's depth.txt files name (only their presence is read).
  std::filesystem::create_directory("depth");
  for (int i = 0; i < 100; ++i) std::ofstream(fmt::format("depth/{:06d}.png", i));
}

}  // namespace coexplore::fuzz
