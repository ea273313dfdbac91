#pragma once
// What the objective tests share: the three objectives' names and each made
// for the robot camera the paper's study uses (D455 at 5 m, 2x downsampling).
#include <memory>
#include <string_view>

#include "coexplore/objective/objective.h"
#include "coexplore/sensor/depth_camera.h"

namespace coexplore::testing {

inline constexpr const char* kAllObjectives[] = {"csqmi", "roi_csqmi", "oavi"};

/// The objective `name` over grid g with the test camera.
inline std::unique_ptr<Objective> make_test_objective(std::string_view name, const GridGeometry& g,
                                                      ObjectiveParams p = {}) {
  return make_objective(name, p, DepthCamera::D455(5.0, 2), g);
}

}  // namespace coexplore::testing
