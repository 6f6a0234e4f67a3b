// Case files: the parameter table, TOML parsing and validation, variants, --set, the docs.
#include "sphworks/core/error.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/io/parameters.hpp"

#include <test_support.hpp>

#include <algorithm>
#include <cmath>
#include <functional>

namespace fs = std::filesystem;
using sphworks::Error;
using sphworks::InputError;
using sphworks::Vec3;
using sphworks::io::CaseConfig;
using sphworks::io::ParameterTable;
using sphworks::io::ParamSpec;
using sphworks::io::ParamType;

namespace {

fs::path write_case(const std::string& text, const std::string& name = "case.toml") {
  const auto dir = sphworks::test::scratch_dir();
  sphworks::test::write_text(dir / name, text);
  return dir / name;
}

// Runs `f`, which must throw InputError, and returns its message (checked to be one line).
std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(sphworks::test::count_lines(m), 1) << m;
    return m;
  }
  ADD_FAILURE() << "no InputError thrown";
  return "";
}

std::string load_error(const std::string& text, const std::string& variant = "",
                       const std::vector<std::string>& sets = {}) {
  const auto file = write_case(text);
  return input_error([&] { CaseConfig::load(file, variant, sets); });
}

const char* kFullCase = R"(# SPHERIC test 2, reduced
[case]
name = "dambreak"

[lattice]
dr = 0.0183
origin = [3.22, 0, 0]

[fluid]
rho0 = 998
gravity = [0, 0, -9.81]

[domain]
min = [0, 0, 0]
max = [3.22, 1.0, 1.2]
periodic = ["y"]

[geometry.tank]
type = "box"
role = "container"
min = [0, 0, 0]
max = [3.22, 1, 1]
open_faces = ["+z"]

[geometry.water]
type = "box"
role = "fluid"
min = [1.992, 0, 0]
max = [3.22, 1, 0.6]
fill_level = 0.55

[geometry.box]
type = "mesh"
role = "solid"
file = "meshes/box.stl"
scale = 0.001
rotate = [0, 0, 90]

[output]
compression = 6
vtk = false

[variants.fine]
lattice.dr = 0.01
geometry.water.fill_level = 0.5

[variants.coarse]
lattice.dr = 0.04
)";

}  // namespace

TEST(CaseFile, ParsesAFullCase) {
  const auto file = write_case(kFullCase);
  const auto c = CaseConfig::load(file);
  EXPECT_EQ(c.string("case.name"), "dambreak");
  EXPECT_DOUBLE_EQ(c.real("lattice.dr"), 0.0183);
  EXPECT_EQ(c.vec3("lattice.origin"), Vec3(3.22, 0, 0));
  EXPECT_DOUBLE_EQ(c.real("fluid.rho0"), 998.0);  // an integer where a real is expected
  EXPECT_EQ(c.vec3("domain.max"), Vec3(3.22, 1.0, 1.2));
  EXPECT_EQ(c.strings("domain.periodic"), std::vector<std::string>{"y"});
  EXPECT_EQ(c.string("geometry.tank.role"), "container");
  EXPECT_EQ(c.strings("geometry.tank.open_faces"), std::vector<std::string>{"+z"});
  EXPECT_DOUBLE_EQ(c.real("geometry.water.fill_level"), 0.55);
  EXPECT_EQ(c.vec3("geometry.box.rotate"), Vec3(0, 0, 90));
  EXPECT_EQ(c.integer("output.compression"), 6);
  EXPECT_FALSE(c.boolean("output.vtk"));
  // File order, not alphabetical order.
  EXPECT_EQ(c.instances("geometry"), (std::vector<std::string>{"tank", "water", "box"}));
  EXPECT_EQ(c.where("lattice.dr"), file.string() + ":6");
  EXPECT_EQ(c.where("geometry.box.file"), file.string() + ":35");
  EXPECT_EQ(c.file(), file);
  EXPECT_EQ(c.variant(), "");
}

