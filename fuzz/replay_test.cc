// Every input the fuzzers found a crash with (fuzz/regressions/<target>/) and
// every seed (fuzz/seeds/<target>/), replayed through the fuzzed entry points
// by the normal test suite, with and without the sanitizers.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "targets.h"

namespace coexplore::fuzz {
namespace {
namespace fs = std::filesystem;

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs every file under fuzz/<kind>/<target>/; returns how many.
int replay(const std::string& kind) {
  int n = 0;
  size_t count = 0;
  const Target* all = targets(count);
  for (size_t i = 0; i < count; ++i) {
    const fs::path dir = fs::path(COEXPLORE_SOURCE_DIR) / "fuzz" / kind / std::string(all[i].name);
    if (!fs::is_directory(dir)) continue;
    for (const auto& f : fs::directory_iterator(dir)) {
      if (!f.is_regular_file() || f.path().filename() == "README.md") continue;
      SCOPED_TRACE(f.path().string());
      run_one(all[i].name, bytes_of(f.path()));  // aborts on a broken rule
      ++n;
    }
  }
  return n;
}

// A regression that comes back fails as the fuzzer found it: an abort or a
// sanitizer report (this test's process dies).
TEST(FuzzReplay, RegressionInputsAreHandled) {
  enter_scratch_dir();
  replay("regressions");
}

TEST(FuzzReplay, SeedsAreHandled) {
  enter_scratch_dir();
  size_t count = 0;
  targets(count);
  EXPECT_GE(replay("seeds"), int(count));  // at least one seed per target
}

}  // namespace
}  // namespace coexplore::fuzz
