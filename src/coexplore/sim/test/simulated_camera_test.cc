#include "coexplore/sim/simulated_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "coexplore/sensor/frames.h"

namespace coexplore {
namespace {

// A wall x = d, facing a camera at the origin looking along +x.
RayScene wall_scene(float d) {
  TriangleMesh m;
  m.add_quad({d, 50, -50}, {d, -50, -50}, {d, -50, 50}, {d, 50, 50});
  return RayScene(m);
}

const Eigen::Isometry3d kPose = camera_pose_from_yaw(Eigen::Vector3d::Zero(), 0.0);

TEST(SimulatedCamera, WallDepthIsAnalyticForEveryPixel) {
  const DepthCamera cam = DepthCamera::D455(5.0, 2);
  const SimulatedCamera sim(cam);
  const RayScene scene = wall_scene(3.0f);
  const DepthImage img = sim.render_depth(scene, kPose);
  ASSERT_EQ(img.width, 848);
  int used = 0;
  for (int v = 0; v < img.height; ++v) {
    for (int u = 0; u < img.width; ++u) {
      if (u % 2 == 0 && v % 2 == 0) {
        EXPECT_NEAR(img.at(u, v), 3.0f, 2e-5f) << u << "," << v;
        ++used;
      } else {
        EXPECT_EQ(img.at(u, v), 0.0f);
      }
    }
  }
  EXPECT_EQ(used, 424 * 240);
  CaptureStats st;
  const auto pts = sim.capture(scene, kPose, 0, &st);
  ASSERT_EQ(pts.size(), sim.ray_count());
  EXPECT_EQ(st.returns, 424 * 240);
  for (const auto& p : pts) EXPECT_NEAR(p.x(), 3.0f, 2e-5f);
  // The point cloud is what DepthCamera would make of the rendered image.
  const auto ref = cam.depth_to_points(img, kPose, NoReturnPolicy::kMaxRange);
  ASSERT_EQ(ref.size(), pts.size());
  for (size_t i = 0; i < pts.size(); ++i) EXPECT_LT((ref[i] - pts[i]).norm(), 1e-4f);
}

TEST(SimulatedCamera, RaysAreTheCamerasUnitRays) {
  const DepthCamera cam = DepthCamera::D455(5.0, 4);
  const SimulatedCamera sim(cam);
  const auto rays = cam.unit_rays();
  ASSERT_EQ(rays.size(), sim.ray_count());
  // Rotated into a yaw-0 world frame: camera z is world x.
  const RayScene scene = wall_scene(2.0f);
  const auto pts = sim.capture(scene, kPose);
  for (size_t i = 0; i < rays.size(); i += 97) {
    const Eigen::Vector3f expect = kPose.linear().cast<float>() * rays[i] * (2.0f / rays[i].z());
    EXPECT_LT((pts[i] - expect).norm(), 1e-4f);
  }
}

TEST(SimulatedCamera, NoiseStatisticsAndDeterminism) {
  SimCameraOptions opt;
  opt.noise_stddev = 0.05;
  const SimulatedCamera sim(DepthCamera::D455(5.0, 2), opt);
  const RayScene scene = wall_scene(3.0f);
  const DepthImage img = sim.render_depth(scene, kPose, 42);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int v = 0; v < img.height; v += 2) {
    for (int u = 0; u < img.width; u += 2) {
      const double e = img.at(u, v) - 3.0;
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::abs(mean), 4 * 0.05 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.05, 0.05 * 0.02);
  EXPECT_EQ(sim.capture(scene, kPose, 7), sim.capture(scene, kPose, 7));
  EXPECT_NE(sim.capture(scene, kPose, 7), sim.capture(scene, kPose, 8));
  EXPECT_EQ(sim.render_depth(scene, kPose, 42).depth, img.depth);
}

TEST(SimulatedCamera, NoReturnPolicy) {
  const DepthCamera cam = DepthCamera::D455(5.0, 4);
  const RayScene far_wall = wall_scene(6.0f);  // beyond max range: no return anywhere
  SimCameraOptions opt;
  opt.no_return = NoReturnPolicy::kMaxRange;
  CaptureStats st;
  const auto pts = SimulatedCamera(cam, opt).capture(far_wall, kPose, 0, &st);
  ASSERT_EQ(pts.size(), SimulatedCamera(cam).ray_count());
  EXPECT_EQ(st.returns, 0);
  EXPECT_EQ(st.no_return, static_cast<int64_t>(pts.size()));
  for (const auto& p : pts) EXPECT_NEAR(p.norm(), 5.0 * 1.01 + 1e-3, 1e-4);
  opt.no_return = NoReturnPolicy::kIgnore;
  EXPECT_TRUE(SimulatedCamera(cam, opt).capture(far_wall, kPose).empty());
  // A wall inside range in part of the view: only those pixels return. The
  // quad covers y in [0, 50] only (world y = left of a yaw-0 camera).
  TriangleMesh half;
  half.add_quad({3, 50, -50}, {3, 0, -50}, {3, 0, 50}, {3, 50, 50});
  const RayScene half_scene(half);
  const auto some = SimulatedCamera(cam, opt).capture(half_scene, kPose, 0, &st);
  EXPECT_GT(st.returns, 0);
  EXPECT_GT(st.no_return, 0);
  EXPECT_EQ(some.size(), static_cast<size_t>(st.returns));
  for (const auto& p : some) EXPECT_GE(p.y(), -1e-4f);
  // The depth image shows those pixels as 0, so depth_to_points agrees.
  const DepthImage img = SimulatedCamera(cam, opt).render_depth(half_scene, kPose);
  EXPECT_EQ(cam.depth_to_points(img, kPose, NoReturnPolicy::kIgnore).size(), some.size());
}

TEST(SimulatedCamera, ReturnsCloserThanMinRangeAreDropped) {
  const DepthCamera cam = DepthCamera::D455(5.0, 4, 0.5);
  CaptureStats st;
  const auto pts = SimulatedCamera(cam).capture(wall_scene(0.3f), kPose, 0, &st);
  EXPECT_TRUE(pts.empty());
  EXPECT_EQ(st.too_close, st.rays);
}

TEST(SimulatedCamera, ExtraDownsamplingSpansTheWholeImage) {
  const DepthCamera cam = DepthCamera::D455(5.0, 2);
  SimCameraOptions opt;
  opt.extra_downsample = 3;
  const SimulatedCamera coarse(cam, opt), exact(cam);
  // ceil((n - 1) / 3) + 1 pixels per axis of the n = 424 x 240 used ones,
  // spread from the first pixel of the image to the last.
  EXPECT_EQ(coarse.ray_count(), size_t(423 / 3 + 1) * size_t((239 + 2) / 3 + 1));
  EXPECT_EQ(coarse.pixel(0), Eigen::Vector2i(0, 0));
  EXPECT_EQ(coarse.pixel(coarse.ray_count() - 1), Eigen::Vector2i(847, 479));
  const RayScene scene = wall_scene(3.0f);
  const auto a = coarse.capture(scene, kPose);
  // Each ray is the camera's ray through its pixel: on the wall at z = 3 it
  // lands where back-projection puts that pixel.
  for (size_t i = 0; i < coarse.ray_count(); i += 13) {
    const Eigen::Vector2i px = coarse.pixel(i);
    const Eigen::Vector3d expect = kPose * cam.back_project(px.x(), px.y(), 3.0);
    EXPECT_LT((a[i].cast<double>() - expect).norm(), 1e-4) << px.transpose();
  }
  (void)exact;
  opt.extra_downsample = 0;
  EXPECT_THROW(SimulatedCamera(cam, opt), std::invalid_argument);
  opt.extra_downsample = 1;
  opt.noise_stddev = -1;
  EXPECT_THROW(SimulatedCamera(cam, opt), std::invalid_argument);
}

TEST(SimulatedCamera, BatchModesGiveTheSameCloud) {
  const DepthCamera cam = DepthCamera::D455(5.0, 4);
  TriangleMesh m;
  m.add_box(Eigen::AlignedBox3f(Eigen::Vector3f(-4, -4, -2), Eigen::Vector3f(4, 4, 2)), true);
  m.add_box(Eigen::AlignedBox3f(Eigen::Vector3f(1, -0.5f, -1), Eigen::Vector3f(1.5f, 0.5f, 1)), false);
  const RayScene scene(m);
  const Eigen::Isometry3d pose = camera_pose_from_yaw(Eigen::Vector3d(0.2, 0.1, 0.3), 0.3);
  SimCameraOptions opt;
  opt.noise_stddev = 0.01;
  std::vector<std::vector<Eigen::Vector3f>> clouds;
  for (auto mode : {RayBatchMode::kSingle, RayBatchMode::kStream, RayBatchMode::kPacket16}) {
    opt.batch_mode = mode;
    clouds.push_back(SimulatedCamera(cam, opt).capture(scene, pose, 5));
  }
  EXPECT_EQ(clouds[0], clouds[1]);
  EXPECT_EQ(clouds[0], clouds[2]);
}

}  // namespace
}  // namespace coexplore
