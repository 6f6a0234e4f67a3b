// Settings of a run from the case file and its preset.
#include "sphworks/solver/settings.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/io/case_file.hpp"

#include <cmath>
#include <map>
#include <sstream>

namespace sphworks::solver {

namespace {

using PresetTable = std::map<std::string, std::string>;

// The ISPH presets (docs/isph.md "Presets").
const std::map<std::string, PresetTable>& isph_presets() {
  static const std::map<std::string, PresetTable> p = {
      // Lee et al. 2010, Tables 1-2, ISPH column: cubic spline, alpha 1.0, dt = 1e-3 s fixed,
      // the 2-D viscous factor 16 (eq. 22's 8 nu/rho), the symmetric corrector of eq. 24, no
      // shifting.
      {"seed",
       {{"solver.kernel", "\"cubic\""}, {"solver.alpha", "1.0"}, {"solver.dt", "0.001"},
        {"solver.laminar_factor", "16"}, {"solver.laminar_calibration", "false"},
        {"solver.pressure_gradient", "\"symmetric\""}, {"solver.shifting", "false"},
        {"solver.ppe_consistency", "\"none\""}, {"solver.ppe_walls", "\"poisson\""},
        {"solver.free_surface", "\"divergence\""}, {"solver.ppe_negative_pressure", "\"keep\""}}},
      // The paper's own conclusion (a larger kernel support) and the remedies of design §5:
      // Wendland alpha 2, the consistent factor 20, the corrected (p_b - p_a) gradient and
      // shifting; dt from eq. 25.
      {"recommended",
       {{"solver.kernel", "\"wendland\""}, {"solver.alpha", "2.0"}, {"solver.dt", "0"},
        {"solver.laminar_factor", "20"}, {"solver.laminar_calibration", "false"},
        {"solver.pressure_gradient", "\"corrected\""}, {"solver.shifting", "true"},
        {"solver.ppe_consistency", "\"hydrostatic\""}, {"solver.ppe_walls", "\"extrapolated\""},
        {"solver.free_surface", "\"marrone\""}, {"solver.ppe_negative_pressure", "\"clamp\""}}},
      {"none", {}},
  };
  return p;
}

// The presets, as TOML literals of solver.* keys (docs/wcsph.md "Presets" explains each).
const std::map<std::string, PresetTable>& presets() {
  static const std::map<std::string, PresetTable> p = {
      // Lee et al. 2010, Table 2, WCSPH column: quartic spline, alpha 1.5, c0 = 60 m/s, the
      // 2-D viscous factor 16, no diffusion, no filter. The time update is the symplectic order
      // of design §5, not the paper's eq. 8 (which is unstable without dissipation).
      {"seed",
       {{"solver.kernel", "\"quartic\""}, {"solver.alpha", "1.5"}, {"solver.c0", "60"},
        {"solver.laminar_factor", "16"}, {"solver.laminar_calibration", "false"},
        {"solver.artificial_viscosity", "0"},
        {"solver.density_diffusion", "\"none\""}, {"solver.shepard_every", "0"},
        {"solver.shifting", "false"}, {"solver.kernel_correction", "false"},
        {"solver.boundary", "\"dynamic\""}}},
      // The best flow and pressure measured here (docs/validation.md): Wendland C2, delta-SPH
      // with the hydrostatic part removed, the consistent viscous factor, shifting, and the
      // Adami wall (the dynamic boundary keeps the fluid ~1.3 h off the walls and drains the
      // SPHERIC reservoir too slowly: H4 at 0.3 s 0.503 m against 0.487 measured; Adami 0.488).
      {"recommended",
       {{"solver.kernel", "\"wendland\""}, {"solver.alpha", "1.5"}, {"solver.c0", "0"},
        {"solver.sound_speed_factor", "10"}, {"solver.laminar_factor", "20"},
        {"solver.laminar_calibration", "true"},
        {"solver.artificial_viscosity", "0"}, {"solver.density_diffusion", "\"fourtakas\""},
        {"solver.delta", "0.1"}, {"solver.shepard_every", "0"}, {"solver.shifting", "true"},
        {"solver.kernel_correction", "false"}, {"solver.boundary", "\"adami\""}}},
      // DualSPHysics's default dam break: cubic spline with h = sqrt(3) dr (coefh = 1),
      // artificial viscosity 0.1 and no laminar term, Fourtakas delta 0.1, c0 = 20 sqrt(gH),
      // and its default time update, Verlet with an Euler step every 40, with its CFL 0.2 on
      // h/U: cfl 0.5 of eq. 25's 0.4 h/U (the leapfrog pairing is stable to half the step of
      // the symplectic order: omega dt < 1 against < 2).
      {"dualsphysics",
       {{"solver.kernel", "\"cubic\""}, {"solver.alpha", "1.7320508075688772"},
        {"solver.c0", "0"}, {"solver.sound_speed_factor", "20"},
        {"solver.laminar_factor", "0"}, {"solver.artificial_viscosity", "0.1"},
        {"solver.density_diffusion", "\"fourtakas\""}, {"solver.delta", "0.1"},
        {"solver.shepard_every", "0"}, {"solver.shifting", "false"},
        {"solver.kernel_correction", "false"}, {"solver.boundary", "\"dynamic\""},
        {"solver.time_scheme", "\"verlet\""}, {"solver.cfl", "0.5"}}},
      {"none", {}},
  };
  return p;
}

// A key's value: the case's when it set it, else the preset's, else the table default.
class Resolver {
 public:
  Resolver(const io::CaseConfig& cfg, std::string scheme, std::string preset)
      : cfg_(cfg), scheme_(std::move(scheme)), preset_(std::move(preset)) {}

