// sph-mesh2particles: geometry in (case file, or one mesh on the command line), the fluid
// particle set and the solid surface set out. Thin: parses the command line and calls libs.
#include "sphworks/core/app_main.hpp"
#include "sphworks/core/error.hpp"
#include "sphworks/core/log.hpp"
#include "sphworks/core/version.hpp"
#include "sphworks/geometry/mesh2particles.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/io/file_info.hpp"
#include "sphworks/io/parameters.hpp"

#include "command_line.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <sstream>

using namespace sphworks;

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string toml_string(const std::string& s) {
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') q += '\\';
    q += ch;
  }
  return q + "\"";
}

/// `--fill FILE`: fill the closed vessel FILE with water. The vessel is both the fluid volume
/// and a container whose surface keeps the clearance and goes to sph-wall.
std::vector<std::string> fill_overrides(const std::string& file, double dr, double scale,
                                        double weld, double clearance) {
  std::vector<std::string> o = {"lattice.dr=" + num(dr), "lattice.clearance=" + num(clearance)};
  for (const char* name : {"vessel", "water"}) {
    const std::string g = std::string("geometry.") + name + ".";
    o.push_back(g + "type=mesh");
    o.push_back(g + "file=" + toml_string(file));
    o.push_back(g + "scale=" + num(scale));
    o.push_back(g + "weld=" + num(weld));
  }
  o.push_back("geometry.vessel.role=container");
  o.push_back("geometry.water.role=fluid");
  return o;
}

int run(int argc, char** argv) {
  CLI::App app{
      "sph-mesh2particles: fills fluid volumes with particles on the lattice and hands the solid\n"
      "surfaces to sph-wall.\n\n"
      "  sph-mesh2particles CASE.toml [--variant NAME] [--set KEY=VALUE ...] [--out-dir DIR]\n"
      "  sph-mesh2particles --fill FILE --dr D --out OUT.h5 [--scale S] [--weld TOL] "
      "[--clearance C]\n\n"
      "Writes fluid.h5 (particles) and surfaces.h5 (solid surfaces), plus fluid.vtu and\n"
      "surfaces.vtp for ParaView. Case keys: --help-case, or docs/case-file.md.\n"
      "Exit codes: 0 success, 2 bad usage or input, 1 runtime failure.",
      "sph-mesh2particles"};
  std::string case_file, variant, out_dir, fill_file, out_file, info_file, record;
  std::vector<std::string> sets;
  double dr = 0, scale = 1, weld = 0, clearance = 0.25;
  bool help_case = false;
  app.add_option("case", case_file, "case file (TOML)");
  app.add_option("--variant", variant, "named variant of the case ([variants.NAME])");
  app.add_option("--set", sets, "override a case key, e.g. --set lattice.dr=0.02")->take_all();
  app.add_option("--out-dir,-o", out_dir, "output directory (default: runs/<case>/<variant>)");
  auto* fill = app.add_option("--fill", fill_file, "fill this closed mesh (STL/OBJ/PLY/STEP/IGES/BREP)");
  app.add_option("--dr", dr, "lattice spacing in m (with --fill)");
  app.add_option("--out", out_file, "output particle file (with --fill), e.g. water.h5");
  app.add_option("--scale", scale, "scale of the mesh file, e.g. 0.001 for mm (with --fill)");
  app.add_option("--weld", weld, "weld vertices closer than TOL m (with --fill)");
  app.add_option("--clearance", clearance,
                 "clearance from the surface in multiples of dr (with --fill, default 0.25)");
  app.add_option("--info", info_file, "summarise a particle or surface file (.h5) and exit");
  app.add_flag("--help-case", help_case, "list every case-file key and exit");
  apps::add_record_option(app, record);
  apps::CommonFlags common;
  apps::add_common_flags(app, common);
  if (const auto done = apps::parse_command_line(app, argc, argv)) return *done;
  if (!info_file.empty()) {
    std::cout << io::describe_file(info_file);
    return kExitOk;
  }
  if (help_case) {
    std::cout << io::case_parameters().help_text();
    return kExitOk;
  }

  Log log(std::cerr, common.quiet ? LogLevel::Warn : LogLevel::Info);
  io::CaseConfig config = [&] {
    if (*fill) {
      if (!case_file.empty())
        throw InputError("sph-mesh2particles: give either a case file or --fill, not both");
      if (out_file.empty())
        throw InputError("sph-mesh2particles: --fill needs --out OUT.h5");
      if (!(dr > 0))
        throw InputError("sph-mesh2particles: --dr must be a positive spacing in m, got " + num(dr));
      auto o = fill_overrides(fill_file, dr, scale, weld, clearance);
      o.insert(o.end(), sets.begin(), sets.end());
      return io::CaseConfig::from_overrides(o, std::filesystem::current_path());
    }
    if (case_file.empty())
      throw InputError("sph-mesh2particles: no case file given; usage: sph-mesh2particles "
                       "CASE.toml, or --fill FILE --dr D --out OUT.h5 (see --help)");
    return io::CaseConfig::load(case_file, variant, sets);
  }();

  geometry::Mesh2ParticlesOutputs out;
  if (*fill) {
    std::filesystem::path f = out_file;
    if (f.extension() != ".h5") f += ".h5";
    const auto stem = f.parent_path() / f.stem();
    out = {f, stem.string() + "-surfaces.h5", stem.string() + ".vtu",
           stem.string() + "-surfaces.vtp"};
  } else {
    const std::filesystem::path dir = apps::run_dir_of(config, variant, out_dir);
    out = geometry::output_paths(dir);
  }

  log.info("sph-mesh2particles ", version(), ": ",
           *fill ? fill_file : config.file().string(), variant.empty() ? "" : " variant ", variant);
  // Generated pieces (a spillway) go to the run folder as STEP and STL, for CAD and ParaView.
  const auto result = geometry::mesh_to_particles(
      config, log, *fill ? std::filesystem::path() : out.fluid_h5.parent_path() / "geometry");
  geometry::write_outputs(result, out, config.boolean("output.vtk"),
                          static_cast<int>(config.integer("output.compression")));
  log.info(geometry::summary_text(result));
  log.info("wrote ", out.fluid_h5.string(), " and ", out.surfaces_h5.string(),
           config.boolean("output.vtk") ? " (+ .vtu/.vtp for ParaView)" : "");
  if (!record.empty()) io::write_key_record(config, record);
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return run_guarded([&] { return run(argc, argv); });
}
