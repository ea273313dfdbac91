// ScanIntegrator against the previous integrator (legacy_scan_integrator.h),
// bit for bit, on random scans built to hit the walk's corner cases: rays along
// axes and cell faces, rays through grid vertices, origins on cell corners and
// outside the grid, ends exactly on faces, no-return and zero-length rays,
// returns outside the map and eq. 1 extensions leaving it, and depth-camera
// frames (dense fans); on every lane build (AVX-512, AVX2, one lane) this CPU
// has.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "coexplore/base/simd.h"
#include "coexplore/map/scan_integrator.h"
#include "coexplore/map/test/lane_builds.h"
#include "coexplore/map/test/legacy_scan_integrator.h"

namespace coexplore {
namespace {

using Points = std::vector<Eigen::Vector3f>;

// A scan generator on one grid: a mixture of point kinds, each meant to put
// a walk on a tie, a boundary or a special case.
class ScanMaker {
 public:
  ScanMaker(const GridGeometry& g, uint64_t seed) : g_(g), rng_(seed) {}

  // A grid point (cell corner) near the box, as a double exactly representable in float.
  Eigen::Vector3d corner(int margin = 0) {
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) {
      std::uniform_int_distribution<int> k(-margin, g_.dims()[a] + margin);
      p[a] = g_.min()[a] + k(rng_) * g_.resolution();
    }
    return p;
  }

  Eigen::Vector3d origin() {
    switch (pick(6)) {
      case 0: return corner();                     // on a cell corner
      case 1: {                                    // on a cell face
        Eigen::Vector3d p = inside();
        p.x() = corner().x();
        return p;
      }
      case 2: return g_.center(g_.cell_of(inside()));  // a cell centre
      case 3:
      case 4: return inside();
      default: return g_.max() + Eigen::Vector3d(0.7, -0.2, 0.4) * g_.resolution() * pick(3);  // may be outside
    }
  }

  Points scan(const Eigen::Vector3d& o, int n, double max_range) {
    Points pts;
    const Eigen::Vector3f of = o.cast<float>();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int k = 0; k < n; ++k) {
      Eigen::Vector3d dir = random_unit();
      double r = uniform(0.0, 1.4 * max_range);
      Eigen::Vector3d p;
      switch (pick(14)) {
        case 0: dir = Eigen::Vector3d::Zero(); dir[pick(3)] = pick(2) ? 1.0 : -1.0; p = o + r * dir; break;  // axis
        case 1: dir[pick(3)] = 0.0; p = o + r * dir; break;                       // in a coordinate plane
        case 2: p = corner(2); break;                                             // ends on a grid vertex
        case 3: {                                                                 // through grid vertices
          const int s = 1 + pick(4);
          p = o + Eigen::Vector3d(s * sgn(), s * sgn(), (pick(2) ? s : 0) * sgn()) * g_.resolution();
          break;
        }
        case 4: {                                                                 // ends on a face plane
          p = o + r * dir;
          const int a = pick(3);
          p[a] = face(a, p);
          break;
        }
        case 5: p = o + r * dir; p.x() = o.x(); break;                            // grazing along a face plane
        case 6: p = o; break;                                                     // zero length
        case 7: p = o + 1e-3 * dir; break;                                        // very short
        case 8: p = o + (1.01 * max_range + 1e-3) * dir; break;                   // a simulated no-return
        case 9: p = o + uniform(2.0, 6.0) * max_range * dir; break;               // far, often outside the map
        case 10: pts.emplace_back(nan, of.y(), of.z()); continue;
        case 11: p = o + max_range * dir; break;                                  // at max range
        default: p = o + r * dir; break;
      }
      pts.push_back(p.cast<float>());
    }
    return pts;
  }

