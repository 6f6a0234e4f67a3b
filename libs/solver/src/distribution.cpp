// sph-solve across MPI ranks: the solver's side of the decomposition (distribution.hpp).
#include "sphworks/solver/distribution.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/core/log.hpp"
#include "sphworks/solver/scheme.hpp"
#include "sphworks/solver/settings.hpp"

#include "scheme_common.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

namespace sphworks::solver {

namespace {

// The serial run's grid box (detail::grid_box) from every rank's boundary particles.
spatial::Box reduced_box(MPI_Comm comm, const Settings& s, const SimState& st) {
  spatial::Box box = detail::grid_box(s, st);
  // grid_box grew the domain by the local boundary particles and one support; the reduction
  // of the grown boxes is the grown box of all particles (min/max are exact).
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = box.lo[k];
    hi[k] = box.hi[k];
  }
  MPI_Allreduce(MPI_IN_PLACE, lo, 3, MPI_DOUBLE, MPI_MIN, comm);
  MPI_Allreduce(MPI_IN_PLACE, hi, 3, MPI_DOUBLE, MPI_MAX, comm);
  for (int k = 0; k < 3; ++k) {
    box.lo[k] = lo[k];
    box.hi[k] = hi[k];
  }
  return box;
}

enum ErrorCode : int { kNone = 0, kGuard = 1, kInput = 2, kOther = 3 };

}  // namespace

Distribution::Distribution(MPI_Comm comm, const Settings& settings, const SimState& initial)
    : global_box_(reduced_box(comm, settings, initial)),
      halo_(comm, spatial::CellGrid(global_box_, detail::support_of(settings), 2)) {
  // Periodic axes are cut only when the others cannot take the ranks: spanned whole, their
  // images come from the pair loops' shifts and the sums stay bit-identical to one rank's.
  const spatial::CellGrid& g = halo_.global_grid();
  const std::array<int, 3> cells{g.cells(0), g.cells(1), g.cells(2)};
  for (int k = 0; k < 3; ++k) cut_allowed_[k] = !global_box_.periodic[k];
  if (!parallel::fits(cells, cut_allowed_, size())) cut_allowed_ = {true, true, true};
  if (!parallel::fits(cells, cut_allowed_, size()))  // the same grid on every rank
    throw Collective<InputError>(
        "sph-solve: " + std::to_string(size()) + " MPI ranks are too many for the grid of " +
        std::to_string(cells[0]) + " x " + std::to_string(cells[1]) + " x " +
        std::to_string(cells[2]) + " cells; use at most " +
        std::to_string(parallel::max_parts(cells, cut_allowed_, size())) + " ranks");
  // The first cut: no cell counts yet, a kind-weighted count.
  std::vector<parallel::WorkItem> items;
  items.reserve(initial.particles.size());
  std::array<int, 3> c{};
  for (std::size_t i = 0; i < initial.particles.size(); ++i) {
    Vec3 x = initial.particles.position[i];
    spatial::wrap_periodic(g, std::span<Vec3>(&x, 1));
    if (!g.global_cell(x, c)) continue;  // reported by the first exchange
    items.push_back({c, initial.particles.kind[i] == Kind::Fluid ? 8 : 1});
  }
  halo_.set_decomposition(parallel::Decomposition::bisect(
      comm, cells, cut_allowed_, size(), items));
}

void Distribution::exchange(SimState& st) {
  ParticleSet& ps = st.particles;
  // A particle outside the box: the serial sort's internal error, on every rank.
  agree([&] {
    std::array<int, 3> c{};
    const spatial::CellGrid& whole = halo_.global_grid();
    spatial::wrap_periodic(whole, ps.position);
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (!whole.global_cell(ps.position[i], c))
        throw GuardFailure("step " + std::to_string(st.step) + ": particle " +
                               std::to_string(ps.id[i]) +
                               " is outside the solver's box (internal error)",
                           st.step, ps.id[i]);
  });
  // The Verlet arrays travel when every rank has them (a restart without them, a Shepard
  // step and a change of count drop them on every rank alike).
  const bool local_prev =
      st.density_prev.size() == ps.size() && st.velocity_prev.size() == ps.size();
  const bool prev = !any(!local_prev);
  if (!prev) {
    st.density_prev.clear();
    st.velocity_prev.clear();
  }
  std::vector<std::vector<double>*> xd;
  std::vector<std::vector<Vec3>*> xv;
  if (prev) {
    xd.push_back(&st.density_prev);
    xv.push_back(&st.velocity_prev);
  }
  halo_.exchange(ps, xd, xv);
  holds_ghosts_ = true;
  if (st.step % kBalanceEvery == 0) {
    model_work(ps);
    const double imbalance = parallel::work_imbalance(comm(), local_work_);
    balance_.last_imbalance = imbalance;
    if (imbalance > kRebalanceAbove) {
      const auto d = parallel::Decomposition::bisect(
          comm(), halo_.decomposition().cells(), cut_allowed_, size(), items_);
      // The same boxes (the cell layers allow no better): nothing to move.
      if (d == halo_.decomposition()) return;
      std::vector<std::size_t> keep;
      drop_ghosts(st, {}, keep);
      halo_.set_decomposition(d);
      if (prev) {
        xd.assign({&st.density_prev});
        xv.assign({&st.velocity_prev});
      }
      halo_.exchange(ps, xd, xv);
      holds_ghosts_ = true;
      model_work(ps);
      const double after = parallel::work_imbalance(comm(), local_work_);
      ++balance_.rebalances;
      balance_.worst_after_rebalance = std::max(balance_.worst_after_rebalance, after);
      if (balance_.first_rebalance_step < 0) balance_.first_rebalance_step = st.step;
      balance_.last_imbalance = after;
      if (log_ && rank() == 0)
        log_->info("step ", st.step, ": rebalanced ", size(), " ranks, modelled work max/mean ",
                  imbalance, " -> ", after);
    }
  }
}

