#pragma once
// Helpers of the collective-file tests (test_collective_file.cpp, test_collective_checkpoint.cpp):
// MPI ranks, a scratch directory shared by all ranks, a global particle set cut into uneven
// pieces (rank 1 none at all), bitwise comparisons, and a file's layout read through the HDF5
// API (every object, type, shape, storage, filter and attribute with its stored bytes) to
// compare a collective file with the serial one.
#include "sphworks/core/error.hpp"
#include "sphworks/io/collective_file.hpp"
#include "sphworks/io/particle_file.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <mpi.h>

#include <algorithm>
#include <cfloat>
#include <cstring>
#include <filesystem>
#include <map>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace sphworks::io::collective_test {

namespace fs = std::filesystem;

inline int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
inline int ranks() {
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}
inline void barrier() { MPI_Barrier(MPI_COMM_WORLD); }

/// A communicator of the first max(P - 1, 1) ranks (MPI_COMM_NULL on the last rank when
/// P > 1): a run or a restart on another number of ranks. The caller frees it.
inline MPI_Comm fewer_ranks() {
  MPI_Comm c = MPI_COMM_NULL;
  const bool in = rank() < std::max(ranks() - 1, 1);
  MPI_Comm_split(MPI_COMM_WORLD, in ? 0 : MPI_UNDEFINED, rank(), &c);
  return c;
}
inline int rank_in(MPI_Comm c) {
  int r = 0;
  MPI_Comm_rank(c, &r);
  return r;
}
inline int size_of(MPI_Comm c) {
  int s = 1;
  MPI_Comm_size(c, &s);
  return s;
}

/// Rank 0's string on every rank.
inline std::string from_rank0(std::string s) {
  int n = static_cast<int>(s.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
  s.resize(static_cast<std::size_t>(n));
  MPI_Bcast(s.data(), n, MPI_CHAR, 0, MPI_COMM_WORLD);
  return s;
}

/// One scratch directory for all ranks (rank 0 makes it), named after the test and the rank
/// count so that the 1-, 2- and 3-rank runs never share one.
inline fs::path shared_scratch() {
  std::string dir;
  if (rank() == 0) {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "." + info->name() + ".np" +
                       std::to_string(ranks());
    for (char& c : name)
      if (c == '/') c = '_';
    const fs::path d = test::binary_dir() / "test-scratch" / name;
    fs::remove_all(d);
    fs::create_directories(d);
    dir = d.string();
  }
  dir = from_rank0(dir);
  barrier();
  return dir;
}

inline double bits(std::uint64_t b) {
  double d;
  std::memcpy(&d, &b, sizeof d);
  return d;
}

/// A set whose doubles a text or float round trip would lose (NaN payload, -0, denormals).
inline ParticleSet make_set(std::size_t n) {
  ParticleSet p;
  p.resize(n);
  std::mt19937_64 rng(7);
  const auto d = [&](std::size_t i) {
    static const double special[] = {bits(0x7ff8000000000123ull), -0.0, 4.9e-324, DBL_MAX};
    // Otherwise random mantissa bits of either sign; r >> 2 clears the exponent's top bit, so
    // the value is finite (|x| < 2) and incompressible.
    const std::uint64_t r = rng();
    return i % 97 == 3 ? special[i % 4] : bits((r >> 2) | (r << 63));
  };
  for (std::size_t i = 0; i < n; ++i) {
    p.id[i] = (std::uint64_t{1} << 50) + 7 * i;
    p.kind[i] = static_cast<Kind>(i % 3);
    p.flags[i] = static_cast<std::uint8_t>(i % 4);
    p.body[i] = static_cast<std::int32_t>(i % 3) - 1;
    p.parent[i] = i % 3 == 2 ? static_cast<std::int64_t>(p.id[i] - 1) : -1;
    p.position[i] = Vec3(d(13 * i), d(13 * i + 1), d(13 * i + 2));
    p.velocity[i] = Vec3(d(13 * i + 3), d(13 * i + 4), d(13 * i + 5));
    p.normal[i] = Vec3(d(13 * i + 6), d(13 * i + 7), d(13 * i + 8));
    p.density[i] = d(13 * i + 9);
    p.pressure[i] = d(13 * i + 10);
    p.mass[i] = d(13 * i + 11);
    p.volume[i] = d(13 * i + 12);
  }
  return p;
}

inline ParticleMetadata make_meta() {
  ParticleMetadata m;
  m.dr = 0.55 / 30;
  m.time = 1.0 / 3.0;
  m.step = 123456789012;
  m.case_name = "spheric-test2";
  m.creator = "sph-solve 0.1.0 (abc123)";
  m.local_origin = Vec3(512345.5, 5012345.25, 812.0);
  m.crs = "EPSG:2154";
  m.next_id = std::uint64_t{1} << 51;
  return m;
}

/// Uneven pieces of `total` rows, rank 1 holding none: [offset, offset + count) per rank.
inline std::vector<RowSlice> uneven_pieces(std::size_t total) {
  const int p = ranks();
  std::vector<std::uint64_t> weight(static_cast<std::size_t>(p));
  for (int r = 0; r < p; ++r) weight[static_cast<std::size_t>(r)] = r == 1 ? 0 : 2 * r + 1;
  const std::uint64_t sum = std::accumulate(weight.begin(), weight.end(), std::uint64_t{0});
  std::vector<RowSlice> out(static_cast<std::size_t>(p));
  std::uint64_t at = 0;
  for (int r = 0; r < p; ++r) {
    auto& s = out[static_cast<std::size_t>(r)];
    s.offset = at;
    s.count = r == p - 1 ? total - at : total * weight[static_cast<std::size_t>(r)] / sum;
    s.total = total;
    at += s.count;
  }
  return out;
}

/// Rows [offset, offset + count) of `all` as a set of their own.
inline ParticleSet rows_of(const ParticleSet& all, std::uint64_t offset, std::uint64_t count) {
  ParticleSet p = all;
  std::vector<std::size_t> perm(static_cast<std::size_t>(count));
  std::iota(perm.begin(), perm.end(), static_cast<std::size_t>(offset));
  p.permute(perm);
  return p;
}

/// Bitwise comparison of every registry field.
inline void expect_same(const ParticleSet& a, const ParticleSet& b) {
  ASSERT_EQ(a.size(), b.size());
  std::vector<std::pair<const void*, std::size_t>> mem;
  a.for_each_field([&](const FieldInfo&, const auto& v) {
    mem.emplace_back(v.data(), v.size() * sizeof(v[0]));
  });
  std::size_t k = 0;
  b.for_each_field([&](const FieldInfo& info, const auto& v) {
    ASSERT_EQ(v.size() * sizeof(v[0]), mem[k].second) << info.name;
    if (mem[k].second > 0) {
      EXPECT_EQ(std::memcmp(v.data(), mem[k].first, mem[k].second), 0) << info.name;
    }
    ++k;
  });
}

inline void expect_same_meta(const ParticleMetadata& a, const ParticleMetadata& b) {
  EXPECT_EQ(std::memcmp(&a.dr, &b.dr, sizeof a.dr), 0);
  EXPECT_EQ(std::memcmp(&a.time, &b.time, sizeof a.time), 0);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.case_name, b.case_name);
  EXPECT_EQ(a.creator, b.creator);
  EXPECT_EQ(a.local_origin, b.local_origin);
  EXPECT_EQ(a.crs, b.crs);
  EXPECT_EQ(a.next_id, b.next_id);
}

