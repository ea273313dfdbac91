#pragma once
// The geometry of a bounded, axis-aligned grid of cubic cells: its box, its
// resolution and the conversions between world points and cells.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>

namespace coexplore {

/// Integer cell coordinates (ix, iy, iz), each in [0, dims).
using CellIndex = Eigen::Vector3i;

/// The most cells a grid may have (cell indices are int, linear indices int64).
inline constexpr int64_t kMaxGridCells = int64_t{1} << 31;
/// Bytes a map holds per cell (OccupancyGrid: float log-odds, uint8 flags,
/// float distance), for telling a user what a too-large grid would need.
inline constexpr int kMapBytesPerCell = 9;

/// A box of cubic cells of edge `resolution`. A grid whose box is exactly one
/// cell thick in z is a 2D grid (one layer); everything else is the same code.
class GridGeometry {
 public:
  /// Grid over [min, max]; max is rounded up to a whole number of cells.
  /// Throws std::invalid_argument for a non-positive or non-finite resolution
  /// or an empty/inverted box.
  GridGeometry(const Eigen::Vector3d& min, const Eigen::Vector3d& max, double resolution);

  /// A single-layer 2D grid over [min_xy, max_xy], z in [0, resolution).
  static GridGeometry Planar(const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy,
                             double resolution);

  double resolution() const { return res_; }
  const Eigen::Vector3d& min() const { return min_; }
  /// The (rounded-up) upper corner of the box.
  Eigen::Vector3d max() const { return min_ + dims_.cast<double>() * res_; }
  const CellIndex& dims() const { return dims_; }
  int64_t num_cells() const { return static_cast<int64_t>(dims_.x()) * dims_.y() * dims_.z(); }
  bool is_planar() const { return dims_.z() == 1; }
  /// Linear-index stride of a unit step along each axis.
  Eigen::Matrix<int64_t, 3, 1> strides() const { return {1, dims_.x(), int64_t(dims_.x()) * dims_.y()}; }

  /// True when p lies in the half-open box [min, max), i.e. cell_of(p) is a grid cell
  /// (false for non-finite p).
  /// Inline and equivalent to contains(cell_of(p)): floor(q) is in [0, n) iff q
  /// is, for the same q = (x - min) / res (NaN and inf fail the comparisons).
  bool contains(const Eigen::Vector3d& p) const {
    for (int a = 0; a < 3; ++a) {
      const double q = (p[a] - min_[a]) / res_;
      if (!(q >= 0.0 && q < dims_[a])) return false;
    }
    return true;
  }
  bool contains(const CellIndex& c) const {
    return (c.array() >= 0).all() && (c.array() < dims_.array()).all();
  }
  /// The cell holding p (floor convention: a point on a face belongs to the upper cell).
  /// Not clamped to the grid (only to +-1e9); check contains() on the result.
  /// Inline: it is on the integrator's per-ray path.
  CellIndex cell_of(const Eigen::Vector3d& p) const {
    return {axis_cell(p[0], 0), axis_cell(p[1], 1), axis_cell(p[2], 2)};
  }
  Eigen::Vector3d center(const CellIndex& c) const {
    return min_ + (c.cast<double>().array() + 0.5).matrix() * res_;
  }
  Eigen::Vector3d center(int64_t linear) const { return center(cell(linear)); }
  int64_t linear(const CellIndex& c) const {
    return c.x() + int64_t(dims_.x()) * (c.y() + int64_t(dims_.y()) * c.z());
  }
  CellIndex cell(int64_t linear) const;

  bool operator==(const GridGeometry& o) const {
    return res_ == o.res_ && min_ == o.min_ && dims_ == o.dims_;
  }

 private:
  // floor((x - min) / res), clamped to +-1e9 so that far points cannot overflow int; NaN -> -1.
  int axis_cell(double x, int a) const {
    const double q = std::floor((x - min_[a]) / res_);
    if (!(q == q)) return -1;
    return static_cast<int>(q < -1.0e9 ? -1.0e9 : (q > 1.0e9 ? 1.0e9 : q));
  }
  Eigen::Vector3d min_;
  double res_;
  CellIndex dims_;
};

}  // namespace coexplore
