#pragma once
// What every scheme does to a fluid particle's new position before it is committed (design
// §5b; docs/wcsph.md "Walls", docs/isph.md): the wall constraint that keeps it in front of the
// wall layer, and the face policies of the domain box (open: deleted; stop and wall: the run
// stops with a message). Shared by WCSPH and ISPH so that both lose no particle the same way.
#include "sphworks/core/error.hpp"
#include "sphworks/core/particle_set.hpp"
#include "sphworks/solver/scheme.hpp"
#include "sphworks/solver/settings.hpp"
#include "sphworks/solver/state.hpp"
#include "sphworks/spatial/cell_grid.hpp"

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <utility>
#include <sstream>
#include <span>
#include <string>
#include <vector>

namespace sphworks::solver::detail {

inline constexpr int kWallSlots = 3;
inline constexpr std::uint32_t kNoSlot = 0xffffffffu;
/// Smallest distance of a fluid particle in front of a wall particle's plane, dr.
inline constexpr double kWallGap = 0.1;

/// Per fluid particle f, up to kWallSlots nearest wall-layer particles with distinct normals
/// (one per face near it: a floor, a side wall, a corner's three): index and squared distance.
/// slot/slot_d2 hold kWallSlots entries per particle (kNoSlot / +inf when empty).
inline void remember_wall(std::uint32_t* slot_all, float* d2_all, const Vec3* normal,
                          std::size_t f, std::size_t w, double r2) {
  std::uint32_t* s = slot_all + kWallSlots * f;
  float* d = d2_all + kWallSlots * f;
  const auto d2 = static_cast<float>(r2);
  for (int k = 0; k < kWallSlots; ++k)
    if (s[k] != kNoSlot && normal[s[k]].dot(normal[w]) > 0.9) {  // the same face
      if (d2 < d[k]) {
        s[k] = static_cast<std::uint32_t>(w);
        d[k] = d2;
      }
      return;
    }
  int far = 0;
  for (int k = 0; k < kWallSlots; ++k) {
    if (s[k] == kNoSlot) {
      s[k] = static_cast<std::uint32_t>(w);
      d[k] = d2;
      return;
    }
    if (d[k] > d[far]) far = k;
  }
  if (d2 < d[far]) {
    s[far] = static_cast<std::uint32_t>(w);
    d[far] = d2;
  }
}

/// The signed distance of x in front of wall particle w's plane (its normal points into the
/// fluid). A wall particle of the lattice layout (flag::kBehindSurface) sits half a spacing
/// behind the surface: its plane is taken half a spacing in front of it, on the surface.
inline double in_front_of(const Vec3* position, const Vec3* normal, const std::uint8_t* flags,
                          std::uint32_t w, double dr, const Vec3& x) {
  return (x - position[w]).dot(normal[w]) - ((flags[w] & flag::kBehindSurface) ? 0.5 * dr : 0.0);
}

/// Whether wall particle w's face reaches x sideways (`side`: x's offset from w in w's plane)
/// because x sits in a concave edge between that face and another slot's face w2: x is
/// displaced from w towards w2's face (against w2's normal), lies at w2's plane (within a
/// spacing in front of it, at most half one behind), and within the tile along the edge. A
/// face's nearest particle to a concave edge may be more than one spacing from it when the
/// other face's particle took the edge's place in sph-wall's merge (the SPHERIC tank's x = 0 /
/// y = 1 edge: 1.14 dr); without this a particle hugging one face slipped through the other
/// there. At a convex edge x is displaced away from w2's face, so nothing changes there.
inline bool beside_concave_edge(const std::uint32_t* slots, const Vec3* position,
                                const Vec3* normal, const std::uint8_t* flags, double dr,
                                std::uint32_t w, const Vec3& x, const Vec3& side, double tile) {
  for (int k = 0; k < kWallSlots; ++k) {
    const std::uint32_t w2 = slots[k];
    if (w2 == kNoSlot || w2 == w) continue;
    const Vec3& n2 = normal[w2];
    if (n2.squaredNorm() < 0.5 || std::abs(n2.dot(normal[w])) > 0.5) continue;
    const double toward = -side.dot(n2);
    if (toward <= 0 || toward > 2.0 * dr) continue;
    const double d2 = in_front_of(position, normal, flags, w2, dr, x);
    if (d2 < -0.5 * dr || d2 > dr) continue;
    if ((side + toward * n2).lpNorm<Eigen::Infinity>() <= tile) return true;
  }
  return false;
}

/// The wall constraint (docs/wcsph.md): a fluid particle may not come closer than kWallGap dr
/// to the plane of a nearby wall particle (its normal points into the fluid), nor pass behind
/// it, when it lies within one spacing of it sideways and less than one spacing behind the
/// plane (deeper means it is beside a convex edge, not leaking through the face: left alone).
/// Pressure alone does not stop a fast particle in a thin, unpressurised sheet from slipping
/// between wall particles (seen in the SPHERIC dam break); this puts it back and removes its
/// velocity into the wall. `slots` are the particle's kWallSlots entries. In a concave edge the
/// tile reaches the other face (beside_concave_edge). Returns whether it moved x.
inline bool constrain_to_walls(const std::uint32_t* slots, const Vec3* position,
                               const Vec3* normal, const std::uint8_t* flags, double dr, Vec3& x,
                               Vec3& u) {
  bool moved = false;
  // The tile: one spacing sideways, not half, because the nearest particle of a face near an
  // edge is often the edge's own particle (filed under another normal), so the face's nearest
  // one may be a spacing away.
  const double gap = kWallGap * dr, tile = 1.0 * dr;
  // Two sweeps: a push off one face can put the particle behind another (a corner, or an edge
  // particle whose normal is the mean of its faces').
  for (int sweep = 0; sweep < 2 * kWallSlots; ++sweep) {
    const std::uint32_t w = slots[sweep % kWallSlots];
    if (w == kNoSlot) continue;
    const Vec3& nw = normal[w];
    if (nw.squaredNorm() < 0.5) continue;
    const Vec3 rel = x - position[w];
    const double d = in_front_of(position, normal, flags, w, dr, x);
    if (d >= gap || d < -dr) continue;
    const Vec3 side = rel - rel.dot(nw) * nw;
    if (side.lpNorm<Eigen::Infinity>() > tile &&
        !beside_concave_edge(slots, position, normal, flags, dr, w, x, side, tile))
      continue;
    x += (gap - d) * nw;
    const double un = u.dot(nw);
    if (un < 0) u -= un * nw;
    moved = true;
  }
  return moved;
}

inline std::string position_text(const Vec3& x) {
  std::ostringstream o;
  o.precision(6);
  o << "(" << x.x() << ", " << x.y() << ", " << x.z() << ") m";
  return o.str();
}

/// t = 0: there is fluid (unless require_fluid is false: one rank's part may hold none), and
/// all of it lies inside the domain box; InputError otherwise.
inline void check_fluid_inside(const Settings& s, const ParticleSet& ps, bool require_fluid = true) {
  std::size_t nfluid = 0;
  const DomainSettings& dom = s.domain;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind[i] != Kind::Fluid) continue;
    ++nfluid;
    const Vec3& x = ps.position[i];
    for (int k = 0; k < 3; ++k)
      if (x[k] < dom.min[k] || x[k] > dom.max[k])
        throw InputError("sph-solve: fluid particle " + std::to_string(ps.id[i]) + " at " +
                         position_text(x) + " is outside the domain on axis " +
                         std::string(1, char('x' + k)) +
                         "; enlarge domain.min/domain.max in the case file");
  }
  if (nfluid == 0 && require_fluid)
    throw InputError("sph-solve: the fluid set is empty: nothing to simulate");
}