  // A depth camera's frame in image order: a fan of w x h rays around an
  // axis (along a grid axis, a face diagonal or a cube diagonal, through grid
  // vertices, or random), spread over `fov` radians, ending on a few planes
  // (some on cell faces) or, without one in range, as no-returns; neighbouring
  // rays end in the same cells and share most of their walks.
  Points fan(const Eigen::Vector3d& o, int w, int h, double fov, double max_range) {
    Eigen::Vector3d axis = random_unit();
    switch (pick(4)) {
      case 0: axis = Eigen::Vector3d::Zero(); axis[pick(3)] = sgn(); break;
      case 1: axis = Eigen::Vector3d(sgn(), sgn(), pick(2) ? sgn() : 0.0).normalized(); break;
      case 2: axis = (corner() - o).normalized(); break;
      default: break;
    }
    if (!axis.allFinite() || axis.norm() < 0.5) axis = Eigen::Vector3d::UnitX();
    const Eigen::Vector3d side = axis.unitOrthogonal(), up = axis.cross(side);
    // Planes n . x = c facing the origin: axis-aligned (on a face or not) or tilted.
    std::vector<std::pair<Eigen::Vector3d, double>> planes;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      if (pick(3) == 0) {
        n = random_unit();
      } else {
        n[pick(3)] = 1.0;
      }
      if (n.dot(axis) < 0.0) n = -n;
      Eigen::Vector3d at = o + axis * uniform(0.3, 1.3) * max_range;
      for (int a = 0; a < 3; ++a)
        if (n[a] == 1.0 && pick(2)) at[a] = face(a, at);
      planes.emplace_back(n, n.dot(at));
    }
    Points pts;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const double x = fov * (u / double(std::max(1, w - 1)) - 0.5), y = fov * (v / double(std::max(1, h - 1)) - 0.5);
        const Eigen::Vector3d dir = (axis + std::tan(x) * side + std::tan(y) * up).normalized();
        double t = std::numeric_limits<double>::infinity();
        for (const auto& [n, c] : planes) {
          const double dn = n.dot(dir);
          if (dn > 1e-9) t = std::min(t, (c - n.dot(o)) / dn);
        }
        if (!(t > 0.0 && t <= max_range)) t = 1.01 * max_range + 1e-3;  // no return
        pts.push_back((o + t * dir).cast<float>());
      }
    }
    return pts;
  }

  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }

 private:
  Eigen::Vector3d inside() {
    return g_.min() + (g_.max() - g_.min()).cwiseProduct(Eigen::Vector3d(uniform(0, 1), uniform(0, 1), uniform(0, 1)));
  }
  Eigen::Vector3d random_unit() {
    std::normal_distribution<double> n(0.0, 1.0);
    Eigen::Vector3d v(n(rng_), n(rng_), n(rng_));
    return v.norm() > 1e-9 ? v.normalized() : Eigen::Vector3d::UnitX();
  }
  // The face plane of axis a nearest to p[a].
  double face(int a, const Eigen::Vector3d& p) const {
    return g_.min()[a] + std::round((p[a] - g_.min()[a]) / g_.resolution()) * g_.resolution();
  }
  double sgn() { return pick(2) ? 1.0 : -1.0; }

  const GridGeometry& g_;
  std::mt19937_64 rng_;
};

