#include "coexplore/objective/evaluate.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

#include "coexplore/map/entropy.h"

namespace coexplore {
namespace {

// Occupancy and entropy of an observed cell, memoised by the log-odds' bit
// pattern: a map holds few distinct log-odds values (sums of l_hit and l_miss,
// clamped), and exp/log1p per cell dominated scoring after a scan. Exact: a
// hit returns the values computed from the same float.
struct LogOddsMemo {
  static constexpr int kSize = 512;
  uint32_t key[kSize];
  double o[kSize], h[kSize];
  LogOddsMemo() { std::fill(std::begin(key), std::end(key), 0xFFFFFFFFu); }  // a NaN: never a key
  void lookup(float l, double& out_o, double& out_h) {
    const uint32_t bits = std::bit_cast<uint32_t>(l);
    const uint32_t slot = (bits * 2654435761u) >> 23;  // top 9 bits
    if (key[slot] != bits) {
      key[slot] = bits;
      o[slot] = probability_from_log_odds(l);
      h[slot] = binary_entropy_log_odds(l);
    }
    out_o = o[slot];
    out_h = h[slot];
  }
};

// Per-thread work arrays, grown once and reused: scoring allocates nothing per ray.
struct Scratch {
  std::vector<RayCell> cells;
  std::vector<double> o, mu, o_roi, mu_roi;
  std::vector<OaviCell> oavi;
  CsqmiScratch csqmi;
  LogOddsMemo memo;
};

Scratch& thread_scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

void check_viewpoint_inside(const OccupancyGrid& map, const Eigen::Vector3d& p) {
  if (!p.allFinite() || !map.geometry().contains(p)) {
    const auto& g = map.geometry();
    const Eigen::Vector3d hi = g.max();
    throw std::invalid_argument(fmt::format(
        "viewpoint ({}, {}, {}) is outside the map [{}, {}) x [{}, {}) x [{}, {})", p.x(), p.y(), p.z(),
        g.min().x(), hi.x(), g.min().y(), hi.y(), g.min().z(), hi.z()));
  }
}

namespace {

// One instantiation per objective mix, so the per-cell loop carries no dead work.
template <bool kCsqmi, bool kRoiCsqmi, bool kOavi>
ViewpointEvaluation evaluate_impl(const OccupancyGrid& map, const Eigen::Isometry3d& pose,
                                  const RayPattern& rays, const ObjectiveParams& params) {
  constexpr EvaluationMask mask{kCsqmi, kRoiCsqmi, kOavi};
  const Eigen::Vector3d origin = pose.translation();
  const GridGeometry& g = map.geometry();
  const Eigen::Matrix3d rot = pose.linear();
  const float* log_odds = map.log_odds_data();
  const uint8_t* flags = map.flags_data();
  const float* dist = map.distance_data();
  const double range = params.max_range;
  const double sigma = params.range_sigma;
  const double band = params.csqmi_band_sigmas;

  Scratch& s = thread_scratch();
  const size_t cap = RayCaster::max_ray_cells(g, range);
  if (s.cells.size() < cap) {
    s.cells.resize(cap);
    s.o.resize(cap);
    s.mu.resize(cap);
    s.o_roi.resize(cap);
    s.mu_roi.resize(cap);
    s.oavi.resize(cap);
  }
  const RayCaster caster(g, origin);
  ViewpointEvaluation ev;
  for (const Eigen::Vector3d& d_ray : rays.directions) {
    const Eigen::Vector3d dir = rays.world_frame ? d_ray : Eigen::Vector3d(rot * d_ray);
    const size_t n = caster.cast(dir, range, s.cells.data());
    if (n == 0) continue;
    size_t n_roi = 0;
    for (size_t i = 0; i < n; ++i) {
      const int64_t idx = s.cells[i].index;
      const uint8_t f = flags[idx];
      const bool observed = f & OccupancyGrid::kObserved;
      // An unknown cell has log-odds 0 exactly: o = 0.5, H = 1 bit.
      double o = 0.5, h = 1.0;
      if (observed) s.memo.lookup(log_odds[idx], o, h);
      if (mask.csqmi) {
        s.o[i] = o;
        s.mu[i] = s.cells[i].mu;
      }
      if (mask.roi_csqmi && (f & OccupancyGrid::kRoi)) {
        s.o_roi[n_roi] = o;
        s.mu_roi[n_roi++] = s.cells[i].mu;
      }
      if (mask.oavi) {
        s.oavi[i] = {o, h, bool(f & OccupancyGrid::kRoi), observed, double(dist[idx])};
      }
    }
    if (mask.csqmi) {
      ev.csqmi += beam_csqmi({s.o.data(), n}, {s.mu.data(), n}, range, sigma, band, s.csqmi);
    }
    if (mask.roi_csqmi && n_roi > 0) {
      ev.roi_csqmi += beam_csqmi({s.o_roi.data(), n_roi}, {s.mu_roi.data(), n_roi}, range, sigma, band, s.csqmi);
    }
    if (mask.oavi) ev.oavi += beam_oavi({s.oavi.data(), n}, params.alpha_roi, params.alpha_pa, range);
  }
  return ev;
}

}  // namespace

ViewpointEvaluation evaluate_viewpoint(const OccupancyGrid& map, const Eigen::Isometry3d& pose,
                                       const RayPattern& rays, const ObjectiveParams& params,
                                       EvaluationMask m) {
  check_viewpoint_inside(map, pose.translation());
  const int key = (m.csqmi ? 4 : 0) | (m.roi_csqmi ? 2 : 0) | (m.oavi ? 1 : 0);
  switch (key) {
    case 4: return evaluate_impl<true, false, false>(map, pose, rays, params);
    case 2: return evaluate_impl<false, true, false>(map, pose, rays, params);
    case 1: return evaluate_impl<false, false, true>(map, pose, rays, params);
    case 7: return evaluate_impl<true, true, true>(map, pose, rays, params);
    case 6: return evaluate_impl<true, true, false>(map, pose, rays, params);
    case 5: return evaluate_impl<true, false, true>(map, pose, rays, params);
    case 3: return evaluate_impl<false, true, true>(map, pose, rays, params);
    default: return {};
  }
}

}  // namespace coexplore
