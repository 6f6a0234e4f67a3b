// The particle-set HDF5 file; layout in docs/file-format.md. One dataset per field of the
// ParticleSet registry at the root, file-level metadata as root attributes. The layout pieces
// (particle_layout.hpp) are shared with the collective writer and reader (collective_file.cpp).
#include "sphworks/io/particle_file.hpp"

#include "hdf5_util.hpp"
#include "particle_layout.hpp"
#include "sphworks/core/error.hpp"
#include "sphworks/io/atomic_file.hpp"

#include <algorithm>
#include <string>
#include <string_view>

namespace sphworks::io {

namespace {

// Vec3 fields go to HDF5 and VTK as N×3 doubles: that needs Eigen's unpadded layout.
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
static_assert(sizeof(Kind) == 1, "Kind is stored as uint8");

/// "sph-wall 0.1.0 (abc)" -> "sph-wall": the program to rerun when a file is incomplete.
std::string producer(const std::string& creator) {
  const auto end = creator.find(' ');
  const std::string prog = creator.substr(0, end);
  return prog.empty() ? std::string("sph-mesh2particles") : prog;
}

}  // namespace

std::vector<std::string> resolve_particle_fields(const std::vector<std::string>& requested) {
  const auto all = ParticleSet::fields();
  std::vector<bool> want(all.size(), false);
  const auto index_of = [&](const std::string& name) {
    for (std::size_t i = 0; i < all.size(); ++i)
      if (all[i].name == name) return i;
    return all.size();
  };
  for (const std::string& r : requested) {
    const std::size_t i = index_of(r);
    if (i == all.size()) {
      std::string valid;
      for (const FieldInfo& f : all) valid += (valid.empty() ? "" : ", ") + std::string(f.name);
      throw Error("unknown particle field '" + r + "'; valid fields: " + valid);
    }
    want[i] = true;
  }
  for (const char* m : kMandatoryParticleFields) want[index_of(m)] = true;
  std::vector<std::string> out;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (want[i]) out.emplace_back(all[i].name);
  return out;
}

namespace layout {

std::vector<std::string> writer_fields(const std::string& name, int compression,
                                       const std::optional<std::vector<std::string>>& fields) {
  if (compression < 0 || compression > 9)
    throw Error(name + ": HDF5 compression level " + std::to_string(compression) +
                " out of range 0..9");
  std::vector<std::string> selected;
  if (fields) {
    try {
      selected = resolve_particle_fields(*fields);
    } catch (const Error& e) {
      throw Error(name + ": " + e.what());
    }
  } else {
    for (const FieldInfo& f : ParticleSet::fields()) selected.emplace_back(f.name);
  }
  return selected;
}

void write_particle_root(hid_t root, const ParticleMetadata& meta, std::uint64_t count,
                         const std::vector<std::string>& selected, const std::string& name) {
  h5::write_format(root, kParticleFormat, kParticleFormatMajor, kParticleFormatMinor, name);
  h5::write_attr(root, "dr", meta.dr, name);
  h5::write_attr(root, "time", meta.time, name);
  h5::write_attr(root, "step", meta.step, name);
  h5::write_attr(root, "case_name", meta.case_name, name);
  h5::write_attr(root, "creator", meta.creator, name);
  h5::write_attr(root, "local_origin", meta.local_origin, name);
  h5::write_attr(root, "crs", meta.crs, name);
  h5::write_attr(root, "next_id", meta.next_id, name);
  h5::write_attr(root, "count", count, name);
  // Format 1.1: the datasets this file holds. A reader fills the others with neutral values
  // instead of refusing the file.
  h5::write_attr(root, "fields", selected, name);
}

void write_field_attrs(hid_t ds, const FieldInfo& info, const std::string& name) {
  h5::write_attr(ds, "unit", std::string(info.unit), name);
  h5::write_attr(ds, "meaning", std::string(info.meaning), name);
}

}  // namespace layout

void write_particle_file(const std::filesystem::path& path, const ParticleSet& p,
                         const ParticleMetadata& meta, int compression,
                         const std::optional<std::vector<std::string>>& fields) {
  const std::string name = path.string();
  const std::vector<std::string> selected = layout::writer_fields(name, compression, fields);
  // Before anything touches the disk: a torn set would write a file that no reader accepts.
  p.check_consistent();
  const std::size_t n = p.owned();

  AtomicFile out(path);
  {
    h5::ErrorSilence quiet;
    h5::Id file = h5::create_file(out.temp_path(), name);
    const hid_t root = file.get();
    layout::write_particle_root(root, meta, static_cast<std::uint64_t>(n), selected, name);
    layout::for_each_selected_field(p, selected, [&](const FieldInfo& info, const void* data) {
      // Only the owned particles [0, n) are written: ghosts belong to another rank.
      h5::Id ds = h5::write_dataset(root, std::string(info.name), h5::scalar_of(info.type),
                                    info.components, n, data, compression, name);
      layout::write_field_attrs(ds.get(), info, name);
    });
    h5::close_file(file, name);
  }
  out.commit();
}

namespace layout {

ParticleMetadata read_particle_root(hid_t root, const h5::Reader& r, std::uint64_t& count) {
  h5::check_format(root, r, kParticleFormat, kParticleFormatMajor, "particle file",
                   "sph-mesh2particles, sph-wall or sph-solve");
  ParticleMetadata m;
  m.dr = h5::read_double_attr(root, "dr", r, "");
  m.time = h5::read_double_attr(root, "time", r, "");
  m.step = h5::read_int_attr(root, "step", r, "");
  m.case_name = h5::read_string_attr(root, "case_name", r, "");
  m.creator = h5::read_string_attr(root, "creator", r, "");
  m.local_origin = h5::read_vec3_attr(root, "local_origin", r, "");
  m.crs = h5::read_string_attr(root, "crs", r, "");
  m.next_id = h5::read_uint_attr(root, "next_id", r, "");
  count = h5::read_uint_attr(root, "count", r, "");
  return m;
}

OpenedParticles open_particles(hid_t root, const h5::Reader& r) {
  OpenedParticles out;
  out.meta = read_particle_root(root, r, out.count);
  const std::uint64_t count = out.count;

  const std::string fix_missing = "regenerate the file with " + producer(out.meta.creator);
  // Format 1.1 lists the datasets written; a field it leaves out was omitted on purpose
  // (field selection). A 1.0 file has no list: every field is required.
  const bool has_list = h5::has_attr(root, "fields");
  const std::vector<std::string> listed =
      has_list ? h5::read_string_list_attr(root, "fields", r, "") : std::vector<std::string>{};
  const auto omitted = [&](std::string_view field) {
    for (const char* mandatory : kMandatoryParticleFields)
      if (field == mandatory) return false;  // never optional: a file without them is refused
    return has_list && std::find(listed.begin(), listed.end(), field) == listed.end();
  };

  const auto fields = ParticleSet::fields();
  out.sets.resize(fields.size());
  out.present.assign(fields.size(), false);
  const h5::Dataset* first = nullptr;
  std::string first_name;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const FieldInfo& info = fields[k];
    const std::string dname(info.name);
    const std::string place = "dataset '" + dname + "'";
    if (!h5::has_link(root, dname) && omitted(info.name)) {
      out.absent_fields.push_back(dname);
      continue;
    }
    h5::Dataset d = h5::open_dataset(root, dname, h5::scalar_of(info.type), info.components, r,
                                     place, fix_missing);
    if (!first) {
      first_name = dname;
      if (d.rows != count)
        r.refuse(place, "has " + std::to_string(d.rows) + " entries but attribute 'count' is " +
                            std::to_string(count),
                 "the file is inconsistent; regenerate it");
    } else if (d.rows != first->rows) {
      r.refuse(place, "has " + std::to_string(d.rows) + " entries, dataset '" + first_name +
                          "' has " + std::to_string(first->rows),
               "all datasets must have one entry per particle; regenerate the file");
    }
    out.sets[k] = std::move(d);
    out.present[k] = true;
    if (!first) first = &out.sets[k];
  }
  return out;
}

}  // namespace layout

