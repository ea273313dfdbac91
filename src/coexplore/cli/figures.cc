#include "coexplore/cli/figures.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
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

namespace {

// The child's last non-empty line of stderr (a Python traceback ends with the error).
std::string last_line(const std::string& text) {
  size_t end = text.find_last_not_of(" \n\r\t");
  if (end == std::string::npos) return "";
  const size_t begin = text.rfind('\n', end);
  return text.substr(begin == std::string::npos ? 0 : begin + 1, end - (begin == std::string::npos ? 0 : begin + 1) + 1);
}

}  // namespace

void run_python_script(const std::string& python, const fs::path& script, const std::vector<std::string>& args) {
  std::vector<std::string> all{python, script.string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The child's stderr comes back through a pipe: its error goes into our one line.
  int err[2];
  if (pipe2(err, O_CLOEXEC) != 0) throw std::runtime_error(fmt::format("{}: cannot start {} (pipe failed)", script.string(), python));
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    close(err[0]);
    close(err[1]);
    throw std::runtime_error(fmt::format("{}: cannot start {} (fork failed)", script.string(), python));
  }
  if (pid == 0) {
    // Dies with the command: a killed study leaves no Python running. (If the
    // parent died before prctl, the child has been re-parented already.)
    if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(127);
    if (dup2(err[1], STDERR_FILENO) < 0) _exit(127);
    execvp(argv[0], argv.data());  // a bare interpreter name is looked up on PATH
    _exit(127);
  }
  close(err[1]);
  std::string output;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(err[0], buf, sizeof buf);
    if (n > 0) {
      output.append(buf, size_t(n));
      if (output.size() > (1 << 16)) output.erase(0, output.size() - (1 << 15));  // the end is what counts
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  close(err[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(fmt::format("{}: waitpid failed", script.string()));
  }
  const std::string why = last_line(output);
  const std::string tail = why.empty() ? "" : ": " + why;
  if (WIFSIGNALED(status)) {
    throw std::runtime_error(
        fmt::format("{}: {} was killed by signal {}{}", script.string(), python, WTERMSIG(status), tail));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    throw std::runtime_error(fmt::format("{}: {} exited with status {}{}", script.string(), python, code,
                                         code == 127 && why.empty() ? " (cannot run the interpreter)" : tail));
  }
  if (!output.empty()) std::fputs(output.c_str(), stderr);  // warnings of a script that succeeded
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
