#pragma once
// The ISPH pressure Poisson equation (design §5, eq. 23; docs/isph.md), assembled as a sparse
// matrix with one row per fluid and wall particle (storage order), for a solver library.
//
// Eq. 23, Sum_b m_b (p_a - p_b) F_ab = -(rho/(2 dt)) Sum_b m_b u*_ab . grad_a W_ab with
// F_ab = (r_ab . grad_a W_ab)/(r_ab^2 + eta^2) < 0, is written here multiplied by -2/rho0 (the
// ISPH density is rho0, V_b = m_b/rho0), which makes it -lap p = -(rho0/dt) div u* with a
// positive diagonal:
//
//   Sum_b c_ab (p_a - p_b) = (rho0/dt) Sum_b V_b u*_ab . grad_a W_ab,   c_ab = -2 V_b F_ab > 0,
//
// summed over every neighbour b (fluid, wall, fictitious). Unknowns and conditions:
//   - a free-surface fluid particle (flag) and a dry wall particle (no fluid neighbour) are
//     Dirichlet, p = 0 (or a given value, below): an identity row scaled by its own diagonal
//     sum, and their columns moved to the right-hand side in the other rows;
//   - wall rows: eq. 23 (Lee et al.) by default, or the extrapolation of PpeParams;
//   - a fictitious particle has no row: p_f = p_w + rho0 g.(r_f - r_w) from its parent wall
//     particle w, so its term goes to w's column and rho0 g.(r_f - r_w) to the right-hand side.
//     Together with u* = u_wall + dt g for every boundary particle (the caller's u*), still water
//     gives a zero source and the hydrostatic solution: gravity is counted once (design §5).
//
// Linear consistency (optional, docs/isph.md "Linear consistency"). The operator is exact for a
// linear pressure only where the stencil is symmetric: its first moment m_a = Sum_b c_ab r_ab
// is not zero next to a wall (the wall layer sits dr/2 from the fluid lattice, the fictitious
// layers dr apart) nor under the free surface, and still water there reads a few per cent off
// hydrostatic. Given an estimate G of the gradient (the solver passes rho0 g), the row's
// right-hand side gets + m_a . G (Taylor: Sum c (p_a - p_b) = m_a . grad p - lap p). And a
// Dirichlet particle may carry a value instead of 0: the solver puts p = 0 on the free surface
// itself, half a spacing beyond the surface particle (each particle stands for a cube dr^3
// around it), i.e. p_s = -(dr/2) G . n_s.
//
// Air closure (optional, PpeConsistency::air). A Dirichlet surface particle cannot carry
// pressure, so a sheet thinner than the support, all surface particles, has nothing to resist
// its convergence (docs/isph.md "Free surface"). Instead such a particle may be an unknown whose
// row is completed by the empty part of its support, taken as one "air" neighbour: coefficient
// c_air = C0 - Sum_b c_ab (C0: the sum over a full lattice, lattice_diagonal()), at the
// centroid d = m_a / c_air of the missing part (a full stencil's first moment is zero). The
// surface, p = 0, lies half a spacing from the particle towards it (each particle stands for a
// cube dr^3), and the pressure is taken linear along d through it:
// p_air = p_a (1 - |d| / (dr/2)), so c_air (p_a - p_air) = c_air (2 |d| / dr) p_a, a term of
// the diagonal. The completed stencil is Brookshaw's on a full lattice, so still water stays
// exact, and the row takes no consistency term. A lone particle gets p = (its source) / (2 C0
// |d| / dr).
//
// Assembly by gather (spatial::for_each_neighbour): bit-identical for any thread count. Columns
// within a row are ascending (a fictitious neighbour merged into its parent's entry).
#include "sphworks/core/error.hpp"
#include "sphworks/core/particle_set.hpp"
#include "sphworks/spatial/active_cells.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/spatial/pair_loop.hpp"
#include "sphworks/sph/csr_matrix.hpp"
#include "sphworks/sph/wcsph_terms.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace sphworks::sph {

