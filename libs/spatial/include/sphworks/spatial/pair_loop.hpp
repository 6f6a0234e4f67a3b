#pragma once
// The pair iteration of the solver (style.md lesson 7: one iteration routine, many small physics
// functors; design §5 "pair sums use the a<->b symmetry (each pair once)"; docs/neighbours.md).
//
// All loops run over a CellGrid built on the current storage (cell_grid.hpp: grid.build then
// ParticleSet::permute(grid.order())), and call a functor
//     f(std::size_t a, std::size_t b, const Vec3& r_ab, double r2)
// for neighbours closer than `radius` (r2 < radius^2, radius <= grid.max_radius()), where
//     r_ab = (x_a - x_b) - s        componentwise, in this order of operations, with s the
//                                   periodic shift (0 or +-L per periodic axis) that makes it the
//                                   minimum image; the result is bit-identical to the textbook
//                                   d = x_a - x_b; d -= L if d > L/2; d += L if d < -L/2,
//     r2   = norm2(r_ab)             (x^2 + y^2 + z^2, in this order).
// The functor is a template parameter: inlined, no std::function, no virtual call per pair.
// No loop allocates memory. f must not throw (it may run inside an OpenMP region).
//
// Loops:
//   for_each_pair           serial; every unordered pair once, a < b in storage order; cells in
//                           linear order with the half stencil (own cell + 13 neighbours). Any
//                           functor, including one with internal state.
//   for_each_pair_parallel  the same pairs, on OpenMP threads, for symmetric accumulation into
//                           per-particle arrays from both sides (f writes data of a and b only,
//                           and reads no array that the pass writes). Race-free and
//                           deterministic: see the guarantee below.
//   for_each_neighbour      gather: for each particle a, every neighbour b != a (each pair seen
//                           from both sides), on OpenMP threads; f writes data of a only. For
//                           operators that are not symmetric (Shepard, normals, free surface).
//   for_each_near           serial: the particles near an arbitrary point (probes).
//
// Guarantee of for_each_pair_parallel. The grid is cut into slabs along its slowest axis g2
// (grid.slab_layers(): one cell layer each, the last one two layers when g2 is periodic with an
// odd count, so the count is even). The half stencil of a cell in layer l reaches layers l and
// l+1 only, so slab k writes particles of slabs k and k+1 (the last slab of a periodic g2 writes
// slab 0). All even slabs run concurrently, then, after a barrier, all odd slabs: no two
// concurrent slabs write the same particle, so there is no data race and no atomic. The slabs
// depend on the grid only, each slab is processed serially in a fixed order, and the phases run
// in a fixed order: each particle receives its contributions in one fixed sequence whatever the
// thread count or schedule, so the results are bit-identical for 1, 2 or any number of threads
// (tests/unit/spatial). They are not bit-identical to for_each_pair, which visits cells in
// another order (equal to round-off).
#include "sphworks/core/error.hpp"
#include "sphworks/spatial/active_cells.hpp"
#include "sphworks/spatial/cell_grid.hpp"

#include <omp.h>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace sphworks::spatial {

/// |d|^2 as every loop of this module computes it (x^2 + y^2 + z^2, in this order).
inline double norm2(const Vec3& d) { return d.x() * d.x() + d.y() * d.y() + d.z() * d.z(); }

