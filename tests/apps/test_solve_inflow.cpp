// sph-solve with open boundaries (issue 7): the mass balance of an inflow channel on 1 and 2
// ranks (particle counts, exactly, at every output, against the snapshots' own counts), with
// WCSPH and with ISPH, a restart in the middle of the inflow (bit for bit), and the refusals of
// bad inflow input.
// The case is cases/inflow-channel, cut short.
#include "sphworks/io/checkpoint_file.hpp"
#include "sphworks/io/particle_file.hpp"
#include "csv_table.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace fs = std::filesystem;
using namespace sphworks;
using sphworks::test::quote;
using sphworks::test::run;
using sphworks::test::run_stage;

namespace {

const fs::path kCase = sphworks::test::source_dir() / "cases/inflow-channel/case.toml";
const std::string kFull = " --set 'geometry.water.max=[1.1, 0.12, 0.06]'";

// The first two stages into `dir`, with `sets` (" --set k=v ...").
void prepare(const fs::path& dir, const std::string& sets = "") {
  run_stage("sph-mesh2particles", kCase, "--out-dir", dir, sets);
  run_stage("sph-wall", kCase, "--run-dir", dir, sets);
}

std::string solve(int ranks, const fs::path& dir, const std::string& args) {
  const std::string exe = quote(sphworks::test::app("sph-solve")) + " " + quote(kCase) +
                          " --run-dir " + quote(dir) + " " + args;
  if (ranks == 0) return exe;  // without mpiexec
  return "OMP_NUM_THREADS=1 " + std::string(SPHWORKS_MPIEXEC) +
         " --allow-run-as-root --oversubscribe --bind-to none -n " + std::to_string(ranks) + " " +
         exe;
}

std::map<std::uint64_t, std::size_t> index_by_id(const ParticleSet& ps) {
  std::map<std::uint64_t, std::size_t> m;
  for (std::size_t i = 0; i < ps.size(); ++i) m[ps.id[i]] = i;
  return m;
}

// The checkpoints of the 1-rank and the 2-rank run: the same particles (by id, the same flags),
// and the largest distance between the two places of one particle (infinity when they differ).
double largest_distance(const fs::path& one, const fs::path& two) {
  const auto a = io::read_checkpoint(one / "out/checkpoint.h5").particles.particles;
  const auto b = io::read_checkpoint(two / "out/checkpoint.h5").particles.particles;
  EXPECT_EQ(a.size(), b.size());
  if (a.size() != b.size()) return INFINITY;
  const auto ia = index_by_id(a);
  double worst = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const auto it = ia.find(b.id[i]);
    EXPECT_NE(it, ia.end()) << "id " << b.id[i];
    if (it == ia.end()) return INFINITY;
    worst = std::max(worst, (a.position[it->second] - b.position[i]).norm());
    EXPECT_EQ(a.flags[it->second], b.flags[i]);
  }
  return worst;
}

// mass.csv's balance at every row, and each row's fluid count against the snapshot of that
// time (fluid particles without the buffer flag). Returns the table.
sphworks::test::CsvTable check_balance(const fs::path& dir) {
  const auto t = sphworks::test::read_csv_table(dir / "out/mass.csv");
  const int fluid = t.column("fluid [-]"), in = t.column("entered [-]"),
            out = t.column("left [-]"), buffer = t.column("buffer [-]");
  EXPECT_GE(fluid, 0);
  EXPECT_GE(in, 0);
  EXPECT_GE(out, 0);
  EXPECT_GE(buffer, 0);
  EXPECT_GE(t.rows.size(), 3u);
  if (fluid < 0 || in < 0 || out < 0 || buffer < 0 || t.rows.empty()) return t;
  const double n0 = t.rows.front()[fluid];
  EXPECT_EQ(t.rows.front()[in], 0);
  EXPECT_EQ(t.rows.front()[out], 0);
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    EXPECT_EQ(row[fluid], n0 + row[in] - row[out]) << "row " << r;
    char name[32];
    std::snprintf(name, sizeof name, "snap_%06zu.h5", r);
    const auto snap = io::read_particle_file(dir / "out" / name);
    std::int64_t f = 0, b = 0;
    for (std::size_t i = 0; i < snap.particles.size(); ++i) {
      if (snap.particles.kind[i] != Kind::Fluid) continue;
      ((snap.particles.flags[i] & flag::kBuffer) ? b : f) += 1;
    }
    EXPECT_EQ(f, row[fluid]) << name;
    EXPECT_EQ(b, row[buffer]) << name;
  }
  // Water came in and went out.
  EXPECT_GT(t.rows.back()[in], 0);
  EXPECT_GT(t.rows.back()[out], 0);
  return t;
}

}  // namespace