  bool from_preset(const std::string& key) const {
    return cfg_.where(key) == "default" && !value(key).empty();
  }
  double real(const std::string& key) const {
    return from_preset(key) ? std::stod(value(key)) : cfg_.real(key);
  }
  long integer(const std::string& key) const {
    return from_preset(key) ? std::stol(value(key)) : cfg_.integer(key);
  }
  bool boolean(const std::string& key) const {
    return from_preset(key) ? value(key) == "true" : cfg_.boolean(key);
  }
  std::string string(const std::string& key) const {
    if (!from_preset(key)) return cfg_.string(key);
    const std::string v = value(key);
    return v.substr(1, v.size() - 2);  // unquote
  }

 private:
  std::string value(const std::string& key) const { return preset_value(scheme_, preset_, key); }
  const io::CaseConfig& cfg_;
  std::string scheme_, preset_;
};

int face_index(const std::string& name) {
  const int axis = name[1] - 'x';
  return 2 * axis + (name[0] == '+' ? 1 : 0);
}

}  // namespace

const char* face_name(int face) {
  static const char* names[6] = {"-x", "+x", "-y", "+y", "-z", "+z"};
  return names[face];
}

std::string preset_value(const std::string& scheme, const std::string& preset,
                         const std::string& key) {
  const auto& all = scheme == "isph" ? isph_presets() : presets();
  const auto it = all.find(preset);
  if (it == all.end()) return "";
  const auto kv = it->second.find(key);
  return kv == it->second.end() ? "" : kv->second;
}

Settings resolve_settings(const io::CaseConfig& cfg, const Vec3& domain_min,
                          const Vec3& domain_max, const Vec3& frame) {
  Settings s;
  const std::string file = cfg.file().empty() ? "the command line" : cfg.file().string();
  s.case_name = cfg.string("case.name");
  if (s.case_name.empty()) s.case_name = cfg.file().stem().string();
  s.dr = cfg.real("lattice.dr");

  PhysicsSettings& ph = s.physics;
  ph.preset = cfg.string("solver.preset");
  const std::string scheme = cfg.string("solver.scheme");
  s.scheme = scheme == "isph" ? SchemeName::Isph : SchemeName::Wcsph;
  if (s.scheme == SchemeName::Isph && ph.preset == "dualsphysics")
    throw InputError(input_message(file, "solver.preset",
                                   "`dualsphysics` is a WCSPH preset; solver.scheme is isph",
                                   "use preset seed, recommended or none with isph"));
  const Resolver r(cfg, scheme, ph.preset);
  ph.kernel = *sph::parse_kernel_name(r.string("solver.kernel"));
  ph.alpha = r.real("solver.alpha");
  ph.c0 = r.real("solver.c0");
  ph.sound_speed_factor = r.real("solver.sound_speed_factor");
  ph.gamma = r.real("solver.gamma");
  ph.rho0 = cfg.real("fluid.rho0");
  ph.nu = cfg.real("fluid.nu");
  ph.laminar_factor = r.real("solver.laminar_factor");
  ph.laminar_calibration = r.boolean("solver.laminar_calibration");
  ph.artificial_viscosity = r.real("solver.artificial_viscosity");
  const std::string diff = r.string("solver.density_diffusion");
  ph.diffusion = diff == "molteni"     ? Diffusion::Molteni
                 : diff == "fourtakas" ? Diffusion::Fourtakas
                                       : Diffusion::None;
  ph.delta = r.real("solver.delta");
  ph.shepard_every = static_cast<int>(r.integer("solver.shepard_every"));
  ph.shifting = r.boolean("solver.shifting");
  ph.shifting_coefficient = r.real("solver.shifting_coefficient");
  ph.shifting_along_walls = r.boolean("solver.shifting_along_walls");
  ph.kernel_correction = r.boolean("solver.kernel_correction");
  ph.boundary = r.string("solver.boundary") == "adami" ? Boundary::Adami : Boundary::Dynamic;
  // Free slip and the centripetal term are options of WCSPH's Adami walls only.
  const auto adami_only = [&](bool on, const std::string& key, const std::string& what) {
    if (on && (s.scheme != SchemeName::Wcsph || ph.boundary != Boundary::Adami))
      throw InputError(input_message(
          file, key,
          what + " is an option of WCSPH's adami walls; here solver.scheme is " + scheme +
              " with solver.boundary " + r.string("solver.boundary"),
          "set solver.boundary = \"adami\" (WCSPH) or remove " + key));
  };
  ph.free_slip = cfg.string("solver.wall_slip") == "free-slip";
  adami_only(ph.free_slip, "solver.wall_slip", "free slip");
  ph.wall_centripetal = cfg.boolean("solver.wall_centripetal");
  adami_only(ph.wall_centripetal, "solver.wall_centripetal", "the centripetal term");
  if (!cfg.where("solver.pressure_floor").empty()) {
    if (s.scheme != SchemeName::Wcsph)
      throw InputError(input_message(cfg.where("solver.pressure_floor"), "solver.pressure_floor",
                                     "is a WCSPH option; here solver.scheme is " + scheme,
                                     "remove it (ISPH has solver.ppe_negative_pressure)"));
    ph.pressure_floor = cfg.real("solver.pressure_floor");
  }
  ph.gravity = cfg.vec3("fluid.gravity");
  if (!cfg.where("fluid.hydrostatic_level").empty()) {
    ph.has_hydrostatic_level = true;
    ph.hydrostatic_level = cfg.real("fluid.hydrostatic_level");
  }

  s.time.scheme =
      r.string("solver.time_scheme") == "verlet" ? TimeScheme::Verlet : TimeScheme::Symplectic;
  s.time.verlet_euler_every = static_cast<int>(cfg.integer("solver.verlet_euler_every"));
  s.time.dt_fixed = r.real("solver.dt");

  IsphSettings& is = s.isph;
  is.tolerance = cfg.real("solver.ppe_tolerance");
  is.max_iterations = static_cast<int>(cfg.integer("solver.ppe_max_iterations"));
  is.preconditioner =
      cfg.string("solver.ppe_preconditioner") == "jacobi" ? PpeMethod::Jacobi : PpeMethod::BoomerAmg;
  const std::string grad = r.string("solver.pressure_gradient");
  is.gradient = grad == "symmetric"    ? PressureGradient::Symmetric
                : grad == "difference" ? PressureGradient::Difference
                                       : PressureGradient::Corrected;
  is.hydrostatic_consistency = r.string("solver.ppe_consistency") == "hydrostatic";
  is.extrapolated_walls = r.string("solver.ppe_walls") == "extrapolated";
  is.u_ref = cfg.real("solver.u_ref");
  is.surface_fraction = cfg.real("solver.free_surface_fraction");
  is.marrone = r.string("solver.free_surface") == "marrone";
  is.clamp_negative = r.string("solver.ppe_negative_pressure") == "clamp";
  is.surface_air = r.string("solver.ppe_surface") == "air";
  is.air_depth = cfg.real("solver.ppe_air_depth");
  is.divergence_report = cfg.boolean("solver.ppe_divergence");
  if (is.surface_air && !is.marrone && s.scheme == SchemeName::Isph)
    throw InputError(input_message(file, "solver.ppe_surface",
                                   "`air` needs the surface normals of Marrone's detection",
                                   "set solver.free_surface = \"marrone\", or use "
                                   "ppe_surface = \"dirichlet\""));
  if (r.string("solver.turbulence") == "smagorinsky") {
    if (s.scheme != SchemeName::Isph)
      throw InputError(input_message(file, "solver.turbulence",
                                     "the Smagorinsky eddy viscosity is an ISPH option (the WCSPH "
                                     "scheme has no turbulence model)",
                                     "remove solver.turbulence or set solver.scheme = \"isph\""));
    is.smagorinsky_cs = r.real("solver.smagorinsky_cs");
  }
  s.time.cfl = r.real("solver.cfl");
  s.time.dt_min = cfg.real("solver.dt_min");
  s.time.t_end = cfg.real("solver.t_end");
  s.threads = static_cast<int>(cfg.integer("solver.threads"));
  s.skip_dry_cells = cfg.boolean("solver.skip_dry_cells");

  // The domain and its faces.
  DomainSettings& d = s.domain;
  // where() is "" for a key without a default that nobody set.
  d.min = cfg.where("domain.min").empty() ? domain_min : Vec3(cfg.vec3("domain.min") - frame);
  d.max = cfg.where("domain.max").empty() ? domain_max : Vec3(cfg.vec3("domain.max") - frame);
  d.faces.fill(FacePolicy::Wall);
  for (const std::string& a : cfg.strings("domain.periodic")) {
    const int k = a[0] - 'x';
    d.faces[2 * k] = d.faces[2 * k + 1] = FacePolicy::Periodic;
    const double L = d.max[k] - d.min[k];
    const double n = L / s.dr;
    if (std::abs(n - std::round(n)) > 1e-6 * n)
      throw InputError(input_message(
          file, "domain.periodic", "the period along " + a + " is " + std::to_string(L) +
                                       " m = " + std::to_string(n) + " dr, not a whole number",
          "make domain.max - domain.min along " + a + " a multiple of lattice.dr, e.g. " +
              std::to_string(std::floor(n) * s.dr) + " m"));
  }
  for (const std::string& key : {std::string("domain.open_faces"), std::string("domain.stop_faces")})
    for (const std::string& f : cfg.strings(key)) {
      const int i = face_index(f);
      if (d.faces[i] == FacePolicy::Periodic)
        throw InputError(input_message(file, key, "face " + f + " is on a periodic axis",
                                       "remove it from " + key + " or the axis from domain.periodic"));
      d.faces[i] = key == "domain.open_faces" ? FacePolicy::Open : FacePolicy::Stop;
    }

  OutputSettings& o = s.output;
  o.interval = cfg.real("output.interval");
  o.fields = cfg.strings("output.fields");
  o.compression = static_cast<int>(cfg.integer("output.compression"));
  o.checkpoint_every = cfg.integer("output.checkpoint_every");
  o.probe_interval = cfg.real("output.probe_interval");
  o.progress_interval = cfg.real("output.progress_interval");

  for (const std::string& name : cfg.instances("probes")) {
    const std::string k = "probes." + name;
    ProbeSpec p;
    p.name = name;
    const std::string type = cfg.string(k + ".type");
    p.type = type == "height" ? ProbeType::Height
             : type == "velocity" ? ProbeType::Velocity
                                  : ProbeType::Pressure;
    p.position = cfg.vec3(k + ".position") - frame;
    p.offset = cfg.real(k + ".offset") * s.dr;
    if (p.type == ProbeType::Pressure) {
      if (cfg.where(k + ".normal").empty())
        throw InputError(input_message(file, k, "pressure probe without a normal",
                                       "add normal = [nx, ny, nz], pointing into the fluid"));
      p.normal = cfg.vec3(k + ".normal");
      if (!(p.normal.norm() > 0))
        throw InputError(input_message(file, k + ".normal", "the normal is zero",
                                       "give the face normal pointing into the fluid"));
      p.normal.normalize();
    }
    p.z_max = cfg.where(k + ".z_max").empty() ? d.max.z() : cfg.real(k + ".z_max") - frame.z();
    s.probes.push_back(p);
  }
  resolve_open_boundaries(cfg, s, frame);
  return s;
}

double laminar_lattice_ratio(sph::KernelName kernel, double alpha, double K) {
  // Lattice sum in units of dr = 1 (the ratio is dimensionless and scale-free).
  return sph::with_kernel(kernel, alpha, [&](const auto& k) {
    const int n = static_cast<int>(std::ceil(k.support())) + 1;
    const double eta2 = 0.01 * alpha * alpha;
    double sum = 0;
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j)
        for (int l = -n; l <= n; ++l) {
          const double r2 = double(i) * i + double(j) * j + double(l) * l;
          if (r2 == 0) continue;
          const double r = std::sqrt(r2);
          sum += -k.dW(r) * double(i) * i * double(l) * l / (r * (r2 + eta2));
        }
    return 0.25 * K * sum;
  });
}