namespace detail {

/// A run of cells contiguous in the sorted storage that share one periodic shift.
struct Range {
  std::size_t begin, end;
  Vec3 shift;    // subtracted from x_a - x_b
  bool shifted;  // shift != 0
  bool swap;     // the cells come before the own cell in storage: call f(b, a, -r, r2)
};

// Neighbour coordinate j = i + d along grid axis g, wrapped on a periodic axis (with the shift of
// the image); false when it falls off a non-periodic axis.
inline bool neighbour(const CellGrid& g, int gaxis, int i, int d, int& j, double& shift) {
  j = i + d;
  shift = 0;
  const int n = g.n(gaxis);
  if (j < 0) {
    if (!g.periodic_g(gaxis)) return false;
    j += n;
    shift = -g.length(g.axis(gaxis));
  } else if (j >= n) {
    if (!g.periodic_g(gaxis)) return false;
    j -= n;
    shift = g.length(g.axis(gaxis));
  }
  return true;
}

// Appends the cells (i0 + d0, i1 + d1, i2 + d2), d0 = d0_lo..reach, as ranges (contiguous cells
// with the same shift merged: a row is one range, two where it wraps). With `only` non-null, the
// cells c with only[c] == 0 are left out. Returns the new count.
inline int add_row(const CellGrid& g, std::span<const CellGrid::Index> cs, std::size_t own, int i0,
                   int i1, int i2, int d0_lo, int d1, int d2, Range* out, int count,
                   const std::uint8_t* only = nullptr) {
  int j1, j2;
  double s1, s2;
  if (!neighbour(g, 1, i1, d1, j1, s1) || !neighbour(g, 2, i2, d2, j2, s2)) return count;
  bool have_prev = false;
  std::size_t prev_lin = 0;
  double prev_s0 = 0;
  for (int d0 = d0_lo; d0 <= g.reach(); ++d0) {
    int j0;
    double s0;
    if (!neighbour(g, 0, i0, d0, j0, s0)) continue;
    const std::size_t lin = g.linear(j0, j1, j2);
    if (only && !only[lin]) {
      have_prev = false;
      continue;
    }
    if (have_prev && lin == prev_lin + 1 && s0 == prev_s0) {
      out[count - 1].end = cs[lin + 1];
    } else {
      Range& r = out[count++];
      r.begin = cs[lin];
      r.end = cs[lin + 1];
      r.shift = Vec3::Zero();
      r.shift[g.axis(0)] = s0;
      r.shift[g.axis(1)] = s1;
      r.shift[g.axis(2)] = s2;
      r.shifted = s0 != 0 || s1 != 0 || s2 != 0;
      r.swap = lin < own;
    }
    have_prev = true;
    prev_lin = lin;
    prev_s0 = s0;
  }
  return count;
}

// Ranges of the stencils: at most one per cell. A row gives two when it wraps once, but with a
// mask of wet cells (`only`) a row of 2 reach + 1 cells breaks into up to reach + 1 (a spray of
// wet and dry cells), so the bound is the stencil's cell count: 62 for a reach-2 half stencil,
// 125 for a full one. Two per row overflowed these arrays on the stack (a crash in the ISPH
// `seed` still tank once its particles had scattered).
inline constexpr int kStencilWidth = 2 * CellGrid::kMaxReach + 1;
inline constexpr int kMaxHalfRanges =
    CellGrid::kMaxReach * (1 + kStencilWidth + kStencilWidth * kStencilWidth);
inline constexpr int kMaxFullRanges = kStencilWidth * kStencilWidth * kStencilWidth;

// The half stencil of (i0, i1, i2): the cells of the (2 reach + 1)^3 block that follow the own
// cell in linear order: d0 = 1..reach in its own row, then the rows d2 = 0, d1 = 1..reach and
// d2 = 1..reach, d1 = -reach..reach, each with d0 = -reach..reach (reach 1: 13 cells).
inline int half_stencil(const CellGrid& g, std::span<const CellGrid::Index> cs, int i0, int i1,
                        int i2, Range* out, const std::uint8_t* only = nullptr) {
  const std::size_t own = g.linear(i0, i1, i2);
  const int R = g.reach();
  int n = add_row(g, cs, own, i0, i1, i2, 1, 0, 0, out, 0, only);
  for (int d1 = 1; d1 <= R; ++d1) n = add_row(g, cs, own, i0, i1, i2, -R, d1, 0, out, n, only);
  for (int d2 = 1; d2 <= R; ++d2)
    for (int d1 = -R; d1 <= R; ++d1) n = add_row(g, cs, own, i0, i1, i2, -R, d1, d2, out, n, only);
  return n;
}

// All (2 reach + 1)^3 cells around (i0, i1, i2), own included, rows in linear order.
inline int full_stencil(const CellGrid& g, std::span<const CellGrid::Index> cs, int i0, int i1,
                        int i2, Range* out, const std::uint8_t* only = nullptr) {
  const std::size_t own = g.linear(i0, i1, i2);
  const int R = g.reach();
  int n = 0;
  for (int d2 = -R; d2 <= R; ++d2)
    for (int d1 = -R; d1 <= R; ++d1)
      n = add_row(g, cs, own, i0, i1, i2, -R, d1, d2, out, n, only);
  return n;
}

// Candidates are filtered in chunks without a branch (an index is written for every candidate,
// the count advances only for a neighbour): about one candidate in six is a neighbour, so a
// branch per candidate mispredicts often. The functor then runs over the hits in ascending b,
// with r_ab recomputed by the same operations: the pairs, their order and their values are
// those of the plain loop.
inline constexpr std::size_t kFilterChunk = 64;

template <bool Shifted>
inline int filter_chunk(const Vec3* pos, const Vec3& xa, std::size_t b0, std::size_t b1,
                        const Vec3& shift, double R2, std::uint32_t* hit, double* hit_r2) {
  int n = 0;
  for (std::size_t b = b0; b < b1; ++b) {
    Vec3 d = xa - pos[b];
    if constexpr (Shifted) d -= shift;
    const double r2 = norm2(d);
    hit[n] = static_cast<std::uint32_t>(b);
    hit_r2[n] = r2;
    n += r2 < R2 ? 1 : 0;
  }
  return n;
}

template <bool Swap, bool Shifted, class F>
inline void pairs_in_range(const Vec3* pos, std::size_t a, const Vec3& xa, std::size_t begin,
                           std::size_t end, const Vec3& shift, double R2, F& f) {
  std::uint32_t hit[kFilterChunk];
  double hit_r2[kFilterChunk];
  for (std::size_t b0 = begin; b0 < end; b0 += kFilterChunk) {
    const std::size_t b1 = std::min(end, b0 + kFilterChunk);
    const int n = filter_chunk<Shifted>(pos, xa, b0, b1, shift, R2, hit, hit_r2);
    for (int k = 0; k < n; ++k) {
      const std::size_t b = hit[k];
      Vec3 d = xa - pos[b];
      if constexpr (Shifted) d -= shift;
      if constexpr (Swap)
        f(b, a, Vec3(-d), hit_r2[k]);
      else
        f(a, b, d, hit_r2[k]);
    }
  }
}

// Batched functors. A functor may take all the pairs of one particle a at once:
//     f.symmetric_batch(a, const PairHits& hits)
// with the neighbours b (hits.b[k], in the order of the plain loop), r2 and r_ab = x_a - x_b
// (minimum image) as arrays. Only for functors whose effect is the same for (a, b, r_ab) and
// (b, a, -r_ab) (the symmetric pair sums), so the swapped ranges need no swap. One pair at a
// time is bound by the latency of its sqrt and divisions; a particle's ~50-150 pairs in one
// loop let the compiler run them in SIMD lanes.
struct PairHits {
  static constexpr int kCapacity = 512;  // flushed to the functor before it can overflow
  std::uint32_t b[kCapacity];
  double r2[kCapacity], d0[kCapacity], d1[kCapacity], d2[kCapacity];
  int n = 0;
};

template <class F>
concept SymmetricBatch = requires(F& f, std::size_t a, const PairHits& hits) {
  f.symmetric_batch(a, hits);
};

// The candidates [b0, b1) of particle a (at xa) into `hits`: r_ab = (xa - x_b) - shift and
// r2 = norm2(r_ab) as every loop computes them, kept when r2 < R2, without a branch per
// candidate. With AVX-512, eight candidates at a time: their 24 coordinates in three loads,
// de-interleaved by permutes, and the neighbours compress-stored (the same values: the
// subtraction is the scalar one, the sum of squares in norm2's order of fused operations).
template <bool Shifted>
inline void filter_into(const Vec3* pos, const Vec3& xa, std::size_t b0, std::size_t b1,
                        const Vec3& shift, double R2, PairHits& hits) {
  int n = hits.n;
  std::size_t b = b0;
#if defined(__AVX512F__) && defined(__AVX512VL__)
  {
    const __m512i ix = _mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0);
    const __m512i ix2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 10, 13);  // x of 6, 7 from c
    const __m512i iy = _mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0);
    const __m512i iy2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 8, 11, 14);
    const __m512i iz = _mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0);
    const __m512i iz2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15);
    const __m512d ax = _mm512_set1_pd(xa.x()), ay = _mm512_set1_pd(xa.y()), az = _mm512_set1_pd(xa.z());
    const __m512d sx = _mm512_set1_pd(shift.x()), sy = _mm512_set1_pd(shift.y()),
                  sz = _mm512_set1_pd(shift.z());
    const __m512d r2max = _mm512_set1_pd(R2);
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    for (; b + 8 <= b1; b += 8) {
      const double* q = pos[b].data();
      const __m512d c0 = _mm512_loadu_pd(q), c1 = _mm512_loadu_pd(q + 8), c2 = _mm512_loadu_pd(q + 16);
      // x: c0[0,3,6], c1[1,4,7], c2[2,5]; y: c0[1,4,7], c1[2,5], c2[0,3,6]; z: c0[2,5], ...
      const __m512d x = _mm512_permutex2var_pd(_mm512_permutex2var_pd(c0, ix, c1), ix2, c2);
      const __m512d y = _mm512_permutex2var_pd(_mm512_permutex2var_pd(c0, iy, c1), iy2, c2);
      const __m512d z = _mm512_permutex2var_pd(_mm512_permutex2var_pd(c0, iz, c1), iz2, c2);
      __m512d dx = _mm512_sub_pd(ax, x), dy = _mm512_sub_pd(ay, y), dz = _mm512_sub_pd(az, z);
      if constexpr (Shifted) {
        dx = _mm512_sub_pd(dx, sx);
        dy = _mm512_sub_pd(dy, sy);
        dz = _mm512_sub_pd(dz, sz);
      }
      const __m512d r2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dy, dy)));
      const __mmask8 k = _mm512_cmp_pd_mask(r2, r2max, _CMP_LT_OQ);
      if (!k) continue;
      const __m256i idx = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(b)), lane);
      _mm256_mask_compressstoreu_epi32(hits.b + n, k, idx);
      _mm512_mask_compressstoreu_pd(hits.r2 + n, k, r2);
      _mm512_mask_compressstoreu_pd(hits.d0 + n, k, dx);
      _mm512_mask_compressstoreu_pd(hits.d1 + n, k, dy);
      _mm512_mask_compressstoreu_pd(hits.d2 + n, k, dz);
      n += __builtin_popcount(k);
    }
  }
