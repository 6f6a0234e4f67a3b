// Collective particle files and checkpoints over MPI-IO (collective_file.hpp). The layout is
// the serial writers' own (particle_layout.hpp, checkpoint_layout.hpp); what is added here is
// the MPI side: rank 0's settings broadcast, the ranks' rows concatenated in rank order, the
// file opened through HDF5's MPI-IO driver with collective data transfers, and every failure
// agreed on (mpi_agree.hpp) so that all ranks throw the same exception instead of one rank
// waiting in a collective call that another skipped.
//
// Rules that keep the ranks in step: rank-local input is checked before the file is created;
// HDF5 metadata calls (create, attribute, close) are made by every rank in the same order with
// the same arguments; a failed data transfer is kept, not thrown, so the rank still makes the
// remaining collective calls, and the failure is thrown everywhere after the close.
#include "sphworks/io/collective_file.hpp"

#include "checkpoint_layout.hpp"
#include "hdf5_util.hpp"
#include "mpi_agree.hpp"
#include "particle_layout.hpp"
#include "sphworks/core/error.hpp"
#include "sphworks/io/atomic_file.hpp"

#include <functional>
#include <optional>
#include <set>
#include <tuple>

namespace sphworks::io {

namespace {

namespace fs = std::filesystem;
using mpi::Failure;

h5::Id mpio_access(MPI_Comm comm) {
  h5::Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.valid() || H5Pset_fapl_mpio(fapl.get(), comm, MPI_INFO_NULL) < 0)
    throw Error("collective file: cannot set up MPI-IO file access (" + h5::last_error() + ")");
  return fapl;
}

h5::Id collective_transfer() {
  h5::Id x(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
  if (!x.valid() || H5Pset_dxpl_mpio(x.get(), H5FD_MPIO_COLLECTIVE) < 0)
    throw Error("collective file: cannot set up collective transfers (" + h5::last_error() + ")");
  return x;
}

// --- rank 0's settings on every rank ---

void pack(mpi::Packer& b, const ParticleMetadata& m) {
  b.put(m.dr);
  b.put(m.time);
  b.put(m.step);
  b.put(m.case_name);
  b.put(m.creator);
  b.put(m.local_origin.x());
  b.put(m.local_origin.y());
  b.put(m.local_origin.z());
  b.put(m.crs);
  b.put(m.next_id);
}

void unpack(mpi::Unpacker& b, ParticleMetadata& m) {
  b.get(m.dr);
  b.get(m.time);
  b.get(m.step);
  b.get(m.case_name);
  b.get(m.creator);
  double x = 0, y = 0, z = 0;
  b.get(x);
  b.get(y);
  b.get(z);
  m.local_origin = Vec3(x, y, z);
  b.get(m.crs);
  b.get(m.next_id);
}

template <class Map>
void pack_map(mpi::Packer& b, const Map& m) {
  b.put(static_cast<std::uint64_t>(m.size()));
  for (const auto& [k, v] : m) {
    b.put(k);
    b.put(v);
  }
}

template <class Map>
void unpack_map(mpi::Unpacker& b, Map& m) {
  std::uint64_t n = 0;
  b.get(n);
  m.clear();
  for (std::uint64_t i = 0; i < n; ++i) {
    std::string k;
    typename Map::mapped_type v{};
    b.get(k);
    b.get(v);
    m.emplace(std::move(k), std::move(v));
  }
}

/// Everything a writer takes from rank 0; `fill` packs rank 0's values, `read` unpacks them.
void share(MPI_Comm comm, const std::function<void(mpi::Packer&)>& fill,
           const std::function<void(mpi::Unpacker&)>& read) {
  mpi::Packer b;
  const bool root = mpi::rank_of(comm) == 0;
  if (root) fill(b);
  mpi::broadcast(comm, b.bytes());
  if (!root) {
    mpi::Unpacker u(b.bytes());
    read(u);
  }
}

// --- writing ---

/// Rank 0's temporary file beside the target (an AtomicFile: parent directories created, the
/// temporary removed on failure), its name known to every rank.
class CollectiveTarget {
 public:
  CollectiveTarget(MPI_Comm comm, const fs::path& path) : comm_(comm) {
    Failure f;
    std::vector<char> temp;
    if (mpi::rank_of(comm) == 0)
      f.attempt([&] {
        file_.emplace(path);
        const std::string t = file_->temp_path().string();
        temp.assign(t.begin(), t.end());
      });
    f.agree(comm);
    mpi::broadcast(comm, temp);
    temp_ = std::string(temp.begin(), temp.end());
  }
  const fs::path& temp_path() const { return temp_; }
  /// Rank 0 renames after the collective close; every rank returns (or throws) after it.
  void commit() {
    Failure f;
    if (file_) f.attempt([&] { file_->commit(); });
    f.agree(comm_);
  }

 private:
  MPI_Comm comm_;
  std::optional<AtomicFile> file_;
  fs::path temp_;
};

using WriteBody = std::function<void(hid_t root, hid_t xfer, Failure& f)>;

/// Creates `temp` collectively, runs `body` and closes the file; throws on every rank if any
/// rank failed.
void write_collectively(MPI_Comm comm, const fs::path& temp, const std::string& name,
                        const WriteBody& body) {
  Failure f;
  {
    h5::ErrorSilence quiet;
    h5::Id fapl, xfer, file;
    f.attempt([&] {
      fapl = mpio_access(comm);
      xfer = collective_transfer();
      file = h5::create_file(temp, name, fapl.get());
    });
    f.agree(comm);
    f.attempt([&] { body(file.get(), xfer.get(), f); });
    f.attempt([&] { h5::close_file(file, name); });
  }
  f.agree(comm);
}

/// The particle part of a file: root attributes, then one dataset per selected field with this
/// rank's rows at rows.offset.
void write_particles(hid_t root, const ParticleSet& p, const ParticleMetadata& meta,
                     const RowSlice& rows, int compression,
                     const std::vector<std::string>& selected, hid_t xfer,
                     const std::string& name, Failure& f) {
  layout::write_particle_root(root, meta, rows.total, selected, name);
  layout::for_each_selected_field(p, selected, [&](const FieldInfo& info, const void* data) {
    const h5::Scalar type = h5::scalar_of(info.type);
    h5::Id ds = h5::create_dataset(root, std::string(info.name), type, info.components,
                                   static_cast<std::size_t>(rows.total), compression, name);
    f.attempt([&] {
      h5::write_rows(ds.get(), type, info.components, rows.offset, rows.count, data, xfer, name);
    });
    layout::write_field_attrs(ds.get(), info, name);
  });
}

std::string on_rank(MPI_Comm comm) {
  return "rank " + std::to_string(mpi::rank_of(comm)) + " of " +
         std::to_string(mpi::size_of(comm));
}

/// Rank-local checks of the per-particle arrays against rank 0's component counts.
void check_particle_arrays(MPI_Comm comm, const std::string& name, std::size_t owned,
                           const std::map<std::string, int>& components,
                           const std::map<std::string, int>& my_components,
                           const std::map<std::string, std::vector<double>>& arrays,
                           const CheckpointState& state) {
  const std::string who = name + ": " + on_rank(comm) + ": ";
  if (my_components != components)
    throw Error(who + "particle_array_components differ from rank 0's; pass the same names and "
                      "component counts on every rank");
  for (const auto& [k, c] : components) {
    layout::check_state_name(k, name, "particle array");
    if (c < 1)
      throw Error(who + "particle array '" + k + "' has " + std::to_string(c) +
                  " components; give 1 or more");
    if (state.arrays.count(k))
      throw Error(who + "'" + k + "' is both a state array and a particle array; rename one");
    const auto it = arrays.find(k);
    if (it == arrays.end())
      throw Error(who + "particle array '" + k +
                  "' missing; every rank passes every particle array (empty without particles)");
    const std::size_t want = owned * static_cast<std::size_t>(c);
    if (it->second.size() != want)
      throw Error(who + "particle array '" + k + "' has " + std::to_string(it->second.size()) +
                  " values for " + std::to_string(owned) + " particles x " + std::to_string(c) +
                  " components (" + std::to_string(want) + ")");
  }
  for (const auto& [k, v] : arrays)
    if (!components.count(k))
      throw Error(who + "particle array '" + k + "' has no entry in particle_array_components");
}

// --- reading ---

using ReadBody = std::function<void(hid_t root, hid_t xfer, Failure& f)>;

/// Opens `path` collectively and runs `body`; throws on every rank if any rank failed.
void read_collectively(MPI_Comm comm, const fs::path& path, const h5::Reader& r,
                       const ReadBody& body) {
  Failure f;
  {
    h5::ErrorSilence quiet;
    h5::Id fapl, xfer, file;
    f.attempt([&] {
      fapl = mpio_access(comm);
      xfer = collective_transfer();
      file = h5::open_file(path, r, fapl.get());
    });
    f.agree(comm);
    f.attempt([&] { body(file.get(), xfer.get(), f); });
  }  // the collective close
  f.agree(comm);
}

/// This rank's rows of every present particle dataset into `out`.
void read_particle_rows(layout::OpenedParticles& o, const RowSlice& rows, hid_t xfer,
                        const h5::Reader& r, ParticleFile& out, Failure& f) {
  out.meta = o.meta;
  out.absent_fields = o.absent_fields;
  // Absent fields keep the neutral values that resize gives.
  out.particles.resize(static_cast<std::size_t>(rows.count));
  layout::for_each_field_indexed(out.particles, [&](std::size_t k, const FieldInfo& info,
                                                    auto& v) {
    if (!o.present[k]) return;
    f.attempt([&] {
      h5::read_rows(o.sets[k], h5::scalar_of(info.type), info.components, rows.offset,
                    rows.count, v.data(), xfer, r, "dataset '" + std::string(info.name) + "'");
    });
  });
}

}  // namespace

RowSlice even_slice(std::uint64_t total, int rank, int ranks) {
  // 128-bit products: total × rank may exceed 64 bits long before total does.
  __extension__ using Wide = unsigned __int128;
  const auto bound = [&](int k) {
    return static_cast<std::uint64_t>(Wide(total) * Wide(k) / Wide(ranks));
  };
  RowSlice s;
  s.total = total;
  s.offset = bound(rank);
  s.count = bound(rank + 1) - s.offset;
  return s;
}

void write_particle_file_collective(MPI_Comm comm, const fs::path& path, const ParticleSet& p,
                                    const ParticleMetadata& meta, int compression,
                                    const std::optional<std::vector<std::string>>& fields) {
  const std::string name = path.string();
  ParticleMetadata m = meta;
  int level = compression;
  std::optional<std::vector<std::string>> wanted = fields;
  share(
      comm,
      [&](mpi::Packer& b) {
        pack(b, m);
        b.put(level);
        b.put(static_cast<std::uint8_t>(wanted.has_value()));
        if (wanted) b.put(*wanted);
      },
      [&](mpi::Unpacker& b) {
        unpack(b, m);
        b.get(level);
        std::uint8_t has = 0;
        b.get(has);
        wanted.reset();
        if (has) b.get(wanted.emplace());
      });

  Failure f;
  std::vector<std::string> selected;
  f.attempt([&] {
    selected = layout::writer_fields(name, level, wanted);
    // Before anything touches the disk: a torn set would write a file that no reader accepts.
    p.check_consistent();
  });
  const RowSlice rows = mpi::concatenated_rows(comm, p.owned());
  f.agree(comm);

  CollectiveTarget out(comm, path);
  write_collectively(comm, out.temp_path(), name, [&](hid_t root, hid_t xfer, Failure& wf) {
    write_particles(root, p, m, rows, level, selected, xfer, name, wf);
  });
  out.commit();
}

void write_checkpoint_collective(MPI_Comm comm, const fs::path& path, const ParticleSet& p,
                                 const ParticleMetadata& meta, const CheckpointState& state,
                                 const std::map<std::string, std::vector<double>>& particle_arrays,
                                 const std::map<std::string, int>& particle_array_components) {
  const std::string name = path.string();
  const bool root_rank = mpi::rank_of(comm) == 0;
  ParticleMetadata m = meta;
  CheckpointState s = state;
  std::map<std::string, int> components = particle_array_components;
  share(
      comm,
      [&](mpi::Packer& b) {
        pack(b, m);
        pack_map(b, s.reals);
        pack_map(b, s.integers);
        pack_map(b, s.strings);
        pack_map(b, s.arrays);
        pack_map(b, components);
      },
      [&](mpi::Unpacker& b) {
        unpack(b, m);
        unpack_map(b, s.reals);
        unpack_map(b, s.integers);
        unpack_map(b, s.strings);
        unpack_map(b, s.arrays);
        unpack_map(b, components);
      });

  Failure f;
  layout::StateTables tables;
  std::vector<std::string> all_fields, array_names;
  f.attempt([&] {
    // Names first: a bad one must not cost a half-written file.
    tables = layout::tabulate_state(s, name);
    p.check_consistent();
    check_particle_arrays(comm, name, p.owned(), components, particle_array_components,
                          particle_arrays, s);
    all_fields = layout::writer_fields(name, 0, std::nullopt);
    // One name list in std::map order, as the serial writer lists state.arrays.
    std::set<std::string> names;
    for (const auto& [k, v] : s.arrays) names.insert(k);
    for (const auto& [k, c] : components) names.insert(k);
    array_names.assign(names.begin(), names.end());
  });
  const RowSlice rows = mpi::concatenated_rows(comm, p.owned());
  f.agree(comm);

  CollectiveTarget out(comm, path);
  write_collectively(comm, out.temp_path(), name, [&](hid_t root, hid_t xfer, Failure& wf) {
    // Every field, uncompressed: a restart needs all of them, and speed matters more than size.
    write_particles(root, p, m, rows, 0, all_fields, xfer, name, wf);
    // Values every rank holds: created by all, written by rank 0 alone.
    const layout::PutValues put = [&](hid_t loc, const std::string& dname, h5::Scalar type,
                                      std::size_t n, const void* data) {
      h5::Id ds = h5::create_dataset(loc, dname, type, 1, n, 0, name);
      wf.attempt([&] {
        h5::write_rows(ds.get(), type, 1, 0, root_rank ? n : 0, data, xfer, name);
      });
      return ds;
    };
    h5::Id arrays = layout::write_state_group(root, tables, array_names, put, name);
    for (const std::string& k : array_names) {
      if (const auto it = s.arrays.find(k); it != s.arrays.end()) {
        put(arrays.get(), k, h5::Scalar::F64, it->second.size(), it->second.data());
        continue;
      }
      // A per-particle array: this rank's rows of components values each, in rank order.
      const auto c = static_cast<std::uint64_t>(components.at(k));
      h5::Id ds = h5::create_dataset(arrays.get(), k, h5::Scalar::F64, 1,
                                     static_cast<std::size_t>(rows.total * c), 0, name);
      wf.attempt([&] {
        h5::write_rows(ds.get(), h5::Scalar::F64, 1, rows.offset * c, rows.count * c,
                       particle_arrays.at(k).data(), xfer, name);
      });
    }
  });
  out.commit();
}

ParticleFile read_particle_file_slice(MPI_Comm comm, const fs::path& path, RowSlice* slice) {
  const h5::Reader r{path.string()};
  ParticleFile out;
  RowSlice rows;
  read_collectively(comm, path, r, [&](hid_t root, hid_t xfer, Failure& f) {
    // Every refusal before any data is read or memory allocated.
    layout::OpenedParticles o = layout::open_particles(root, r);
    rows = even_slice(o.count, mpi::rank_of(comm), mpi::size_of(comm));
    read_particle_rows(o, rows, xfer, r, out, f);
  });
  if (slice) *slice = rows;
  return out;
}

CheckpointFile read_checkpoint_slice(MPI_Comm comm, const fs::path& path,
                                     const std::map<std::string, int>& particle_arrays,
                                     std::map<std::string, std::vector<double>>* sliced,
                                     RowSlice* slice) {
  const h5::Reader r{path.string()};
  // A bad component count is the caller's error; it must be seen before any collective read.
  Failure bad;
  bad.attempt([&] {
    for (const auto& [k, c] : particle_arrays)
      if (c < 1)
        throw Error(path.string() + ": " + on_rank(comm) + ": particle array '" + k + "' has " +
                    std::to_string(c) + " components; give 1 or more");
  });
  bad.agree(comm);

  CheckpointFile out;
  RowSlice rows;
  std::map<std::string, std::vector<double>> got;
  read_collectively(comm, path, r, [&](hid_t root, hid_t xfer, Failure& f) {
    h5::Id cp = layout::open_state_group(root, r);
    // Per-particle arrays wait for the particle count; the others are read whole, by all ranks.
    std::vector<std::tuple<std::string, h5::Dataset, std::string, int>> per_particle;
    layout::read_state_group(cp.get(), r, out.state,
                             [&](const std::string& n, h5::Dataset& d, const std::string& place) {
                               if (const auto it = particle_arrays.find(n); it != particle_arrays.end()) {
                                 per_particle.emplace_back(n, std::move(d), place, it->second);
                                 return;
                               }
                               std::vector<double> v(d.rows);
                               f.attempt([&] {
                                 h5::read_rows(d, h5::Scalar::F64, 1, 0, d.rows, v.data(), xfer,
                                               r, place);
                               });
                               out.state.arrays.emplace(n, std::move(v));
                             });
    layout::OpenedParticles o = layout::open_particles(root, r);
    if (!o.absent_fields.empty())
      r.refuse("dataset '" + o.absent_fields.front() + "'",
               "missing: a checkpoint holds every particle field", layout::kCheckpointFix);
    rows = even_slice(o.count, mpi::rank_of(comm), mpi::size_of(comm));
    for (auto& [n, d, place, comps] : per_particle) {
      const auto c = static_cast<std::uint64_t>(comps);
      if (d.rows != o.count * c)
        r.refuse(place,
                 "has " + std::to_string(d.rows) + " values, expected " + std::to_string(c) +
                     " per particle for " + std::to_string(o.count) + " particles",
                 layout::kCheckpointFix);
    }
    for (auto& [n, d, place, comps] : per_particle) {
      const auto c = static_cast<std::uint64_t>(comps);
      std::vector<double> v(static_cast<std::size_t>(rows.count * c));
      f.attempt([&] {
        h5::read_rows(d, h5::Scalar::F64, 1, rows.offset * c, rows.count * c, v.data(), xfer, r,
                      place);
      });
      got.emplace(n, std::move(v));
    }
    read_particle_rows(o, rows, xfer, r, out.particles, f);
  });
  if (sliced) *sliced = std::move(got);
  if (slice) *slice = rows;
  return out;
}

}  // namespace sphworks::io