namespace {

std::string describe_isph(const Settings& s) {
  const PhysicsSettings& p = s.physics;
  const IsphSettings& is = s.isph;
  std::ostringstream o;
  o << "ISPH, preset " << p.preset << ": " << sph::kernel_name(p.kernel) << " kernel, h = "
    << p.alpha << " dr = " << s.h() << " m, nu " << p.nu << " m^2/s (factor "
    << p.laminar_factor << "), corrector "
    << (is.gradient == PressureGradient::Symmetric    ? "symmetric (eq. 24)"
        : is.gradient == PressureGradient::Difference ? "difference"
                                                      : "corrected difference")
    << ", free surface " << (is.marrone ? "Marrone" : "div r") << ", wall rows "
    << (is.extrapolated_walls ? "extrapolated" : "eq. 23") << ", consistency "
    << (is.hydrostatic_consistency ? "hydrostatic" : "none") << ", negative pressure "
    << (is.clamp_negative ? "clamped" : "kept")
    << (is.surface_air ? ", surface rows closed by air" : "");
  if (is.smagorinsky_cs > 0) o << ", Smagorinsky eddy viscosity (Cs " << is.smagorinsky_cs << ")";
  o << ", shifting " << (p.shifting ? "on" : "off") << "; BiCGSTAB with "
    << (is.preconditioner == PpeMethod::Jacobi ? "Jacobi" : "BoomerAMG") << " to "
    << is.tolerance << " (at most " << is.max_iterations << " iterations), dt "
    << (s.time.dt_fixed > 0 ? std::to_string(s.time.dt_fixed) + " s fixed" : "eq. 25 every step")
    << ", to t = " << s.time.t_end << " s";
  return o.str();
}

}  // namespace