#endif
  for (; b < b1; ++b) {
    Vec3 d = xa - pos[b];
    if constexpr (Shifted) d -= shift;
    const double r2 = norm2(d);
    hits.b[n] = static_cast<std::uint32_t>(b);
    hits.r2[n] = r2;
    hits.d0[n] = d.x();
    hits.d1[n] = d.y();
    hits.d2[n] = d.z();
    n += r2 < R2 ? 1 : 0;
  }
  hits.n = n;
}

// Appends the neighbours of a among [begin, end) to `hits`, flushing them to f when the
// buffer could overflow.
template <bool Shifted, class F>
inline void collect_range(const Vec3* pos, std::size_t a, const Vec3& xa, std::size_t begin,
                          std::size_t end, const Vec3& shift, double R2, PairHits& hits, F& f) {
  for (std::size_t b0 = begin; b0 < end; b0 += kFilterChunk) {
    const std::size_t b1 = std::min(end, b0 + kFilterChunk);
    if (hits.n > PairHits::kCapacity - static_cast<int>(kFilterChunk)) {
      f.symmetric_batch(a, hits);
      hits.n = 0;
    }
    filter_into<Shifted>(pos, xa, b0, b1, shift, R2, hits);
  }
}

template <class F>
inline void collect_ranges(const Vec3* pos, std::size_t a, const Vec3& xa, const Range* ranges,
                           int nr, double R2, PairHits& hits, F& f) {
  for (int k = 0; k < nr; ++k) {
    const Range& r = ranges[k];
    if (r.begin == r.end) continue;
    if (r.shifted) collect_range<true>(pos, a, xa, r.begin, r.end, r.shift, R2, hits, f);
    else collect_range<false>(pos, a, xa, r.begin, r.end, r.shift, R2, hits, f);
  }
}

