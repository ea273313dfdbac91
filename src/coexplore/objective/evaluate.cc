#include "coexplore/objective/evaluate.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

#include "coexplore/base/allocation.h"
#include "coexplore/map/entropy.h"
#include "coexplore/map/ray_caster.h"

namespace coexplore {
namespace {

// Occupancy and entropy of an observed cell, memoised by the log-odds' bit
// pattern: a map holds few distinct log-odds values (sums of l_hit and l_miss,
// clamped), and exp/log1p per cell dominated scoring after a scan. Exact: a
// hit returns the values computed from the same float. The memo is valid for
// one clamp rule (cell_occupancy's); configure() clears it when that changes.
struct LogOddsMemo {
  static constexpr int kSize = 512;
  uint32_t key[kSize];
  double o[kSize], h[kSize];
  CsqmiCellFactors f[kSize];
  ClampRule rule{0.0, 0.0, false};
  bool configured = false;
  void configure(const ClampRule& r) {
    if (configured && r.certain == rule.certain && r.free_at_or_below == rule.free_at_or_below &&
        r.occupied_at_or_above == rule.occupied_at_or_above) {
      return;
    }
    rule = r;
    configured = true;
    std::fill(std::begin(key), std::end(key), 0xFFFFFFFFu);  // a NaN: never a key
  }
  void lookup(float l, double& out_o, double& out_h, CsqmiCellFactors& out_f) {
    const uint32_t bits = std::bit_cast<uint32_t>(l);
    const uint32_t slot = (bits * 2654435761u) >> 23;  // top 9 bits
    if (key[slot] != bits) {
      key[slot] = bits;
      const CellOccupancy c = cell_occupancy(l, rule);
      o[slot] = c.o;
      h[slot] = c.entropy;
      f[slot] = csqmi_cell_factors(c.o);
    }
    out_o = o[slot];
    out_h = h[slot];
    out_f = f[slot];
  }
};

// OAVI over the distinct cells of one viewpoint (ObjectiveParams::oavi_distinct_cells):
// each touched cell's terms once, with the largest I_UA any ray gives it, summed
// in the order the cells were first reached (deterministic, rays in pattern order).
struct DistinctCells {
  struct Terms {
    double ua, roi, proximity;
  };
  std::vector<uint32_t> stamp;  // per map cell: the viewpoint that last touched it
  std::vector<uint32_t> slot;   // per map cell: its place in `terms`
  std::vector<int64_t> cells;
  std::vector<Terms> terms;
  uint32_t epoch = 0;
  void begin(size_t num_cells) {
    // Both sizes: a failed allocation may leave one array grown and not the other.
    if (stamp.size() != num_cells || slot.size() != num_cells || ++epoch == 0) {
      naming_out_of_memory("the objective's per-cell scratch (8 bytes a map cell, one per thread)", [&] {
        stamp.assign(num_cells, 0);
        slot.resize(num_cells);
      });
      epoch = 1;
    }
    cells.clear();
    terms.clear();
  }
  void add(int64_t idx, double ua, double iroi, double ipa) {
    if (stamp[idx] != epoch) {
      stamp[idx] = epoch;
      slot[idx] = static_cast<uint32_t>(terms.size());
      cells.push_back(idx);
      terms.push_back({ua, iroi, ipa});
    } else {
      Terms& t = terms[slot[idx]];
      t.ua = std::max(t.ua, ua);
    }
  }
  OaviTerms sum() const {
    OaviTerms out;
    for (const Terms& t : terms) {
      out.uncertainty += t.ua;
      out.roi += t.roi;
      out.proximity += t.proximity;
      out.oavi += t.ua * t.roi * t.proximity;
    }
    return out;
  }
};

// Per-thread work arrays, grown once and reused: scoring allocates nothing per ray.
struct Scratch {
  std::vector<int64_t> index;  // four rays' cells, lane-interleaved (RayCaster::cast4)
  std::vector<double> mu;
  CsqmiScratch csqmi, roi_csqmi;
  LogOddsMemo memo;
  DistinctCells distinct;
};

Scratch& thread_scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

ClampRule ClampRule::from(const ObjectiveParams& p, const OccupancyModel& model) {
  return {model.certain_free_log_odds(), model.certain_occupied_log_odds(), p.clamped_cells_certain};
}

CellOccupancy cell_occupancy(float l, const ClampRule& rule) {
  if (rule.certain) {
    if (l <= rule.free_at_or_below) return {0.0, 0.0};
    if (l >= rule.occupied_at_or_above) return {1.0, 0.0};
  }
  return {probability_from_log_odds(l), binary_entropy_log_odds(l)};
}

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
  const float* dist = map.distance_data();
  const double range = params.max_range;
  const double sigma = params.range_sigma;
  const double band = params.csqmi_band_sigmas;

