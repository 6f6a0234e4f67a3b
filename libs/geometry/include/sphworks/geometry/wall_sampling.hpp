#pragma once
// Wall particles and fictitious layers on solid surfaces (design §5 "Walls", §5b; docs/walls.md).
//
// For each body of a surface set (triangles wound so the right-hand normal points INTO THE
// FLUID) this makes one layer of wall particles ON the surface and N fictitious layers behind it:
//   - planar patches (connected, coplanar triangles) are sampled on a 2-D lattice in their plane;
//     axis-aligned patches use the fluid lattice's in-plane node coordinates origin + (i+1/2) dr,
//     so wall particles sit under the fluid columns; other patches use a lattice anchored at their
//     bounding rectangle (oriented along the longest border edge), spacing stretched so a whole
//     number of cells fits. Each node owns the part of the patch in its lattice cell;
//   - curved regions (triangles in patches too small for a lattice: spheres, DEMs) get a seeded,
//     deterministic Poisson-disk sampling (radius curved_radius_dr * dr), area = region area /
//     count;
//   - fictitious layer k (1..N) at r_w - k D n_w exactly (D = layer spacing), trimmed where it is
//     nearer to another part of the same surface than its depth (overlaps behind convex edges and
//     inside thin bodies), then particles closer than merge_distance_dr * dr to an earlier one
//     are removed (its volume goes to the one kept);
//   - fill particles (flag::kFill) in the wedges that face offsets leave behind edges and
//     corners: the patch lattices extended past their borders, at depths 0..N D, kept behind the
//     surface within N D + D/2 of it and at least fill_distance_dr * dr from every particle of
//     the body; then the trimmed face offsets themselves, on the same condition (they close the
//     gaps that trimming leaves along the mid-surface behind convex edges). A fill particle's parent is the nearest wall particle of its body.
// Volumes: wall layer area * D * f0, layer 1 area * D * f1, deeper layers area * D; see
// WallVolumeRule. Fluid particles are neither made nor touched here.
#include "sphworks/core/log.hpp"
#include "sphworks/core/particle_set.hpp"
#include "sphworks/io/surface_file.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace sphworks::geometry {

/// How the wall layer and the first fictitious layer share the volume behind the surface.
/// The fluid lattice (midpoint nodes at (j+1/2) dr) and the layers (nodes at k D, k = 0..N)
/// meet at the surface; with plain trapezoid weights (HalfSlab: wall D/2, layers D) the two
/// end errors of the Euler-Maclaurin formula add up to (dr^2/24 + D^2/12) F'(0), which is the
/// +2..3 % excess of kernel sums next to a flat wall. EndCorrected removes it to first order
/// with a two-point end correction: f0 = 1/2 - c, f1 = 1 + c, c = (dr/D)^2/24 + 1/12
/// (3/8 and 9/8 for D = dr). Slab gives the wall a full slab (f0 = 1), the naive choice.
enum class WallVolumeRule { EndCorrected, HalfSlab, Slab };

/// Where a body's boundary particles sit. Surface: the wall layer ON the surface and layers
/// offset along the normals (above; made for the dynamic boundary). Lattice: the fluid
/// lattice continued into the solid (the dummy particles of Adami et al. 2012): every node
/// origin + (i + 1/2) dr behind the surface within (N + 1) dr of it, and those in front of it
/// within the fluid's clearance (WallOptions::fluid_clearance_dr: stage 1 leaves them out of the
/// fluid), unit volumes dr^3; nodes less than dr deep are wall particles
/// (flag::kBehindSurface), the others fictitious with
/// parent the wall node k dr along their normal (flag::kFill with the nearest wall particle
/// where there is none: behind edges and corners). There `Sum V_b grad W_ab` vanishes for
/// fluid next to the wall, so a hydrostatic field is in equilibrium (docs/walls.md).
enum class WallLayout { Surface, Lattice };

struct WallBodySpec {
  std::string name;
  int body_index = 0;                         ///< index into SurfaceSet::bodies
  io::FluidSide side = io::FluidSide::Outside;  ///< checked against the body's winding
  int layers = 3;                             ///< fictitious layers N (0 allowed)
  double layer_spacing = 0;                   ///< D in m; 0 -> dr
  WallLayout layout = WallLayout::Surface;    ///< Lattice needs D = dr
};

struct WallOptions {
  double dr = 0;
  Vec3 lattice_origin = Vec3::Zero();  ///< fluid lattice origin (design §5b)
  std::vector<int> periodic_axes;      ///< 0, 1, 2; each needs domain_min/max on that axis
  Vec3 domain_min = Vec3::Zero(), domain_max = Vec3::Zero();
  double merge_distance_dr = 0.5;
  double fill_distance_dr = 0.75;   ///< a fill candidate needs this clearance from the body's particles
  double curved_radius_dr = 0.85;  ///< Poisson-disk radius on curved regions
  /// The fluid's clearance from solid surfaces in dr (the case's lattice.clearance): a
  /// lattice-layout body also takes the lattice nodes in front of its surface that close,
  /// which stage 1 leaves out of the fluid, so that fluid and boundary fill the lattice.
  double fluid_clearance_dr = 0.25;
  WallVolumeRule volume_rule = WallVolumeRule::EndCorrected;
  std::uint64_t seed = 20100101;   ///< Poisson-disk sampling seed (results depend on nothing else)
};

