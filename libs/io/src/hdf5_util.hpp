#pragma once
// Private helpers over the HDF5 C API for the particle and surface files: an owning handle for
// hid_t, a scope that silences HDF5's automatic error printing, and checked attribute and
// dataset I/O. Every writer failure throws sphworks::Error with HDF5's own innermost message;
// every reader refusal throws sphworks::InputError naming the file and the place.
//
// Files are opened with the default file access property list (the sec2 driver) unless the
// caller passes another one: the serial path works in a process that never called MPI_Init even
// though sphworks links the openmpi flavour of HDF5; the collective writers and readers
// (collective_file.cpp) pass an MPI-IO list and a collective transfer list to the row I/O.
#include "sphworks/core/particle_set.hpp"

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sphworks::io::h5 {

/// Owns one HDF5 identifier and closes it with the matching H5?close function.
class Id {
 public:
  using Closer = herr_t (*)(hid_t);
  Id() = default;
  Id(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~Id() { reset(); }
  Id(Id&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = H5I_INVALID_HID; }
  Id& operator=(Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      closer_ = o.closer_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now and reports failure (a file close is where buffered data reach the disk).
  bool close() {
    if (id_ < 0) return true;
    const herr_t r = closer_(id_);
    id_ = H5I_INVALID_HID;
    return r >= 0;
  }

 private:
  void reset() {
    if (id_ >= 0) closer_(id_);
    id_ = H5I_INVALID_HID;
  }
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

/// While alive, HDF5 does not print its error stack to stderr: failures become exceptions
/// with a one-line message instead. The previous handler is restored on exit.
class ErrorSilence {
 public:
  ErrorSilence();
  ~ErrorSilence();
  ErrorSilence(const ErrorSilence&) = delete;
  ErrorSilence& operator=(const ErrorSilence&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

/// The innermost description on HDF5's current error stack ("" if empty). Call right after
/// the failing API call: the next call clears the stack.
std::string last_error();

/// Scalar types stored in the files. FieldType covers the particle fields; triangles are U32.
enum class Scalar { F64, I64, U64, I32, U32, U8 };
Scalar scalar_of(FieldType t);
const char* scalar_name(Scalar s);

/// Context of a reader: the file name that every refusal names.
struct Reader {
  std::string file;
  [[noreturn]] void refuse(const std::string& place, const std::string& what,
                           const std::string& fix) const;
};

// --- writing (throw sphworks::Error naming `file`) ---
Id create_file(const std::filesystem::path& temp, const std::string& file,
               hid_t fapl = H5P_DEFAULT);
Id create_group(hid_t loc, const std::string& name, const std::string& file);
void write_attr(hid_t obj, const std::string& name, const std::string& value,
                const std::string& file);
void write_attr(hid_t obj, const std::string& name, double value, const std::string& file);
void write_attr(hid_t obj, const std::string& name, int value, const std::string& file);
void write_attr(hid_t obj, const std::string& name, std::int64_t value, const std::string& file);
void write_attr(hid_t obj, const std::string& name, std::uint64_t value,
                const std::string& file);
void write_attr(hid_t obj, const std::string& name, const Vec3& value, const std::string& file);
void write_attr(hid_t obj, const std::string& name, const std::vector<std::string>& values,
                const std::string& file);
/// Creates a rows×components dataset (rank 1 when components == 1) without writing it.
/// Chunked, shuffled and deflated when compression > 0 and rows > 0; contiguous otherwise.
Id create_dataset(hid_t loc, const std::string& name, Scalar type, int components,
                  std::size_t rows, int compression, const std::string& file);
/// Writes rows [offset, offset + count) of dataset `ds` from `data` (count × components values
/// of `type`) through the transfer list `xfer`. With a collective `xfer` every process of the
/// file's communicator calls it for the same dataset, count 0 included (it then selects
/// nothing); a dataset of 0 rows is skipped by all alike.
void write_rows(hid_t ds, Scalar type, int components, std::uint64_t offset, std::uint64_t count,
                const void* data, hid_t xfer, const std::string& file);
/// create_dataset, then the whole dataset written from `data` (serial).
Id write_dataset(hid_t loc, const std::string& name, Scalar type, int components,
                 std::size_t rows, const void* data, int compression, const std::string& file);
/// Closes the file and throws if the close (the final flush) fails.
void close_file(Id& file, const std::string& name);

// --- reading (throw sphworks::InputError through Reader::refuse) ---
Id open_file(const std::filesystem::path& path, const Reader& r, hid_t fapl = H5P_DEFAULT);
bool has_attr(hid_t obj, const std::string& name);
/// Writes a file's identity (attributes "format", "format_version_major/minor"), the
/// counterpart of check_format.
void write_format(hid_t root, const std::string& format, int major, int minor,
                  const std::string& file);
/// Checks a file's identity: attribute "format" equal to `format` and a major version equal to
/// `major` (a newer minor is accepted). `kind` names the file in messages ("particle file"),
/// `writers` who writes it ("sph-mesh2particles, sph-wall or sph-solve").
void check_format(hid_t root, const Reader& r, const std::string& format, int major,
                  const std::string& kind, const std::string& writers);
bool has_link(hid_t loc, const std::string& name);
std::string read_string_attr(hid_t obj, const std::string& name, const Reader& r,
                             const std::string& place);
std::vector<std::string> read_string_list_attr(hid_t obj, const std::string& name,
                                               const Reader& r, const std::string& place);
double read_double_attr(hid_t obj, const std::string& name, const Reader& r,
                        const std::string& place);
std::int64_t read_int_attr(hid_t obj, const std::string& name, const Reader& r,
                           const std::string& place);
std::uint64_t read_uint_attr(hid_t obj, const std::string& name, const Reader& r,
                             const std::string& place);
Vec3 read_vec3_attr(hid_t obj, const std::string& name, const Reader& r,
                    const std::string& place);
Id open_group(hid_t loc, const std::string& name, const Reader& r, const std::string& place,
              const std::string& fix);

/// An opened dataset whose rank, shape and type were checked.
struct Dataset {
  Id id;
  std::size_t rows = 0;
};
/// Opens `name` and checks: present (else refused with `fix`), rank 1 for components == 1 or
/// rank 2 with a second extent of `components`, scalar class/size/sign equal to `type`.
Dataset open_dataset(hid_t loc, const std::string& name, Scalar type, int components,
                     const Reader& r, const std::string& place, const std::string& fix);
/// Reads the whole dataset into `out` (rows × components values of `type`).
void read_dataset(const Dataset& d, Scalar type, void* out, const Reader& r,
                  const std::string& place);
/// Reads rows [offset, offset + count) of `d` into `out` through the transfer list `xfer`; the
/// collective rules of write_rows apply. Refuses rows beyond the dataset's extent.
void read_rows(const Dataset& d, Scalar type, int components, std::uint64_t offset,
               std::uint64_t count, void* out, hid_t xfer, const Reader& r,
               const std::string& place);

}  // namespace sphworks::io::h5
