// sph-solve's run: inputs, the time loop, outputs, guards, checkpoints and restart.
#include "sphworks/solver/run.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/core/log.hpp"
#include "sphworks/core/progress.hpp"
#include "sphworks/core/version.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/io/checkpoint_file.hpp"
#include "sphworks/io/collective_file.hpp"
#include "sphworks/io/csv_series.hpp"
#include "sphworks/io/particle_file.hpp"
#include "sphworks/io/surface_file.hpp"
#include "sphworks/io/xdmf.hpp"
#include "sphworks/solver/body_forces.hpp"
#include "sphworks/solver/distribution.hpp"
#include "sphworks/solver/inflow.hpp"
#include "sphworks/solver/probes.hpp"
#include "sphworks/solver/scheme.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <sstream>

#include <mpi.h>

namespace sphworks::solver {

namespace fs = std::filesystem;

namespace {

// Resident memory of this process from /proc/self/status (Linux): "VmHWM:" the peak, "VmRSS:"
// now; bytes, 0 if unknown.
double memory_bytes(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(key, 0) == 0) return 1024.0 * std::stod(line.substr(std::strlen(key)));
  return 0;
}

std::string snapshot_name(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "snap_%06d.h5", index);
  return buf;
}

// Everything the loop keeps besides the particles, saved in every checkpoint.
struct LoopState {
  std::int64_t next_output = 0;       // index of the next snapshot
  double next_probe_time = 0;         // s
  std::vector<io::XdmfSnapshot> snapshots;
};

io::CheckpointState to_checkpoint(const SimState& st, const LoopState& ls, const Settings& s,
                                  const Inflow* inflow) {
  io::CheckpointState c;
  c.reals["time"] = st.time;
  c.reals["dt"] = st.dt;
  c.reals["dt_first"] = st.dt_first;
  c.reals["c0"] = st.c0;
  c.reals["hydrostatic_level"] = st.hydrostatic_level;
  c.reals["accel_prev"] = st.accel_prev;
  c.reals["next_probe_time"] = ls.next_probe_time;
  c.reals["h"] = s.h();
  c.integers["step"] = st.step;
  c.integers["deleted_open"] = st.counters.deleted_open;
  c.integers["shepard"] = st.counters.shepard;
  c.integers["constrained"] = st.counters.constrained;
  c.integers["entered"] = st.counters.entered;
  c.reals["entered_mass"] = st.counters.entered_mass;
  c.reals["deleted_mass"] = st.counters.deleted_mass;
  if (inflow) inflow->save(c);
  c.integers["next_output"] = ls.next_output;
  c.strings["kernel"] = std::string(sph::kernel_name(s.physics.kernel));
  c.strings["preset"] = s.physics.preset;
  std::vector<double> times, counts;
  for (const auto& snap : ls.snapshots) {
    times.push_back(snap.time);
    counts.push_back(static_cast<double>(snap.count));
  }
  c.arrays["snapshot_times"] = times;
  c.arrays["snapshot_counts"] = counts;
  return c;
}

template <class Map>
auto need(const Map& m, const std::string& key, const fs::path& file) {
  const auto it = m.find(key);
  if (it == m.end())
    throw InputError(input_message(file.string(), "/checkpoint/" + key, "missing",
                                   "the checkpoint is incomplete; restart without --restart"));
  return it->second;
}

// The checkpoint's Verlet arrays, per particle (written in the particles' row order).
const std::map<std::string, int> kVerletArrays{{"verlet_density", 1}, {"verlet_velocity", 3}};

