#include "coexplore/sim/world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "coexplore/map/grid_geometry.h"
#include "coexplore/map/roi_frustum.h"
#include "coexplore/sim/cave.h"
#include "coexplore/sim/ray_scene.h"

namespace coexplore {
namespace {

class BuiltinWorld : public ::testing::TestWithParam<std::string> {};

// Normal of the triangle a ray hit first, by brute force over the mesh.
bool hit_front_face(const TriangleMesh& m, const RayScene& scene, const Eigen::Vector3f& o,
                    const Eigen::Vector3f& d) {
  const float t = scene.cast(o, d);
  const Eigen::Vector3f p = o + d * t;
  // The triangle containing p: the one at (near) zero distance with the most
  // ray-facing normal, to be robust at shared edges.
  double best = 1e30;
  float facing = 0;
  for (const auto& tri : m.triangles) {
    const Eigen::Vector3f a = m.vertices[tri[0]], b = m.vertices[tri[1]], c = m.vertices[tri[2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.norm() < 1e-12f) continue;
    const double dist = (closest_point_on_triangle(p.cast<double>(), a.cast<double>(), b.cast<double>(),
                                                   c.cast<double>()) -
                         p.cast<double>())
                            .norm();
    const float f = -n.normalized().dot(d);
    if (dist < best - 1e-5 || (std::abs(dist - best) <= 1e-5 && f < facing)) {
      best = dist;
      facing = f;
    }
  }
  return facing > 0;
}

TEST_P(BuiltinWorld, ValidClosedAndPlacedAsThePaperDescribes) {
  const World w = load_world(GetParam());
  ASSERT_NO_THROW(w.validate());
  EXPECT_EQ(w.name, GetParam());
  const RayScene scene(w.mesh);
  const Eigen::Vector3d human = w.human_position();
  // The mesh lies inside the map box; the human stands clear of it.
  const Eigen::AlignedBox3f mb = w.mesh.bounds();
  EXPECT_TRUE(w.box.contains(mb.min().cast<double>()) && w.box.contains(mb.max().cast<double>()));
  EXPECT_GT(scene.distance(human, 10.0), GetParam() == "arena" ? 0.3 : 0.5);  // arena: 0.4 m to its ceiling
  EXPECT_EQ(w.mesh.boundary_edge_count(), 0);
  // Closed: rays from the human and from the start box all hit, at distances
  // inside the box diagonal, the first hit seen from the free side.
  std::mt19937_64 rng(9);
  std::normal_distribution<float> g;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const float diag = float(w.box.diagonal().norm());
  int escaped = 0, back_faces = 0;
  std::vector<Eigen::Vector3f> origins{human.cast<float>()};
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d p = w.robot_start_box.min() +
                              (w.robot_start_box.max() - w.robot_start_box.min()).cwiseProduct(
                                  Eigen::Vector3d(u(rng), u(rng), 0.0));
    if (scene.distance(p, 0.3) == std::numeric_limits<double>::infinity()) origins.push_back(p.cast<float>());
  }
  for (const auto& o : origins) {
    std::vector<Eigen::Vector3f> dirs(2000);
    for (auto& d : dirs) d = Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized();
    std::vector<float> t(dirs.size());
    scene.cast_from(o, dirs, 0.0f, 2 * diag, t);
    for (float ti : t) escaped += !(ti < diag);
  }
  for (int i = 0; i < 40; ++i) {  // orientation spot checks (brute force, so few)
    back_faces += !hit_front_face(w.mesh, scene, human.cast<float>(),
                                  Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized());
  }
  EXPECT_EQ(escaped, 0);
  EXPECT_EQ(back_faces, 0);  // so the human is in free space, not inside an obstacle
  // The robot start box: 4 x 4 m around the human (clipped only in the arena),
  // at the human's height, mostly collision-free for a 0.3 m robot.
  EXPECT_NEAR(w.robot_start_box.min().z(), human.z(), 1e-12);
  EXPECT_NEAR(w.robot_start_box.max().z(), w.start_height, 1e-12);
  EXPECT_TRUE(w.robot_start_box.contains(human));
  if (GetParam() != "arena") {
    EXPECT_NEAR(w.robot_start_box.sizes().x(), 4.0, 1e-9);
    EXPECT_NEAR(w.robot_start_box.sizes().y(), 4.0, 1e-9);
  }
  int clear = 0;
  const int samples = 400;
  const double radius = GetParam() == "arena" ? 0.2 : 0.3;
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector3d p = w.robot_start_box.min() +
                              (w.robot_start_box.max() - w.robot_start_box.min()).cwiseProduct(
                                  Eigen::Vector3d(u(rng), u(rng), 0.0));
    clear += !scene.sphere_contact(p, radius);
  }
  EXPECT_GT(clear, samples * 8 / 10);
  // Part of the ROI is occluded from the human: ROI cells behind the first hit.
  const DepthCamera head = DepthCamera::D455(w.human_range, 4);
  const RoiFrustum roi(head, w.human_pose, w.human_range, w.human_fov_fraction);
  const GridGeometry grid(w.box.min(), w.box.max(), w.resolution);
  int64_t in_roi = 0, hidden = 0;
  const Eigen::AlignedBox3d rb = roi.bounds().intersection(w.box);
  const CellIndex c0 = grid.cell_of(rb.min()), c1 = grid.cell_of(rb.max());
  for (int z = std::max(0, c0.z()); z <= std::min(c1.z(), grid.dims().z() - 1); ++z) {
    for (int y = std::max(0, c0.y()); y <= std::min(c1.y(), grid.dims().y() - 1); ++y) {
      for (int x = std::max(0, c0.x()); x <= std::min(c1.x(), grid.dims().x() - 1); ++x) {
        const Eigen::Vector3d c = grid.center(CellIndex(x, y, z));
        if (!roi.contains(c)) continue;
        ++in_roi;
        const Eigen::Vector3d d = c - human;
        const float first = scene.cast(human.cast<float>(), d.normalized().cast<float>());
        hidden += first < float(d.norm()) - 1e-3f;
      }
    }
  }
  ASSERT_GT(in_roi, 100);
  const double hidden_fraction = double(hidden) / double(in_roi);
  EXPECT_GT(hidden_fraction, 0.3) << hidden << " of " << in_roi;
  EXPECT_LT(hidden_fraction, 1.0);  // the human sees the near part
}

TEST_P(BuiltinWorld, RobotStartsAreFreeAndSeeded) {
  const World w = load_world(GetParam());
  const RayScene scene(w.mesh);
  const double radius = GetParam() == "arena" ? 0.2 : 0.3;
  for (uint64_t seed = 0; seed < 30; ++seed) {
    const Eigen::Vector3d p = sample_robot_start(w, scene, radius, seed);
    EXPECT_EQ(p, sample_robot_start(w, scene, radius, seed));
    EXPECT_GE(scene.distance(p, 10.0), radius);
    EXPECT_TRUE(w.robot_start_box.contains(p));
    EXPECT_DOUBLE_EQ(p.z(), w.start_height);
  }
  EXPECT_NE(sample_robot_start(w, scene, radius, 1), sample_robot_start(w, scene, radius, 2));
  EXPECT_THROW(sample_robot_start(w, scene, 50.0, 1, 20), std::runtime_error);
}

INSTANTIATE_TEST_SUITE_P(All, BuiltinWorld, ::testing::ValuesIn(builtin_world_names()));

TEST(Worlds, SmallRoomsHoldTheSameObstaclesInA16By20By5Room) {
  for (const char* layout : {"single_wall", "two_walls", "multiple_obstacles"}) {
    const World whole = load_world(layout), small = load_world(std::string("room_small_") + layout);
    // The room is the mesh's first box (8 vertices); the obstacles follow, unchanged.
    ASSERT_EQ(whole.mesh.vertices.size(), small.mesh.vertices.size()) << layout;
    EXPECT_TRUE(std::equal(whole.mesh.vertices.begin() + 8, whole.mesh.vertices.end(),
                           small.mesh.vertices.begin() + 8))
        << layout;
    EXPECT_EQ(whole.mesh.triangles, small.mesh.triangles) << layout;  // the same faces, room first
    Eigen::AlignedBox3f room;
    for (size_t k = 0; k < 8; ++k) room.extend(small.mesh.vertices[k]);
    EXPECT_EQ(room.sizes(), Eigen::Vector3f(16, 20, 5)) << layout;
    EXPECT_FLOAT_EQ(room.min().z(), 0.15f) << layout;  // the same floor as the whole-box room
    EXPECT_TRUE(room.contains(small.robot_start_box.min().cast<float>()) &&
                room.contains(small.robot_start_box.max().cast<float>()))
        << layout;
    // The map box, the human and the start box are the paper's, as in the whole-box world.
    EXPECT_EQ(small.box.min(), whole.box.min());
    EXPECT_EQ(small.box.max(), whole.box.max());
    EXPECT_EQ(small.human_pose.matrix(), whole.human_pose.matrix());
    EXPECT_EQ(small.robot_start_box.min(), whole.robot_start_box.min());
    EXPECT_EQ(small.robot_start_box.max(), whole.robot_start_box.max());
  }
}

TEST(Worlds, ObstaclesLeaveFlyableGaps) {
  // Every pair of obstacle blocks in the room worlds is at least 2 m apart
  // (checked on the blocks' corner boxes, which are the solids added).
  for (const char* name : {"two_walls", "multiple_obstacles"}) {
    const World w = load_world(name);
    std::vector<Eigen::AlignedBox3f> blocks;
    for (size_t v = 8; v + 8 <= w.mesh.vertices.size(); v += 8) {
      Eigen::AlignedBox3f b;
      for (size_t k = 0; k < 8; ++k) b.extend(w.mesh.vertices[v + k]);
      blocks.push_back(b);
    }
    ASSERT_GE(blocks.size(), 2u) << name;
    for (size_t i = 0; i < blocks.size(); ++i) {
      for (size_t j = i + 1; j < blocks.size(); ++j) {
        const Eigen::Vector3f gap = (blocks[i].min() - blocks[j].max())
                                        .cwiseMax(blocks[j].min() - blocks[i].max())
                                        .cwiseMax(Eigen::Vector3f::Zero());
        EXPECT_GE(gap.head<2>().norm(), 2.0f) << name << " blocks " << i << ", " << j;
      }
    }
  }
}

TEST(Worlds, CaveIsDeterministicInItsSeed) {
  const World a = make_cave_world(5), b = make_cave_world(5), c = make_cave_world(6);
  EXPECT_EQ(a.mesh.vertices, b.mesh.vertices);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_NE(a.mesh.vertices, c.mesh.vertices);
  EXPECT_EQ(a.name, "cave:5");
  EXPECT_EQ(load_world("cave:5").mesh.vertices, a.mesh.vertices);
}

// The noise's construction, from its own parts: lattice values in [-1, 1]
// blended with the smoothstep weight 3t^2 - 2t^3, octaves halving in amplitude
// and wavelength, normalised by the amplitudes' sum.
TEST(Worlds, FractalNoiseIsSmoothstepBlendedLatticeValues) {
  const double w = 4.0;
  const Eigen::Vector3d a = Eigen::Vector3d(2, 3, -1) * w, b = Eigen::Vector3d(3, 3, -1) * w;
  const double fa = fractal_noise(a, 3, w, 1), fb = fractal_noise(b, 3, w, 1);
  EXPECT_NE(fa, fb);
  for (double t : {0.25, 0.5, 0.9}) {
    const double s = t * t * (3 - 2 * t);
    EXPECT_NEAR(fractal_noise(a + t * (b - a), 3, w, 1), (1 - s) * fa + s * fb, 1e-12) << t;
  }
  // Two octaves: (v(p / w) + v(2 p / w) / 2) / 1.5, the second octave on seed + 1000003.
  const Eigen::Vector3d p(1.3, 2.7, -0.4);
  EXPECT_NEAR(fractal_noise(p, 3, w, 2), (fractal_noise(p, 3, w, 1) + 0.5 * fractal_noise(p, 3 + 1000003, w / 2, 1)) / 1.5,
              1e-12);
  // In [-1, 1] and seed-dependent everywhere sampled.
  int differ = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d q(0.37 * i, -0.61 * i, 0.13 * i);
    const double v = fractal_noise(q, 3, 2.0, 3);
    EXPECT_LE(std::abs(v), 1.0) << i;
    differ += v != fractal_noise(q, 4, 2.0, 3);
  }
  EXPECT_GE(differ, 190);
}