/// The outflow zones and face policies for fluid particle i's new position x: returns true
/// when it left through an outflow zone or an open face (the caller deletes it); throws
/// GuardFailure at a stop or wall face.
inline bool leaves_domain(const DomainSettings& dom, double dr, const ParticleSet& ps,
                          std::size_t i, const Vec3& x, std::int64_t step, double time) {
  // An outflow zone takes a particle before any face policy sees it.
  for (const OutflowSpec& o : dom.outflows)
    if (o.takes(x)) return true;
  bool leaving = false;
  for (int f = 0; f < 6; ++f) {
    const int k = f / 2;
    const FacePolicy pol = dom.faces[f];
    if (pol == FacePolicy::Periodic) continue;
    // A wall face holds the wall layer on the face and fictitious layers behind it: the
    // dynamic boundary lets an impacting particle touch the wall layer, so a wall face is
    // crossed only past half a spacing behind it (towards the first fictitious layer).
    // Open and stop faces have no particles: crossed at the face itself.
    const double tol = pol == FacePolicy::Wall ? 0.5 * dr : 0.0;
    const bool out = (f % 2 == 0) ? x[k] < dom.min[k] - tol : x[k] > dom.max[k] + tol;
    if (!out) continue;
    if (pol == FacePolicy::Open) {
      leaving = true;
      continue;
    }
    std::ostringstream o;
    o << "step " << step << ", t = " << time << " s: fluid particle " << ps.id[i]
      << " would leave the domain through the " << (pol == FacePolicy::Stop ? "stop" : "wall")
      << " face " << face_name(f) << " at " << position_text(x)
      << (pol == FacePolicy::Wall ? " (a leak through a wall: check the wall layers and dr)" : "");
    throw GuardFailure(o.str(), step, ps.id[i]);
  }
  return leaving;
}

