#include "coexplore/experiments/heatmap2d.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "coexplore/base/config_file.h"
#include "coexplore/map/roi_frustum.h"
#include "coexplore/map/scan_integrator.h"
#include "coexplore/map/voxel_traversal.h"
#include "coexplore/objective/evaluate.h"
#include "coexplore/sensor/depth_camera.h"
#include "coexplore/sensor/frames.h"

namespace coexplore {

void Heatmap2DParams::validate() const {
  if (cells < 2) throw std::invalid_argument(fmt::format("heatmap.cells must be at least 2, got {}", cells));
  if (!(resolution > 0 && std::isfinite(resolution))) {
    throw std::invalid_argument(fmt::format("heatmap.resolution must be positive, got {}", resolution));
  }
  auto in = [&](int v) { return v >= 0 && v < cells; };
  if (!in(human_cell.x()) || !in(human_cell.y())) {
    throw std::invalid_argument(fmt::format("heatmap.human_cell ({}, {}) is outside the {} x {} grid",
                                            human_cell.x(), human_cell.y(), cells, cells));
  }
  if (!(human_range > 0 && std::isfinite(human_range))) {
    throw std::invalid_argument(fmt::format("heatmap.human_range must be positive, got {}", human_range));
  }
  if (human_downsample < 1) {
    throw std::invalid_argument(fmt::format("heatmap.human_downsample must be >= 1, got {}", human_downsample));
  }
  if (!(human_fov_fraction > 0 && human_fov_fraction <= 1)) {
    throw std::invalid_argument(
        fmt::format("heatmap.human_fov_fraction must be in (0, 1], got {}", human_fov_fraction));
  }
  const auto& o = obstacle;
  if (!in(o[0]) || !in(o[1]) || !in(o[2]) || !in(o[3]) || o[0] > o[2] || o[1] > o[3]) {
    throw std::invalid_argument(fmt::format("heatmap.obstacle [{}, {}, {}, {}] is not a cell rectangle in the grid",
                                            o[0], o[1], o[2], o[3]));
  }
  if (human_cell.x() >= o[0] && human_cell.x() <= o[2] && human_cell.y() >= o[1] && human_cell.y() <= o[3]) {
    throw std::invalid_argument("heatmap.human_cell lies inside the obstacle");
  }
  human_model.validate();
  objective.validate();
}

Heatmap2D compute_heatmap2d(const Heatmap2DParams& params) {
  params.validate();
  const int n = params.cells;
  const double res = params.resolution;
  const GridGeometry geom = GridGeometry::Planar({0.0, 0.0}, {n * res, n * res}, res);
  Heatmap2D h{n, n, OccupancyGrid(geom, params.human_model), {}, {}, {}, {}, {}, {}, {}, {}};
  h.truth.assign(static_cast<size_t>(n) * n, 0);
  for (int y = params.obstacle[1]; y <= params.obstacle[3]; ++y) {
    for (int x = params.obstacle[0]; x <= params.obstacle[2]; ++x) h.truth[size_t(y) * n + x] = 1;
  }

  // The human: a D455 at the centre of its cell, facing +y, level.
  const Eigen::Vector3d human = geom.center(CellIndex(params.human_cell.x(), params.human_cell.y(), 0));
  const Eigen::Isometry3d pose = camera_pose_from_yaw(human, M_PI / 2);
  const DepthCamera camera = DepthCamera::D455(params.human_range, params.human_downsample);

  // The scan: every k-th pixel of the optical-axis row, ray-cast through the true grid.
  std::vector<Eigen::Vector3f> points;
  const Intrinsics& k = camera.intrinsics();
  for (int u = 0; u < k.width; u += params.human_downsample) {
    Eigen::Vector3d dir = pose.linear() * camera.back_project(u, k.cy, 1.0);
    dir.z() = 0.0;
    dir.normalize();
    double hit_t = -1.0;
    traverse_segment(geom, human, human + dir * params.human_range,
                     [&](const CellIndex&, int64_t idx, double t_enter, double) {
                       if (h.truth[idx]) {
                         hit_t = t_enter;
                         return false;
                       }
                       return true;
                     });
    // A return just inside the hit cell; no return: a point beyond max range.
    const double t = hit_t >= 0 ? hit_t * params.human_range + 1e-3 * res : params.human_range + res;
    points.push_back((human + dir * t).cast<float>());
  }
  mark_roi(h.map, RoiFrustum(camera, pose, params.human_range, params.human_fov_fraction, /*planar=*/true));
  ScanOptions scan;
  scan.model = params.human_model;
  scan.max_range = params.human_range;
  scan.distance_max = params.objective.max_range;
  ScanIntegrator integrator(geom);
  integrator.integrate(h.map, human, points, scan);

  const size_t total = static_cast<size_t>(n) * n;
  h.codes.resize(total);
  for (size_t i = 0; i < total; ++i) {
    switch (h.map.state(int64_t(i))) {
      case CellState::kUnknown: h.codes[i] = h.map.roi(int64_t(i)) ? kUnknownInsideRoi : kUnknownOutsideRoi; break;
      case CellState::kFree: h.codes[i] = kFreeCode; break;
      case CellState::kOccupied: h.codes[i] = kOccupiedCode; break;
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (auto* v : {&h.csqmi, &h.roi_csqmi, &h.uncertainty, &h.roi, &h.proximity, &h.oavi}) v->assign(total, nan);
  const RayPattern rays = planar_fan_pattern(params.objective.resolved_planar_beams(res));
  tbb::parallel_for(tbb::blocked_range<int>(0, n), [&](const tbb::blocked_range<int>& r) {
    for (int y = r.begin(); y != r.end(); ++y) {
      for (int x = 0; x < n; ++x) {
        const size_t i = size_t(y) * n + x;
        if (h.codes[i] == kOccupiedCode) continue;
        Eigen::Isometry3d vp = Eigen::Isometry3d::Identity();
        vp.translation() = geom.center(CellIndex(x, y, 0));
        const ViewpointEvaluation ev = evaluate_viewpoint(h.map, vp, rays, params.objective);
        h.csqmi[i] = ev.csqmi;
        h.roi_csqmi[i] = ev.roi_csqmi;
        h.uncertainty[i] = ev.oavi.uncertainty;
        h.roi[i] = ev.oavi.roi;
        h.proximity[i] = ev.oavi.proximity;
        h.oavi[i] = ev.oavi.oavi;
      }
    }
  });
  return h;
}

Heatmap2DParams parse_heatmap2d_params(ConfigFile& file) {
  Heatmap2DParams p;
  const ConfigSection s = file.section("heatmap");
  s.check_keys({"cells", "resolution", "human_cell", "human_range", "human_downsample", "human_fov_fraction",
                "obstacle", "human_p_hit", "human_p_miss", "human_p_min", "human_p_max"});
  p.cells = s.get("cells", p.cells);
  p.resolution = s.get("resolution", p.resolution);
  if (s.has("human_cell")) {
    const std::vector<int> c = s.list<int>("human_cell", 2);
    p.human_cell = {c[0], c[1]};
  }
  p.human_range = s.get("human_range", p.human_range);
  p.human_downsample = s.get("human_downsample", p.human_downsample);
  p.human_fov_fraction = s.get("human_fov_fraction", p.human_fov_fraction);
  if (s.has("obstacle")) {
    const std::vector<int> o = s.list<int>("obstacle", 4);
    std::copy(o.begin(), o.end(), p.obstacle.begin());
  }
  p.human_model.p_hit = s.get("human_p_hit", p.human_model.p_hit);
  p.human_model.p_miss = s.get("human_p_miss", p.human_model.p_miss);
  p.human_model.p_min = s.get("human_p_min", p.human_model.p_min);
  p.human_model.p_max = s.get("human_p_max", p.human_model.p_max);
  p.objective = parse_objective_params(file.section("objective"), p.objective);
  file.finish();
  s.checked([&] { p.validate(); });
  return p;
}

std::string grid_csv(const std::vector<double>& values, int width, int height) {
  if (values.size() != size_t(width) * height) {
    throw std::invalid_argument(fmt::format("grid_csv: {} values for a {} x {} grid", values.size(), width, height));
  }
  std::string out;
  out.reserve(values.size() * 12);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (x) out += ',';
      const double v = values[size_t(y) * width + x];
      if (!std::isnan(v)) out += fmt::format("{:.10g}", v);
    }
    out += '\n';
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> heatmap2d_csv_files(const Heatmap2D& h) {
  std::vector<double> codes(h.codes.begin(), h.codes.end());
  std::vector<double> truth(h.truth.begin(), h.truth.end()), roi(h.codes.size());
  for (size_t i = 0; i < roi.size(); ++i) roi[i] = h.map.roi(int64_t(i)) ? 1.0 : 0.0;
  return {{"map.csv", grid_csv(codes, h.width, h.height)},
          {"environment.csv", grid_csv(truth, h.width, h.height)},
          {"roi_mask.csv", grid_csv(roi, h.width, h.height)},
          {"csqmi.csv", grid_csv(h.csqmi, h.width, h.height)},
          {"roi_csqmi.csv", grid_csv(h.roi_csqmi, h.width, h.height)},
          {"uncertainty.csv", grid_csv(h.uncertainty, h.width, h.height)},
          {"roi.csv", grid_csv(h.roi, h.width, h.height)},
          {"proximity.csv", grid_csv(h.proximity, h.width, h.height)},
          {"oavi.csv", grid_csv(h.oavi, h.width, h.height)}};
}

}  // namespace coexplore