TEST(Worlds, LevelSetOfASphereIsClosedAndRound) {
  const TriangleMesh m =
      mesh_level_set([](const Eigen::Vector3d& p) { return p.norm() - 2.0; }, Eigen::Vector3d::Constant(-3),
                     Eigen::Vector3d::Constant(3), 0.2);
  EXPECT_EQ(m.boundary_edge_count(), 0);
  for (const auto& v : m.vertices) EXPECT_NEAR(v.norm(), 2.0f, 0.05f);
  // Faces point to free space (the inside).
  const RayScene s(m);
  EXPECT_NEAR(s.cast(Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitX()), 2.0f, 0.05f);
}

TEST(Worlds, UnknownNamesAreOneLineErrors) {
  try {
    load_world("moon_base");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("moon_base"), std::string::npos);
    EXPECT_NE(msg.find("single_wall"), std::string::npos);
    EXPECT_EQ(msg.find('\n'), std::string::npos);
  }
  // Seeds are digits only: -1 must not wrap to 2^64 - 1, nor a sign or space pass.
  for (const char* bad : {"cave:x1", "cave:", "cave:-1", "cave:+1", "cave: 1", "cave:1 ", "cave:18446744073709551616"}) {
    try {
      load_world(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("bad cave seed in '") + bad + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(Worlds, HumanFacesTheAreaOfInterest) {
  for (const auto& name : builtin_world_names()) {
    const World w = load_world(name);
    // Level head camera looking along +y, the room's long free side.
    EXPECT_NEAR(w.human_yaw(), M_PI / 2, 1e-9) << name;
    EXPECT_NEAR(w.human_pose.linear().col(2).z(), 0.0, 1e-12) << name;
    const Eigen::Vector3d ahead = w.human_position() + Eigen::Vector3d(0, 3, 0);
    EXPECT_TRUE(w.box.contains(ahead)) << name;
  }
}

}  // namespace
}  // namespace coexplore
