// The ROI pyramid: analytic volume, the two-tetrahedra test against the
// half-space test, and which cells mark_roi marks.
#include "coexplore/map/roi_frustum.h"
#include "coexplore/map/test/roi_reference.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <stdexcept>

#include "coexplore/sensor/frames.h"

namespace coexplore {
namespace {

// Pyramid of height `range` over the central window: (p w / fx range) x (p h / fy range).
double analytic_volume(const DepthCamera& cam, double range, double p) {
  const Intrinsics& k = cam.intrinsics();
  const double W = p * k.width / k.fx * range, H = p * k.height / k.fy * range;
  return W * H * range / 3.0;
}

GridGeometry grid_around(const Eigen::AlignedBox3d& b, double res, double margin) {
  Eigen::Vector3d lo = b.min().array() - margin, hi = b.max().array() + margin;
  return GridGeometry(lo, hi, res);
}

TEST(RoiFrustum, VolumeAndCellCountMatchTheAnalyticPyramid) {
  const DepthCamera cam = DepthCamera::D455(10.0, 4);
  const double range = 3.0, p = 0.4, res = 0.05;
  const Eigen::Isometry3d pose = camera_pose_from_yaw({0.3, -0.2, 1.1}, 0.7);
  const RoiFrustum f(cam, pose, range, p);
  const double vol = analytic_volume(cam, range, p);
  EXPECT_NEAR(f.measure(), vol, 1e-9 * vol);
  const GridGeometry g = grid_around(f.bounds(), res, 0.2);
  OccupancyGrid grid(g);
  const int64_t marked = mark_roi(grid, f);
  EXPECT_EQ(grid.counts().roi, marked);
  const double cells = vol / (res * res * res);
  EXPECT_NEAR(double(marked), cells, 0.03 * cells) << "volume " << vol;
  EXPECT_EQ(mark_roi(grid, f), 0);  // already marked
  // The ROI cells are unknown: one bit each.
  EXPECT_NEAR(grid.roi_entropy_bits(), double(marked), 1e-6 * marked);
  // Exactly the cells whose centre is inside.
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    ASSERT_EQ(grid.roi(i), f.contains(g.center(i))) << i;
  }
}

TEST(RoiFrustum, FullFovPyramidOnAFineGrid) {
  const DepthCamera cam = DepthCamera::FromFov(640, 480, 1.2, 0.9, 0.1, 8.0);
  const double range = 2.0, res = 0.04;
  // A generic (tilted) pose: with the far face parallel to a lattice plane the
  // count jumps by a whole layer of cells (~5% here) as the grid offset moves.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(0.11, -0.07, 0.3);
  const RoiFrustum f(cam, pose, range, 1.0);
  const double vol = 2.0 * std::tan(0.6) * range * 2.0 * std::tan(0.45) * range * range / 3.0;
  EXPECT_NEAR(f.measure(), vol, 1e-9 * vol);
  OccupancyGrid grid(grid_around(f.bounds(), res, 0.1));
  const double cells = vol / (res * res * res);
  EXPECT_NEAR(double(mark_roi(grid, f)), cells, 0.03 * cells);
}

TEST(RoiFrustum, PlanarWedgeArea) {
  const DepthCamera cam = DepthCamera::D455(10.0, 4);
  const double range = 4.0, p = 0.4, res = 0.02;
  const Eigen::Vector3d pos(0.1, 0.2, 0.05);
  const RoiFrustum f(cam, camera_pose_from_yaw(pos, -0.4), range, p, /*planar=*/true);
  const Intrinsics& k = cam.intrinsics();
  const double area = 0.5 * (p * k.width / k.fx * range) * range;
  EXPECT_NEAR(f.measure(), area, 1e-9 * area);
  const Eigen::AlignedBox3d b = f.bounds();
  const GridGeometry g = GridGeometry::Planar(b.min().head<2>().array() - 0.1, b.max().head<2>().array() + 0.1, res);
  OccupancyGrid grid(g);
  const int64_t marked = mark_roi(grid, f);
  const double cells = area / (res * res);
  EXPECT_NEAR(double(marked), cells, 0.02 * cells);
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    ASSERT_EQ(grid.roi(i), f.contains(g.center(i))) << i;
  }
}

