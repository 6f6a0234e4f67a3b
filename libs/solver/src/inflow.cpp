// Inflow zones: the buffer's geometry, its prescribed state, conversion and creation of layers
// (inflow.hpp; docs/open-boundaries.md).
#include "sphworks/solver/inflow.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/core/plane_polygon.hpp"
#include "sphworks/io/checkpoint_file.hpp"
#include "sphworks/solver/distribution.hpp"
#include "sphworks/sph/eos.hpp"

#include "scheme_common.hpp"
#include "step_guards.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace sphworks::solver {

Inflow::Inflow(const Settings& settings, Vec3 lattice_origin) : settings_(settings) {
  const Vec3 gh = detail::hydrostatic_gravity(settings);
  up_ = detail::up_direction(gh);
  g_ = gh.norm();
  const double dr = settings.dr;
  const double support = detail::support_of(settings);
  for (const InflowSpec& spec : settings.inflows) {
    InflowZone z;
    z.spec = &spec;
    const std::string key = "inflow." + spec.name + ".polygon";
    const std::string where = spec.where.empty() ? key : spec.where + " " + key;
    const auto& v = spec.polygon;
    PlanePolygon poly = PlanePolygon::from(v);
    z.polygon_area = poly.area;
    if (!(poly.area > 1e-12 * dr * dr))
      throw InputError(where + ": the polygon has no area; give its vertices in order around it");
    z.normal = poly.normal;
    z.centre = v[0];
    double size = 0;
    for (const Vec3& p : v) size = std::max(size, (p - v[0]).norm());
    for (const Vec3& p : v)
      if (std::abs(poly.signed_distance(p)) > 1e-6 * size)
        throw InputError(where + ": vertex " + detail::position_text(p) +
                         " is off the polygon's plane; an inlet is one plane polygon");
    // In-plane axes: on an axis-aligned plane the lattice's own axes, and the nodes counted
    // from the lattice's origin, so that the buffer continues the fluid's lattice
    // (origin + (i + 1/2) dr); otherwise from the first vertex along the first edge.
    int axis = -1;
    for (int k = 0; k < 3; ++k)
      if (std::abs(z.normal[k]) > 1 - 1e-12) axis = k;
    Vec3 base = v[0];
    if (axis >= 0) {
      poly = PlanePolygon::from(v, Vec3::Unit((axis + 1) % 3));
      base = lattice_origin;
      base[axis] = v[0][axis];
    }
    z.e1 = poly.e1;
    z.e2 = poly.e2;
    const PlanePolygon::Vec2 b = PlanePolygon::in_plane(poly, base);  // base about v[0]
    double lo1 = std::numeric_limits<double>::infinity(), hi1 = -lo1, lo2 = lo1, hi2 = -lo1;
    for (const auto& q : poly.outline) {
      lo1 = std::min(lo1, q.x() - b.x());
      hi1 = std::max(hi1, q.x() - b.x());
      lo2 = std::min(lo2, q.y() - b.y());
      hi2 = std::max(hi2, q.y() - b.y());
    }
    const auto i0 = static_cast<long>(std::floor(lo1 / dr)), i1 = static_cast<long>(std::ceil(hi1 / dr));
    const auto j0 = static_cast<long>(std::floor(lo2 / dr)), j1 = static_cast<long>(std::ceil(hi2 / dr));
    // The nodes' extent along e1, e2 about the centre (v[0]), for zone_of().
    z.lo1 = z.lo2 = std::numeric_limits<double>::infinity();
    z.hi1 = z.hi2 = -z.lo1;
    for (long j = j0; j <= j1; ++j)
      for (long i = i0; i <= i1; ++i) {
        const PlanePolygon::Vec2 node((i + 0.5) * dr, (j + 0.5) * dr);  // about base
        const PlanePolygon::Vec2 q = b + node;                          // about v[0]
        if (!poly.contains(q)) continue;
        z.points.push_back(base + node.x() * z.e1 + node.y() * z.e2);
        z.lo1 = std::min(z.lo1, q.x());
        z.hi1 = std::max(z.hi1, q.x());
        z.lo2 = std::min(z.lo2, q.y());
        z.hi2 = std::max(z.hi2, q.y());
      }
    if (z.points.empty())
      throw InputError(where + ": the polygon holds no lattice node (spacing " +
                       std::to_string(dr) + " m); make it at least one spacing wide each way");
    z.lattice_area = static_cast<double>(z.points.size()) * dr * dr;
    z.layers = spec.layers > 0 ? spec.layers : static_cast<int>(std::ceil(support / dr - 1e-9));
    if (spec.has_level) {
      z.level = spec.level;
    } else {
      z.level = -std::numeric_limits<double>::infinity();
      for (const Vec3& p : v) z.level = std::max(z.level, up_.dot(p));
    }
    // The back of the buffer must lie in the domain box (non-periodic axes).
    const DomainSettings& dom = settings.domain;
    for (const Vec3& p : z.points) {
      const Vec3 back = p - z.layers * dr * z.normal;
      for (int k = 0; k < 3; ++k)
        if (!dom.periodic(k) && (back[k] < dom.min[k] || back[k] > dom.max[k]))
          throw InputError(where + ": the buffer (" + std::to_string(z.layers) +
                           " layers behind the polygon) reaches " + detail::position_text(back) +
                           ", outside the domain on axis " + std::string(1, char('x' + k)) +
                           "; enlarge domain.min/domain.max or move the inlet");
    }
    if (spec.type == InflowType::Head) {
      ProbeSpec p;
      p.name = "inflow." + spec.name + ".level";
      p.type = ProbeType::Height;
      p.position = spec.level_probe;
      p.z_max = settings.domain.max.z();
      level_probes_.push_back(p);
    }
    z.created = z.layers;
    z.velocity = rate_velocity(z, 0);
    z.integral = spec.type == InflowType::Head ? z.velocity : 0;
    z.measured = z.level;
    zones_.push_back(std::move(z));
  }
}

