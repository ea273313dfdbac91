#include "coexplore/objective/params.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "coexplore/base/config_file.h"

namespace coexplore {

void ObjectiveParams::validate() const {
  auto finite_nonneg = [](std::string_view what, double v) {
    if (!(std::isfinite(v) && v >= 0.0)) {
      throw std::invalid_argument(fmt::format("{} must be finite and non-negative, got {}", what, v));
    }
  };
  finite_nonneg("alpha_roi", alpha_roi);
  finite_nonneg("alpha_pa", alpha_pa);
  if (!(std::isfinite(range_sigma) && range_sigma > 0.0)) {
    throw std::invalid_argument(fmt::format("range_sigma must be positive, got {}", range_sigma));
  }
  if (!(csqmi_band_sigmas > 0.0)) {  // +inf allowed: band off
    throw std::invalid_argument(
        fmt::format("csqmi_band_sigmas must be positive (or .inf), got {}", csqmi_band_sigmas));
  }
  finite_nonneg("ray_spacing", ray_spacing);
  if (!(std::isfinite(max_range) && max_range > 0.0)) {
    throw std::invalid_argument(fmt::format("max_range must be positive, got {}", max_range));
  }
  if (planar_beams < 0) {
    throw std::invalid_argument(fmt::format("planar_beams must be non-negative, got {}", planar_beams));
  }
}

double ObjectiveParams::resolved_ray_spacing(double resolution) const {
  return ray_spacing > 0.0 ? ray_spacing : resolution / max_range;
}

int ObjectiveParams::resolved_planar_beams(double resolution) const {
  if (planar_beams > 0) return planar_beams;
  return std::max(1, static_cast<int>(std::ceil(2.0 * M_PI / resolved_ray_spacing(resolution) - 1e-9)));
}

void check_objective_name(std::string_view name) {
  if (std::find(std::begin(kObjectiveNames), std::end(kObjectiveNames), name) ==
      std::end(kObjectiveNames)) {
    throw std::invalid_argument(
        fmt::format("unknown objective '{}' (expected csqmi, roi_csqmi or oavi)", name));
  }
}

ObjectiveParams parse_objective_params(const ConfigSection& s, ObjectiveParams p) {
  s.check_keys({"alpha_roi", "alpha_pa", "range_sigma", "csqmi_band_sigmas", "ray_spacing", "max_range",
                "planar_beams", "clamped_cells_certain",
                "oavi_sum"});
  p.alpha_roi = s.get("alpha_roi", p.alpha_roi);
  p.alpha_pa = s.get("alpha_pa", p.alpha_pa);
  p.range_sigma = s.get("range_sigma", p.range_sigma);
  p.csqmi_band_sigmas = s.get("csqmi_band_sigmas", p.csqmi_band_sigmas);
  p.ray_spacing = s.get("ray_spacing", p.ray_spacing);
  p.max_range = s.get("max_range", p.max_range);
  p.planar_beams = s.get("planar_beams", p.planar_beams);
  p.clamped_cells_certain = s.get("clamped_cells_certain", p.clamped_cells_certain);
  p.oavi_distinct_cells =
      s.choice("oavi_sum", p.oavi_distinct_cells, {{"per_ray", false}, {"distinct_cells", true}});
  s.checked([&] { p.validate(); });
  return p;
}

}  // namespace coexplore