// The pairs of particle a (at xa) with the ranges of a stencil.
template <class F>
inline void pairs_in_ranges(const Vec3* pos, std::size_t a, const Vec3& xa, const Range* ranges,
                            int nr, double R2, F& f) {
  for (int k = 0; k < nr; ++k) {
    const Range& r = ranges[k];
    if (r.begin == r.end) continue;
    if (r.swap) {
      if (r.shifted) pairs_in_range<true, true>(pos, a, xa, r.begin, r.end, r.shift, R2, f);
      else pairs_in_range<true, false>(pos, a, xa, r.begin, r.end, r.shift, R2, f);
    } else {
      if (r.shifted) pairs_in_range<false, true>(pos, a, xa, r.begin, r.end, r.shift, R2, f);
      else pairs_in_range<false, false>(pos, a, xa, r.begin, r.end, r.shift, R2, f);
    }
  }
}

// Every pair of cell (i0, i1, i2) with itself and with its half stencil, each pair once. With
// `active`: nothing for a cell that is not near a wet one; a dry particle's pairs with the wet
// cells of the stencil only (and with its own cell when that is wet): a pair of two dry
// particles is of no interest.
template <class F>
inline void half_cell(const CellGrid& g, std::span<const CellGrid::Index> cs, const Vec3* pos,
                      int i0, int i1, int i2, double R2, F& f, const ActiveCells* active) {
  const std::size_t own = g.linear(i0, i1, i2);
  const std::size_t a0 = cs[own], a1 = cs[own + 1];
  if (a0 == a1) return;
  if (active && !active->near(own)) return;
  const bool own_wet = !active || active->wet(own);
  Range ranges[kMaxHalfRanges], wet_ranges[kMaxHalfRanges];
  const int nr = own_wet ? half_stencil(g, cs, i0, i1, i2, ranges) : 0;
  // The wet-only stencil, built when the first dry particle needs it (a dry cell: now).
  int nw = -1;
  const auto wet_stencil = [&] {
    if (nw < 0) nw = half_stencil(g, cs, i0, i1, i2, wet_ranges, active->wet_mask());
    return nw;
  };
  if (!own_wet && wet_stencil() == 0) return;
  const Vec3 zero = Vec3::Zero();
  if constexpr (SymmetricBatch<F>) {
    PairHits hits;
    for (std::size_t a = a0; a < a1; ++a) {
      const Vec3 xa = pos[a];
      hits.n = 0;
      if (own_wet) collect_range<false>(pos, a, xa, a + 1, a1, zero, R2, hits, f);
      if (!active || active->wet_particle(a)) collect_ranges(pos, a, xa, ranges, nr, R2, hits, f);
      else collect_ranges(pos, a, xa, wet_ranges, wet_stencil(), R2, hits, f);
      if (hits.n > 0) f.symmetric_batch(a, hits);
    }
  } else {
    for (std::size_t a = a0; a < a1; ++a) {
      const Vec3 xa = pos[a];
      if (own_wet) pairs_in_range<false, false>(pos, a, xa, a + 1, a1, zero, R2, f);
      if (!active || active->wet_particle(a)) pairs_in_ranges(pos, a, xa, ranges, nr, R2, f);
      else pairs_in_ranges(pos, a, xa, wet_ranges, wet_stencil(), R2, f);
    }
  }
}