struct WallBodyReport {
  std::string name;
  int body_index = 0;
  std::size_t planar_patches = 0, curved_regions = 0, periodic_patches_skipped = 0;
  std::size_t wall = 0, fictitious = 0, fill = 0;  ///< kept; `fictitious` includes fill
  std::size_t trimmed = 0;  ///< face-offset particles nearer another part of the surface
  std::size_t merged = 0;   ///< removed as closer than merge distance to an earlier particle
  std::vector<std::string> warnings;
};

struct WallReport {
  std::vector<WallBodyReport> bodies;
  /// Per wall particle (index = id): in-plane distance to the border of its planar patch (m);
  /// +infinity for particles of curved regions. "Edge particles" are those within ~dr.
  std::vector<double> wall_border_distance;
  /// Per wall particle (index = id): the surface area it was sampled for (m^2), before any
  /// merged volume was added to it; 0 for particles of a lattice-layout body.
  std::vector<double> wall_area;
  std::size_t merged_total = 0;
};

/// Volume fractions (f0 for the wall layer, f1 for layer 1) of a rule; deeper layers have 1.
struct LayerFractions {
  double wall, first;
};
LayerFractions layer_fractions(WallVolumeRule rule, double dr, double layer_spacing, int layers);

/// Makes the wall and fictitious particles of the listed bodies. Output: wall particles first
/// (ids 0..), then fictitious ones; kind, normal (unit, into the fluid; fictitious copy their
/// parent's), body, parent (fictitious -> wall id, others -1), flags (kFill), volume; velocity
/// zero, density, pressure and mass zero (the solver initialises them). Positions on periodic
/// axes are wrapped into [domain_min, domain_max). Throws InputError for an invalid spec.
ParticleSet generate_walls(const io::SurfaceSet& surfaces, const std::vector<WallBodySpec>& specs,
                           const WallOptions& options, WallReport& report, Log* log = nullptr);

/// Compensation of the fluid set's gap next to surfaces off the fluid lattice (docs/walls.md,
/// "Off-lattice surfaces"). The layer volumes above assume the fluid's first node half a cell
/// from the surface (its midpoint rule then starts at the surface). Where the first fluid node
/// is at g instead, the fluid covers [g - dr/2, inf): a slab delta = g - dr/2 thick is missing
/// (delta > 0) or doubled (delta < 0). compensate_fluid_gap estimates g per wall particle (the
/// smallest normal distance of a fluid particle within lateral_radius_dr * dr of its normal line
/// and between 0 and max_gap_dr * dr along it) and adds the slab to the wall particle:
/// f0 -> f0 + delta/D, plus (second_order) delta^2/(2 D^2) moved from its layer-1 child to it
/// (the slab's linear term). g = dr/2 (to 1e-6 dr) leaves the volumes bit-identical.
struct GapOptions {
  bool enabled = true;
  double lateral_radius_dr = 0.75;
  double max_gap_dr = 2.0;      ///< no fluid nearer along the normal: the particle is left alone
  double max_fraction = 2.0;    ///< new wall fraction clamped to [0, max_fraction]
  bool second_order = true;
  /// The cross term of right-angle edges between two compensated faces (the rectangle
  /// delta_1 x delta_2 the faces' slabs leave out at a convex edge, or count twice at a
  /// concave one) added to the two edge rows.
  bool edges = true;
};

struct GapReport {
  std::size_t walls = 0;          ///< wall particles examined
  std::size_t no_fluid = 0;       ///< no fluid near their normal line: unchanged
  std::size_t on_lattice = 0;     ///< g = dr/2: unchanged
  std::size_t compensated = 0;    ///< volume changed
  std::size_t clamped = 0;        ///< of those, fraction clamped
  double gap_min_dr = 0, gap_max_dr = 0;  ///< g / dr over the particles with fluid nearby
  double volume_added = 0;        ///< m^3, net over wall + layer-1 particles
  std::size_t edge_rows = 0;      ///< wall particles given an edge cross term
};

/// Adjusts the volumes of the Wall particles (and of their layer-1 children) of `walls`, the
/// output of generate_walls with the same specs and options, against the fluid particles of
/// `fluid` (same local origin; minimum image on options.periodic_axes). Reads the fluid only.
/// `wall_area`: generate_walls' WallReport::wall_area (per wall id, before ids are shifted);
/// without it each particle's area is estimated from its own and its children's volumes.
GapReport compensate_fluid_gap(ParticleSet& walls, const ParticleSet& fluid,
                               const std::vector<WallBodySpec>& specs, const WallOptions& options,
                               const GapOptions& gap = {},
                               const std::vector<double>& wall_area = {});

}  // namespace sphworks::geometry
