// The pinhole depth camera: FoV and intrinsics, projection round trips,
// depth image <-> points, no-return and range policies, downsampling.
#include "coexplore/sensor/depth_camera.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "coexplore/sensor/frames.h"

namespace coexplore {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(DepthCamera, D455FovAndIntrinsics) {
  const DepthCamera cam = DepthCamera::D455(5.0, 2);
  const Intrinsics& k = cam.intrinsics();
  EXPECT_EQ(k.width, 848);
  EXPECT_EQ(k.height, 480);
  EXPECT_NEAR(cam.hfov(), 87.0 * kDeg, 1e-12);
  EXPECT_NEAR(cam.vfov(), 58.0 * kDeg, 1e-12);
  EXPECT_NEAR(k.fx, 424.0 / std::tan(43.5 * kDeg), 1e-9);
  EXPECT_NEAR(k.cx, 423.5, 1e-12);
  EXPECT_NEAR(k.cy, 239.5, 1e-12);
  EXPECT_EQ(cam.max_range(), 5.0);
  EXPECT_EQ(cam.cols(), 424);
  EXPECT_EQ(cam.rows(), 240);
  EXPECT_EQ(cam.unit_rays().size(), 424u * 240u);
  const DepthCamera human = DepthCamera::D455(10.0, 4);
  EXPECT_EQ(human.unit_rays().size(), 212u * 120u);
  EXPECT_EQ(DepthCamera::D455(5.0, 3).unit_rays().size(), 283u * 160u);  // ceil(848/3) x 480/3
}

TEST(DepthCamera, FovFromIntrinsicsRoundTrip) {
  Intrinsics k{640, 480, 500.0, 510.0, 319.5, 239.5};
  const DepthCamera cam(k, 0.2, 6.0);
  const DepthCamera again = DepthCamera::FromFov(640, 480, cam.hfov(), cam.vfov(), 0.2, 6.0);
  EXPECT_NEAR(again.intrinsics().fx, 500.0, 1e-9);
  EXPECT_NEAR(again.intrinsics().fy, 510.0, 1e-9);
  // An off-centre principal point: the FoV is still edge to edge.
  const DepthCamera off(Intrinsics{640, 480, 500.0, 500.0, 100.0, 239.5}, 0.2, 6.0);
  EXPECT_NEAR(off.hfov(), std::atan(100.5 / 500.0) + std::atan(539.5 / 500.0), 1e-12);
}

TEST(DepthCamera, BackProjectProjectRoundTrip) {
  const DepthCamera cam = DepthCamera::D455(5.0, 1);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-0.5, 847.5), v(-0.5, 479.5), z(0.1, 8.0);
  for (int i = 0; i < 1000; ++i) {
    const double uu = u(rng), vv = v(rng), zz = z(rng);
    const Eigen::Vector3d p = cam.back_project(uu, vv, zz);
    EXPECT_NEAR(p.z(), zz, 1e-12);
    const auto px = cam.project(p);
    ASSERT_TRUE(px.has_value());
    EXPECT_NEAR(px->x(), uu, 1e-9);
    EXPECT_NEAR(px->y(), vv, 1e-9);
  }
  EXPECT_FALSE(cam.project({0.1, 0.1, 0.0}).has_value());
  EXPECT_FALSE(cam.project({0.1, 0.1, -1.0}).has_value());
  // Principal point on the optical axis; camera frame x right, y down.
  EXPECT_TRUE(cam.back_project(423.5, 239.5, 2.0).isApprox(Eigen::Vector3d(0, 0, 2)));
  EXPECT_GT(cam.back_project(800, 239.5, 1.0).x(), 0.0);
  EXPECT_GT(cam.back_project(423.5, 470, 1.0).y(), 0.0);
}

TEST(DepthCamera, UnitRaysAreUnitAndInOrder) {
  const DepthCamera cam = DepthCamera::FromFov(9, 5, 1.0, 0.6, 0.1, 5.0, 2);  // cols 5, rows 3
  const auto rays = cam.unit_rays();
  ASSERT_EQ(rays.size(), 15u);
  for (const auto& r : rays) EXPECT_NEAR(r.norm(), 1.0f, 1e-6f);
  // Row-major over used pixels (u, v) = (0,0), (2,0), ... (8,4).
  const Eigen::Vector3d last = cam.back_project(8, 4, 1.0).normalized();
  EXPECT_TRUE(rays.back().cast<double>().isApprox(last, 1e-6));
  EXPECT_TRUE(rays[1].cast<double>().isApprox(cam.back_project(2, 0, 1.0).normalized(), 1e-6));
}

DepthImage random_depth(const DepthCamera& cam, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> z(0.5f, 4.0f);
  const Intrinsics& k = cam.intrinsics();
  DepthImage img{k.width, k.height, std::vector<float>(size_t(k.width) * k.height)};
  for (auto& d : img.depth) d = z(rng);
  return img;
}