/// A fluid particle's new position x, before it is committed: the wall constraint (counted in
/// `constrained`, the corrected position queued in `fixes`), a finite check (GuardFailure),
/// and the face policies (true: it left through an open face).
inline bool settle_position(const Settings& s, const ParticleSet& ps, const std::uint32_t* slots,
                            std::size_t i, Vec3& x, Vec3& u, std::int64_t step, double time,
                            std::vector<std::pair<std::size_t, Vec3>>& fixes,
                            std::int64_t& constrained) {
  if (constrain_to_walls(slots, ps.position.data(), ps.normal.data(), ps.flags.data(), s.dr, x, u)) {
    fixes.push_back({i, x});
    ++constrained;
  }
  if (!x.allFinite()) {
    std::ostringstream o;
    o << "step " << step << ", t = " << time << " s: fluid particle " << ps.id[i]
      << " got a non-finite position";
    throw GuardFailure(o.str(), step, ps.id[i]);
  }
  return leaves_domain(s.domain, s.dr, ps, i, x, step, time);
}

/// A variable time step below the floor (solver.dt_min, else 1e-3 of the first step) means the
/// flow is blowing up: GuardFailure. `state` says what the scheme saw (e.g. "max |u| = 3 m/s").
inline void check_time_step(const Settings& s, const SimState& st, const StepInfo& info,
                            const std::string& state) {
  if (s.time.dt_fixed > 0) return;
  const double floor = s.time.dt_min > 0 ? s.time.dt_min
                       : st.dt_first > 0  ? 1e-3 * st.dt_first
                                          : 0;
  if (info.dt >= floor && std::isfinite(info.dt)) return;
  std::ostringstream o;
  o << "step " << st.step << ", t = " << st.time << " s: the time step " << info.dt
    << " s fell below the floor " << floor << " s (limit: " << info.dt_limit << "; " << state
    << "): the flow is blowing up";
  throw GuardFailure(o.str(), st.step, 0);
}

/// Sorts the particles into the grid's canonical order; a particle outside the grid's box is
/// an internal error (the schemes delete at open faces and refuse every other exit).
inline void sort_or_fail(spatial::CellGrid& grid, ParticleSet& ps, std::int64_t step,
                         std::span<double> scratch = {}) {
  const auto sorted = spatial::sort_particles(grid, ps, false, scratch);
  if (!sorted.outside_ids.empty())
    throw GuardFailure("step " + std::to_string(step) + ": particle " +
                           std::to_string(sorted.outside_ids.front()) +
                           " is outside the solver's box (internal error)",
                       step, sorted.outside_ids.front());
}

/// The end of a committed step: the open-face and outflow deletions counted (with their mass), the clock advanced by dt.
inline void finish_step(SimState& st, StepInfo& info, std::size_t deleted, double deleted_mass,
                        double dt) {
  info.deleted += static_cast<std::int64_t>(deleted);
  info.deleted_mass += deleted_mass;
  st.counters.deleted_open += static_cast<std::int64_t>(deleted);
  st.counters.deleted_mass += deleted_mass;
  st.counters.constrained += info.constrained;
  if (st.step == 0 || st.dt_first == 0) st.dt_first = dt;
  st.dt = dt;
  st.time += dt;
  st.step += 1;
}

/// Deletes the particles at the (ascending) indices `leaving`; the rest keep their order.
/// keep is work storage and holds the kept indices on return (for side arrays).
inline void delete_particles(ParticleSet& ps, const std::vector<std::size_t>& leaving,
                             std::vector<std::size_t>& keep, std::span<double> scratch = {}) {
  keep.clear();
  std::size_t next = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (next < leaving.size() && leaving[next] == i) {
      ++next;
      continue;
    }
    keep.push_back(i);
  }
  ps.permute(keep, scratch);
}

}  // namespace sphworks::solver::detail
