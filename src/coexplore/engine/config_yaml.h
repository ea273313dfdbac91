#pragma once
// An engine config written back as YAML: the sections load_explorer_config
// reads (grid, robot, human, objective, planning), every value written, so
// that reading the text gives the same config.

#include <string>

#include "coexplore/engine/explorer_config.h"

namespace coexplore {

/// The config as YAML sections, numbers at full precision; parse_explorer_config
/// of the text gives `config` back, bit for bit (always_update_distance and
/// skip_nonfinite_points aside: they are no config keys).
std::string explorer_config_yaml(const ExplorerConfig& config);

}  // namespace coexplore
