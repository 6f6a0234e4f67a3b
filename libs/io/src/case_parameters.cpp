// THE table of every case-file key. Parsing, --set, --help-case and docs/case-file.md all come
// from here: to add a key, add one line below (in the section it belongs to), then regenerate
// the reference in docs/case-file.md (the test CaseFileDocs.ReferenceIsCurrent says how).
//
// Units: SI; "dr" means multiples of the lattice spacing lattice.dr; "deg" degrees.
#include "sphworks/io/parameters.hpp"

namespace sphworks::io {

namespace {

using T = ParamType;
using P = ParamSpec;

void case_section(ParameterTable& t) {
  t.describe_section("case", "Identification of the case, copied into every output file.");
  t.add(P("case.name", T::String, "",
          "Case name written into every output file; empty: the case file's name without its "
          "extension.")
            .defaults_to("\"\""));
  t.add(P("case.description", T::String, "", "Free text describing the case, for the run manifest.")
            .defaults_to("\"\""));
}

void lattice_section(ParameterTable& t) {
  t.describe_section("lattice",
                     "The Cartesian lattice particles start on: nodes at origin + (i + 1/2) dr "
                     "along each axis.");
  t.add(P("lattice.dr", T::Real, "m",
          "Particle spacing δr; every length given in `dr` refers to it.")
            .above(0)
            .require());
  t.add(P("lattice.origin", T::Vec3, "m",
          "Lattice origin. Put it on a corner of the fluid (e.g. a tank corner) so that no node "
          "falls on a surface.")
            .defaults_to("[0, 0, 0]"));
  t.add(P("lattice.clearance", T::Real, "dr",
          "Smallest distance kept between a fluid particle and a solid surface.")
            .at_least(0)
            .defaults_to("0.25"));
}

void fluid_section(ParameterTable& t) {
  t.describe_section("fluid", "Fluid properties and the initial state.");
  t.add(P("fluid.rho0", T::Real, "kg/m^3", "Reference density ρ0.").above(0).defaults_to("1000"));
  t.add(P("fluid.initial_velocity", T::Vec3, "m/s", "Initial velocity of every fluid particle.")
            .defaults_to("[0, 0, 0]"));
  t.add(P("fluid.gravity", T::Vec3, "m/s^2",
          "Gravitational acceleration; it also sets the hydrostatic initial pressure.")
            .defaults_to("[0, 0, -9.81]"));
}

void domain_section(ParameterTable& t) {
  t.describe_section("domain", "The computational box and its periodic axes.");
  t.add(P("domain.min", T::Vec3, "m",
          "Lower corner of the domain; when absent, that of the bounding box of all geometry."));
  t.add(P("domain.max", T::Vec3, "m",
          "Upper corner of the domain; when absent, that of the bounding box of all geometry."));
  t.add(P("domain.periodic", T::StringList, "",
          "Axes along which the domain is periodic; each period (max - min) must be a whole "
          "number of dr.")
            .one_of({"x", "y", "z"})
            .defaults_to("[]"));
}

void geometry_section(ParameterTable& t) {
  t.describe_section("geometry",
                     "One table per piece of geometry, e.g. [geometry.tank]. NAME (letters, "
                     "digits, '_', '-') is the body name of the piece's wall particles; pieces "
                     "are processed in file order. A piece is scaled, then rotated, then "
                     "translated.");
  t.add(P("geometry.*.type", T::String, "",
          "Shape: `box` (min, max), `cylinder` (center, axis, radius, height), `mesh` (a surface "
          "file: STL, OBJ, PLY, or CAD: STEP, IGES, BREP), `dem` (a terrain grid: GeoTIFF or "
          "ESRI ASCII).")
            .one_of({"box", "cylinder", "mesh", "dem"})
            .require());
  t.add(P("geometry.*.role", T::String, "",
          "`fluid`: a volume to fill with particles; `solid`: a closed obstacle, fluid outside; "
          "`container`: fluid inside (a tank); `terrain`: an open surface, fluid above.")
            .one_of({"fluid", "solid", "container", "terrain"})
            .require());
  t.add(P("geometry.*.file", T::Path, "",
          "The surface file of a `mesh` or the grid file of a `dem`, relative to the case file."));
  t.add(P("geometry.*.min", T::Vec3, "m", "Lower corner of a `box`."));
  t.add(P("geometry.*.max", T::Vec3, "m", "Upper corner of a `box`."));
  t.add(P("geometry.*.center", T::Vec3, "m", "Centre of the base of a `cylinder`."));
  t.add(P("geometry.*.axis", T::Vec3, "", "Axis direction of a `cylinder` (normalised on use).")
            .defaults_to("[0, 0, 1]"));
  t.add(P("geometry.*.radius", T::Real, "m", "Radius of a `cylinder`.").above(0));
  t.add(P("geometry.*.height", T::Real, "m", "Height of a `cylinder` along its axis.").above(0));
  t.add(P("geometry.*.segments", T::Int, "", "Number of facets around a `cylinder`.")
            .at_least(8)
            .defaults_to("64"));
  t.add(P("geometry.*.open_faces", T::StringList, "",
          "Faces of a `box` container left without a wall, e.g. [\"+z\"] for an open-top tank.")
            .one_of({"-x", "+x", "-y", "+y", "-z", "+z"})
            .defaults_to("[]"));
  t.add(P("geometry.*.fill_level", T::Real, "m",
          "Cut a `fluid` piece at this elevation (z): only the part below is filled."));
  t.add(P("geometry.*.scale", T::Real, "",
          "Uniform scale factor about the origin (e.g. 0.001 for a mesh in millimetres).")
            .above(0)
            .defaults_to("1"));
  t.add(P("geometry.*.rotate", T::Vec3, "deg",
          "Rotation about the fixed x, then y, then z axes, after scaling.")
            .defaults_to("[0, 0, 0]"));
  t.add(P("geometry.*.translate", T::Vec3, "m", "Translation, applied last.")
            .defaults_to("[0, 0, 0]"));
  t.add(P("geometry.*.weld", T::Real, "m",
          "Weld `mesh` vertices closer than this, closing cracks between facets; 0 merges only "
          "identical vertices.")
            .at_least(0)
            .defaults_to("0"));
  t.add(P("geometry.*.cad_mesh_size", T::Real, "dr",
          "Target edge length of gmsh's surface mesh of a CAD file (STEP, IGES, BREP).")
            .above(0)
            .defaults_to("0.5"));
  t.add(P("geometry.*.nodata", T::String, "",
          "No-data cells of a `dem`: `error` refuses the grid, `interpolate` fills them from the "
          "surrounding valid cells (GDAL's inverse-distance FillNodata), `fill` uses nodata_fill.")
            .one_of({"error", "interpolate", "fill"})
            .defaults_to("\"error\""));
  t.add(P("geometry.*.nodata_fill", T::Real, "m",
          "Elevation given to no-data cells of a `dem` when nodata = \"fill\"."));
  t.add(P("geometry.*.layers", T::Int, "",
          "sph-wall: fictitious particle layers behind the wall layer of a solid, container or "
          "terrain (the paper: 3 in the tank, 1 in the valley).")
            .at_least(0)
            .at_most(16)
            .defaults_to("3"));
  t.add(P("geometry.*.layer_spacing", T::Real, "m",
          "sph-wall: distance between successive layers along the normal (the paper's valley: "
          "one layer at 2 dr); default dr.")
            .above(0));
  t.add(P("geometry.*.project_to", T::String, "",
          "Target CRS of a `dem` given in geographic degrees, e.g. \"EPSG:32631\" (UTM zone "
          "31N); the grid is reprojected into it."));
}

void output_section(ParameterTable& t) {
  t.describe_section("output", "Where and how the stages write their files.");
  t.add(P("output.vtk", T::Bool, "",
          "Also write VTK files (.vtu, .vtp) for ParaView next to the HDF5 files.")
            .defaults_to("true"));
  t.add(P("output.compression", T::Int, "",
          "HDF5 deflate level of particle files: 0 none, 9 smallest.")
            .at_least(0)
            .at_most(9)
            .defaults_to("4"));
}

ParameterTable build() {
  ParameterTable t;
  case_section(t);
  lattice_section(t);
  fluid_section(t);
  domain_section(t);
  geometry_section(t);
  output_section(t);
  return t;
}

}  // namespace

const ParameterTable& case_parameters() {
  // Built once on first use (thread-safe static initialisation) and never modified.
  static const ParameterTable table = build();
  return table;
}

}  // namespace sphworks::io
