// The voxel walk's lane code (voxel_walk.h): comparisons, selections and the
// step, for a lane type F and its mask type Mask<F>. voxel_walk.h includes it
// in namespace walk; grid_walk.cc includes it again in its AVX-512 region, for
// eight lanes: GCC builds a function template's operations for the target of
// the place that defines it, and lowers 64-byte vectors lane by lane where
// that has none, even once they are inlined into an AVX-512 function. The
// includer defines LaneTraits, Mask and kWidth.

/// A comparison's result as a lane mask (vector comparisons give one already).
[[gnu::always_inline]] inline int64_t as_mask(bool b) { return -static_cast<int64_t>(b); }
template <class M>
[[gnu::always_inline]] inline M as_mask(M m) {
  return m;
}

// The comparisons and the selection of the walk, per lane. SSE2 has no 64-bit
// integer comparison or blend, and GCC would take the two lanes apart to
// build masks from generic vector code; the SSE2 forms below keep both in
// vector registers.

/// The mask of the lanes where a < b.
template <class F>
[[gnu::always_inline]] inline Mask<F> lt(F a, F b) {
#if defined(__SSE2__)
  if constexpr (std::is_same_v<F, simd::f64x2>) return (simd::i64x2)_mm_cmplt_pd(a, b);
#endif
  return as_mask(a < b);
}

/// The mask of the lanes where a <= b.
template <class F>
[[gnu::always_inline]] inline Mask<F> le(F a, F b) {
#if defined(__SSE2__)
  if constexpr (std::is_same_v<F, simd::f64x2>) return (simd::i64x2)_mm_cmple_pd(a, b);
#endif
  return as_mask(a <= b);
}

/// Per lane m ? a : b, for a lane mask m.
template <class F>
[[gnu::always_inline]] inline F select(Mask<F> m, F a, F b) {
  if constexpr (std::is_same_v<F, simd::f64x2>) {
    return (F)(((Mask<F>)a & m) | ((Mask<F>)b & ~m));
  } else {
    return m ? a : b;
  }
}

/// Per lane a < b ? a : b, which is SSE2's minpd.
template <class F>
[[gnu::always_inline]] inline F min_lanes(F a, F b) {
#if defined(__SSE2__)
  if constexpr (std::is_same_v<F, simd::f64x2>) return _mm_min_pd(a, b);
#endif
  return a < b ? a : b;
}

/// Whether any lane of the mask is set.
[[gnu::always_inline]] inline bool any(int64_t m) { return m != 0; }
[[gnu::always_inline]] inline bool any(simd::i64x2 m) {
#if defined(__SSE2__)
  return _mm_movemask_pd((__m128d)m) != 0;
#else
  return (m[0] | m[1]) != 0;
#endif
}
[[gnu::always_inline]] inline bool any(simd::i64x4 m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }

/// The mask of the negative lanes.
[[gnu::always_inline]] inline int64_t negative(int64_t v) { return v >> 63; }
[[gnu::always_inline]] inline simd::i64x2 negative(simd::i64x2 v) {
  // SSE2 compares no 64-bit integers: spread each high half's sign instead.
  using i32x4 = int32_t __attribute__((vector_size(16)));
  const i32x4 s = (i32x4)v >> 31;
  return (simd::i64x2)__builtin_shufflevector(s, s, 1, 1, 3, 3);  // GCC 12 and clang
}
[[gnu::always_inline]] inline simd::i64x4 negative(simd::i64x4 v) { return v < 0; }
[[gnu::always_inline]] inline simd::i64x8 negative(simd::i64x8 v) { return v < 0; }

/// x in every lane.
template <class F>
[[gnu::always_inline]] inline F splat(double x) {
  if constexpr (std::is_arithmetic_v<F>) {
    return x;
  } else {
    return F{} + x;
  }
}

/// Lane k of v (v itself for a scalar).
template <class V>
[[gnu::always_inline]] inline auto get_lane(const V& v, int k) {
  if constexpr (std::is_arithmetic_v<V>) {
    return v;
  } else {
    return v[k];
  }
}

