// THE table of every case-file key. Parsing, --set, --help-case and docs/case-file.md all come
// from here: to add a key, add one line below (in the section it belongs to), then regenerate
// the reference in docs/case-file.md (the test CaseFileDocs.ReferenceIsCurrent says how).
//
// Units: SI; "dr" means multiples of the lattice spacing lattice.dr; "deg" degrees.
#include "sphworks/io/parameters.hpp"
#include "case_parameters_parts.hpp"

#include <string>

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
  t.add(P("case.scale", T::Real, "",
          "Froude scale of the run against the case as written (e.g. 0.05 for a 1:20 model of a "
          "prototype case): every absolute length, the geometries' scale and translation and "
          "dr x this; times and velocities x its square root; areas x its square; discharges "
          "x its 5/2 power. Gravity, rho0, nu, angles and multiples of dr stay.")
            .above(0)
            .defaults_to("1"));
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
  t.add(P("fluid.nu", T::Real, "m^2/s", "Kinematic viscosity ν (water: 1e-6).")
            .at_least(0)
            .defaults_to("1e-6"));
  t.add(P("fluid.hydrostatic_level", T::Real, "m",
          "sph-solve: elevation (along -gravity) of the free surface of the initial hydrostatic "
          "state; when absent, the highest fluid particle plus dr/2."));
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
  t.add(P("domain.open_faces", T::StringList, "",
          "sph-solve: faces of the domain box where fluid particles leave: they are deleted and "
          "counted (e.g. [\"+z\"] for an open-top tank). Other non-periodic faces are walls: a "
          "fluid particle beyond one stops the run.")
            .one_of({"-x", "+x", "-y", "+y", "-z", "+z"})
            .defaults_to("[]"));
  t.add(P("domain.stop_faces", T::StringList, "",
          "sph-solve: faces of the domain box where a fluid particle beyond stops the run with "
          "a checkpoint (the same as a wall face, named for faces without a wall).")
            .one_of({"-x", "+x", "-y", "+y", "-z", "+z"})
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
          "ESRI ASCII), `spillway` (the parametric ski-jump spillway, docs/spillway.md).")
            .one_of({"box", "cylinder", "mesh", "dem", "spillway"})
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
  t.add(P("geometry.*.wall_layout", T::String, "",
          "sph-wall: `surface` puts the wall layer on the surface and the layers along the "
          "normals (made for the dynamic boundary); `lattice` continues the fluid lattice "
          "behind the surface, (k + 1/2) dr deep with unit volumes, and takes the nodes in "
          "front of it that the fluid's clearance leaves out, so that fluid and walls fill the "
          "lattice: the dummy-particle layout the Adami boundary needs to hold still water "
          "still (docs/walls.md).")
            .one_of({"surface", "lattice"})
            .defaults_to("\"surface\""));
  t.add(P("geometry.*.project_to", T::String, "",
          "Target CRS of a `dem` given in geographic degrees, e.g. \"EPSG:32631\" (UTM zone "
          "31N); the grid is reprojected into it."));
  detail::spillway_keys(t);
}