TEST(SphSolveInflow, MassBalanceIsExactOnOneAndTwoRanks) {
  const auto one = sphworks::test::scratch_dir() / "one";
  const auto two = sphworks::test::scratch_dir() / "two";
  // The water over the whole channel at t = 0, so that some leaves within the short run.
  const std::string sets = " --set solver.t_end=0.25 --set output.interval=0.05" + kFull;
  for (const auto& d : {one, two}) prepare(d, sets);
  const auto r1 = run(solve(0, one, sets));
  ASSERT_EQ(r1.exit_code, 0) << r1.output;
  EXPECT_NE(r1.output.find("inflow inlet: 18 lattice points"), std::string::npos) << r1.output;
  const auto r2 = run(solve(2, two, sets));
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  const auto t1 = check_balance(one);
  const auto t2 = check_balance(two);
  ASSERT_EQ(t1.rows.size(), t2.rows.size());
  for (std::size_t r = 0; r < t1.rows.size(); ++r)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(t1.rows[r][c + 2], t2.rows[r][c + 2]) << r << " " << c;
  std::cout << "[ inflow ] at t = " << t1.rows.back()[1] << " s: " << t1.rows.back()[2]
            << " fluid, " << t1.rows.back()[3] << " entered, " << t1.rows.back()[4]
            << " left, " << t1.rows.back()[5] << " in the buffer (1 and 2 ranks alike)\n";
  // The same particles, with the same ids, on 2 ranks as on 1.
  const double worst = largest_distance(one, two);
  std::cout << "[ inflow ] largest distance 2 ranks vs 1: " << worst << " m\n";
  EXPECT_EQ(worst, 0.0);

  // sph-post's independent check of the run folder: no wall crossed, every snapshot's fluid on
  // the balance; then a snapshot with one fluid particle fewer fails it, naming the file.
  const std::string post = quote(sphworks::test::app("sph-post")) + " check-walls --run ";
  const auto ok = run(post + quote(two));
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("every fluid count on the balance"), std::string::npos) << ok.output;
  auto snap = io::read_particle_file(two / "out/snap_000003.h5");
  std::vector<std::size_t> keep;
  bool dropped = false;
  for (std::size_t i = 0; i < snap.particles.size(); ++i) {
    if (!dropped && snap.particles.kind[i] == Kind::Fluid &&
        !(snap.particles.flags[i] & flag::kBuffer)) {
      dropped = true;
      continue;
    }
    keep.push_back(i);
  }
  snap.particles.permute(keep);
  const std::vector<std::string> fields{"id",       "kind",    "flags",   "position",
                                        "velocity", "density", "pressure", "mass"};
  io::write_particle_file(two / "out/snap_000003.h5", snap.particles, snap.meta, 4, fields);
  const auto lost = run(post + quote(two));
  EXPECT_EQ(lost.exit_code, 3) << lost.output;
  EXPECT_NE(lost.output.find("snap_000003.h5: t = "), std::string::npos) << lost.output;
  EXPECT_NE(lost.output.find("!= "), std::string::npos) << lost.output;
}

// ISPH (the inlet's buffer as Dirichlet rows of the distributed pressure equation): the same
// counts on 2 ranks as on 1 at every output, the particles within the solver's tolerance.
TEST(SphSolveInflow, IsphMassBalanceIsExactOnOneAndTwoRanks) {
  const auto one = sphworks::test::scratch_dir() / "one";
  const auto two = sphworks::test::scratch_dir() / "two";
  const std::string sets =
      " --variant isph --set solver.t_end=0.25 --set output.interval=0.05" + kFull;
  for (const auto& d : {one, two}) prepare(d, sets);
  const auto r1 = run(solve(0, one, sets));
  ASSERT_EQ(r1.exit_code, 0) << r1.output;
  const auto r2 = run(solve(2, two, sets));
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  EXPECT_NE(r2.output.find("across 2 ranks"), std::string::npos) << r2.output;
  const auto t1 = check_balance(one);
  const auto t2 = check_balance(two);
  ASSERT_EQ(t1.rows.size(), t2.rows.size());
  for (std::size_t r = 0; r < t1.rows.size(); ++r)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(t1.rows[r][c + 2], t2.rows[r][c + 2]) << r << " " << c;
  const double worst = largest_distance(one, two);
  std::cout << "[ inflow ] ISPH, at t = " << t1.rows.back()[1] << " s: " << t1.rows.back()[3]
            << " entered, " << t1.rows.back()[4] << " left; largest distance 2 ranks vs 1: "
            << worst << " m\n";
  EXPECT_LE(worst, 1e-8);
}