uint64_t bits(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

void expect_same_maps(const OccupancyGrid& a, const OccupancyGrid& b, const std::string& where) {
  for (int64_t i = 0; i < a.num_cells(); ++i) {
    ASSERT_EQ(a.log_odds(i), b.log_odds(i)) << where << " cell " << i;
    ASSERT_EQ(a.observed(i), b.observed(i)) << where << " cell " << i;
    ASSERT_EQ(a.roi(i), b.roi(i)) << where << " cell " << i;
    const float da = a.distance(i), db = b.distance(i);
    ASSERT_EQ(std::memcmp(&da, &db, sizeof da), 0) << where << " cell " << i << ": " << da << " vs " << db;
  }
}

// Many scans from many poses into one pair of maps (so cells reach the clamps
// and the distances their minima), on grids whose box is and is not aligned
// with the resolution, in 3D and 2D, with and without eq. 1, on every build.
void run_equality(const GridGeometry& g, uint64_t seed, int scans, int points_per_scan, bool fans = false) {
  testing::for_each_build([&](int build) {
    OccupancyGrid fast(g), ref(g);
    for (int64_t i = 0; i < g.num_cells(); i += 3) {  // ROI cells, so the ROI sum is exercised
      fast.set_roi(i, true);
      ref.set_roi(i, true);
    }
    ScanIntegrator integ(g);
    testing::LegacyScanIntegrator legacy(g);
    ScanMaker make(g, seed);
    Eigen::Vector3d o = make.origin();
    int64_t hits = 0, missed = 0;
    Points last;
    ScanOptions last_opt;
    for (int s = 0; s < scans; ++s) {
      if (s % 4 == 0) o = make.origin();  // a few scans from each pose, as a robot revisits
      ScanOptions opt;
      opt.max_range = make.uniform(0.5, 2.0) * g.resolution() * 8;
      opt.update_distance = make.pick(3) != 0;
      opt.distance_max = make.uniform(0.3, 3.0) * opt.max_range;
      // Or a whole number of face or cube diagonals: from an origin on a cell
      // corner, eq. 1 extends the rays through grid vertices to grid vertices,
      // where an unsteered lane can go astray after lowering distances.
      if (make.pick(3) == 0) opt.distance_max = g.resolution() * (1 + make.pick(6)) * std::sqrt(2.0 + make.pick(2));
      if (g.is_planar()) o.z() = g.min().z() + 0.5 * g.resolution();
      // Fans: four frames from each pose, the last one the third again (a revisit).
      const bool again = fans && s % 4 == 3;
      if (again) opt = last_opt;
      Points pts = !fans    ? make.scan(o, points_per_scan, opt.max_range)
                   : again ? last
                           : make.fan(o, 40 + make.pick(40), 20 + make.pick(30), make.uniform(0.2, 1.6), opt.max_range);
      last = pts;
      last_opt = opt;
      if (g.is_planar())
        for (auto& p : pts) p.z() = static_cast<float>(o.z());
      const ScanReport a = integ.integrate(fast, o, pts, opt);
      const ScanReport b = legacy.integrate(ref, o, pts, opt);
      const std::string where = "build " + std::to_string(build) + " scan " + std::to_string(s);
      ASSERT_EQ(a.rays, b.rays) << where;
      ASSERT_EQ(a.hits, b.hits) << where;
      ASSERT_EQ(a.no_return, b.no_return) << where;
      ASSERT_EQ(a.skipped_nonfinite, b.skipped_nonfinite) << where;
      ASSERT_EQ(a.cells_hit, b.cells_hit) << where;
      ASSERT_EQ(a.cells_missed, b.cells_missed) << where;
      ASSERT_EQ(bits(fast.map_entropy_bits()), bits(ref.map_entropy_bits())) << where;
      ASSERT_EQ(bits(fast.roi_entropy_bits()), bits(ref.roi_entropy_bits())) << where;
      if (s % 16 == 15 || s + 1 == scans) expect_same_maps(fast, ref, where);
      if (::testing::Test::HasFatalFailure()) break;
      hits += a.cells_hit;
      missed += a.cells_missed;
    }
    // The scans did real work: many cells hit and missed, some at the clamps.
    EXPECT_GT(hits, scans * 5);
    EXPECT_GT(missed, scans * 20);
    int64_t at_free_clamp = 0;
    for (int64_t i = 0; i < g.num_cells(); ++i) at_free_clamp += fast.at_free_clamp(i);
    EXPECT_GT(at_free_clamp, 5);
  });
}

TEST(ScanIntegratorEquality, AlignedGrid3D) { run_equality(GridGeometry({-3, -2, -1}, {3, 2.5, 2}, 0.25), 1, 400, 600); }

TEST(ScanIntegratorEquality, UnalignedGrid3D) {
  run_equality(GridGeometry({-2.9, -2.05, -1.1}, {3.1, 2.3, 1.7}, 0.3), 2, 400, 600);
}

TEST(ScanIntegratorEquality, FineGrid3D) { run_equality(GridGeometry({-2, -2, -1}, {2, 2, 1}, 0.125), 3, 200, 800); }

// Depth-camera frames: dense fans of rays in image order whose neighbours
// share their walks, around axes, diagonals and directions through grid
// vertices, from origins on cell corners and faces, with revisits.
TEST(ScanIntegratorEquality, CameraFrames) {
  run_equality(GridGeometry({-3, -2, -1}, {3, 2.5, 2}, 0.25), 5, 160, 0, true);
  run_equality(GridGeometry({-2.9, -2.05, -1.1}, {3.1, 2.3, 1.7}, 0.3), 6, 160, 0, true);
}

// Walks that go astray, built so that they do whatever the random scans
// hold: from an origin on a grid vertex, rays to vertices tie at their last
// crossings, where an unsteered lane chooses a finished axis. (2, -2, 0)
// strays with its index and x count wrong, (0, 2, -2) with its index only;
// with eq. 1 and d_max = 2 sqrt 2 the extension ends on (4, -4, 0), and the
// stray lane lowers a cell off its ray before its check (an undo). Eight of
// each fill the lanes of every build; the scans repeat, so later ones find
// their cells touched and lowered.
TEST(ScanIntegratorEquality, StrayWalks) {
  const GridGeometry g({-6, -6, -6}, {6, 6, 6}, 1.0);
  const Eigen::Vector3d o(0, 0, 0);
  Points pts;
  for (const auto& p : {Eigen::Vector3f(2, -2, 0), Eigen::Vector3f(0, 2, -2), Eigen::Vector3f(-2, 0, 2)}) {
    pts.insert(pts.end(), 8, p);
  }
  testing::for_each_build([&](int build) {
    OccupancyGrid fast(g), ref(g);
    ScanIntegrator integ(g);
    testing::LegacyScanIntegrator legacy(g);
    for (int s = 0; s < 4; ++s) {
      ScanOptions opt;
      opt.max_range = 8.0;
      opt.update_distance = s % 2 == 1;
      opt.distance_max = 2.0 * std::sqrt(2.0);
      const ScanReport a = integ.integrate(fast, o, pts, opt);
      const ScanReport b = legacy.integrate(ref, o, pts, opt);
      const std::string where = "build " + std::to_string(build) + " scan " + std::to_string(s);
      ASSERT_EQ(a.cells_missed, b.cells_missed) << where;
      ASSERT_EQ(a.cells_hit, b.cells_hit) << where;
      ASSERT_EQ(bits(fast.map_entropy_bits()), bits(ref.map_entropy_bits())) << where;
      expect_same_maps(fast, ref, where);
    }
  });
}

TEST(ScanIntegratorEquality, PlanarGrid) {
  run_equality(GridGeometry::Planar({-3, -3}, {3, 3}, 0.25), 4, 400, 400);
}

}  // namespace
}  // namespace coexplore
