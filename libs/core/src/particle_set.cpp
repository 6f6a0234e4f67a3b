#include "sphworks/core/particle_set.hpp"

#include <cstddef>
#include <cstring>
#include <type_traits>

#include "sphworks/core/error.hpp"

#include <array>
#include <string>

namespace sphworks {

std::string_view kind_name(Kind k) {
  switch (k) {
    case Kind::Fluid: return "fluid";
    case Kind::Wall: return "wall";
    case Kind::Fictitious: return "fictitious";
  }
  return "unknown";
}

namespace {
constexpr std::array<FieldInfo, 12> kFields{{
    {"id", FieldType::UInt64, 1, "", "unique particle id, 64-bit, never reused"},
    {"kind", FieldType::UInt8, 1, "", "0 fluid, 1 wall, 2 fictitious"},
    {"flags", FieldType::UInt8, 1, "", "bit 0 fill (edge wedge), bit 1 inflow buffer"},
    {"body", FieldType::Int32, 1, "", "index of the solid body (walls), -1 for fluid"},
    {"parent", FieldType::Int64, 1, "", "id of the parent wall particle (fictitious), else -1"},
    {"position", FieldType::Float64, 3, "m", "position relative to the local origin"},
    {"velocity", FieldType::Float64, 3, "m/s", "velocity"},
    {"normal", FieldType::Float64, 3, "", "unit wall normal into the fluid (walls), else 0"},
    {"density", FieldType::Float64, 1, "kg/m^3", "density"},
    {"pressure", FieldType::Float64, 1, "Pa", "pressure"},
    {"mass", FieldType::Float64, 1, "kg", "mass"},
    {"volume", FieldType::Float64, 1, "m^3", "sampling volume"},
}};

template <class T>
T neutral_value(const FieldInfo& info) {
  if constexpr (std::is_same_v<T, std::int32_t> || std::is_same_v<T, std::int64_t>) {
    return (info.name == "body" || info.name == "parent") ? T(-1) : T(0);
  } else if constexpr (std::is_same_v<T, Vec3>) {
    return Vec3::Zero();
  } else {
    return T{};
  }
}
}  // namespace

std::span<const FieldInfo> ParticleSet::fields() { return kFields; }

void ParticleSet::set_owned(std::size_t n) {
  if (n > size()) throw Error("ParticleSet::set_owned: more owned particles than stored");
  owned_ = n;
}

void ParticleSet::resize(std::size_t n) {
  for_each_field([n](const FieldInfo& info, auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    v.resize(n, neutral_value<T>(info));
  });
  owned_ = n;
}

void ParticleSet::reserve(std::size_t n) {
  for_each_field([n](const FieldInfo&, auto& v) { v.reserve(n); });
}

void ParticleSet::append(const ParticleSet& other) {
  other.check_consistent();
  // Exactly the room needed: insert() would grow each field to twice its old length (the
  // solver appends the walls to the fluid once, and that slack stayed for the whole run).
  if (size() + other.size() > id.capacity()) {
    const std::size_t n = size() + other.size();
    for_each_field([n](const FieldInfo&, auto& v) { v.reserve(n); });
  }
  // Visit both sets' fields in lockstep: the registry order is the same for both.
  std::size_t k = 0;
  std::array<const void*, kFields.size()> src{};
  other.for_each_field([&](const FieldInfo&, const auto& v) { src[k++] = &v; });
  k = 0;
  for_each_field([&](const FieldInfo&, auto& v) {
    using V = std::decay_t<decltype(v)>;
    const auto& o = *static_cast<const V*>(src[k++]);
    v.insert(v.end(), o.begin(), o.end());
  });
  owned_ = size();
}

void ParticleSet::permute(std::span<const std::size_t> perm, std::span<double> scratch) {
  const std::size_t n = size(), m = perm.size();
  for (std::size_t p : perm)
    if (p >= n) throw Error("ParticleSet::permute: index out of range");
  // The solver permutes every step: gather each field through one reused buffer of one double
  // per particle. A Vec3 field goes a component at a time: all x are gathered before any x is
  // overwritten, and the other components are still in place (8 bytes a particle, not 24).
  double* buf = scratch.data();
  if (scratch.size() < m) {
    permute_buffer_.resize(m);
    buf = permute_buffer_.data();
  }
  for_each_field([&](const FieldInfo&, auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    if constexpr (std::is_same_v<T, Vec3>) {
      for (int k = 0; k < 3; ++k) {
        for (std::size_t i = 0; i < m; ++i) buf[i] = v[perm[i]][k];
        for (std::size_t i = 0; i < m; ++i) v[i][k] = buf[i];
      }
      v.resize(m);
    } else {
      static_assert(std::is_trivially_copyable_v<T> && sizeof(T) <= sizeof(double));
      auto* raw = reinterpret_cast<std::byte*>(buf);
      for (std::size_t i = 0; i < m; ++i) std::memcpy(raw + i * sizeof(T), &v[perm[i]], sizeof(T));
      v.resize(m);
      std::memcpy(static_cast<void*>(v.data()), raw, m * sizeof(T));
    }
  });
  owned_ = size();
}

void ParticleSet::check_consistent() const {
  const std::size_t n = id.size();
  for_each_field([n](const FieldInfo& info, const auto& v) {
    if (v.size() != n)
      throw Error("ParticleSet: field '" + std::string(info.name) + "' has " +
                  std::to_string(v.size()) + " entries, expected " + std::to_string(n));
  });
}

}  // namespace sphworks