ParticleMetadata read_particle_metadata(const std::filesystem::path& path,
                                        std::uint64_t* count) {
  const h5::Reader r{path.string()};
  h5::ErrorSilence quiet;
  h5::Id file = h5::open_file(path, r);
  std::uint64_t n = 0;
  ParticleMetadata m = layout::read_particle_root(file.get(), r, n);
  if (count) *count = n;
  return m;
}

ParticleFile read_particle_file(const std::filesystem::path& path) {
  const h5::Reader r{path.string()};
  h5::ErrorSilence quiet;
  h5::Id file = h5::open_file(path, r);

  // Open and check every dataset before allocating: a refusal costs no memory.
  layout::OpenedParticles opened = layout::open_particles(file.get(), r);
  ParticleFile out;
  out.meta = std::move(opened.meta);
  out.absent_fields = std::move(opened.absent_fields);

  // Absent fields keep the neutral values that resize gives.
  out.particles.resize(static_cast<std::size_t>(opened.count));
  layout::for_each_field_indexed(out.particles, [&](std::size_t k, const FieldInfo& info, auto& v) {
    if (opened.present[k])
      h5::read_dataset(opened.sets[k], h5::scalar_of(info.type), v.data(), r,
                       "dataset '" + std::string(info.name) + "'");
  });
  return out;
}

}  // namespace sphworks::io
