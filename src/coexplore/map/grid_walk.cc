#include "coexplore/map/grid_walk.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

#include "coexplore/base/simd.h"

#if COEXPLORE_DISPATCH_AVX2
#include <immintrin.h>
#endif

namespace coexplore {
namespace {

// One lane: the scalar build, for CPUs without AVX2 and for the last walks of a run.
namespace one_lane {

using F = double;

[[gnu::always_inline]] inline double sqrt_lanes(double x) { return std::sqrt(x); }

[[gnu::always_inline]] inline unsigned fresh_bits(const uint8_t* mark, int64_t idx, int64_t miss, uint8_t touched) {
  return miss != 0 && mark[idx] < touched;
}

[[gnu::always_inline]] inline unsigned lower_bits(const WalkTargets& out, int64_t idx, double d2, int64_t lower) {
  return lower != 0 && out.table[static_cast<int>(d2)] < out.distance[idx];
}

#include "coexplore/map/scan_lanes.inc"

}  // namespace one_lane

#if COEXPLORE_DISPATCH_AVX2
#pragma GCC push_options
#pragma GCC target("avx2")
// AVX2's four lanes: the cells' marks and distances are gathered, so that a
// step costs no lane-by-lane loads unless a cell needs an update.
namespace avx2_lanes {

using F = simd::f64x4;

[[gnu::always_inline]] inline F sqrt_lanes(F x) { return (F)_mm256_sqrt_pd((__m256d)x); }

// A 64-bit lane mask as the 32-bit lane mask of a gather with 64-bit indices.
[[gnu::always_inline]] inline __m128i narrow(simd::i64x4 m) {
  return _mm256_castsi256_si128(_mm256_permutevar8x32_epi32((__m256i)m, _mm256_setr_epi32(0, 2, 4, 6, 0, 0, 0, 0)));
}

// The lanes that do not repeat the miss cell of the lane before them (whose
// walk's record, applied first, makes theirs redundant): bit k for lane k.
[[gnu::always_inline]] inline unsigned not_repeats(simd::i64x4 idx, simd::i64x4 miss) {
  const __m256i prev = _mm256_permute4x64_epi64((__m256i)idx, 0x90);
  const __m256i prev_miss = _mm256_permute4x64_epi64((__m256i)miss, 0x90);
  const __m256i same = _mm256_and_si256(_mm256_cmpeq_epi64((__m256i)idx, prev), prev_miss);
  return ~static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(same))) | 1u;
}

[[gnu::always_inline]] inline unsigned fresh_bits(const uint8_t* mark, simd::i64x4 idx, simd::i64x4 miss,
                                                  uint8_t touched) {
  if (_mm256_movemask_pd((__m256d)miss) == 0) return 0;  // behind every hit (eq. 1), say
  const __m128i m = narrow(miss);
  // Four bytes at each miss lane's cell (the marks are padded for it): the low one is its mark.
  const __m128i got =
      _mm256_mask_i64gather_epi32(_mm_setzero_si128(), reinterpret_cast<const int*>(mark), (__m256i)idx, m, 1);
  const __m128i below = _mm_cmplt_epi32(_mm_and_si128(got, _mm_set1_epi32(0xFF)), _mm_set1_epi32(touched));
  const auto fresh = static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_and_si128(below, m))));
  // Most steps find no fresh cell: the repeat test only runs when one does.
  return fresh == 0 ? 0 : fresh & not_repeats(idx, miss);
}

[[gnu::always_inline]] inline unsigned lower_bits(const WalkTargets& out, simd::i64x4 idx, simd::f64x4 d2,
                                                  simd::i64x4 lower) {
  const __m128 m = _mm_castsi128_ps(narrow(lower));
  const __m128 d = _mm256_mask_i64gather_ps(_mm_setzero_ps(), out.distance, (__m256i)idx, m, 4);
  // res * sqrt(d2) as a float: the table's entry, computed as the table does.
  const __m128 v = _mm256_cvtpd_ps(_mm256_mul_pd(_mm256_set1_pd(out.resolution), _mm256_sqrt_pd((__m256d)d2)));
  return static_cast<unsigned>(_mm_movemask_ps(_mm_and_ps(_mm_cmplt_ps(v, d), m)));
}