// Every neighbour b != a of each particle a of cell (i0, i1, i2); with an ActiveCells, only the
// cells that `gather` asks for.
template <class F, class S>
inline void gather_cell(const CellGrid& g, std::span<const CellGrid::Index> cs, const Vec3* pos,
                        int i0, int i1, int i2, double R2, F& f, const ActiveCells* active,
                        Gather gather, const S& select) {
  const std::size_t own = g.linear(i0, i1, i2);
  const std::size_t a0 = cs[own], a1 = cs[own + 1];
  if (a0 == a1) return;
  const std::uint8_t* only = nullptr;
  if (active) {
    if (gather == Gather::OfWet && !active->wet(own)) return;
    if (gather == Gather::FromWet) {
      if (!active->near(own)) return;
      only = active->wet_mask();
    }
  }
  Range ranges[kMaxFullRanges];
  const int nr = full_stencil(g, cs, i0, i1, i2, ranges, only);
  const bool of_wet = active && gather == Gather::OfWet;
  for (std::size_t a = a0; a < a1; ++a) {
    if (of_wet && !active->wet_particle(a)) continue;
    if (!select(a)) continue;
    const Vec3 xa = pos[a];
    for (int k = 0; k < nr; ++k) {
      const Range& r = ranges[k];
      for (std::size_t b = r.begin; b < r.end; ++b) {
        if (b == a) continue;
        Vec3 d = xa - pos[b];
        if (r.shifted) d -= r.shift;
        const double r2 = norm2(d);
        if (r2 < R2) f(a, b, d, r2);
      }
    }
  }
}

