// The paper's 2D example (figs. 3-4): the map after the human scan, and the
// qualitative findings the figures show, checked on the computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "coexplore/base/config_file.h"
#include "coexplore/experiments/heatmap2d.h"
#include "coexplore/objective/evaluate.h"

namespace coexplore {
namespace {

const Heatmap2D& example() {
  static const Heatmap2D h = compute_heatmap2d(Heatmap2DParams{});
  return h;
}

size_t at(int x, int y) { return size_t(y) * 100 + x; }

double mean_where(const std::vector<double>& v, const std::function<bool(size_t)>& keep) {
  double s = 0;
  int n = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    if (keep(i) && !std::isnan(v[i])) {
      s += v[i];
      ++n;
    }
  }
  return n ? s / n : NAN;
}

TEST(Heatmap2D, MapAfterTheHumanScan) {
  const Heatmap2D& h = example();
  ASSERT_EQ(h.width, 100);
  ASSERT_EQ(h.height, 100);
  EXPECT_EQ(h.codes[at(50, 0)], kFreeCode);          // the human's cell
  EXPECT_EQ(h.codes[at(50, 30)], kOccupiedCode);     // the obstacle's face
  EXPECT_EQ(h.codes[at(50, 60)], kUnknownInsideRoi);  // occluded ROI behind it
  EXPECT_EQ(h.codes[at(2, 10)], kUnknownOutsideRoi); // outside the human's 87 degree FoV
  EXPECT_EQ(h.codes[at(5, 50)], kFreeCode);          // seen, outside the ROI wedge
  EXPECT_FALSE(h.map.roi(int64_t(at(5, 50))));
  EXPECT_TRUE(h.map.roi(int64_t(at(50, 90))));
  // Occupied cells have no value; every other cell has all six.
  for (size_t i = 0; i < h.codes.size(); ++i) {
    EXPECT_EQ(std::isnan(h.oavi[i]), h.codes[i] == kOccupiedCode) << i;
    EXPECT_EQ(std::isnan(h.csqmi[i]), h.codes[i] == kOccupiedCode) << i;
  }
  // Unknown cells behind the obstacle got distances from the extended human rays.
  EXPECT_LT(h.map.distance(int64_t(at(50, 35))), 0.6f);
  EXPECT_TRUE(std::isinf(h.map.distance(int64_t(at(50, 90)))));
}

TEST(Heatmap2D, CsqmiHasNoPreferenceForTheRoi) {
  const Heatmap2D& h = example();
  const double in = mean_where(h.csqmi, [&](size_t i) { return h.codes[i] == kUnknownInsideRoi; });
  const double out = mean_where(h.csqmi, [&](size_t i) { return h.codes[i] == kUnknownOutsideRoi; });
  EXPECT_NEAR(in / out, 1.0, 0.1) << in << " vs " << out;
  // Exactly: clearing the ROI flags changes no CSQMI value.
  OccupancyGrid no_roi = h.map;
  for (int64_t i = 0; i < no_roi.num_cells(); ++i) no_roi.set_roi(i, false);
  const Heatmap2DParams p;
  const RayPattern rays = planar_fan_pattern(p.objective.resolved_planar_beams(p.resolution));
  for (auto [x, y] : {std::pair{50, 60}, {10, 80}, {50, 10}, {70, 40}}) {
    Eigen::Isometry3d vp = Eigen::Isometry3d::Identity();
    vp.translation() = h.map.geometry().center(CellIndex(x, y, 0));
    EXPECT_EQ(evaluate_viewpoint(no_roi, vp, rays, p.objective).csqmi, h.csqmi[at(x, y)]);
  }
}

TEST(Heatmap2D, RoiCsqmiIsHighestInTheOccludedRoi) {
  const Heatmap2D& h = example();
  size_t best = 0;
  for (size_t i = 0; i < h.roi_csqmi.size(); ++i) {
    if (!std::isnan(h.roi_csqmi[i]) && (std::isnan(h.roi_csqmi[best]) || h.roi_csqmi[i] > h.roi_csqmi[best])) {
      best = i;
    }
  }
  EXPECT_EQ(h.codes[best], kUnknownInsideRoi);
  const double occluded = mean_where(h.roi_csqmi, [&](size_t i) { return h.codes[i] == kUnknownInsideRoi; });
  const double outside = mean_where(h.roi_csqmi, [&](size_t i) { return h.codes[i] == kUnknownOutsideRoi; });
  const double free = mean_where(h.roi_csqmi, [&](size_t i) { return h.codes[i] == kFreeCode; });
  EXPECT_GT(occluded, 10 * outside);
  EXPECT_GT(occluded, 2 * free);
}

TEST(Heatmap2D, OaviFallsOffWithDistanceBehindTheObstacleUnlikeRoiCsqmi) {
  const Heatmap2D& h = example();
  // Occluded ROI cells of the obstacle's columns, in bands of 10 rows behind it.
  auto band_mean = [&](const std::vector<double>& v, int y0) {
    return mean_where(v, [&](size_t i) {
      const int x = int(i % 100), y = int(i / 100);
      return x >= 45 && x <= 55 && y >= y0 && y < y0 + 10 && h.codes[i] == kUnknownInsideRoi && !h.truth[i];
    });
  };
  double prev = INFINITY;
  for (int y0 = 32; y0 <= 62; y0 += 10) {
    const double m = band_mean(h.oavi, y0);
    EXPECT_LT(m, prev) << "rows " << y0;
    prev = m;
  }
  const double oavi_ratio = band_mean(h.oavi, 32) / band_mean(h.oavi, 62);
  const double roi_ratio = band_mean(h.roi_csqmi, 32) / band_mean(h.roi_csqmi, 62);
  EXPECT_GT(oavi_ratio, 5.0);
  EXPECT_NEAR(roi_ratio, 1.0, 0.05);  // ROI-CSQMI weighs the occluded region flatly
  // OAVI's best viewpoint is in the occluded ROI right behind the obstacle.
  size_t best = 0;
  for (size_t i = 0; i < h.oavi.size(); ++i) {
    if (!std::isnan(h.oavi[i]) && (std::isnan(h.oavi[best]) || h.oavi[i] > h.oavi[best])) best = i;
  }
  EXPECT_EQ(h.codes[best], kUnknownInsideRoi);
  EXPECT_LE(int(best / 100), 40);
}

TEST(Heatmap2D, CsvFilesHaveOneRowPerYAndEmptyFieldsForOccupiedCells) {
  const Heatmap2D& h = example();
  const auto files = heatmap2d_csv_files(h);
  ASSERT_EQ(files.size(), 9u);
  for (const auto& [name, text] : files) {
    std::istringstream in(text);
    std::string line;
    int rows = 0;
    while (std::getline(in, line)) {
      EXPECT_EQ(std::count(line.begin(), line.end(), ','), 99) << name;
      if (name == "oavi.csv" && rows == 30) {
        EXPECT_NE(line.find(",,"), std::string::npos);  // obstacle face: empty fields
      }
      ++rows;
    }
    EXPECT_EQ(rows, 100) << name;
  }
  EXPECT_EQ(files[0].first, "map.csv");
  EXPECT_EQ(grid_csv({1.5, NAN, 2, 3}, 2, 2), "1.5,\n2,3\n");
}

Heatmap2DParams parse_string(const std::string& text) {
  ConfigFile file = ConfigFile::from_string(text);
  return parse_heatmap2d_params(file);
}

std::string error_of(const std::string& text) {
  try {
    parse_string(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(Heatmap2D, ConfigIsStrict) {
  const Heatmap2DParams p = parse_string(
      "heatmap: {cells: 50, obstacle: [20, 15, 30, 16], human_cell: [25, 0]}\n"
      "objective: {alpha_pa: 0.1, planar_beams: 90}");
  EXPECT_EQ(p.cells, 50);
  EXPECT_EQ(p.obstacle[2], 30);
  EXPECT_EQ(p.objective.alpha_pa, 0.1);
  EXPECT_EQ(p.objective.max_range, 3.0);  // the example's default survives a partial section
  EXPECT_EQ(parse_string("").cells, 100);
  EXPECT_NE(error_of("heatmap: {beams: 3}").find("1: heatmap.beams: unknown key (allowed: cells, "), std::string::npos);
  EXPECT_EQ(error_of("plot: {}"), "1: plot: unknown top-level key (known: heatmap, objective)");
  EXPECT_EQ(error_of("objective: {alpha_roi: -1}"),
            "1: objective: alpha_roi must be finite and non-negative, got -1");
  EXPECT_EQ(error_of("heatmap: {human_cell: [200, 0]}"),
            "1: heatmap: heatmap.human_cell (200, 0) is outside the 100 x 100 grid");
  EXPECT_EQ(error_of("heatmap:\n  obstacle: [1, 2, 3]"), "2: heatmap.obstacle: expected a list of 4 values, got 3");
}

}  // namespace
}  // namespace coexplore
