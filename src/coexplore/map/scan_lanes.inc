// The scan integrator's lane code (grid_walk.h), written once and built once
// per lane width by grid_walk.cc: one lane (F = double) and, under #pragma GCC
// target, AVX2's four (F = simd::f64x4) and AVX-512's eight (simd::f64x8).
// The includer defines F and the parts that need instructions of their own:
// sqrt_lanes(x), fresh_bits (bit k: lane k is a miss whose cell's mark is
// below `touched`, gathered) and lower_bits (bit k: eq. 1 lowers lane k's cell).

using M = walk::Mask<F>;
inline constexpr int kLanes = walk::kWidth<F>;

// The lanes V{get(0), ..., get(kLanes - 1)}, or get(0) for one lane.
template <class V, class Get, size_t... K>
[[gnu::always_inline]] inline V lanes_of(Get get, std::index_sequence<K...>) {
  if constexpr (std::is_arithmetic_v<V>) {
    return get(0);
  } else {
    return V{get(K)...};
  }
}
template <class V, class Get>
[[gnu::always_inline]] inline V lanes_of(Get get) {
  return lanes_of<V>(get, std::make_index_sequence<kLanes>());
}

// Per lane |v|, for 64-bit integer lanes.
[[gnu::always_inline]] inline M abs_lanes(M v) { return (v ^ (v >> 63)) - (v >> 63); }

// 32-bit integer lanes, for cell coordinates, and 8-bit ones, for kinds.
using I32 = std::conditional_t<kLanes == 1, int32_t, int32_t __attribute__((vector_size(4 * kLanes)))>;
using I8 = std::conditional_t<kLanes == 1, int8_t, int8_t __attribute__((vector_size(kLanes)))>;

// The sum of the lanes of v.
[[gnu::always_inline]] inline int64_t horizontal_sum(M v) {
  int64_t s = 0;
  for (int k = 0; k < kLanes; ++k) s += walk::get_lane(v, k);
  return s;
}

// Lane conversions (truncating, for values that fit).
template <class To, class From>
[[gnu::always_inline]] inline To convert(From v) {
  if constexpr (kLanes == 1) {
    return static_cast<To>(v);
  } else {
    return __builtin_convertvector(v, To);
  }
}

// Stores the lanes of v at p[0 .. kLanes).
template <class T, class V>
[[gnu::always_inline]] inline void store(T* p, V v) {
  static_assert(sizeof(V) == kLanes * sizeof(T));
  std::memcpy(p, &v, sizeof v);
}

// A cell: its coordinates in 64-bit lanes, and the lanes where it is in the grid.
struct Cells {
  M c[3];
  M inside;
};

// GridGeometry::contains(x) per lane and, where it holds, cell_of(x) (0
// elsewhere): the one quotient per axis both compute.
[[gnu::always_inline]] inline Cells cells_of(const GridGeometry& g, const F (&x)[3]) {
  Cells r;
  r.inside = ~M{};
  for (int a = 0; a < 3; ++a) {
    const F q = (x[a] - g.min()[a]) / g.resolution();
    const M in = walk::le(F{}, q) & walk::lt(q, walk::splat<F>(g.dims()[a]));
    r.inside &= in;
    // q >= 0: truncation is the floor.
    r.c[a] = convert<M>(convert<I32>(walk::select<F>(in, q, F{})));
  }
  return r;
}

// Whether any lane of m is set.
[[gnu::always_inline]] inline bool any_lane(M m) {
  for (int k = 0; k < kLanes; ++k)
    if (walk::get_lane(m, k) != 0) return true;
  return false;
}

// Per lane m ? a : b, for integer lanes.
[[gnu::always_inline]] inline M pick(M m, M a, M b) { return m ? a : b; }

// Per lane v, or cap where v is negative or above it (an unsigned minimum).
[[gnu::always_inline]] inline M clamp_index(M v, int64_t cap) {
  using U = std::conditional_t<kLanes == 1, uint64_t, uint64_t __attribute__((vector_size(8 * kLanes)))>;
  const U u = (U)v, c = U{} + static_cast<uint64_t>(cap);
  return (M)(u < c ? u : c);
}

