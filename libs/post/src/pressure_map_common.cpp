// What the pressure maps, the discharge and the jet share: the interpolation kernel from the
// case, snapshots with absent fields filled from the run's inputs, ParaView collections.
#include "sphworks/post/pressure_map.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/io/atomic_file.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/io/surface_file.hpp"
#include "sphworks/solver/settings.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numeric>

namespace sphworks::post {
namespace fs = std::filesystem;

PostContext load_post_context(const CaseOptions& o, const fs::path& run_dir, Log& log) {
  PostContext c;
  if (!o.case_file.empty()) {
    c.config = std::make_shared<const io::CaseConfig>(
        io::CaseConfig::load(o.case_file, o.variant, o.sets));
    // The settings' default domain: the geometry's bounding box, as sph-solve takes it.
    Vec3 lo = Vec3::Zero(), hi = Vec3::Ones();
    const fs::path sp = run_dir / "surfaces.h5";
    if (fs::exists(sp)) {
      const auto s = io::read_surface_file(sp);
      c.domain_frame = s.local_origin;
      lo = Vec3::Constant(std::numeric_limits<double>::infinity());
      hi = -lo;
      for (const auto& b : s.bodies)
        for (const Vec3& v : b.mesh.vertices) {
          lo = lo.cwiseMin(v);
          hi = hi.cwiseMax(v);
        }
      if (!lo.allFinite()) lo = Vec3::Zero(), hi = Vec3::Ones();
    }
    const solver::Settings s = solver::resolve_settings(*c.config, lo, hi, c.domain_frame);
    c.interpolation = {s.physics.kernel, s.physics.alpha};
    for (int a = 0; a < 3; ++a) c.periodic.axes[a] = s.domain.periodic(a);
    c.periodic.lo = s.domain.min;
    c.periodic.hi = s.domain.max;
  } else if (o.interpolates && (o.kernel.empty() || o.alpha == 0)) {
    log.info("no --case: interpolating with the recommended preset's kernel unless --kernel "
             "and --alpha say otherwise");
  }
  if (!o.kernel.empty()) {
    const auto k = sph::parse_kernel_name(o.kernel);
    if (!k)
      throw InputError("sph-post: --kernel '" + o.kernel +
                       "' is no kernel; give quartic, cubic or wendland");
    c.interpolation.kernel = *k;
  }
  if (o.alpha != 0) {
    if (!(o.alpha > 0) || !std::isfinite(o.alpha))
      throw InputError("sph-post: --alpha must be a positive number (h = alpha dr)");
    c.interpolation.alpha = o.alpha;
  }
  if (o.interpolates)
    log.info("interpolation kernel ", sph::kernel_name(c.interpolation.kernel), ", h = ",
             c.interpolation.alpha, " dr");
  return c;
}

namespace {

bool absent(const io::ParticleFile& f, const char* field) {
  return std::find(f.absent_fields.begin(), f.absent_fields.end(), field) !=
         f.absent_fields.end();
}

std::string refuse_fix(const char* field) {
  return std::string("add \"") + field +
         "\" to output.fields in the case and re-run sph-solve";
}

// ids sorted with a permutation applied to the parallel arrays.
std::vector<std::size_t> order_by_id(const std::vector<std::uint64_t>& id) {
  std::vector<std::size_t> o(id.size());
  std::iota(o.begin(), o.end(), std::size_t{0});
  std::sort(o.begin(), o.end(), [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
  return o;
}

// Index of `id` in the sorted `ids`, or -1.
long find_id(const std::vector<std::uint64_t>& ids, std::uint64_t id) {
  const auto it = std::lower_bound(ids.begin(), ids.end(), id);
  return it != ids.end() && *it == id ? static_cast<long>(it - ids.begin()) : -1;
}

}  // namespace

SnapshotReader::SnapshotReader(fs::path run_dir, Vec3 frame_origin, FieldNeeds needs)
    : run_dir_(std::move(run_dir)), frame_origin_(std::move(frame_origin)), needs_(std::move(needs)) {}

void SnapshotReader::load_walls() {
  if (walls_loaded_) return;
  walls_loaded_ = true;
  const fs::path p = run_dir_ / "walls.h5";
  if (!fs::exists(p)) return;
  const auto w = io::read_particle_file(p);
  const auto o = order_by_id(w.particles.id);
  const bool vol = !absent(w, "volume"), body = !absent(w, "body"), nrm = !absent(w, "normal");
  for (std::size_t i : o) {
    wall_ids_.push_back(w.particles.id[i]);
    wall_body_.push_back(body ? w.particles.body[i] : -1);
    wall_volume_.push_back(vol ? w.particles.volume[i] : 0.0);
    wall_normal_.push_back(nrm ? w.particles.normal[i] : Vec3::Zero());
  }
}

void SnapshotReader::load_fluid() {
  if (fluid_loaded_) return;
  fluid_loaded_ = true;
  const fs::path p = run_dir_ / "fluid.h5";
  if (!fs::exists(p)) return;
  const auto f = io::read_particle_file(p);
  if (absent(f, "mass")) return;
  const auto o = order_by_id(f.particles.id);
  for (std::size_t i : o) {
    if (f.particles.kind[i] != Kind::Fluid) continue;
    fluid_ids_.push_back(f.particles.id[i]);
    fluid_mass_.push_back(f.particles.mass[i]);
  }
  // One mass for every particle (the lattice): particles born later (inflow) get it too.
  const auto [lo, hi] = std::minmax_element(fluid_mass_.begin(), fluid_mass_.end());
  fluid_uniform_ = !fluid_mass_.empty() && *lo == *hi && *lo > 0;
}

SnapshotData SnapshotReader::read(const fs::path& snapshot) {
  SnapshotData d;
  d.file = io::read_particle_file(snapshot);
  auto& f = d.file;
  auto& ps = f.particles;
  const std::string name = snapshot.string();
  const std::string who = "sph-post " + needs_.command;
  auto require = [&](bool needed, const char* field) {
    if (needed && absent(f, field))
      throw InputError(input_message(name, std::string("dataset '") + field + "'",
                                     "not in this snapshot, which " + who + " needs",
                                     refuse_fix(field)));
  };
  require(needs_.pressure, "pressure");
  require(needs_.velocity, "velocity");
  require(needs_.density, "density");

  // Wall bodies and volumes: fixed particles, so walls.h5 still holds them.
  const bool need_body = needs_.wall_body && absent(f, "body");
  d.has_volume = !absent(f, "volume");
  d.has_normal = !absent(f, "normal");
  if (need_body || !d.has_volume || !d.has_normal) {
    load_walls();
    bool all_found = true;
    bool volumes_found = !wall_volume_.empty(), normals_found = !wall_normal_.empty();
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.kind[i] != Kind::Wall) continue;
      const long k = find_id(wall_ids_, ps.id[i]);
      if (k < 0) {
        all_found = false;
        volumes_found = normals_found = false;
        continue;
      }
      if (need_body) ps.body[i] = wall_body_[k];
      if (!d.has_volume) {
        ps.volume[i] = wall_volume_[k];
        volumes_found = volumes_found && wall_volume_[k] > 0;
      }
      if (!d.has_normal) {
        ps.normal[i] = wall_normal_[k];
        normals_found = normals_found && wall_normal_[k].squaredNorm() > 0;
      }
    }
    d.has_normal = d.has_normal || normals_found;
    if (need_body && !all_found)
      throw InputError(input_message(name, "dataset 'body'",
                                     "not in this snapshot, and " +
                                         (run_dir_ / "walls.h5").string() +
                                         " does not hold every wall particle",
                                     refuse_fix("body")));
    d.has_volume = d.has_volume || volumes_found;
  }

