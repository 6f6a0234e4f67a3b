// Collective (MPI-IO) checkpoints (io/collective_file.hpp), in the test program of
// test_collective_file.cpp (which sets MPI up): written on P ranks with per-particle arrays,
// read by the serial read_checkpoint and compared with the serial writer's file, read back in
// slices; failures on one rank thrown on every rank.
#include "collective_test_support.hpp"
#include "sphworks/core/error.hpp"
#include "sphworks/io/checkpoint_file.hpp"
#include "sphworks/io/collective_file.hpp"

#include <gtest/gtest.h>
#include <mpi.h>

namespace sphworks::io {
namespace {

using namespace collective_test;

CheckpointState make_state() {
  CheckpointState s;
  s.reals["dt"] = 1.2345678901234567e-5;
  s.reals["nan"] = bits(0x7ff8000000000123ull);
  s.integers["step"] = 123456789012;
  s.strings["scheme"] = "isph";
  s.strings["utf8"] = "débit ü, 3 m³/s";
  s.arrays["body.tank.force"] = {1.0 / 3.0, -0.0, 4.9e-324};
  s.arrays["none"] = {};
  return s;
}

/// A per-particle array of `components` values per row of the whole set.
std::vector<double> particle_array(std::size_t n, int components, double base) {
  std::vector<double> v(n * static_cast<std::size_t>(components));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = base + static_cast<double>(i) / 7.0;
  return v;
}

std::vector<double> part(const std::vector<double>& v, std::uint64_t offset, std::uint64_t count,
                         int c) {
  const auto b = v.begin() + static_cast<std::ptrdiff_t>(offset * static_cast<std::uint64_t>(c));
  return {b, b + static_cast<std::ptrdiff_t>(count * static_cast<std::uint64_t>(c))};
}

TEST(CollectiveCheckpoint, SerialLayoutAndSliceReadBack) {
  const fs::path dir = shared_scratch();
  for (const std::size_t n : {std::size_t{777}, std::size_t{0}}) {
    const ParticleSet all = make_set(n);
    const auto shift = particle_array(n, 1, 0.5), tensor = particle_array(n, 3, -2.0);
    const RowSlice mine = uneven_pieces(n)[static_cast<std::size_t>(rank())];
    const std::map<std::string, std::vector<double>> arrays = {
        {"shift", part(shift, mine.offset, mine.count, 1)},
        {"tensor", part(tensor, mine.offset, mine.count, 3)}};
    const std::map<std::string, int> comps = {{"shift", 1}, {"tensor", 3}};
    write_checkpoint_collective(MPI_COMM_WORLD, dir / "chk.h5", rows_of(all, mine.offset, mine.count),
                                make_meta(), make_state(), arrays, comps);
    CheckpointState whole = make_state();
    whole.arrays["shift"] = shift;
    whole.arrays["tensor"] = tensor;
    if (rank() == 0) write_checkpoint(dir / "serial.h5", all, make_meta(), whole);
    barrier();

    const CheckpointFile c = read_checkpoint(dir / "chk.h5");
    expect_same(all, c.particles.particles);
    expect_same_meta(make_meta(), c.particles.meta);
    ASSERT_EQ(c.state.arrays.size(), whole.arrays.size());
    for (const auto& [k, v] : whole.arrays) {
      ASSERT_EQ(c.state.arrays.at(k).size(), v.size()) << k;
      if (!v.empty()) {
        EXPECT_EQ(std::memcmp(c.state.arrays.at(k).data(), v.data(), v.size() * 8), 0) << k;
      }
    }
    EXPECT_EQ(c.state.integers, whole.integers);
    EXPECT_EQ(c.state.strings, whole.strings);
    EXPECT_EQ(std::memcmp(&c.state.reals.at("nan"), &whole.reals.at("nan"), 8), 0);
    expect_same_layout(dir / "serial.h5", dir / "chk.h5");

    // Back on this many ranks, each with its even slice; "absent" is not in the file.
    std::map<std::string, std::vector<double>> sliced;
    RowSlice s;
    const CheckpointFile back = read_checkpoint_slice(
        MPI_COMM_WORLD, dir / "chk.h5", {{"shift", 1}, {"tensor", 3}, {"absent", 2}}, &sliced, &s);
    const RowSlice want = even_slice(n, rank(), ranks());
    EXPECT_EQ(s.offset, want.offset);
    EXPECT_EQ(s.count, want.count);
    expect_same(rows_of(all, want.offset, want.count), back.particles.particles);
    ASSERT_EQ(sliced.size(), 2u);
    EXPECT_EQ(sliced.at("shift"), part(shift, want.offset, want.count, 1));
    EXPECT_EQ(sliced.at("tensor"), part(tensor, want.offset, want.count, 3));
    EXPECT_EQ(back.state.arrays.size(), 2u);  // the state arrays only, whole on every rank
    EXPECT_EQ(back.state.arrays.at("body.tank.force").size(), 3u);
    EXPECT_EQ(back.state.integers, whole.integers);

    // A restart on one rank fewer: that communicator's slices.
    if (MPI_Comm fewer = fewer_ranks(); fewer != MPI_COMM_NULL) {
      RowSlice s2;
      std::map<std::string, std::vector<double>> sl;
      const CheckpointFile f2 = read_checkpoint_slice(fewer, dir / "chk.h5", {{"tensor", 3}},
                                                      &sl, &s2);
      const RowSlice w = even_slice(n, rank_in(fewer), size_of(fewer));
      EXPECT_EQ(s2.offset, w.offset);
      EXPECT_EQ(s2.count, w.count);
      expect_same(rows_of(all, w.offset, w.count), f2.particles.particles);
      EXPECT_EQ(sl.at("tensor"), part(tensor, w.offset, w.count, 3));
      EXPECT_EQ(f2.state.arrays.at("shift"), shift);  // not per particle here: read whole
      MPI_Comm_free(&fewer);
    }
    barrier();

    // A serial checkpoint read back in slices too; a wrong component count is refused.
    const CheckpointFile ser = read_checkpoint_slice(MPI_COMM_WORLD, dir / "serial.h5",
                                                     {{"tensor", 3}}, &sliced);
    EXPECT_EQ(sliced.at("tensor"), part(tensor, want.offset, want.count, 3));
    EXPECT_EQ(ser.state.arrays.at("shift"), shift);
    if (n > 0) {
      const std::string m = expect_same_error_everywhere<InputError>([&] {
        read_checkpoint_slice(MPI_COMM_WORLD, dir / "serial.h5", {{"tensor", 2}}, &sliced);
      });
      EXPECT_NE(m.find("dataset '/checkpoint/arrays/tensor'"), std::string::npos) << m;
    }
    barrier();
  }
}

TEST(CollectiveCheckpoint, OneRankWithAWrongArrayFailsEveryRankAndKeepsTheOldFile) {
  const fs::path dir = shared_scratch();
  const fs::path target = dir / "chk.h5";
  if (rank() == 0) write_checkpoint(target, make_set(4), make_meta(), make_state());
  barrier();
  const RowSlice mine = uneven_pieces(50)[static_cast<std::size_t>(rank())];
  const ParticleSet p = rows_of(make_set(50), mine.offset, mine.count);
  // The last rank passes one value too many.
  std::vector<double> a(static_cast<std::size_t>(mine.count) + (rank() == ranks() - 1 ? 1 : 0));
  const std::string m = expect_same_error_everywhere<Error>([&] {
    write_checkpoint_collective(MPI_COMM_WORLD, target, p, make_meta(), make_state(), {{"a", a}},
                                {{"a", 1}});
  });
  EXPECT_NE(m.find("rank " + std::to_string(ranks() - 1)), std::string::npos) << m;
  EXPECT_NE(m.find("particle array 'a'"), std::string::npos) << m;
  // A name that is also a state array is refused on every rank.
  expect_same_error_everywhere<Error>([&] {
    write_checkpoint_collective(MPI_COMM_WORLD, target, p, make_meta(), make_state(),
                                {{"none", {}}}, {{"none", 1}});
  });
  expect_same(make_set(4), read_checkpoint(target).particles.particles);
  EXPECT_EQ(entries(dir), 1u);
  barrier();
}

}  // namespace
}  // namespace sphworks::io