void write_checkpoint_now(const fs::path& path, const SimState& st, const LoopState& ls,
                          const Settings& s, const Distribution* dist, const Inflow* inflow) {
  io::ParticleMetadata meta = st.meta;
  meta.time = st.time;
  meta.step = st.step;
  meta.creator = "sph-solve " + std::string(version());
  if (!dist) {
    // Verlet's t_{n-1} state, in the particles' storage order (absent: the next step is
    // Euler), written from the state's own arrays (a copy would be 32 bytes a particle more
    // at the run's peak).
    std::map<std::string, std::span<const double>> verlet;
    if (!st.density_prev.empty()) {
      verlet["verlet_density"] = st.density_prev;
      verlet["verlet_velocity"] = {st.velocity_prev.data()->data(), 3 * st.velocity_prev.size()};
    }
    io::write_checkpoint(path, st.particles, meta, to_checkpoint(st, ls, s, inflow), verlet);
    return;
  }
  // Across ranks: the owned rows of every rank, with their Verlet state, in one file.
  const std::vector<std::size_t> rows = dist->owned_rows(st.particles.size());
  ParticleSet owned = st.particles;
  owned.permute(rows);
  std::map<std::string, std::vector<double>> arrays;
  const bool verlet = !st.density_prev.empty();
  if (verlet) {
    auto& d = arrays["verlet_density"];
    auto& u = arrays["verlet_velocity"];
    for (std::size_t i : rows) {
      d.push_back(st.density_prev[i]);
      for (int k = 0; k < 3; ++k) u.push_back(st.velocity_prev[i][k]);
    }
  }
  io::write_checkpoint_collective(dist->comm(), path, owned, meta,
                                  to_checkpoint(st, ls, s, inflow), arrays,
                                  verlet ? kVerletArrays : std::map<std::string, int>{});
}

// A fresh run in a folder that holds an earlier one (refused before, unless --overwrite):
// only the files this program writes are removed, after the inputs were read and checked.
void prepare_output_dir(const fs::path& out) {
  if (fs::exists(out)) {
    for (const auto& e : fs::directory_iterator(out)) {
      const std::string n = e.path().filename().string();
      const bool ours = (n.rfind("snap_", 0) == 0 && e.path().extension() == ".h5") ||
                        n == "particles.xmf" || n == "probes.csv" || n == "forces.csv" ||
                        n == "ppe.csv" || n == "mass.csv" || n == "checkpoint.h5";
      if (ours) fs::remove(e.path());
    }
  }
  fs::create_directories(out);
}

}  // namespace