// --- layout through the HDF5 API: every object, type, shape, storage, filter, attribute ---

inline std::string type_text(hid_t t) {
  std::ostringstream s;
  const H5T_class_t c = H5Tget_class(t);
  s << "class " << c << " size " << H5Tget_size(t);
  if (c == H5T_INTEGER) s << " sign " << H5Tget_sign(t) << " order " << H5Tget_order(t);
  if (c == H5T_FLOAT) s << " order " << H5Tget_order(t) << " precision " << H5Tget_precision(t);
  if (c == H5T_STRING)
    s << " pad " << H5Tget_strpad(t) << " cset " << H5Tget_cset(t) << " variable "
      << H5Tis_variable_str(t);
  return s.str();
}

inline std::string space_text(hid_t sp) {
  std::ostringstream s;
  s << "space " << H5Sget_simple_extent_type(sp) << " [";
  hsize_t dims[8] = {};
  const int n = H5Sget_simple_extent_dims(sp, dims, nullptr);
  for (int i = 0; i < n; ++i) s << (i ? "," : "") << dims[i];
  s << "]";
  return s.str();
}

using Layout = std::map<std::string, std::string>;

inline herr_t describe_attr(hid_t obj, const char* name, const H5A_info_t*, void* out) {
  auto& l = *static_cast<std::pair<Layout*, std::string>*>(out);
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  hid_t t = H5Aget_type(a);
  hid_t sp = H5Aget_space(a);
  // The stored bytes, read in the file's own type: values compared exactly.
  std::vector<unsigned char> buf(H5Tget_size(t) * static_cast<std::size_t>(std::max<hssize_t>(H5Sget_simple_extent_npoints(sp), 1)));
  H5Aread(a, t, buf.data());
  std::ostringstream s;
  s << type_text(t) << " " << space_text(sp) << " bytes";
  for (unsigned char c : buf) s << ' ' << int(c);
  (*l.first)[l.second + "@" + name] = s.str();
  H5Sclose(sp);
  H5Tclose(t);
  H5Aclose(a);
  return 0;
}

