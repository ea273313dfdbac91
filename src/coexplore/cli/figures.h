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
/// PATH unless it is a path) and waits for it; the child is killed if this
/// process dies first. Throws std::runtime_error naming the script when it
/// cannot start, fails or is killed.
void run_python_script(const std::string& python, const std::filesystem::path& script,
                       const std::vector<std::string>& args);

/// Draws a study folder's figures with python/study_figures.py. A missing
/// script or interpreter is a warning (an install without Python: the report
/// stands alone); a script that fails throws std::runtime_error.
void draw_study_figures(const std::filesystem::path& dir);

}  // namespace coexplore::cli
