#include "coexplore/sim/ray_scene.h"

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace coexplore {

namespace {

// A ray from o along d over [tnear, tfar], with no hit yet.
void init_ray(RTCRayHit& r, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float tnear, float tfar,
              unsigned id) {
  r.ray.org_x = o.x(); r.ray.org_y = o.y(); r.ray.org_z = o.z();
  r.ray.dir_x = d.x(); r.ray.dir_y = d.y(); r.ray.dir_z = d.z();
  r.ray.tnear = tnear;
  r.ray.tfar = tfar;
  r.ray.time = 0.0f;
  r.ray.mask = ~0u;
  r.ray.id = id;
  r.ray.flags = 0;
  r.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  r.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

void throw_on_error(RTCDevice device, const char* what) {
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE) throw std::runtime_error(fmt::format("embree: {} failed (error {})", what, int(err)));
}

// Per-call state of a closest-point query.
struct PointQueryData {
  const TriangleMesh* mesh;
  Eigen::Vector3d p;
  double best;  // squared distance of the closest triangle so far
  float pad;    // absolute padding: float rounding of p and of the distances
};

bool closest_triangle_callback(RTCPointQueryFunctionArguments* args) {
  auto* data = static_cast<PointQueryData*>(args->userPtr);
  const Eigen::Vector3i& t = data->mesh->triangles[args->primID];
  const auto& v = data->mesh->vertices;
  const Eigen::Vector3d q = closest_point_on_triangle(data->p, v[t[0]].cast<double>(), v[t[1]].cast<double>(),
                                                      v[t[2]].cast<double>());
  const double d2 = (q - data->p).squaredNorm();
  if (d2 < data->best) {
    data->best = d2;
    // Shrink the search, padded so float rounding never culls a closer triangle.
    const float r = static_cast<float>(std::sqrt(d2) * (1.0 + 1e-5)) + data->pad;
    if (r < args->query->radius) {
      args->query->radius = r;
      return true;
    }
  }
  return false;
}

}  // namespace

struct RayScene::Impl {
  TriangleMesh mesh;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
};

RayScene::RayScene(TriangleMesh mesh) : impl_(std::make_unique<Impl>()) {
  mesh.validate();
  if (mesh.empty()) throw std::invalid_argument("cannot build a ray scene from an empty mesh");
  impl_->mesh = std::move(mesh);
  const TriangleMesh& m = impl_->mesh;
  impl_->device = rtcNewDevice("threads=1");
  if (!impl_->device) throw std::runtime_error("embree: rtcNewDevice failed");
  impl_->scene = rtcNewScene(impl_->device);
  // Robust mode keeps the triangle test watertight (no leaks through shared
  // edges); it cost no measurable speed here.
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), m.vertices.size()));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                            3 * sizeof(unsigned), m.triangles.size()));
  throw_on_error(impl_->device, "buffer allocation");
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) vb[3 * i + k] = m.vertices[i][k];
  }
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) ib[3 * i + k] = static_cast<unsigned>(m.triangles[i][k]);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  throw_on_error(impl_->device, "scene commit");
}

RayScene::~RayScene() {
  if (impl_) {
    if (impl_->scene) rtcReleaseScene(impl_->scene);
    if (impl_->device) rtcReleaseDevice(impl_->device);
  }
}

const TriangleMesh& RayScene::mesh() const { return impl_->mesh; }

float RayScene::cast(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float tnear, float tfar) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  init_ray(rh, o, d, tnear, tfar, 0);
  rtcIntersect1(impl_->scene, &ctx, &rh);
  return rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? std::numeric_limits<float>::infinity() : rh.ray.tfar;
}

