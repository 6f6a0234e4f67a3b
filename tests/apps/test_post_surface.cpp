// End-to-end tests of sph-post surface on a small synthetic run folder made here
// (out/snap_*.h5 written with io::write_particle_file): the snapshots picked by
// --from/--to/--every, the .vtp files read back with VTK's reader, the .pvd parsed as XML
// (vtkXMLDataParser; plain VTK has no PVD reader) with every file it names present and
// readable, masses filled from fluid.h5, and bad input refused with one line and exit 2 without
// touching what an earlier run wrote.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/io/particle_file.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace sphworks;
using sphworks::test::expect_one_line_input_error;
using sphworks::test::quote;
using sphworks::test::run;

namespace {

constexpr double kDr = 0.02;

std::string exe() { return quote(sphworks::test::app("sph-post")) + " surface "; }

// A block of nx * ny * layers fluid particles over a floor of wall particles: its surface's
// top lies at layers * dr.
ParticleSet block(int layers) {
  ParticleSet ps;
  const int nx = 12, ny = 10;
  for (int k = -3; k < layers; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t n = ps.size();
        ps.resize(n + 1);
        ps.id[n] = n;
        ps.kind[n] = k < 0 ? Kind::Wall : Kind::Fluid;
        ps.position[n] = kDr * Vec3(i + 0.5, j + 0.5, k + 0.5);
        ps.velocity[n] = k < 0 ? Vec3::Zero() : Vec3(0.5, 0, 0);
        ps.density[n] = 1000;
        ps.mass[n] = 1000 * kDr * kDr * kDr;
      }
  return ps;
}

io::ParticleMetadata meta(double time, std::int64_t step) {
  io::ParticleMetadata m;
  m.dr = kDr;
  m.time = time;
  m.step = step;
  m.case_name = "surface-test";
  return m;
}

// RUN/out/snap_0000{00,10,20,30}.h5 at t = 0, 0.1, 0.2, 0.3 with 6, 7, 8, 9 layers of water.
fs::path make_run(const fs::path& dir) {
  fs::create_directories(dir / "out");
  for (int s = 0; s < 4; ++s) {
    char name[32];
    std::snprintf(name, sizeof name, "snap_%06d.h5", 10 * s);
    io::write_particle_file(dir / "out" / name, block(6 + s), meta(0.1 * s, 10 * s));
  }
  return dir;
}

vtkSmartPointer<vtkPolyData> read_vtp(const fs::path& p) {
  vtkNew<vtkXMLPolyDataReader> r;
  r->SetFileName(p.c_str());
  r->Update();
  return r->GetOutput();
}

double top_z(vtkPolyData* pd) {
  double b[6];
  pd->GetBounds(b);
  return b[5];
}

struct PvdEntry {
  double time;
  std::string file;
};

// The DataSet entries of a .pvd, through VTK's XML parser.
std::vector<PvdEntry> read_pvd(const fs::path& p) {
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(p.c_str());
  EXPECT_EQ(parser->Parse(), 1) << p;
  vtkXMLDataElement* root = parser->GetRootElement();
  std::vector<PvdEntry> out;
  if (!root) return out;
  EXPECT_STREQ(root->GetName(), "VTKFile");
  EXPECT_STREQ(root->GetAttribute("type"), "Collection");
  vtkXMLDataElement* c = root->FindNestedElementWithName("Collection");
  if (!c) {
    ADD_FAILURE() << "no Collection in " << p;
    return out;
  }
  for (int i = 0; i < c->GetNumberOfNestedElements(); ++i) {
    vtkXMLDataElement* e = c->GetNestedElement(i);
    EXPECT_STREQ(e->GetName(), "DataSet");
    double t = NAN;
    EXPECT_EQ(e->GetScalarAttribute("timestep", t), 1);
    out.push_back({t, e->GetAttribute("file") ? e->GetAttribute("file") : ""});
  }
  return out;
}

}  // namespace