#include "coexplore/map/scan_lanes.inc"


}  // namespace avx2_lanes
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq,avx512bw,avx512vl")
// AVX-512's eight lanes, the walk's lane code built here too (see
// voxel_walk_lanes.inc), with the masks of its gathers and comparisons.
namespace avx512_lanes {

namespace walk {
using coexplore::walk::kWidth;
using coexplore::walk::LaneTraits;
using coexplore::walk::Mask;
#include "coexplore/map/voxel_walk_lanes.inc"
}  // namespace walk

using F = simd::f64x8;

// (The maskz forms: the plain ones start from an undefined vector, which
// -Wuninitialized flags in GCC's own header.)
[[gnu::always_inline]] inline F sqrt_lanes(F x) { return (F)_mm512_maskz_sqrt_pd(0xFF, (__m512d)x); }

[[gnu::always_inline]] inline unsigned fresh_bits(const uint8_t* mark, simd::i64x8 idx, simd::i64x8 miss,
                                                  uint8_t touched) {
  const __mmask8 m = _mm512_movepi64_mask((__m512i)miss);
  if (m == 0) return 0;  // behind every hit (eq. 1), say
  // Four bytes at each miss lane's cell (the marks are padded for it): the low one is its mark.
  const __m256i got = _mm512_mask_i64gather_epi32(_mm256_setzero_si256(), m, (__m512i)idx, mark, 1);
  const __mmask8 fresh =
      _mm256_mask_cmplt_epi32_mask(m, _mm256_and_si256(got, _mm256_set1_epi32(0xFF)), _mm256_set1_epi32(touched));
  if (fresh == 0) return 0;  // most steps: the repeat test below only runs when a cell is fresh
  // Not a lane that repeats the miss cell of the lane before it (whose walk's
  // record, applied first, makes its own redundant).
  const __m512i shift = _mm512_setr_epi64(0, 0, 1, 2, 3, 4, 5, 6);
  const __mmask8 repeat = _mm512_mask_cmpeq_epi64_mask(
      static_cast<__mmask8>(_mm512_movepi64_mask(_mm512_maskz_permutexvar_epi64(0xFF, shift, (__m512i)miss)) & 0xFE), (__m512i)idx,
      _mm512_maskz_permutexvar_epi64(0xFF, shift, (__m512i)idx));
  return fresh & ~repeat;
}

[[gnu::always_inline]] inline unsigned lower_bits(const WalkTargets& out, simd::i64x8 idx, simd::f64x8 d2,
                                                  simd::i64x8 lower) {
  const __mmask8 m = _mm512_movepi64_mask((__m512i)lower);
  const __m256 d = _mm512_mask_i64gather_ps(_mm256_setzero_ps(), m, (__m512i)idx, out.distance, 4);
  // res * sqrt(d2) as a float: the table's entry, computed as the table does.
  const __m256 v = _mm512_maskz_cvtpd_ps(
      0xFF, _mm512_mul_pd(_mm512_set1_pd(out.resolution), _mm512_maskz_sqrt_pd(0xFF, (__m512d)d2)));
  return _mm256_mask_cmp_ps_mask(m, v, d, _CMP_LT_OQ);
}

#include "coexplore/map/scan_lanes.inc"


}  // namespace avx512_lanes
#pragma GCC pop_options
#endif

// Walk k of a run of walks in its lane: unsteered unless eq. 1, and steered
// when that went astray.
void run_one(const WalkStart& start, const ScanRays& rays, size_t k, const WalkTargets& out, int64_t* const* fresh,
             size_t* count) {
  if (rays.kind[k] == RayKind::kHitAndDistance) {
    one_lane::run_lanes<true, true>(start, rays, k, out, fresh, count);
  } else if (one_lane::run_lanes<false, false>(start, rays, k, out, fresh, count) != 0) {
    one_lane::run_lanes<false, true>(start, rays, k, out, fresh, count);
  }
}