TEST(CaseFile, DefaultsComeFromTheTable) {
  const auto c = CaseConfig::load(write_case("lattice.dr = 0.1\n[geometry.g]\ntype = \"cylinder\"\n"
                                             "role = \"solid\"\n"));
  EXPECT_EQ(c.vec3("lattice.origin"), Vec3(0, 0, 0));
  EXPECT_DOUBLE_EQ(c.real("lattice.clearance"), 0.25);
  EXPECT_DOUBLE_EQ(c.real("fluid.rho0"), 1000.0);
  EXPECT_EQ(c.vec3("fluid.gravity"), Vec3(0, 0, -9.81));
  EXPECT_TRUE(c.strings("domain.periodic").empty());
  EXPECT_EQ(c.string("case.name"), "");
  EXPECT_TRUE(c.boolean("output.vtk"));
  EXPECT_EQ(c.integer("output.compression"), 4);
  EXPECT_EQ(c.vec3("geometry.g.axis"), Vec3(0, 0, 1));
  EXPECT_EQ(c.integer("geometry.g.segments"), 64);
  EXPECT_EQ(c.string("geometry.g.nodata"), "error");
  EXPECT_EQ(c.where("fluid.rho0"), "default");
  // Optional keys without a default are absent, and asking for one names the key.
  EXPECT_FALSE(c.has("domain.min"));
  EXPECT_FALSE(c.has("geometry.g.radius"));
  EXPECT_TRUE(c.has("geometry.g.axis"));
  EXPECT_FALSE(c.has("geometry.other.axis"));  // no such instance
  const auto m = input_error([&] { (void)c.real("geometry.g.radius"); });
  EXPECT_NE(m.find("geometry.g.radius"), std::string::npos) << m;
  EXPECT_NE(m.find("case.toml"), std::string::npos) << m;
}

TEST(CaseFile, IntegersAreAcceptedForReals) {
  const auto c = CaseConfig::load(
      write_case("[lattice]\ndr = 1\norigin = [0, 1, 2.5]\nclearance = 0\n"));
  EXPECT_DOUBLE_EQ(c.real("lattice.dr"), 1.0);
  EXPECT_EQ(c.vec3("lattice.origin"), Vec3(0, 1, 2.5));
  EXPECT_DOUBLE_EQ(c.real("lattice.clearance"), 0.0);
  EXPECT_DOUBLE_EQ(c.real("output.compression"), 4.0);  // an Int key read as a real
}

TEST(CaseFile, UnknownKeySuggestsTheClosest) {
  auto m = load_error("[lattice]\ndr = 0.1\nclearence = 0.3\n");
  EXPECT_NE(m.find("case.toml:3: lattice.clearence: unknown key, did you mean lattice.clearance?"),
            std::string::npos)
      << m;
  // Wildcards are filled in from the user's key.
  m = load_error("lattice.dr = 0.1\n[geometry.tank]\ntype = \"mesh\"\nrole = \"solid\"\n"
                 "fil = \"a.stl\"\n");
  EXPECT_NE(m.find("case.toml:5: geometry.tank.fil: unknown key, did you mean geometry.tank.file?"),
            std::string::npos)
      << m;
  // A misspelt table.
  m = load_error("[latice]\ndr = 0.1\n");
  EXPECT_NE(m.find("case.toml:1: latice: unknown key, did you mean lattice?"), std::string::npos)
      << m;
  // Nothing close: no suggestion, a pointer to the reference instead.
  m = load_error("[lattice]\ndr = 0.1\nfoo_bar_baz = 1\n");
  EXPECT_NE(m.find("case.toml:3: lattice.foo_bar_baz: unknown key"), std::string::npos) << m;
  EXPECT_EQ(m.find("did you mean"), std::string::npos) << m;
  EXPECT_NE(m.find("--help-case"), std::string::npos) << m;
  // A value where a table belongs.
  m = load_error("lattice = 3\n");
  EXPECT_NE(m.find("case.toml:1: lattice: expected a table"), std::string::npos) << m;
}