TEST(SphPostSurface, SelectionFilesAndSeries) {
  const auto run_dir = make_run(sphworks::test::scratch_dir());
  EXPECT_EQ(run(exe() + "--help").exit_code, 0);

  // --from/--to/--every: 0.1, 0.2, 0.3 in range, every 2nd: 0.1 and 0.3.
  const auto r = run(exe() + quote(run_dir) + " --from 0.05 --to 0.35 --every 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("surface 1/2: snap_000010.h5"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("surface 2/2: snap_000030.h5"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("wendland kernel, h = 1.5 dr"), std::string::npos) << r.output;
  const fs::path out = run_dir / "post" / "surface";
  EXPECT_FALSE(fs::exists(out / "surface_000000.vtp"));
  EXPECT_FALSE(fs::exists(out / "surface_000020.vtp"));
  const auto pvd = read_pvd(out / "surface.pvd");
  ASSERT_EQ(pvd.size(), 2u);
  EXPECT_DOUBLE_EQ(pvd[0].time, 0.1);
  EXPECT_DOUBLE_EQ(pvd[1].time, 0.3);
  const int layers[2] = {7, 9};
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(fs::exists(out / pvd[i].file)) << pvd[i].file;
    const auto pd = read_vtp(out / pvd[i].file);
    ASSERT_GT(pd->GetNumberOfPolys(), 100) << pvd[i].file;
    EXPECT_NEAR(top_z(pd), layers[i] * kDr, 0.25 * kDr) << pvd[i].file;
    EXPECT_DOUBLE_EQ(pd->GetFieldData()->GetArray("TimeValue")->GetTuple1(0), pvd[i].time);
    EXPECT_DOUBLE_EQ(pd->GetFieldData()->GetArray("spacing")->GetTuple1(0), kDr / 2);
    EXPECT_NE(pd->GetPointData()->GetArray("velocity"), nullptr);
  }
  // No temporary file is left behind.
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();

  // Every snapshot into another folder, another kernel, spacing and level.
  const fs::path other = run_dir / "elsewhere";
  const auto all = run(exe() + "-q " + quote(run_dir) + " --out " + quote(other) +
                       " --kernel quartic --alpha 1.2 --spacing 0.008 --level 0.4");
  ASSERT_EQ(all.exit_code, 0) << all.output;
  EXPECT_EQ(all.output, "");  // -q: no progress
  const auto series = read_pvd(other / "surface.pvd");
  ASSERT_EQ(series.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(series[i].time, 0.1 * i);
    const auto pd = read_vtp(other / series[i].file);
    EXPECT_NEAR(top_z(pd), (6 + i) * kDr, 0.5 * kDr) << series[i].file;
    EXPECT_DOUBLE_EQ(pd->GetFieldData()->GetArray("h")->GetTuple1(0), 1.2 * kDr);
    EXPECT_DOUBLE_EQ(pd->GetFieldData()->GetArray("level")->GetTuple1(0), 0.4);
  }
}

