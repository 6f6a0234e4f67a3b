// The fluid fraction phi_f on a grid, evaluated exactly only in a narrow band around the level
// (free_surface.hpp; docs/post.md "surface"). No VTK here: contouring is free_surface_vtk.cpp;
// the particles, their cell list and the grid layout are free_surface_field.cpp.
//
// The field. phi_f(p) = sum_f V_f W(|p - x_f|) over the fluid particles within the support s
// of p (r^2 < s^2, r^2 = dx^2 + dy^2 + dz^2 in this order, W evaluated at sqrt(r^2)): the
// terms of solver::fluid_fraction (probes.cpp). The fluid particles are sorted into a
// spatial::CellGrid; a block of nodes gathers its candidates (every particle within s of the
// block) once, in storage order, and each node sums over them (eval_group below). The sum at a node thus runs over the same particles in the same
// order whichever block holds the node: tiles that share nodes get equal values bit for bit,
// so their contours meet exactly.
//
// The grid and its band. Nodes origin + (i, j, k) spacing cover the fluid's bounding box grown
// by s + spacing (the outermost nodes are farther than s from every particle: phi_f = 0 there
// and the surface is closed). Every `step`-th node (step spacing <= dr) is a coarse node, and
// the grid is cut into tiles of tile_cells^3 cells (tiles share their boundary nodes).
//   1. A tile is active when some fluid particle may be within s of it (cell counts); phi_f
//      is exactly 0 on every other tile, which holds no surface and is never sampled.
//   2. Coarse pass: phi_f at the coarse nodes of the active tiles, classified Out
//      (phi_f < level/2), In (phi_f > (1 + level)/2) or Near (in between). A coarse cell is a
//      candidate unless its 8 corners are all In or all Out.
//   3. The band: every coarse cell within one coarse cell (26 neighbours) of a candidate.
//   4. Fine pass: every node on a band cell (its closure) is evaluated exactly; every other
//      node gets 1 (In) or 0 (Out), the class shared by all corners of the non-band cells
//      around it. A grid edge joining two exact nodes crosses the level where the exact field
//      does; an edge with a filled end has both ends on the same side, so no triangle comes
//      from the fill.
// What the band assumes: the surface does not pass through a coarse cell whose corners and
// whose 26 neighbours' corners all lie farther than (1 - level)/2 or level/2 from the level,
// i.e. phi_f does not swing by that much and back within one coarse cell (<= dr): the kernel
// (h >= dr) smooths features finer than that, and a lone droplet (phi_f <= V W(0) < 0.5)
// makes no surface anyway. Tests compare the band with the full grid (GridOptions::full) on a
// block, a sphere, a thin sheet and a disordered splash.
#include "sphworks/post/free_surface.hpp"

#include "sphworks/core/error.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <string>

namespace sphworks::post {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

enum : std::uint8_t { kOut = 0, kNear = 1, kIn = 2 };

// Nodes are evaluated kGroup at a time: the loop runs over the candidates, and for each one
// over the kGroup nodes (vectorised: one SIMD lane per node, no branch). Each node still sums
// its terms one by one in candidate order, the terms of particles beyond the support being
// exactly 0 (W vanishes there, and x + 0 = x), so the value does not depend on the group, the
// block or the other candidates. Every node goes through this one code path (a short group is
// padded), so no node is ever computed by differently compiled code.
constexpr int kGroup = 8;

/// phi_f (and sum V u W) at the kGroup points p over the candidates. With `above` finite, may
/// stop once every point's sum exceeds it (the terms are >= 0: enough to classify).
template <class K, bool kVel>
inline void eval_group(const FractionCandidates& c, const K& kernel, double R2,
                       const double (&px)[kGroup], const double (&py)[kGroup],
                       const double (&pz)[kGroup], double (&phi)[kGroup],
                       double (&u)[kGroup][3],
                       double above = std::numeric_limits<double>::infinity()) {
  double s[kGroup] = {}, a[kGroup] = {}, b[kGroup] = {}, d[kGroup] = {};
  const std::size_t n = c.n;
  for (std::size_t j = 0; j < n; ++j) {
    const double xj = c.x[j], yj = c.y[j], zj = c.z[j], vj = c.v[j];
#pragma omp simd
    for (int g = 0; g < kGroup; ++g) {
      const double dx = px[g] - xj, dy = py[g] - yj, dz = pz[g] - zj;
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double w = r2 < R2 ? vj * kernel.W(std::sqrt(r2)) : 0.0;
      s[g] += w;
      if constexpr (kVel) {
        a[g] += w * c.ux[j];
        b[g] += w * c.uy[j];
        d[g] += w * c.uz[j];
      }
    }
    if (above < std::numeric_limits<double>::infinity() && (j & 15) == 15) {
      bool all = true;
      for (int g = 0; g < kGroup; ++g) all = all && s[g] > above;
      if (all) break;
    }
  }
  for (int g = 0; g < kGroup; ++g) {
    phi[g] = s[g];
    if constexpr (kVel) {
      u[g][0] = a[g];
      u[g][1] = b[g];
      u[g][2] = d[g];
    }
  }
}

// The passes of the band for one kernel type (see the top of the file).
template <class K, bool kVel>
class Band {
 public:
  Band(const FluidFraction& f, const K& kernel, const GridLayout& L, const GridOptions& o)
      : f_(f), k_(kernel), L_(L), o_(o), R2_(f.support() * f.support()),
        T_(L.tile_cells), S_(L.step) {
    for (int a = 0; a < 3; ++a) C_[a] = L.cells[a] / S_;
    out_below_ = o.level / 2;
    in_above_ = (1 + o.level) / 2;
  }

