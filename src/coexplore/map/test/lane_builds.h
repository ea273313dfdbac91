#pragma once
// Runs a test body once per lane build of the scan integrator's walks.

#include <gtest/gtest.h>

#include "coexplore/base/simd.h"

namespace coexplore::testing {

/// Runs f(build) once per lane build this CPU has: AVX-512 (0), AVX2 (1), one
/// lane (2); stops after a build's fatal failure and restores the defaults.
template <class F>
void for_each_build(F f) {
  const bool default_avx2 = simd::set_avx2(true), default_avx512 = simd::set_avx512(true);
  for (int build = 0; build < 3; ++build) {
    simd::set_avx512(build == 0);
    simd::set_avx2(build < 2);
    if ((build == 0 && !simd::use_avx512()) || (build == 1 && !simd::use_avx2())) continue;
    f(build);
    if (::testing::Test::HasFatalFailure()) break;
  }
  simd::set_avx2(default_avx2);
  simd::set_avx512(default_avx512);
}

}  // namespace coexplore::testing
