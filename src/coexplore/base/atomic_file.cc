#include "coexplore/base/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

namespace coexplore {
namespace fs = std::filesystem;

fs::path temporary_path_for(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  return folder / fmt::format(".{}.tmp-{}-{}", path.filename().string(), ::getpid(), counter++);
}

namespace {

// Writes the temporary for `path`; returns its name. Removes it on any failure.
fs::path write_temporary(const fs::path& path, const StreamWriter& write) {
  if (path.filename().empty()) {
    throw std::invalid_argument(fmt::format("cannot write '{}': not a file name", path.string()));
  }
  const fs::path temp = temporary_path_for(path);
  try {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw std::runtime_error(
          fmt::format("cannot write {}: {}", path.string(), std::strerror(errno)));
    }
    write(out);
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("cannot write {}: write failed", path.string()));
    out.close();
    if (out.fail()) throw std::runtime_error(fmt::format("cannot write {}: close failed", path.string()));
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
