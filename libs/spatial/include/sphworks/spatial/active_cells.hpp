#pragma once
// Wet and dry cells (docs/neighbours.md "Dry cells"). In a spillway or a valley most wall and
// fictitious particles never see water, and every pass of a step acts only on pairs with a
// fluid particle: the momentum and continuity pairs, the Adami wall's sums over fluid
// neighbours, the free-surface divergence and the shifting gradient of fluid particles. The
// loops of pair_loop.hpp take an ActiveCells to leave out what cannot contribute:
//   wet(i)   (a particle) the particle of interest itself;
//   wet(c)   cell c holds a particle of interest (a fluid particle, inflow buffers included);
//   near(c)  cell c lies within the stencil (reach cells on each side, periodic images
//            included) of a wet cell: a wall particle there may have a fluid neighbour.
// A pass given an ActiveCells makes the same functor calls with an effect, in the same order,
// as without it (only calls that the functor would return from at once are left out): the
// results are bit-identical, and the work follows the water instead of the walls.
#include "sphworks/spatial/cell_grid.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sphworks::spatial {

/// What a gather (for_each_neighbour) given an ActiveCells visits.
enum class Gather {
  OfWet,    ///< the wet particles a, with all their neighbours (a pass over the fluid)
  FromWet,  ///< the particles a of near cells, with their neighbours in wet cells only (walls
            ///< that sum over fluid neighbours)
};

class ActiveCells {
 public:
  /// Marks the cells of `grid` (built and permuted: cell c holds the storage range
  /// [cell_start[c], cell_start[c+1])) that hold a particle i with is_wet(i), then the cells
  /// within the stencil of a wet cell. Buffers are reused between calls.
  template <class IsWet>
  void build(const CellGrid& grid, IsWet&& is_wet) {
    const auto cs = grid.cell_start();
    const std::size_t nc = grid.num_cells(), np = grid.num_sorted();
    particle_.resize(np);
    wet_.resize(nc);
    near_.assign(nc, 0);
    wet_list_.clear();
    for (std::size_t c = 0; c < nc; ++c) {
      std::uint8_t any = 0;
      for (std::size_t i = cs[c]; i < cs[c + 1]; ++i) any |= particle_[i] = is_wet(i) ? 1 : 0;
      wet_[c] = any;
      if (any) wet_list_.push_back(c);
    }
    mark_near(grid);
  }

  bool wet(std::size_t c) const { return wet_[c] != 0; }
  bool wet_particle(std::size_t i) const { return particle_[i] != 0; }
  bool near(std::size_t c) const { return near_[c] != 0; }
  const std::uint8_t* wet_mask() const { return wet_.data(); }
  std::size_t wet_cells() const { return wet_list_.size(); }
  /// Cells the grid had when this was built (a loop checks it against its grid).
  std::size_t num_cells() const { return wet_.size(); }

 private:
  void mark_near(const CellGrid& grid);

  std::vector<std::uint8_t> particle_, wet_, near_;
  std::vector<std::size_t> wet_list_;
};

}  // namespace sphworks::spatial
