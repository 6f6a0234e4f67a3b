// Lattice fill: columns of nodes along z, classified against the solids column by column
// (Solid::classify_column), OpenMP over columns.
#include "sphworks/geometry/fill.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/core/progress.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <exception>
#include <optional>

namespace sphworks::geometry {

FillResult fill_lattice(const FillRequest& rq, Log* log) {
  const auto t0 = std::chrono::steady_clock::now();
  const Lattice& L = rq.lattice;
  if (!(L.dr > 0)) throw Error("lattice fill: the lattice spacing must be positive");
  if (rq.fluid_volumes.empty()) throw Error("lattice fill: no fluid volume given");
  for (const Solid* s : rq.fluid_volumes)
    if (!s) throw Error("lattice fill: null fluid volume");
  for (const Solid* s : rq.excluded_solids)
    if (!s) throw Error("lattice fill: null excluded solid");

  FillResult res;
  NodeRange r = nodes_in_box(L, rq.box_min, rq.box_max);
  if (rq.fill_level) {
    // Keep z < level strictly: the last node at or below, one lower if it sits on the level.
    std::int64_t k = L.last_at_or_below(2, *rq.fill_level);
    if (L.coord(2, k) >= *rq.fill_level) --k;
    r.hi[2] = std::min(r.hi[2], k);
  }
  if (r.count() == 0) return res;
  const std::int64_t ni = r.hi[0] - r.lo[0] + 1, nj = r.hi[1] - r.lo[1] + 1;
  const std::int64_t ncol = ni * nj;
  std::vector<double> z(static_cast<std::size_t>(r.hi[2] - r.lo[2] + 1));
  for (std::size_t k = 0; k < z.size(); ++k) z[k] = L.coord(2, r.lo[2] + static_cast<std::int64_t>(k));
  res.scanned = static_cast<std::uint64_t>(ncol) * z.size();

  // Each column's kept nodes are stored as runs [k0, k1) of node indices in its thread's
  // buffer (a few runs per column, little memory), then positions are written once into the
  // result at offsets from a prefix sum over the columns: the output order is the column order,
  // independent of the schedule and the thread count. Chunks of columns (static schedule)
  // balance the load across threads better than one contiguous block each.
  struct Column {
    std::uint32_t thread = 0, nruns = 0;
    std::uint64_t first_run = 0, count = 0;
  };
  using Run = std::array<std::uint32_t, 2>;
  std::vector<Column> columns(static_cast<std::size_t>(ncol));
  std::uint64_t removed_clear = 0, removed_solid = 0, fallback = 0, exact = 0;
  std::atomic<std::uint64_t> done{0};
  std::optional<Progress> progress;
  if (log) progress.emplace(*log, "lattice fill", static_cast<std::uint64_t>(ncol), "columns");
  const int threads = rq.threads > 0 ? rq.threads : omp_get_max_threads();
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(std::max(threads, 1)));
  std::vector<std::vector<Run>> runs(errors.size());

#pragma omp parallel num_threads(threads) reduction(+ : removed_clear, removed_solid, fallback, exact)
  {
    std::vector<std::uint8_t> in, other;
    const auto me = static_cast<std::size_t>(omp_get_thread_num());
    auto& my_runs = runs[me];
#pragma omp for schedule(static, 16)
    for (std::int64_t c = 0; c < ncol; ++c) {
      if (errors[me]) continue;
      try {
        const double x = L.coord(0, r.lo[0] + c / nj), y = L.coord(1, r.lo[1] + c % nj);
        auto note = [&](const ColumnOutcome& o) {
          fallback += o.fallback;
          exact += o.exact_tests;
        };
        note(rq.fluid_volumes[0]->classify_column(x, y, z, in));
        for (std::size_t v = 1; v < rq.fluid_volumes.size(); ++v) {
          note(rq.fluid_volumes[v]->classify_column(x, y, z, other));
          for (std::size_t k = 0; k < z.size(); ++k) in[k] |= other[k];
        }
        if (std::find(in.begin(), in.end(), 1) != in.end()) {
          for (const Solid* s : rq.excluded_solids) {
            note(s->classify_column(x, y, z, other));
            for (std::size_t k = 0; k < z.size(); ++k)
              if (in[k] && other[k]) {
                in[k] = 0;
                ++removed_solid;
              }
          }
          if (rq.clearance_surfaces)
            for (std::size_t k = 0; k < z.size(); ++k)
              if (in[k] && rq.clearance_surfaces->closer_than(Vec3(x, y, z[k]), rq.clearance)) {
                in[k] = 0;
                ++removed_clear;
              }
          Column& col = columns[static_cast<std::size_t>(c)];
          col.thread = static_cast<std::uint32_t>(me);
          col.first_run = my_runs.size();
          for (std::size_t k = 0; k < z.size();) {
            if (!in[k]) {
              ++k;
              continue;
            }
            std::size_t e = k;
            while (e < z.size() && in[e]) ++e;
            my_runs.push_back({static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(e)});
            col.count += e - k;
            k = e;
          }
          col.nruns = static_cast<std::uint32_t>(my_runs.size() - col.first_run);
        }
      } catch (...) {
        errors[me] = std::current_exception();
      }
      const auto n = done.fetch_add(1, std::memory_order_relaxed) + 1;
      if (me == 0 && progress && n % 256 == 0) progress->update(n);
    }
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  if (progress) {
    progress->update(static_cast<std::uint64_t>(ncol));
    progress->finish();
  }

  std::vector<std::uint64_t> offset(columns.size() + 1, 0);
  for (std::size_t c = 0; c < columns.size(); ++c) offset[c + 1] = offset[c] + columns[c].count;
  res.positions.resize(offset.back());
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::int64_t c = 0; c < ncol; ++c) {
    const Column& col = columns[static_cast<std::size_t>(c)];
    const double x = L.coord(0, r.lo[0] + c / nj), y = L.coord(1, r.lo[1] + c % nj);
    Vec3* out = res.positions.data() + offset[static_cast<std::size_t>(c)];
    for (std::uint32_t u = 0; u < col.nruns; ++u) {
      const Run& run = runs[col.thread][col.first_run + u];
      for (std::uint32_t k = run[0]; k < run[1]; ++k) *out++ = Vec3(x, y, z[k]);
    }
  }
  res.removed_by_clearance = removed_clear;
  res.removed_by_solids = removed_solid;
  res.fallback_columns = fallback;
  res.exact_node_tests = exact;
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace sphworks::geometry
