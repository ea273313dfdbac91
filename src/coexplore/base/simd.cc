#include "coexplore/base/simd.h"

namespace coexplore::simd {
namespace {

bool cpu_has_avx2() {
#if defined(__x86_64__)
  __builtin_cpu_init();  // this runs during static initialisation, possibly before libgcc's own
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

bool cpu_has_avx512() {
#if defined(__x86_64__)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
#else
  return false;
#endif
}

bool g_use_avx2 = kDispatchAvx2 && cpu_has_avx2();
bool g_use_avx512 = kDispatchAvx2 && cpu_has_avx512();

}  // namespace

bool use_avx2() { return g_use_avx2; }

bool use_avx512() { return g_use_avx2 && g_use_avx512; }

bool set_avx512(bool on) {
  const bool was = g_use_avx512;
  g_use_avx512 = kDispatchAvx2 && on && cpu_has_avx512();
  return was;
}

bool set_avx2(bool on) {
  const bool was = g_use_avx2;
  g_use_avx2 = kDispatchAvx2 && on && cpu_has_avx2();
  return was;
}

}  // namespace coexplore::simd