struct PpeParams {
  double rho0 = 1000;
  double dt = 0;           ///< s, the step the projection is for
  Vec3 gravity{0, 0, -9.81};
  /// Wall rows extrapolate the fluid's pressure with the hydrostatic term (Adami et al. 2012
  /// for fixed walls) instead of eq. 23: exact for still water up to the contact line, where
  /// eq. 23's wall rows above the water see air on one side (docs/isph.md "Walls").
  bool extrapolated_walls = false;
};

/// What a particle is in the system.
enum class PpeRole : std::uint8_t { Unknown = 0, Dirichlet = 1, Derived = 2 };

/// What a fictitious particle's parent wall particle brings into the system (ppe_links):
/// p_f = p_w + rho0 lift, with p_w the parent's row `row` (global), an unknown or a known value.
/// row = -1: an orphan, p_f = 0. Plain data: it travels to other ranks as bytes.
struct PpeLink {
  std::int64_t row = -1;  ///< the parent's row, global; -1: no parent
  double value = 0;       ///< the parent's known pressure when it is not an unknown, Pa
  double lift = 0;        ///< g.(r_f - r_w), m^2/s^2 (rho0 times it is the hydrostatic step)
  std::uint8_t unknown = 0;  ///< 1: the parent's pressure is an unknown of the system
};

/// The assembled system and the map between particles and rows. Across ranks each rank holds
/// the rows of its own particles, [A.row_begin, A.row_begin + rows), numbered globally.
struct PpeSystem {
  CsrMatrix A;
  std::vector<double> b;
  std::vector<std::int64_t> row_of;      ///< per particle: its row (global), -1 for fictitious
  std::vector<std::size_t> particle_of;  ///< per row of this rank: the particle
  std::vector<PpeRole> role;             ///< per particle
  std::vector<PpeLink> link;             ///< per particle: a fictitious one's parent
  std::size_t unknowns = 0, dirichlet = 0;  ///< this rank's rows
  /// Set by ppe_rows: the wall rows see only their neighbours in wet cells (ppe_entries too).
  const spatial::ActiveCells* wall_rows_wet = nullptr;
  // Work storage, reused from step to step.
  std::vector<std::int64_t> offset_, fill_;
  std::vector<std::pair<std::int64_t, double>> entries_;
};

/// Storage index of each fictitious particle's parent wall particle (-1 when the parent is not
/// in the set, or for other kinds), from the ids. index_of_id is work storage.
inline void parent_indices(const ParticleSet& ps, std::vector<std::int64_t>& out,
                           std::vector<std::int64_t>& index_of_id) {
  const std::size_t n = ps.size();
  std::uint64_t max_id = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (ps.kind[i] == Kind::Wall) max_id = std::max(max_id, ps.id[i]);
  index_of_id.assign(n == 0 ? 0 : max_id + 1, -1);
  for (std::size_t i = 0; i < n; ++i)
    if (ps.kind[i] == Kind::Wall) index_of_id[ps.id[i]] = static_cast<std::int64_t>(i);
  out.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::Fictitious || ps.parent[i] < 0) continue;
    const auto p = static_cast<std::uint64_t>(ps.parent[i]);
    if (p < index_of_id.size()) out[i] = index_of_id[p];
  }
}

/// The optional inputs of the linear consistency (see the header comment); empty: off.
struct PpeConsistency {
  std::optional<Vec3> gradient;           ///< an estimate of grad p (the solver: rho0 g), Pa/m
  std::span<const double> dirichlet;      ///< per particle, the value of a Dirichlet particle, Pa
  /// Air closure: per particle, 1 for an unknown free-surface row closed by air; empty: off.
  /// air_c0: lattice_diagonal() of the kernel at the spacing air_dr.
  std::span<const std::uint8_t> air;
  double air_c0 = 0, air_dr = 0;
};

/// Sum_b c_ab over a full simple cubic lattice of spacing dr (V_b = dr^3) around a node: the
/// diagonal of an interior row on the lattice (the air closure's C0).
template <class K>
double lattice_diagonal(const K& kernel, double dr) {
  const double R = kernel.support(), eta2 = eta2_of(kernel.h);
  const int m = static_cast<int>(std::ceil(R / dr));
  double c0 = 0;
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j)
      for (int k = -m; k <= m; ++k) {
        const double r2 = dr * dr * (i * i + j * j + k * k);
        const double r = std::sqrt(r2);
        if (!(r2 > 0) || r >= R) continue;
        c0 += -2.0 * dr * dr * dr * r * kernel.dW(r) / (r2 + eta2);
      }
  return c0;
}