RunSummary run_solver(const io::CaseConfig& cfg, const RunOptions& opt, Log& main_log) {
  const double memory_at_start = memory_bytes("VmRSS:");
  // Across MPI ranks (mpiexec -n N, N > 1): every rank runs this; rank 0 logs and writes the
  // CSV series and the XDMF index, the particle files are written collectively.
  int mpi_ready = 0, rank = 0, ranks = 1;
  MPI_Initialized(&mpi_ready);
  if (mpi_ready) {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  }
  const bool par = ranks > 1;
  std::ostream silent(nullptr);
  Log quiet_log(silent, LogLevel::Error);
  Log& log = rank == 0 ? main_log : quiet_log;
  const fs::path dir = opt.run_dir, out = dir / "out";
  const fs::path ckpt_path = out / "checkpoint.h5";
  const fs::path fluid_path = dir / "fluid.h5", walls_path = dir / "walls.h5",
                 surfaces_path = dir / "surfaces.h5";

  if (!opt.restart && !opt.overwrite && fs::exists(out) && !fs::is_empty(out))
    throw InputError(input_message(out.string(), "", "already holds the output of a run",
                                   "continue it with --restart, replace it with --overwrite, "
                                   "or give another --run-dir"));
  if (par) MPI_Barrier(MPI_COMM_WORLD);  // every rank looked before rank 0 writes anything
  SimState st;
  LoopState ls;
  std::optional<io::CheckpointFile> ckpt;
  if (opt.restart) {
    if (!fs::exists(ckpt_path))
      throw InputError(input_message(ckpt_path.string(), "", "no checkpoint to restart from",
                                     "run without --restart first"));
    std::map<std::string, std::vector<double>> verlet;
    if (par) {
      ckpt = io::read_checkpoint_slice(MPI_COMM_WORLD, ckpt_path, kVerletArrays, &verlet);
      for (auto& [name, v] : verlet) ckpt->state.arrays[name] = std::move(v);
    } else {
      ckpt = io::read_checkpoint(ckpt_path);
    }
    st.particles = std::move(ckpt->particles.particles);
    st.meta = ckpt->particles.meta;
  } else {
    if (!fs::exists(fluid_path))
      throw InputError(input_message(fluid_path.string(), "", "not found",
                                     "run sph-mesh2particles and sph-wall on the case first (same "
                                     "--variant and --set), or give --run-dir"));
    // Across ranks each rank reads an even slice of each file; the first step moves every
    // particle to its owner.
    const auto read = [&](const fs::path& p) {
      return par ? io::read_particle_file_slice(MPI_COMM_WORLD, p) : io::read_particle_file(p);
    };
    auto fluid = read(fluid_path);
    st.particles = std::move(fluid.particles);
    st.meta = fluid.meta;
    if (fs::exists(walls_path)) {
      auto walls = read(walls_path);
      st.particles.append(walls.particles);
      st.meta.next_id = std::max(st.meta.next_id, walls.meta.next_id);
    } else {
      log.warn("no ", walls_path.string(), ": running without wall particles");
    }
    st.meta.time = 0;
    st.meta.step = 0;
  }

  // The domain defaults to the bounding box of the solid surfaces (else of the particles).
  std::vector<std::string> body_names;
  Vec3 bb_min = Vec3::Constant(std::numeric_limits<double>::infinity()), bb_max = -bb_min;
  if (fs::exists(surfaces_path)) {
    const auto surfaces = io::read_surface_file(surfaces_path);
    for (const auto& b : surfaces.bodies) {
      body_names.push_back(b.name);
      for (const Vec3& v : b.mesh.vertices) {
        bb_min = bb_min.cwiseMin(v);
        bb_max = bb_max.cwiseMax(v);
      }
    }
  }
  if (!bb_min.allFinite()) {
    for (const Vec3& x : st.particles.position) {
      bb_min = bb_min.cwiseMin(x);
      bb_max = bb_max.cwiseMax(x);
    }
    if (par) {
      MPI_Allreduce(MPI_IN_PLACE, bb_min.data(), 3, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
      MPI_Allreduce(MPI_IN_PLACE, bb_max.data(), 3, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    }
  }

  const Settings s = resolve_settings(cfg, bb_min, bb_max, st.meta.local_origin);
  if (st.meta.dr > 0 && std::abs(st.meta.dr - s.dr) > 1e-12 * s.dr)
    throw InputError(input_message(cfg.file().string(), "lattice.dr",
                                   "the case says " + std::to_string(s.dr) + " m but " +
                                       fluid_path.string() + " was made with " +
                                       std::to_string(st.meta.dr) + " m",
                                   "re-run sph-mesh2particles and sph-wall with this case"));
  std::optional<Distribution> dist_storage;
  if (par) {
    dist_storage.emplace(MPI_COMM_WORLD, s, st);
    dist_storage->set_log(&log);
  }
  Distribution* const dist = dist_storage ? &*dist_storage : nullptr;
  // Particle counts over every rank's owned particles (between steps a rank holds no ghost):
  // all of them, the fluid (inflow buffers not counted), the inflow buffers.
  enum class Count { All, Fluid, Buffer };
  const auto count_all = [&](Count what) {
    std::int64_t c = 0;
    const ParticleSet& ps = st.particles;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (dist && dist->holds_ghosts() && dist->is_ghost(i)) continue;
      const bool fluid = ps.kind[i] == Kind::Fluid, buffer = Inflow::is_buffer(ps, i);
      c += what == Count::All || (what == Count::Fluid && fluid && !buffer) ||
           (what == Count::Buffer && buffer);
    }
    return dist ? dist->sum(c) : c;
  };
  const std::unique_ptr<Scheme> scheme_ptr = make_scheme(s, st, dist);
  Scheme& scheme = *scheme_ptr;
  // Inflow zones (docs/open-boundaries.md): the same settings on every rank, so any input
  // error is thrown alike everywhere.
  std::optional<Inflow> inflow_storage;
  if (!s.inflows.empty()) {
    try {
      inflow_storage.emplace(s, cfg.vec3("lattice.origin"));
    } catch (const InputError& e) {
      if (dist) throw Collective<InputError>(e.what());
      throw;
    }
  }
  Inflow* const inflow = inflow_storage ? &*inflow_storage : nullptr;
  const int num_bodies = scheme.num_bodies();
  for (int b = static_cast<int>(body_names.size()); b < num_bodies; ++b)
    body_names.push_back("body" + std::to_string(b));
  body_names.resize(num_bodies);
  if (ckpt) {
    const auto& c = ckpt->state;
    st.time = need(c.reals, "time", ckpt_path);
    st.dt = need(c.reals, "dt", ckpt_path);
    st.dt_first = need(c.reals, "dt_first", ckpt_path);
    st.c0 = need(c.reals, "c0", ckpt_path);
    st.hydrostatic_level = need(c.reals, "hydrostatic_level", ckpt_path);
    if (const auto it = c.reals.find("accel_prev"); it != c.reals.end()) st.accel_prev = it->second;
    st.step = need(c.integers, "step", ckpt_path);
    st.counters.deleted_open = need(c.integers, "deleted_open", ckpt_path);
    st.counters.shepard = need(c.integers, "shepard", ckpt_path);
    st.counters.constrained = need(c.integers, "constrained", ckpt_path);
    if (const auto it = c.integers.find("entered"); it != c.integers.end()) st.counters.entered = it->second;
    if (const auto it = c.reals.find("entered_mass"); it != c.reals.end()) st.counters.entered_mass = it->second;
    if (const auto it = c.reals.find("deleted_mass"); it != c.reals.end()) st.counters.deleted_mass = it->second;
    if (inflow) inflow->load(c, ckpt_path.string());
    ls.next_output = need(c.integers, "next_output", ckpt_path);
    ls.next_probe_time = need(c.reals, "next_probe_time", ckpt_path);
    const std::string kernel = need(c.strings, "kernel", ckpt_path);
    const double h = need(c.reals, "h", ckpt_path);
    if (kernel != sph::kernel_name(s.physics.kernel) || std::abs(h - s.h()) > 1e-12 * h)
      throw InputError(input_message(
          ckpt_path.string(), "/checkpoint", "written with the " + kernel + " kernel, h = " +
                                                 std::to_string(h) + " m, the case now says " +
                                                 std::string(sph::kernel_name(s.physics.kernel)) +
                                                 ", h = " + std::to_string(s.h()) + " m",
          "restart with the case and preset the run was started with"));
    const auto times = need(c.arrays, "snapshot_times", ckpt_path);
    const auto counts = need(c.arrays, "snapshot_counts", ckpt_path);
    for (std::size_t i = 0; i < times.size() && i < counts.size(); ++i)
      ls.snapshots.push_back({snapshot_name(static_cast<int>(i)), times[i],
                              static_cast<std::uint64_t>(counts[i]), s.output.fields});
    if (const auto it = c.arrays.find("verlet_density"); it != c.arrays.end()) {
      const auto u = need(c.arrays, "verlet_velocity", ckpt_path);
      const std::size_t n = st.particles.size();
      if (it->second.size() != n || u.size() != 3 * n)
        throw InputError(input_message(ckpt_path.string(), "/checkpoint/verlet_density",
                                       "does not hold one entry per particle",
                                       "the checkpoint is damaged; restart without --restart"));
      st.density_prev = it->second;
      st.velocity_prev.resize(n);
      for (std::size_t i = 0; i < n; ++i) st.velocity_prev[i] = Vec3(u[3 * i], u[3 * i + 1], u[3 * i + 2]);
    }
    log.info("restart from ", ckpt_path.string(), " at step ", st.step, ", t = ", st.time, " s");
  } else {
    if (inflow) {  // before anything is written
      if (dist) dist->agree([&] { inflow->check_buffers_free(st.particles); });
      else inflow->check_buffers_free(st.particles);
    }
    if (rank == 0) prepare_output_dir(out);
    if (par) MPI_Barrier(MPI_COMM_WORLD);
    if (inflow) inflow->create_initial(st, dist);
    scheme.initialise(st, log);
    if (inflow) inflow->settle_initial(st);
  }
  if (inflow)
    for (const InflowZone& z : inflow->zones())
      log.info("inflow ", z.spec->name, ": ", z.points.size(), " lattice points (", z.lattice_area,
               " m^2 of a ", z.polygon_area, " m^2 polygon), normal (", z.normal.transpose(),
               "), ", z.layers, " buffer layers, level ", z.level, " m, ",
               z.spec->type == InflowType::Head ? "head kept by the inflow velocity"
                                                : "velocity " + std::to_string(z.velocity) +
                                                      " m/s at t = " + std::to_string(st.time) +
                                                      " s");
  for (const OutflowSpec& o : s.domain.outflows)
    log.info("outflow ", o.name, ": fluid deleted ",
             o.inlet ? "behind the inlet polygon" : o.box ? "inside a box" : "past a plane");
  log.info(describe(s));

  const std::int64_t nall = count_all(Count::All), nfluid = count_all(Count::Fluid),
                     nbuffer = count_all(Count::Buffer);
  log.info(nall, " particles (", nfluid, " fluid, ",
           nbuffer > 0 ? std::to_string(nbuffer) + " in inflow buffers, " : std::string(),
           nall - nfluid - nbuffer, " wall and fictitious), ", s.probes.size(), " probes, ", num_bodies, " bodies",
           par ? ", " + std::to_string(ranks) + " MPI ranks" : std::string());
  if (dist) log.info("decomposition: ", dist->describe());

  const ProbeSampler sampler(s.probes, s.physics.kernel, s.h(), s.dr);
  const std::optional<std::int64_t> resume =
      ckpt ? std::optional<std::int64_t>(st.step - 1) : std::nullopt;
  // Rows are written for the state at t_n before step n is taken; a restart at step n
  // rewrites from row n on.
  // The series are rank 0's.
  std::optional<io::CsvSeries> probes_csv, forces_csv;
  if (rank == 0) {
    probes_csv.emplace(out / "probes.csv", sampler.columns(), resume);
    forces_csv.emplace(out / "forces.csv", body_force_columns(body_names), resume);
  }
  // ISPH: the pressure Poisson solve of every step (docs/isph.md "ppe.csv").
  std::optional<io::CsvSeries> ppe_csv;
  if (s.scheme == SchemeName::Isph && rank == 0)
    ppe_csv.emplace(out / "ppe.csv",
                    std::vector<std::string>{"dt [s]", "iterations", "relative_residual",
                                             "setup [s]", "solve [s]", "rows", "dirichlet_rows",
                                             "dt D(u*) [-]", "dt D(u) [-]"},
                    resume);

  // The mass balance at every snapshot (docs/open-boundaries.md "mass.csv"): the fluid inside
  // equals the fluid at t = 0 plus what entered minus what left, in particles exactly.
  std::optional<io::CsvSeries> mass_csv;
  if (rank == 0) {
    std::vector<std::string> cols{"fluid [-]", "entered [-]", "left [-]", "buffer [-]",
                                  "fluid [kg]", "entered [kg]", "left [kg]"};
    if (inflow)
      for (const InflowZone& z : inflow->zones()) {
        cols.push_back(z.spec->name + " velocity [m/s]");
        cols.push_back(z.spec->name + " discharge [m^3/s]");
        if (z.spec->type == InflowType::Head) cols.push_back(z.spec->name + " level [m]");
      }
    // Its rows belong to the snapshots: when the checkpoint's state already has its snapshot
    // (a run that ended there), that row is kept, as the snapshot is.
    std::optional<std::int64_t> keep = resume;
    if (resume && !ls.snapshots.empty() &&
        std::abs(ls.snapshots.back().time - st.time) <= 1e-9 * std::max(s.output.interval, 1e-6))
      keep = st.step;
    mass_csv.emplace(out / "mass.csv", cols, keep);
  }
  const std::optional<ProbeSampler> level_sampler =
      inflow && !inflow->level_probes().empty()
          ? std::optional<ProbeSampler>(std::in_place, inflow->level_probes(), s.physics.kernel,
                                        s.h(), s.dr)
          : std::nullopt;

  RunSummary sum;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_progress = t0;
  RecentRate sim_rate;  // simulated seconds per wall second, for the ETA
  const double t_end = s.time.t_end;
  const double eps_t = 1e-9 * std::max(s.output.interval, 1e-6);
  std::uint64_t particle_steps = 0;
  const double time_start = st.time;

  auto write_snapshot = [&] {
    const std::string name = snapshot_name(static_cast<int>(ls.next_output));
    io::ParticleMetadata meta = st.meta;
    meta.time = st.time;
    meta.step = st.step;
    meta.creator = "sph-solve " + std::string(version());
    std::uint64_t count = st.particles.size();
    if (dist) {
      ParticleSet owned = st.particles;
      owned.permute(dist->owned_rows(st.particles.size()));
      io::write_particle_file_collective(dist->comm(), out / name, owned, meta,
                                         s.output.compression, s.output.fields);
      count = static_cast<std::uint64_t>(dist->sum(static_cast<std::int64_t>(owned.size())));
    } else {
      io::write_particle_file(out / name, st.particles, meta, s.output.compression,
                              s.output.fields);
    }
    ls.snapshots.push_back({name, st.time, count, s.output.fields});
    // The mass balance of the same state: fluid and buffer counts and the fluid's mass over
    // the owned particles, in one pass and one reduction.
    std::vector<double> inside{0, 0, 0};  // fluid [-], buffer [-], fluid [kg]
    for (std::size_t i = 0; i < st.particles.size(); ++i) {
      if (st.particles.kind[i] != Kind::Fluid || (dist && dist->is_ghost(i))) continue;
      const bool buffer = Inflow::is_buffer(st.particles, i);
      inside[buffer ? 1 : 0] += 1;
      if (!buffer) inside[2] += st.particles.mass[i];
    }
    if (dist) dist->sum(inside);
    std::vector<double> row{inside[0], double(st.counters.entered),
                            double(st.counters.deleted_open), inside[1],
                            inside[2], st.counters.entered_mass, st.counters.deleted_mass};
    if (inflow)
      for (const InflowZone& z : inflow->zones()) {
        row.push_back(z.velocity);
        row.push_back(z.discharge());
        if (z.spec->type == InflowType::Head) row.push_back(z.measured);
      }
    if (mass_csv) mass_csv->add_row(st.step, st.time, row);
    if (rank == 0) io::write_xdmf_series(out / "particles.xmf", ls.snapshots);
    ++ls.next_output;
    ++sum.snapshots;
  };
  auto flush_all = [&] {
    if (probes_csv) probes_csv->flush();
    if (forces_csv) forces_csv->flush();
    if (ppe_csv) ppe_csv->flush();
    if (mass_csv) mass_csv->flush();
  };
  // Across ranks each point is evaluated by its owner and the parts summed (exact).
  auto sample_with = [&](const ProbeSampler& probes) {
    if (!dist) return probes.sample(st.particles, scheme.grid());
    std::vector<double> part = probes.partial(
        st.particles, scheme.grid(), [&](const Vec3& p) { return dist->owns_point(p); });
    dist->sum(part);
    return probes.finish(part);
  };
  std::int64_t particles_now = nall;

  for (;;) {
    scheme.prepare(st);
    if (level_sampler) inflow->measure(sample_with(*level_sampler));
    if (st.time >= ls.next_output * s.output.interval - eps_t) write_snapshot();
    const bool probe_due = st.time >= ls.next_probe_time - eps_t;
    if (probe_due) {
      const std::vector<double> row = sample_with(sampler);
      if (probes_csv) probes_csv->add_row(st.step, st.time, row);
      ls.next_probe_time = s.output.probe_interval > 0
                               ? (std::floor(st.time / s.output.probe_interval + 1e-9) + 1) *
                                     s.output.probe_interval
                               : st.time;
    }
    const bool done = st.time >= t_end - eps_t || (opt.until_step > 0 && st.step >= opt.until_step);
    // A stop request is agreed on by every rank (one reduction per step), so that all stop
    // after the same step and write one consistent checkpoint.
    const int signal_now = opt.stop_signal ? static_cast<int>(*opt.stop_signal) : 0;
    const bool stop = dist ? dist->any(signal_now != 0) : signal_now != 0;
    if (done || stop) {
      if (!done) {
        sum.stopped_by_signal = signal_now != 0 ? signal_now : SIGTERM;
        log.info("stopping at step ", st.step, ", t = ", st.time, " s on request (signal ",
                 sum.stopped_by_signal, "); writing the checkpoint");
      }
      break;
    }

    const std::int64_t step_n = st.step;
    const double time_n = st.time;
    StepInfo info;
    try {
      info = scheme.advance(st);
    } catch (const GuardFailure& g) {
      flush_all();
      write_checkpoint_now(ckpt_path, st, ls, s, dist, inflow);
      const std::string m = std::string(g.what()) + "; the last good state (step " +
                            std::to_string(st.step) + ") is in " + ckpt_path.string();
      if (dist) throw Collective<Error>(m);  // every rank agreed on the guard
      throw Error(m);
    }
    if (probe_due) {
      std::vector<double> row;
      for (const Vec3& v : scheme.body_forces()) row.insert(row.end(), {v.x(), v.y(), v.z()});
      if (forces_csv) forces_csv->add_row(step_n, time_n, row);
    }
    if (ppe_csv) {
      const std::vector<double> row{info.dt, double(info.ppe_iterations), info.ppe_residual,
                                    info.ppe_setup_seconds, info.ppe_solve_seconds,
                                    double(info.ppe_rows), double(info.ppe_surface),
                                    info.ppe_divergence_in, info.ppe_divergence_out};
      ppe_csv->add_row(step_n, time_n, row);
    }
    if (info.deleted > 0)
      log.info("step ", step_n, ": ", info.deleted, " fluid particles left through ",
               s.domain.outflows.empty() ? "open faces" : "outflow zones and open faces");
    particles_now -= info.deleted;  // over every rank (finish_step counts them all)
    if (inflow) {
      double mass_in = 0;
      const std::int64_t before = inflow->created_particles();
      st.counters.entered += inflow->after_step(st, info.dt, dist, mass_in);
      st.counters.entered_mass += mass_in;
      particles_now += inflow->created_particles() - before;
    }
    particle_steps += static_cast<std::uint64_t>(particles_now);
    ++sum.steps;

    if (s.output.checkpoint_every > 0 && st.step % s.output.checkpoint_every == 0) {
      flush_all();
      write_checkpoint_now(ckpt_path, st, ls, s, dist, inflow);
    }
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_progress).count();
    if (since >= s.output.progress_interval) {
      last_progress = now;
      const double wall = std::chrono::duration<double>(now - t0).count();
      const double rate = particle_steps / wall;
      const double done_frac = st.time / t_end;
      sim_rate.add(st.time - time_start, wall);
      const double eta = sim_rate.eta(t_end - st.time);
      std::ostringstream o;
      o.precision(4);
      o << "step " << st.step << ", t = " << st.time << " s of " << t_end << " s ("
        << 100 * done_frac << "%), dt = " << info.dt << " s (" << info.dt_limit << "), "
        << rate << " particle-steps/s, max |u| " << info.max_speed << " m/s, ";
      if (info.ppe_iterations >= 0)
        o << "PPE " << info.ppe_iterations << " iterations (residual " << info.ppe_residual
          << "), ";
      o << "ETA "
        << format_duration(eta);
      log.info(o.str());
      flush_all();
    }
  }
  flush_all();
  write_checkpoint_now(ckpt_path, st, ls, s, dist, inflow);

  sum.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sum.last_step = st.step;
  sum.time = st.time;
  sum.particles = static_cast<std::size_t>(count_all(Count::All));
  sum.fluid = static_cast<std::size_t>(count_all(Count::Fluid));
  sum.ranks = ranks;
  if (dist) {
    const auto& hs = dist->halo_stats();
    sum.migrated = static_cast<std::uint64_t>(dist->sum(static_cast<std::int64_t>(hs.migrated)));
    sum.fluid_ghosts = static_cast<std::uint64_t>(dist->sum(static_cast<std::int64_t>(hs.max_fluid_ghosts)));
    std::int64_t fl = 0;  // owned (the storage may hold ghosts after the last prepare)
    for (std::size_t i = 0; i < st.particles.size(); ++i)
      fl += st.particles.kind[i] == Kind::Fluid && !dist->is_ghost(i);
    sum.min_fluid_owned = static_cast<std::uint64_t>(-dist->max(-static_cast<double>(fl)));
    sum.rebalances = dist->balance_stats().rebalances;
    sum.worst_after_rebalance = dist->balance_stats().worst_after_rebalance;
    log.info("across ", ranks, " ranks: ", sum.migrated, " migrations, ", sum.fluid_ghosts,
             " fluid ghosts (most per rank, summed), at least ", sum.min_fluid_owned,
             " fluid particles per rank, ", sum.rebalances,
             " rebalances (worst modelled max/mean after one ", sum.worst_after_rebalance, ")");
    // Per step and rank (docs/scaling.md): mean and largest over the ranks.
    const double steps = std::max<double>(1.0, static_cast<double>(sum.steps));
    std::vector<double> per{hs.bytes_sent / steps, hs.mpi_seconds / steps, hs.seconds / steps,
                            static_cast<double>(hs.ghosts)};
    std::vector<double> mean = per;
    dist->sum(mean);
    for (double& v : mean) v /= ranks;
    std::vector<double> top(per.size());
    for (std::size_t k = 0; k < per.size(); ++k) top[k] = dist->max(per[k]);
    log.info("halo per step and rank (mean / largest): ", mean[0] / 1024.0, " / ", top[0] / 1024.0,
             " KiB sent, ", 1e3 * mean[1], " / ", 1e3 * top[1], " ms in MPI calls, ",
             1e3 * mean[2], " / ", 1e3 * top[2], " ms in the halo (packing and sorting included), ",
             mean[3], " / ", top[3], " ghosts");
  }
  sum.deleted_open = st.counters.deleted_open;
  sum.constrained = st.counters.constrained;
  sum.particle_steps_per_second = sum.wall_seconds > 0 ? particle_steps / sum.wall_seconds : 0;
  const double peak = memory_bytes("VmHWM:");
  sum.peak_memory_bytes = peak > memory_at_start ? peak - memory_at_start : 0;
  return sum;
}

}  // namespace sphworks::solver