// Pass 1 for points [k0, k0 + kLanes): the integrator's rules, every branch
// computed in every lane and the lane's own chosen. Returns the lanes' number
// of no-returns.
template <bool kDistance>
[[gnu::always_inline]] inline int64_t find_lanes(const GridGeometry& g, const RaySetup& s, const Eigen::Vector3f* p,
                                                 const ScanRays& out, size_t k0) {
  F pt[3], ray[3];
  M finite = ~M{};
  for (int a = 0; a < 3; ++a) {
    pt[a] = lanes_of<F>([&](size_t k) { return static_cast<double>(p[k0 + k][a]); });
    finite &= walk::as_mask(pt[a] - pt[a] == F{});  // inf - inf and NaN are NaN
    ray[a] = pt[a] - s.origin[a];
  }
  const F r = sqrt_lanes((ray[0] * ray[0] + ray[1] * ray[1]) + ray[2] * ray[2]);  // Eigen's norm(), in its order
  const M far = finite & walk::lt(walk::splat<F>(s.max_range), r);
  const Cells hc = cells_of(g, pt);
  const M hit = finite & ~far & hc.inside;
  // A clearing ray ends at the point or, beyond max range, at its truncation.
  // (Each part below runs only where some lane needs it: lanes that do not
  // take it keep what they had, so the result is the same.)
  F end[3] = {pt[0], pt[1], pt[2]};
  Cells last = hc;
  if (any_lane(far)) {
    const F scale = walk::splat<F>(s.max_range) / r;
    for (int a = 0; a < 3; ++a) end[a] = walk::select<F>(far, s.origin[a] + ray[a] * scale, pt[a]);
    last = cells_of(g, end);
  }
  M fast = (s.origin_inside ? finite : M{}) & (hit | last.inside);
  M dist{};
  F t_hit{};
  if constexpr (kDistance) {
    // Eq. 1: extended by d_max; an extension leaving the grid is cut just
    // before the border (t rescaled to the cut segment), unless that cut
    // point is not past the hit or not inside: then it is clipped.
    dist = hit & walk::lt(F{}, r);
    if (any_lane(dist)) {
      const F extend = walk::splat<F>(s.distance_max) / r;
      t_hit = walk::splat<F>(1.0) / (walk::splat<F>(1.0) + extend);
      F e[3], d[3];
      for (int a = 0; a < 3; ++a) {
        e[a] = pt[a] + ray[a] * extend;
        d[a] = e[a] - s.origin[a];
      }
      const Cells e_cell = cells_of(g, e);
      M cuts{};
      Cells stop_cell{};
      F stop[3] = {};
      if (s.origin_inside && any_lane(dist & ~e_cell.inside)) {
        F exit = walk::splat<F>(1.0);  // the fraction of origin -> e at which it leaves the grid
        for (int a = 0; a < 3; ++a) {
          const M up = walk::lt(F{}, d[a]), down = walk::lt(d[a], F{});
          const F bound = walk::select<F>(up, walk::splat<F>(g.max()[a]), walk::splat<F>(g.min()[a]));
          exit = walk::select<F>(up | down, walk::min_lanes((bound - s.origin[a]) / d[a], exit), exit);
        }
        const F cut = exit * (1.0 - 1e-9);
        for (int a = 0; a < 3; ++a) stop[a] = s.origin[a] + d[a] * cut;
        stop_cell = cells_of(g, stop);
        cuts = ~e_cell.inside & walk::lt(t_hit, cut) & stop_cell.inside;
        t_hit = walk::select<F>(cuts, t_hit / cut, t_hit);
      }
      for (int a = 0; a < 3; ++a) {
        end[a] = walk::select<F>(dist, walk::select<F>(cuts, stop[a], e[a]), end[a]);
        last.c[a] = pick(dist, pick(cuts, stop_cell.c[a], e_cell.c[a]), last.c[a]);
      }
      fast = pick(dist, (s.origin_inside ? ~M{} : M{}) & (e_cell.inside | cuts), fast);
    }
  }
  // A hit (without eq. 1) walks to the point, in its cell.
  for (int a = 0; a < 3; ++a) {
    const M plain = hit & ~dist;
    end[a] = walk::select<F>(plain, pt[a], end[a]);
    last.c[a] = pick(plain, hc.c[a], last.c[a]);
    store(out.end[a] + k0, end[a]);
    store(out.last[a] + k0, convert<I32>(last.c[a]));
    store(out.hit_cell[a] + k0, convert<I32>(hc.c[a]));
  }
  store(out.t_hit + k0, t_hit);
  // The hit cell's index (-1: no hit), and the kinds and walks as bytes.
  const M hit_idx = hc.c[0] + int64_t(g.dims()[0]) * (hc.c[1] + int64_t(g.dims()[1]) * hc.c[2]);
  store(out.hit + k0, pick(hit, hit_idx, M{} - 1));
  const M kind = pick(finite, pick(dist, M{} + int64_t(RayKind::kHitAndDistance),
                                   pick(hit, M{} + int64_t(RayKind::kHit), M{} + int64_t(RayKind::kClear))),
                      M{} + int64_t(RayKind::kSkipped));
  store(reinterpret_cast<int8_t*>(out.kind) + k0, convert<I8>(kind));
  store(reinterpret_cast<int8_t*>(out.fast) + k0, convert<I8>(fast & 1));
  return -horizontal_sum(far);  // masks are -1 where set
}