TEST(CaseFile, WrongTypeNamesKeyLineAndExpectedType) {
  auto m = load_error("[lattice]\ndr = \"0.01\"\n");
  EXPECT_NE(m.find("case.toml:2: lattice.dr: expected a real number (m), got a string"),
            std::string::npos)
      << m;
  m = load_error("lattice.dr = 0.1\nlattice.origin = [0, 0]\n");
  EXPECT_NE(m.find("case.toml:2: lattice.origin: expected a 3-vector"), std::string::npos) << m;
  m = load_error("lattice.dr = 0.1\n[output]\ncompression = 4.5\n");
  EXPECT_NE(m.find("case.toml:3: output.compression: expected an integer, got a real number"),
            std::string::npos)
      << m;
  m = load_error("lattice.dr = 0.1\noutput.vtk = 1\n");
  EXPECT_NE(m.find("case.toml:2: output.vtk: expected a boolean"), std::string::npos) << m;
  m = load_error("lattice.dr = 0.1\ndomain.periodic = [\"x\", 2]\n");
  EXPECT_NE(m.find("case.toml:2: domain.periodic: expected a list of strings"), std::string::npos)
      << m;
}

TEST(CaseFile, OutOfRangeNamesTheRange) {
  auto m = load_error("[lattice]\ndr = 0\n");
  EXPECT_NE(m.find("case.toml:2: lattice.dr: out of range"), std::string::npos) << m;
  EXPECT_NE(m.find("> 0 (m)"), std::string::npos) << m;
  m = load_error("lattice.dr = 0.1\nlattice.clearance = -1\n");
  EXPECT_NE(m.find("case.toml:2: lattice.clearance"), std::string::npos) << m;
  EXPECT_NE(m.find(">= 0"), std::string::npos) << m;
  m = load_error("lattice.dr = 0.1\noutput.compression = 12\n");
  EXPECT_NE(m.find("output.compression: out of range: got 12, must be in [0, 9]"),
            std::string::npos)
      << m;
  m = load_error("lattice.dr = 0.1\n[geometry.c]\ntype = \"cylinder\"\nrole = \"solid\"\n"
                 "segments = 3\n");
  EXPECT_NE(m.find("case.toml:5: geometry.c.segments"), std::string::npos) << m;
  EXPECT_NE(m.find(">= 8"), std::string::npos) << m;
  m = load_error("lattice.dr = nan\n");
  EXPECT_NE(m.find("lattice.dr"), std::string::npos) << m;
}

