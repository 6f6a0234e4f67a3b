#pragma once
// Bodies of a surface set for the wall tests, as sph-mesh2particles hands them over: an
// open-top box tank (fluid inside, normals into the water) and a closed box (fluid outside).
#include "sphworks/geometry/primitives.hpp"
#include "sphworks/io/surface_file.hpp"

#include <string>

namespace sphworks::test {

inline io::SurfaceBody open_top_tank(const std::string& name, const Vec3& lo, const Vec3& hi) {
  io::SurfaceBody tank;
  tank.name = name;
  tank.fluid_side = io::FluidSide::Inside;
  tank.closed = false;
  tank.open_faces = {"+z"};
  tank.mesh = geometry::box_mesh(lo, hi, {"+z"});
  geometry::flip_winding(tank.mesh);  // normals into the water
  return tank;
}

inline io::SurfaceBody solid_box(const std::string& name, const Vec3& lo, const Vec3& hi) {
  io::SurfaceBody box;
  box.name = name;
  box.fluid_side = io::FluidSide::Outside;
  box.closed = true;
  box.mesh = geometry::box_mesh(lo, hi);  // outward = into the fluid
  return box;
}

/// A closed box holding the fluid (a channel, a slab of water between two plates): normals
/// into the water; `closed` left at its default, as the periodic tests make it.
inline io::SurfaceBody box_fluid_inside(const std::string& name, const Vec3& lo, const Vec3& hi) {
  io::SurfaceBody body;
  body.name = name;
  body.fluid_side = io::FluidSide::Inside;
  body.mesh = geometry::box_mesh(lo, hi);
  geometry::flip_winding(body.mesh);
  return body;
}

}  // namespace sphworks::test
