// coexplore.score_viewpoints (any objective on a map) and coexplore.heatmap2d
// (the paper's 2D example).
#include <optional>

#include <fmt/format.h>

#include "coexplore/base/config_file.h"
#include "coexplore/experiments/heatmap2d.h"
#include "coexplore/objective/evaluate.h"
#include "coexplore/objective/objective.h"
#include "coexplore/python/bindings.h"

namespace coexplore::python {
namespace {

py::array scores_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array image_array(const std::vector<double>& v, int width, int height) {
  py::array_t<double> a({py::ssize_t(height), py::ssize_t(width)});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

}  // namespace

void bind_objective(py::module_& m) {
  m.def(
      "score_viewpoints",
      [](const MapData& map, const std::string& objective, py::object poses) {
        const std::vector<Eigen::Isometry3d> viewpoints = to_poses(poses, "score_viewpoints: poses");
        const std::vector<double> scores = map.locked([&] {
          const ExplorerConfig& c = map.config();
          // Built as the engine builds its own, so the planner's scores are reproduced.
          const auto obj = make_objective(objective, c.objective, c.map.robot.camera, map.grid().geometry());
          if (obj->reads_distance() && !map.keeps_distance())
            throw std::invalid_argument(fmt::format(
                "score_viewpoints: objective '{}' reads eq. 1's distances, which this map's engine did not keep "
                "(its objective does not read them); use an 'oavi' engine or set always_update_distance",
                objective));
          for (size_t k = 0; k < viewpoints.size(); ++k) {  // named by index, before any is scored
            try {
              check_viewpoint_inside(map.grid(), viewpoints[k].translation());
            } catch (const std::invalid_argument& e) {
              throw std::invalid_argument(fmt::format("score_viewpoints: poses[{}]: {}", k, e.what()));
            }
          }
          return score_viewpoints(*obj, map.grid(), viewpoints);
        });
        return scores_array(scores);
      },
      py::arg("map"), py::arg("objective"), py::arg("poses"),
      "Scores K viewpoints (a (K, 4, 4) array of world-from-camera poses, or a list of 4x4 arrays) with "
      "`objective` ('csqmi', 'roi_csqmi' or 'oavi') on `map`, with the rays and parameters of the map's Config "
      "(the robot camera's field of view, the objective section): the scores the planner gives. Returns K "
      "float64. ValueError for an unknown objective or a viewpoint outside the map.");

  m.def(
      "heatmap2d",
      [](std::optional<py::object> config) {
        Heatmap2DParams params;
        if (config) {
          ConfigFile file(to_path(*config));
          params = parse_heatmap2d_params(file);
        }
        std::optional<Heatmap2D> h;
        {
          py::gil_scoped_release release;
          h.emplace(compute_heatmap2d(params));
        }
        py::dict d;
        const std::pair<const char*, const std::vector<double>*> maps[] = {
            {"csqmi", &h->csqmi},         {"roi_csqmi", &h->roi_csqmi}, {"uncertainty", &h->uncertainty},
            {"roi", &h->roi},             {"proximity", &h->proximity}, {"oavi", &h->oavi}};
        for (const auto& [name, values] : maps) d[name] = image_array(*values, h->width, h->height);
        return d;
      },
      py::arg("config") = py::none(),
      "The paper's 2D example (figures 3 and 4), as `coexplore heatmap` computes it (optionally from a YAML "
      "with heatmap and objective sections): a dict of six float64 (height, width) arrays, row = y, column = "
      "x: csqmi, roi_csqmi, oavi, and OAVI's separate sums uncertainty (I_UA), roi (I_ROI) and proximity "
      "(I_PA). Occupied cells are NaN.");
}

}  // namespace coexplore::python