  BandStats run(const std::function<void(GridTile&)>& sink) {
    BandStats bs;
    bs.tiles = L_.num_tiles();
    if (bs.tiles == 0) return bs;
    auto t0 = Clock::now();
    find_active_tiles();
    bs.active_tiles = states_.size();
    parallel_over(states_.size(), [&](std::size_t i, FractionCandidates& c) { classify(states_[i], c); });
    parallel_over(states_.size(), [&](std::size_t i, FractionCandidates&) { dilate(states_[i]); });
    for (const State& s : states_) {
      bs.coarse_nodes += s.coarse_evaluated;
      for (auto b : s.band) bs.band_cells += b;
      bs.band_tiles += s.any_band ? 1 : 0;
    }
    bs.classify_s = seconds_since(t0);
    t0 = Clock::now();
    parallel_over(states_.size(), [&](std::size_t i, FractionCandidates& c) {
      if (states_[i].any_band) sample(states_[i], c, sink);
    });
    for (const State& s : states_) bs.exact_nodes += s.exact_evaluated;
    bs.sample_s = seconds_since(t0);
    return bs;
  }

 private:
  struct State {
    std::size_t tile = 0;
    std::array<std::int64_t, 3> c0{};  // first coarse cell (grid-wide coarse index)
    std::array<int, 3> nc{};           // coarse cells of the tile per axis
    std::vector<std::uint8_t> cls;     // (nc+1)^3 coarse node classes
    std::vector<std::uint8_t> cand;    // nc^3
    std::vector<std::uint8_t> band;    // nc^3
    bool any_band = false;
    std::size_t coarse_evaluated = 0, exact_evaluated = 0;
  };

  double world(int a, std::int64_t g) const {
    return L_.origin[a] + static_cast<double>(g) * L_.spacing;
  }
  Vec3 world(const std::array<std::int64_t, 3>& g) const {
    return {world(0, g[0]), world(1, g[1]), world(2, g[2])};
  }

  // Runs body(i, candidates) for i in [0, n) on the OpenMP threads (dynamic: tiles differ in
  // cost; the values do not depend on the schedule). The first exception is rethrown.
  template <class Body>
  void parallel_over(std::size_t n, Body&& body) {
    if (n == 0) return;
    std::exception_ptr error;
#pragma omp parallel
    {
      FractionCandidates cand;
#pragma omp for schedule(dynamic, 1)
      for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
        try {
          body(static_cast<std::size_t>(i), cand);
        } catch (...) {
#pragma omp critical(sphworks_free_surface_error)
          if (!error) error = std::current_exception();
        }
      }
    }
    if (error) std::rethrow_exception(error);
  }

  void find_active_tiles() {
    const std::size_t n = L_.num_tiles();
    std::vector<std::uint8_t> active(n, 0);
    parallel_over(n, [&](std::size_t t, FractionCandidates&) {
      const auto tc = tile_coords(t);
      std::array<std::int64_t, 3> a{}, b{};
      for (int d = 0; d < 3; ++d) {
        a[d] = tc[d] * T_;
        b[d] = std::min(a[d] + T_, L_.cells[d]);
      }
      active[t] = f_.any_near(world(a), world(b)) ? 1 : 0;
    });
    slot_.assign(n, -1);
    for (std::size_t t = 0; t < n; ++t) {
      if (!active[t]) continue;
      slot_[t] = static_cast<int>(states_.size());
      State s;
      s.tile = t;
      const auto tc = tile_coords(t);
      for (int d = 0; d < 3; ++d) {
        s.c0[d] = tc[d] * (T_ / S_);
        s.nc[d] = static_cast<int>(std::min(s.c0[d] + T_ / S_, C_[d]) - s.c0[d]);
      }
      states_.push_back(std::move(s));
    }
  }