TEST(CaseFile, ValueNotAmongChoicesListsThem) {
  auto m = load_error("lattice.dr = 0.1\n[geometry.tank]\ntype = \"sphere\"\nrole = \"solid\"\n");
  EXPECT_NE(m.find("case.toml:3: geometry.tank.type: \"sphere\" is not a valid choice"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("box, cylinder, mesh, dem"), std::string::npos) << m;
  m = load_error("lattice.dr = 0.1\ndomain.periodic = [\"x\", \"w\"]\n");
  EXPECT_NE(m.find("\"w\" is not a valid choice; choose one of: x, y, z"), std::string::npos) << m;
}

TEST(CaseFile, SyntaxErrorGivesLineAndColumn) {
  const auto m = load_error("[lattice]\ndr = 0.1\norigin = [0, 0,\n");
  EXPECT_NE(m.find("case.toml:3:"), std::string::npos) << m;
  EXPECT_NE(m.find("TOML syntax error"), std::string::npos) << m;
}

TEST(CaseFile, MissingFileIsNamed) {
  const auto file = sphworks::test::scratch_dir() / "nope.toml";
  const auto m = input_error([&] { CaseConfig::load(file); });
  EXPECT_NE(m.find("nope.toml"), std::string::npos) << m;
  EXPECT_NE(m.find("not found"), std::string::npos) << m;
}

TEST(CaseFile, MissingRequiredKeyNamesKeyAndFile) {
  auto m = load_error("[fluid]\nrho0 = 1000\n");
  EXPECT_NE(m.find("case.toml: lattice.dr: required key missing"), std::string::npos) << m;
  EXPECT_NE(m.find("under [lattice]"), std::string::npos) << m;
  // Per instance, at the line the instance starts.
  m = load_error("lattice.dr = 0.1\n\n[geometry.tank]\nrole = \"solid\"\n");
  EXPECT_NE(m.find("case.toml:3: geometry.tank.type: required key missing"), std::string::npos)
      << m;
  EXPECT_NE(m.find("box"), std::string::npos) << m;
}

TEST(CaseFile, PrecedenceIsSetOverVariantOverFile) {
  const auto file = write_case(kFullCase);
  EXPECT_DOUBLE_EQ(CaseConfig::load(file).real("lattice.dr"), 0.0183);
  const auto fine = CaseConfig::load(file, "fine");
  EXPECT_DOUBLE_EQ(fine.real("lattice.dr"), 0.01);
  EXPECT_DOUBLE_EQ(fine.real("geometry.water.fill_level"), 0.5);
  EXPECT_EQ(fine.where("lattice.dr"), file.string() + ":44 (variant fine)");
  EXPECT_EQ(fine.variant(), "fine");
  const auto set = CaseConfig::load(file, "fine", {"lattice.dr=0.005"});
  EXPECT_DOUBLE_EQ(set.real("lattice.dr"), 0.005);
  EXPECT_EQ(set.where("lattice.dr"), "--set");
  EXPECT_DOUBLE_EQ(set.real("geometry.water.fill_level"), 0.5);  // the variant still applies
  // The later --set wins.
  const auto twice = CaseConfig::load(file, "", {"lattice.dr=0.03", "lattice.dr = 0.02"});
  EXPECT_DOUBLE_EQ(twice.real("lattice.dr"), 0.02);
}

TEST(CaseFile, VariantsAreFlattenedAndValidated) {
  // Dotted keys, a sub-table and an inline table inside variants all flatten alike.
  const auto file = write_case(
      "lattice.dr = 0.1\n[geometry.w]\ntype = \"box\"\nrole = \"fluid\"\n"
      "[variants.a]\ngeometry.w.max = [1, 2, 3]\n"
      "[variants.b.geometry.w]\nmax = [4, 5, 6]\n"
      "[variants.c]\nfluid = { rho0 = 1025 }\n");
  EXPECT_EQ(CaseConfig::load(file, "a").vec3("geometry.w.max"), Vec3(1, 2, 3));
  EXPECT_EQ(CaseConfig::load(file, "b").vec3("geometry.w.max"), Vec3(4, 5, 6));
  EXPECT_DOUBLE_EQ(CaseConfig::load(file, "c").real("fluid.rho0"), 1025.0);
  EXPECT_FALSE(CaseConfig::load(file).has("geometry.w.max"));

  auto m = input_error([&] { CaseConfig::load(file, "d"); });
  EXPECT_NE(m.find("unknown variant \"d\""), std::string::npos) << m;
  EXPECT_NE(m.find("available variants: a, b, c"), std::string::npos) << m;
  // A bad key in any variant is an error, even in one not chosen.
  m = load_error("lattice.dr = 0.1\n[variants.fine]\nlattice.dx = 0.01\n");
  EXPECT_NE(m.find("case.toml:3: lattice.dx (variant fine): unknown key, did you mean lattice.dr?"),
            std::string::npos)
      << m;
  m = load_error("lattice.dr = 0.1\n[variants.fine]\nlattice.dr = -1\n", "fine");
  EXPECT_NE(m.find("case.toml:3: lattice.dr (variant fine): out of range"), std::string::npos)
      << m;
  m = load_error("lattice.dr = 0.1\n", "fine");
  EXPECT_NE(m.find("defines no [variants.NAME]"), std::string::npos) << m;
}

TEST(CaseFile, SetOverridesAreParsedAsTomlValues) {
  const auto file = write_case(kFullCase);
  const auto c = CaseConfig::load(
      file, "", {"lattice.origin=[1,2,3]", "geometry.box.type=cylinder", "output.vtk=true",
                 "case.name=2024", "geometry.extra.type=box", "geometry.extra.role=\"solid\""});
  EXPECT_EQ(c.vec3("lattice.origin"), Vec3(1, 2, 3));
  EXPECT_EQ(c.string("geometry.box.type"), "cylinder");  // a bare word for a string key
  EXPECT_TRUE(c.boolean("output.vtk"));
  EXPECT_EQ(c.string("case.name"), "2024");
  EXPECT_EQ(c.string("geometry.extra.role"), "solid");
  // A new instance from --set comes after the file's.
  EXPECT_EQ(c.instances("geometry"), (std::vector<std::string>{"tank", "water", "box", "extra"}));

  auto m = input_error([&] { CaseConfig::load(file, "", {"lattice.dr=abc"}); });
  EXPECT_NE(m.find("--set lattice.dr=abc: lattice.dr: expected a real number (m)"),
            std::string::npos)
      << m;
  m = input_error([&] { CaseConfig::load(file, "", {"lattice.dr=-2"}); });
  EXPECT_NE(m.find("--set lattice.dr=-2: lattice.dr: out of range"), std::string::npos) << m;
  m = input_error([&] { CaseConfig::load(file, "", {"lattice.dt=0.1"}); });
  EXPECT_NE(m.find("--set lattice.dt=0.1: lattice.dt: unknown key, did you mean lattice.dr?"),
            std::string::npos)
      << m;
  m = input_error([&] { CaseConfig::load(file, "", {"geometry.tank.type=sphere"}); });
  EXPECT_NE(m.find("box, cylinder, mesh, dem"), std::string::npos) << m;
  m = input_error([&] { CaseConfig::load(file, "", {"lattice.dr"}); });
  EXPECT_NE(m.find("--set lattice.dr: expected key=value"), std::string::npos) << m;
  m = input_error([&] { CaseConfig::load(file, "", {"geometry.*.type=box"}); });
  EXPECT_NE(m.find("not a valid key"), std::string::npos) << m;
}

TEST(CaseFile, FromOverridesNeedsNoFile) {
  const auto dir = sphworks::test::scratch_dir();
  const auto c = CaseConfig::from_overrides(
      {"lattice.dr=0.02", "geometry.dam.type=mesh", "geometry.dam.role=solid",
       "geometry.dam.file=dam.stl"},
      dir);
  EXPECT_DOUBLE_EQ(c.real("lattice.dr"), 0.02);
  EXPECT_TRUE(c.file().empty());
  EXPECT_EQ(c.path("geometry.dam.file"), (fs::absolute(dir) / "dam.stl").lexically_normal());
  EXPECT_EQ(CaseConfig::from_overrides({"lattice.dr=1"}, dir / ".").base_dir(),
            fs::absolute(dir).lexically_normal());
  const auto m = input_error([&] { CaseConfig::from_overrides({"fluid.rho0=1000"}, dir); });
  EXPECT_NE(m.find("lattice.dr: required key missing; give it with --set lattice.dr=VALUE"),
            std::string::npos)
      << m;
}

TEST(CaseFile, PathsResolveAgainstTheCaseFile) {
  const auto file = write_case(kFullCase);
  const auto c = CaseConfig::load(file);
  const auto dir = fs::absolute(file).parent_path();
  EXPECT_EQ(c.path("geometry.box.file"), (dir / "meshes" / "box.stl").lexically_normal());
  EXPECT_EQ(c.string("geometry.box.file"), "meshes/box.stl");
  const auto abs = CaseConfig::load(file, "", {"geometry.box.file=/data/b.stl"});
  EXPECT_EQ(abs.path("geometry.box.file"), fs::path("/data/b.stl"));
}

TEST(CaseFile, InstancesKeepFileOrderWhateverTheSyntax) {
  // Dotted keys at the root, an inline table and a header, in this order.
  const auto c = CaseConfig::load(write_case(
      "lattice.dr = 0.1\ngeometry.zeta = { type = \"box\", role = \"solid\" }\n"
      "geometry.alpha.type = \"box\"\ngeometry.alpha.role = \"fluid\"\n"
      "[geometry.mid]\ntype = \"dem\"\nrole = \"terrain\"\nfile = \"valley.asc\"\n"));
  EXPECT_EQ(c.instances("geometry"), (std::vector<std::string>{"zeta", "alpha", "mid"}));
  EXPECT_TRUE(c.instances("lattice").empty());
}

TEST(CaseFile, ResolvedListsEveryKeyGroupedByInstance) {
  const auto c = CaseConfig::load(write_case(kFullCase));
  const auto r = c.resolved();
  auto pos = [&](const std::string& key) {
    const auto it = std::find_if(r.begin(), r.end(), [&](const auto& p) { return p.first == key; });
    return it == r.end() ? -1 : static_cast<int>(it - r.begin());
  };
  // Every default appears, for every instance (this also parses every default of the table).
  for (const auto& s : sphworks::io::case_parameters().specs()) {
    if (s.default_text.empty()) continue;
    if (s.key.find('*') == std::string::npos) {
      EXPECT_GE(pos(s.key), 0) << s.key;
      continue;
    }
    if (s.key.rfind("geometry.*", 0) != 0) continue;  // the case has no instances of others
    for (const std::string inst : {"tank", "water", "box"}) {
      std::string k = s.key;
      k.replace(k.find('*'), 1, inst);
      EXPECT_GE(pos(k), 0) << k;
    }
  }
  for (const auto& [k, v] : r) EXPECT_TRUE(c.has(k)) << k;
  EXPECT_EQ(r.at(static_cast<std::size_t>(pos("lattice.dr"))).second, "0.0183");
  EXPECT_EQ(r.at(static_cast<std::size_t>(pos("geometry.box.file"))).second, "\"meshes/box.stl\"");
  EXPECT_EQ(r.at(static_cast<std::size_t>(pos("fluid.gravity"))).second, "[0, 0, -9.81]");
  EXPECT_GE(pos("domain.max"), 0);
  EXPECT_LT(pos("case.name"), pos("lattice.dr"));
  // All of tank's keys come before water's, water's before box's.
  EXPECT_LT(pos("geometry.tank.translate"), pos("geometry.water.type"));
  EXPECT_LT(pos("geometry.water.translate"), pos("geometry.box.type"));
  EXPECT_LT(pos("geometry.box.translate"), pos("output.vtk"));
  EXPECT_EQ(pos("geometry.tank.radius"), -1);  // optional, not set
}

TEST(ParameterTable, WildcardMatching) {
  const auto& t = sphworks::io::case_parameters();
  ASSERT_NE(t.find("geometry.anything.type"), nullptr);
  EXPECT_EQ(t.find("geometry.anything.type")->key, "geometry.*.type");
  EXPECT_EQ(t.find("geometry.type"), nullptr);
  EXPECT_EQ(t.find("geometry.a.b.type"), nullptr);
  EXPECT_TRUE(t.is_table("geometry"));
  EXPECT_TRUE(t.is_table("geometry.tank"));
  EXPECT_FALSE(t.is_table("geometry.tank.type"));
  EXPECT_FALSE(t.is_table("lattice.dr"));
  EXPECT_EQ(t.suggest("geometry.tank.fil"), "geometry.tank.file");
  EXPECT_EQ(t.suggest("fluid.rho"), "fluid.rho0");
  EXPECT_EQ(t.suggest("qqqqq.zzzz"), "");
  EXPECT_EQ(t.suggest("geometry.tank.sub"), "");  // 3 edits from "min": a different word
  EXPECT_EQ(t.suggest("lattise.dr"), "lattice.dr");

  // An exact key wins over a wildcard one; both coexist.
  ParameterTable own;
  own.add(ParamSpec("body.*.mass", ParamType::Real, "kg", "mass of a body"));
  own.add(ParamSpec("body.ground.mass", ParamType::Int, "kg", "the ground's"));
  EXPECT_EQ(own.find("body.ground.mass")->type, ParamType::Int);
  EXPECT_EQ(own.find("body.boat.mass")->type, ParamType::Real);
}

TEST(ParameterTable, RejectsBadDeclarations) {
  ParameterTable t;
  t.add(ParamSpec("a.b", ParamType::Real, "", "h"));
  EXPECT_THROW(t.add(ParamSpec("a.b", ParamType::Real, "", "h")), Error);     // twice
  EXPECT_THROW(t.add(ParamSpec("a.b.c", ParamType::Real, "", "h")), Error);   // a.b is a value
  EXPECT_THROW(t.add(ParamSpec("a", ParamType::Real, "", "h")), Error);       // a is a table
  EXPECT_THROW(t.add(ParamSpec("a.c", ParamType::Real, "", "h").require().defaults_to("1")),
               Error);
  EXPECT_THROW(t.add(ParamSpec("a.d", ParamType::Bool, "", "h").above(0)), Error);
  EXPECT_THROW(t.add(ParamSpec("a.e", ParamType::Int, "", "h").one_of({"x"})), Error);
  EXPECT_THROW(t.add(ParamSpec("a.f", ParamType::Int, "", "")), Error);       // no help
  EXPECT_THROW(t.add(ParamSpec("*.g", ParamType::Int, "", "h")), Error);
  EXPECT_THROW(t.add(ParamSpec("a..g", ParamType::Int, "", "h")), Error);
  // A default that does not satisfy its own spec is caught when a case uses it.
  t.add(ParamSpec("a.h", ParamType::Real, "", "h").above(0).defaults_to("-1"));
  EXPECT_THROW(CaseConfig::from_overrides({}, ".", t), Error);
}

TEST(CaseFile, AccessorsRejectUndeclaredKeysAndWrongTypes) {
  const auto c = CaseConfig::load(write_case("lattice.dr = 0.1\n"));
  EXPECT_THROW((void)c.real("lattice.dx"), Error);
  EXPECT_THROW((void)c.has("lattice.dx"), Error);
  EXPECT_THROW((void)c.integer("lattice.dr"), Error);
  EXPECT_THROW((void)c.string("lattice.origin"), Error);
  EXPECT_THROW((void)c.boolean("output.compression"), Error);
}

TEST(CaseFileDocs, EveryKeyIsInTheHelpText) {
  const auto& t = sphworks::io::case_parameters();
  const auto help = t.help_text();
  for (const auto& s : t.specs()) {
    std::string shown = s.key;
    if (const auto p = shown.find('*'); p != std::string::npos) shown.replace(p, 1, "NAME");
    EXPECT_NE(help.find(shown), std::string::npos) << s.key;
  }
  EXPECT_NE(help.find("[geometry.NAME]"), std::string::npos);
}

TEST(CaseFileDocs, ReferenceIsCurrent) {
  // docs/case-file.md holds the generated reference between two markers; regenerate it from
  // the table whenever a key changes (the file written below is the new reference).
  const auto doc = sphworks::test::read_text(sphworks::test::source_dir() / "docs" / "case-file.md");
  const std::string begin = "<!-- BEGIN GENERATED -->\n", end = "<!-- END GENERATED -->";
  const auto b = doc.find(begin);
  const auto e = doc.find(end);
  ASSERT_NE(b, std::string::npos) << "docs/case-file.md lacks " << begin;
  ASSERT_NE(e, std::string::npos) << "docs/case-file.md lacks " << end;
  const std::string current = doc.substr(b + begin.size(), e - b - begin.size());
  const std::string generated = sphworks::io::case_parameters().markdown();
  if (current != generated) {
    const auto out = sphworks::test::binary_dir() / "case-file-reference.md";
    sphworks::test::write_text(out, generated);
    FAIL() << "docs/case-file.md is out of date: replace the text between the markers with "
           << out.string();
  }
}

// case.scale: a 1:20 model of a prototype case. Absolute lengths, the geometry's transform and
// the points inside text keys scale by 0.05; times and velocities by sqrt(0.05); areas, a
// discharge by their powers; own-frame sizes, gravity, nu, angles, multiples of dr and
// wall-clock settings do not.
TEST(CaseFile, FroudeScaleOfTheWholeCase) {
  const std::string text =
      "[lattice]\ndr = 0.4\norigin = [10, 20, 30]\nclearance = 0.25\n"
      "[fluid]\nnu = 1e-6\n"
      "[geometry.dam]\ntype = \"box\"\nrole = \"solid\"\nmin = [0, 0, 0]\nmax = [2, 2, 2]\n"
      "translate = [100, 0, 50]\nlayer_spacing = 0.8\n"
      "[solver]\nt_end = 16\nc0 = 150\n"
      "[inflow.in]\ntype = \"velocity\"\npolygon = \"0,0,0; 0,2,0; 0,2,-1.5\"\ndischarge = 20\n"
      "surface_area = 60\n"
      "[output]\ninterval = 0.2\n";
  const auto f = write_case(text);
  const auto plain = CaseConfig::load(f);
  const auto model = CaseConfig::load(f, "", {"case.scale=0.05"});
  const double l = 0.05, sl = std::sqrt(l);
  EXPECT_DOUBLE_EQ(model.real("lattice.dr"), 0.4 * l);
  EXPECT_TRUE(model.vec3("lattice.origin").isApprox(Vec3(10, 20, 30) * l, 1e-15));
  EXPECT_DOUBLE_EQ(model.real("lattice.clearance"), 0.25);  // in dr
  EXPECT_DOUBLE_EQ(model.real("fluid.nu"), 1e-6);            // the same water
  EXPECT_EQ(model.vec3("fluid.gravity"), plain.vec3("fluid.gravity"));
  EXPECT_EQ(model.vec3("geometry.dam.max"), Vec3(2, 2, 2));  // own frame: scaled by `scale`
  EXPECT_DOUBLE_EQ(model.real("geometry.dam.scale"), l);
  EXPECT_TRUE(model.vec3("geometry.dam.translate").isApprox(Vec3(100, 0, 50) * l, 1e-15));
  EXPECT_DOUBLE_EQ(model.real("geometry.dam.layer_spacing"), 0.8 * l);
  EXPECT_DOUBLE_EQ(model.real("solver.t_end"), 16 * sl);
  EXPECT_DOUBLE_EQ(model.real("solver.c0"), 150 * sl);
  EXPECT_DOUBLE_EQ(model.real("output.interval"), 0.2 * sl);
  EXPECT_DOUBLE_EQ(model.real("output.progress_interval"), plain.real("output.progress_interval"));
  EXPECT_DOUBLE_EQ(model.real("inflow.in.discharge"), 20 * l * l * sl);
  EXPECT_DOUBLE_EQ(model.real("inflow.in.surface_area"), 60 * l * l);
  EXPECT_EQ(model.string("inflow.in.polygon"), "0,0,0; 0,0.10000000000000001,0; 0,0.10000000000000001,-0.075000000000000011");
  // Unscaled, nothing moves.
  EXPECT_DOUBLE_EQ(plain.real("lattice.dr"), 0.4);
  EXPECT_EQ(plain.string("inflow.in.polygon"), "0,0,0; 0,2,0; 0,2,-1.5");
}
