#pragma once
// One rank's particles under a spatial decomposition (docs/parallel.md "Halo"): the rank owns
// the particles whose cell lies in its box, and holds copies (ghosts) of the other ranks'
// particles within one kernel support of it, so that every pair loop over its window of the
// global cell grid gives its owned particles complete sums. Because the window keeps the
// global grid's cells, canonical order and slab phases (spatial::CellGrid::window), those sums
// are bit-identical to the ones of a 1-rank run.
//
// Each step: exchange() drops nothing itself; the caller passes the owned particles only (it
// drops last step's ghosts), exchange() migrates the particles that changed owner, brings in
// the ghosts, and sorts everything into the window's canonical order. Between the stages of a
// step, refresh() copies the owners' current values of one per-particle array into the ghosts.
//
// Periodic axes: a window that spans one whole is periodic there like the global grid (images
// found through the pair loops' shifts, bit-identical sums). Where the decomposition cuts a
// periodic axis, the window runs on past the grid's ends and the images are ghosts at shifted
// positions (from other ranks or this one): the sums then agree with one rank's to round-off.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/parallel/decomposition.hpp"
#include "sphworks/spatial/cell_grid.hpp"

#include <mpi.h>

#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

namespace sphworks::parallel {

/// What the halo moved, for logs and docs/scaling.md.
struct HaloStats {
  std::uint64_t migrated = 0;          ///< particles this rank sent to new owners, whole run
  std::uint64_t ghosts = 0;            ///< ghosts held after the last exchange
  std::uint64_t fluid_ghosts = 0;      ///< of which fluid
  std::uint64_t max_fluid_ghosts = 0;  ///< the most fluid ghosts after an exchange, whole run
  std::uint64_t exchanges = 0;         ///< exchange() calls
  std::uint64_t refreshes = 0;         ///< refresh() calls
  std::uint64_t bytes_sent = 0;        ///< by this rank, whole run (migration, ghosts, refresh)
  double seconds = 0;                  ///< in exchange() and refresh(), whole run
  double mpi_seconds = 0;              ///< of which in MPI calls (messages and their waits)
};

class Halo {
 public:
  /// `global`: the whole grid of the run (its box and cells; it need not be built).
  Halo(MPI_Comm comm, const spatial::CellGrid& global);

  MPI_Comm comm() const { return comm_; }
  int rank() const { return rank_; }
  int size() const { return size_; }

  /// Sets the boxes (one per rank) and this rank's window: its box grown by the grid's reach
  /// on every side, clipped to the grid (whole on periodic axes).
  void set_decomposition(const Decomposition& d);
  const Decomposition& decomposition() const { return decomposition_; }

  /// The rank of the particle position x: the owner of its cell (clamped into the grid).
  int owner_of(const Vec3& x) const;

  /// `ps` holds this rank's owned particles (any order), each inside the global box (wrapped
  /// on periodic axes here). Collective. Migrates the particles whose cell another rank owns,
  /// appends the ghosts, and sorts all into the window's canonical order. `extra_d`/`extra_v`:
  /// per-particle arrays (one entry per particle of ps) that follow their particles; ghosts
  /// get zeros there. Every rank passes the same arrays. Throws sphworks::Error when a particle lies outside
  /// the global box (the schemes remove those first).
  void exchange(ParticleSet& ps, std::span<std::vector<double>* const> extra_d = {},
                std::span<std::vector<Vec3>* const> extra_v = {});

  /// The whole grid of the run.
  const spatial::CellGrid& global_grid() const { return global_; }
  /// The window grid, built on the storage after exchange().
  spatial::CellGrid& grid() { return window_; }
  const spatial::CellGrid& grid() const { return window_; }
  /// Per particle of the storage after exchange(): 1 for a ghost.
  const std::vector<std::uint8_t>& ghost() const { return ghost_; }
  std::size_t owned() const { return owned_; }

  /// Collective: the ghosts' entries of `values` (one per particle of the storage) get their
  /// owners' current values. T: a plain value (a scalar, or an Eigen fixed-size vector or
  /// matrix, which is an array of scalars and copied as bytes like the particle fields).
  template <class T>
  void refresh(std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T> ||
                  (std::is_standard_layout_v<T> && std::is_trivially_destructible_v<T>));
    refresh_bytes(reinterpret_cast<unsigned char*>(values.data()), sizeof(T), values.size());
  }

  const HaloStats& stats() const { return stats_; }

 private:
  void refresh_bytes(unsigned char* data, std::size_t elem, std::size_t count);

  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  spatial::CellGrid global_;
  spatial::CellGrid window_;
  Decomposition decomposition_;
  std::array<int, 3> win_lo_{}, win_hi_{};
  struct Target {                                    // a rank whose window meets this box
    int rank = 0;
    std::array<int, 3> lo{}, hi{};                   // its window (unwrapped cell coordinates)
    std::vector<std::array<int, 3>> shifts;          // periods under which it meets this box
  };
  std::vector<Target> targets_;                      // this rank too, for its own images
  std::vector<int> neighbours_;                      // the other ranks among the targets
  std::vector<std::vector<std::size_t>> send_;       // per target: owned indices sent as ghosts
  std::vector<std::vector<Vec3>> send_shift_;        // per target: their position shifts
  std::vector<std::vector<std::size_t>> recv_;       // per target: the ghosts' indices here
                                                     // (npos: left out past the window)
  std::vector<std::uint8_t> ghost_;
  std::size_t owned_ = 0;
  HaloStats stats_;
  std::vector<unsigned char> sbuf_, rbuf_;
};

}  // namespace sphworks::parallel