struct AllParticles {
  bool operator()(std::size_t) const { return true; }
};

inline void check_loop(const CellGrid& g, std::size_t npos, double radius, const char* who) {
  if (!(radius > 0) || radius > g.max_radius())
    throw Error(std::string(who) + ": radius " + std::to_string(radius) +
                " must be positive and at most the grid's cell edge " +
                std::to_string(g.max_radius()) + " (build the grid with a larger edge)");
  if (g.cell_start().size() != g.num_cells() + 1 || npos != g.num_sorted())
    throw Error(std::string(who) + ": " + std::to_string(npos) +
                " positions but the grid was built for " + std::to_string(g.num_sorted()) +
                " (build the grid and permute the particles first)");
}

inline int thread_count(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

inline void check_active(const CellGrid& g, const ActiveCells* active, const char* who) {
  if (active && active->num_cells() != g.num_cells())
    throw Error(std::string(who) + ": the active cells were built for " +
                std::to_string(active->num_cells()) + " cells, the grid has " +
                std::to_string(g.num_cells()) + " (build them on this grid after its sort)");
}

}  // namespace detail

/// Serial: f(a, b, r_ab, r2) once per unordered pair with r2 < radius^2, a < b (storage order).
template <class F>
void for_each_pair(const CellGrid& g, std::span<const Vec3> pos, double radius, F&& f) {
  detail::check_loop(g, pos.size(), radius, "for_each_pair");
  const double R2 = radius * radius;
  const auto cs = g.cell_start();
  for (int i2 = 0; i2 < g.n(2); ++i2)
    for (int i1 = 0; i1 < g.n(1); ++i1)
      for (int i0 = 0; i0 < g.n(0); ++i0)
        detail::half_cell(g, cs, pos.data(), i0, i1, i2, R2, f, nullptr);
}

/// Parallel, race-free and deterministic (bit-identical for any thread count; see the header
/// comment): the pairs of for_each_pair, a < b, for symmetric accumulation into both a and b.
/// threads <= 0: OpenMP's default (omp_get_max_threads()). With `active` (built on g after its
/// sort): only pairs with a particle in a wet cell, in the same order (active_cells.hpp), for
/// functors that do nothing unless a or b is a particle of interest.
template <class F>
void for_each_pair_parallel(const CellGrid& g, std::span<const Vec3> pos, double radius, F&& f,
                            int threads = 0, const ActiveCells* active = nullptr) {
  detail::check_loop(g, pos.size(), radius, "for_each_pair_parallel");
  detail::check_active(g, active, "for_each_pair_parallel");
  const double R2 = radius * radius;
  const auto cs = g.cell_start();
  const auto layers = g.slab_layers();
  const int S = static_cast<int>(layers.size()) - 1;
  const Vec3* x = pos.data();
#pragma omp parallel num_threads(detail::thread_count(threads))
  for (int phase = 0; phase < 2; ++phase) {
    // Round-robin slabs (static, 1): balances a fluid that fills only part of the box. The
    // result does not depend on the schedule; the implicit barrier separates the phases.
#pragma omp for schedule(static, 1)
    for (int k = (phase + g.first_slab_phase()) % 2; k < S; k += 2)
      for (int i2 = layers[k]; i2 < layers[k + 1]; ++i2)
        for (int i1 = 0; i1 < g.n(1); ++i1)
          for (int i0 = 0; i0 < g.n(0); ++i0)
            detail::half_cell(g, cs, x, i0, i1, i2, R2, f, active);
  }
}