void Distribution::model_work(const ParticleSet& ps) {
  // Per cell c: n_f(c) N(S) + n_b(c) N_f(S), with S the (2 reach + 1)^3 cells around c and N,
  // N_f the particles and the fluid particles in S: the candidate pairs a fluid particle
  // tests, and those of a boundary particle with fluid (the loops skip boundary-boundary
  // pairs early). Integers: the same on any rank count.
  const spatial::CellGrid& g = halo_.grid();
  const auto cs = g.cell_start();
  const int n0 = g.cells(0), n1 = g.cells(1), n2 = g.cells(2);
  // Counts per cell in world-axis (x fastest) layout, then 3-D prefix sums.
  const std::size_t nc = static_cast<std::size_t>(n0) * n1 * n2;
  std::vector<std::int64_t> all(nc, 0), fl(nc, 0);
  auto widx = [&](int x, int y, int z) {
    return static_cast<std::size_t>(x) + static_cast<std::size_t>(n0) * (y + static_cast<std::size_t>(n1) * z);
  };
  std::array<int, 3> gi{};  // world coordinates of grid coordinates
  for (int i2 = 0; i2 < g.n(2); ++i2)
    for (int i1 = 0; i1 < g.n(1); ++i1)
      for (int i0 = 0; i0 < g.n(0); ++i0) {
        const std::size_t lin = g.linear(i0, i1, i2);
        gi[g.axis(0)] = i0;
        gi[g.axis(1)] = i1;
        gi[g.axis(2)] = i2;
        const std::size_t w = widx(gi[0], gi[1], gi[2]);
        all[w] = cs[lin + 1] - cs[lin];
        std::int64_t f = 0;
        for (std::size_t p = cs[lin]; p < cs[lin + 1]; ++p) f += ps.kind[p] == Kind::Fluid;
        fl[w] = f;
      }
  // Summed-area tables with a zero border: P(x, y, z) = sum over [0, x) x [0, y) x [0, z).
  const int m0 = n0 + 1, m1 = n1 + 1;
  auto pidx = [&](int x, int y, int z) {
    return static_cast<std::size_t>(x) + static_cast<std::size_t>(m0) * (y + static_cast<std::size_t>(m1) * z);
  };
  std::vector<std::int64_t> pa(static_cast<std::size_t>(m0) * m1 * (n2 + 1), 0), pf(pa.size(), 0);
  for (int z = 1; z <= n2; ++z)
    for (int y = 1; y <= n1; ++y)
      for (int x = 1; x <= n0; ++x) {
        const std::size_t w = widx(x - 1, y - 1, z - 1);
        auto fill = [&](std::vector<std::int64_t>& P, std::int64_t v) {
          P[pidx(x, y, z)] = v + P[pidx(x - 1, y, z)] + P[pidx(x, y - 1, z)] + P[pidx(x, y, z - 1)] -
                             P[pidx(x - 1, y - 1, z)] - P[pidx(x - 1, y, z - 1)] -
                             P[pidx(x, y - 1, z - 1)] + P[pidx(x - 1, y - 1, z - 1)];
        };
        fill(pa, all[w]);
        fill(pf, fl[w]);
      }
  auto box_sum = [&](const std::vector<std::int64_t>& P, int x0, int x1, int y0, int y1, int z0,
                     int z1) {  // [x0, x1) x [y0, y1) x [z0, z1)
    return P[pidx(x1, y1, z1)] - P[pidx(x0, y1, z1)] - P[pidx(x1, y0, z1)] - P[pidx(x1, y1, z0)] +
           P[pidx(x0, y0, z1)] + P[pidx(x0, y1, z0)] + P[pidx(x1, y0, z0)] - P[pidx(x0, y0, z0)];
  };
  const int R = g.reach();
  const parallel::CellBox& mine = halo_.decomposition().box(rank());
  items_.clear();
  local_work_ = 0;
  for (int z = 0; z < n2; ++z)
    for (int y = 0; y < n1; ++y)
      for (int x = 0; x < n0; ++x) {
        const std::array<int, 3> c{x + g.offset(0), y + g.offset(1), z + g.offset(2)};
        if (!mine.contains(c)) continue;
        const std::size_t w = widx(x, y, z);
        if (all[w] == 0) continue;
        // The stencil, clipped to the window (periodic images: counted on the near side only,
        // a model, not a pair count).
        const int x0 = std::max(0, x - R), x1 = std::min(n0, x + R + 1);
        const int y0 = std::max(0, y - R), y1 = std::min(n1, y + R + 1);
        const int z0 = std::max(0, z - R), z1 = std::min(n2, z + R + 1);
        const std::int64_t N = box_sum(pa, x0, x1, y0, y1, z0, z1);
        const std::int64_t Nf = box_sum(pf, x0, x1, y0, y1, z0, z1);
        const std::int64_t work = fl[w] * N + (all[w] - fl[w]) * Nf;
        if (work == 0) continue;
        items_.push_back({c, work});
        local_work_ += work;
      }
}