  std::array<std::int64_t, 3> tile_coords(std::size_t t) const {
    const auto n0 = static_cast<std::size_t>(L_.tiles[0]), n1 = static_cast<std::size_t>(L_.tiles[1]);
    return {static_cast<std::int64_t>(t % n0), static_cast<std::int64_t>((t / n0) % n1),
            static_cast<std::int64_t>(t / (n0 * n1))};
  }

  // Evaluates the nodes first + stride (i, j, l), 0 <= (i, j, l) < n, where need(i, j, l), in
  // blocks of B nodes per axis (one candidate gathering per block); out(i, j, l, phi, u).
  // With classify_only, phi may stop short once it passes in_above_ (enough for the class).
  template <class Need, class Out>
  std::size_t eval_nodes(const std::array<std::int64_t, 3>& first, int stride,
                         const std::array<int, 3>& n, int B, FractionCandidates& cand,
                         Need&& need, Out&& out, bool classify_only = false) const {
    std::size_t evaluated = 0;
    std::vector<std::array<int, 3>> idx;
    for (int bz = 0; bz < n[2]; bz += B)
      for (int by = 0; by < n[1]; by += B)
        for (int bx = 0; bx < n[0]; bx += B) {
          const int ex = std::min(bx + B, n[0]), ey = std::min(by + B, n[1]),
                    ez = std::min(bz + B, n[2]);
          bool any = false;
          for (int l = bz; l < ez && !any; ++l)
            for (int j = by; j < ey && !any; ++j)
              for (int i = bx; i < ex && !any; ++i) any = need(i, j, l);
          if (!any) continue;
          const std::array<std::int64_t, 3> ga{first[0] + std::int64_t{stride} * bx,
                                               first[1] + std::int64_t{stride} * by,
                                               first[2] + std::int64_t{stride} * bz};
          const std::array<std::int64_t, 3> gb{first[0] + std::int64_t{stride} * (ex - 1),
                                               first[1] + std::int64_t{stride} * (ey - 1),
                                               first[2] + std::int64_t{stride} * (ez - 1)};
          f_.collect(world(ga), world(gb), cand);
          idx.clear();
          for (int l = bz; l < ez; ++l)
            for (int j = by; j < ey; ++j)
              for (int i = bx; i < ex; ++i)
                if (need(i, j, l)) idx.push_back({i, j, l});
          for (std::size_t g0 = 0; g0 < idx.size(); g0 += kGroup) {
            double px[kGroup], py[kGroup], pz[kGroup], phi[kGroup], u[kGroup][3];
            for (int g = 0; g < kGroup; ++g) {
              const auto& q = idx[std::min(g0 + g, idx.size() - 1)];  // pad with the last
              px[g] = world(0, first[0] + std::int64_t{stride} * q[0]);
              py[g] = world(1, first[1] + std::int64_t{stride} * q[1]);
              pz[g] = world(2, first[2] + std::int64_t{stride} * q[2]);
            }
            if (classify_only)  // no velocities; may stop once every sum passes in_above_
              eval_group<K, false>(cand, k_, R2_, px, py, pz, phi, u, in_above_);
            else
              eval_group<K, kVel>(cand, k_, R2_, px, py, pz, phi, u);
            for (std::size_t g = g0; g < std::min(g0 + kGroup, idx.size()); ++g) {
              out(idx[g][0], idx[g][1], idx[g][2], phi[g - g0], u[g - g0]);
              ++evaluated;
            }
          }
        }
    return evaluated;
  }

