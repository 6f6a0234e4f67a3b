// The near cells of ActiveCells: the stencil block around each wet cell, with the periodic
// wrap of the pair loops (a cell near a wet one across a periodic seam is near too).
#include "sphworks/spatial/active_cells.hpp"

#include "sphworks/spatial/pair_loop.hpp"

namespace sphworks::spatial {

void ActiveCells::mark_near(const CellGrid& grid) {
  const int R = grid.reach();
  const std::size_t n0 = static_cast<std::size_t>(grid.n(0)), n1 = static_cast<std::size_t>(grid.n(1));
  for (std::size_t c : wet_list_) {
    const int i0 = static_cast<int>(c % n0), i1 = static_cast<int>((c / n0) % n1),
              i2 = static_cast<int>(c / (n0 * n1));
    for (int d2 = -R; d2 <= R; ++d2) {
      int j2;
      double s;
      if (!detail::neighbour(grid, 2, i2, d2, j2, s)) continue;
      for (int d1 = -R; d1 <= R; ++d1) {
        int j1;
        if (!detail::neighbour(grid, 1, i1, d1, j1, s)) continue;
        for (int d0 = -R; d0 <= R; ++d0) {
          int j0;
          if (detail::neighbour(grid, 0, i0, d0, j0, s)) near_[grid.linear(j0, j1, j2)] = 1;
        }
      }
    }
  }
}

}  // namespace sphworks::spatial
