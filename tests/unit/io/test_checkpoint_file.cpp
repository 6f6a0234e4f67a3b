// Checkpoint files: bit-exact round trips of particles and resume state, refusals, atomic
// writing.
#include "sphworks/core/error.hpp"
#include "sphworks/io/checkpoint_file.hpp"
#include "test_support.hpp"

#include <hdf5.h>

#include <cfloat>
#include <cstring>
#include <limits>
#include <random>
#include <span>

namespace sphworks::io {
namespace {

namespace fs = std::filesystem;

double bits(std::uint64_t b) {
  double d;
  std::memcpy(&d, &b, sizeof d);
  return d;
}

/// Doubles that a text or float round trip would lose: a NaN with a payload, -0, a denormal,
/// the extremes, and random full-mantissa values.
std::vector<double> awkward_doubles(std::size_t n) {
  std::vector<double> v = {bits(0x7ff8000000000123ull), -0.0, 4.9e-324, DBL_MAX, -DBL_MIN,
                           std::numeric_limits<double>::infinity(), 1.0 / 3.0, 0.1};
  std::mt19937_64 rng(42);
  while (v.size() < n) v.push_back(bits(rng() & ~(0x7ffull << 52)) * 1e10 + bits(rng() >> 2));
  v.resize(n);
  return v;
}

ParticleSet make_set(std::size_t n) {
  ParticleSet p;
  p.resize(n);
  const auto d = awkward_doubles(13 * n + 8);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    p.id[i] = (std::uint64_t{1} << 50) + 7 * i;
    p.kind[i] = static_cast<Kind>(i % 3);
    p.flags[i] = static_cast<std::uint8_t>(i % 4);
    p.body[i] = static_cast<std::int32_t>(i % 3) - 1;
    p.parent[i] = i % 3 == 2 ? static_cast<std::int64_t>(p.id[i] - 1) : -1;
    p.position[i] = Vec3(d[k], d[k + 1], d[k + 2]);
    p.velocity[i] = Vec3(d[k + 3], d[k + 4], d[k + 5]);
    p.normal[i] = Vec3(d[k + 6], d[k + 7], d[k + 8]);
    p.density[i] = d[k + 9];
    p.pressure[i] = d[k + 10];
    p.mass[i] = d[k + 11];
    p.volume[i] = d[k + 12];
    k += 13;
  }
  return p;
}

ParticleMetadata make_meta() {
  ParticleMetadata m;
  m.dr = 0.55 / 30;
  m.time = 1.0 / 3.0;
  m.step = 123456789012;
  m.case_name = "spheric-test2";
  m.creator = "sph-solve 0.1.0 (abc123)";
  m.local_origin = Vec3(512345.5, 5012345.25, 812.0);
  m.crs = "EPSG:2154";
  m.next_id = std::uint64_t{1} << 51;
  return m;
}

CheckpointState make_state() {
  CheckpointState s;
  const auto d = awkward_doubles(8);
  for (std::size_t i = 0; i < d.size(); ++i) s.reals["r" + std::to_string(i)] = d[i];
  s.reals["dt"] = 1.2345678901234567e-5;
  s.integers["step"] = 123456789012;
  s.integers["min"] = std::numeric_limits<std::int64_t>::min();
  s.integers["max"] = std::numeric_limits<std::int64_t>::max();
  s.strings["scheme"] = "wcsph";
  s.strings["empty"] = "";
  s.strings["utf8"] = "débit ü, 3 m³/s";
  s.arrays["body.tank.force"] = awkward_doubles(1000);
  s.arrays["none"] = {};
  return s;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  if (!a.empty()) {
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  }
}

/// Bitwise comparison of every registry field.
void expect_same(const ParticleSet& a, const ParticleSet& b) {
  ASSERT_EQ(a.size(), b.size());
  std::vector<std::pair<const void*, std::size_t>> mem;
  a.for_each_field([&](const FieldInfo&, const auto& v) { mem.emplace_back(v.data(), v.size() * sizeof(v[0])); });
  std::size_t k = 0;
  b.for_each_field([&](const FieldInfo& info, const auto& v) {
    ASSERT_EQ(v.size() * sizeof(v[0]), mem[k].second) << info.name;
    if (mem[k].second > 0) {
      EXPECT_EQ(std::memcmp(v.data(), mem[k].first, mem[k].second), 0) << info.name;
    }
    ++k;
  });
}

void expect_input_error(const fs::path& f, const std::vector<std::string>& parts) {
  try {
    read_checkpoint(f);
    FAIL() << "no InputError for " << f;
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(f.string()), std::string::npos) << m;
    for (const auto& s : parts) EXPECT_NE(m.find(s), std::string::npos) << "'" << s << "' not in: " << m;
    EXPECT_EQ(test::count_lines(m), 1) << m;
  }
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(Checkpoint, RoundTripIsBitExact) {
  const auto dir = test::scratch_dir();
  const auto f = dir / "chk_000100.h5";
  const ParticleSet p = make_set(500);
  const ParticleMetadata m = make_meta();
  const CheckpointState s = make_state();
  write_checkpoint(f, p, m, s);
  EXPECT_EQ(entries(dir), 1u);  // no temporary file left

  const CheckpointFile c = read_checkpoint(f);
  expect_same(p, c.particles.particles);
  EXPECT_TRUE(c.particles.absent_fields.empty());
  EXPECT_TRUE(same_bits(c.particles.meta.time, m.time));
  EXPECT_TRUE(same_bits(c.particles.meta.dr, m.dr));
  EXPECT_EQ(c.particles.meta.step, m.step);
  EXPECT_EQ(c.particles.meta.next_id, m.next_id);
  EXPECT_EQ(c.particles.meta.local_origin, m.local_origin);
  EXPECT_EQ(c.particles.meta.creator, m.creator);

  ASSERT_EQ(c.state.reals.size(), s.reals.size());
  for (const auto& [k, v] : s.reals) {
    ASSERT_TRUE(c.state.reals.count(k)) << k;
    EXPECT_TRUE(same_bits(c.state.reals.at(k), v)) << k;
  }
  EXPECT_EQ(c.state.integers, s.integers);
  EXPECT_EQ(c.state.strings, s.strings);
  ASSERT_EQ(c.state.arrays.size(), s.arrays.size());
  for (const auto& [k, v] : s.arrays) {
    ASSERT_TRUE(c.state.arrays.count(k)) << k;
    expect_same_bits(c.state.arrays.at(k), v);
  }
}

// Arrays the solver lends (its Verlet state) are written from its memory, read back like the
// others; a name given twice or a bad one is refused before anything is written.
TEST(Checkpoint, BorrowedArraysRoundTripAndTheirNamesAreChecked) {
  const auto dir = test::scratch_dir();
  const auto f = dir / "chk.h5";
  const ParticleSet p = make_set(20);
  CheckpointState s = make_state();
  const std::vector<double> lent{1.0, -2.5, 1e-300, 3.0};
  write_checkpoint(f, p, make_meta(), s, {{"lent", std::span<const double>(lent)}});
  const CheckpointFile c = read_checkpoint(f);
  ASSERT_EQ(c.state.arrays.size(), s.arrays.size() + 1);
  expect_same_bits(c.state.arrays.at("lent"), lent);
  for (const auto& [k, v] : s.arrays) expect_same_bits(c.state.arrays.at(k), v);

  ASSERT_FALSE(s.arrays.empty());
  const std::string taken = s.arrays.begin()->first;
  const auto g = dir / "other.h5";
  EXPECT_THROW(write_checkpoint(g, p, make_meta(), s, {{taken, std::span<const double>(lent)}}),
               sphworks::Error);
  EXPECT_THROW(write_checkpoint(g, p, make_meta(), s, {{"a/b", std::span<const double>(lent)}}),
               sphworks::Error);
  EXPECT_FALSE(std::filesystem::exists(g));
}

TEST(Checkpoint, EmptyStateAndEmptySet) {
  const auto f = test::scratch_dir() / "chk.h5";
  write_checkpoint(f, ParticleSet{}, ParticleMetadata{}, CheckpointState{});
  const CheckpointFile c = read_checkpoint(f);
  EXPECT_EQ(c.particles.particles.size(), 0u);
  EXPECT_EQ(c.state, CheckpointState{});
}

TEST(Checkpoint, IsAlsoAnOrdinaryParticleFile) {
  const auto f = test::scratch_dir() / "chk.h5";
  const ParticleSet p = make_set(20);
  write_checkpoint(f, p, make_meta(), make_state());
  const ParticleFile r = read_particle_file(f);
  expect_same(p, r.particles);
  EXPECT_TRUE(r.absent_fields.empty());
}

TEST(Checkpoint, WritesOnlyOwnedParticles) {
  const auto f = test::scratch_dir() / "chk.h5";
  ParticleSet p = make_set(10);
  p.set_owned(7);
  write_checkpoint(f, p, make_meta(), {});
  EXPECT_EQ(read_checkpoint(f).particles.particles.size(), 7u);
}

TEST(Checkpoint, RefusesAPlainParticleFile) {
  const auto f = test::scratch_dir() / "snap_0001.h5";
  write_particle_file(f, make_set(3), make_meta());
  expect_input_error(f, {"group '/checkpoint'", "plain particle file", "not a checkpoint",
                         "give a checkpoint written by sph-solve"});
}

TEST(Checkpoint, RefusesDamagedFilesLikeTheParticleReader) {
  const auto dir = test::scratch_dir();
  expect_input_error(dir / "none.h5", {"not found"});
  test::write_text(dir / "text.h5", "not HDF5\n");
  expect_input_error(dir / "text.h5", {"not an HDF5 file"});
  const auto f = dir / "chk.h5";
  write_checkpoint(f, make_set(2000), make_meta(), make_state());
  fs::resize_file(f, fs::file_size(f) / 2);
  expect_input_error(f, {"truncated"});
  // The same message as read_particle_file gives.
  std::string particle_message;
  try {
    read_particle_file(f);
  } catch (const InputError& e) {
    particle_message = e.what();
  }
  try {
    read_checkpoint(f);
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), particle_message);
  }
}