double Inflow::rate_velocity(const InflowZone& z, double t) const {
  const double v = z.spec->value_at(t);
  return z.spec->by_discharge ? v / z.lattice_area : v;
}

int Inflow::zone_of(const Vec3& x) const {
  const double dr = settings_.dr;
  for (std::size_t k = 0; k < zones_.size(); ++k) {
    const InflowZone& z = zones_[k];
    const Vec3 r = x - z.centre;
    const double d = r.dot(z.normal);
    if (d < -(z.layers + 1) * dr || d > dr) continue;
    const double a = r.dot(z.e1), b = r.dot(z.e2);
    if (a < z.lo1 - dr || a > z.hi1 + dr || b < z.lo2 - dr || b > z.hi2 + dr) continue;
    return static_cast<int>(k);
  }
  return -1;
}

void Inflow::prescribe(const InflowZone& z, const SimState& st, ParticleSet& ps,
                       std::size_t i) const {
  const PhysicsSettings& ph = settings_.physics;
  const double depth = std::max(z.level - up_.dot(ps.position[i]), 0.0);
  ps.velocity[i] = z.velocity * z.normal;
  if (settings_.scheme == SchemeName::Isph) {
    ps.density[i] = ph.rho0;
    ps.pressure[i] = ph.rho0 * g_ * depth;
  } else {
    const sph::Tait eos{ph.rho0, st.c0, ph.gamma};
    ps.density[i] = st.c0 > 0 ? sph::hydrostatic_density(eos, g_, depth) : ph.rho0;
    ps.pressure[i] = st.c0 > 0 ? eos.pressure(ps.density[i]) : 0;
  }
}

void Inflow::add_layer(InflowZone& z, SimState& st, const Distribution* dist, double offset,
                       std::uint64_t first_id, std::vector<std::size_t>* added) const {
  ParticleSet& ps = st.particles;
  const double dr = settings_.dr;
  for (std::size_t j = 0; j < z.points.size(); ++j) {
    const Vec3 x = z.points[j] + offset * z.normal;
    if (dist && !dist->owns_point(x)) continue;
    const std::size_t i = ps.size();
    ps.resize(i + 1);
    ps.id[i] = first_id + j;
    ps.kind[i] = Kind::Fluid;
    ps.flags[i] = flag::kBuffer;
    ps.position[i] = x;
    ps.volume[i] = dr * dr * dr;
    prescribe(z, st, ps, i);
    ps.mass[i] = ps.density[i] * ps.volume[i];
    if (added) added->push_back(i);
  }
  ps.set_owned(ps.size());
}

void Inflow::check_buffers_free(const ParticleSet& ps) const {
  const double dr = settings_.dr;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind[i] != Kind::Fluid) continue;
    const int k = zone_of(ps.position[i]);
    if (k < 0) continue;
    const InflowZone& z = zones_[k];
    const Vec3 r = ps.position[i] - z.centre;
    const double d = r.dot(z.normal), a = r.dot(z.e1), b = r.dot(z.e2);
    if (d < 0 && d > -z.layers * dr && a > z.lo1 - 0.5 * dr && a < z.hi1 + 0.5 * dr &&
        b > z.lo2 - 0.5 * dr && b < z.hi2 + 0.5 * dr)
      throw InputError("sph-solve: fluid particle " + std::to_string(ps.id[i]) + " at " +
                       detail::position_text(ps.position[i]) + " lies in the buffer of inflow." +
                       z.spec->name + " (behind its polygon); start the fluid in front of the "
                       "polygon, or move the polygon upstream of the fluid");
  }
}

void Inflow::create_initial(SimState& st, const Distribution* dist) {
  const double dr = settings_.dr;
  for (InflowZone& z : zones_) {
    for (int m = 0; m < z.layers; ++m) {
      add_layer(z, st, dist, -(m + 0.5) * dr, st.meta.next_id, nullptr);
      st.meta.next_id += z.points.size();
    }
    z.created = z.layers;
  }
}

void Inflow::prescribe_buffers(SimState& st, bool set_mass) const {
  ParticleSet& ps = st.particles;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (!is_buffer(ps, i)) continue;
    const int k = zone_of(ps.position[i]);
    if (k < 0) continue;
    prescribe(zones_[k], st, ps, i);
    if (set_mass) ps.mass[i] = ps.density[i] * ps.volume[i];
  }
}