TEST(RoiFrustum, TwoTetrahedraEqualHalfspaces) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    const DepthCamera cam = trial % 2 ? DepthCamera::D455(10.0, 1) : DepthCamera::FromFov(320, 200, 1.0, 0.6, 0.1, 9);
    const double p = 0.25 + 0.25 * trial;
    const Eigen::Isometry3d pose = camera_pose_from_yaw({u(rng), u(rng), u(rng)}, 3.0 * u(rng));
    for (bool planar : {false, true}) {
      const RoiFrustum f(cam, pose, 2.0 + trial, p, planar);
      const Eigen::AlignedBox3d b = f.bounds();
      const Eigen::Vector3d lo = b.min().array() - 0.5, span = b.sizes().array() + 1.0;
      int inside = 0, mismatch = 0;
      for (int i = 0; i < 20000; ++i) {
        Eigen::Vector3d q = lo + span.cwiseProduct(Eigen::Vector3d(u(rng) + 1, u(rng) + 1, u(rng) + 1) / 2);
        if (i % 10 == 0) {  // points on the split plane / diagonal between far corners 1 and 3
          const double s = (u(rng) + 1) / 2, t = (u(rng) + 1) / 2;
          q = f.vertices()[0] + s * (f.vertices()[1] + t * (f.vertices()[3] - f.vertices()[1]) - f.vertices()[0]);
        }
        const bool a = f.contains(q), h = testing::contains_by_halfspaces(f, q);
        inside += a;
        mismatch += a != h;
      }
      EXPECT_EQ(mismatch, 0) << "trial " << trial << " planar " << planar;
      EXPECT_GT(inside, 1000);
    }
  }
}

TEST(RoiFrustum, VerticesAndBoundaries) {
  const DepthCamera cam = DepthCamera::FromFov(100, 100, M_PI / 2, M_PI / 2, 0.1, 10);
  const RoiFrustum f(cam, Eigen::Isometry3d::Identity(), 2.0, 1.0);
  // 90 degree FoV: the far rectangle spans [-2, 2]^2 at z = 2.
  EXPECT_TRUE(f.vertices()[1].isApprox(Eigen::Vector3d(-2, -2, 2), 1e-12));
  EXPECT_TRUE(f.vertices()[3].isApprox(Eigen::Vector3d(2, 2, 2), 1e-12));
  EXPECT_TRUE(f.contains({0, 0, 0}));      // apex
  EXPECT_TRUE(f.contains({2, 2, 2}));      // far corner
  EXPECT_TRUE(f.contains({1, 0, 1}));      // on a side face
  EXPECT_TRUE(f.contains({0, 0, 2}));      // far face
  EXPECT_FALSE(f.contains({0, 0, 2.01}));
  EXPECT_FALSE(f.contains({0, 0, -0.01}));
  EXPECT_FALSE(f.contains({1.05, 0, 1}));
  const RoiFrustum half(cam, Eigen::Isometry3d::Identity(), 2.0, 0.5);
  EXPECT_FALSE(half.contains({1.5, 0, 2}));
  EXPECT_TRUE(half.contains({0.9, 0.9, 2}));
}

