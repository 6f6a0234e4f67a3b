#pragma once
// Inflow zones (docs/open-boundaries.md). Each zone is a plane polygon with a buffer behind it:
// `layers` layers of particles on the lattice, flagged flag::kBuffer, that move rigidly into
// the domain along the polygon's normal at the zone's velocity. A buffer particle is fluid to
// its neighbours (it completes their kernel support) but its state is prescribed: velocity
// U n, pressure hydrostatic below the zone's level, density from the equation of state. When
// it crosses the polygon it becomes ordinary fluid (counted as "entered"), and as each layer
// crosses, a new one is created at the buffer's back with new 64-bit ids.
//
// Everything that decides when a layer is created is global (the zone's travel, the same on
// every rank), so the ids are the same on any number of ranks; each rank creates the particles
// of a new layer that fall in its own box.
//
// The run loop calls, per step: measure() after the scheme's prepare() (the head zones' levels),
// then after the scheme's advance() after_step() (conversion, creation, and the buffer's state
// for the next step; ghosts are gone by then, the next exchange copies it to them).
#include "sphworks/core/particle_set.hpp"
#include "sphworks/solver/probes.hpp"
#include "sphworks/solver/settings.hpp"
#include "sphworks/solver/state.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace sphworks::io {
struct CheckpointState;
}

namespace sphworks::solver {

class Distribution;

/// One zone's geometry and state.
struct InflowZone {
  const InflowSpec* spec = nullptr;
  Vec3 normal = Vec3::Zero();   ///< unit, into the domain
  Vec3 centre = Vec3::Zero();   ///< a point of the plane
  Vec3 e1 = Vec3::Zero(), e2 = Vec3::Zero();  ///< in-plane axes
  std::vector<Vec3> points;     ///< the lattice nodes of the polygon, on the plane
  double lo1 = 0, hi1 = 0, lo2 = 0, hi2 = 0;  ///< the points' extent along e1, e2
  double polygon_area = 0;      ///< m^2, exact
  double lattice_area = 0;      ///< m^2, points x dr^2: the area the buffer feeds
  int layers = 0;
  double level = 0;             ///< m along -g
  // State (global: the same on every rank; saved in checkpoints).
  double travel = 0;            ///< m the buffer has moved since t = 0
  std::int64_t created = 0;     ///< layers created since t = 0
  std::int64_t entered = 0;     ///< particles that became fluid since t = 0
  double velocity = 0;          ///< m/s of the current step
  double integral = 0;          ///< head: the controller's integral part, m/s
  double measured = 0;          ///< head: the last measured level, m

  double discharge() const { return velocity * lattice_area; }
};

class Inflow {
 public:
  /// The zones of the settings; InputError for a polygon that is not plane, holds no lattice
  /// node, or whose buffer leaves the domain box.
  Inflow(const Settings& settings, Vec3 lattice_origin);

  bool empty() const { return zones_.empty(); }
  const std::vector<InflowZone>& zones() const { return zones_; }

  /// t = 0, before anything is written: no fluid particle of `ps` (this rank's part) may sit
  /// in a buffer; InputError naming it.
  void check_buffers_free(const ParticleSet& ps) const;
  /// t = 0: the first `layers` layers of every zone: each rank adds the particles `dist` gives
  /// it (all on one process); new ids from st.meta.next_id.
  void create_initial(SimState& st, const Distribution* dist);

  /// After the scheme's initialise(): the buffer's prescribed state again (the scheme set it
  /// as fluid at rest), and its masses from it.
  void settle_initial(SimState& st) const;

  /// Particles created in the buffers since t = 0, over every rank (layers x lattice points).
  std::int64_t created_particles() const {
    std::int64_t n = 0;
    for (const InflowZone& z : zones_) n += z.created * static_cast<std::int64_t>(z.points.size());
    return n;
  }

  /// The height probes that measure the head zones' levels, in zone order (one per head zone).
  const std::vector<ProbeSpec>& level_probes() const { return level_probes_; }

  /// After the scheme's prepare(): the head zones' levels at t_n, the measurements of
  /// level_probes() (the same on every rank). Changes no particle.
  void measure(const std::vector<double>& levels);

  /// After the scheme's advance() by dt (the storage holds no ghost): each zone's travel,
  /// buffer particles past their polygon become fluid, new layers at the buffers' backs (the
  /// Verlet arrays, when present, get the new particles' state), then the rates at t_{n+1}
  /// (a head zone's from the last measure()) and every buffer particle's state for them.
  /// Returns the particles that entered the domain in this step, over every rank;
  /// `entered_mass` their mass, kg.
  std::int64_t after_step(SimState& st, double dt, const Distribution* dist,
                          double& entered_mass);

  /// Every zone's state into/from a checkpoint ("inflow.NAME.travel", ...). load() throws
  /// InputError naming `file` when a zone of the case is missing in it.
  void save(io::CheckpointState& c) const;
  void load(const io::CheckpointState& c, const std::string& file);

  /// Whether particle i is a buffer particle.
  static bool is_buffer(const ParticleSet& ps, std::size_t i) {
    return (ps.flags[i] & flag::kBuffer) != 0;
  }

 private:
  int zone_of(const Vec3& x) const;  // -1: in no zone's buffer
  void add_layer(InflowZone& z, SimState& st, const Distribution* dist, double offset,
                 std::uint64_t first_id, std::vector<std::size_t>* added) const;
  void prescribe(const InflowZone& z, const SimState& st, ParticleSet& ps, std::size_t i) const;
  // prescribe() for every buffer particle of the storage; masses from it when set_mass.
  void prescribe_buffers(SimState& st, bool set_mass) const;
  double rate_velocity(const InflowZone& z, double t) const;
  void update_rates(double t, double dt);

  const Settings& settings_;
  std::vector<InflowZone> zones_;
  std::vector<ProbeSpec> level_probes_;
  Vec3 up_ = Vec3::UnitZ();
  double g_ = 0;
};

}  // namespace sphworks::solver