void Distribution::drop_ghosts(SimState& st, const std::vector<std::size_t>& also_remove,
                               std::vector<std::size_t>& keep) {
  ParticleSet& ps = st.particles;
  keep.clear();
  std::size_t next = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (next < also_remove.size() && also_remove[next] == i) {
      ++next;
      continue;
    }
    if (is_ghost(i)) continue;
    keep.push_back(i);
  }
  holds_ghosts_ = false;
  if (keep.size() == ps.size()) return;
  ps.permute(keep);
  if (!st.density_prev.empty()) {
    std::vector<double> tmp;
    detail::gather(st.density_prev, keep, tmp);
  }
  if (!st.velocity_prev.empty()) {
    std::vector<Vec3> tmp;
    detail::gather(st.velocity_prev, keep, tmp);
  }
}

std::vector<std::size_t> Distribution::owned_rows(std::size_t n) const {
  std::vector<std::size_t> rows;
  rows.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (!is_ghost(i)) rows.push_back(i);
  return rows;
}

std::string Distribution::describe() const {
  const parallel::Decomposition& d = halo_.decomposition();
  std::string out = std::to_string(size()) + " boxes of cells";
  for (int r = 0; r < size(); ++r) {
    const parallel::CellBox& b = d.box(r);
    out += "; rank " + std::to_string(r) + " [" + std::to_string(b.lo[0]) + "," +
           std::to_string(b.hi[0]) + ")x[" + std::to_string(b.lo[1]) + "," +
           std::to_string(b.hi[1]) + ")x[" + std::to_string(b.lo[2]) + "," +
           std::to_string(b.hi[2]) + ")";
  }
  return out;
}

double Distribution::max(double x) const {
  MPI_Allreduce(MPI_IN_PLACE, &x, 1, MPI_DOUBLE, MPI_MAX, comm());
  return x;
}
double Distribution::min(double x) const {
  MPI_Allreduce(MPI_IN_PLACE, &x, 1, MPI_DOUBLE, MPI_MIN, comm());
  return x;
}
std::int64_t Distribution::sum(std::int64_t x) const {
  MPI_Allreduce(MPI_IN_PLACE, &x, 1, MPI_INT64_T, MPI_SUM, comm());
  return x;
}
void Distribution::sum(std::vector<double>& v) const {
  if (v.empty()) return;
  MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_DOUBLE, MPI_SUM, comm());
}
bool Distribution::any(bool x) const {
  int v = x ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_MAX, comm());
  return v != 0;
}

void Distribution::agree(const std::function<void()>& f) const {
  int code = kNone;
  std::string message;
  std::int64_t step = 0;
  std::uint64_t id = 0;
  try {
    f();
  } catch (const GuardFailure& g) {
    code = kGuard;
    message = g.what();
    step = g.step();
    id = g.particle_id();
  } catch (const InputError& e) {
    code = kInput;
    message = e.what();
  } catch (const std::exception& e) {
    code = kOther;
    message = e.what();
  }
  int first = code == kNone ? size() : rank();
  MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_INT, MPI_MIN, comm());
  if (first == size()) return;
  // The lowest failing rank tells everybody what happened.
  std::int64_t head[4] = {code, static_cast<std::int64_t>(message.size()), step,
                          static_cast<std::int64_t>(id)};
  MPI_Bcast(head, 4, MPI_INT64_T, first, comm());
  message.resize(static_cast<std::size_t>(head[1]));
  MPI_Bcast(message.data(), static_cast<int>(head[1]), MPI_CHAR, first, comm());
  // The same line on every rank (rank 0 prints it), saying where it happened.
  const std::string text = message + " [rank " + std::to_string(first) + " of " +
                           std::to_string(size()) + "]";
  switch (static_cast<int>(head[0])) {
    case kGuard:
      throw Collective<GuardFailure>(text, head[2], static_cast<std::uint64_t>(head[3]));
    case kInput: throw Collective<InputError>(text);
    default: throw Collective<Error>(text);
  }
}

}  // namespace sphworks::solver
