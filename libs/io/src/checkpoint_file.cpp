// Checkpoint files: a complete particle file plus the group /checkpoint with the solver's
// resume state; layout in docs/file-format.md ("Checkpoint files").
//
// The particle part is written by write_particle_file itself (into this writer's temporary
// file), so a checkpoint is a particle file by construction; the state group is added to the
// same temporary file before it is renamed into place. The group's layout (checkpoint_layout.hpp)
// is shared with the collective writer and reader (collective_file.cpp).
#include "sphworks/io/checkpoint_file.hpp"

#include "checkpoint_layout.hpp"
#include "hdf5_util.hpp"
#include "sphworks/core/error.hpp"
#include "sphworks/io/atomic_file.hpp"

#include <set>

namespace sphworks::io {

namespace layout {

const char* const kCheckpointFix =
    "the checkpoint is damaged; restart from an earlier checkpoint";

namespace {

const std::string kFix = kCheckpointFix;

template <class Map>
std::vector<std::string> keys_checked(const Map& m, const std::string& file, const char* kind) {
  std::vector<std::string> keys;
  for (const auto& [k, v] : m) {
    check_state_name(k, file, kind);
    keys.push_back(k);
  }
  return keys;
}

/// Reads the `names` attribute of a state group, refusing duplicates.
std::vector<std::string> read_names(hid_t g, const h5::Reader& r, const std::string& place) {
  auto names = h5::read_string_list_attr(g, "names", r, place);
  std::set<std::string> seen;
  for (const auto& n : names)
    if (!seen.insert(n).second) r.refuse(place, "name '" + n + "' appears twice", kFix);
  return names;
}

/// Reads the `values` dataset of a state group: one value per name.
template <class T>
std::vector<T> read_values(hid_t g, h5::Scalar type, std::size_t n, const h5::Reader& r,
                           const std::string& group) {
  const std::string place = "dataset '" + group + "/values'";
  h5::Dataset d = h5::open_dataset(g, "values", type, 1, r, place, kFix);
  if (d.rows != n)
    r.refuse(place, "has " + std::to_string(d.rows) + " values for " + std::to_string(n) +
                        " names",
             kFix);
  std::vector<T> v(n);
  h5::read_dataset(d, type, v.data(), r, place);
  return v;
}

}  // namespace

void check_state_name(const std::string& k, const std::string& file, const char* kind) {
  if (k.empty() || k == "." || k.find('/') != std::string::npos ||
      k.find('\0') != std::string::npos)
    throw Error(file + ": checkpoint " + kind + " name '" + k +
                "' is empty, '.' or contains '/' or NUL");
}

StateTables tabulate_state(const CheckpointState& state, const std::string& name) {
  StateTables t;
  t.real_names = keys_checked(state.reals, name, "real");
  t.int_names = keys_checked(state.integers, name, "integer");
  t.string_names = keys_checked(state.strings, name, "string");
  keys_checked(state.arrays, name, "array");
  for (const auto& [k, v] : state.reals) t.reals.push_back(v);
  for (const auto& [k, v] : state.integers) t.ints.push_back(v);
  for (const auto& [k, v] : state.strings) {
    if (v.find('\0') != std::string::npos)
      throw Error(name + ": checkpoint string '" + k + "' contains a NUL character");
    t.strings.push_back(v);
  }
  return t;
}

h5::Id write_state_group(hid_t root, const StateTables& t,
                         const std::vector<std::string>& array_names, const PutValues& put,
                         const std::string& name) {
  h5::Id cp = h5::create_group(root, kCheckpointGroup, name);
  h5::write_format(cp.get(), kCheckpointFormat, kCheckpointFormatMajor, kCheckpointFormatMinor,
                   name);
  {
    h5::Id g = h5::create_group(cp.get(), "reals", name);
    h5::write_attr(g.get(), "names", t.real_names, name);
    put(g.get(), "values", h5::Scalar::F64, t.reals.size(), t.reals.data());
  }
  {
    h5::Id g = h5::create_group(cp.get(), "integers", name);
    h5::write_attr(g.get(), "names", t.int_names, name);
    put(g.get(), "values", h5::Scalar::I64, t.ints.size(), t.ints.data());
  }
  {
    h5::Id g = h5::create_group(cp.get(), "strings", name);
    h5::write_attr(g.get(), "names", t.string_names, name);
    h5::write_attr(g.get(), "values", t.strings, name);
  }
  h5::Id g = h5::create_group(cp.get(), "arrays", name);
  h5::write_attr(g.get(), "names", array_names, name);
  return g;
}

h5::Id open_state_group(hid_t root, const h5::Reader& r) {
  h5::check_format(root, r, "sphworks-particles", kParticleFormatMajor, "checkpoint",
                   "sph-solve");
  if (!h5::has_link(root, kCheckpointGroup))
    r.refuse("group '/checkpoint'",
             "missing: this is a plain particle file (a snapshot or an input set), not a "
             "checkpoint",
             "give a checkpoint written by sph-solve");
  h5::Id cp = h5::open_group(root, kCheckpointGroup, r, "group '/checkpoint'", kFix);
  const std::string gplace = "group '/checkpoint'";
  const std::string found = h5::read_string_attr(cp.get(), "format", r, gplace);
  if (found != kCheckpointFormat)
    r.refuse(gplace,
             "attribute 'format' is '" + found + "', expected '" + kCheckpointFormat + "'", kFix);
  const auto major = h5::read_int_attr(cp.get(), "format_version_major", r, gplace);
  const auto minor = h5::read_int_attr(cp.get(), "format_version_minor", r, gplace);
  const std::string version = std::to_string(major) + "." + std::to_string(minor);
  if (major != kCheckpointFormatMajor)
    r.refuse(gplace + " attribute 'format_version_major'",
             std::string("written by ") + (major > kCheckpointFormatMajor ? "a newer" : "an older") +
                 " sphworks (checkpoint layout " + version + ", this build reads " +
                 std::to_string(kCheckpointFormatMajor) + ".x)",
             "resume with the sphworks version that wrote it");
  return cp;
}

void read_state_group(hid_t cp, const h5::Reader& r, CheckpointState& s,
                      const ArrayReader& array) {
  {
    const std::string g = "/checkpoint/reals";
    h5::Id grp = h5::open_group(cp, "reals", r, "group '" + g + "'", kFix);
    const auto names = read_names(grp.get(), r, "group '" + g + "'");
    const auto v = read_values<double>(grp.get(), h5::Scalar::F64, names.size(), r, g);
    for (std::size_t i = 0; i < names.size(); ++i) s.reals.emplace(names[i], v[i]);
  }
  {
    const std::string g = "/checkpoint/integers";
    h5::Id grp = h5::open_group(cp, "integers", r, "group '" + g + "'", kFix);
    const auto names = read_names(grp.get(), r, "group '" + g + "'");
    const auto v = read_values<std::int64_t>(grp.get(), h5::Scalar::I64, names.size(), r, g);
    for (std::size_t i = 0; i < names.size(); ++i) s.integers.emplace(names[i], v[i]);
  }
  {
    const std::string g = "/checkpoint/strings";
    const std::string place = "group '" + g + "'";
    h5::Id grp = h5::open_group(cp, "strings", r, place, kFix);
    const auto names = read_names(grp.get(), r, place);
    const auto v = h5::read_string_list_attr(grp.get(), "values", r, place);
    if (v.size() != names.size())
      r.refuse(place, "attribute 'values' has " + std::to_string(v.size()) + " values for " +
                          std::to_string(names.size()) + " names",
               kFix);
    for (std::size_t i = 0; i < names.size(); ++i) s.strings.emplace(names[i], v[i]);
  }
  {
    const std::string g = "/checkpoint/arrays";
    h5::Id grp = h5::open_group(cp, "arrays", r, "group '" + g + "'", kFix);
    for (const auto& n : read_names(grp.get(), r, "group '" + g + "'")) {
      const std::string place = "dataset '" + g + "/" + n + "'";
      h5::Dataset d = h5::open_dataset(grp.get(), n, h5::Scalar::F64, 1, r, place, kFix);
      array(n, d, place);
    }
  }
}

}  // namespace layout

void write_checkpoint(const std::filesystem::path& path, const ParticleSet& p,
                      const ParticleMetadata& meta, const CheckpointState& state,
                      const std::map<std::string, std::span<const double>>& borrowed) {
  const std::string name = path.string();
  // Names first: a bad one must not cost a half-written file.
  const layout::StateTables tables = layout::tabulate_state(state, name);
  std::map<std::string, std::span<const double>> arrays(state.arrays.begin(), state.arrays.end());
  for (const auto& [k, v] : borrowed) {
    layout::check_state_name(k, name, "array");
    if (!arrays.emplace(k, v).second)
      throw Error(name + ": checkpoint array '" + k + "' given twice");
  }
  std::vector<std::string> array_names;
  for (const auto& [k, v] : arrays) array_names.push_back(k);

  AtomicFile out(path);
  // Every field, uncompressed: a restart needs all of them, and speed matters more than size.
  write_particle_file(out.temp_path(), p, meta, 0);
  {
    h5::ErrorSilence quiet;
    h5::Id file(H5Fopen(out.temp_path().c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    if (!file.valid())
      throw Error(name + ": cannot reopen the temporary checkpoint '" + out.temp_path().string() +
                  "' (" + h5::last_error() + ")");
    const layout::PutValues put = [&](hid_t loc, const std::string& dname, h5::Scalar type,
                                      std::size_t n, const void* data) {
      return h5::write_dataset(loc, dname, type, 1, n, data, 0, name);
    };
    {
      h5::Id group = layout::write_state_group(file.get(), tables, array_names, put, name);
      for (const auto& [k, v] : arrays) put(group.get(), k, h5::Scalar::F64, v.size(), v.data());
    }
    h5::close_file(file, name);
  }
  out.commit();
}

CheckpointFile read_checkpoint(const std::filesystem::path& path) {
  const h5::Reader r{path.string()};
  CheckpointFile out;
  {
    h5::ErrorSilence quiet;
    h5::Id file = h5::open_file(path, r);
    h5::Id cp = layout::open_state_group(file.get(), r);
    layout::read_state_group(cp.get(), r, out.state,
                             [&](const std::string& n, h5::Dataset& d, const std::string& place) {
                               std::vector<double> v(d.rows);
                               h5::read_dataset(d, h5::Scalar::F64, v.data(), r, place);
                               out.state.arrays.emplace(n, std::move(v));
                             });
  }
  out.particles = read_particle_file(path);
  if (!out.particles.absent_fields.empty())
    r.refuse("dataset '" + out.particles.absent_fields.front() + "'",
             "missing: a checkpoint holds every particle field", layout::kCheckpointFix);
  return out;
}

}  // namespace sphworks::io
