#pragma once
// Filling fluid volumes with lattice nodes (design §5b): the nodes of a cell-centred lattice
// inside the union of the fluid volumes, outside every excluded solid, below an optional fill
// level, and at least `clearance` away from the clearance surfaces.
#include "sphworks/core/log.hpp"
#include "sphworks/core/particle_set.hpp"
#include "sphworks/geometry/lattice.hpp"
#include "sphworks/geometry/solid.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace sphworks::geometry {

struct FillRequest {
  Lattice lattice;
  std::vector<const Solid*> fluid_volumes;    ///< their union is filled
  std::vector<const Solid*> excluded_solids;  ///< closed obstacles; nodes inside them removed
  const SurfaceDistance* clearance_surfaces = nullptr;
  /// Metres. A node at a distance <= clearance from a clearance surface is removed (so a node
  /// on a surface is removed even at clearance 0, as it is outside anyway).
  double clearance = 0;
  std::optional<double> fill_level;  ///< keep nodes with z < level
  Vec3 box_min = Vec3::Zero(), box_max = Vec3::Zero();  ///< lattice bounds to scan (inclusive)
  int threads = 0;                   ///< OpenMP threads; 0: the OpenMP default
};

struct FillResult {
  /// Kept nodes in canonical order: sorted by lattice index (i, j, k) lexicographically, i.e.
  /// x-major, z fastest; positions are exactly Lattice::coord of each index.
  std::vector<Vec3> positions;
  std::uint64_t scanned = 0;  ///< nodes examined (columns x nodes per column)
  std::uint64_t removed_by_clearance = 0, removed_by_solids = 0;
  /// Columns classified node by node (a degenerate crossing) and nodes tested exactly, summed
  /// over all solids: how often the exact fallback of Solid::classify_column ran.
  std::uint64_t fallback_columns = 0, exact_node_tests = 0;
  double seconds = 0;
};

/// Fills the lattice; OpenMP over columns with a static schedule, the output order independent
/// of the thread count. With a log, a progress line appears on long fills.
FillResult fill_lattice(const FillRequest& request, Log* log = nullptr);

}  // namespace sphworks::geometry