// The assembly in three phases, so that a run across ranks can share what the other ranks'
// rows need between them (solver/isph.cpp); assemble_ppe() runs them on one rank.
//   ppe_rows     the rows of the particles that are not ghosts, numbered from row_begin, and
//                their roles (a wet wall sees a fluid neighbour); ghosts keep row -1 and role
//                Derived until the caller gives them their owners' row and role;
//   ppe_links    every fictitious particle's parent link from the parent in the storage (its
//                row and role must be final); the caller then mends the links whose parent is
//                on another rank (and a ghost's from its owner);
//   ppe_entries  the matrix rows and right-hand side of this rank's rows.

namespace detail {

// The gather of the assembly's passes: every row with all its neighbours, or, given the wet
// cells (extrapolated walls, whose rows read fluid neighbours only), the fluid rows with all
// theirs and the wall rows near the water with those in wet cells: the same calls with an
// effect, in the same order, for the walls' rows that matter (spatial/active_cells.hpp).
template <class F>
void gather_rows(const spatial::CellGrid& grid, const ParticleSet& ps, double R,
                 const spatial::ActiveCells* wet, F&& f, int threads) {
  const std::span<const Vec3> x(ps.position);
  if (!wet) {
    spatial::for_each_neighbour(grid, x, R, f, threads);
    return;
  }
  spatial::for_each_neighbour(grid, x, R, f, threads, wet, spatial::Gather::OfWet);
  const Kind* kind = ps.kind.data();
  spatial::for_each_neighbour_of(
      grid, x, R, [kind](std::size_t a) { return kind[a] == Kind::Wall; }, f, threads, wet,
      spatial::Gather::FromWet);
}

}  // namespace detail

/// Phase 1. surface: per particle, 1 for a free-surface fluid particle; ghost: per particle,
/// 1 for another rank's particle (empty: none); wet_fluid: the grid's cells wet where they
/// hold a fluid particle, only with extrapolated walls (PpeParams), or null. Throws Error for
/// inconsistent sizes.
template <class K>
void ppe_rows(const K& kernel, const spatial::CellGrid& grid, const ParticleSet& ps,
              std::span<const std::uint8_t> surface, PpeSystem& sys, std::int64_t row_begin = 0,
              int threads = 0, std::span<const std::uint8_t> ghost = {},
              const spatial::ActiveCells* wet_fluid = nullptr) {
  const std::size_t n = ps.size();
  if (surface.size() != n || (!ghost.empty() && ghost.size() != n))
    throw Error("ppe_rows: surface and ghost need one entry per particle");
  const Kind* kind = ps.kind.data();
  sys.row_of.assign(n, -1);
  sys.particle_of.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (kind[i] != Kind::Fictitious && (ghost.empty() || !ghost[i])) {
      sys.row_of[i] = row_begin + static_cast<std::int64_t>(sys.particle_of.size());
      sys.particle_of.push_back(i);
    }
  // One pass counts each row's neighbours (its entry slots) and finds the wet walls.
  sys.wall_rows_wet = wet_fluid;
  sys.offset_.assign(n + 1, 0);
  std::vector<std::uint8_t> wet(n, 0);
  detail::gather_rows(
      grid, ps, kernel.support(), wet_fluid,
      [&](std::size_t a, std::size_t b, const Vec3&, double) {
        if (sys.row_of[a] < 0) return;
        ++sys.offset_[a + 1];
        if (kind[a] == Kind::Wall && kind[b] == Kind::Fluid) wet[a] = 1;
      },
      threads);
  // Roles: fluid and wet walls are unknowns unless on the free surface; dry walls Dirichlet.
  sys.role.assign(n, PpeRole::Derived);
  sys.unknowns = sys.dirichlet = 0;
  for (const std::size_t i : sys.particle_of) {
    const bool dirichlet = kind[i] == Kind::Fluid ? surface[i] != 0 : !wet[i];
    sys.role[i] = dirichlet ? PpeRole::Dirichlet : PpeRole::Unknown;
    (dirichlet ? sys.dirichlet : sys.unknowns) += 1;
  }
}

