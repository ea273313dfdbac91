// The scan integrator's collected walk against traverse_segment, and the
// four-lane walk against four single walks.
#include "coexplore/map/grid_walk.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "coexplore/map/voxel_traversal.h"
#include "coexplore/base/simd.h"

namespace coexplore {
namespace {

struct Segment {
  Eigen::Vector3d a, b;
};

// Random segments with both ends inside g: general ones, axis-parallel ones,
// ones along cell faces, and ones ending in their start cell.
std::vector<Segment> random_segments(const GridGeometry& g, uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto inside = [&] {
    Eigen::Vector3d p = g.min() + (g.max() - g.min()).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    return p;
  };
  std::vector<Segment> out;
  for (int k = 0; k < n; ++k) {
    Segment s{inside(), inside()};
    if (k % 5 == 1) s.b.y() = s.a.y();                          // axis-parallel components
    if (k % 5 == 2) s.b.head<2>() = s.a.head<2>();              // along z only
    if (k % 7 == 3) s.a.x() = s.b.x() = g.min().x() + 3 * g.resolution();  // in a cell face
    if (k % 11 == 4) s.b = s.a + Eigen::Vector3d(1e-3, -1e-3, 0);  // ends in its start cell
    if (!g.contains(s.b)) s.b = s.a;
    out.push_back(s);
  }
  return out;
}

TEST(GridWalk, VisitsTraverseSegmentsCellsWithTheSameEntryFractions) {
  const GridGeometry g({-3, -2, -1}, {3, 2.5, 1.6}, 0.3);
  const CellIndex ref(4, 5, 2);
  const size_t cap = max_grid_walk_cells(g);
  std::vector<int64_t> idx(cap);
  std::vector<double> t(cap), d2(cap);
  int64_t cells = 0;
  for (const Segment& s : random_segments(g, 5, 2000)) {
    const size_t n = run_grid_walk(make_grid_walk(g, s.a, s.b, ref), idx.data(), t.data(), d2.data(), 1);
    size_t i = 0;
    traverse_segment(g, s.a, s.b, [&](const CellIndex& c, int64_t li, double t_enter, double) {
      EXPECT_LT(i, n);
      if (i < n) {
        EXPECT_EQ(idx[i], li);
        EXPECT_EQ(t[i], t_enter);
        EXPECT_EQ(d2[i], double((c - ref).squaredNorm()));
      }
      ++i;
      return true;
    });
    EXPECT_EQ(i, n);
    cells += int64_t(n);
  }
  EXPECT_GT(cells, 2000 * 10);
}

TEST(GridWalk, FourLaneWalksAreBitForBitFourSingleWalks) {
  const GridGeometry g({-3, -2, -1}, {3, 2.5, 1.6}, 0.3);
  const CellIndex ref(1, 9, 3);
  const size_t cap = max_grid_walk_cells(g);
  std::vector<int64_t> idx(4 * cap), ref_idx(cap);
  std::vector<double> t(4 * cap), d2(4 * cap), ref_t(cap), ref_d2(cap);
  const bool default_avx2 = simd::use_avx2();
  int compared = 0;
  for (bool avx2 : {true, false}) {
    simd::set_avx2(avx2);
    const std::vector<Segment> segs = random_segments(g, 9, 1200);
    for (size_t k = 0; k + 4 <= segs.size(); k += 4) {
      GridWalk w[4];
      for (int r = 0; r < 4; ++r) w[r] = make_grid_walk(g, segs[k + r].a, segs[k + r].b, ref);
      const GridWalk* const pw[4] = {&w[0], &w[1], &w[2], &w[3]};
      size_t count[4];
      // Every other group without offsets (d2 null), as the integrator does without eq. 1.
      const bool offsets = (k / 4) % 2 == 0;
      run_grid_walks4(pw, idx.data(), t.data(), offsets ? d2.data() : nullptr, count);
      for (int r = 0; r < 4; ++r) {
        const size_t n = run_grid_walk(w[r], ref_idx.data(), ref_t.data(), ref_d2.data(), 1);
        ASSERT_EQ(count[r], n) << k << " " << r;
        for (size_t i = 0; i < n; ++i) {
          EXPECT_EQ(idx[4 * i + r], ref_idx[i]);
          EXPECT_EQ(t[4 * i + r], ref_t[i]);
          if (offsets) {
            EXPECT_EQ(d2[4 * i + r], ref_d2[i]);
          }
        }
        ++compared;
      }
    }
  }
  simd::set_avx2(default_avx2);
  EXPECT_EQ(compared, 2 * 1200);
}

}  // namespace
}  // namespace coexplore