// Rays first .. first + kLanes - 1 as walks in lanes, each before its first
// step: bit for bit begin_voxel_walk's fields.
[[gnu::always_inline]] inline walk::Lanes<F> build_lanes(const WalkStart& s, const ScanRays& rays, size_t first) {
  const F inf = walk::splat<F>(std::numeric_limits<double>::infinity());
  F t[3], dt[3], off[3], step[3];
  M di[3], left[3];
  for (int a = 0; a < 3; ++a) {
    const F d = lanes_of<F>([&](size_t k) { return rays.end[a][first + k]; }) - s.start[a];
    const M pos = walk::lt(F{}, d), neg = walk::lt(d, F{});
    left[a] = abs_lanes(lanes_of<M>([&](size_t k) { return int64_t(rays.last[a][first + k]); }) - s.cell[a]);
    t[a] = walk::select<F>(pos, walk::splat<F>(s.up[a]), walk::splat<F>(s.down[a])) / d;
    dt[a] = walk::select<F>(pos, walk::splat<F>(s.res), walk::splat<F>(-s.res)) / d;
    const M none = ~(pos | neg);  // d = 0: no crossing on this axis
    t[a] = walk::select<F>(none | walk::as_mask(left[a] == 0), inf, t[a]);
    dt[a] = walk::select<F>(none, inf, dt[a]);
    di[a] = (pos & s.stride[a]) | (neg & -s.stride[a]);
    step[a] = walk::select<F>(pos, walk::splat<F>(1.0), walk::select<F>(neg, walk::splat<F>(-1.0), F{}));
    off[a] = lanes_of<F>([&](size_t k) { return double(s.cell[a] - rays.hit_cell[a][first + k]); });
  }
  walk::Lanes<F> l;
  l.tx = t[0], l.ty = t[1], l.tz = t[2];
  l.dtx = dt[0], l.dty = dt[1], l.dtz = dt[2];
  l.dix = di[0], l.diy = di[1], l.diz = di[2];
  l.lx = left[0], l.ly = left[1], l.lz = left[2];
  l.idx = M{} + s.idx;
  l.t_enter = F{};
  l.ox = off[0], l.oy = off[1], l.oz = off[2];
  l.sx = step[0], l.sy = step[1], l.sz = step[2];
  return l;
}

