#include "coexplore/sim/top_down.h"

#include <fmt/format.h>
#include <stb_image_write.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "coexplore/base/atomic_file.h"
#include "coexplore/map/roi_frustum.h"
#include "coexplore/sensor/depth_camera.h"
#include "coexplore/sim/mesh_io.h"

namespace coexplore {

namespace {

using Rgb = std::array<uint8_t, 3>;

struct Canvas {
  RgbImage& img;
  Eigen::Vector2d min;  // world xy of the image's left/bottom edge
  double scale;         // pixels per metre
  int max_row;

  Eigen::Vector2d to_px(const Eigen::Vector2d& p) const {
    return {(p.x() - min.x()) * scale, max_row + 0.5 - (p.y() - min.y()) * scale};
  }
  void set(int c, int r, const Rgb& col) {
    if (c < 0 || r < 0 || c >= img.width || r >= img.height) return;
    std::copy(col.begin(), col.end(), img.rgb.begin() + 3 * (static_cast<size_t>(r) * img.width + c));
  }
  void dot(const Eigen::Vector2d& px, double radius, const Rgb& col) {
    const int r0 = int(std::floor(px.y() - radius)), r1 = int(std::ceil(px.y() + radius));
    const int c0 = int(std::floor(px.x() - radius)), c1 = int(std::ceil(px.x() + radius));
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        if ((Eigen::Vector2d(c + 0.5, r + 0.5) - px).norm() <= radius) set(c, r, col);
      }
    }
  }
  // A line between world points, `width` pixels wide.
  void line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Rgb& col, double width = 1.5) {
    const Eigen::Vector2d pa = to_px(a), pb = to_px(b);
    const int steps = std::max(1, int(std::ceil((pb - pa).norm() * 2)));
    for (int i = 0; i <= steps; ++i) dot(pa + (pb - pa) * (double(i) / steps), 0.5 * width, col);
  }
};

}  // namespace

RgbImage render_top_down(const World& world, const RayScene& scene, double ppm, TopDownStats* stats) {
  const Eigen::Vector3d lo = world.box.min(), hi = world.box.max();
  const Eigen::Vector3d ext = hi - lo;
  if (ppm <= 0) ppm = 800.0 / std::max(ext.x(), ext.y());
  RgbImage img;
  img.width = std::max(1, int(std::ceil(ext.x() * ppm)));
  img.height = std::max(1, int(std::ceil(ext.y() * ppm)));
  img.rgb.assign(static_cast<size_t>(img.width) * img.height * 3, 0);
  Canvas cv{img, lo.head<2>(), ppm, img.height - 1};

  const double h = world.start_height;
  const Eigen::Vector3d human = world.human_position();
  const DepthCamera head = DepthCamera::D455(world.human_range, 4);
  const RoiFrustum roi(head, world.human_pose, world.human_range, world.human_fov_fraction);
  TopDownStats st;
  // Floor height map below the slice, with the ROI tinted where it crosses the
  // slice: light red where the human sees it, dark red where it is occluded.
  for (int r = 0; r < img.height; ++r) {
    for (int c = 0; c < img.width; ++c) {
      const Eigen::Vector3d p(lo.x() + (c + 0.5) / ppm, hi.y() - (r + 0.5) / ppm, h);
      const float t = scene.cast(p.cast<float>(), Eigen::Vector3f(0, 0, -1), 0.0f, float(ext.z() + 1.0));
      Rgb col{40, 40, 48};
      if (std::isfinite(t)) {
        const double depth = std::clamp(t / std::max(1e-6, h - lo.z()), 0.0, 1.0);
        const auto g = static_cast<uint8_t>(120 + 115 * depth);
        col = {g, g, g};
      }
      if (roi.contains(p)) {
        ++st.roi_pixels;
        const Eigen::Vector3d d = p - human;
        const double dist = d.norm();
        const bool hidden = dist > 1e-9 && scene.cast(human.cast<float>(), (d / dist).cast<float>(), 0.0f,
                                                      float(dist)) < float(dist) - 1e-3f;
        if (hidden) {
          ++st.roi_occluded_pixels;
          col = {uint8_t(col[0] * 0.5 + 70), uint8_t(col[1] * 0.25), uint8_t(col[2] * 0.25 + 20)};
        } else {
          col = {uint8_t(col[0] * 0.5 + 127), uint8_t(col[1] * 0.6 + 20), uint8_t(col[2] * 0.6 + 20)};
        }
      }
      cv.set(c, r, col);
    }
  }
  // Cross-section of the mesh at the slice height: the walls the robot meets.
  const TriangleMesh& m = scene.mesh();
  for (const auto& tri : m.triangles) {
    std::array<Eigen::Vector3d, 3> v;
    for (int k = 0; k < 3; ++k) v[k] = m.vertices[tri[k]].cast<double>();
    std::vector<Eigen::Vector2d> cut;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d &a = v[k], &b = v[(k + 1) % 3];
      if ((a.z() - h) * (b.z() - h) < 0) {
        const double s = (h - a.z()) / (b.z() - a.z());
        cut.push_back((a + s * (b - a)).head<2>());
      }
    }
    if (cut.size() == 2) cv.line(cut[0], cut[1], {10, 10, 10}, 2.0);
  }
  // The ROI pyramid's outline (edges projected onto the floor plane).
  const auto& rv = roi.vertices();
  const Rgb red{220, 30, 30};
  for (int k = 1; k <= 4; ++k) {
    cv.line(rv[0].head<2>(), rv[k].head<2>(), red, 1.5);
    cv.line(rv[k].head<2>(), rv[k % 4 + 1].head<2>(), red, 1.5);
  }
  // Robot start box.
  const Eigen::Vector2d s0 = world.robot_start_box.min().head<2>(), s1 = world.robot_start_box.max().head<2>();
  const Rgb green{20, 170, 60};
  cv.line(s0, {s1.x(), s0.y()}, green, 2.0);
  cv.line({s1.x(), s0.y()}, s1, green, 2.0);
  cv.line(s1, {s0.x(), s1.y()}, green, 2.0);
  cv.line({s0.x(), s1.y()}, s0, green, 2.0);
  // The human and the heading of the optical axis.
  const double yaw = world.human_yaw();
  const double len = std::max(1.0, 0.07 * std::max(ext.x(), ext.y()));
  cv.line(human.head<2>(), human.head<2>() + len * Eigen::Vector2d(std::cos(yaw), std::sin(yaw)), {30, 60, 230},
          3.0);
  cv.dot(cv.to_px(human.head<2>()), std::max(4.0, 0.009 * std::max(img.width, img.height)), {30, 60, 230});
  if (stats) *stats = st;
  return img;
}

std::string encode_png(const RgbImage& image) {
  std::string out;
  auto sink = [](void* ctx, void* data, int size) {
    static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), static_cast<size_t>(size));
  };
  if (!stbi_write_png_to_func(sink, &out, image.width, image.height, 3, image.rgb.data(), image.width * 3)) {
    throw std::runtime_error("PNG encoding failed");
  }
  return out;
}

void write_world_files(const World& world, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create '{}': {}", dir.string(), ec.message()));
  const RayScene scene(world.mesh);
  write_file_atomic(dir / "world.ply", mesh_to_ply(world.mesh));
  write_file_atomic(dir / "world.png", encode_png(render_top_down(world, scene)));
}

}  // namespace coexplore
