#include "coexplore/objective/evaluate.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "coexplore/map/entropy.h"

namespace coexplore {
namespace {

// Per-thread work arrays, grown once and reused: scoring allocates nothing per ray.
struct Scratch {
  std::vector<RayCell> cells;
  std::vector<double> o, mu, o_roi, mu_roi;
  std::vector<OaviCell> oavi;
  CsqmiScratch csqmi;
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

ViewpointEvaluation evaluate_viewpoint(const OccupancyGrid& map, const Eigen::Isometry3d& pose,
                                       const RayPattern& rays, const ObjectiveParams& params,
                                       EvaluationMask mask) {
  const Eigen::Vector3d origin = pose.translation();
  check_viewpoint_inside(map, origin);
  const GridGeometry& g = map.geometry();
  const Eigen::Matrix3d rot = pose.linear();
  const float* log_odds = map.log_odds_data();
  const uint8_t* flags = map.flags_data();
  const float* dist = map.distance_data();
  const double range = params.max_range;
  const double sigma = params.range_sigma;
  const double band = params.csqmi_band_sigmas;

  Scratch& s = thread_scratch();
  ViewpointEvaluation ev;
  for (const Eigen::Vector3d& d_ray : rays.directions) {
    const Eigen::Vector3d dir = rays.world_frame ? d_ray : Eigen::Vector3d(rot * d_ray);
    s.cells.clear();
    cast_ray(g, origin, dir, range, s.cells);
    const size_t n = s.cells.size();
    if (n == 0) continue;
    s.o.resize(n);
    s.mu.resize(n);
    s.o_roi.clear();
    s.mu_roi.clear();
    if (mask.oavi) s.oavi.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const int64_t idx = s.cells[i].index;
      const uint8_t f = flags[idx];
      const bool observed = f & OccupancyGrid::kObserved;
      const double l = log_odds[idx];
      // An unknown cell has log-odds 0 exactly: skip the exponentials.
      const double o = observed ? probability_from_log_odds(l) : 0.5;
      s.o[i] = o;
      s.mu[i] = s.cells[i].mu;
      if (mask.roi_csqmi && (f & OccupancyGrid::kRoi)) {
        s.o_roi.push_back(o);
        s.mu_roi.push_back(s.cells[i].mu);
      }
      if (mask.oavi) {
        s.oavi[i] = {o, observed ? binary_entropy_log_odds(l) : 1.0, bool(f & OccupancyGrid::kRoi),
                     observed, double(dist[idx])};
      }
    }
    if (mask.csqmi) ev.csqmi += beam_csqmi(s.o, s.mu, range, sigma, band, s.csqmi);
    if (mask.roi_csqmi && !s.o_roi.empty()) {
      ev.roi_csqmi += beam_csqmi(s.o_roi, s.mu_roi, range, sigma, band, s.csqmi);
    }
    if (mask.oavi) ev.oavi += beam_oavi(s.oavi, params.alpha_roi, params.alpha_pa, range);
  }
  return ev;
}

}  // namespace coexplore
