#include "coexplore/sim/ray_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "coexplore/sim/test/mesh_reference.h"

namespace coexplore {
namespace {

TriangleMesh plane_z(float z, float half = 100.0f) {
  TriangleMesh m;
  m.add_quad({-half, -half, z}, {half, -half, z}, {half, half, z}, {-half, half, z});
  return m;
}

TEST(RayScene, RayToPlaneAtKnownDistance) {
  const RayScene scene(plane_z(5.0f));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3f d(u(rng), u(rng), 0.2f + std::abs(u(rng)));
    d.normalize();
    EXPECT_NEAR(scene.cast(Eigen::Vector3f::Zero(), d), 5.0f / d.z(), 1e-4f * 5.0f / d.z());
  }
  // Away from the plane, or stopped short by tfar: no hit.
  EXPECT_TRUE(std::isinf(scene.cast(Eigen::Vector3f::Zero(), Eigen::Vector3f(0, 0, -1))));
  EXPECT_TRUE(std::isinf(scene.cast(Eigen::Vector3f::Zero(), Eigen::Vector3f(0, 0, 1), 0.0f, 4.99f)));
  EXPECT_NEAR(scene.cast(Eigen::Vector3f::Zero(), Eigen::Vector3f(0, 0, 1), 0.0f, 5.01f), 5.0f, 1e-5f);
  // tnear beyond the plane skips it.
  EXPECT_TRUE(std::isinf(scene.cast(Eigen::Vector3f::Zero(), Eigen::Vector3f(0, 0, 1), 5.5f)));
}

TEST(RayScene, BoxFromOutsideAndInside) {
  TriangleMesh m;
  m.add_box(Eigen::AlignedBox3f(Eigen::Vector3f(1, -1, -1), Eigen::Vector3f(3, 1, 1)), false);
  const RayScene scene(m);
  EXPECT_NEAR(scene.cast({0, 0, 0}, {1, 0, 0}), 1.0f, 1e-6f);
  EXPECT_NEAR(scene.cast({2, 0, 0}, {1, 0, 0}), 1.0f, 1e-6f);   // inside: the far face
  EXPECT_NEAR(scene.cast({2, 0, 0}, {0, 0, -1}), 1.0f, 1e-6f);
  EXPECT_NEAR(scene.cast({2, 0, 5}, {0, 0, -1}), 4.0f, 1e-6f);
  EXPECT_TRUE(std::isinf(scene.cast({0, 0, 0}, {-1, 0, 0})));
  EXPECT_TRUE(std::isinf(scene.cast({0, 2, 0}, {1, 0, 0})));     // passes beside the box
  EXPECT_EQ(m.boundary_edge_count(), 0);
}

TEST(RayScene, BatchModesAgreeWithSingleRays) {
  TriangleMesh m;
  m.add_box(Eigen::AlignedBox3f(Eigen::Vector3f(-5, -5, -5), Eigen::Vector3f(5, 5, 5)), true);
  m.add_box(Eigen::AlignedBox3f(Eigen::Vector3f(1, -1, -1), Eigen::Vector3f(2, 1, 1)), false);
  const RayScene scene(m);
  std::mt19937_64 rng(11);
  std::normal_distribution<float> g;
  std::vector<Eigen::Vector3f> dirs(1000 + 7);  // not a multiple of 16 or 256
  for (auto& d : dirs) d = Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized();
  const Eigen::Vector3f o(0.1f, 0.2f, 0.3f);
  std::vector<float> a(dirs.size()), b(dirs.size()), c(dirs.size());
  scene.cast_from(o, dirs, 0.0f, 6.0f, a, RayBatchMode::kSingle);
  scene.cast_from(o, dirs, 0.0f, 6.0f, b, RayBatchMode::kStream);
  scene.cast_from(o, dirs, 0.0f, 6.0f, c, RayBatchMode::kPacket16);
  int misses = 0;
  for (size_t i = 0; i < dirs.size(); ++i) {
    EXPECT_EQ(a[i], b[i]) << i;
    EXPECT_EQ(a[i], c[i]) << i;
    EXPECT_EQ(a[i], scene.cast(o, dirs[i], 0.0f, 6.0f));
    misses += std::isinf(a[i]);
  }
  EXPECT_GT(misses, 0);  // the 6 m cut-off leaves the far corners unhit
  std::vector<float> wrong(3);
  EXPECT_THROW(scene.cast_from(o, dirs, 0.0f, 6.0f, wrong), std::invalid_argument);
}

TEST(RayScene, DistanceMatchesBruteForce) {
  TriangleMesh m;
  m.add_box(Eigen::AlignedBox3f(Eigen::Vector3f(-1, -1, -1), Eigen::Vector3f(1, 2, 1)), false);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(-4.0f, 4.0f);
  for (int i = 0; i < 30; ++i) {  // random triangles, some slivers
    const Eigen::Vector3f a(u(rng), u(rng), u(rng));
    m.vertices.insert(m.vertices.end(), {a, a + Eigen::Vector3f(u(rng), u(rng), u(rng)) * 0.3f,
                                         a + Eigen::Vector3f(u(rng), u(rng), u(rng)) * 0.3f});
    const int n = int(m.vertices.size());
    m.triangles.emplace_back(n - 3, n - 2, n - 1);
  }
  const RayScene scene(m);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const double ref = testing::brute_force_distance(m, p);
    EXPECT_NEAR(scene.distance(p, 100.0), ref, 1e-12);
    const double cap = 0.5;
    const double capped = scene.distance(p, cap);
    if (ref <= cap) {
      EXPECT_NEAR(capped, ref, 1e-12);
    } else {
      EXPECT_TRUE(std::isinf(capped));
    }
  }
}

