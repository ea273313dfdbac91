#pragma once
// An indexed triangle mesh: the ground-truth geometry of a simulated world,
// plus the small building blocks (boxes, quads) the built-in worlds are made of
// and the exact point-to-triangle distance the contact query relies on.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace coexplore {

/// Vertices and triangles (vertex index triples). Orientation is not used by
/// ray casting; built-in worlds orient faces towards free space.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;

  bool empty() const { return triangles.empty(); }
  /// Appends another mesh (indices shifted).
  void append(const TriangleMesh& other);
  /// Adds the quad a-b-c-d (counter-clockwise seen from the side its normal faces).
  void add_quad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                const Eigen::Vector3f& d);
  /// Adds the six faces of an axis-aligned box; `inward` orients them towards
  /// the inside (a room), otherwise outward (a solid obstacle).
  void add_box(const Eigen::AlignedBox3f& box, bool inward);
  /// Bounding box of the referenced vertices (empty box for an empty mesh).
  Eigen::AlignedBox3f bounds() const;
  /// Throws std::invalid_argument if an index is out of range or a vertex is not finite.
  void validate() const;
  /// Number of edges used by exactly one triangle (0 for a closed mesh).
  int64_t boundary_edge_count() const;
};

/// Closest point to p on triangle (a, b, c), computed in double precision by
/// Voronoi-region classification; exact up to rounding for degenerate triangles too.
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace coexplore