void RayScene::cast_from(const Eigen::Vector3f& o, std::span<const Eigen::Vector3f> dirs, float tnear, float tfar,
                         std::span<float> out, RayBatchMode mode) const {
  if (out.size() != dirs.size()) {
    throw std::invalid_argument(fmt::format("cast_from: {} directions but {} outputs", dirs.size(), out.size()));
  }
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const size_t n = dirs.size();
  if (mode == RayBatchMode::kSingle) {
    for (size_t i = 0; i < n; ++i) out[i] = cast(o, dirs[i], tnear, tfar);
    return;
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  if (mode == RayBatchMode::kStream) {
    constexpr size_t kChunk = 256;
    RTCRayHit rh[kChunk];
    for (size_t start = 0; start < n; start += kChunk) {
      const size_t m = std::min(kChunk, n - start);
      for (size_t j = 0; j < m; ++j) {
        const auto& d = dirs[start + j];
        init_ray(rh[j], o, d, tnear, tfar, static_cast<unsigned>(j));
      }
      rtcIntersect1M(impl_->scene, &ctx, rh, static_cast<unsigned>(m), sizeof(RTCRayHit));
      for (size_t j = 0; j < m; ++j) {
        out[start + j] = rh[j].hit.geomID == RTC_INVALID_GEOMETRY_ID ? kInf : rh[j].ray.tfar;
      }
    }
    return;
  }
  RTCRayHit16 p;
  alignas(64) int valid[16];
  for (size_t start = 0; start < n; start += 16) {
    const size_t m = std::min<size_t>(16, n - start);
    for (size_t j = 0; j < 16; ++j) {
      const bool on = j < m;
      valid[j] = on ? -1 : 0;
      const Eigen::Vector3f d = on ? dirs[start + j] : Eigen::Vector3f::UnitZ();
      p.ray.org_x[j] = o.x(); p.ray.org_y[j] = o.y(); p.ray.org_z[j] = o.z();
      p.ray.dir_x[j] = d.x(); p.ray.dir_y[j] = d.y(); p.ray.dir_z[j] = d.z();
      p.ray.tnear[j] = tnear;
      p.ray.tfar[j] = tfar;
      p.ray.time[j] = 0.0f;
      p.ray.mask[j] = ~0u;
      p.ray.id[j] = static_cast<unsigned>(j);
      p.ray.flags[j] = 0;
      p.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
      p.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, impl_->scene, &ctx, &p);
    for (size_t j = 0; j < m; ++j) {
      out[start + j] = p.hit.geomID[j] == RTC_INVALID_GEOMETRY_ID ? kInf : p.ray.tfar[j];
    }
  }
}

double RayScene::distance(const Eigen::Vector3d& p, double max_radius) const {
  if (!(max_radius >= 0)) throw std::invalid_argument(fmt::format("query radius must be >= 0, got {}", max_radius));
  PointQueryData data{&impl_->mesh, p, 0.0, 0.0f};
  // The BVH query radius is padded; the exact test is done in double below.
  const double padded = std::isfinite(max_radius) ? max_radius * (1.0 + 1e-5) + 1e-6 : 1e30;
  RTCPointQuery q;
  q.x = static_cast<float>(p.x());
  q.y = static_cast<float>(p.y());
  q.z = static_cast<float>(p.z());
  q.time = 0.0f;
  q.radius = static_cast<float>(padded);
  // The query point is rounded to float for the BVH only; widen the radius by
  // that rounding so no triangle within max_radius of the true p is culled.
  data.pad = 1e-6f + 2.0f * static_cast<float>((p - Eigen::Vector3d(q.x, q.y, q.z)).norm());
  q.radius += data.pad;
  data.best = std::numeric_limits<double>::infinity();
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  rtcPointQuery(impl_->scene, &q, &ctx, closest_triangle_callback, &data);
  const double d = std::sqrt(data.best);
  return (std::isfinite(data.best) && d <= max_radius) ? d : std::numeric_limits<double>::infinity();
}

bool RayScene::sphere_contact(const Eigen::Vector3d& p, double radius) const {
  if (!(radius > 0)) throw std::invalid_argument(fmt::format("sphere radius must be positive, got {}", radius));
  return distance(p, radius) < radius;
}

}  // namespace coexplore
