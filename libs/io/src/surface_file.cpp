// The surface-set HDF5 file; layout in docs/file-format.md. Root attributes for the set, one
// group per body under /bodies, their order in the /bodies attribute "order" (HDF5 lists
// groups alphabetically, not in creation order).
#include "sphworks/io/surface_file.hpp"

#include "hdf5_util.hpp"
#include "sphworks/core/error.hpp"
#include "sphworks/io/atomic_file.hpp"

#include <set>
#include <sstream>

namespace sphworks::io {

namespace {

constexpr const char* kFormat = "sphworks-surfaces";
static_assert(sizeof(std::array<std::uint32_t, 3>) == 3 * sizeof(std::uint32_t),
              "triangles must be packed index triples");

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

/// A body name becomes an HDF5 group name: it must be usable as one, and unique.
void check_names(const std::string& file, const SurfaceSet& s) {
  std::set<std::string> seen;
  for (const auto& b : s.bodies) {
    const bool bad = b.name.empty() || b.name == "." || b.name.find('/') != std::string::npos;
    if (bad)
      throw InputError(input_message(file, "body '" + b.name + "'",
                                     "a body name must be non-empty, not '.' and without '/'",
                                     "rename the body in the case file"));
    if (!seen.insert(b.name).second)
      throw InputError(input_message(file, "body '" + b.name + "'", "two bodies have this name",
                                     "give every body its own name in the case file"));
  }
}

}  // namespace

std::string_view fluid_side_name(FluidSide s) {
  switch (s) {
    case FluidSide::Outside: return "outside";
    case FluidSide::Inside: return "inside";
    case FluidSide::Up: return "up";
  }
  return "unknown";
}

void write_surface_file(const std::filesystem::path& path, const SurfaceSet& s) {
  const std::string name = path.string();
  check_names(name, s);
  for (const auto& b : s.bodies)
    for (std::size_t t = 0; t < b.mesh.triangles.size(); ++t)
      for (std::uint32_t v : b.mesh.triangles[t])
        if (v >= b.mesh.vertices.size())
          throw Error(name + ": body '" + b.name + "' triangle " + std::to_string(t) +
                      " refers to vertex " + std::to_string(v) + " of " +
                      std::to_string(b.mesh.vertices.size()));

  AtomicFile out(path);
  {
    h5::ErrorSilence quiet;
    h5::Id file = h5::create_file(out.temp_path(), name);
    const hid_t root = file.get();
    h5::write_format(root, kFormat, kSurfaceFormatMajor, kSurfaceFormatMinor, name);
    h5::write_attr(root, "dr", s.dr, name);
    h5::write_attr(root, "case_name", s.case_name, name);
    h5::write_attr(root, "creator", s.creator, name);
    h5::write_attr(root, "local_origin", s.local_origin, name);
    h5::write_attr(root, "crs", s.crs, name);

    h5::Id bodies = h5::create_group(root, "bodies", name);
    std::vector<std::string> order;
    for (const auto& b : s.bodies) order.push_back(b.name);
    h5::write_attr(bodies.get(), "order", order, name);
    for (const auto& b : s.bodies) {
      h5::Id g = h5::create_group(bodies.get(), b.name, name);
      h5::write_attr(g.get(), "name", b.name, name);
      h5::write_attr(g.get(), "fluid_side", std::string(fluid_side_name(b.fluid_side)), name);
      h5::write_attr(g.get(), "closed", b.closed ? 1 : 0, name);
      h5::write_attr(g.get(), "open_faces", join(b.open_faces), name);
      const auto& m = b.mesh;
      h5::write_dataset(g.get(), "vertices", h5::Scalar::F64, 3, m.vertices.size(),
                        m.vertices.data(), 0, name);
      h5::write_dataset(g.get(), "triangles", h5::Scalar::U32, 3, m.triangles.size(),
                        m.triangles.data(), 0, name);
      // Informative: lets h5py users and viewers see the orientation without recomputing it.
      std::vector<Vec3> normals(m.triangles.size());
      for (std::size_t t = 0; t < normals.size(); ++t) normals[t] = m.face_normal(t);
      h5::write_dataset(g.get(), "face_normals", h5::Scalar::F64, 3, normals.size(),
                        normals.data(), 0, name);
    }
    bodies.close();
    h5::close_file(file, name);
  }
  out.commit();
}

SurfaceSet read_surface_file(const std::filesystem::path& path) {
  const h5::Reader r{path.string()};
  h5::ErrorSilence quiet;
  h5::Id file = h5::open_file(path, r);
  const hid_t root = file.get();

  h5::check_format(root, r, kFormat, kSurfaceFormatMajor, "surface file", "sph-mesh2particles");

  SurfaceSet s;
  s.dr = h5::read_double_attr(root, "dr", r, "");
  s.case_name = h5::read_string_attr(root, "case_name", r, "");
  s.creator = h5::read_string_attr(root, "creator", r, "");
  s.local_origin = h5::read_vec3_attr(root, "local_origin", r, "");
  s.crs = h5::read_string_attr(root, "crs", r, "");

  const std::string fix = "regenerate the file with sph-mesh2particles";
  h5::Id bodies = h5::open_group(root, "bodies", r, "group '/bodies'", fix);
  const auto order = h5::read_string_list_attr(bodies.get(), "order", r, "group '/bodies'");
  for (const auto& bname : order) {
    const std::string place = "body '" + bname + "'";
    h5::Id g = h5::open_group(bodies.get(), bname, r, place, fix);
    SurfaceBody b;
    b.name = h5::read_string_attr(g.get(), "name", r, place);
    const std::string side = h5::read_string_attr(g.get(), "fluid_side", r, place);
    if (side == "outside") b.fluid_side = FluidSide::Outside;
    else if (side == "inside") b.fluid_side = FluidSide::Inside;
    else if (side == "up") b.fluid_side = FluidSide::Up;
    else
      r.refuse(place, "attribute 'fluid_side' is '" + side + "'",
               "use one of: outside, inside, up");
    b.closed = h5::read_int_attr(g.get(), "closed", r, place) != 0;
    b.open_faces = split(h5::read_string_attr(g.get(), "open_faces", r, place));

    const auto vplace = place + " dataset 'vertices'";
    const auto tplace = place + " dataset 'triangles'";
    h5::Dataset vd = h5::open_dataset(g.get(), "vertices", h5::Scalar::F64, 3, r, vplace, fix);
    h5::Dataset td = h5::open_dataset(g.get(), "triangles", h5::Scalar::U32, 3, r, tplace, fix);
    b.mesh.vertices.resize(vd.rows);
    b.mesh.triangles.resize(td.rows);
    h5::read_dataset(vd, h5::Scalar::F64, b.mesh.vertices.data(), r, vplace);
    h5::read_dataset(td, h5::Scalar::U32, b.mesh.triangles.data(), r, tplace);
    // An index past the vertex list would make every consumer read out of bounds.
    for (std::size_t t = 0; t < b.mesh.triangles.size(); ++t)
      for (std::uint32_t v : b.mesh.triangles[t])
        if (v >= vd.rows)
          r.refuse(tplace, "triangle " + std::to_string(t) + " refers to vertex " +
                               std::to_string(v) + ", but the body has " +
                               std::to_string(vd.rows) + " vertices",
                   fix);
    s.bodies.push_back(std::move(b));
  }
  return s;
}

}  // namespace sphworks::io
