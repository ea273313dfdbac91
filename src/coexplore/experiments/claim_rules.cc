// The rules of claims.h: the paper's claims and how report.md judges each.
#include "coexplore/experiments/claims.h"

namespace coexplore {

const std::vector<ClaimRule>& claim_rules() {
  static const std::vector<ClaimRule> rules = {
      {.id = "roi_3x",
       .claim = "ROI-CSQMI and OAVI reduce ROI entropy about 3x faster than CSQMI",
       .paper = "about 3x",
       .quantity = Quantity::kRoiReductionAt,
       .at_s = 60,
       .subjects = {"roi_csqmi", "oavi"},
       .others = {"csqmi"},
       .comparison = Comparison::kRatioInBand,
       .reproduced_min = ratio_band(3).min,
       .reproduced_max = ratio_band(3).max,
       .direction_above = 1,
       .why = "the paper names no time: 60 s is early in the ROI curves (fig. 5), where a rate shows; the band is "
              "half to twice the stated excess of 200%",
       .hardware = "ROI-CSQMI's reduction at 20 s against OAVI's (2x: band 1.5-3x) and CSQMI's (4x: 2.5-7x), the "
                   "same half-to-twice rule; its 20 s was read off the paper's plotted hardware curves, and "
                   "data/paper holds no simulation curves to read a time off"},
      {.id = "roi_csqmi_beats_oavi",
       .claim = "ROI-CSQMI slightly outperforms OAVI on ROI entropy",
       .paper = "",
       .quantity = Quantity::kRoiMean,
       .at_s = kTrialEnd,
       .subjects = {"roi_csqmi"},
       .others = {"oavi"},
       .comparison = Comparison::kAtMost,
       .why = "\"outperforms\" over the whole run is the area under the ROI curve; \"slightly\" sets no size",
       .hardware = "none: the hardware text makes no such claim"},
      {.id = "stays_in_roi",
       .claim = "ROI-CSQMI stays in the ROI once inside, OAVI leaves it after enough views",
       .paper = "",
       .quantity = Quantity::kTimeInRoi,
       .at_s = kTrialEnd,
       .subjects = {"roi_csqmi"},
       .others = {"oavi"},
       .comparison = Comparison::kAbove,
       .why = "the claim is about where the robot flies, which the time inside the frustum measures directly",
       .hardware = "the hardware text states it as the map curve's plateau after 50 s, and the paper's plotted "
                   "curves hold no positions: the map reduction between 50 and 99 s, ROI-CSQMI's smallest"},
      {.id = "csqmi_map_fastest",
       .claim = "CSQMI reduces the total map entropy fastest",
       .paper = "",
       .quantity = Quantity::kMapMeanReduction,
       .at_s = kTrialEnd,
       .subjects = {"csqmi"},
       .others = {"roi_csqmi", "oavi"},
       .comparison = Comparison::kLargestEverywhere,
       .why = "\"fastest\" is a rate, so the whole curve counts, not its end (DECISIONS, Claims); the reductions "
              "at the end are shown beside it and oavi_map_56 judges them",
       .hardware = "the reduction at 99 s relative to H(0): its standard-error test needs a standard error, which "
                   "curves.csv gives per second and not for the area under a curve",
       .beside = Quantity::kMapReductionAt},
      {.id = "oavi_map_56",
       .claim = "By the end OAVI has reduced map entropy 56% more than ROI-CSQMI (hardware: 75%)",
       .paper = "+56%",
       .quantity = Quantity::kMapReductionAt,
       .at_s = kTrialEnd,
       .subjects = {"oavi"},
       .others = {"roi_csqmi"},
       .comparison = Comparison::kExcessInBand,
       .reproduced_min = excess_band(0.56).min,
       .reproduced_max = excess_band(0.56).max,
       .direction_above = 0,
       .why = "the paper words it as a 56% lower final map entropy; with clamped log-odds only a ratio of "
              "reductions can hold (METHOD.md §9.2); the band is half to twice the stated excess",
       .hardware = "the same measure at 99 s against the hardware's 75%: band +37.5% to +150%, the same "
                   "half-to-twice rule"},
      {.id = "oavi_nearest_first",
       .claim = "OAVI explores the occluded region closest to the human first",
       .paper = "",
       .quantity = Quantity::kEarlyOccludedDistance,
       .at_s = kTrialEnd,
       .subjects = {"oavi"},
       .others = {"roi_csqmi"},
       .comparison = Comparison::kBelow,
       .why = "fig. 7 shows an order of exploration: the first 100 occluded cells seen stand for \"first\" "
              "(DECISIONS, Trials)",
       .hardware = "none: a simulation claim (fig. 7)"},
      {.id = "planning_times_close",
       .claim = "Planning times are close across objectives",
       .paper = "CSQMI 27 ms, ROI-CSQMI 22 ms, OAVI 36 ms (robot computer)",
       .quantity = Quantity::kPlanMs,
       .at_s = kTrialEnd,
       .subjects = {},
       .others = {},
       .comparison = Comparison::kSpreadAtMost,
       .reproduced_max = 2,
       .why = "the paper's own spread (Table II) is 36 / 22 = 1.6",
       .hardware = "none: Table II is judged in report.md only"},
  };
  return rules;
}

}  // namespace coexplore