void solver_section(ParameterTable& t) {
  t.describe_section("solver",
                     "sph-solve: the scheme and its options. A preset fills every key of this "
                     "section that the case does not set (docs/wcsph.md, \"Presets\").");
  t.add(P("solver.scheme", T::String, "",
          "`wcsph`: weakly compressible SPH; `isph`: truly incompressible SPH, a projection with "
          "a pressure Poisson equation solved by hypre (docs/isph.md).")
            .one_of({"wcsph", "isph"})
            .defaults_to("\"wcsph\""));
  t.add(P("solver.preset", T::String, "",
          "`seed`: the paper's WCSPH (quartic, α 1.5, c0 60, factor 16, no diffusion); "
          "`recommended`: the best flow and pressure measured (Wendland, Fourtakas δ-SPH, shifting, Adami walls); `dualsphysics`: the "
          "physics of DualSPHysics's dam break (cubic, h = √3 dr, artificial viscosity 0.1, "
          "Fourtakas δ 0.1); `none`: the table defaults. With scheme `isph`: `seed` is the paper's "
          "ISPH (cubic, α 1.0, dt 1e-3 s, factor 16, the symmetric corrector of eq. 24) and "
          "`recommended` Wendland α 2, factor 20, the corrected gradient and shifting.")
            .one_of({"seed", "recommended", "dualsphysics", "none"})
            .defaults_to("\"recommended\""));
  t.add(P("solver.kernel", T::String, "", "Smoothing kernel.")
            .one_of({"quartic", "cubic", "wendland"})
            .defaults_to("\"wendland\""));
  t.add(P("solver.alpha", T::Real, "", "Smoothing length h = alpha dr.")
            .above(0)
            .defaults_to("1.5"));
  t.add(P("solver.c0", T::Real, "m/s",
          "Numerical speed of sound; 0: sound_speed_factor × max(√(|g| H), max |u0|), H the "
          "initial water depth.")
            .at_least(0)
            .defaults_to("0"));
  t.add(P("solver.sound_speed_factor", T::Real, "", "Multiplier of the automatic c0.")
            .above(0)
            .defaults_to("10"));
  t.add(P("solver.gamma", T::Real, "", "Exponent of the Tait equation of state.")
            .above(1)
            .defaults_to("7"));
  t.add(P("solver.laminar_factor", T::Real, "",
          "K of the laminar viscosity -(K ν/(ρa+ρb)) (u·r)/(r²+η²): 20 is the 3-D consistent "
          "value, 16 the paper's 2-D one; 0 switches the term off.")
            .at_least(0)
            .defaults_to("20"));
  t.add(P("solver.laminar_calibration", T::Bool, "",
          "Scale K so that the laminar term is exact for a quadratic velocity on the initial "
          "lattice (it is 2-8 % low for the usual kernels and α, docs/wcsph.md).")
            .defaults_to("false"));
  t.add(P("solver.artificial_viscosity", T::Real, "", "Monaghan's α; 0 switches it off.")
            .at_least(0)
            .defaults_to("0"));
  t.add(P("solver.density_diffusion", T::String, "",
          "δ-SPH density diffusion on fluid-fluid pairs: `none`, `molteni` (Molteni & "
          "Colagrossi 2009) or `fourtakas` (Fourtakas et al. 2019, hydrostatic part removed).")
            .one_of({"none", "molteni", "fourtakas"})
            .defaults_to("\"none\""));
  t.add(P("solver.delta", T::Real, "", "δ of the density diffusion.")
            .at_least(0)
            .defaults_to("0.1"));
  t.add(P("solver.shepard_every", T::Int, "",
          "Re-initialise the fluid density by a Shepard filter every N steps; 0: never.")
            .at_least(0)
            .defaults_to("0"));
  t.add(P("solver.shifting", T::Bool, "",
          "Particle shifting (Skillen et al. 2013 diffusivity, Lind et al. 2012 free-surface "
          "treatment: no shift across the surface).")
            .defaults_to("false"));
  t.add(P("solver.shifting_along_walls", T::Bool, "",
          "Near a wall, shift only along it (the part along the walls' normals removed). Kernel "
          "sums at walls are complete to a few per cent, and a free shift slowly packs still "
          "water into the gap in front of the walls (docs/wcsph.md \"Particle shifting\").")
            .defaults_to("false"));
  t.add(P("solver.shifting_coefficient", T::Real, "",
          "A of the shifting diffusivity D = A h |u| dt (Skillen et al. 2013; DualSPHysics's "
          "default is 2).")
            .above(0)
            .defaults_to("2"));
  t.add(P("solver.kernel_correction", T::Bool, "",
          "Kernel-gradient correction (Bonet & Lok 1999) in the pressure term.")
            .defaults_to("false"));
  t.add(P("solver.boundary", T::String, "",
          "Wall treatment: `dynamic` (density by continuity, negative pressure clamped) or "
          "`adami` (pressure extrapolated from the fluid, no-slip velocity; Adami et al. 2012).")
            .one_of({"dynamic", "adami"})
            .defaults_to("\"dynamic\""));
  t.add(P("solver.wall_slip", T::String, "",
          "Adami walls (WCSPH): `no-slip` (the wall's velocity mirrored, the viscous terms shear "
          "the fluid against it) or `free-slip` (only the normal part mirrored: no shear from "
          "the walls, for boundary layers thinner than dr, e.g. a prototype chute; "
          "docs/wcsph.md \"Free-slip walls\").")
            .one_of({"no-slip", "free-slip"})
            .defaults_to("\"no-slip\""));
  t.add(P("solver.wall_centripetal", T::Bool, "",
          "Adami walls (WCSPH): the extrapolated wall pressure includes the centripetal "
          "acceleration kappa |u_t|^2 of fluid moving along a curved wall (a flip bucket), from "
          "each wall particle's curvature fitted to its layer's normals; off: the fluid's "
          "normal acceleration is taken to be the wall's (docs/wcsph.md \"Curved walls\").")
            .defaults_to("false"));
  t.add(P("solver.pressure_floor", T::Real, "Pa",
          "WCSPH: the fluid's pressure is held at or above this (gauge; e.g. -1e5, water's "
          "vapour limit below the atmosphere). Where a jet lands, the artificial sound speed's "
          "rebound leaves particles 20-26 % below rho0 with the Tait law's tension of -B "
          "(-2.8 MPa at c0 = 150 m/s), which throws them off at 30-50 m/s; absent: no floor "
          "(docs/wcsph.md \"Pressure floor\").")
            .at_most(0));
  t.add(P("solver.time_scheme", T::String, "",
          "Time update: `symplectic` (design §5: u from the forces at t_n, density from the new "
          "velocity, a second pass over the pairs) or `verlet` (Verlet 1967 as in DualSPHysics: "
          "one pass per step, u and density from t_{n-1} over 2 dt, an Euler step every "
          "solver.verlet_euler_every steps).")
            .one_of({"symplectic", "verlet"})
            .defaults_to("\"symplectic\""));
  t.add(P("solver.verlet_euler_every", T::Int, "",
          "Verlet: every N-th step is an Euler step, which couples the odd and even steps "
          "(DualSPHysics's VerletSteps, 40).")
            .at_least(1)
            .defaults_to("40"));
  t.add(P("solver.dt", T::Real, "s", "Fixed time step; 0: variable, eq. 25 every step.")
            .at_least(0)
            .defaults_to("0"));
  t.add(P("solver.cfl", T::Real, "",
          "Multiplier of the three limits of eq. 25 (0.4 h/U, 0.25 √(h/F), 0.125 h²/ν); "
          "the `dualsphysics` preset sets 0.5 (Verlet).")
            .above(0)
            .at_most(2)
            .defaults_to("1"));
  t.add(P("solver.ppe_tolerance", T::Real, "",
          "ISPH: relative residual ||b - A p||/||b|| at which BiCGSTAB stops; a step whose solve "
          "does not reach it within solver.ppe_max_iterations stops the run.")
            .above(0)
            .below(1)
            .defaults_to("1e-8"));
  t.add(P("solver.ppe_max_iterations", T::Int, "", "ISPH: BiCGSTAB iteration limit per step.")
            .at_least(1)
            .defaults_to("500"));
  t.add(P("solver.ppe_preconditioner", T::String, "",
          "ISPH: preconditioner of BiCGSTAB, `boomeramg` (algebraic multigrid: iterations "
          "nearly independent of the particle count) or `jacobi` (diagonal scaling).")
            .one_of({"boomeramg", "jacobi"})
            .defaults_to("\"boomeramg\""));
  t.add(P("solver.pressure_gradient", T::String, "",
          "ISPH corrector: `symmetric` (eq. 24, (p_a + p_b) grad W: the paper's), `difference` "
          "((p_b - p_a) grad W) or `corrected` (the difference with the kernel-gradient "
          "correction of Bonet & Lok 1999: exact for a linear pressure, also at the surface).")
            .one_of({"symmetric", "difference", "corrected"})
            .defaults_to("\"corrected\""));
  t.add(P("solver.ppe_consistency", T::String, "",
          "ISPH: `hydrostatic` makes the pressure equation exact for still water (the first "
          "moment of the stencil next to walls and under the surface against rho0 g; p = 0 half "
          "a spacing beyond the surface particles, docs/isph.md); `none`: eq. 23 as printed, "
          "p = 0 on the surface particles.")
            .one_of({"none", "hydrostatic"})
            .defaults_to("\"hydrostatic\""));
  t.add(P("solver.ppe_walls", T::String, "",
          "ISPH: the wall particles' rows, `poisson` (eq. 23 with the walls' u* = u_wall + dt g, "
          "Lee et al.) or `extrapolated` (the fluid's pressure plus rho0 g.(r_w - r_f), Adami "
          "et al. 2012: exact for still water up to the contact line, docs/isph.md).")
            .one_of({"poisson", "extrapolated"})
            .defaults_to("\"extrapolated\""));
  t.add(P("solver.ppe_negative_pressure", T::String, "",
          "ISPH: `clamp` sets the solve's negative pressures to 0 before the corrector (water "
          "next to air does not hold tension; without it the SPHERIC dam break blew up where the "
          "back-wall jet plunges, docs/isph.md) or `keep` them.")
            .one_of({"keep", "clamp"})
            .defaults_to("\"clamp\""));
  t.add(P("solver.ppe_surface", T::String, "",
          "ISPH: the free-surface particles' rows, `dirichlet` (their pressure is set: p = 0 "
          "half a spacing beyond them with the hydrostatic consistency) or `air` (unknowns, "
          "each row closed by the empty part of its support as air at p = 0 on the surface, so "
          "that a thin sheet can carry pressure; docs/isph.md \"Free surface\").")
            .one_of({"dirichlet", "air"})
            .defaults_to("\"dirichlet\""));
  t.add(P("solver.ppe_air_depth", T::Real, "dr",
          "ISPH with solver.ppe_surface = air: the sheets whose surface rows are closed by air "
          "are those with less fluid than this below the surface particle along its normal; "
          "the surface of deeper water keeps its Dirichlet rows.")
            .above(0)
            .defaults_to("3"));
  t.add(P("solver.ppe_divergence", T::Bool, "",
          "ISPH: write to out/ppe.csv how incompressible each step was, the RMS of dt D(u*) "
          "and of dt D(u_{n+1}) over the fluid unknowns of the PPE (the relative volume change "
          "before and after the projection, docs/isph.md \"ppe.csv\"); one more pass over the "
          "fluid's pairs a step (about 7 % of a step on SPHERIC `ci`). Off: the two columns "
          "read 0.")
            .defaults_to("false"));
  t.add(P("solver.turbulence", T::String, "",
          "ISPH: `none` (the laminar term of fluid.nu only) or `smagorinsky` (an eddy "
          "viscosity (Cs dr)^2 |S| from each fluid particle's strain rate added to nu in the "
          "laminar term: the dissipation of the breaking and splashing flow that a coarse "
          "spacing does not resolve, docs/isph.md \"Eddy viscosity\").")
            .one_of({"none", "smagorinsky"})
            .defaults_to("\"none\""));
  t.add(P("solver.smagorinsky_cs", T::Real, "",
          "ISPH with solver.turbulence = smagorinsky: the Smagorinsky constant Cs, the filter "
          "width being lattice.dr (DualSPHysics's SPS uses 0.12; 0.2 gave the best SPHERIC `ci` "
          "heights, docs/isph.md \"Measured\").")
            .above(0)
            .defaults_to("0.12"));
  t.add(P("solver.u_ref", T::Real, "m/s",
          "ISPH: U of eq. 25 is max(u_ref, max |u|); 0: sqrt(2 |g| H), the front speed of a "
          "dam break of the initial depth H.")
            .at_least(0)
            .defaults_to("0"));
  t.add(P("solver.free_surface", T::String, "",
          "ISPH: free-surface detection (p = 0 there), `divergence` (eq. 27, div r below "
          "solver.free_surface_fraction of the lattice value) or `marrone` (Marrone et al. 2010: "
          "the renormalisation eigenvalue and a scan of the region along the normal; finds the "
          "contact line at walls, docs/isph.md).")
            .one_of({"divergence", "marrone"})
            .defaults_to("\"marrone\""));
  t.add(P("solver.free_surface_fraction", T::Real, "",
          "ISPH: a fluid particle is on the free surface (p = 0) when div r is below this "
          "fraction of the kernel's interior lattice value (the paper's 2.4 of 3 is 0.8); 0: "
          "the kernel's own value that flags exactly one layer of a still lattice.")
            .at_least(0)
            .below(1)
            .defaults_to("0"));
  t.add(P("solver.dt_min", T::Real, "s",
          "Guard: the run stops when the variable time step falls below this; 0: 1e-3 of the "
          "first step.")
            .at_least(0)
            .defaults_to("0"));
  t.add(P("solver.t_end", T::Real, "s", "Physical time at which the run ends.")
            .above(0)
            .defaults_to("1"));
  t.add(P("solver.threads", T::Int, "", "OpenMP threads; 0: OMP_NUM_THREADS or all cores.")
            .at_least(0)
            .defaults_to("0"));
  t.add(P("solver.skip_dry_cells", T::Bool, "",
          "WCSPH: leave out of each step's pair loops the cells with no fluid particle within a "
          "kernel support (idle walls and fictitious layers); the results are bit-identical, "
          "false visits every cell (for timing comparisons).")
            .defaults_to("true"));
}