// Runs the walks of rays first .. first + kLanes - 1, lane k into fresh[k]
// (count[k] cells), and returns the mask of the lanes to run again steered (bit
// k: lane k). A walk of L crossings has L + 1 cells, so lane k is active while
// the step count n <= L_k; a lane that has ended steps on with the others but
// touches no memory.
//
// kSteer is the walk of voxel_walk.h. Without it an axis goes on after its
// last crossing, which saves the per-step test: before that it makes the
// steered walk's choices (its time is the same, and an axis the steered walk
// has stopped is not chosen), and if it ever chose such an axis it has too
// many crossings on it for good, so its last cell is not its end cell. A
// linear index names one cell inside the grid, but a lane gone astray may
// have left it: its x crossings are counted too, and with them right, a y
// crossing traded for a z one moves the index by +-nx +- nx ny, never 0 (an
// axis with none to make never crosses, so both have some and ny > 1). Only
// a walk steered to a cell its end is not in gets past the index with its x
// count wrong (a test builds one). If a lane's last cell or x count is
// wrong, every lane runs again steered, one at a time, and nothing the lanes
// recorded is kept: the lane after a lane gone astray may have skipped a cell
// it took for a repeat of that lane's. Until it ends, a lane gone astray may
// leave the grid, so its index is clamped for the marks and distances. (Few
// walks go astray: none in the bench frame or a 100 s trial.) Eq. 1 lowers
// distances as it goes: each lowering logs the value it replaced, and the
// log is put back, last first, before the lanes run again. One lane walks
// eq. 1 steered only: its lower_bits reads the distance table, which a stray
// offset could overrun.
template <bool kDistance, bool kSteer>
[[gnu::always_inline]] inline unsigned run_lanes(const WalkStart& s, const ScanRays& rays, size_t first,
                                                 const WalkTargets& out, int64_t* const* fresh, size_t* count) {
  static_assert(kSteer || !kDistance || kLanes > 1);
  walk::Lanes<F> l = build_lanes(s, rays, first);
  const M last_n = l.lx + l.ly + l.lz;
  int64_t steps = 0;
  for (int k = 0; k < kLanes; ++k) steps = std::max<int64_t>(steps, walk::get_lane(last_n, k));
  const auto kind_is = [&](RayKind kind) {
    return lanes_of<M>([&](size_t k) { return -int64_t(rays.kind[first + k] == kind); });
  };
  const M clear = kind_is(RayKind::kClear);
  [[maybe_unused]] const M dist = kind_is(RayKind::kHitAndDistance);
  [[maybe_unused]] const M hit = lanes_of<M>([&](size_t k) { return rays.hit[first + k]; });
  [[maybe_unused]] const F t_hit = lanes_of<F>([&](size_t k) { return rays.t_hit[first + k]; });
  const F inf = walk::splat<F>(std::numeric_limits<double>::infinity());
  M before = ~M{};  // kHitAndDistance: still before the hit
  // !kSteer: each lane's end cell, and its index and x count at its last cell.
  [[maybe_unused]] M end_idx{}, last_idx{}, last_lx{};
  if constexpr (!kSteer) {
    end_idx = lanes_of<M>([&](size_t k) {
      return rays.last[0][first + k] * s.stride[0] + rays.last[1][first + k] * s.stride[1] +
             rays.last[2][first + k] * s.stride[2];
    });
  }
  // Cells left after this one (< 0: ended), and the same less one for a
  // kClear walk, whose last cell is no miss: a cell is a miss where >= 0.
  M left = last_n, miss_left = last_n + clear;
  size_t n_fresh[kLanes] = {};
  [[maybe_unused]] size_t undone = 0;  // !kSteer: eq. 1's log (out.undo) holds this many
  for (int64_t n = 0;; ++n, left -= 1, miss_left -= 1) {
    const walk::Crossing<F> c = walk::next_crossing(l);
    // Before the hit: up to the hit cell, or the hit point's fraction should
    // rounding step past it; once ended it stays ended.
    if constexpr (kDistance) before &= ~dist | (walk::as_mask(l.idx != hit) & walk::lt(l.t_enter, t_hit));
    const M miss = before & ~walk::negative(miss_left);
    // The lanes are read through memory only when a cell needs it: a lane
    // read by a variable index would keep the vector in memory every step.
    const M at = kSteer ? l.idx : clamp_index(l.idx, s.cells - 1);
    if (unsigned f = fresh_bits(out.mark, at, miss, out.touched); f != 0) {
      int64_t cell[kLanes];
      store(cell, l.idx);
      for (; f != 0; f &= f - 1) {
        const int k = __builtin_ctz(f);
        fresh[k][n_fresh[k]++] = cell[k];
      }
    }
    if constexpr (kDistance) {
      // Eq. 1: d_i = min(d_i, res * |offset from the hit cell|). Offsets are
      // exact small integers held in doubles: so is their square. Two lanes
      // in one cell each take the smaller value. Unsteered, the value it
      // replaces is logged, for a lane that goes astray.
      const F d2 = l.ox * l.ox + l.oy * l.oy + l.oz * l.oz;
      if (unsigned f = lower_bits(out, at, d2, ~walk::negative(left) & dist); f != 0) {
        int64_t cell[kLanes];
        double sq[kLanes];
        store(cell, at);
        store(sq, d2);
        for (; f != 0; f &= f - 1) {
          const int k = __builtin_ctz(f);
          float& d = out.distance[cell[k]];
          if constexpr (!kSteer) out.undo[undone++] = {cell[k], d};
          // The table's entry, computed as the table does (an astray offset can lie beyond it).
          d = std::min(d, static_cast<float>(out.resolution * std::sqrt(sq[k])));
        }
      }
    }
    if constexpr (!kSteer) {
      const M at_end = walk::as_mask(left == 0);
      last_idx = pick(at_end, l.idx, last_idx);
      last_lx = pick(at_end, l.lx, last_lx);
    }
    if (n == steps) break;
    if constexpr (kSteer) {
      walk::step</*kSteer=*/true, kDistance>(l, c, inf);
    } else {
      l.tx = walk::select<F>(c.ax, l.tx + l.dtx, l.tx);
      l.ty = walk::select<F>(c.ay, l.ty + l.dty, l.ty);
      l.tz = walk::select<F>(c.az, l.tz + l.dtz, l.tz);
      l.lx += c.ax;
      l.idx += c.ax ? l.dix : (c.ay ? l.diy : l.diz);  // exactly one axis crosses
      if constexpr (kDistance) {
        l.ox += walk::select<F>(c.ax, l.sx, F{});
        l.oy += walk::select<F>(c.ay, l.sy, F{});
        l.oz += walk::select<F>(c.az, l.sz, F{});
        l.t_enter = c.t;
      }
    }
  }
  unsigned again = 0;
  for (int k = 0; k < kLanes; ++k) count[k] = n_fresh[k];
  if constexpr (!kSteer) {
    if (any_lane(walk::as_mask(last_idx != end_idx) | walk::as_mask(last_lx != 0))) {
      again = (1u << kLanes) - 1;
      // Eq. 1's lowerings undone, last first: the cells hold what they held before.
      if constexpr (kDistance) {
        while (undone > 0) {
          --undone;
          out.distance[out.undo[undone].cell] = out.undo[undone].distance;
        }
      }
    }
  }
  return again;
}

// The entry points of a lane build (not inlined): one per distance setting,
// without eq. 1 the loop keeps more of its state in registers.
template <bool kDistance>
unsigned run(const WalkStart& s, const ScanRays& rays, size_t first, const WalkTargets& out, int64_t* const* fresh,
             size_t* count) {
  return run_lanes<kDistance, false>(s, rays, first, out, fresh, count);
}

// Pass 1 for points [0, n), n a multiple of kLanes.
template <bool kDistance>
int64_t find(const GridGeometry& g, const RaySetup& s, const Eigen::Vector3f* p, size_t n, const ScanRays& out) {
  int64_t no_return = 0;
  for (size_t k = 0; k < n; k += kLanes) no_return += find_lanes<kDistance>(g, s, p, out, k);
  return no_return;
}
