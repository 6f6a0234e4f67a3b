#include "sphworks/core/particle_set.hpp"
#include "sphworks/core/error.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

using sphworks::Kind;
using sphworks::ParticleSet;
using sphworks::Vec3;

namespace {
ParticleSet make(std::size_t n, std::uint64_t first_id) {
  ParticleSet p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.id[i] = first_id + i;
    p.position[i] = Vec3(double(i), 2.0 * i, -1.0 * i);
    p.mass[i] = 0.5 + i;
    p.kind[i] = i % 2 ? Kind::Wall : Kind::Fluid;
  }
  return p;
}
}  // namespace

TEST(ParticleSet, ResizeGivesNeutralValues) {
  ParticleSet p;
  p.resize(3);
  EXPECT_EQ(p.size(), 3u);
  EXPECT_EQ(p.owned(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(p.parent[i], -1);
    EXPECT_EQ(p.body[i], -1);
    EXPECT_EQ(p.kind[i], Kind::Fluid);
    EXPECT_EQ(p.position[i], Vec3::Zero());
  }
  p.check_consistent();
}

TEST(ParticleSet, RegistryNamesAreUniqueAndCoverEveryField) {
  std::set<std::string> names;
  ParticleSet p;
  int visited = 0;
  p.for_each_field([&](const sphworks::FieldInfo& f, auto&) {
    names.insert(std::string(f.name));
    ++visited;
  });
  EXPECT_EQ(visited, static_cast<int>(ParticleSet::fields().size()));
  EXPECT_EQ(names.size(), ParticleSet::fields().size());
  EXPECT_TRUE(names.count("position") && names.count("parent") && names.count("id"));
}

TEST(ParticleSet, AppendKeepsAllFields) {
  ParticleSet a = make(3, 0), b = make(2, 10);
  a.append(b);
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(a.id[3], 10u);
  EXPECT_EQ(a.position[4], Vec3(1, 2, -1));
  EXPECT_DOUBLE_EQ(a.mass[4], 1.5);
  a.check_consistent();
}

TEST(ParticleSet, PermuteReordersAndSubsets) {
  ParticleSet p = make(4, 100);
  const std::size_t perm[] = {3, 1};
  p.permute(perm);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.id[0], 103u);
  EXPECT_EQ(p.id[1], 101u);
  EXPECT_EQ(p.kind[0], Kind::Wall);
  EXPECT_DOUBLE_EQ(p.mass[0], 3.5);
  const std::size_t bad[] = {7};
  EXPECT_THROW(p.permute(bad), sphworks::Error);
}

// The solver appends its walls to its fluid once; the fields must not keep the doubling slack
// of vector::insert for the rest of the run (it was a quarter of the memory of a run).
TEST(ParticleSet, AppendTakesExactlyTheRoomItNeeds) {
  ParticleSet a = make(100, 0);
  const ParticleSet b = make(40, 1000);
  a.append(b);
  ASSERT_EQ(a.size(), 140u);
  a.for_each_field([](const sphworks::FieldInfo& f, const auto& v) {
    EXPECT_LT(v.capacity(), 150u) << f.name;  // insert alone grows to 200
  });
}

// A Vec3 field is gathered a component at a time (one double of scratch per particle): every
// component lands, also for a subset in reverse order.
TEST(ParticleSet, PermuteMovesEveryComponentOfAVectorField) {
  ParticleSet p = make(5, 0);
  for (std::size_t i = 0; i < 5; ++i) p.velocity[i] = Vec3(10.0 + i, 20.0 + i, 30.0 + i);
  const std::size_t perm[] = {4, 2, 0};
  p.permute(perm);
  ASSERT_EQ(p.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const double o = static_cast<double>(perm[i]);
    EXPECT_EQ(p.position[i], Vec3(o, 2.0 * o, -1.0 * o)) << i;
    EXPECT_EQ(p.velocity[i], Vec3(10.0 + o, 20.0 + o, 30.0 + o)) << i;
  }
  p.check_consistent();
}

TEST(ParticleSet, InconsistentLengthsAreCaught) {
  ParticleSet p = make(2, 0);
  p.mass.pop_back();
  EXPECT_THROW(p.check_consistent(), sphworks::Error);
}
