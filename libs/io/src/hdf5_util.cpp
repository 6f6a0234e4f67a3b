#include "hdf5_util.hpp"

#include "sphworks/core/error.hpp"

#include <algorithm>
#include <array>

namespace sphworks::io::h5 {

ErrorSilence::ErrorSilence() {
  H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

ErrorSilence::~ErrorSilence() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

namespace {

herr_t first_error(unsigned n, const H5E_error2_t* e, void* out) {
  // Walking upwards, entry 0 is the innermost function: the most specific reason.
  if (n == 0 && e && e->desc) *static_cast<std::string*>(out) = e->desc;
  return 0;
}

hid_t native_type(Scalar s) {
  switch (s) {
    case Scalar::F64: return H5T_NATIVE_DOUBLE;
    case Scalar::I64: return H5T_NATIVE_INT64;
    case Scalar::U64: return H5T_NATIVE_UINT64;
    case Scalar::I32: return H5T_NATIVE_INT32;
    case Scalar::U32: return H5T_NATIVE_UINT32;
    case Scalar::U8: return H5T_NATIVE_UINT8;
  }
  return H5I_INVALID_HID;
}

// Files store explicit little-endian types so the layout does not depend on the writer's CPU.
hid_t file_type(Scalar s) {
  switch (s) {
    case Scalar::F64: return H5T_IEEE_F64LE;
    case Scalar::I64: return H5T_STD_I64LE;
    case Scalar::U64: return H5T_STD_U64LE;
    case Scalar::I32: return H5T_STD_I32LE;
    case Scalar::U32: return H5T_STD_U32LE;
    case Scalar::U8: return H5T_STD_U8LE;
  }
  return H5I_INVALID_HID;
}

std::size_t scalar_size(Scalar s) {
  switch (s) {
    case Scalar::F64: case Scalar::I64: case Scalar::U64: return 8;
    case Scalar::I32: case Scalar::U32: return 4;
    case Scalar::U8: return 1;
  }
  return 0;
}

bool scalar_signed(Scalar s) { return s == Scalar::I64 || s == Scalar::I32; }

/// Names a stored HDF5 type the way the docs do ("uint8", "float64", "string").
std::string describe(hid_t t) {
  const H5T_class_t c = H5Tget_class(t);
  const std::size_t bits = 8 * H5Tget_size(t);
  if (c == H5T_FLOAT) return "float" + std::to_string(bits);
  if (c == H5T_INTEGER)
    return (H5Tget_sign(t) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(bits);
  if (c == H5T_STRING) return "string";
  return "a compound or other non-scalar type";
}

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  const std::string why = last_error();
  throw Error(file + ": cannot write the HDF5 file: " + what + (why.empty() ? "" : " (" + why + ")"));
}

Id make_space(std::size_t n) {
  const hsize_t dims[1] = {n};
  return Id(H5Screate_simple(1, dims, nullptr), H5Sclose);
}

Id string_type(std::size_t size) {
  Id t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), std::max<std::size_t>(size, 1));
  H5Tset_strpad(t.get(), H5T_STR_NULLTERM);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

void put_attr(hid_t obj, const std::string& name, hid_t ftype, hid_t mtype, hid_t space,
              const void* data, const std::string& file) {
  Id a(H5Acreate2(obj, name.c_str(), ftype, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) fail(file, "attribute '" + name + "'");
  // An empty list (zero elements) has nothing to write, and its buffer may be null.
  if (data != nullptr && H5Awrite(a.get(), mtype, data) < 0) fail(file, "attribute '" + name + "'");
}

template <class T>
void put_scalar_attr(hid_t obj, const std::string& name, Scalar s, const T& v, std::size_t n,
                     const std::string& file) {
  Id space = n == 1 ? Id(H5Screate(H5S_SCALAR), H5Sclose) : make_space(n);
  put_attr(obj, name, file_type(s), native_type(s), space.get(), &v, file);
}

/// Opens an attribute, refusing when it is missing; checks its element count.
Id open_attr(hid_t obj, const std::string& name, std::size_t count, const Reader& r,
             const std::string& place, Id& type) {
  if (H5Aexists(obj, name.c_str()) <= 0)
    r.refuse(place, "attribute '" + name + "' missing",
             "the file is not a complete sphworks file; regenerate it");
  Id a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  Id space(H5Aget_space(a.get()), H5Sclose);
  type = Id(H5Aget_type(a.get()), H5Tclose);
  if (!a.valid() || !space.valid() || !type.valid())
    r.refuse(place, "attribute '" + name + "' unreadable (" + last_error() + ")",
             "the file is damaged; regenerate it");
  if (count > 0 && H5Sget_simple_extent_npoints(space.get()) != static_cast<hssize_t>(count))
    r.refuse(place, "attribute '" + name + "' has " +
                        std::to_string(H5Sget_simple_extent_npoints(space.get())) +
                        " values, expected " + std::to_string(count),
             "regenerate the file");
  return a;
}

template <class T>
T get_number(hid_t obj, const std::string& name, Scalar s, std::size_t count, const Reader& r,
             const std::string& place) {
  Id type;
  Id a = open_attr(obj, name, count, r, place, type);
  const H5T_class_t c = H5Tget_class(type.get());
  // Integers convert losslessly enough into a double attribute (dr = 1 written by h5py);
  // a float stored where an integer belongs is refused.
  const bool ok = c == H5T_INTEGER || (c == H5T_FLOAT && s == Scalar::F64);
  if (!ok)
    r.refuse(place, "attribute '" + name + "' is " + describe(type.get()) + ", expected " +
                        scalar_name(s),
             "regenerate the file");
  T v{};
  if (H5Aread(a.get(), native_type(s), &v) < 0)
    r.refuse(place, "attribute '" + name + "' unreadable (" + last_error() + ")",
             "regenerate the file");
  return v;
}

}  // namespace

std::string last_error() {
  std::string s;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, first_error, &s);
  return s;
}

Scalar scalar_of(FieldType t) {
  switch (t) {
    case FieldType::Float64: return Scalar::F64;
    case FieldType::Int64: return Scalar::I64;
    case FieldType::UInt64: return Scalar::U64;
    case FieldType::Int32: return Scalar::I32;
    case FieldType::UInt8: return Scalar::U8;
  }
  throw Error("h5::scalar_of: unknown FieldType");
}

const char* scalar_name(Scalar s) {
  switch (s) {
    case Scalar::F64: return "float64";
    case Scalar::I64: return "int64";
    case Scalar::U64: return "uint64";
    case Scalar::I32: return "int32";
    case Scalar::U32: return "uint32";
    case Scalar::U8: return "uint8";
  }
  return "?";
}

void Reader::refuse(const std::string& place, const std::string& what,
                    const std::string& fix) const {
  throw InputError(input_message(file, place, what, fix));
}

// --- writing ---

Id create_file(const std::filesystem::path& temp, const std::string& file, hid_t fapl) {
  Id f(H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), H5Fclose);
  if (!f.valid()) fail(file, "cannot create '" + temp.string() + "'");
  return f;
}

