#include "targets.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "coexplore/base/config_file.h"
#include "coexplore/io/config.h"
#include "coexplore/io/depth_png.h"
#include "coexplore/io/observation.h"
#include "coexplore/io/point_cloud.h"
#include "coexplore/io/pose_yaml.h"
#include "coexplore/sim/mesh_io.h"
#include "coexplore/sim/world.h"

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

constexpr Target kTargets[] = {{"ply", ply},   {"pcd", pcd},       {"depth_png", depth_png}, {"observation", observation},
                               {"pose", pose}, {"config", config}, {"world", world},         {"obj", obj}};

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
}

}  // namespace coexplore::fuzz