/// The gather for the particles a with select(a) only (the others' neighbours are not even
/// enumerated): the same calls as for_each_neighbour with a functor that returns at once for
/// the others, in the same order.
template <class S, class F>
void for_each_neighbour_of(const CellGrid& g, std::span<const Vec3> pos, double radius,
                           const S& select, F&& f, int threads = 0,
                           const ActiveCells* active = nullptr, Gather gather = Gather::OfWet) {
  detail::check_loop(g, pos.size(), radius, "for_each_neighbour");
  detail::check_active(g, active, "for_each_neighbour");
  const double R2 = radius * radius;
  const auto cs = g.cell_start();
  const Vec3* x = pos.data();
  const int n2 = g.n(2);
#pragma omp parallel for schedule(static, 1) num_threads(detail::thread_count(threads))
  for (int i2 = 0; i2 < n2; ++i2)
    for (int i1 = 0; i1 < g.n(1); ++i1)
      for (int i0 = 0; i0 < g.n(0); ++i0)
        detail::gather_cell(g, cs, x, i0, i1, i2, R2, f, active, gather, select);
}

/// Parallel gather: for each particle a, f(a, b, r_ab, r2) for every b != a with r2 < radius^2
/// (neighbour cells in linear order, b ascending within a cell). f writes data of a only. Each
/// a is handled by one thread in a fixed order: bit-identical for any thread count. With
/// `active` (built on g after its sort), the particles and neighbours that `gather` names
/// (active_cells.hpp), for functors that do nothing outside them.
template <class F>
void for_each_neighbour(const CellGrid& g, std::span<const Vec3> pos, double radius, F&& f,
                        int threads = 0, const ActiveCells* active = nullptr,
                        Gather gather = Gather::OfWet) {
  for_each_neighbour_of(g, pos, radius, detail::AllParticles{}, f, threads, active, gather);
}

/// Serial point query: f(b, r, r2) for every particle b with r2 < radius^2, r = (p - x_b) - s
/// (minimum image, p first wrapped into the box on periodic axes). p may lie outside the box on
/// a non-periodic axis (it then finds the particles within radius of it, if any).
template <class F>
void for_each_near(const CellGrid& g, std::span<const Vec3> pos, Vec3 p, double radius, F&& f) {
  detail::check_loop(g, pos.size(), radius, "for_each_near");
  if (!p.allFinite()) throw Error("for_each_near: the query point is not finite");
  wrap_periodic(g, std::span<Vec3>(&p, 1));
  int ig[3];
  for (int gi = 0; gi < 3; ++gi) {
    const int k = g.axis(gi);
    const double t = (p[k] - g.box().lo[k]) / g.edge(k) - g.offset(k);
    const int c = t < 0 ? 0 : (t >= g.n(gi) ? g.n(gi) - 1 : static_cast<int>(t));
    ig[gi] = c;
  }
  const double R2 = radius * radius;
  const auto cs = g.cell_start();
  detail::Range ranges[detail::kMaxFullRanges];
  const int nr = detail::full_stencil(g, cs, ig[0], ig[1], ig[2], ranges);
  for (int k = 0; k < nr; ++k) {
    const detail::Range& r = ranges[k];
    for (std::size_t b = r.begin; b < r.end; ++b) {
      Vec3 d = p - pos[b];
      if (r.shifted) d -= r.shift;
      const double r2 = norm2(d);
      if (r2 < R2) f(b, d, r2);
    }
  }
}

}  // namespace sphworks::spatial
