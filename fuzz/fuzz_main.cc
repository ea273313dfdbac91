// One libFuzzer binary per target: COEXPLORE_FUZZ_TARGET names the target
// (targets.h) at compile time.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "targets.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  coexplore::fuzz::enter_scratch_dir();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  coexplore::fuzz::run_one(COEXPLORE_FUZZ_TARGET, std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