// A case with periodic x and y (the block fills one period): the surface continues across those
// faces — the water's top spans the whole period and no skin closes it at x, y = 0 or the
// period's end (every point normal vertical); without the case it closes there.
TEST(SphPostSurface, PeriodicAxesOfTheCase) {
  const auto run_dir = make_run(sphworks::test::scratch_dir());
  const fs::path case_file = run_dir / "periodic.toml";
  sphworks::test::write_text(case_file,
                             "[case]\nname = \"surface-periodic\"\n[lattice]\ndr = 0.02\n"
                             "[domain]\nmin = [0.0, 0.0, -0.1]\nmax = [0.24, 0.2, 0.4]\n"
                             "periodic = [\"x\", \"y\"]\n");
  const auto normals_off_vertical = [](vtkPolyData* pd) {
    vtkDataArray* n = pd->GetPointData()->GetArray("Normals");
    EXPECT_NE(n, nullptr);
    int off = 0;
    for (vtkIdType i = 0; n && i < n->GetNumberOfTuples(); ++i)
      off += std::abs(n->GetTuple3(i)[2]) < 0.99;
    return off;
  };
  const auto r = run(exe() + quote(run_dir) + " --case " + quote(case_file) + " --to 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("periodic along x y"), std::string::npos) << r.output;
  const auto pd = read_vtp(run_dir / "post/surface/surface_000000.vtp");
  double b[6];
  pd->GetBounds(b);
  EXPECT_NEAR(b[0], 0, 1e-6);
  EXPECT_NEAR(b[1], 0.24, 1e-6);
  EXPECT_NEAR(b[2], 0, 1e-6);
  EXPECT_NEAR(b[3], 0.2, 1e-6);
  EXPECT_NEAR(b[5], 6 * kDr, 0.25 * kDr);
  EXPECT_EQ(normals_off_vertical(pd), 0);

  const auto closed = run(exe() + "-q " + quote(run_dir) + " --to 0");
  ASSERT_EQ(closed.exit_code, 0) << closed.output;
  EXPECT_GT(normals_off_vertical(read_vtp(run_dir / "post/surface/surface_000000.vtp")), 0);
}

TEST(SphPostSurface, MassesFromFluidH5) {
  // A snapshot written as sph-solve writes it by default: no mass. fluid.h5 holds it.
  const auto dir = sphworks::test::scratch_dir();
  fs::create_directories(dir / "out");
  const ParticleSet ps = block(5);
  io::write_particle_file(dir / "fluid.h5", ps, meta(0, 0));
  io::write_particle_file(dir / "out" / "snap_000000.h5", ps, meta(0, 0), 0,
                          std::vector<std::string>{"id", "kind", "position", "velocity", "density"});
  const auto r = run(exe() + quote(dir));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NEAR(top_z(read_vtp(dir / "post/surface/surface_000000.vtp")), 5 * kDr, 0.25 * kDr);

  // Without fluid.h5 the mass is nowhere: refused, naming the snapshot and the dataset.
  fs::remove(dir / "fluid.h5");
  expect_one_line_input_error(run(exe() + quote(dir)), {"snap_000000.h5", "mass"});
  // No density either: refused.
  io::write_particle_file(dir / "out" / "snap_000000.h5", ps, meta(0, 0), 0,
                          std::vector<std::string>{"id", "kind", "position", "mass"});
  expect_one_line_input_error(run(exe() + quote(dir)), {"snap_000000.h5", "density"});
}

TEST(SphPostSurface, BadInputIsOneLineAndKeepsEarlierOutput) {
  const auto run_dir = make_run(sphworks::test::scratch_dir());
  ASSERT_EQ(run(exe() + "-q " + quote(run_dir)).exit_code, 0);
  const fs::path pvd = run_dir / "post" / "surface" / "surface.pvd";
  const std::string before = sphworks::test::read_text(pvd);
  ASSERT_FALSE(before.empty());

  const std::string r = quote(run_dir);
  expect_one_line_input_error(run(exe() + r + " --level 1.5"), {"--level"});
  expect_one_line_input_error(run(exe() + r + " --level 0"), {"--level"});
  expect_one_line_input_error(run(exe() + r + " --spacing 0.0001"), {"--spacing", "dr/16"});
  expect_one_line_input_error(run(exe() + r + " --spacing 1"), {"--spacing"});
  expect_one_line_input_error(run(exe() + r + " --spacing -1"), {"--spacing"});
  expect_one_line_input_error(run(exe() + r + " --alpha -2"), {"--alpha"});
  expect_one_line_input_error(run(exe() + r + " --kernel gaussian"), {"gaussian"});
  expect_one_line_input_error(run(exe() + r + " --from 5"), {"no snapshot", "0.3"});
  expect_one_line_input_error(run(exe() + r + " --every 0"), {"--every"});
  expect_one_line_input_error(run(exe() + quote(run_dir / "nowhere")), {"nowhere"});
  EXPECT_EQ(run(exe()).exit_code, 2);  // RUN_DIR is required
  // A corrupt snapshot: named, and nothing of the earlier output is lost.
  sphworks::test::write_text(run_dir / "out" / "snap_000040.h5", "not HDF5");
  expect_one_line_input_error(run(exe() + r), {"snap_000040.h5"});
  EXPECT_EQ(sphworks::test::read_text(pvd), before);
  for (const auto& e : read_pvd(pvd)) EXPECT_GT(read_vtp(pvd.parent_path() / e.file)->GetNumberOfPolys(), 0);
}
