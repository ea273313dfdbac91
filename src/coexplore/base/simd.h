#pragma once
// Two-, four- and eight-lane vectors of doubles and 64-bit integers (GCC
// vector extensions) for the inner loops of voxel walks and objectives, and
// the run-time choice of their AVX2 and AVX-512 builds.
//
// GCC lowers each vector operation lane by lane to what the target has: one
// AVX2 instruction in a function marked [[gnu::target("avx2")]], scalar or
// SSE2 code elsewhere. Lane-wise IEEE operations in a fixed order give the
// same bits either way; the AVX2 target adds no fused multiply-add, and the
// layers build with -ffp-contract=off (cmake/Layer.cmake), so GCC contracts
// nothing even under -march=native. Including this header silences -Wpsabi for the rest of
// the file: it notes that 32-byte vectors are passed differently with AVX,
// and these never cross a call that is not inlined. (The project's own
// -Wno-psabi does not reach a user's build of the installed headers.)

#include <cstdint>
#include <cstring>

#pragma GCC diagnostic ignored "-Wpsabi"

namespace coexplore::simd {

using f64x2 = double __attribute__((vector_size(16)));
using i64x2 = int64_t __attribute__((vector_size(16)));
using f64x4 = double __attribute__((vector_size(32)));
using i64x4 = int64_t __attribute__((vector_size(32)));
using f64x8 = double __attribute__((vector_size(64)));
using i64x8 = int64_t __attribute__((vector_size(64)));

/// Four doubles from p (no alignment needed).
[[gnu::always_inline]] inline f64x4 load4(const double* p) {
  f64x4 r;
  std::memcpy(&r, p, sizeof r);
  return r;
}

/// Stores every lane of v (a vector or a scalar) at p, p + 1, ... (no alignment needed).
template <class V, class T>
[[gnu::always_inline]] inline void store_lanes(T* p, V v) {
  static_assert(sizeof(V) % sizeof(T) == 0);
  std::memcpy(p, &v, sizeof v);
}

/// Stores four lanes at p (no alignment needed).
template <class V, class T>
[[gnu::always_inline]] inline void store4(T* p, V v) {
  static_assert(sizeof(V) == 4 * sizeof(T));
  store_lanes(p, v);
}

// COEXPLORE_DISPATCH_AVX2 is 1 when this build dispatches to AVX2 code at run
// time (x86-64 built without -mavx2); elsewhere the vector code is built for
// the target itself. COEXPLORE_TARGET_AVX2 marks the AVX2 build of a function
// that is chosen with use_avx2(): on a dispatching build it compiles the
// function for AVX2, elsewhere it adds nothing (use_avx2() is then false).
#if defined(__x86_64__) && !defined(__AVX2__)
#define COEXPLORE_DISPATCH_AVX2 1
#define COEXPLORE_TARGET_AVX2 [[gnu::target("avx2")]]
#else
#define COEXPLORE_DISPATCH_AVX2 0
#define COEXPLORE_TARGET_AVX2
#endif

/// True when this build dispatches to AVX2 code at run time (COEXPLORE_DISPATCH_AVX2).
inline constexpr bool kDispatchAvx2 = COEXPLORE_DISPATCH_AVX2 != 0;

/// Whether the AVX2 builds run: true on a CPU with AVX2 unless set_avx2(false).
bool use_avx2();

/// Test hook: enables (if the CPU has AVX2) or disables the AVX2 builds and
/// returns the previous setting. Every caller gives the same bits either way,
/// which the tests check. Not thread-safe.
bool set_avx2(bool on);

/// Whether the AVX-512 builds (F, DQ, BW and VL; on a dispatching build) run:
/// true on a CPU with them unless set_avx512(false), and only where
/// use_avx2() is true too.
bool use_avx512();

/// Test hook as set_avx2, for the AVX-512 builds. Not thread-safe.
bool set_avx512(bool on);

}  // namespace coexplore::simd
