#pragma once
// The fuzzed entry points: each reader on bytes in memory. A reader may reject
// its input with a std::exception, whose message must be one non-empty line;
// anything else (a crash, a sanitizer report, a hang) is a finding. The
// libFuzzer binaries (fuzz_<name>.cc) and the regression test
// (replay_test.cc) run the same functions.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace coexplore::fuzz {

/// One fuzz target: its name (the folder of its seeds and regressions) and body.
struct Target {
  std::string_view name;
  void (*run)(std::string_view bytes);
};

/// Every target, in a fixed order.
const Target* targets(size_t& count);
/// The target called `name`; aborts if there is none.
const Target& target(std::string_view name);

/// Runs `name` on the bytes under the rules above; aborts on a broken rule.
void run_one(std::string_view name, std::string_view bytes);

/// Makes a fresh folder under $TMPDIR (or /tmp) the working directory, with
/// the mesh room.obj the world YAMLs may name; removed at exit. The YAML
/// targets skip inputs with a '/', so they can name no file outside it.
void enter_scratch_dir();

}  // namespace coexplore::fuzz