  void classify(State& s, FractionCandidates& cand) {
    const std::array<int, 3> nn{s.nc[0] + 1, s.nc[1] + 1, s.nc[2] + 1};
    const std::size_t cells = static_cast<std::size_t>(s.nc[0]) * s.nc[1] * s.nc[2];
    s.cand.assign(cells, 0);
    s.band.assign(cells, 0);
    if (o_.full) return;  // every cell is in the band (dilate)
    s.cls.assign(static_cast<std::size_t>(nn[0]) * nn[1] * nn[2], kOut);
    const std::array<std::int64_t, 3> first{s.c0[0] * S_, s.c0[1] * S_, s.c0[2] * S_};
    s.coarse_evaluated = eval_nodes(
        first, S_, nn, 2, cand, [](int, int, int) { return true; },
        [&](int i, int j, int l, double phi, const double*) {
          s.cls[i + nn[0] * (j + static_cast<std::size_t>(nn[1]) * l)] =
              phi < out_below_ ? kOut : (phi > in_above_ ? kIn : kNear);
        },
        true);
    for (int l = 0; l < s.nc[2]; ++l)
      for (int j = 0; j < s.nc[1]; ++j)
        for (int i = 0; i < s.nc[0]; ++i) {
          int ins = 0, outs = 0;
          for (int c = 0; c < 8; ++c) {
            const std::uint8_t v =
                s.cls[(i + (c & 1)) + nn[0] * ((j + ((c >> 1) & 1)) +
                                               static_cast<std::size_t>(nn[1]) * (l + (c >> 2)))];
            ins += v == kIn;
            outs += v == kOut;
          }
          s.cand[i + s.nc[0] * (j + static_cast<std::size_t>(s.nc[1]) * l)] =
              (ins == 8 || outs == 8) ? 0 : 1;
        }
  }

  // A flag (cand or band) of a grid-wide coarse cell (false outside the grid or on an inactive
  // tile).
  bool flag_at(std::int64_t cx, std::int64_t cy, std::int64_t cz,
               std::vector<std::uint8_t> State::*flags) const {
    if (cx < 0 || cy < 0 || cz < 0 || cx >= C_[0] || cy >= C_[1] || cz >= C_[2]) return false;
    const std::int64_t per = T_ / S_;
    const std::size_t t = static_cast<std::size_t>(
        cx / per + L_.tiles[0] * (cy / per + L_.tiles[1] * (cz / per)));
    const int sl = slot_[t];
    if (sl < 0) return false;
    const State& s = states_[static_cast<std::size_t>(sl)];
    return (s.*flags)[(cx - s.c0[0]) + s.nc[0] * ((cy - s.c0[1]) +
                                                 static_cast<std::size_t>(s.nc[1]) * (cz - s.c0[2]))];
  }
  bool cand_at(std::int64_t cx, std::int64_t cy, std::int64_t cz) const {
    return flag_at(cx, cy, cz, &State::cand);
  }
  bool band_at(std::int64_t cx, std::int64_t cy, std::int64_t cz) const {
    return flag_at(cx, cy, cz, &State::band);
  }

  // band = candidates dilated by one cell: every candidate cell of the tile or of the one-cell
  // shell around it (those in the neighbour tiles) marks its 27 neighbours inside the tile.
  void dilate(State& s) {
    const auto mark = [&](int i, int j, int l) {
      for (int dz = std::max(-1, -l); dz <= 1 && l + dz < s.nc[2]; ++dz)
        for (int dy = std::max(-1, -j); dy <= 1 && j + dy < s.nc[1]; ++dy)
          for (int dx = std::max(-1, -i); dx <= 1 && i + dx < s.nc[0]; ++dx)
            s.band[(i + dx) + s.nc[0] * ((j + dy) + static_cast<std::size_t>(s.nc[1]) * (l + dz))] = 1;
    };
    for (int l = -1; l <= s.nc[2]; ++l)
      for (int j = -1; j <= s.nc[1]; ++j)
        for (int i = -1; i <= s.nc[0]; ++i) {
          const bool inside = i >= 0 && j >= 0 && l >= 0 && i < s.nc[0] && j < s.nc[1] && l < s.nc[2];
          const bool c =
              o_.full ||
              (inside ? s.cand[i + s.nc[0] * (j + static_cast<std::size_t>(s.nc[1]) * l)] != 0
                      : cand_at(s.c0[0] + i, s.c0[1] + j, s.c0[2] + l));
          if (c) mark(i, j, l);
        }
    for (auto b : s.band) s.any_band = s.any_band || b;
  }