/// Phase 2. parent: parent_indices() (storage indices, -1: not in the storage); dirichlet:
/// as PpeConsistency::dirichlet (empty: 0).
inline void ppe_links(const ParticleSet& ps, const PpeParams& pp,
                      std::span<const std::int64_t> parent, std::span<const double> dirichlet,
                      PpeSystem& sys) {
  const std::size_t n = ps.size();
  if (parent.size() != n || (!dirichlet.empty() && dirichlet.size() != n))
    throw Error("ppe_links: parent and the Dirichlet values need one entry per particle");
  sys.link.assign(n, PpeLink{});
  for (std::size_t i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::Fictitious || parent[i] < 0) continue;
    const auto w = static_cast<std::size_t>(parent[i]);
    PpeLink& l = sys.link[i];
    l.row = sys.row_of[w];
    l.unknown = sys.role[w] == PpeRole::Unknown ? 1 : 0;
    l.value = dirichlet.empty() ? 0.0 : dirichlet[w];
    l.lift = pp.gravity.dot(ps.position[i] - ps.position[w]);
  }
}

/// Phase 3. u_star: per particle (boundary particles: u_wall + dt g); global_rows: the rows of
/// all ranks. The rows' columns are ascending (a fictitious neighbour merged into its parent's
/// entry). Throws Error for inconsistent sizes or dt <= 0.
template <class K>
void ppe_entries(const K& kernel, const spatial::CellGrid& grid, const ParticleSet& ps,
                 const PpeParams& pp, std::span<const Vec3> u_star, PpeSystem& sys,
                 std::int64_t global_rows, int threads = 0, const PpeConsistency& lin = {}) {
  const std::size_t n = ps.size();
  if (u_star.size() != n || sys.row_of.size() != n || sys.link.size() != n)
    throw Error("ppe_entries: u_star, the rows and the links need one entry per particle");
  if (!lin.dirichlet.empty() && lin.dirichlet.size() != n)
    throw Error("ppe_entries: the Dirichlet values need one entry per particle");
  if (!lin.air.empty() && (lin.air.size() != n || !(lin.air_c0 > 0) || !(lin.air_dr > 0)))
    throw Error("ppe_entries: the air closure needs one flag per particle, C0 > 0 and dr > 0");
  if (!(pp.dt > 0)) throw Error("ppe_entries: the time step must be positive");
  if (sys.wall_rows_wet && !pp.extrapolated_walls)
    throw Error("ppe_entries: wall rows restricted to wet cells need extrapolated walls");
  const bool with_gradient = lin.gradient.has_value();
  const auto dir_value = [&](std::size_t i) { return lin.dirichlet.empty() ? 0.0 : lin.dirichlet[i]; };
  const Kind* kind = ps.kind.data();
  const double R = kernel.support();
  const double eta2 = eta2_of(kernel.h);
  const std::size_t rows = sys.particle_of.size();
  // Slots of the rows' particles only: one per neighbour plus the diagonal.
  std::vector<std::uint8_t> own(n, 0);
  for (const std::size_t i : sys.particle_of) own[i] = 1;
  for (std::size_t i = 0; i < n; ++i) sys.offset_[i + 1] += sys.offset_[i] + own[i];
  sys.entries_.resize(static_cast<std::size_t>(sys.offset_[n]));
  sys.fill_.assign(n, 0);
  std::vector<double> diag(n, 0.0), rhs(n, 0.0);
  const bool with_air = !lin.air.empty();
  std::vector<Vec3> moment(with_gradient || with_air ? n : 0, Vec3::Zero());

  const double src = pp.rho0 / pp.dt;
  detail::gather_rows(
      grid, ps, R, sys.wall_rows_wet,
      [&](std::size_t a, std::size_t b, const Vec3& r_ab, double r2) {
        if (!own[a] || !(r2 > 0)) return;
        const double r = std::sqrt(r2);
        auto& slot = sys.entries_[static_cast<std::size_t>(sys.offset_[a] + 1 + sys.fill_[a]++)];
        slot = {-1, 0.0};
        if (pp.extrapolated_walls && kind[a] == Kind::Wall) {
          // p_w Sum_f W_wf - Sum_f W_wf p_f = Sum_f W_wf rho0 g.(r_w - r_f), fluid f only.
          if (kind[b] != Kind::Fluid) return;
          const double wk = kernel.W(r);
          diag[a] += wk;
          if (sys.role[a] == PpeRole::Dirichlet) return;
          rhs[a] += wk * pp.rho0 * pp.gravity.dot(r_ab);
          if (sys.role[b] != PpeRole::Unknown) {
            rhs[a] += wk * dir_value(b);
            return;
          }
          slot = {sys.row_of[b], -wk};
          return;
        }
        const double w = kernel.dW(r);
        const double V = ps.mass[b] / pp.rho0;
        const double c = -2.0 * V * r * w / (r2 + eta2);
        diag[a] += c;
        if (sys.role[a] == PpeRole::Dirichlet) return;
        rhs[a] += src * V * (w / r) * (u_star[a] - u_star[b]).dot(r_ab);
        if (with_gradient || with_air) moment[a] += c * r_ab;
        if (kind[b] == Kind::Fictitious) {
          const PpeLink& l = sys.link[b];
          if (l.row < 0) return;  // orphan: no pressure of its own (treated as p = 0)
          rhs[a] += c * pp.rho0 * l.lift;
          if (!l.unknown) {  // a known pressure: to the right-hand side
            rhs[a] += c * l.value;
            return;
          }
          slot = {l.row, -c};
          return;
        }
        if (sys.role[b] != PpeRole::Unknown) {  // a known pressure: to the right-hand side
          rhs[a] += c * dir_value(b);
          return;
        }
        slot = {sys.row_of[b], -c};
      },
      threads);

  // The air closure of the unknown surface rows (see the header comment); a row whose support
  // is full (c_air <= 0) stays as it is, with its consistency term.
  std::vector<std::uint8_t> closed(with_air ? n : 0, 0);
  if (with_air) {
    for (const std::size_t a : sys.particle_of) {
      if (!lin.air[a] || kind[a] != Kind::Fluid || sys.role[a] != PpeRole::Unknown) continue;
      const double c_air = lin.air_c0 - diag[a];
      if (!(c_air > 0)) continue;
      // The air no nearer than the surface and within the support.
      const double d = std::clamp(moment[a].norm() / c_air, 0.5 * lin.air_dr, R);
      diag[a] += c_air * 2.0 * d / lin.air_dr;
      closed[a] = 1;
    }
  }

  // Sort and merge each row's entries in place, then compact into CSR.
  std::vector<std::int64_t> len(n, 0);
  {
    const auto ni = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) num_threads(spatial::detail::thread_count(threads))
    for (std::ptrdiff_t ia = 0; ia < ni; ++ia) {
      const auto a = static_cast<std::size_t>(ia);
      if (!own[a]) continue;
      auto* e = sys.entries_.data() + sys.offset_[a];
      // The slots written: a coincident neighbour (r = 0) was counted but left no entry.
      const std::int64_t m = 1 + sys.fill_[a];
      e[0] = {sys.row_of[a], diag[a] > 0 ? diag[a] : 1.0};
      std::sort(e, e + m);
      std::int64_t k = 0;
      for (std::int64_t j = 0; j < m; ++j) {
        if (e[j].first < 0) continue;
        if (k > 0 && e[k - 1].first == e[j].first)
          e[k - 1].second += e[j].second;
        else
          e[k++] = e[j];
      }
      len[a] = k;
    }
  }
  CsrMatrix& A = sys.A;
  A.row_begin = rows == 0 ? 0 : sys.row_of[sys.particle_of.front()];
  A.global_rows = global_rows;
  A.row_ptr.assign(rows + 1, 0);
  for (std::size_t r = 0; r < rows; ++r) A.row_ptr[r + 1] = A.row_ptr[r] + len[sys.particle_of[r]];
  A.col.resize(static_cast<std::size_t>(A.row_ptr[rows]));
  A.value.resize(A.col.size());
  sys.b.assign(rows, 0.0);
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t a = sys.particle_of[r];
    const auto* e = sys.entries_.data() + sys.offset_[a];
    for (std::int64_t k = 0; k < len[a]; ++k) {
      A.col[static_cast<std::size_t>(A.row_ptr[r] + k)] = e[k].first;
      A.value[static_cast<std::size_t>(A.row_ptr[r] + k)] = e[k].second;
    }
    if (sys.role[a] == PpeRole::Unknown)
      sys.b[r] = with_gradient && !(with_air && closed[a]) ? rhs[a] + moment[a].dot(*lin.gradient)
                                                           : rhs[a];
    else
      sys.b[r] = A.value[static_cast<std::size_t>(A.row_ptr[r])] * dir_value(a);  // diagonal only
  }
}

