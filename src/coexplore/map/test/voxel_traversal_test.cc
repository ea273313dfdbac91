// The exact traversal against a brute-force segment/box intersection.
#include "coexplore/map/voxel_traversal.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <tuple>
#include <vector>

namespace coexplore {
namespace {

struct Visit {
  CellIndex cell;
  int64_t index;
  double t_enter, t_exit;
};

std::vector<Visit> walk(const GridGeometry& g, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  std::vector<Visit> out;
  traverse_segment(g, a, b, [&](const CellIndex& c, int64_t i, double t0, double t1) {
    out.push_back({c, i, t0, t1});
    return true;
  });
  return out;
}

// Parameter interval of the segment a + t (b - a), t in [0, 1], inside cell c.
// Axes along which the segment does not move use the grid's own half-open
// (floor) convention, so a segment lying in a cell face belongs to the upper
// cell; other axes use the closed slab, widened by `tol` (a length).
// Returns {t_lo, t_hi}; empty when t_lo > t_hi.
std::pair<double, double> cell_interval(const GridGeometry& g, const CellIndex& c,
                                        const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                        double tol) {
  const Eigen::Vector3d d = b - a;
  const CellIndex ca = g.cell_of(a);
  double lo_t = 0.0, hi_t = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double lo = g.min()[k] + c[k] * g.resolution() - tol;
    const double hi = g.min()[k] + (c[k] + 1) * g.resolution() + tol;
    if (d[k] == 0.0) {
      if (tol > 0.0) {
        if (a[k] < lo || a[k] > hi) return {1.0, 0.0};
      } else if (ca[k] != c[k]) {
        return {1.0, 0.0};
      }
      continue;
    }
    double t0 = (lo - a[k]) / d[k], t1 = (hi - a[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    lo_t = std::max(lo_t, t0);
    hi_t = std::min(hi_t, t1);
  }
  return {lo_t, hi_t};
}

// Checks every property of one traversal; returns the number of failures.
int check_segment(const GridGeometry& g, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const std::vector<Visit> v = walk(g, a, b);
  const double len = (b - a).norm();
  int failures = 0;
  auto fail = [&](const std::string& what) {
    if (failures++ < 3) {
      ADD_FAILURE() << what << " for segment (" << a.transpose() << ") -> (" << b.transpose()
                    << "), res " << g.resolution() << ", " << v.size() << " visits";
    }
  };
  std::set<int64_t> visited;
  for (size_t k = 0; k < v.size(); ++k) {
    const Visit& s = v[k];
    if (!g.contains(s.cell)) fail("visited a cell outside the grid");
    if (g.linear(s.cell) != s.index) fail("linear index does not match the cell");
    if (!visited.insert(s.index).second) fail("cell visited twice");
    if (!(s.t_enter <= s.t_exit + 1e-12)) fail("t_enter > t_exit");
    if (s.t_enter < -1e-12 || s.t_exit > 1.0 + 1e-12) fail("t outside [0, 1]");
    // Every visited cell touches the closed cell box.
    const auto [t0, t1] = cell_interval(g, s.cell, a, b, 1e-9);
    if (!(t0 <= t1)) fail("visited a cell the segment does not touch");
    if (k > 0) {
      const Eigen::Vector3i step = s.cell - v[k - 1].cell;
      if (step.cwiseAbs().sum() != 1) fail("consecutive cells are not face-adjacent");
      if (std::fabs(s.t_enter - v[k - 1].t_exit) > 1e-9) fail("t_enter != previous t_exit");
      if (s.t_enter < v[k - 1].t_enter) fail("visits not ordered by t");
    }
  }
  // Every cell the segment meets with positive length (half-open convention) is visited.
  const double min_len = 1e-9;
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    const CellIndex c = g.cell(i);
    const auto [t0, t1] = cell_interval(g, c, a, b, 0.0);
    if ((t1 - t0) * len > min_len && !visited.count(i)) {
      fail("missed cell " + std::to_string(c.x()) + "," + std::to_string(c.y()) + "," +
           std::to_string(c.z()));
    }
  }
  if (g.contains(b)) {
    if (v.empty() || v.back().cell != g.cell_of(b)) fail("last visited cell is not floor(end)");
  }
  return failures;
}

GridGeometry grid_025() { return GridGeometry({-1.5, -0.75, 0.5}, {1.5, 1.25, 2.0}, 0.25); }
GridGeometry grid_03() { return GridGeometry({-1.2, 0.3, -0.6}, {1.8, 2.7, 1.2}, 0.3); }

Eigen::Vector3d uniform_in(std::mt19937_64& rng, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k) p[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
  return p;
}

void random_rays(const GridGeometry& g, uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  const Eigen::Vector3d margin = (g.max() - g.min()) * 0.3;
  int failures = 0;
  for (int i = 0; i < n && failures < 10; ++i) {
    // A third start outside the box, a third end outside, the rest inside.
    const Eigen::Vector3d a = uniform_in(rng, g.min() - margin, g.max() + margin);
    const Eigen::Vector3d b = uniform_in(rng, g.min() - margin, g.max() + margin);
    failures += check_segment(g, a, b);
  }
  EXPECT_EQ(failures, 0);
}

TEST(VoxelTraversal, RandomRaysRes025) { random_rays(grid_025(), 1, 3000); }
TEST(VoxelTraversal, RandomRaysRes03) { random_rays(grid_03(), 2, 3000); }

TEST(VoxelTraversal, RandomShortRaysInside) {
  for (const GridGeometry& g : {grid_025(), grid_03()}) {
    std::mt19937_64 rng(3);
    int failures = 0;
    for (int i = 0; i < 2000 && failures < 10; ++i) {
      const Eigen::Vector3d a = uniform_in(rng, g.min(), g.max());
      const Eigen::Vector3d b = a + uniform_in(rng, Eigen::Vector3d::Constant(-0.5), Eigen::Vector3d::Constant(0.5));
      failures += check_segment(g, a, b);
    }
    EXPECT_EQ(failures, 0);
  }
}

// Coordinates snapped to cell boundaries: rays in cell faces, along cell
// edges, through lattice corners, starting and ending on faces.
void boundary_rays(const GridGeometry& g, uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  const double res = g.resolution();
  auto snap = [&](double x, int k) { return g.min()[k] + std::round((x - g.min()[k]) / res) * res; };
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(2 * res);
  int failures = 0;
  for (int i = 0; i < n && failures < 10; ++i) {
    Eigen::Vector3d a = uniform_in(rng, g.min() - margin, g.max() + margin);
    Eigen::Vector3d b = uniform_in(rng, g.min() - margin, g.max() + margin);
    const int mode = i % 6;
    for (int k = 0; k < 3; ++k) {
      const bool pick = std::uniform_int_distribution<int>(0, 1)(rng);
      switch (mode) {
        case 0:  // axis-parallel in a random position
          if (k != i % 3) b[k] = a[k];
          break;
        case 1:  // in a cell face (one coordinate snapped and constant)
          if (k == i % 3) a[k] = b[k] = snap(a[k], k);
          break;
        case 2:  // along a cell edge (two coordinates snapped and constant)
          if (k != i % 3) a[k] = b[k] = snap(a[k], k);
          break;
        case 3:  // lattice point to lattice point (corner crossings)
          a[k] = snap(a[k], k);
          b[k] = snap(b[k], k);
          break;
        case 4:  // exact diagonal through corners
          a[k] = snap(a[k], k);
          b[k] = a[k] + (pick ? 1 : -1) * 4 * res;
          break;
        case 5:  // endpoints on faces, axis-parallel on a face
          if (pick) a[k] = snap(a[k], k);
          if (k == i % 3) b[k] = a[k] = snap(a[k], k);
          break;
      }
    }
    failures += check_segment(g, a, b);
  }
  EXPECT_EQ(failures, 0);
}

TEST(VoxelTraversal, BoundaryRaysRes025) { boundary_rays(grid_025(), 4, 3000); }
TEST(VoxelTraversal, BoundaryRaysRes03) { boundary_rays(grid_03(), 5, 3000); }

TEST(VoxelTraversal, AxisParallelRayVisitsARow) {
  const GridGeometry g({0, 0, 0}, {2, 2, 2}, 0.25);
  // Along the face y = 1.0 (floor convention: row iy = 4), moving -x.
  const auto v = walk(g, {1.9, 1.0, 0.3}, {0.1, 1.0, 0.3});
  ASSERT_EQ(v.size(), 8u);
  for (size_t k = 0; k < v.size(); ++k) {
    EXPECT_EQ(v[k].cell, CellIndex(7 - int(k), 4, 1));
  }
  EXPECT_DOUBLE_EQ(v.front().t_enter, 0.0);
  EXPECT_DOUBLE_EQ(v.back().t_exit, 1.0);
}

TEST(VoxelTraversal, ClipsToTheBox) {
  const GridGeometry g({0, 0, 0}, {1, 1, 1}, 0.25);
  const auto v = walk(g, {-1.0, 0.1, 0.1}, {2.0, 0.1, 0.1});
  ASSERT_EQ(v.size(), 4u);
  EXPECT_NEAR(v.front().t_enter, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(v.back().t_exit, 2.0 / 3.0, 1e-12);
  EXPECT_TRUE(walk(g, {-1.0, 2.0, 0.1}, {2.0, 2.0, 0.1}).empty());   // misses the box
  EXPECT_TRUE(walk(g, {-1.0, 0.5, 0.5}, {-0.5, 0.5, 0.5}).empty());  // stops short of it
  EXPECT_TRUE(walk(g, {0.3, 1.0, 0.3}, {0.7, 1.0, 0.3}).empty());    // on the open top face
}

TEST(VoxelTraversal, DegenerateSegmentVisitsOneCell) {
  const GridGeometry g({0, 0, 0}, {1, 1, 1}, 0.25);
  const auto v = walk(g, {0.3, 0.6, 0.9}, {0.3, 0.6, 0.9});
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].cell, CellIndex(1, 2, 3));
}

TEST(VoxelTraversal, VisitorCanStopTheWalk) {
  const GridGeometry g({0, 0, 0}, {2, 1, 1}, 0.25);
  int n = 0;
  traverse_segment(g, {0.1, 0.1, 0.1}, {1.9, 0.1, 0.1}, [&](const CellIndex&, int64_t, double, double) {
    return ++n < 3;
  });
  EXPECT_EQ(n, 3);
}

TEST(VoxelTraversal, PlanarGridInPlaneRays) {
  const GridGeometry g = GridGeometry::Planar({-2, -2}, {2, 2}, 0.25);
  ASSERT_TRUE(g.is_planar());
  std::mt19937_64 rng(6);
  int failures = 0;
  for (int i = 0; i < 2000 && failures < 10; ++i) {
    Eigen::Vector3d a = uniform_in(rng, {-3, -3, 0.125}, {3, 3, 0.125});
    Eigen::Vector3d b = uniform_in(rng, {-3, -3, 0.125}, {3, 3, 0.125});
    a.z() = b.z() = 0.125;
    failures += check_segment(g, a, b);
  }
  EXPECT_EQ(failures, 0);
}

}  // namespace
}  // namespace coexplore