void probes_section(ParameterTable& t) {
  t.describe_section("probes",
                     "sph-solve: one table per probe, e.g. [probes.H2]; NAME is its CSV column. "
                     "Sampled every step (docs/probes.md).");
  t.add(P("probes.*.type", T::String, "",
          "`height`: free-surface elevation above (x, y) of position, scanning up from its z; "
          "`pressure`: fluid pressure at position moved by offset along normal; `velocity`.")
            .one_of({"height", "pressure", "velocity"})
            .require());
  t.add(P("probes.*.position", T::Vec3, "m",
          "Sensor point; for a height probe the foot (x, y, z_min) of the vertical scan.")
            .require());
  t.add(P("probes.*.normal", T::Vec3, "",
          "Pressure probe: normal of the wall face the sensor sits on, pointing into the fluid."));
  t.add(P("probes.*.offset", T::Real, "dr",
          "Pressure probe: distance the sensor is moved into the fluid along normal.")
            .at_least(0)
            .defaults_to("1"));
  t.add(P("probes.*.z_max", T::Real, "m",
          "Height probe: top of the vertical scan; default the domain's top."));
}

void open_boundary_section(ParameterTable& t) {
  t.describe_section("inflow",
                     "sph-solve: one table per inflow zone, e.g. [inflow.upstream] "
                     "(docs/open-boundaries.md). A buffer of particle layers behind a plane "
                     "polygon moves into the domain at a prescribed velocity; each layer that "
                     "crosses the polygon becomes fluid and a new one is created behind.");
  t.add(P("inflow.*.type", T::String, "",
          "`velocity`: the velocity (or discharge) is given; `head`: the velocity is controlled "
          "to keep the water level at `level` (a constant-head reservoir).")
            .one_of({"velocity", "head"})
            .defaults_to("\"velocity\""));
  t.add(P("inflow.*.polygon", T::String, "m",
          "The inlet: a plane polygon \"x,y,z; x,y,z; ...\" (at least 3 vertices, in the "
          "particles' frame like domain.min); its winding gives the inflow direction by the "
          "right-hand rule.")
            .require());
  t.add(P("inflow.*.velocity", T::Real, "m/s",
          "Velocity through the polygon, along its normal (type head: the initial guess).")
            .at_least(0));
  t.add(P("inflow.*.discharge", T::Real, "m^3/s",
          "Discharge through the polygon instead of a velocity: velocity = discharge / (the "
          "polygon's lattice points x dr^2), so that exactly this volume enters.")
            .at_least(0));
  t.add(P("inflow.*.velocity_series", T::Path, "",
          "A file of rows `time [s]  velocity [m/s]`: the velocity, linear in between, held "
          "before the first and after the last row."));
  t.add(P("inflow.*.discharge_series", T::Path, "",
          "A file of rows `time [s]  discharge [m^3/s]`, as velocity_series."));
  t.add(P("inflow.*.level", T::Real, "m",
          "Elevation (along -gravity) of the water surface at the inlet: the buffer's pressure "
          "is hydrostatic below it. Type head: the level kept. Default (velocity): the "
          "polygon's highest vertex."));
  t.add(P("inflow.*.layers", T::Int, "",
          "Particle layers in the buffer; 0: enough to fill the kernel support.")
            .at_least(0)
            .defaults_to("0"));
  t.add(P("inflow.*.level_probe", T::Vec3, "m",
          "Type head: foot (x, y, z_min) of the vertical scan that measures the level, as a "
          "height probe (in the reservoir, away from the inlet and the crest)."));
  t.add(P("inflow.*.surface_area", T::Real, "m^2",
          "Type head: free-surface area of the reservoir, for the controller's gain; default "
          "the polygon's area.")
            .above(0));
  t.add(P("inflow.*.response_time", T::Real, "s",
          "Type head: time constant of the level controller (critically damped PI).")
            .above(0)
            .defaults_to("0.5"));

  t.describe_section("outflow",
                     "sph-solve: one table per outflow zone, e.g. [outflow.end]: fluid particles "
                     "past a plane or inside a box are deleted and counted (docs/open-boundaries.md).");
  t.add(P("outflow.*.point", T::Vec3, "m", "A point of the outflow plane."));
  t.add(P("outflow.*.normal", T::Vec3, "",
          "Normal of the outflow plane, pointing out of the flow: particles beyond are deleted."));
  t.add(P("outflow.*.min", T::Vec3, "m", "Lower corner of an outflow box (instead of a plane)."));
  t.add(P("outflow.*.max", T::Vec3, "m", "Upper corner of an outflow box."));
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
  t.add(P("output.interval", T::Real, "s", "sph-solve: physical time between snapshots.")
            .above(0)
            .defaults_to("0.05"));
  t.add(P("output.fields", T::StringList, "",
          "sph-solve: particle fields written into snapshots (id, kind and position always).")
            .one_of({"id", "kind", "flags", "body", "parent", "position", "velocity", "normal",
                     "density", "pressure", "mass", "volume"})
            .defaults_to("[\"id\", \"kind\", \"body\", \"position\", \"velocity\", "
                         "\"density\", \"pressure\"]"));
  t.add(P("output.checkpoint_every", T::Int, "",
          "sph-solve: write a checkpoint every N steps (and always at the end); 0: at the end "
          "only.")
            .at_least(0)
            .defaults_to("2000"));
  t.add(P("output.probe_interval", T::Real, "s",
          "sph-solve: physical time between rows of probes.csv and forces.csv; 0: every step.")
            .at_least(0)
            .defaults_to("0"));
  t.add(P("output.progress_interval", T::Real, "s",
          "sph-solve: wall-clock seconds between progress lines.")
            .above(0)
            .defaults_to("10"));
}

