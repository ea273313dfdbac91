#include "coexplore/cli/figures.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>

namespace coexplore::cli {
namespace fs = std::filesystem;

namespace {
constexpr const char* kPython = "/usr/bin/python3";  // Debian's, which has matplotlib
}

std::optional<fs::path> find_python_script(const std::string& name) {
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path().parent_path() / "share/coexplore/python" / name);
    for (fs::path d = exe.parent_path(); !d.empty() && d != d.root_path(); d = d.parent_path())
      candidates.push_back(d / "python" / name);
  }
  candidates.push_back(fs::current_path(ec) / "python" / name);
  for (const auto& c : candidates)
    if (fs::is_regular_file(c, ec)) return c;
  return std::nullopt;
}

void run_python_script(const std::string& python, const fs::path& script, const std::vector<std::string>& args) {
  std::vector<std::string> all{python, script.string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(fmt::format("{}: cannot start {} (fork failed)", script.string(), python));
  if (pid == 0) {
    // Dies with the command: a killed study leaves no Python running. (If the
    // parent died before prctl, the child has been re-parented already.)
    if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(127);
    execvp(argv[0], argv.data());  // a bare interpreter name is looked up on PATH
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(fmt::format("{}: waitpid failed", script.string()));
  }
  if (WIFSIGNALED(status)) {
    throw std::runtime_error(fmt::format("{}: {} was killed by signal {}", script.string(), python, WTERMSIG(status)));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(fmt::format("{}: {} exited with status {}{}", script.string(), python,
                                         WIFEXITED(status) ? WEXITSTATUS(status) : -1,
                                         WEXITSTATUS(status) == 127 ? " (cannot run the interpreter)" : ""));
  }
}

void draw_study_figures(const fs::path& dir) {
  const auto script = find_python_script("study_figures.py");
  if (!script || !fs::exists(kPython)) {
    spdlog::warn("study: figures skipped (python/study_figures.py or {} not found)", kPython);
    return;
  }
  try {
    run_python_script(kPython, *script, {dir.string()});
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("drawing the figures of {} failed (the report and tables are written): {}",
                                         dir.string(), e.what()));
  }
}

}  // namespace coexplore::cli