// A rotated pose, a non-square camera and p < 1, against corners worked out by
// hand, and the marked cells on a grid laid out by hand (not from bounds()).
TEST(RoiFrustum, RotatedNonSquareCameraHandComputedCorners) {
  // 200 x 100 pixels, fx = fy = 100, centred: the central half (p = 0.5) spans
  // u 49.5..149.5, v 24.5..74.5, i.e. x = +-2, y = +-1 at z = 4 (camera frame).
  Intrinsics k;
  k.width = 200;
  k.height = 100;
  k.fx = k.fy = 100;
  k.cx = 99.5;
  k.cy = 49.5;
  const DepthCamera cam(k, 0.1, 10.0);
  // Facing yaw 30 deg, level: forward (cos 30, sin 30, 0), right (sin 30, -cos 30, 0), down -z.
  const double r3 = std::sqrt(3.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = Eigen::Vector3d(0.5, -r3 / 2, 0);
  pose.linear().col(1) = Eigen::Vector3d(0, 0, -1);
  pose.linear().col(2) = Eigen::Vector3d(r3 / 2, 0.5, 0);
  pose.translation() = Eigen::Vector3d(1, 2, 3);
  const RoiFrustum f(cam, pose, 4.0, 0.5);
  const std::array<Eigen::Vector3d, 5> expect = {
      Eigen::Vector3d(1, 2, 3),                  // apex
      Eigen::Vector3d(2 * r3, 4 + r3, 4),        // top-left: (-2, -1, 4)
      Eigen::Vector3d(2 + 2 * r3, 4 - r3, 4),    // top-right: (2, -1, 4)
      Eigen::Vector3d(2 + 2 * r3, 4 - r3, 2),    // bottom-right: (2, 1, 4)
      Eigen::Vector3d(2 * r3, 4 + r3, 2)};       // bottom-left: (-2, 1, 4)
  for (int i = 0; i < 5; ++i) EXPECT_LT((f.vertices()[i] - expect[i]).norm(), 1e-12) << i;
  EXPECT_NEAR(f.measure(), 4.0 * 2.0 * 4.0 / 3.0, 1e-12);
  EXPECT_TRUE(f.contains(Eigen::Vector3d(1 + 2 * r3, 4, 3)));           // centre of the far face
  EXPECT_FALSE(f.contains(Eigen::Vector3d(1 + 2 * r3, 4, 3) + 0.01 * Eigen::Vector3d(r3 / 2, 0.5, 0)));  // beyond it
  EXPECT_FALSE(f.contains(Eigen::Vector3d(2 * r3, 4 + r3, 4.05)));      // above the top-left corner
  // A grid over x 0..6, y 1..7, z 1..5 (holding every vertex, by the numbers above).
  const double res = 0.1;
  const GridGeometry g({0, 1, 1}, {6, 7, 5}, res);
  OccupancyGrid grid(g);
  const int64_t marked = mark_roi(grid, f);
  const double cells = f.measure() / (res * res * res);
  EXPECT_NEAR(double(marked), cells, 0.02 * cells);
  // Each marked cell's centre, in the camera frame, within the window's pyramid.
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    const Eigen::Vector3d c = pose.inverse() * g.center(i);
    const bool inside = c.z() >= 0 && c.z() <= 4 && std::abs(c.x()) <= c.z() / 2 && std::abs(c.y()) <= c.z() / 4;
    if (std::abs(std::abs(c.x()) - c.z() / 2) < 1e-9 || std::abs(std::abs(c.y()) - c.z() / 4) < 1e-9) continue;
    ASSERT_EQ(grid.roi(i), inside) << i << " at camera-frame " << c.transpose();
  }
}

TEST(RoiFrustum, BadArgumentsThrow) {
  const DepthCamera cam = DepthCamera::D455(10.0, 4);
  for (double p : {0.0, -0.3, 1.5, double(NAN)}) {
    try {
      RoiFrustum(cam, Eigen::Isometry3d::Identity(), 5.0, p);
      ADD_FAILURE() << p;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("FoV fraction"), std::string::npos);
    }
  }
  try {
    RoiFrustum(cam, Eigen::Isometry3d::Identity(), 1.5, 1.2);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1.2"), std::string::npos);
  }
  EXPECT_THROW(RoiFrustum(cam, Eigen::Isometry3d::Identity(), 0.0, 0.4), std::invalid_argument);
  EXPECT_THROW(RoiFrustum(cam, Eigen::Isometry3d::Identity(), -1.0, 0.4), std::invalid_argument);
}

TEST(RoiFrustum, FrustumOutsideTheGridMarksNothing) {
  const DepthCamera cam = DepthCamera::D455(10.0, 4);
  OccupancyGrid grid(GridGeometry({0, 0, 0}, {2, 2, 2}, 0.1));
  const RoiFrustum f(cam, camera_pose_from_yaw({10, 10, 1}, 0.0), 3.0, 0.4);
  EXPECT_EQ(mark_roi(grid, f), 0);
  EXPECT_EQ(grid.counts().roi, 0);
}

}  // namespace
}  // namespace coexplore
