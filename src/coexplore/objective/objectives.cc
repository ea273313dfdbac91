// The three objectives behind the Objective interface, their factory, and
// parallel scoring of many viewpoints.
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <stdexcept>

#include "coexplore/objective/evaluate.h"
#include "coexplore/objective/objective.h"

namespace coexplore {
namespace {

class RayObjective final : public Objective {
 public:
  RayObjective(std::string_view name, const ObjectiveParams& params, RayPattern rays)
      : name_(name), params_(params), rays_(std::move(rays)) {
    mask_.csqmi = name_ == "csqmi";
    mask_.roi_csqmi = name_ == "roi_csqmi";
    mask_.oavi = name_ == "oavi";
  }
  std::string_view name() const override { return name_; }
  // Only OAVI's proximity term I_PA reads the distance (evaluate.cc).
  bool reads_distance() const override { return mask_.oavi; }
  double score(const OccupancyGrid& map, const Eigen::Isometry3d& world_from_camera) const override {
    const ViewpointEvaluation ev = evaluate_viewpoint(map, world_from_camera, rays_, params_, mask_);
    return mask_.csqmi ? ev.csqmi : mask_.roi_csqmi ? ev.roi_csqmi : ev.oavi.oavi;
  }

 private:
  std::string name_;
  ObjectiveParams params_;
  RayPattern rays_;
  EvaluationMask mask_;
};

}  // namespace

std::unique_ptr<Objective> make_objective(std::string_view name, const ObjectiveParams& params,
                                          RayPattern rays) {
  check_objective_name(name);
  params.validate();
  if (rays.directions.empty()) throw std::invalid_argument("objective needs at least one ray");
  return std::make_unique<RayObjective>(name, params, std::move(rays));
}

RayPattern viewpoint_ray_pattern(const ObjectiveParams& params, const DepthCamera& camera,
                                 const GridGeometry& geometry) {
  params.validate();
  const double res = geometry.resolution();
  if (geometry.is_planar()) return planar_fan_pattern(params.resolved_planar_beams(res));
  return camera_ray_pattern(camera.hfov(), camera.vfov(), params.resolved_ray_spacing(res));
}

std::unique_ptr<Objective> make_objective(std::string_view name, const ObjectiveParams& params,
                                          const DepthCamera& camera, const GridGeometry& geometry) {
  check_objective_name(name);
  return make_objective(name, params, viewpoint_ray_pattern(params, camera, geometry));
}

std::vector<double> score_viewpoints(const Objective& objective, const OccupancyGrid& map,
                                     std::span<const Eigen::Isometry3d> viewpoints) {
  // Check every viewpoint first so the error names the first bad one, whatever
  // the scheduling.
  for (const auto& v : viewpoints) check_viewpoint_inside(map, v.translation());
  std::vector<double> out(viewpoints.size(), 0.0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, viewpoints.size(), 1),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t i = r.begin(); i != r.end(); ++i) {
                        out[i] = objective.score(map, viewpoints[i]);
                      }
                    });
  return out;
}

}  // namespace coexplore
