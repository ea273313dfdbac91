#pragma once
// The paper's 2D numerical example (figures 3 and 4): a 100 x 100 grid with
// an obstacle in front of a human at cell (50, 0) facing +y, one simulated
// human range scan fused into the map, and every objective evaluated for an
// omnidirectional range sensor at the centre of every non-occupied cell.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "coexplore/map/occupancy_grid.h"
#include "coexplore/map/occupancy_model.h"
#include "coexplore/objective/params.h"

namespace coexplore {

class ConfigFile;

/// The scene and sensors of the example. Cells are indexed (x, y) = (column, row),
/// 0..cells-1; the grid spans [0, cells * resolution)^2 metres.
struct Heatmap2DParams {
  int cells = 100;
  /// 0.1 m: the 10 m square keeps the human's 10 m range (Table I) inside the grid.
  double resolution = 0.1;
  Eigen::Vector2i human_cell{50, 0};
  /// Human sensor (Table I simulation: 10 m, downsampling 4, FoV percentage 40%);
  /// the scan is the optical-axis row of a D455 depth image.
  double human_range = 10.0;
  int human_downsample = 4;
  double human_fov_fraction = 0.4;
  /// Inverse sensor model of the one human scan. The figure draws the scan's
  /// cells as known (white free, black occupied), so the default treats it as
  /// near-certain: free cells go to 0.001, hit cells to 0.999. With OctoMap's
  /// one-update values (0.4 / 0.7) observed cells would keep 0.97 / 0.88 bits and
  /// look almost unknown to every objective.
  OccupancyModel human_model{0.999, 0.001, 0.001, 0.999};
  /// The obstacle: inclusive cell rectangle {x0, y0, x1, y1}. A thin wall
  /// narrower than the ROI wedge, so part of the ROI beyond it stays visible.
  std::array<int, 4> obstacle{44, 30, 56, 31};
  /// The evaluated sensor: max_range 3 m (d_max; 30 cells, so a viewpoint sees
  /// a neighbourhood rather than half the map) and the default fan of
  /// ceil(2 pi * range / resolution) = 189 beams, about one ray per cell at max
  /// range. Range noise sigma = resolution / 3, the ratio of the 3D study
  /// (0.1 m at 0.3 m).
  ObjectiveParams objective = [] {
    ObjectiveParams p;
    p.max_range = 3.0;
    p.range_sigma = 0.1 / 3.0;
    return p;
  }();

  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// Map codes of map.csv.
enum MapCode : int8_t { kUnknownOutsideRoi = 0, kUnknownInsideRoi = 1, kFreeCode = 2, kOccupiedCode = 3 };

/// The example's results, row-major with row = y, column = x. Objective values
/// of occupied cells (code 3) are NaN.
struct Heatmap2D {
  int width = 0, height = 0;
  OccupancyGrid map;           ///< after the human scan
  std::vector<uint8_t> truth;  ///< 1 where the environment is occupied
  std::vector<int8_t> codes;   ///< MapCode per cell
  std::vector<double> csqmi, roi_csqmi, uncertainty, roi, proximity, oavi;
};

/// Builds the scene, fuses the human scan (mark_roi with a planar RoiFrustum,
/// ScanIntegrator with the in-plane rays ray-cast through the true grid) and
/// evaluates all objectives in parallel (deterministic for any thread count).
Heatmap2D compute_heatmap2d(const Heatmap2DParams& params);

/// Reads a config that may hold a `heatmap` section (keys: cells,
/// resolution, human_cell [x, y], human_range, human_downsample,
/// human_fov_fraction, obstacle [x0, y0, x1, y1], human_p_hit, human_p_miss,
/// human_p_min, human_p_max) and an `objective` section
/// (parse_objective_params), and nothing else; the result is validated.
/// Unknown keys throw a ConfigError naming them.
Heatmap2DParams parse_heatmap2d_params(ConfigFile& file);

/// The output files (name, contents): map.csv, environment.csv (1 = occupied
/// in the true scene, 0 = free), roi_mask.csv (1 = roi
/// flag set, any state), csqmi.csv, roi_csqmi.csv,
/// uncertainty.csv, roi.csv, proximity.csv, oavi.csv. Each is `height` rows of
/// `width` comma-separated values, an empty field for NaN (occupied cells).
std::vector<std::pair<std::string, std::string>> heatmap2d_csv_files(const Heatmap2D& h);

/// One grid of values as CSV rows (row = y); NaN becomes an empty field.
std::string grid_csv(const std::vector<double>& values, int width, int height);

}  // namespace coexplore