TEST(DepthCamera, DepthImageToPointsAndBack) {
  const DepthCamera cam = DepthCamera::FromFov(160, 120, 1.4, 1.0, 0.1, 5.0, 1);
  const DepthImage img = random_depth(cam, 2);
  const Eigen::Isometry3d pose = camera_pose_from_yaw({1.0, -2.0, 0.5}, 0.8);
  const auto world = cam.depth_to_points(img, pose, NoReturnPolicy::kIgnore);
  ASSERT_EQ(world.size(), img.depth.size());
  std::vector<Eigen::Vector3f> camera;
  for (const auto& p : world) camera.push_back((pose.inverse() * p.cast<double>()).cast<float>());
  const DepthImage back = cam.points_to_depth(camera);
  for (size_t i = 0; i < img.depth.size(); ++i) EXPECT_NEAR(back.depth[i], img.depth[i], 1e-5f) << i;
}

TEST(DepthCamera, DownsampledPoints) {
  const DepthCamera cam = DepthCamera::D455(5.0, 2);
  const DepthImage img = random_depth(cam, 3);
  const auto pts = cam.depth_to_points(img, Eigen::Isometry3d::Identity(), NoReturnPolicy::kIgnore);
  EXPECT_EQ(pts.size(), 424u * 240u);
  // The second point is pixel (2, 0).
  const Eigen::Vector3d expect = cam.back_project(2, 0, img.at(2, 0));
  EXPECT_TRUE(pts[1].cast<double>().isApprox(expect, 1e-6));
}

TEST(DepthCamera, NoReturnPoliciesAndMinRange) {
  const DepthCamera cam = DepthCamera::FromFov(4, 2, 1.0, 0.5, 0.5, 3.0, 1);
  DepthImage img{4, 2, {0.0f, 2.0f, NAN, 0.2f, 7.0f, INFINITY, 1.0f, -1.0f}};
  const auto ignore = cam.depth_to_points(img, Eigen::Isometry3d::Identity(), NoReturnPolicy::kIgnore);
  // Kept: 2.0, 7.0 (beyond max range: kept for the integrator to truncate), 1.0.
  // Dropped: 0, NaN, inf, negative (no return) and 0.2 (closer than min range).
  ASSERT_EQ(ignore.size(), 3u);
  EXPECT_NEAR(ignore[0].z(), 2.0f, 1e-6f);
  EXPECT_NEAR(ignore[1].z(), 7.0f, 1e-6f);
  const auto clear = cam.depth_to_points(img, Eigen::Isometry3d::Identity(), NoReturnPolicy::kMaxRange);
  ASSERT_EQ(clear.size(), 7u);  // + 4 no-return rays (0, NaN, inf, negative)
  int beyond = 0;
  for (const auto& p : clear) {
    ASSERT_TRUE(p.allFinite());
    beyond += p.norm() > cam.max_range();
  }
  EXPECT_EQ(beyond, 5);  // four no-return rays and the 7 m return
  // A no-return ray points along its pixel's direction.
  const Eigen::Vector3d dir0 = cam.back_project(0, 0, 1.0).normalized();
  EXPECT_TRUE(clear[0].cast<double>().normalized().isApprox(dir0, 1e-6));
}

TEST(DepthCamera, BadArgumentsThrowNamingTheValue) {
  auto msg = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "<no exception>";
  };
  EXPECT_NE(msg([] { DepthCamera(Intrinsics{0, 480, 400, 400, 1, 1}, 0.1, 5); }).find("0x480"), std::string::npos);
  EXPECT_NE(msg([] { DepthCamera(Intrinsics{640, 480, -3, 400, 1, 1}, 0.1, 5); }).find("-3"), std::string::npos);
  EXPECT_NE(msg([] { DepthCamera(Intrinsics{640, 480, 400, 400, 1, 1}, 2.0, 1.0); }).find("[2, 1]"), std::string::npos);
  EXPECT_NE(msg([] { DepthCamera(Intrinsics{640, 480, 400, 400, 1, 1}, -0.1, 1.0); }).find("-0.1"), std::string::npos);
  EXPECT_NE(msg([] { DepthCamera(Intrinsics{640, 480, 400, 400, NAN, 1}, 0.1, 1.0); }).find("principal"),
            std::string::npos);
  EXPECT_NE(msg([] { DepthCamera::D455(5.0, 0); }).find("got 0"), std::string::npos);
  EXPECT_NE(msg([] { DepthCamera::FromFov(640, 480, 0.0, 1.0, 0.1, 5); }).find("0 x 1"), std::string::npos);
  EXPECT_NE(msg([] { DepthCamera::FromFov(640, 480, 1.0, M_PI, 0.1, 5); }).find("field of view"), std::string::npos);
  EXPECT_NE(msg([] { DepthCamera::FromFov(-5, 480, 1.0, 1.0, 0.1, 5); }).find("-5x480"), std::string::npos);
  const DepthCamera cam = DepthCamera::D455(5.0, 2);
  EXPECT_THROW(cam.depth_to_points(DepthImage{10, 10, std::vector<float>(100)}, Eigen::Isometry3d::Identity(),
                                   NoReturnPolicy::kIgnore),
               std::invalid_argument);
}

TEST(Frames, CameraLooksAlongBodyX) {
  const Eigen::Isometry3d pose = camera_pose_from_yaw({1, 2, 3}, M_PI / 2);
  // Camera z (forward) -> body x -> world +y at yaw 90 degrees; camera y (down) -> world -z.
  EXPECT_TRUE((pose.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE((pose.linear() * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE((pose.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE(pose.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_NEAR(body_R_camera().determinant(), 1.0, 1e-12);
}

}  // namespace
}  // namespace coexplore
