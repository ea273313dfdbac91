// The paper's environments (section IV-A, figure 5) and its hardware arena,
// rebuilt from the text: closed rooms with obstacles a few metres in front of
// the human, hiding most of the human's ROI behind them.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "coexplore/sensor/frames.h"
#include "coexplore/sim/cave.h"
#include "coexplore/sim/world.h"

namespace coexplore {

namespace {

using V3 = Eigen::Vector3d;
using B3f = Eigen::AlignedBox3f;

// The paper's simulation map box: 30 x 30 x 10 m, centred on x = y = 0.
const Eigen::AlignedBox3d kSimBox(V3(-15, -15, 0), V3(15, 15, 10));
// Room surfaces sit half a 0.3 m cell inside the box, so that hits land in
// the grid's outer cells instead of on its boundary.
constexpr double kInset = 0.15;
constexpr double kFloor = kInset;
// The human's head camera 1.7 m above the floor, 9 m from the room's centre,
// facing +y (the room's far half is the area of interest).
const V3 kHuman(0.0, -9.0, kFloor + 1.7);
constexpr double kHumanYaw = M_PI / 2;

TriangleMesh room(const Eigen::AlignedBox3d& box, double inset) {
  TriangleMesh m;
  m.add_box(B3f(box.min().cast<float>() + Eigen::Vector3f::Constant(float(inset)),
                box.max().cast<float>() - Eigen::Vector3f::Constant(float(inset))),
            /*inward=*/true);
  return m;
}

// A solid block standing on the floor: centre (x, y), size (sx, sy), height h.
void add_block(TriangleMesh& m, double x, double y, double sx, double sy, double h, double floor = kFloor) {
  m.add_box(B3f(Eigen::Vector3f(float(x - sx / 2), float(y - sy / 2), float(floor)),
                Eigen::Vector3f(float(x + sx / 2), float(y + sy / 2), float(floor + h))),
            /*inward=*/false);
}

// The room a simulated world's obstacles stand in: the whole map box (the
// paper's 30 x 30 x 10 m) or a 16 x 20 x 5 m room inside it. The paper gives no
// room size, but its figure files name its rooms room_small_*; how much map
// entropy a robot can remove in 600 s depends on it (DECISIONS.md, Ablation).
enum class RoomSize { kWholeBox, kSmall };

// The small room: the human and the robot's start box inside, 17.5 m of room
// ahead of the human, 5 m high.
const Eigen::AlignedBox3d kSmallRoom(V3(-8.0, -11.5, kFloor), V3(8.0, 8.5, kFloor + 5.0));

World base_sim_world(const std::string& layout, RoomSize size, std::string description) {
  World w;
  w.name = size == RoomSize::kSmall ? "room_small_" + layout : layout;
  w.description = size == RoomSize::kSmall ? "16 x 20 x 5 m room inside the map box; " + description
                                           : "29.7 x 29.7 x 9.7 m room; " + description;
  w.box = kSimBox;
  w.resolution = 0.3;
  w.human_pose = camera_pose_from_yaw(kHuman, kHumanYaw);
  w.start_height = kHuman.z();
  w.robot_start_box = robot_start_box_around(kHuman, kSimBox);
  w.human_range = 10.0;
  w.human_fov_fraction = 0.4;
  w.mesh = size == RoomSize::kSmall ? room(kSmallRoom, 0.0) : room(kSimBox, kInset);
  return w;
}

World single_wall(RoomSize size) {
  World w = base_sim_world("single_wall", size, "one 6 x 0.4 x 4 m wall 4 m in front of the human");
  add_block(w.mesh, 0.0, -5.0, 6.0, 0.4, 4.0);
  return w;
}

World two_walls(RoomSize size) {
  World w = base_sim_world("two_walls", size,
                           "a near wall 3 m ahead hiding the ROI's -x half, a far wall 7 m ahead hiding its +x half");
  add_block(w.mesh, -1.35, -6.0, 3.3, 0.4, 4.0);  // x in [-3.0, 0.3], 3 m ahead
  add_block(w.mesh, 2.8, -2.0, 4.0, 0.4, 4.0);    // x in [0.8, 4.8], 7 m ahead
  return w;
}

World multiple_obstacles(RoomSize size) {
  World w = base_sim_world("multiple_obstacles", size,
                           "seven 1.4 x 1.4 m pillars (3-5 m tall) in three staggered rows 3.6-10.8 m ahead, "
                           "2.2 m gaps");
  const double side = 1.4;  // the 5 m pillars reach a small room's ceiling (5 m): no flying over them
  struct Pillar { double x, y, h; };
  const Pillar pillars[] = {{-1.8, -5.4, 4.0}, {1.8, -5.4, 3.0},                     // row 1
                            {-3.6, -1.8, 5.0}, {0.0, -1.8, 4.0}, {3.6, -1.8, 3.0},  // row 2
                            {-1.8, 1.8, 3.0},  {1.8, 1.8, 5.0}};                     // row 3
  for (const auto& p : pillars) add_block(w.mesh, p.x, p.y, side, side, p.h);
  return w;
}

World arena() {
  // The motion-capture arena: a 4 x 5 x 2 m map (Table I, hardware), the human
  // at one end facing down its length, a 1.2 m wide screen 1.35 m ahead.
  const Eigen::AlignedBox3d box(V3(-2, -2.5, 0), V3(2, 2.5, 2));
  const double inset = 0.1;  // half a 0.2 m cell
  World w;
  w.name = "arena";
  w.description = "4 x 5 x 2 m motion-capture arena; a 1.2 x 0.3 x 1.7 m obstacle 1.35 m in front of the human";
  w.box = box;
  w.resolution = 0.2;
  const V3 human(0.0, -1.7, 1.5);
  w.human_pose = camera_pose_from_yaw(human, M_PI / 2);
  w.start_height = human.z();
  w.robot_start_box = robot_start_box_around(human, box);
  w.human_range = 6.0;
  w.human_fov_fraction = 0.3;
  w.mesh = room(box, inset);
  add_block(w.mesh, 0.0, -0.2, 1.2, 0.3, 1.7, inset);
  return w;
}

}  // namespace

World make_cave_world(uint64_t seed) {
  World w;
  w.name = seed == 1 ? "cave" : fmt::format("cave:{}", seed);
  w.description = fmt::format(
      "procedural cave (seed {}): chamber A with the human, a rock pillar 4 m ahead, a passage into the large "
      "chamber B, chambers C and D off passages",
      seed);
  w.box = kSimBox;
  w.resolution = 0.3;
  const V3 human(0.0, -11.0, kCaveFloorZ + 1.7);
  w.human_pose = camera_pose_from_yaw(human, kHumanYaw);
  w.start_height = human.z();
  w.robot_start_box = robot_start_box_around(human, kSimBox);
  w.human_range = 10.0;
  w.human_fov_fraction = 0.4;
  const V3 lo = kSimBox.min() + V3::Constant(kInset), hi = kSimBox.max() - V3::Constant(kInset);
  w.mesh = mesh_level_set([seed](const V3& p) { return cave_field(p, seed); }, lo, hi, 0.25);
  return w;
}

const std::vector<std::string>& builtin_world_names() {
  static const std::vector<std::string> names = {
      "single_wall", "two_walls", "multiple_obstacles", "room_small_single_wall", "room_small_two_walls",
      "room_small_multiple_obstacles", "cave", "arena"};
  return names;
}

World make_builtin_world(const std::string& name) {
  World w;
  if (name == "single_wall") w = single_wall(RoomSize::kWholeBox);
  else if (name == "two_walls") w = two_walls(RoomSize::kWholeBox);
  else if (name == "multiple_obstacles") w = multiple_obstacles(RoomSize::kWholeBox);
  else if (name == "room_small_single_wall") w = single_wall(RoomSize::kSmall);
  else if (name == "room_small_two_walls") w = two_walls(RoomSize::kSmall);
  else if (name == "room_small_multiple_obstacles") w = multiple_obstacles(RoomSize::kSmall);
  else if (name == "cave") w = make_cave_world(1);
  else if (name == "arena") w = arena();
  else if (name.rfind("cave:", 0) == 0) {
    // Digits only: std::stoull would take "-1" as 2^64 - 1.
    const std::string s = name.substr(5);
    uint64_t seed = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), seed);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size()) {
      throw std::invalid_argument(
          fmt::format("bad cave seed in '{}' (expected a whole number from 0 to 18446744073709551615)", name));
    }
    w = make_cave_world(seed);
  } else {
    throw std::invalid_argument(fmt::format("unknown environment '{}' (built-in: {})", name,
                                            fmt::join(builtin_world_names(), ", ")));
  }
  w.validate();
  return w;
}

}  // namespace coexplore