// Runs walks k .. k + width - 1 with run(distance), one lane build's run<>,
// then again steered, one at a time, those it returns: all of them when one
// went astray (see run_lanes in scan_lanes.inc).
template <int kWidth, class Run>
void run_group(const WalkStart& start, const ScanRays& rays, size_t first, int k, const WalkTargets& out,
               size_t* fresh_count, Run run) {
  bool distance = false;
  for (int j = k; j < k + kWidth; ++j) distance |= rays.kind[first + j] == RayKind::kHitAndDistance;
  for (unsigned a = run(distance); a != 0; a &= a - 1) {
    const int j = k + __builtin_ctz(a);
    if (rays.kind[first + j] == RayKind::kHitAndDistance) {
      one_lane::run_lanes<true, true>(start, rays, first + j, out, &out.fresh[j], &fresh_count[j]);
    } else {
      one_lane::run_lanes<false, true>(start, rays, first + j, out, &out.fresh[j], &fresh_count[j]);
    }
  }
}

}  // namespace

WalkStart::WalkStart(const GridGeometry& g, const Eigen::Vector3d& s)
    : start(s), cell(g.cell_of(s)), idx(g.linear(cell)), cells(g.num_cells()), res(g.resolution()) {
  const auto strides = g.strides();
  for (int a = 0; a < 3; ++a) {
    up[a] = g.min()[a] + (cell[a] + 1) * res - s[a];
    down[a] = g.min()[a] + cell[a] * res - s[a];
    stride[a] = strides[a];
  }
}

int64_t find_rays(const GridGeometry& g, const RaySetup& setup, std::span<const Eigen::Vector3f> points,
                  const ScanRays& out) {
  size_t k = 0;
  int64_t no_return = 0;
#if COEXPLORE_DISPATCH_AVX2
  if (simd::use_avx512()) {
    k = points.size() / avx512_lanes::kLanes * avx512_lanes::kLanes;
    no_return = setup.distance ? avx512_lanes::find<true>(g, setup, points.data(), k, out)
                               : avx512_lanes::find<false>(g, setup, points.data(), k, out);
  } else if (simd::use_avx2()) {
    k = points.size() / avx2_lanes::kLanes * avx2_lanes::kLanes;
    no_return = setup.distance ? avx2_lanes::find<true>(g, setup, points.data(), k, out)
                               : avx2_lanes::find<false>(g, setup, points.data(), k, out);
  }
#endif
  for (; k < points.size(); ++k) {
    no_return += setup.distance ? one_lane::find_lanes<true>(g, setup, points.data(), out, k)
                                : one_lane::find_lanes<false>(g, setup, points.data(), out, k);
  }
  return no_return;
}

void run_scan_walks(const WalkStart& start, const ScanRays& rays, size_t first, int n, const WalkTargets& out,
                    size_t* fresh_count) {
  int k = 0;
#if COEXPLORE_DISPATCH_AVX2
  if (simd::use_avx512()) {
    for (; k + avx512_lanes::kLanes <= n; k += avx512_lanes::kLanes) {
      run_group<avx512_lanes::kLanes>(start, rays, first, k, out, fresh_count, [&](bool distance) {
        return distance ? avx512_lanes::run<true>(start, rays, first + k, out, &out.fresh[k], &fresh_count[k])
                        : avx512_lanes::run<false>(start, rays, first + k, out, &out.fresh[k], &fresh_count[k]);
      });
    }
  }
  if (simd::use_avx2()) {
    for (; k + avx2_lanes::kLanes <= n; k += avx2_lanes::kLanes) {
      run_group<avx2_lanes::kLanes>(start, rays, first, k, out, fresh_count, [&](bool distance) {
        return distance ? avx2_lanes::run<true>(start, rays, first + k, out, &out.fresh[k], &fresh_count[k])
                        : avx2_lanes::run<false>(start, rays, first + k, out, &out.fresh[k], &fresh_count[k]);
      });
    }
  }
#endif
  for (; k < n; ++k) run_one(start, rays, first + k, out, &out.fresh[k], &fresh_count[k]);
}

}  // namespace coexplore