inline void describe_attrs(hid_t obj, const std::string& path, Layout& out) {
  std::pair<Layout*, std::string> ctx{&out, path};
  hsize_t idx = 0;
  H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &idx, describe_attr, &ctx);
}

inline herr_t describe_link(hid_t group, const char* name, const H5L_info_t*, void* out) {
  auto& l = *static_cast<Layout*>(out);
  hid_t o = H5Oopen(group, name, H5P_DEFAULT);
  std::ostringstream s;
  if (H5Iget_type(o) == H5I_DATASET) {
    hid_t t = H5Dget_type(o);
    hid_t sp = H5Dget_space(o);
    hid_t dcpl = H5Dget_create_plist(o);
    const H5D_layout_t lay = H5Pget_layout(dcpl);
    s << "dataset " << type_text(t) << " " << space_text(sp) << " layout " << lay;
    if (lay == H5D_CHUNKED) {
      hsize_t chunk[8] = {};
      const int n = H5Pget_chunk(dcpl, 8, chunk);
      s << " chunk";
      for (int i = 0; i < n; ++i) s << ' ' << chunk[i];
    }
    for (int i = 0; i < H5Pget_nfilters(dcpl); ++i) {
      unsigned flags = 0, cd[8] = {};
      std::size_t ncd = 8;
      char fname[64] = {};
      const H5Z_filter_t id = H5Pget_filter2(dcpl, static_cast<unsigned>(i), &flags, &ncd, cd,
                                             sizeof fname, fname, nullptr);
      s << " filter " << id << " (";
      for (std::size_t k = 0; k < ncd; ++k) s << ' ' << cd[k];
      s << ")";
    }
    H5Pclose(dcpl);
    H5Sclose(sp);
    H5Tclose(t);
  } else {
    s << "group";
  }
  l[std::string("/") + name] = s.str();
  describe_attrs(o, std::string("/") + name, l);
  H5Oclose(o);
  return 0;
}

/// Everything h5dump -H -p -A would show of a file, as comparable text per object.
inline Layout layout_of(const fs::path& f) {
  Layout l;
  hid_t file = H5Fopen(f.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(file, 0) << f;
  if (file < 0) return l;
  describe_attrs(file, "/", l);
  H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, describe_link, &l);
  H5Fclose(file);
  return l;
}

inline void expect_same_layout(const fs::path& serial, const fs::path& collective) {
  const Layout a = layout_of(serial), b = layout_of(collective);
  EXPECT_GT(a.size(), 12u);
  for (const auto& [k, v] : a) {
    const auto it = b.find(k);
    if (it == b.end()) {
      ADD_FAILURE() << k << " missing in the collective file";
      continue;
    }
    EXPECT_EQ(v, it->second) << k;
  }
  for (const auto& [k, v] : b)
    if (!a.count(k)) ADD_FAILURE() << k << " only in the collective file";
}

/// Writes `all` collectively from uneven pieces (rank 1 none; the last rank also holds ghost
/// rows that must not be written) and serially from rank 0 for reference.
inline void write_both(const ParticleSet& all, const fs::path& serial, const fs::path& collective,
                int compression, const std::optional<std::vector<std::string>>& fields) {
  const RowSlice mine = uneven_pieces(all.size())[static_cast<std::size_t>(rank())];
  ParticleSet p = rows_of(all, mine.offset, mine.count);
  if (rank() == ranks() - 1) {
    p.append(make_set(3));  // ghosts after the owned particles
    p.set_owned(static_cast<std::size_t>(mine.count));
  }
  write_particle_file_collective(MPI_COMM_WORLD, collective, p, make_meta(), compression, fields);
  if (rank() == 0) write_particle_file(serial, all, make_meta(), compression, fields);
  barrier();
}

/// Runs `f` on every rank, expecting the same InputError (or Error) everywhere; returns it.
template <class E, class F>
inline std::string expect_same_error_everywhere(F&& f) {
  std::string message;
  bool thrown = false;
  try {
    f();
  } catch (const E& e) {
    thrown = true;
    message = e.what();
  }
  EXPECT_TRUE(thrown);
  EXPECT_EQ(test::count_lines(message), 1) << message;
  EXPECT_EQ(message, from_rank0(message)) << "rank " << rank();
  return message;
}

inline std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace sphworks::io::collective_test