void Inflow::settle_initial(SimState& st) const { prescribe_buffers(st, true); }

void Inflow::measure(const std::vector<double>& levels) {
  std::size_t probe = 0;
  for (InflowZone& z : zones_)
    if (z.spec->type == InflowType::Head) z.measured = levels.at(probe++);
}

void Inflow::update_rates(double t, double dt) {
  for (InflowZone& z : zones_) {
    if (z.spec->type == InflowType::Velocity) {
      z.velocity = rate_velocity(z, t);
      continue;
    }
    // A critically damped PI controller of the level (a pure integrator plant: the level
    // rises by U A_inlet / A_surface): U = ratio (2 e / tau) + I, dI/dt = ratio e / tau^2.
    const double e = z.level - z.measured;
    const double tau = z.spec->response_time;
    const double area = z.spec->surface_area > 0 ? z.spec->surface_area : z.polygon_area;
    const double ratio = area / z.lattice_area;
    const double u = z.integral + ratio * 2 * e / tau;
    // No suction through an inlet; the integral does not wind up while the rate is held at 0.
    if (u > 0 || e > 0) z.integral = std::max(0.0, z.integral + ratio * e / (tau * tau) * dt);
    z.velocity = std::max(0.0, z.integral + ratio * 2 * e / tau);
  }
}

std::int64_t Inflow::after_step(SimState& st, double dt, const Distribution* dist,
                                double& entered_mass) {
  ParticleSet& ps = st.particles;
  const double dr = settings_.dr;
  entered_mass = 0;
  std::vector<std::int64_t> per_zone(zones_.size(), 0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (!is_buffer(ps, i)) continue;
    const int k = zone_of(ps.position[i]);
    if (k < 0) continue;
    const InflowZone& z = zones_[k];
    if ((ps.position[i] - z.centre).dot(z.normal) < 0) continue;
    ps.flags[i] &= static_cast<std::uint8_t>(~flag::kBuffer);
    ++per_zone[k];
    entered_mass += ps.mass[i];
  }
  const bool verlet = !st.density_prev.empty() && st.density_prev.size() == ps.size();
  std::vector<std::size_t> added;
  for (std::size_t k = 0; k < zones_.size(); ++k) {
    InflowZone& z = zones_[k];
    z.travel += z.velocity * dt;
    // A new layer at the back (d = -layers dr) as the front one crosses (d = 0): the buffer
    // always holds `layers` layers, its depth never less than (layers - 1/2) dr.
    while (z.travel >= (z.created - z.layers + 0.5) * dr) {
      add_layer(z, st, dist, z.travel - (z.created + 0.5) * dr, st.meta.next_id, &added);
      st.meta.next_id += z.points.size();
      ++z.created;
    }
  }
  // The rates of the next step, and the buffer's state at t_{n+1} (its depth changed as it
  // moved): what the next prepare() sees, so a restart from a checkpoint written after this
  // resumes the same state.
  update_rates(st.time + dt, dt);
  prescribe_buffers(st, false);
  if (verlet)
    for (std::size_t i : added) {
      st.density_prev.push_back(ps.density[i]);
      st.velocity_prev.push_back(ps.velocity[i]);
    }
  if (dist) {
    std::vector<double> sums(per_zone.begin(), per_zone.end());
    sums.push_back(entered_mass);
    dist->sum(sums);
    for (std::size_t k = 0; k < zones_.size(); ++k) per_zone[k] = std::llround(sums[k]);
    entered_mass = sums.back();
  }
  std::int64_t entered = 0;  // over every rank
  for (std::size_t k = 0; k < zones_.size(); ++k) {
    zones_[k].entered += per_zone[k];
    entered += per_zone[k];
  }
  return entered;
}

void Inflow::save(io::CheckpointState& c) const {
  for (const InflowZone& z : zones_) {
    const std::string k = "inflow." + z.spec->name + ".";
    c.reals[k + "travel"] = z.travel;
    c.reals[k + "velocity"] = z.velocity;
    c.reals[k + "integral"] = z.integral;
    c.reals[k + "measured"] = z.measured;
    c.integers[k + "created"] = z.created;
    c.integers[k + "entered"] = z.entered;
  }
}

void Inflow::load(const io::CheckpointState& c, const std::string& file) {
  for (InflowZone& z : zones_) {
    const std::string k = "inflow." + z.spec->name + ".";
    const auto r = c.reals.find(k + "travel");
    const auto n = c.integers.find(k + "created");
    if (r == c.reals.end() || n == c.integers.end())
      throw InputError(input_message(file, "/checkpoint/" + k + "travel", "missing",
                                     "the run was started without inflow." + z.spec->name +
                                         "; restart with the case it was started with"));
    z.travel = r->second;
    z.created = n->second;
    z.velocity = c.reals.at(k + "velocity");
    z.integral = c.reals.at(k + "integral");
    z.measured = c.reals.at(k + "measured");
    z.entered = c.integers.at(k + "entered");
  }
}

}  // namespace sphworks::solver
