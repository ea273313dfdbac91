// The lane helpers and the AVX2 switch.
#include <gtest/gtest.h>

#include "coexplore/base/simd.h"

namespace coexplore {
namespace {

TEST(Simd, LoadsAndStoresFourUnalignedLanes) {
  double in[6] = {1.5, -2.0, 3.25, 1e300, -0.0, 7.0};
  const simd::f64x4 v = simd::load4(in + 1);
  EXPECT_EQ(v[0], -2.0);
  EXPECT_EQ(v[3], -0.0);
  int64_t out[5] = {9, 9, 9, 9, 9};
  const simd::i64x4 m = v < 0.0;  // lane masks: -1 where true
  simd::store4(out + 1, m);
  EXPECT_EQ(out[0], 9);
  EXPECT_EQ(out[1], -1);
  EXPECT_EQ(out[2], 0);
  EXPECT_EQ(out[3], 0);
  EXPECT_EQ(out[4], 0);  // -0.0 < 0 is false
}

TEST(Simd, Avx2SwitchReportsThePreviousSettingAndNeverEnablesWhatIsMissing) {
  const bool initial = simd::use_avx2();
  EXPECT_EQ(simd::set_avx2(false), initial);
  EXPECT_FALSE(simd::use_avx2());
  EXPECT_FALSE(simd::set_avx2(true));
  // On: only where this build dispatches and the CPU has AVX2.
  bool possible = false;
#if defined(__x86_64__)
  possible = simd::kDispatchAvx2 && __builtin_cpu_supports("avx2");
#endif
  EXPECT_EQ(simd::use_avx2(), possible);
  simd::set_avx2(initial);
  EXPECT_EQ(simd::use_avx2(), initial);
}

}  // namespace
}  // namespace coexplore
