// Allocation failures name the array and its size.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "coexplore/base/allocation.h"

// GCC says __SANITIZE_ADDRESS__, clang __has_feature (nested: GCC 12 has no
// __has_feature, and an #if using it would not parse).
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define COEXPLORE_TEST_UNDER_ASAN 1
#endif
#endif

namespace coexplore {
namespace {

TEST(Allocation, AFilledVectorHoldsItsValues) {
  const std::vector<float> v = filled_vector<float>(5, 2.5f, "five floats");
  EXPECT_EQ(v, std::vector<float>(5, 2.5f));
}

TEST(Allocation, ASizeNoMachineHoldsIsANamedBadAlloc) {
  // More elements than the vector can index: std::length_error inside, the
  // same named std::bad_alloc outside.
  const size_t huge = std::numeric_limits<size_t>::max() / 2;
  try {
    (void)filled_vector<uint64_t>(huge, 0, "the test's array");
    FAIL() << "allocated " << huge << " elements";
  } catch (const std::bad_alloc& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("out of memory for the test's array: "), std::string::npos) << what;
    EXPECT_NE(what.find(std::to_string(huge) + " x 8 bytes"), std::string::npos) << what;
  }
}

TEST(Allocation, AFailedAllocationIsANamedBadAlloc) {
#if defined(__SANITIZE_ADDRESS__) || defined(COEXPLORE_TEST_UNDER_ASAN)
  GTEST_SKIP() << "AddressSanitizer aborts on an allocation this large instead of throwing";
#else
  // 2^58 eight-byte elements (2 EiB): within max_size(), so operator new itself fails.
  const size_t count = size_t{1} << 58;
  try {
    (void)filled_vector<uint64_t>(count, 0, "two exbibytes");
    FAIL() << "allocated 2 EiB";
  } catch (const std::bad_alloc& e) {
    EXPECT_NE(std::string(e.what()).find("out of memory for two exbibytes: "), std::string::npos) << e.what();
  }
#endif
}

TEST(Allocation, NamingOutOfMemoryRenamesAPlainBadAllocOnly) {
  try {
    naming_out_of_memory("the camera's rays", []() -> int { throw std::bad_alloc(); });
    FAIL() << "no exception";
  } catch (const OutOfMemory& e) {
    EXPECT_STREQ(e.what(), "out of memory for the camera's rays");
  }
  // An OutOfMemory from inside keeps its own, more precise message.
  try {
    naming_out_of_memory("the outer buffers", [] { throw_out_of_memory("the inner array", 3, 4); });
    FAIL() << "no exception";
  } catch (const OutOfMemory& e) {
    EXPECT_NE(std::string(e.what()).find("the inner array: 3 x 4 bytes"), std::string::npos) << e.what();
  }
  EXPECT_EQ(naming_out_of_memory("nothing", [] { return 7; }), 7);
}

}  // namespace
}  // namespace coexplore