Id create_group(hid_t loc, const std::string& name, const std::string& file) {
  Id g(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) fail(file, "group '" + name + "'");
  return g;
}

void write_attr(hid_t obj, const std::string& name, const std::string& value,
                const std::string& file) {
  Id t = string_type(value.size() + 1);
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  put_attr(obj, name, t.get(), t.get(), space.get(), value.c_str(), file);
}

void write_attr(hid_t obj, const std::string& name, double v, const std::string& file) {
  put_scalar_attr(obj, name, Scalar::F64, v, 1, file);
}
void write_attr(hid_t obj, const std::string& name, int v, const std::string& file) {
  const std::int32_t w = v;
  put_scalar_attr(obj, name, Scalar::I32, w, 1, file);
}
void write_attr(hid_t obj, const std::string& name, std::int64_t v, const std::string& file) {
  put_scalar_attr(obj, name, Scalar::I64, v, 1, file);
}
void write_attr(hid_t obj, const std::string& name, std::uint64_t v, const std::string& file) {
  put_scalar_attr(obj, name, Scalar::U64, v, 1, file);
}
void write_attr(hid_t obj, const std::string& name, const Vec3& v, const std::string& file) {
  const std::array<double, 3> a{v.x(), v.y(), v.z()};
  Id space = make_space(3);
  put_attr(obj, name, file_type(Scalar::F64), native_type(Scalar::F64), space.get(), a.data(),
           file);
}

