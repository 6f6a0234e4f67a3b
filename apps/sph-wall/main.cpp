// sph-wall: the solid surfaces of a run in, wall particles and fictitious layers out.
// Thin: parses the command line and calls libs.
#include "sphworks/core/app_main.hpp"
#include "sphworks/core/error.hpp"
#include "sphworks/core/log.hpp"
#include "sphworks/core/version.hpp"
#include "sphworks/geometry/wall_stage.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/io/parameters.hpp"
#include "sphworks/io/vtk_writer.hpp"

#include "command_line.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

using namespace sphworks;
namespace fs = std::filesystem;

namespace {

int run(int argc, char** argv) {
  CLI::App app{
      "sph-wall: one layer of wall particles on each solid surface and N fictitious layers\n"
      "behind it, offset along the normals.\n\n"
      "  sph-wall CASE.toml [--variant NAME] [--set KEY=VALUE ...] [--run-dir DIR]\n"
      "  sph-wall --surface FILE --dr D --layers N [--layer-spacing S]\n"
      "           [--fluid-side inside|outside|up] [--layout surface|lattice] --out OUT.h5\n\n"
      "With a case, reads DIR/surfaces.h5 and DIR/fluid.h5 (from sph-mesh2particles; DIR\n"
      "defaults to runs/<case>/<variant>) and writes DIR/walls.h5 and DIR/walls.vtu. FILE is\n"
      "any mesh, CAD or DEM file sph-mesh2particles reads, or a surfaces.h5. S in metres.\n"
      "Exit codes: 0 success, 2 bad usage or input, 1 runtime failure.",
      "sph-wall"};
  std::string case_file, variant, run_dir, surface, out_file, side, record, layout = "surface";
  std::vector<std::string> sets;
  double dr = 0, spacing = 0, scale = 1, weld = 0;
  int layers = 3;
  bool no_vtk = false;
  app.add_option("case", case_file, "case file (TOML)");
  app.add_option("--variant", variant, "named variant of the case");
  app.add_option("--set", sets, "override a case key, e.g. --set geometry.tank.layers=3")->take_all();
  app.add_option("--run-dir", run_dir, "run folder (default: runs/<case>/<variant>)");
  auto* surf = app.add_option("--surface", surface, "one surface file instead of a case");
  app.add_option("--dr", dr, "particle spacing in m (with --surface)");
  app.add_option("--layers", layers, "fictitious layers (with --surface, default 3)");
  app.add_option("--layer-spacing", spacing, "layer spacing in m (with --surface, default dr)");
  app.add_option("--fluid-side", side, "inside, outside or up (with --surface)");
  app.add_option("--layout", layout,
                 "surface (wall layer on the surface, default) or lattice (the fluid lattice "
                 "continued behind it, for the Adami boundary; with --surface)");
  app.add_option("--scale", scale, "scale of the mesh file (with --surface)");
  app.add_option("--weld", weld, "weld vertices closer than TOL m (with --surface)");
  app.add_option("--out", out_file, "output file (with --surface), e.g. walls.h5");
  app.add_flag("--no-vtk", no_vtk, "do not write the .vtu file");
  apps::add_record_option(app, record);
  apps::CommonFlags common;
  apps::add_common_flags(app, common);
  if (const auto done = apps::parse_command_line(app, argc, argv)) return *done;
  Log log(std::cerr, common.quiet ? LogLevel::Warn : LogLevel::Info);

  geometry::WallStageInput input;
  fs::path out, vtu;
  bool vtk = !no_vtk;
  int compression = 4;
  std::optional<io::CaseConfig> case_config;  // with a case: what --record writes
  if (*surf) {
    if (!case_file.empty())
      throw InputError("sph-wall: give either a case file or --surface, not both");
    if (!(dr > 0)) throw InputError("sph-wall: --dr must be a positive spacing in m (see --help)");
    if (layers < 0 || layers > 16) throw InputError("sph-wall: --layers must be 0..16");
    if (spacing < 0) throw InputError("sph-wall: --layer-spacing must be positive (m)");
    if (out_file.empty()) throw InputError("sph-wall: --surface needs --out OUT.h5");
    if (layout != "surface" && layout != "lattice")
      throw InputError("sph-wall: --layout must be surface or lattice, not '" + layout + "'");
    input.surfaces = geometry::surfaces_from_file(surface, side, scale, dr, weld);
    input.options.dr = dr;
    for (std::size_t b = 0; b < input.surfaces.bodies.size(); ++b) {
      geometry::WallBodySpec s;
      s.name = input.surfaces.bodies[b].name;
      s.body_index = static_cast<int>(b);
      s.side = input.surfaces.bodies[b].fluid_side;
      s.layers = layers;
      s.layer_spacing = spacing > 0 ? spacing : dr;
      if (layout == "lattice") s.layout = geometry::WallLayout::Lattice;
      input.specs.push_back(s);
    }
    out = out_file;
    if (out.extension() != ".h5") out += ".h5";
    vtu = out.parent_path() / (out.stem().string() + ".vtu");
    log.info("sph-wall ", version(), ": ", surface);
  } else {
    if (case_file.empty())
      throw InputError("sph-wall: no case file given; usage: sph-wall CASE.toml, or "
                       "--surface FILE --dr D --layers N --out OUT.h5 (see --help)");
    const auto& config = case_config.emplace(io::CaseConfig::load(case_file, variant, sets));
    const fs::path dir = apps::run_dir_of(config, variant, run_dir);
    const fs::path surfaces = dir / "surfaces.h5", fluid = dir / "fluid.h5";
    for (const auto& f : {surfaces, fluid})
      if (!fs::exists(f))
        throw InputError(input_message(f.string(), "", "not found",
                                       "run sph-mesh2particles on the case first (same --variant "
                                       "and --set), or give --run-dir"));
    input = geometry::wall_input_from_case(config, io::read_surface_file(surfaces),
                                           io::read_particle_file(fluid), fluid.string());
    out = dir / "walls.h5";
    vtu = dir / "walls.vtu";
    vtk = vtk && config.boolean("output.vtk");
    compression = static_cast<int>(config.integer("output.compression"));
    log.info("sph-wall ", version(), ": ", config.file().string(),
             variant.empty() ? "" : " variant ", variant);
  }

  const auto result = geometry::make_walls(input, log);
  io::write_particle_file(out, result.walls.particles, result.walls.meta, compression);
  if (vtk) io::write_particles_vtu(vtu, result.walls.particles, result.walls.meta);
  log.info(geometry::wall_summary_text(result, input.surfaces));
  log.info("wrote ", out.string(), vtk ? " (+ " + vtu.filename().string() + " for ParaView)" : "");
  if (!record.empty()) {
    if (!case_config) throw InputError("sph-wall: --record needs a case file");
    io::write_key_record(*case_config, record);
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return run_guarded([&] { return run(argc, argv); });
}