TEST(Checkpoint, RefusesAMissingParticleFieldOrStateDataset) {
  const auto f = test::scratch_dir() / "chk.h5";
  write_checkpoint(f, make_set(5), make_meta(), make_state());
  {
    hid_t h = H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(h, "/checkpoint/arrays/body.tank.force", H5P_DEFAULT);
    H5Fclose(h);
  }
  expect_input_error(f, {"dataset '/checkpoint/arrays/body.tank.force'", "missing"});
  write_checkpoint(f, make_set(5), make_meta(), make_state());
  {
    hid_t h = H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(h, "mass", H5P_DEFAULT);
    H5Fclose(h);
  }
  expect_input_error(f, {"dataset 'mass'", "missing"});
}

TEST(Checkpoint, RefusesANewerCheckpointLayout) {
  const auto f = test::scratch_dir() / "chk.h5";
  write_checkpoint(f, make_set(2), make_meta(), {});
  {
    hid_t h = H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t g = H5Gopen2(h, "checkpoint", H5P_DEFAULT);
    hid_t a = H5Aopen(g, "format_version_major", H5P_DEFAULT);
    const int two = 2;
    H5Awrite(a, H5T_NATIVE_INT, &two);
    H5Aclose(a);
    H5Gclose(g);
    H5Fclose(h);
  }
  expect_input_error(f, {"group '/checkpoint'", "newer sphworks", "layout 2.0"});
}

TEST(Checkpoint, BadStateNameIsAnErrorAndLeavesTheOldCheckpoint) {
  const auto dir = test::scratch_dir();
  const auto f = dir / "chk.h5";
  write_checkpoint(f, make_set(3), make_meta(), make_state());
  const std::string before = test::read_text(f);
  for (const std::string bad : {"a/b", "", "."}) {
    CheckpointState s;
    s.arrays[bad] = {1.0};
    EXPECT_THROW(write_checkpoint(f, make_set(3), make_meta(), s), Error) << bad;
  }
  CheckpointState s;
  s.strings["x"] = std::string("a\0b", 3);
  EXPECT_THROW(write_checkpoint(f, make_set(3), make_meta(), s), Error);
  ParticleSet torn = make_set(3);
  torn.mass.pop_back();
  EXPECT_THROW(write_checkpoint(f, torn, make_meta(), {}), Error);
  EXPECT_EQ(test::read_text(f), before);
  EXPECT_EQ(entries(dir), 1u);
}

}  // namespace
}  // namespace sphworks::io