  Scratch& s = thread_scratch();
  s.memo.configure(ClampRule::from(params, map.model()));
  const size_t cap = RayCaster::max_ray_cells(g, range);
  if (s.index.size() < 4 * cap || s.mu.size() < 4 * cap) {
    s.index.resize(4 * cap);
    s.mu.resize(4 * cap);
  }
  const RayCaster caster(g, origin);
  const bool distinct = mask.oavi && params.oavi_distinct_cells;
  if (distinct) s.distinct.begin(static_cast<size_t>(g.num_cells()));
  ViewpointEvaluation ev;
  // One ray's cells into every selected objective, rays in pattern order:
  // cell i of the ray is index[4 i], mu[4 i] (cast4's lanes).
  auto add_ray = [&](const int64_t* index, const double* mus, size_t n) {
    if (n == 0) return;
    // A certain-occupied cell (o = 1) ends a CSQMI beam exactly: every later
    // event has probability 0, and the later cells' q_j factors cancel between
    // the formula's three terms. ROI-CSQMI's beam ends at such a cell only if it
    // lies in the ROI (cells outside the ROI are not part of that beam). A
    // certain-free cell (o = 0) is left out of both beams, bit for bit: its
    // p and w are 0 and its q and 1 - o are 1, so it adds exact zeros to every
    // sum and multiplies every product by exactly 1.
    CsqmiBeam beam, roi_beam;
    if (mask.csqmi) beam = csqmi_begin(s.csqmi, n);
    if (mask.roi_csqmi) roi_beam = csqmi_begin(s.roi_csqmi, n);
    bool csqmi_open = mask.csqmi, roi_open = mask.roi_csqmi;
    bool csqmi_all_roi = true;  // every CSQMI cell in the ROI: both beams are the same
    // OAVI's per-ray sums, in beam_oavi's order of operations (same bits).
    OaviTerms t;
    double pv = 1.0;
    for (size_t i = 0; i < n; ++i) {
      const int64_t idx = index[4 * i];
      const bool observed = map.observed(idx);
      const bool roi = map.roi(idx);
      // An unknown cell has log-odds 0 exactly: o = 0.5, H = 1 bit.
      double o = 0.5, h = 1.0;
      CsqmiCellFactors cf{0.5, 0.5};
      if (observed) s.memo.lookup(log_odds[idx], o, h, cf);
      if (mask.csqmi && csqmi_open && o != 0.0) {
        beam.add(o, cf, mus[4 * i]);
        csqmi_open = o != 1.0;
        csqmi_all_roi = csqmi_all_roi && roi;
      }
      if (mask.roi_csqmi && roi_open && roi && o != 0.0) {
        roi_beam.add(o, cf, mus[4 * i]);
        roi_open = o != 1.0;
      }
      if (mask.oavi) {
        const double ua = h * pv;
        pv *= 1.0 - o;
        const double iroi = oavi_roi_weight(roi, params.alpha_roi);
        const double ipa = oavi_proximity_weight(observed, double(dist[idx]), range, params.alpha_pa);
        if (distinct) {
          s.distinct.add(idx, ua, iroi, ipa);
          continue;
        }
        t.uncertainty += ua;
        t.roi += iroi;
        t.proximity += ipa;
        t.oavi += ua * iroi * ipa;
      } else if (!csqmi_open && !roi_open) {
        break;
      }
    }
    // A beam of no cells (all certain free) is worth exactly 0, as beam_csqmi
    // says; skipping the call keeps that.
    double beam_value = 0.0;
    if (mask.csqmi && beam.n > 0) {
      beam_value = csqmi_finish(beam, range, sigma, band);
      ev.csqmi += beam_value;
    }
    if (mask.roi_csqmi && roi_beam.n > 0) {
      // When the ROI beam is the CSQMI beam (same cells in the same order), its
      // value is the same computation: reuse it (exact).
      if (!(mask.csqmi && csqmi_all_roi && roi_beam.n == beam.n)) {
        beam_value = csqmi_finish(roi_beam, range, sigma, band);
      }
      ev.roi_csqmi += beam_value;
    }
    if (mask.oavi && !distinct) ev.oavi += t;
  };
  // Rays cast four at a time (RayCaster::cast4), then scored one after the other.
  const auto& dirs = rays.directions;
  auto world_dir = [&](size_t k) { return rays.world_frame ? dirs[k] : Eigen::Vector3d(rot * dirs[k]); };
  for (size_t k = 0; k < dirs.size(); k += 4) {
    const size_t group = std::min<size_t>(4, dirs.size() - k);
    // A short last group repeats its last ray; the copies are not scored.
    Eigen::Vector3d d[4];
    for (size_t r = 0; r < 4; ++r) d[r] = world_dir(k + std::min(r, group - 1));
    size_t count[4];
    caster.cast4(d, range, s.index.data(), s.mu.data(), count);
    for (size_t r = 0; r < group; ++r) add_ray(s.index.data() + r, s.mu.data() + r, count[r]);
  }
  if (distinct) ev.oavi = s.distinct.sum();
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
