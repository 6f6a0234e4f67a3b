#pragma once
// Discharge through a section (docs/post.md "discharge"): the flow rate Q = ∫_A (u·n) dA through
// a plane polygon, per snapshot, as a CSV time series.
//
// The section: a plane polygon (at least 3 vertices, absolute coordinates as in the case file);
// its normal n follows its winding by the right-hand rule (Newell's vector area), so Q > 0 is
// flow along n. The polygon is cut into square cells of side `spacing` (<= dr/2, default dr/4)
// in its plane; each cell contributes the exact area a_i of its intersection with the polygon
// (clipped, so sum a_i = A exactly, whatever the shape), sampled at that piece's centroid x_i:
//
//   Q = sum_i a_i [phi(x_i) >= 0.5] (u(x_i)·n)
//
//   phi(x)  = sum_f V_f W(|x - x_f|)            the fluid fraction (fluid particles f only)
//   u(x)    = sum_f V_f u_f W / phi(x)          the Shepard-normalised velocity
//
// with V_f = m_f / rho_f and W the interpolation kernel: solver::fluid_sample, the probes' own
// implementation. Why Shepard-normalised velocity with the fluid fraction as a wet/dry mask, and
// not the unnormalised flux density sum_f V_f (u_f·n) W: the unnormalised density falls off
// over a kernel radius next to every boundary of the water, and the part of that fall-off that
// lies beyond a wall bounding the section (the section usually spans a channel wall to wall) is
// lost, several % of Q at usual resolutions. The normalised velocity is the local velocity up to
// the boundary, and phi = 0.5 is the free surface as the solver's height probes define it
// (design §5b), so the wet area is the area below the probes' free surface and a section drawn
// to the walls counts the water up to the walls.
#include "sphworks/core/log.hpp"
#include "sphworks/core/particle_set.hpp"
#include "sphworks/core/plane_polygon.hpp"
#include "sphworks/post/pressure_map.hpp"
#include "sphworks/post/run_folder.hpp"
#include "sphworks/io/point_list.hpp"

#include <cstdint>
#include <filesystem>
#include <unordered_map>
#include <string>
#include <vector>

namespace sphworks::io {
class CaseConfig;
}

namespace sphworks::post {

/// A named section, vertices in absolute coordinates (m).
struct Section {
  std::string name;
  std::vector<Vec3> polygon;
};

using io::parse_points;  // "x,y,z; x,y,z; ..." (io/point_list.hpp)

/// Every [post.section.NAME] of the case, in file order.
std::vector<Section> sections_from_case(const io::CaseConfig& cfg);

/// The section's cells: unit normal, exact area, and per cell piece its area and centroid.
struct SectionGrid {
  Vec3 normal = Vec3::Zero();
  double area = 0;     ///< m^2
  double spacing = 0;  ///< cell side, m
  std::vector<Vec3> points;
  std::vector<double> areas;
};
/// InputError (naming `where`) for fewer than 3 vertices, a zero area, or a polygon that is not
/// plane (a vertex off the mean plane by more than 1e-6 of its size).
SectionGrid section_grid(const std::vector<Vec3>& polygon, double spacing,
                         const std::string& where);

/// Q through the grid (points in the particles' frame), with the wet area and the mean normal
/// velocity Q / wet area (0 when dry). Fluid particles need mass and density > 0.
struct Flux {
  double q = 0;         ///< m^3/s
  double wet_area = 0;  ///< m^2
  /// The unnormalised alternative sum_i a_i sum_f V_f (u_f·n) W (no mask): a cross-check,
  /// written as its own CSV column.
  double q_fraction = 0;
  double mean_velocity() const { return wet_area > 0 ? q / wet_area : 0.0; }
};
Flux section_flux(const SectionGrid& grid, const ParticleSet& particles, sph::KernelName kernel,
                  double h);

/// The fluid volume that crossed a plane polygon between two states of the particles: each
/// fluid particle of `now` whose position in `before` (by id) lies on the other side of the
/// plane, and whose straight path cuts the plane inside the polygon, counts its volume m / rho,
/// + when it went along the normal, - against it. Particles born or deleted in between do not
/// count. This is the particles' own flux, exact at any depth; the field integral of
/// section_flux needs water deeper than the kernel support (docs/post.md "discharge").
double crossed_volume(const PlanePolygon& section,
                      const std::unordered_map<std::uint64_t, Vec3>& before,
                      const ParticleSet& now);

struct DischargeOptions {
  SnapshotSelection selection;
  std::filesystem::path out_dir;   ///< default RUN/post
  Interpolation interpolation;
  std::vector<Section> sections;
  double spacing_dr = 0.25;        ///< cell side / dr, in (0, 0.5]
};

struct DischargeReport {
  std::vector<std::filesystem::path> files;  ///< one CSV per section
  std::size_t snapshots = 0;
  std::vector<double> last_q;                ///< per section, m^3/s
};

/// The command: one OUT/discharge_<NAME>.csv per section, columns
/// `step,time [s],Q [m^3/s],wet area [m^2],mean velocity [m/s],Q fluid fraction [m^3/s],
/// Q particles [m^3/s]`, one row per snapshot; the last is crossed_volume since the previous
/// selected snapshot over the time between them (nan in the first row).
DischargeReport discharge(const std::filesystem::path& run_dir, const DischargeOptions& options,
                          Log& log);

}  // namespace sphworks::post
