#pragma once
// The layout of a particle file (docs/file-format.md), shared by the serial writer and reader
// (particle_file.cpp) and the collective ones over MPI-IO (collective_file.cpp), so that both
// write the same datasets, types, shapes and attributes and refuse the same files. Private to
// libs/io.
#include "hdf5_util.hpp"
#include "sphworks/core/error.hpp"
#include "sphworks/io/particle_file.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace sphworks::io::layout {

inline constexpr const char* kParticleFormat = "sphworks-particles";

/// The FieldType that the C++ element type T of a field implies; the registry must agree with
/// the storage or the raw buffer handed to HDF5 would be misread.
template <class T>
constexpr FieldType storage_type() {
  if constexpr (std::is_same_v<T, std::uint64_t>) return FieldType::UInt64;
  else if constexpr (std::is_same_v<T, std::int64_t>) return FieldType::Int64;
  else if constexpr (std::is_same_v<T, std::int32_t>) return FieldType::Int32;
  else if constexpr (std::is_same_v<T, std::uint8_t> || std::is_same_v<T, Kind>) return FieldType::UInt8;
  else {
    static_assert(std::is_same_v<T, double> || std::is_same_v<T, Vec3>, "unsupported field type");
    return FieldType::Float64;
  }
}

template <class T>
void check_registry(const FieldInfo& info) {
  constexpr int comps = std::is_same_v<T, Vec3> ? 3 : 1;
  if (info.type != storage_type<T>() || info.components != comps)
    throw Error("particle file: field '" + std::string(info.name) +
                "' is declared with a type that differs from its storage");
}

// --- writing ---

/// The datasets a writer writes: the compression level checked (0..9) and the selection
/// resolved (resolve_particle_fields; every field when `fields` is empty); Error naming `file`.
std::vector<std::string> writer_fields(const std::string& file, int compression,
                                       const std::optional<std::vector<std::string>>& fields);

/// The root attributes: format and version, the metadata, `count` and `fields`.
void write_particle_root(hid_t root, const ParticleMetadata& meta, std::uint64_t count,
                         const std::vector<std::string>& selected, const std::string& file);

/// The attributes `unit` and `meaning` of a field's dataset.
void write_field_attrs(hid_t ds, const FieldInfo& info, const std::string& file);

/// Calls f(info, data) for every field of `p` listed in `selected`, in registry order; `data`
/// points at the field's first value (rows × components values of h5::scalar_of(info.type)).
template <class F>
void for_each_selected_field(const ParticleSet& p, const std::vector<std::string>& selected,
                             F&& f) {
  p.for_each_field([&](const FieldInfo& info, const auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    check_registry<T>(info);
    for (const auto& s : selected)
      if (s == info.name) {
        f(info, static_cast<const void*>(v.data()));
        return;
      }
  });
}

// --- reading ---

/// The file-level attributes (format and version checked); `count` gets the attribute `count`.
ParticleMetadata read_particle_root(hid_t root, const h5::Reader& r, std::uint64_t& count);

/// A particle file whose root attributes were read and whose datasets were opened and checked
/// (present, rank, components, type, one row per particle): every refusal of
/// read_particle_file happens here, before any data is read or memory allocated.
struct OpenedParticles {
  ParticleMetadata meta;
  std::uint64_t count = 0;
  std::vector<h5::Dataset> sets;      ///< registry order; unopened where absent
  std::vector<bool> present;          ///< registry order
  std::vector<std::string> absent_fields;
};
OpenedParticles open_particles(hid_t root, const h5::Reader& r);

/// Calls f(k, info, vector&) for every field of `out` in registry order (k its registry index).
template <class F>
void for_each_field_indexed(ParticleSet& out, F&& f) {
  std::size_t k = 0;
  out.for_each_field([&](const FieldInfo& info, auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    check_registry<T>(info);
    f(k, info, v);
    ++k;
  });
}

}  // namespace sphworks::io::layout