void write_attr(hid_t obj, const std::string& name, const std::vector<std::string>& values,
                const std::string& file) {
  // Fixed-length strings, one element per value, each padded to the longest plus a NUL.
  std::size_t len = 1;
  for (const auto& v : values) len = std::max(len, v.size() + 1);
  std::vector<char> buf(len * values.size(), '\0');
  for (std::size_t i = 0; i < values.size(); ++i)
    std::copy(values[i].begin(), values[i].end(), buf.begin() + static_cast<std::ptrdiff_t>(i * len));
  Id t = string_type(len);
  Id space = make_space(values.size());
  put_attr(obj, name, t.get(), t.get(), space.get(), buf.data(), file);
}

Id create_dataset(hid_t loc, const std::string& name, Scalar type, int components,
                  std::size_t rows, int compression, const std::string& file) {
  const int rank = components == 1 ? 1 : 2;
  const hsize_t dims[2] = {rows, static_cast<hsize_t>(components)};
  Id space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (compression > 0 && rows > 0) {
    if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0)
      throw Error(file + ": this HDF5 library has no deflate filter; write with compression 0");
    // About 1 MiB per chunk: large enough for good ratios, small enough for partial reads.
    const std::size_t per_row = scalar_size(type) * static_cast<std::size_t>(components);
    const hsize_t chunk[2] = {std::clamp<hsize_t>((1u << 20) / per_row, 1, rows),
                              static_cast<hsize_t>(components)};
    // Shuffle groups the bytes of equal significance, which deflate then compresses far
    // better for doubles and 64-bit ids.
    if (H5Pset_chunk(dcpl.get(), rank, chunk) < 0 || H5Pset_shuffle(dcpl.get()) < 0 ||
        H5Pset_deflate(dcpl.get(), static_cast<unsigned>(compression)) < 0)
      fail(file, "dataset '" + name + "' filters");
  }
  Id ds(H5Dcreate2(loc, name.c_str(), file_type(type), space.get(), H5P_DEFAULT, dcpl.get(),
                   H5P_DEFAULT),
        H5Dclose);
  if (!ds.valid()) fail(file, "dataset '" + name + "'");
  return ds;
}

Id write_dataset(hid_t loc, const std::string& name, Scalar type, int components,
                 std::size_t rows, const void* data, int compression, const std::string& file) {
  Id ds = create_dataset(loc, name, type, components, rows, compression, file);
  // An empty dataset has nothing to transfer (and the caller's pointer may be null).
  if (rows > 0 && H5Dwrite(ds.get(), native_type(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(file, "dataset '" + name + "'");
  return ds;
}

namespace {

/// The file and memory selections of rows [offset, offset + count) of a dataset whose file
/// space is `fspace`: a hyperslab, or nothing at all on a process with no rows (a collective
/// transfer still needs its call).
struct RowSelection {
  Id file, memory;
};

bool select_rows(hid_t ds, int components, std::uint64_t offset, std::uint64_t count,
                 RowSelection& sel, hsize_t& extent) {
  sel.file = Id(H5Dget_space(ds), H5Sclose);
  if (!sel.file.valid()) return false;
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_dims(sel.file.get(), dims, nullptr);
  if (rank < 1) return false;
  extent = dims[0];
  const hsize_t start[2] = {offset, 0};
  // A memory space of one row when there are none: H5Sselect_none then empties it.
  const hsize_t block[2] = {std::max<hsize_t>(count, 1), static_cast<hsize_t>(components)};
  sel.memory = Id(H5Screate_simple(rank, block, nullptr), H5Sclose);
  if (!sel.memory.valid()) return false;
  if (count == 0)
    return H5Sselect_none(sel.file.get()) >= 0 && H5Sselect_none(sel.memory.get()) >= 0;
  return H5Sselect_hyperslab(sel.file.get(), H5S_SELECT_SET, start, nullptr, block, nullptr) >= 0;
}

}  // namespace

void write_rows(hid_t ds, Scalar type, int components, std::uint64_t offset, std::uint64_t count,
                const void* data, hid_t xfer, const std::string& file) {
  RowSelection sel;
  hsize_t extent = 0;
  if (!select_rows(ds, components, offset, count, sel, extent)) fail(file, "dataset selection");
  if (extent == 0) return;  // every process sees the same extent: all skip alike
  if (offset + count > extent)
    throw Error(file + ": rows " + std::to_string(offset) + ".." + std::to_string(offset + count) +
                " beyond the dataset's " + std::to_string(extent));
  // A process with no rows may hold no buffer at all, but HDF5 wants a pointer.
  static const std::uint64_t none = 0;
  if (H5Dwrite(ds, native_type(type), sel.memory.get(), sel.file.get(), xfer,
               data ? data : &none) < 0)
    fail(file, "dataset rows");
}

void close_file(Id& file, const std::string& name) {
  if (!file.close()) fail(name, "closing the file");
}

// --- reading ---

Id open_file(const std::filesystem::path& path, const Reader& r, hid_t fapl) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    r.refuse("", "file not found", "check the path (relative paths are taken from the case file)");
  Id f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl), H5Fclose);
  if (f.valid()) return f;
  const std::string why = last_error();
  if (H5Fis_hdf5(path.c_str()) <= 0)
    r.refuse("", "not an HDF5 file", "give a file written by sphworks");
  r.refuse("", "damaged or truncated HDF5 file (" + why + ")",
           "regenerate it (an interrupted copy or a full disk truncates files)");
}