void post_plot_section(ParameterTable& t) {
  t.describe_section("post", "sph-post: what the post-processing commands read from the case.");
  t.add(P("post.reference.file", T::Path, "",
          "sph-post plot: measured data to compare the probes with (a table of numbers, columns "
          "separated by spaces or commas, header lines skipped), relative to the case file."));
  t.add(P("post.reference.columns", T::StringList, "",
          "sph-post plot: which column of the reference file (counted from 1) holds which "
          "signal, as \"NAME=COLUMN\" with NAME a probe (or force) column of the run; "
          "\"time=N\" names the time column (default 1). Values in the run's units.")
            .defaults_to("[]"));
  t.add(P("post.reference.label", T::String, "",
          "sph-post plot: legend of the reference curves, e.g. \"MARIN experiment\".")
            .defaults_to("\"reference\""));
  t.add(P("post.plot.moving_average", T::Real, "s",
          "sph-post plot: width of the centred moving average applied to every plotted signal "
          "(simulation and reference alike); 0: raw signals. sph-post plot --filter-ms "
          "overrides it.")
            .at_least(0)
            .defaults_to("0"));
}

// [post] keys of sph-post discharge and jet (the section is described by post_plot_section).
// Coordinates are absolute, like lattice.origin.
void post_maps_section(ParameterTable& t) {
  t.add(P("post.section.*.polygon", T::String, "m",
          "sph-post discharge: the section, a plane polygon \"x,y,z; x,y,z; ...\" in absolute "
          "coordinates (at least 3 vertices, in order around it); its winding gives the normal "
          "by the right-hand rule, Q > 0 along it.")
            .require());
  t.add(P("post.jet.*.spillway", T::String, "",
          "sph-post jet: a [geometry.NAME] of type spillway whose lip this is: lip and direction "
          "follow its shape (so a sweep of its lip_angle needs no other change); instead of lip "
          "and direction."));
  t.add(P("post.jet.*.lip", T::String, "m",
          "sph-post jet: the lip, a point \"x,y,z\" or a polyline \"x,y,z; x,y,z; ...\" "
          "along the lip edge (absolute coordinates; its mid-length point is the launch point); "
          "with direction, or spillway instead."));
  t.add(P("post.jet.*.direction", T::Vec3, "",
          "sph-post jet: launch direction, downstream; its part normal to gravity is the jet's "
          "axis."));
  t.add(P("post.jet.*.terrain", T::String, "",
          "sph-post jet: body of surfaces.h5 the jet lands on; empty: the one body whose fluid "
          "side is `up`.")
            .defaults_to("\"\""));
  t.add(P("post.jet.*.bin", T::Real, "dr",
          "sph-post jet: length of the centreline bins along the jet's axis.")
            .above(0)
            .defaults_to("2"));
  t.add(P("post.jet.*.band", T::Real, "dr",
          "sph-post jet: the landing zone is the fluid within this height above the terrain "
          "that moves into it.")
            .above(0)
            .defaults_to("3"));
}

ParameterTable build() {
  ParameterTable t;
  case_section(t);
  lattice_section(t);
  fluid_section(t);
  domain_section(t);
  geometry_section(t);
  solver_section(t);
  probes_section(t);
  open_boundary_section(t);
  output_section(t);
  post_plot_section(t);
  post_maps_section(t);
  detail::post_summary_section(t);
  return t;
}

}  // namespace

const ParameterTable& case_parameters() {
  // Built once on first use (thread-safe static initialisation) and never modified.
  static const ParameterTable table = build();
  return table;
}

}  // namespace sphworks::io
