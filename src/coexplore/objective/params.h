#pragma once
// Parameters shared by the information objectives (paper Table I,
// METHOD.md §4-§6), their validation and their strict YAML section.

#include <string>
#include <string_view>

namespace coexplore {

class ConfigSection;

/// Tunable values of CSQMI, ROI-CSQMI and OAVI. Defaults are Table I's simulation
/// values where the paper gives one, and our documented choices elsewhere.
struct ObjectiveParams {
  /// OAVI weight of cells outside the ROI (Table I: 0.10).
  double alpha_roi = 0.10;
  /// OAVI proximity weight of cells that are known or far from any surface (Table I: 0.15).
  double alpha_pa = 0.15;
  /// CSQMI range-noise standard deviation sigma (m). 0.1 m: the D455's depth
  /// error at the robot's 5 m range is of that order (about 2% of range), and it
  /// is a third of a 0.3 m cell, so neighbouring cells stay distinguishable.
  double range_sigma = 0.1;
  /// CSQMI kernel support in multiples of sigma: K(x) is taken as 0 for
  /// |x| > band * sigma. +infinity turns the approximation off (exact O(C^2)).
  /// 6 sigma drops kernel values below exp(-9) = 1.2e-4 of K(0).
  double csqmi_band_sigmas = 6.0;
  /// Angular spacing of the cast rays (rad); 0 means resolution / max_range,
  /// i.e. about one ray per cell at max range.
  double ray_spacing = 0.0;
  /// Maximum range of the cast rays (m); also d_max of the OAVI proximity term
  /// (Table I: robot range 5 m).
  double max_range = 5.0;
  /// Beams of the omnidirectional fan used on a planar (2D) map; 0 means
  /// ceil(2 pi / spacing).
  int planar_beams = 0;

  /// Clamped cells count as certain (METHOD.md §4.5, DECISIONS.md). With
  /// OctoMap's clamping (p_min 0.1192, p_max 0.971) a cell at the lower bound keeps H(0.1192) = 0.53 bits, so CSQMI (and OAVI's
  /// I_UA) would rate a ray through known free space above a ray through
  /// unknown space and the robot would stare at known free space. OctoMap
  /// treats clamped nodes as stable, and so do the objectives: with
  /// clamped_cells_certain, an observed cell whose log-odds is at or below
  /// logit(p_min) + tolerance is taken as o = 0, one at or above logit(p_max) - tolerance
  /// as o = 1, both with H = 0. The bounds are the map's own
  /// (OccupancyGrid::model(), its at_free_clamp / at_occupied_clamp). Only
  /// the objectives do this; the map's entropy metric still counts 0.53 bits
  /// per clamped-free cell.
  ///
  /// Treat clamped cells as certain (true, the default) or score them with
  /// their clamped probability as the plain formulas do (false).
  bool clamped_cells_certain = true;

  /// What OAVI's sum runs over (eq. 6, "the raycasted cells"): every cell of
  /// every ray (false, the default: a cell at range r is counted about as often
  /// as rays cross it), or each distinct cell the viewpoint's rays touch once,
  /// with the largest visibility P_V any ray gives it (true; an ablation).
  bool oavi_distinct_cells = false;

  /// Throws std::invalid_argument naming the bad value: a negative alpha,
  /// a non-positive sigma or band, a negative spacing or beam count, a
  /// non-positive max range, or any non-finite value other than an infinite band.
  void validate() const;
  /// The spacing actually used on a grid of `resolution`.
  double resolved_ray_spacing(double resolution) const;
  /// The fan size actually used on a planar grid of `resolution`.
  int resolved_planar_beams(double resolution) const;
};


/// The objective names make_objective accepts: "csqmi", "roi_csqmi", "oavi".
inline constexpr std::string_view kObjectiveNames[] = {"csqmi", "roi_csqmi", "oavi"};

/// Throws std::invalid_argument naming `name` unless it is one of kObjectiveNames.
void check_objective_name(std::string_view name);

/// Reads an objective section (a YAML map) over `defaults`. Keys: alpha_roi,
/// alpha_pa, range_sigma, csqmi_band_sigmas (.inf = exact), ray_spacing,
/// max_range, planar_beams, clamped_cells_certain and oavi_sum (per_ray or
/// distinct_cells). An unknown key, a non-map section or a value of the
/// wrong type throws std::invalid_argument naming it; the result is validated.
/// An absent section returns the (validated) defaults.
ObjectiveParams parse_objective_params(const ConfigSection& section, ObjectiveParams defaults = {});

}  // namespace coexplore