bool has_attr(hid_t obj, const std::string& name) { return H5Aexists(obj, name.c_str()) > 0; }

void write_format(hid_t root, const std::string& format, int major, int minor,
                  const std::string& file) {
  write_attr(root, "format", format, file);
  write_attr(root, "format_version_major", major, file);
  write_attr(root, "format_version_minor", minor, file);
}

void check_format(hid_t root, const Reader& r, const std::string& format, int our_major,
                  const std::string& kind, const std::string& writers) {
  // Identity and version first: everything after depends on the layout they promise.
  if (!has_attr(root, "format"))
    r.refuse("attribute 'format'", "missing: not a sphworks " + kind,
             "give a " + kind + " written by " + writers);
  const std::string found = read_string_attr(root, "format", r, "");
  if (found != format)
    r.refuse("attribute 'format'", "is '" + found + "', expected '" + format + "'",
             "give a " + kind + " (this is not one)");
  const auto major = read_int_attr(root, "format_version_major", r, "");
  const auto minor = read_int_attr(root, "format_version_minor", r, "");
  const std::string version = std::to_string(major) + "." + std::to_string(minor);
  const std::string ours = std::to_string(our_major) + ".x";
  if (major > our_major)
    r.refuse("attribute 'format_version_major'",
             "written by a newer sphworks (format " + version + ", this build reads " + ours + ")",
             "upgrade sphworks");
  if (major < our_major)
    r.refuse("attribute 'format_version_major'",
             "written by an older sphworks (format " + version + ", this build reads " + ours + ")",
             "regenerate the file with this version");
  // A newer minor only adds datasets or attributes, which the readers ignore.
}

bool has_link(hid_t loc, const std::string& name) {
  return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0;
}

std::string read_string_attr(hid_t obj, const std::string& name, const Reader& r,
                             const std::string& place) {
  const auto v = read_string_list_attr(obj, name, r, place);
  if (v.size() != 1)
    r.refuse(place, "attribute '" + name + "' has " + std::to_string(v.size()) +
                        " values, expected 1",
             "regenerate the file");
  return v.front();
}

std::vector<std::string> read_string_list_attr(hid_t obj, const std::string& name,
                                               const Reader& r, const std::string& place) {
  Id type;
  Id a = open_attr(obj, name, 0, r, place, type);
  if (H5Tget_class(type.get()) != H5T_STRING)
    r.refuse(place, "attribute '" + name + "' is " + describe(type.get()) + ", expected string",
             "regenerate the file");
  Id space(H5Aget_space(a.get()), H5Sclose);
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get()));
  std::vector<std::string> out;
  out.reserve(n);
  if (H5Tis_variable_str(type.get()) > 0) {
    // Variable-length strings (what h5py writes by default): HDF5 allocates each one.
    std::vector<char*> ptrs(n, nullptr);
    Id mt(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mt.get(), H5T_VARIABLE);
    if (n > 0 && H5Aread(a.get(), mt.get(), ptrs.data()) < 0)
      r.refuse(place, "attribute '" + name + "' unreadable (" + last_error() + ")",
               "regenerate the file");
    for (char* p : ptrs) {
      out.emplace_back(p ? p : "");
      H5free_memory(p);
    }
    return out;
  }
  const std::size_t len = H5Tget_size(type.get());
  std::vector<char> buf(len * n + 1, '\0');
  if (n > 0 && H5Aread(a.get(), type.get(), buf.data()) < 0)
    r.refuse(place, "attribute '" + name + "' unreadable (" + last_error() + ")",
             "regenerate the file");
  for (std::size_t i = 0; i < n; ++i) {
    const char* s = buf.data() + i * len;
    out.emplace_back(s, std::find(s, s + len, '\0'));
  }
  return out;
}