/// The vector (or scalar) V whose lane k is get(*w[k]), built in one
/// expression: lane-by-lane stores would go through memory.
template <class V, class S, class Get>
[[gnu::always_inline]] inline V gather(const S* const* w, Get get) {
  if constexpr (std::is_arithmetic_v<V>) {
    return static_cast<V>(get(*w[0]));
  } else {
    using T = std::remove_cvref_t<decltype(V{}[0])>;
    if constexpr (sizeof(V) == 2 * sizeof(T)) {
      return V{static_cast<T>(get(*w[0])), static_cast<T>(get(*w[1]))};
    } else {
      static_assert(sizeof(V) == 4 * sizeof(T));
      return V{static_cast<T>(get(*w[0])), static_cast<T>(get(*w[1])), static_cast<T>(get(*w[2])),
               static_cast<T>(get(*w[3]))};
    }
  }
}

/// kWidth<F> walks, one per lane: VoxelWalk's fields by axis (x, y, z), as
/// separate variables so that the loop keeps them in registers.
template <class F>
struct Lanes {
  F tx, ty, tz, dtx, dty, dtz;
  Mask<F> dix, diy, diz, lx, ly, lz, idx;
  F t_enter;
  F ox, oy, oz, sx, sy, sz;
};

// Gathers the three axes of an array field of the walks into x, y, z.
template <class V, class A>
[[gnu::always_inline]] inline void gather_axes(const VoxelWalk* const* w, A VoxelWalk::*field, V& x, V& y, V& z) {
  x = gather<V>(w, [field](const VoxelWalk& s) { return (s.*field)[0]; });
  y = gather<V>(w, [field](const VoxelWalk& s) { return (s.*field)[1]; });
  z = gather<V>(w, [field](const VoxelWalk& s) { return (s.*field)[2]; });
}

/// Gathers walks w[0 .. kWidth<F>) into lanes, each entering its cell at t = 0.
template <class F>
[[gnu::always_inline]] inline Lanes<F> load_lanes(const VoxelWalk* const* w) {
  Lanes<F> l;
  gather_axes(w, &VoxelWalk::t, l.tx, l.ty, l.tz);
  gather_axes(w, &VoxelWalk::dt, l.dtx, l.dty, l.dtz);
  gather_axes(w, &VoxelWalk::di, l.dix, l.diy, l.diz);
  gather_axes(w, &VoxelWalk::left, l.lx, l.ly, l.lz);
  gather_axes(w, &VoxelWalk::off, l.ox, l.oy, l.oz);
  gather_axes(w, &VoxelWalk::step, l.sx, l.sy, l.sz);
  l.idx = gather<Mask<F>>(w, [](const VoxelWalk& s) { return s.idx; });
  l.t_enter = F{};
  return l;
}

/// The next crossing of each lane's walk: the axis masks and its t.
template <class F>
struct Crossing {
  Mask<F> ax, ay, az;
  F t;
};

/// Per lane the axis whose next crossing is nearest, ties to the later axis:
/// x < y ? (x < z ? x : z) : (y < z ? y : z).
template <class F>
[[gnu::always_inline]] inline Crossing<F> next_crossing(const Lanes<F>& w) {
  const F t_xy = min_lanes(w.tx, w.ty);
  const Mask<F> xy_lt_z = lt(t_xy, w.tz);
  // ~mask would be one more operation: the complements are compared directly.
  return {xy_lt_z & lt(w.tx, w.ty), xy_lt_z & le(w.ty, w.tx), le(w.tz, t_xy), min_lanes(t_xy, w.tz)};
}

// The t of an axis's crossing after the one it makes now; l is the crossings
// left after it. A steered axis with none left crosses no more.
template <bool kSteer, class F>
[[gnu::always_inline]] inline F after(F t, F dt, Mask<F> l) {
  if constexpr (kSteer) {
    return select<F>(as_mask(l == 0), splat<F>(std::numeric_limits<double>::infinity()), t + dt);
  } else {
    return t + dt;
  }
}