  void sample(State& s, FractionCandidates& cand, const std::function<void(GridTile&)>& sink) {
    GridTile t;
    t.index = s.tile;
    for (int d = 0; d < 3; ++d) {
      t.first[d] = s.c0[d] * S_;
      t.nodes[d] = s.nc[d] * S_ + 1;
    }
    const std::size_t n0 = static_cast<std::size_t>(t.nodes[0]), n1 = static_cast<std::size_t>(t.nodes[1]);
    const std::size_t nodes = n0 * n1 * static_cast<std::size_t>(t.nodes[2]);
    t.exact.assign(nodes, 0);
    // Nodes on band cells, this tile's and its neighbours' (a node on the tile's boundary is
    // exact when any cell around it is in the band, whichever tile holds that cell).
    for (int l = -1; l <= s.nc[2]; ++l)
      for (int j = -1; j <= s.nc[1]; ++j)
        for (int i = -1; i <= s.nc[0]; ++i) {
          if (!band_at(s.c0[0] + i, s.c0[1] + j, s.c0[2] + l)) continue;
          const int x0 = std::max(0, i * S_), x1 = std::min(t.nodes[0] - 1, (i + 1) * S_);
          const int y0 = std::max(0, j * S_), y1 = std::min(t.nodes[1] - 1, (j + 1) * S_);
          const int z0 = std::max(0, l * S_), z1 = std::min(t.nodes[2] - 1, (l + 1) * S_);
          for (int z = z0; z <= z1; ++z)
            for (int y = y0; y <= y1; ++y)
              for (int x = x0; x <= x1; ++x) t.exact[x + n0 * (y + n1 * z)] = 1;
        }
    // Off the band: the class of the coarse node at or below (a corner of a non-band cell
    // around the node, whose corners all share one class).
    t.fraction.assign(nodes, 0.0f);
    if (!o_.full) {
      const std::size_t c0 = static_cast<std::size_t>(s.nc[0]) + 1, c1 = static_cast<std::size_t>(s.nc[1]) + 1;
      for (int z = 0; z < t.nodes[2]; ++z)
        for (int y = 0; y < t.nodes[1]; ++y)
          for (int x = 0; x < t.nodes[0]; ++x) {
            const std::size_t at = x + n0 * (y + n1 * z);
            if (t.exact[at]) continue;
            const std::uint8_t c = s.cls[x / S_ + c0 * (y / S_ + c1 * (z / S_))];
            if (c == kNear) t.exact[at] = 1;  // cannot happen (see above); evaluate it then
            t.fraction[at] = c == kIn ? 1.0f : 0.0f;
          }
    }
    if (kVel) t.velocity.assign(3 * nodes, 0.0f);
    s.exact_evaluated = eval_nodes(
        t.first, 1, t.nodes, 2, cand,
        [&](int x, int y, int z) { return t.exact[x + n0 * (y + n1 * z)] != 0; },
        [&](int x, int y, int z, double phi, const double* u) {
          const std::size_t at = x + n0 * (y + n1 * z);
          t.fraction[at] = static_cast<float>(phi);
          if constexpr (kVel) {
            if (phi > 0)
              for (int d = 0; d < 3; ++d) t.velocity[3 * at + d] = static_cast<float>(u[d] / phi);
          }
        });
#pragma omp critical(sphworks_free_surface_sink)
    sink(t);
  }

  const FluidFraction& f_;
  const K& k_;
  const GridLayout& L_;
  const GridOptions& o_;
  double R2_;
  int T_, S_;
  std::array<std::int64_t, 3> C_{};
  double out_below_ = 0, in_above_ = 1;
  std::vector<int> slot_;
  std::vector<State> states_;
};

}  // namespace

FluidFraction::Sample FluidFraction::sample(const Vec3& p) const {
  Sample s;
  if (empty()) return s;
  FractionCandidates c;
  collect(p, p, c);
  // The grid's code path, one lane used: at() equals the grid's value at a node bit for bit.
  double px[kGroup], py[kGroup], pz[kGroup], phi[kGroup], u[kGroup][3];
  for (int g = 0; g < kGroup; ++g) px[g] = p.x(), py[g] = p.y(), pz[g] = p.z();
  sph::with_kernel(kernel_, h_, [&](const auto& k) {
    const double R2 = support_ * support_;
    if (with_velocity_)
      eval_group<std::decay_t<decltype(k)>, true>(c, k, R2, px, py, pz, phi, u);
    else
      eval_group<std::decay_t<decltype(k)>, false>(c, k, R2, px, py, pz, phi, u);
  });
  s.fraction = phi[0];
  if (with_velocity_ && s.fraction > 0) s.velocity = Vec3(u[0][0], u[0][1], u[0][2]) / s.fraction;
  return s;
}

double FluidFraction::at(const Vec3& p) const { return sample(p).fraction; }

BandStats sample_band(const FluidFraction& f, const GridLayout& layout, const GridOptions& o,
                      const std::function<void(GridTile&)>& sink) {
  if (f.empty() || layout.num_tiles() == 0) return {};
  return sph::with_kernel(f.kernel(), f.h(), [&](const auto& k) {
    using K = std::decay_t<decltype(k)>;
    if (f.has_velocity()) return Band<K, true>(f, k, layout, o).run(sink);
    return Band<K, false>(f, k, layout, o).run(sink);
  });
}

}  // namespace sphworks::post
