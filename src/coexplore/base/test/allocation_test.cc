// Allocation failures name the array and its size.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "coexplore/base/allocation.h"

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

}  // namespace
}  // namespace coexplore