// One axis's part of a step: m is the mask of the lanes that cross it. The
// crossing axis counts down, from 0 to -1 when it had none left (masks are -1).
template <bool kSteer, bool kOffsets, class F>
[[gnu::always_inline]] inline void cross(Mask<F> m, F& t, F dt, Mask<F>& left, Mask<F> di, Mask<F>& idx, F& off,
                                         F step) {
  left += m;
  t = select<F>(m, after<kSteer>(t, dt, left), t);
  idx += m & di;
  if constexpr (kOffsets) off += select<F>(m, step, F{});
}

/// Moves each lane's walk across its crossing c into the next cell and
/// returns the mask of the lanes whose walk ends in the cell it leaves: c at
/// or beyond stop_at, or (bounded) c out of the grid. kOffsets keeps the
/// offsets from the reference cell.
template <bool kSteer, bool kOffsets, class F>
[[gnu::always_inline]] inline Mask<F> step(Lanes<F>& w, const Crossing<F>& c, F stop_at) {
  if constexpr (kWidth<F> == 1) {
    // One walk branches to the axis that crosses: along a ray mostly the same
    // one, so the branch is cheaper than working all three axes.
    if (c.ax) {
      cross<kSteer, kOffsets, F>(-1, w.tx, w.dtx, w.lx, w.dix, w.idx, w.ox, w.sx);
    } else if (c.ay) {
      cross<kSteer, kOffsets, F>(-1, w.ty, w.dty, w.ly, w.diy, w.idx, w.oy, w.sy);
    } else {
      cross<kSteer, kOffsets, F>(-1, w.tz, w.dtz, w.lz, w.diz, w.idx, w.oz, w.sz);
    }
  } else {
    cross<kSteer, kOffsets, F>(c.ax, w.tx, w.dtx, w.lx, w.dix, w.idx, w.ox, w.sx);
    cross<kSteer, kOffsets, F>(c.ay, w.ty, w.dty, w.ly, w.diy, w.idx, w.oy, w.sy);
    cross<kSteer, kOffsets, F>(c.az, w.tz, w.dtz, w.lz, w.diz, w.idx, w.oz, w.sz);
  }
  Mask<F> ends = le(stop_at, c.t);
  if constexpr (!kSteer) ends |= negative(w.lx | w.ly | w.lz);
  w.t_enter = c.t;
  return ends;
}

/// Runs the walks of the `active` lanes from their current cells until every
/// one has ended and returns each lane's number of cells. Before each step it
/// calls emit(n, w, t_exit) for cell n of every lane (t_exit: the t of the
/// crossing out of it). A lane that has ended steps on, uncounted, until all
/// have: its cells past its count are emitted too, so outputs hold as many
/// cells as the longest walk. An emit returning bool (one walk only) stops
/// the walk after that cell on false.
template <bool kSteer, bool kOffsets, class F, class Emit>
[[gnu::always_inline]] inline Mask<F> run(Lanes<F>& w, Mask<F> active, F stop_at, Emit&& emit) {
  Mask<F> count{};
  if (!any(active)) return count;
  for (size_t n = 0;; ++n) {
    const Crossing<F> c = next_crossing(w);
    if constexpr (std::is_same_v<decltype(emit(n, w, c.t)), bool>) {
      static_assert(kWidth<F> == 1, "only one walk can stop early");
      if (!emit(n, w, c.t)) return static_cast<Mask<F>>(n + 1);
    } else {
      emit(n, w, c.t);
    }
    const Mask<F> ends = step<kSteer, kOffsets>(w, c, stop_at);
    if constexpr (kWidth<F> == 1) {
      if (ends) return static_cast<Mask<F>>(n + 1);
    } else {
      count -= active;
      active &= ~ends;
      if (!any(active)) return count;
    }
  }
}