TEST(RayScene, SphereContactIsExact) {
  const double r = 0.35;
  const RayScene plane(plane_z(0.0f, 10.0f));
  for (double eps : {1e-3, 1e-6}) {
    EXPECT_TRUE(plane.sphere_contact({0.3, -0.7, r - eps}, r)) << eps;
    EXPECT_FALSE(plane.sphere_contact({0.3, -0.7, r + eps}, r)) << eps;
    EXPECT_TRUE(plane.sphere_contact({0.3, -0.7, -(r - eps)}, r)) << eps;  // both sides
  }
  // Near a box corner the closest point is the vertex.
  TriangleMesh m;
  m.add_box(Eigen::AlignedBox3f(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 1, 1)), false);
  const RayScene box(m);
  const Eigen::Vector3d dir = Eigen::Vector3d(1, 1, 1).normalized();
  const Eigen::Vector3d corner(1, 1, 1);
  EXPECT_TRUE(box.sphere_contact(corner + dir * (r - 1e-6), r));
  EXPECT_FALSE(box.sphere_contact(corner + dir * (r + 1e-6), r));
  EXPECT_NEAR(box.distance(corner + dir * 0.5, 1.0), 0.5, 1e-7);
  // Near an edge: the distance to the edge line.
  const Eigen::Vector3d side = Eigen::Vector3d(1, -1, 0).normalized();
  EXPECT_TRUE(box.sphere_contact(Eigen::Vector3d(1, 0, 0.5) + side * (r - 1e-6), r));
  EXPECT_FALSE(box.sphere_contact(Eigen::Vector3d(1, 0, 0.5) + side * (r + 1e-6), r));
  // Inside a solid box but far from its faces: not a contact (surface distance).
  TriangleMesh big;
  big.add_box(Eigen::AlignedBox3f(Eigen::Vector3f(-5, -5, -5), Eigen::Vector3f(5, 5, 5)), true);
  EXPECT_FALSE(RayScene(big).sphere_contact({0, 0, 0}, r));
  EXPECT_THROW(box.sphere_contact({0, 0, 0}, 0.0), std::invalid_argument);
}

TEST(RayScene, ConcurrentQueriesMatchSerial) {
  TriangleMesh m;
  m.add_box(Eigen::AlignedBox3f(Eigen::Vector3f(-5, -5, -5), Eigen::Vector3f(5, 5, 5)), true);
  m.add_box(Eigen::AlignedBox3f(Eigen::Vector3f(1, -1, -1), Eigen::Vector3f(2, 1, 1)), false);
  const RayScene scene(m);
  std::mt19937_64 rng(2);
  std::normal_distribution<float> g;
  std::vector<Eigen::Vector3f> dirs(4096);
  for (auto& d : dirs) d = Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized();
  std::vector<float> serial(dirs.size());
  scene.cast_from(Eigen::Vector3f::Zero(), dirs, 0.0f, 100.0f, serial);
  const double serial_d = scene.distance({0.5, 0.5, 0.5}, 10.0);
  std::vector<std::vector<float>> out(4, std::vector<float>(dirs.size()));
  std::vector<double> dist(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 20; ++rep) {
        scene.cast_from(Eigen::Vector3f::Zero(), dirs, 0.0f, 100.0f, out[t]);
        dist[t] = scene.distance({0.5, 0.5, 0.5}, 10.0);
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) {
    EXPECT_EQ(out[t], serial);
    EXPECT_EQ(dist[t], serial_d);
  }
}

TEST(RayScene, RejectsBadMeshes) {
  EXPECT_THROW(RayScene(TriangleMesh{}), std::invalid_argument);
  TriangleMesh bad = plane_z(0.0f);
  bad.triangles.emplace_back(0, 1, 7);
  EXPECT_THROW(RayScene{bad}, std::invalid_argument);
  TriangleMesh nan = plane_z(0.0f);
  nan.vertices[0].x() = NAN;
  EXPECT_THROW(RayScene{nan}, std::invalid_argument);
}

}  // namespace
}  // namespace coexplore
