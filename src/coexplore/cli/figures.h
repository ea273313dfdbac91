#pragma once
// The one way the command line runs the figure scripts: Debian's Python on a
// script found beside the executable, started without a shell.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace coexplore::cli {

/// python/<name> found from the executable: <prefix>/share/coexplore/python
/// for an installed tree, else python/ in a folder above the executable (a
/// build inside the source tree), else in the working directory.
std::optional<std::filesystem::path> find_python_script(const std::string& name);

/// Runs `python script args...` without a shell (`python` is looked up on
/// PATH unless it is a path) and waits for it. Throws
/// std::runtime_error naming the script when it cannot start or fails.
void run_python_script(const std::string& python, const std::filesystem::path& script,
                       const std::vector<std::string>& args);

/// Draws a study folder's figures with python/study_figures.py; a missing
/// script or interpreter, or a failure, is a warning (the report stands alone).
void draw_study_figures(const std::filesystem::path& dir);

}  // namespace coexplore::cli
