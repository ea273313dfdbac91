// The scan integrator's lane code (grid_walk.h) on every lane build: pass 1
// against the integrator's rules written out plainly, and the walks against
// the steered voxel walk of voxel_walk.h, one ray at a time.
#include "coexplore/map/grid_walk.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "coexplore/base/simd.h"
#include "coexplore/map/test/lane_builds.h"
#include "coexplore/map/voxel_traversal.h"

namespace coexplore {
namespace {

// The arrays of find_rays for n points.
struct Rays {
  explicit Rays(size_t n)
      : kind(n), fast(n), t_hit(n), hit(n), end{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)},
        last{std::vector<int32_t>(n), std::vector<int32_t>(n), std::vector<int32_t>(n)},
        hit_cell{std::vector<int32_t>(n), std::vector<int32_t>(n), std::vector<int32_t>(n)} {}
  ScanRays view() {
    return {kind.data(),
            fast.data(),
            {end[0].data(), end[1].data(), end[2].data()},
            {last[0].data(), last[1].data(), last[2].data()},
            {hit_cell[0].data(), hit_cell[1].data(), hit_cell[2].data()},
            hit.data(),
            t_hit.data()};
  }
  std::vector<RayKind> kind;
  std::vector<uint8_t> fast;
  std::vector<double> t_hit;
  std::vector<int64_t> hit;
  std::vector<double> end[3];
  std::vector<int32_t> last[3], hit_cell[3];
};

// Points from an origin: along axes, on cell faces and corners, short, far,
// outside the grid, not finite.
std::vector<Eigen::Vector3f> test_points(const GridGeometry& g, const Eigen::Vector3d& o, double range, uint64_t seed,
                                         int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::vector<Eigen::Vector3f> pts;
  for (int k = 0; k < n; ++k) {
    Eigen::Vector3d d(nd(rng), nd(rng), nd(rng));
    d.normalize();
    if (k % 7 == 1) d = Eigen::Vector3d::Unit(k % 3) * (k % 2 ? 1.0 : -1.0);
    Eigen::Vector3d p = o + d * (u(rng) * 1.5 * range);
    auto on_plane = [&](int a) { p[a] = g.min()[a] + std::round((p[a] - g.min()[a]) / g.resolution()) * g.resolution(); };
    if (k % 9 == 2) on_plane(k % 3);  // ends on a cell face
    if (k % 5 == 3) on_plane(0), on_plane(1), on_plane(2);  // on a cell corner
    if (k % 11 == 4) p = o + d * (u(rng) * 6 * range);
    if (k % 13 == 6) p = o;
    pts.push_back(p.cast<float>());
    if (k % 17 == 5) pts.back().y() = std::numeric_limits<float>::quiet_NaN();
  }
  return pts;
}

// Whether p is in the grid, and then its cell.
bool cell_in(const GridGeometry& g, const Eigen::Vector3d& p, CellIndex& c) {
  if (!g.contains(p)) return false;
  c = g.cell_of(p);
  return true;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(GridWalk, FindRaysFollowsTheIntegratorsRules) {
  const GridGeometry g({-3, -2, -1}, {3, 2.5, 1.6}, 0.25);
  int checked = 0, cut = 0, clipped = 0;
  testing::for_each_build([&](int build) {
    for (int trial = 0; trial < 12; ++trial) {
      RaySetup s;
      s.origin = trial == 5 ? Eigen::Vector3d(3.4, 0.1, 0.2) : Eigen::Vector3d(0.3 * trial - 1.6, 0.11 * trial, 0.05);
      if (trial == 7) s.origin = g.center(g.cell_of(s.origin)) + Eigen::Vector3d(0.125, 0.125, 0.125);  // a corner
      s.origin_inside = g.contains(s.origin);
      s.max_range = 1.0 + 0.3 * trial;
      s.distance = trial % 3 != 0;
      s.distance_max = 0.5 + 0.4 * trial;
      const auto pts = test_points(g, s.origin, s.max_range, 100 + trial, 203);
      Rays out(pts.size());
      find_rays(g, s, pts, out.view());
      for (size_t k = 0; k < pts.size(); ++k) {
        const Eigen::Vector3d p = pts[k].cast<double>();
        const std::string where = "build " + std::to_string(build) + " trial " + std::to_string(trial) + " point " +
                                  std::to_string(k);
        if (!p.allFinite()) {
          ASSERT_EQ(out.kind[k], RayKind::kSkipped) << where;
          continue;
        }
        const Eigen::Vector3d ray = p - s.origin;
        const double r = ray.norm();
        CellIndex hc, last;
        const bool hit = r <= s.max_range && cell_in(g, p, hc);
        Eigen::Vector3d end = p;
        bool fast = s.origin_inside;
        double t_hit = 0.0;
        RayKind kind = RayKind::kHit;
        if (!hit) {
          kind = RayKind::kClear;
          if (r > s.max_range) end = s.origin + ray * (s.max_range / r);
          fast = fast && cell_in(g, end, last);
        } else if (s.distance && r > 0.0) {
          kind = RayKind::kHitAndDistance;
          const double extend = s.distance_max / r;
          end = p + ray * extend;
          t_hit = 1.0 / (1.0 + extend);
          if (s.origin_inside && !cell_in(g, end, last)) {
            double t = 1.0;
            const Eigen::Vector3d d = end - s.origin;
            for (int a = 0; a < 3; ++a) {
              if (d[a] > 0.0) t = std::min(t, (g.max()[a] - s.origin[a]) / d[a]);
              if (d[a] < 0.0) t = std::min(t, (g.min()[a] - s.origin[a]) / d[a]);
            }
            const double c = t * (1.0 - 1e-9);
            const Eigen::Vector3d stop = s.origin + d * c;
            fast = c > t_hit && cell_in(g, stop, last);
            if (fast) {
              end = stop;
              t_hit /= c;
              ++cut;
            } else {
              ++clipped;
            }
          }
        } else {
          last = hc;
        }
        ASSERT_EQ(out.kind[k], kind) << where;
        ASSERT_EQ(bool(out.fast[k]), fast) << where;
        ASSERT_EQ(out.hit[k], kind != RayKind::kClear ? g.linear(hc) : -1) << where;
        if (kind != RayKind::kClear) {
          for (int a = 0; a < 3; ++a) ASSERT_EQ(out.hit_cell[a][k], hc[a]) << where;
        }
        if (kind == RayKind::kHitAndDistance) {
          ASSERT_TRUE(same_bits(out.t_hit[k], t_hit)) << where;
        }
        if (!fast) continue;
        for (int a = 0; a < 3; ++a) {
          ASSERT_TRUE(same_bits(out.end[a][k], end[a])) << where << " axis " << a;
          ASSERT_EQ(out.last[a][k], last[a]) << where << " axis " << a;
        }
        ++checked;
      }
    }
  });
  EXPECT_GT(checked, 3000);
  EXPECT_GT(cut, 50);      // eq. 1 extensions cut before the border
  EXPECT_GT(clipped, 3);   // and some whose cut does not serve
}

// One ray's steered walk (voxel_walk.h), as the integrator before the lanes
// ran it: its cells, their entry fractions and squared offsets from ref.
struct Cell {
  int64_t idx;
  double t, d2;
};
std::vector<Cell> reference_walk(const GridGeometry& g, const Eigen::Vector3d& o, const Eigen::Vector3d& end,
                                 const CellIndex& last, const CellIndex& ref) {
  const VoxelWalk w = begin_voxel_walk(g, g.cell_of(o), o, end - o, &last, ref);
  const VoxelWalk* const one[1] = {&w};
  walk::Lanes<double> lanes = walk::load_lanes<double>(one);
  std::vector<Cell> cells;
  walk::run<true, true>(lanes, -1, std::numeric_limits<double>::infinity(),
                        [&](size_t, const walk::Lanes<double>& l, double) {
                          cells.push_back({l.idx, l.t_enter, l.ox * l.ox + l.oy * l.oy + l.oz * l.oz});
                        });
  return cells;
}

// A walk's miss cells: before the hit (eq. 1), all (a hit: its end carries the
// hit mark), all but the last (a clearing ray).
std::vector<int64_t> miss_cells(const std::vector<Cell>& cells, RayKind kind, int64_t hit, double t_hit) {
  std::vector<int64_t> m;
  for (size_t i = 0; i < cells.size(); ++i) {
    if (kind == RayKind::kHitAndDistance && (cells[i].idx == hit || cells[i].t >= t_hit)) break;
    if (kind == RayKind::kClear && i + 1 == cells.size()) break;
    m.push_back(cells[i].idx);
  }
  return m;
}

// run_scan_walks' targets on grid g, and the buffers they point into: no
// cell touched yet (marks 0, this scan's at 2), every distance infinite.
struct Targets {
  explicit Targets(const GridGeometry& g)
      : cap(max_grid_walk_cells(g)),
        mark(g.num_cells() + 3, 0),
        dist(g.num_cells(), std::numeric_limits<float>::infinity()),
        table(static_cast<size_t>(g.dims().cast<double>().squaredNorm()) + 1),
        fresh(kMaxWalks * cap),
        undo(kMaxWalks * cap) {
    for (size_t k = 0; k < table.size(); ++k) table[k] = static_cast<float>(g.resolution() * std::sqrt(double(k)));
    out.mark = mark.data();
    out.touched = 2;
    out.distance = dist.data();
    out.table = table.data();
    out.resolution = g.resolution();
    out.undo = undo.data();
    for (int k = 0; k < kMaxWalks; ++k) out.fresh[k] = fresh.data() + k * cap;
  }
  Targets(const Targets&) = delete;  // `out` points into this object's buffers
  Targets& operator=(const Targets&) = delete;

  size_t cap;
  std::vector<uint8_t> mark;
  std::vector<float> dist, table;
  std::vector<int64_t> fresh;
  std::vector<WalkTargets::Lowered> undo;
  WalkTargets out;
};

// With no cell touched yet, walk k records its miss cells in walk order, but
// for those walk k - 1 has at the same step (then its record comes first);
// eq. 1 lowers every cell of the extended walks to the smallest offset. The
// points include ends on cell faces and corners, where an unsteered walk can
// go astray and must run again steered.
TEST(GridWalk, WalksRecordTheirMissCellsAndLowerDistances) {
  const GridGeometry g({-3, -2, -1}, {3, 2.5, 1.6}, 0.25);
  int64_t walks = 0, recorded = 0, dropped = 0;
  testing::for_each_build([&](int) {
    for (int trial = 0; trial < 10; ++trial) {
      RaySetup s;
      // Every other origin on a cell corner: with the corner ends, rays through grid vertices.
      s.origin = trial % 2 ? Eigen::Vector3d(0.25 * trial - 1.0, -0.5, 0.25) : Eigen::Vector3d(0.1 * trial, 0.37, -0.2);
      s.origin_inside = true;
      s.max_range = 2.0;
      s.distance = trial % 3 == 1;
      s.distance_max = 2.5;
      const auto pts = test_points(g, s.origin, s.max_range, 300 + trial, 160);
      Rays rays(pts.size());
      find_rays(g, s, pts, rays.view());
      std::vector<size_t> fast;
      for (size_t k = 0; k < pts.size(); ++k)
        if (rays.kind[k] != RayKind::kSkipped && rays.fast[k]) fast.push_back(k);
      Targets t(g);
      const WalkTargets& out = t.out;
      const std::vector<float>& dist = t.dist;
      const std::vector<float>& table = t.table;
      std::vector<float> ref_dist = dist;
      const WalkStart start(g, s.origin);
      // Runs of consecutive fast rays, of every length up to kMaxWalks.
      for (size_t i = 0; i < fast.size();) {
        int n = 1;
        while (n < 1 + (int(i) % kMaxWalks) && i + n < fast.size() && fast[i + n] == fast[i] + n) ++n;
        size_t count[kMaxWalks];
        run_scan_walks(start, rays.view(), fast[i], n, out, count);
        std::vector<int64_t> prev_miss;
        for (int j = 0; j < n; ++j) {
          const size_t r = fast[i] + j;
          const Eigen::Vector3d e(rays.end[0][r], rays.end[1][r], rays.end[2][r]);
          const CellIndex last(rays.last[0][r], rays.last[1][r], rays.last[2][r]);
          const CellIndex hc(rays.hit_cell[0][r], rays.hit_cell[1][r], rays.hit_cell[2][r]);
          const auto cells = reference_walk(g, s.origin, e, last, hc);
          const auto m = miss_cells(cells, rays.kind[r], rays.hit[r], rays.t_hit[r]);
          if (rays.kind[r] == RayKind::kHitAndDistance) {
            for (const Cell& c : cells) ref_dist[c.idx] = std::min(ref_dist[c.idx], table[static_cast<int>(c.d2)]);
          }
          // The records: a subsequence of m, missing only cells walk j - 1 has at the same step.
          size_t q = 0;
          for (size_t step = 0; step < m.size(); ++step) {
            if (q < count[j] && out.fresh[j][q] == m[step]) {
              ++q;
            } else {
              ASSERT_TRUE(step < prev_miss.size() && prev_miss[step] == m[step])
                  << "walk " << j << " of " << n << " dropped cell " << m[step] << " at step " << step;
              ++dropped;
            }
          }
          ASSERT_EQ(q, count[j]) << "walk " << j << " recorded a cell that is not one of its misses";
          recorded += int64_t(count[j]);
          prev_miss = m;
          ++walks;
        }
        i += n;
      }
      for (int64_t c = 0; c < g.num_cells(); ++c) ASSERT_EQ(dist[c], ref_dist[c]) << "cell " << c;
    }
  });
  EXPECT_GT(walks, 2000);
  EXPECT_GT(recorded, 10000);
  if (simd::use_avx2()) {
    EXPECT_GT(dropped, 200);  // lanes do repeat their neighbours' cells
  }
}

// A walk steered to a cell its end point is not in (run_scan_walks takes
// the last cell as given): unsteered it makes x crossings the steered walk
// does not, leaves the grid and comes back to the last cell's index, so only
// its x count shows that it went astray; then the walks run again steered,
// one at a time, and each records every cell of the steered walk.
TEST(GridWalk, AStrayWalkEndingOnItsLastCellsIndexRunsAgain) {
  const GridGeometry g({0, 0, 0}, {2, 4, 2}, 1.0);  // 2 x 4 x 2 cells: strides 1, 2, 8
  const Eigen::Vector3d o(1.5, 0.5, 0.5), e = o + Eigen::Vector3d(-1.2, 0.04, 0.8);
  const CellIndex last(0, 3, 1);  // steered: one x crossing, three in y, one in z
  Rays rays(kMaxWalks);
  for (size_t k = 0; k < kMaxWalks; ++k) {
    rays.kind[k] = RayKind::kHit;
    rays.fast[k] = 1;
    rays.hit[k] = g.linear(last);
    for (int a = 0; a < 3; ++a) {
      rays.end[a][k] = e[a];
      rays.last[a][k] = last[a];
      rays.hit_cell[a][k] = last[a];
    }
  }
  const std::vector<int64_t> m = miss_cells(reference_walk(g, o, e, last, last), RayKind::kHit, -1, 0.0);
  ASSERT_EQ(m, (std::vector<int64_t>{1, 0, 8, 10, 12, 14}));  // unsteered: 1, 0, 8, 7, 15, 14
  Targets t(g);
  const WalkTargets& out = t.out;
  testing::for_each_build([&](int build) {
    for (int n : {1, 4, 8}) {
      size_t count[kMaxWalks];
      run_scan_walks(WalkStart(g, o), rays.view(), 0, n, out, count);
      for (int j = 0; j < n; ++j) {
        EXPECT_EQ(std::vector<int64_t>(out.fresh[j], out.fresh[j] + count[j]), m)
            << "build " << build << ", " << n << " walks, walk " << j;
      }
    }
  });
}

}  // namespace
}  // namespace coexplore
