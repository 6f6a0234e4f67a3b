// sphworks::pipeline's parts (issue 9): sweep expansion, the key record a stage leaves and
// what sph-run makes of it, hashing, the manifest's round trip and its refusals.
#include "sphworks/core/error.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/pipeline/hashing.hpp"
#include "sphworks/pipeline/manifest.hpp"
#include "sphworks/pipeline/sweep.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

namespace fs = std::filesystem;
using namespace sphworks;

namespace {

fs::path write_case(const fs::path& dir, const std::string& extra = "") {
  fs::create_directories(dir);
  test::write_text(dir / "mesh.stl", "solid s\nendsolid s\n");
  test::write_text(dir / "case.toml",
                   "[case]\nname = \"t\"\n[lattice]\ndr = 0.1\n"
                   "[geometry.tank]\ntype = \"box\"\nrole = \"container\"\nmin = [0, 0, 0]\n"
                   "max = [1, 1, 1]\n[geometry.obstacle]\ntype = \"mesh\"\nrole = \"solid\"\n"
                   "file = \"mesh.stl\"\n" + extra);
  return dir / "case.toml";
}

}  // namespace

TEST(Sweep, ExpandsEveryCombinationFirstSweepSlowest) {
  const auto p = pipeline::expand_sweeps({"geometry.s.lip_angle=20,30", "lattice.dr=0.1,0.2"});
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].label, "lip_angle=20+dr=0.1");
  EXPECT_EQ(p[1].label, "lip_angle=20+dr=0.2");
  EXPECT_EQ(p[3].sets, (std::vector<std::string>{"geometry.s.lip_angle=30", "lattice.dr=0.2"}));
  EXPECT_TRUE(pipeline::expand_sweeps({}).empty());
}

TEST(Sweep, KeepsVectorsWholeAndRefusesMalformedSpecs) {
  const auto p = pipeline::expand_sweeps({"geometry.g.max=[1,2,3],[1,2,4]"});
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[1].values[0].second, "[1,2,4]");
  EXPECT_EQ(p[1].label, "max=_1_2_4_");
  EXPECT_THROW(pipeline::expand_sweeps({"lattice.dr"}), InputError);
  EXPECT_THROW(pipeline::expand_sweeps({"lattice.dr=0.1,,0.2"}), InputError);
  EXPECT_THROW(pipeline::expand_sweeps({"lattice.dr=0.1", "lattice.dr=0.2"}), InputError);
}

TEST(KeyRecord, ListsWhatWasReadWithValuesDefaultsAndInstances) {
  const fs::path dir = test::scratch_dir();
  const auto config = io::CaseConfig::load(write_case(dir));
  EXPECT_TRUE(config.read_keys().empty());
  (void)config.real("lattice.dr");
  (void)config.instances("geometry");
  (void)config.has("geometry.tank.fill_level");
  (void)config.integer("geometry.tank.layers");
  io::write_key_record(config, dir / "rec.keys");
  const auto r = pipeline::read_key_record(dir / "rec.keys");
  EXPECT_EQ(r.size(), 4u);
  EXPECT_EQ(r.at("lattice.dr"), "0.1");
  EXPECT_EQ(r.at("geometry.*"), "[\"tank\", \"obstacle\"]");
  EXPECT_EQ(r.at("geometry.tank.fill_level"), "");
  EXPECT_EQ(r.at("geometry.tank.layers"), "3 # default");
  // A copy shares the record: the stages pass configs by value.
  const io::CaseConfig copy = config;
  (void)copy.vec3("geometry.tank.min");
  EXPECT_EQ(config.read_keys().count("geometry.tank.min"), 1u);
}

TEST(KeyRecord, DescriptionFollowsValuesAndTheContentOfPathKeys) {
  const fs::path dir = test::scratch_dir();
  const fs::path file = write_case(dir);
  const std::vector<std::string> keys = {"lattice.dr", "geometry.obstacle.file"};
  const auto a = pipeline::describe_keys(keys, io::CaseConfig::load(file));
  EXPECT_NE(a.find(pipeline::sha256_file(dir / "mesh.stl")), std::string::npos) << a;
  EXPECT_EQ(a, pipeline::describe_keys(keys, io::CaseConfig::load(file)));
  EXPECT_NE(a, pipeline::describe_keys(keys, io::CaseConfig::load(file, "", {"lattice.dr=0.2"})));
  test::write_text(dir / "mesh.stl", "solid changed\nendsolid changed\n");
  EXPECT_NE(a, pipeline::describe_keys(keys, io::CaseConfig::load(file)));
  // The same value set in the file is not the default: a preset may fill a default.
  EXPECT_NE(pipeline::describe_keys({"geometry.tank.layers"}, io::CaseConfig::load(file)),
            pipeline::describe_keys({"geometry.tank.layers"},
                                    io::CaseConfig::load(file, "", {"geometry.tank.layers=3"})));
}

TEST(Hashing, Sha256OfKnownTextAndMissingFile) {
  EXPECT_EQ(pipeline::sha256_text("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(pipeline::sha256_file(test::scratch_dir() / "none"), "missing");
}

TEST(Manifest, RoundTripsAndRefusesWhatIsNoManifest) {
  const fs::path dir = test::scratch_dir();
  pipeline::Manifest m;
  m.case_file = "/c/case.toml";
  m.variant = "ci";
  m.sets = {"solver.t_end=1"};
  m.np = 2;
  m.status = "ok";
  m.parameters = {{"lattice.dr", "0.1"}, {"case.name", "\"t\""}};
  auto& s = m.stage_for_update("solve");
  s.status = "failed";
  s.exit_code = 137;
  s.keys["solver.t_end"] = "1";
  s.pid = 4242;
  pipeline::write_manifest(m, dir / "manifest.json");
  const auto r = pipeline::read_manifest(dir / "manifest.json");
  EXPECT_EQ(r.variant, "ci");
  EXPECT_EQ(r.np, 2);
  EXPECT_EQ(r.parameters, m.parameters);  // the case's order kept
  ASSERT_NE(r.stage("solve"), nullptr);
  EXPECT_EQ(r.stage("solve")->exit_code, 137);
  EXPECT_EQ(r.stage("solve")->keys.at("solver.t_end"), "1");
  EXPECT_EQ(r.stage("walls"), nullptr);

  test::write_text(dir / "bad.json", "{\"format\": \"something else\"}");
  EXPECT_THROW(pipeline::read_manifest(dir / "bad.json"), InputError);
  test::write_text(dir / "bad.json", "[1, 2");
  EXPECT_THROW(pipeline::read_manifest(dir / "bad.json"), InputError);
}
