#pragma once
// An Embree 3 scene over one triangle mesh: batched ray casting and the exact
// sphere-versus-mesh contact query. A committed scene is immutable, so any
// number of threads may query one RayScene concurrently.

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <span>

#include "coexplore/sim/triangle_mesh.h"

namespace coexplore {

/// How a batch of rays is handed to Embree. All give identical distances.
enum class RayBatchMode {
  kSingle,    ///< rtcIntersect1 per ray
  kStream,    ///< rtcIntersect1M over the batch, coherent context (the default: fastest measured)
  kPacket16,  ///< rtcIntersect16 packets, coherent context
};

/// Embree device + committed scene of one triangle mesh (it keeps a copy).
class RayScene {
 public:
  /// Throws std::invalid_argument for an empty or invalid mesh and
  /// std::runtime_error if Embree fails.
  explicit RayScene(TriangleMesh mesh);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  const TriangleMesh& mesh() const;

  /// Distance along the unit direction `dir` to the first surface hit in
  /// [tnear, tfar], or +infinity when there is none.
  float cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float tnear = 0.0f,
             float tfar = std::numeric_limits<float>::infinity()) const;

  /// Casts one ray per unit direction from a common origin (a camera) and
  /// writes each hit distance (or +infinity) to out[i]; out.size() must equal
  /// dirs.size().
  void cast_from(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> dirs, float tnear, float tfar,
                 std::span<float> out, RayBatchMode mode = RayBatchMode::kStream) const;

  /// Exact distance from p to the mesh when it is at most `max_radius`,
  /// otherwise +infinity (BVH point query; triangle distances in double).
  double distance(const Eigen::Vector3d& p, double max_radius) const;

  /// True iff a sphere of `radius` at p touches the mesh: distance(p) < radius.
  bool sphere_contact(const Eigen::Vector3d& p, double radius) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coexplore
