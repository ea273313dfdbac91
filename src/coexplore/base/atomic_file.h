#pragma once
// Writing output files atomically: the bytes go to a temporary in the target's
// folder, which is renamed over the target only once complete. A reader never
// sees a half-written file, and a failure leaves no partial output behind.

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace coexplore {

/// Produces a file's contents on a stream (opened in binary mode).
using StreamWriter = std::function<void(std::ostream&)>;

/// Writes `path` through a temporary in the same folder plus rename. If `write`
/// throws or the stream fails, the temporary is removed, `path` is untouched and
/// the error is rethrown (stream failures as std::runtime_error naming the file).
void write_file_atomic(const std::filesystem::path& path, const StreamWriter& write);

/// Writes the given bytes to `path` atomically (see the StreamWriter overload).
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

/// Several outputs that appear together or not at all: stage() writes each to its
/// temporary, commit() renames them all. Destroyed without commit(), it removes
/// its temporaries, so an error while producing any output leaves none of them.
class AtomicFileSet {
 public:
  AtomicFileSet() = default;
  AtomicFileSet(const AtomicFileSet&) = delete;
  AtomicFileSet& operator=(const AtomicFileSet&) = delete;
  ~AtomicFileSet();

  /// Writes the contents of `path` to a temporary beside it.
  void stage(const std::filesystem::path& path, const StreamWriter& write);
  /// Renames every staged temporary onto its target, in staging order.
  void commit();

 private:
  struct Staged {
    std::filesystem::path temp, target;
  };
  std::vector<Staged> staged_;
};

/// A fresh temporary name beside `path`: ".NAME.tmp-PID-N", hidden, unique
/// within the process.
std::filesystem::path temporary_path_for(const std::filesystem::path& path);

/// Whether a file name has the form temporary_path_for gives.
bool is_temporary_name(const std::string& filename);

/// Removes the temporaries in `dir` (not its subfolders) whose writing process
/// no longer runs: what a process killed while writing left behind. Returns
/// how many it removed; a missing folder has none.
int remove_stale_temporaries(const std::filesystem::path& dir);

}  // namespace coexplore