std::string describe(const Settings& s) {
  if (s.scheme == SchemeName::Isph) return describe_isph(s);
  const PhysicsSettings& p = s.physics;
  std::ostringstream o;
  o << "preset " << p.preset << ": " << sph::kernel_name(p.kernel) << " kernel, h = " << p.alpha
    << " dr = " << s.h() << " m, c0 "
    << (p.c0 > 0 ? std::to_string(p.c0) + " m/s"
                 : "automatic (" + std::to_string(p.sound_speed_factor) + " sqrt(g H))")
    << ", gamma " << p.gamma << ", nu " << p.nu
    << " m^2/s (factor " << p.laminar_factor
    << (p.laminar_calibration ? ", calibrated to the lattice" : "") << "), artificial viscosity "
    << p.artificial_viscosity
    << ", density diffusion "
    << (p.diffusion == Diffusion::None      ? "none"
        : p.diffusion == Diffusion::Molteni ? "molteni"
                                            : "fourtakas")
    << (p.diffusion == Diffusion::None ? "" : " (delta " + std::to_string(p.delta) + ")")
    << ", Shepard every " << p.shepard_every << ", shifting " << (p.shifting ? "on" : "off")
    << ", kernel correction " << (p.kernel_correction ? "on" : "off") << ", walls "
    << (p.boundary == Boundary::Adami
            ? std::string("adami") + (p.free_slip ? ", free slip" : "") +
                  (p.wall_centripetal ? ", centripetal" : "")
            : std::string("dynamic"))
    << (std::isfinite(p.pressure_floor)
            ? ", pressure floor " + std::to_string(p.pressure_floor) + " Pa"
            : std::string())
    << "; "
    << (s.time.scheme == TimeScheme::Verlet
            ? "verlet (Euler every " + std::to_string(s.time.verlet_euler_every) + ")"
            : std::string("symplectic"))
    << ", dt "
    << (s.time.dt_fixed > 0 ? std::to_string(s.time.dt_fixed) + " s fixed" : "eq. 25 every step")
    << ", to t = " << s.time.t_end << " s";
  return o.str();
}

}  // namespace sphworks::solver