double read_double_attr(hid_t obj, const std::string& name, const Reader& r,
                        const std::string& place) {
  return get_number<double>(obj, name, Scalar::F64, 1, r, place);
}

std::int64_t read_int_attr(hid_t obj, const std::string& name, const Reader& r,
                           const std::string& place) {
  return get_number<std::int64_t>(obj, name, Scalar::I64, 1, r, place);
}

std::uint64_t read_uint_attr(hid_t obj, const std::string& name, const Reader& r,
                             const std::string& place) {
  return get_number<std::uint64_t>(obj, name, Scalar::U64, 1, r, place);
}

Vec3 read_vec3_attr(hid_t obj, const std::string& name, const Reader& r,
                    const std::string& place) {
  const auto a = get_number<std::array<double, 3>>(obj, name, Scalar::F64, 3, r, place);
  return Vec3(a[0], a[1], a[2]);
}

Id open_group(hid_t loc, const std::string& name, const Reader& r, const std::string& place,
              const std::string& fix) {
  if (!has_link(loc, name)) r.refuse(place, "group '" + name + "' missing", fix);
  Id g(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) r.refuse(place, "'" + name + "' is not a group", fix);
  return g;
}

Dataset open_dataset(hid_t loc, const std::string& name, Scalar type, int components,
                     const Reader& r, const std::string& place, const std::string& fix) {
  if (!has_link(loc, name)) r.refuse(place, "missing", fix);
  Dataset d;
  d.id = Id(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.id.valid())
    r.refuse(place, "not a readable dataset (" + last_error() + ")", fix);
  Id space(H5Dget_space(d.id.get()), H5Sclose);
  Id ftype(H5Dget_type(d.id.get()), H5Tclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  hsize_t dims[2] = {0, 0};
  const int want_rank = components == 1 ? 1 : 2;
  const std::string shape = components == 1 ? "N" : "N x " + std::to_string(components);
  if (rank != want_rank)
    r.refuse(place, "has rank " + std::to_string(rank) + ", expected shape " + shape,
             "regenerate the file");
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  if (rank == 2 && dims[1] != static_cast<hsize_t>(components))
    r.refuse(place,
             "has " + std::to_string(dims[1]) + " components, expected " + std::to_string(components),
             "regenerate the file");
  // The stored type must be the documented one: a silent conversion (int64 into int32, float
  // into an id) could clip values without notice.
  const H5T_class_t c = H5Tget_class(ftype.get());
  const bool want_int = type != Scalar::F64;
  const bool ok = (want_int ? c == H5T_INTEGER : c == H5T_FLOAT) &&
                  H5Tget_size(ftype.get()) == scalar_size(type) &&
                  (!want_int || (H5Tget_sign(ftype.get()) != H5T_SGN_NONE) == scalar_signed(type));
  if (!ok)
    r.refuse(place, "is " + describe(ftype.get()) + ", expected " + scalar_name(type),
             "regenerate the file");
  d.rows = static_cast<std::size_t>(dims[0]);
  return d;
}

void read_dataset(const Dataset& d, Scalar type, void* out, const Reader& r,
                  const std::string& place) {
  if (d.rows == 0) return;
  if (H5Dread(d.id.get(), native_type(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
    r.refuse(place, "cannot read the data (" + last_error() + ")",
             "the file is damaged or truncated; regenerate it");
}

void read_rows(const Dataset& d, Scalar type, int components, std::uint64_t offset,
               std::uint64_t count, void* out, hid_t xfer, const Reader& r,
               const std::string& place) {
  if (d.rows == 0) return;  // every process sees the same extent: all skip alike
  if (offset + count > d.rows)
    r.refuse(place, "has " + std::to_string(d.rows) + " rows, rows " + std::to_string(offset) +
                        ".." + std::to_string(offset + count) + " were asked for",
             "regenerate the file");
  RowSelection sel;
  hsize_t extent = 0;
  static std::uint64_t none = 0;
  if (!select_rows(d.id.get(), components, offset, count, sel, extent) ||
      H5Dread(d.id.get(), native_type(type), sel.memory.get(), sel.file.get(), xfer,
              out ? out : &none) < 0)
    r.refuse(place, "cannot read the data (" + last_error() + ")",
             "the file is damaged or truncated; regenerate it");
}

}  // namespace sphworks::io::h5