TEST(SphSolveInflow, RestartInTheMiddleOfTheInflowIsBitForBit) {
  const auto straight = sphworks::test::scratch_dir() / "straight";
  const auto halves = sphworks::test::scratch_dir() / "halves";
  const std::string sets = " --set solver.t_end=1 --set output.interval=0.02" + kFull;
  for (const auto& d : {straight, halves}) prepare(d, sets);
  // 120 steps: new layers are created and the buffer's front converts on both sides of 60.
  auto r = run(solve(0, straight, sets + " --until-step 120"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run(solve(0, halves, sets + " --until-step 60"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run(solve(0, halves, sets + " --until-step 120 --restart"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto a = io::read_checkpoint(straight / "out/checkpoint.h5");
  const auto b = io::read_checkpoint(halves / "out/checkpoint.h5");
  EXPECT_EQ(a.state.integers.at("step"), 120);
  EXPECT_EQ(b.state.integers.at("step"), 120);
  // The counters, the inflow's travel and layers, the clock: key by key.
  EXPECT_EQ(a.state.integers, b.state.integers);
  for (const auto& [k, v] : a.state.reals) EXPECT_EQ(v, b.state.reals.at(k)) << k;
  EXPECT_EQ(a.state.arrays, b.state.arrays);
  EXPECT_GT(a.state.integers.at("entered"), 0);
  const auto& pa = a.particles.particles;
  const auto& pb = b.particles.particles;
  ASSERT_EQ(pa.size(), pb.size());
  EXPECT_EQ(a.particles.meta.next_id, b.particles.meta.next_id);
  const auto ia = index_by_id(pa);
  for (std::size_t i = 0; i < pb.size(); ++i) {
    const auto it = ia.find(pb.id[i]);
    ASSERT_NE(it, ia.end());
    EXPECT_EQ(pa.position[it->second], pb.position[i]);
    EXPECT_EQ(pa.velocity[it->second], pb.velocity[i]);
    EXPECT_EQ(pa.density[it->second], pb.density[i]);
  }
  check_balance(halves);
}

TEST(SphSolveInflow, BadInflowInputIsOneLineAndExit2) {
  const auto dir = sphworks::test::scratch_dir();
  prepare(dir);
  struct Bad {
    std::string sets;
    std::vector<std::string> needles;
  };
  const std::vector<Bad> bad{
      {"--set inflow.inlet.discharge=0.01", {"inflow.inlet.velocity", "both given"}},
      // The polygon moved into the water: its buffer holds fluid particles.
      {"--set 'inflow.inlet.polygon=\"0.3,0,0; 0.3,0.12,0; 0.3,0.12,0.06; 0.3,0,0.06\"'",
       {"lies in the buffer of inflow.inlet"}},
      // At the domain's edge: no room for the buffer behind it.
      {"--set 'inflow.inlet.polygon=\"0.02,0,0; 0.02,0.12,0; 0.02,0.12,0.06; 0.02,0,0.06\"'",
       {"outside the domain", "inflow.inlet.polygon"}},
      {"--set 'inflow.inlet.polygon=\"0.1,0,0; 0.1,0.12,0; 0.2,0.12,0.06; 0.1,0,0.06\"'",
       {"off the polygon's plane"}},
      {"--set 'outflow.end.min=[0, 0, 0]'", {"outflow.end", "both a plane and a box"}},
  };
  for (const Bad& b : bad) {
    const auto r = run(solve(0, dir, "--overwrite " + b.sets));
    EXPECT_EQ(r.exit_code, 2) << b.sets << "\n" << r.output;
    sphworks::test::expect_one_line_input_error(r, b.needles);
  }
}