  if (needs_.fluid_mass && absent(f, "mass")) {
    load_fluid();
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.kind[i] != Kind::Fluid) continue;
      const long k = find_id(fluid_ids_, ps.id[i]);
      if (k >= 0) {
        ps.mass[i] = fluid_mass_[k];
      } else if (fluid_uniform_) {
        ps.mass[i] = fluid_mass_.front();
      } else {
        throw InputError(input_message(name, "dataset 'mass'",
                                       "not in this snapshot, and " +
                                           (run_dir_ / "fluid.h5").string() +
                                           " gives no mass for particle id " +
                                           std::to_string(ps.id[i]),
                                       refuse_fix("mass")));
      }
    }
  }

  const Vec3 shift = f.meta.local_origin - frame_origin_;
  if (shift.squaredNorm() > 0)
    for (auto& x : ps.position) x += shift;
  return d;
}

std::string file_name_part(const std::string& name) {
  std::string s = name;
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
  return s;
}

std::string snapshot_tag(const fs::path& p) {
  const std::string stem = p.stem().string();
  return stem.rfind("snap_", 0) == 0 ? stem.substr(5) : stem;
}

void write_pvd(const fs::path& path, const std::vector<std::pair<double, std::string>>& items) {
  io::AtomicFile out(path);
  {
    std::ofstream f(out.temp_path());
    f << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
    char t[40];
    for (const auto& [time, file] : items) {
      std::snprintf(t, sizeof t, "%.17g", time);
      f << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << file
        << "\"/>\n";
    }
    f << "  </Collection>\n</VTKFile>\n";
    if (!f) throw Error(path.string() + ": cannot write the ParaView collection");
  }
  out.commit();
}

}  // namespace sphworks::post
