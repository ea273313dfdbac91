#include "coexplore/base/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <signal.h>
#include <unistd.h>

namespace coexplore {
namespace fs = std::filesystem;

fs::path temporary_path_for(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  return folder / fmt::format(".{}.tmp-{}-{}", path.filename().string(), ::getpid(), counter++);
}

namespace {

// The writer's PID of a temporary name ".NAME.tmp-PID-N", or -1.
long temporary_pid(const std::string& name) {
  if (name.size() < 2 || name[0] != '.') return -1;
  const size_t tag = name.rfind(".tmp-");
  if (tag == std::string::npos || tag == 0) return -1;
  const std::string rest = name.substr(tag + 5);
  const size_t dash = rest.find('-');
  if (dash == 0 || dash == std::string::npos || dash + 1 == rest.size()) return -1;
  const std::string pid = rest.substr(0, dash), n = rest.substr(dash + 1);
  if (pid.find_first_not_of("0123456789") != std::string::npos || n.find_first_not_of("0123456789") != std::string::npos ||
      pid.size() > 9) {
    return -1;
  }
  return std::stol(pid);
}

}  // namespace

bool is_temporary_name(const std::string& filename) { return temporary_pid(filename) > 0; }

int remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  int removed = 0;
  for (const auto& f : fs::directory_iterator(dir, ec)) {
    const long pid = temporary_pid(f.path().filename().string());
    if (pid <= 0 || !f.is_regular_file(ec)) continue;
    // Alive (ours, or another's: EPERM) -> still being written.
    if (pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM) continue;
    if (fs::remove(f.path(), ec)) ++removed;
  }
  return removed;
}

namespace {

// Fails before anything is written if `path` could not be renamed onto: a folder stands there.
void check_writable_target(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(fs::symlink_status(path, ec))) {
    throw std::runtime_error(fmt::format("cannot write {}: Is a directory", path.string()));
  }
}

// Writes the temporary for `path`; returns its name. Removes it on any failure.
fs::path write_temporary(const fs::path& path, const StreamWriter& write) {
  if (path.filename().empty()) {
    throw std::invalid_argument(fmt::format("cannot write '{}': not a file name", path.string()));
  }
  check_writable_target(path);
  const fs::path temp = temporary_path_for(path);
  // The system's reason (No space left on device, ...) is errno when the stream fails.
  auto failed = [&](const char* what) {
    return std::runtime_error(
        fmt::format("cannot write {}: {}", path.string(), errno != 0 ? std::strerror(errno) : what));
  };
  try {
    errno = 0;
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw failed("cannot create a file there");
    write(out);
    out.flush();
    if (!out) throw failed("write failed");
    out.close();
    if (out.fail()) throw failed("close failed");
  } catch (...) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw;
  }
  return temp;
}

void rename_onto(const fs::path& temp, const fs::path& target) {
  std::error_code ec;
  fs::rename(temp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw std::runtime_error(fmt::format("cannot write {}: {}", target.string(), ec.message()));
  }
}

}  // namespace

void write_file_atomic(const fs::path& path, const StreamWriter& write) {
  rename_onto(write_temporary(path, write), path);
}

void write_file_atomic(const fs::path& path, std::string_view bytes) {
  write_file_atomic(path, [&](std::ostream& out) { out.write(bytes.data(), std::streamsize(bytes.size())); });
}

AtomicFileSet::~AtomicFileSet() {
  for (const Staged& s : staged_) {
    std::error_code ignored;
    fs::remove(s.temp, ignored);
  }
}

void AtomicFileSet::stage(const fs::path& path, const StreamWriter& write) {
  staged_.push_back({write_temporary(path, write), path});
}

void AtomicFileSet::commit() {
  // Every target checked before the first rename: all or none appear.
  for (const Staged& s : staged_) check_writable_target(s.target);
  // Pop as we go, so that the destructor cleans up only what was not renamed.
  std::vector<Staged> pending;
  pending.swap(staged_);
  for (size_t i = 0; i < pending.size(); ++i) {
    try {
      rename_onto(pending[i].temp, pending[i].target);
    } catch (...) {
      staged_.assign(pending.begin() + i + 1, pending.end());
      throw;
    }
  }
}

}  // namespace coexplore
