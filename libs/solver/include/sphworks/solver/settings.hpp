#pragma once
// Everything sph-solve needs to know about a run, resolved once from the case file and its
// preset (docs/wcsph.md "Presets"; the keys are in the parameter table, docs/case-file.md).
#include "sphworks/core/particle_set.hpp"
#include "sphworks/core/plane_polygon.hpp"
#include "sphworks/solver/probes.hpp"
#include "sphworks/sph/kernels.hpp"

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace sphworks::io {
class CaseConfig;
}

namespace sphworks::solver {

enum class Diffusion { None, Molteni, Fourtakas };
enum class Boundary { Dynamic, Adami };
/// What happens at a face of the domain box (design §5b).
enum class FacePolicy { Wall, Periodic, Open, Stop };

struct PhysicsSettings {
  std::string preset = "recommended";
  sph::KernelName kernel = sph::KernelName::Wendland;
  double alpha = 1.5;         ///< h = alpha dr
  double c0 = 0;              ///< m/s; 0 until resolved from the initial state
  double sound_speed_factor = 10;
  double gamma = 7;
  double rho0 = 1000;
  double nu = 1e-6;
  double laminar_factor = 20;
  bool laminar_calibration = false;  ///< scale K to be exact on the lattice (laminar_lattice_ratio)
  double artificial_viscosity = 0;
  Diffusion diffusion = Diffusion::None;
  double delta = 0.1;
  int shepard_every = 0;
  bool shifting = false;
  double shifting_coefficient = 0.5;
  bool shifting_along_walls = false;  ///< near walls, no shift along their normals
  bool kernel_correction = false;
  Boundary boundary = Boundary::Dynamic;
  bool free_slip = false;  ///< Adami walls: no shear from the walls (solver.wall_slip)
  bool wall_centripetal = false;  ///< Adami walls: curved walls' kappa |u_t|^2 in p_w
  /// WCSPH: the fluid's pressure is max(Tait, this), Pa gauge (solver.pressure_floor); -inf: none.
  double pressure_floor = -std::numeric_limits<double>::infinity();
  Vec3 gravity{0, 0, -9.81};
  bool has_hydrostatic_level = false;
  double hydrostatic_level = 0;  ///< m, along -gravity
};

/// Which scheme advances the particles (scheme.hpp).
enum class SchemeName { Wcsph, Isph };
/// ISPH's pressure gradient in the corrector (design §5, eq. 24 and its alternatives).
enum class PressureGradient { Symmetric, Difference, Corrected };
/// ISPH's preconditioner of BiCGSTAB.
enum class PpeMethod { BoomerAmg, Jacobi };

/// ISPH only (docs/isph.md).
struct IsphSettings {
  double tolerance = 1e-8;  ///< relative residual of the pressure Poisson solve
  int max_iterations = 500;
  PpeMethod preconditioner = PpeMethod::BoomerAmg;
  PressureGradient gradient = PressureGradient::Corrected;
  /// The PPE reproduces the hydrostatic pressure exactly: the stencil's first moment against
  /// rho0 g, and p = 0 half a spacing beyond the surface particles (sph/ppe.hpp).
  bool hydrostatic_consistency = true;
  /// Wall rows: extrapolated from the fluid (true) or eq. 23 with u*_wall = dt g (Lee et al.).
  bool extrapolated_walls = true;
  /// Negative pressures of the solve set to 0 before the corrector (water in tension next to
  /// air cavitates; docs/isph.md).
  bool clamp_negative = true;
  /// Free-surface particles are unknowns whose rows are closed by the missing part of their
  /// support as air at p = 0 on the surface (true), not Dirichlet rows (sph/ppe.hpp).
  bool surface_air = false;
  double air_depth = 3;  ///< dr: air-closed are the surface particles with less fluid below
  /// ppe.csv gets the RMS of dt D(u*) and dt D(u_{n+1}) over the fluid unknowns (a pass more).
  bool divergence_report = false;
  /// Smagorinsky eddy viscosity (Cs dr)^2 |S| added to nu in the predictor's laminar term;
  /// 0: none (solver.turbulence).
  double smagorinsky_cs = 0;
  double u_ref = 0;              ///< m/s, U of eq. 25 is max(u_ref, max |u|); 0: sqrt(2 g H)
  double surface_fraction = 0;   ///< free surface below this fraction of the lattice div r; 0: per kernel
  bool marrone = true;           ///< free surface by Marrone et al. 2010 instead of div r
};

/// The time update (design §5): symplectic order (two pair passes per step) or Verlet (one).
enum class TimeScheme { Symplectic, Verlet };

struct TimeSettings {
  TimeScheme scheme = TimeScheme::Symplectic;
  int verlet_euler_every = 40;  ///< Verlet: every N-th step is an Euler step
  double dt_fixed = 0;   ///< s; 0: eq. 25 every step
  double cfl = 1;
  double dt_min = 0;     ///< s; 0: 1e-3 of the first step
  double t_end = 1;
};

/// An outflow zone (docs/open-boundaries.md): fluid particles past a plane, or inside a box,
/// are deleted and counted like those leaving through an open face.
struct OutflowSpec {
  std::string name;
  bool box = false;
  Vec3 point = Vec3::Zero(), normal = Vec3::Zero();  ///< plane: (x - point).normal > 0 leaves
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();       ///< box: inside leaves
  /// The back of an inflow zone (made by resolve_open_boundaries, not by the case): fluid that
  /// flows back through the inlet polygon (against its normal, inside its outline) leaves there.
  std::optional<PlanePolygon> inlet;
  bool takes(const Vec3& x) const {
    if (inlet) return inlet->signed_distance(x) < 0 && inlet->contains(x);
    if (!box) return (x - point).dot(normal) > 0;
    return (x.array() >= min.array()).all() && (x.array() <= max.array()).all();
  }
};

/// An inflow zone (docs/open-boundaries.md; the runtime is solver/inflow.hpp).
enum class InflowType { Velocity, Head };
struct InflowSpec {
  std::string name;
  std::string where;                  ///< "case.toml:12" of its polygon, for messages
  InflowType type = InflowType::Velocity;
  std::vector<Vec3> polygon;          ///< m; its winding's normal points into the domain
  bool by_discharge = false;          ///< values are discharges (m^3/s), else velocities (m/s)
  double value = 0;                   ///< when `series` is empty (head: the initial guess)
  std::vector<std::array<double, 2>> series;  ///< (t [s], value), ascending t
  int layers = 0;                     ///< 0: ceil(kernel support / dr)
  bool has_level = false;
  double level = 0;                   ///< m along -g: the buffer is hydrostatic below it
  Vec3 level_probe = Vec3::Zero();    ///< head: foot of the scan that measures the level
  double surface_area = 0;            ///< head: m^2; 0: the polygon's area
  double response_time = 0.5;         ///< head: s
  /// The prescribed value at time t: the series linear in between, held beyond its ends.
  double value_at(double t) const;
};

struct DomainSettings {
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();
  /// Per face: index 2k is -axis k, 2k+1 is +axis k.
  std::array<FacePolicy, 6> faces{};
  bool periodic(int axis) const { return faces[2 * axis] == FacePolicy::Periodic; }
  std::vector<OutflowSpec> outflows;
};

struct OutputSettings {
  double interval = 0.05;
  std::vector<std::string> fields;
  int compression = 4;
  long checkpoint_every = 2000;
  double probe_interval = 0;
  double progress_interval = 10;
};

struct Settings {
  std::string case_name;
  double dr = 0;
  SchemeName scheme = SchemeName::Wcsph;
  IsphSettings isph;
  PhysicsSettings physics;
  TimeSettings time;
  DomainSettings domain;
  OutputSettings output;
  std::vector<ProbeSpec> probes;
  std::vector<InflowSpec> inflows;
  int threads = 0;
  bool skip_dry_cells = true;  // solver.skip_dry_cells (spatial/active_cells.hpp)
  double h() const { return physics.alpha * dr; }
};

/// The [inflow.*] and [outflow.*] tables of the case into `s` (after the domain and dr are
/// resolved); InputError naming the key for contradictions. Part of resolve_settings; points
/// are moved into the particles' frame (`frame` subtracted, see resolve_settings).
void resolve_open_boundaries(const io::CaseConfig& cfg, Settings& s,
                             const Vec3& frame = Vec3::Zero());

/// "-x", "+x", ... for face index 0..5.
const char* face_name(int face);

/// Resolves the settings: the preset's values for every solver.* key the case leaves at its
/// default, then the case's values. `domain_min/max` are used when the case has no domain.min /
/// domain.max (the bounding box of the geometry, from the particle files). Throws InputError
/// naming the key for contradictions (a periodic axis that is also an open face, a period that
/// is not a whole number of dr, a pressure probe without a normal).
/// The case gives points in its own frame (absolute coordinates, projected metres for a DEM);
/// the particle files hold them relative to their local origin `frame` (design §5b), so
/// domain.min/max, probes, inflow polygons, levels and level probes, and outflow planes and
/// boxes are moved by -frame. `domain_min/max` are already in the particles' frame.
Settings resolve_settings(const io::CaseConfig& cfg, const Vec3& domain_min,
                          const Vec3& domain_max, const Vec3& frame = Vec3::Zero());

/// The value a preset of a scheme ("wcsph" or "isph") gives a solver key ("" when the preset
/// leaves it to the table), as a TOML literal: for docs and the log.
std::string preset_value(const std::string& scheme, const std::string& preset,
                         const std::string& key);
/// The WCSPH presets' values.
inline std::string preset_value(const std::string& preset, const std::string& key) {
  return preset_value("wcsph", preset, key);
}

/// The laminar term's discrete-to-exact ratio on the infinite simple-cubic lattice of spacing dr
/// (uniform density, volumes dr^3): its x-acceleration on u = z^2 e_x, divided by nu lap u = 2 nu,
///   (K/4) sum_b dr^3 (-w'(r_b)) x_b^2 z_b^2 / (r_b (r_b^2 + eta^2)).
/// 1 in the continuum limit for K = 20; 0.925 for Wendland alpha 1.5 (docs/wcsph.md).
double laminar_lattice_ratio(sph::KernelName kernel, double alpha, double K);

/// One line per physics setting, for the log.
std::string describe(const Settings& s);

}  // namespace sphworks::solver