/// Assembles the system on one rank for the sorted particles of `grid` (cell list on
/// ps.position): the three phases above. u_star: per particle (boundary particles:
/// u_wall + dt g); surface: per particle, 1 for a free-surface fluid particle; parent:
/// parent_indices(). Throws Error for inconsistent sizes.
template <class K>
void assemble_ppe(const K& kernel, const spatial::CellGrid& grid, const ParticleSet& ps,
                  const PpeParams& pp, std::span<const Vec3> u_star,
                  std::span<const std::uint8_t> surface, std::span<const std::int64_t> parent,
                  PpeSystem& sys, int threads = 0, const PpeConsistency& lin = {}) {
  const std::size_t n = ps.size();
  if (u_star.size() != n || surface.size() != n || parent.size() != n)
    throw Error("assemble_ppe: u_star, surface and parent need one entry per particle");
  ppe_rows(kernel, grid, ps, surface, sys, 0, threads);
  ppe_links(ps, pp, parent, lin.dirichlet, sys);
  ppe_entries(kernel, grid, ps, pp, u_star, sys,
              static_cast<std::int64_t>(sys.particle_of.size()), threads, lin);
}

/// Extrapolated walls (PpeParams::extrapolated_walls): every wet wall row of this rank again
/// from the fluid values now in x, e.g. after the fluid's negative values were clamped (the
/// solver's solver.ppe_negative_pressure = clamp). A wall row reads fluid columns only, so one
/// pass is its extrapolation exactly; the Dirichlet fluid values it holds in b stay as set.
/// x: this rank's rows; column_value(c): x at global row c, this rank's or another's.
template <class ColumnValue>
void extrapolate_wall_rows(const ParticleSet& ps, const PpeSystem& sys, std::span<double> x,
                           const ColumnValue& column_value) {
  const CsrMatrix& A = sys.A;
  const std::size_t rows = sys.particle_of.size();
  if (x.size() != rows) throw Error("extrapolate_wall_rows: x needs one entry per row");
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t a = sys.particle_of[r];
    if (ps.kind[a] != Kind::Wall || sys.role[a] != PpeRole::Unknown) continue;
    const std::int64_t self = A.row_begin + static_cast<std::int64_t>(r);
    double diag = 0, sum = sys.b[r];
    const auto end = static_cast<std::size_t>(A.row_ptr[r + 1]);
    for (auto k = static_cast<std::size_t>(A.row_ptr[r]); k < end; ++k) {
      if (A.col[k] == self)
        diag = A.value[k];
      else
        sum -= A.value[k] * column_value(A.col[k]);
    }
    if (diag > 0) x[r] = sum / diag;
  }
}

/// The pressure of every particle from the rows' values: row_value(r) for the particle of row
/// r (a Dirichlet row's solution is its value), fictitious particles from their parents' (the
/// links), orphans 0. Across ranks row_value answers for the ghosts' rows too.
template <class RowValue>
void scatter_pressure_by_row(const PpeSystem& sys, const PpeParams& pp, std::span<double> p,
                             const RowValue& row_value) {
  const std::size_t n = sys.row_of.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (sys.row_of[i] >= 0) {
      p[i] = row_value(sys.row_of[i]);
    } else {
      const PpeLink& l = sys.link[i];
      p[i] = l.row < 0 ? 0.0 : row_value(l.row) + pp.rho0 * l.lift;
    }
  }
}

/// One rank: the pressure of every particle from the solution x (one entry per row).
inline void scatter_pressure(const PpeSystem& sys, const PpeParams& pp,
                             std::span<const double> x, std::span<double> p) {
  scatter_pressure_by_row(sys, pp, p, [&](std::int64_t r) { return x[static_cast<std::size_t>(r)]; });
}

}  // namespace sphworks::sph
