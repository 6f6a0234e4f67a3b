#pragma once
// Particle storage: a structure of arrays with one vector per field, owned particles first and
// ghosts after (`owned` of them are owned). Every field is declared once in the field registry
// below; sorting, appending, file I/O and (later) halo exchange iterate that registry, so a new
// field is added in one place only.
#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace sphworks {

using Vec3 = Eigen::Vector3d;

/// What a particle is. Stored as uint8 in files; values are part of the file format.
enum class Kind : std::uint8_t { Fluid = 0, Wall = 1, Fictitious = 2 };
std::string_view kind_name(Kind k);

/// Bit flags of a particle (uint8 in files).
namespace flag {
inline constexpr std::uint8_t kFill = 1u << 0;      ///< fictitious particle filling an edge wedge
inline constexpr std::uint8_t kBuffer = 1u << 1;    ///< inflow buffer particle
/// Wall particle of the lattice layout (sph-wall `wall_layout = "lattice"`): it sits on the
/// fluid lattice behind the surface, which lies half a spacing in front of it along its normal.
inline constexpr std::uint8_t kBehindSurface = 1u << 2;
}  // namespace flag

/// Scalar type of a field as it is stored in memory and in files.
enum class FieldType { Float64, Int64, UInt64, Int32, UInt8 };

/// Declaration of one field: the name is the HDF5 dataset name and the VTK array name.
struct FieldInfo {
  std::string_view name;
  FieldType type;
  int components;             ///< 1 or 3
  std::string_view unit;      ///< SI unit, "" when dimensionless or an index
  std::string_view meaning;   ///< one line for docs and file attributes
};

class ParticleSet {
 public:
  // Field storage. Vectors of Vec3 are contiguous triples of doubles (Eigen's Vector3d has no
  // padding), so they can be handed to HDF5 and VTK as N×3 arrays.
  std::vector<std::uint64_t> id;       ///< unique, never reused
  std::vector<Kind> kind;
  std::vector<std::uint8_t> flags;
  std::vector<std::int32_t> body;      ///< index of the solid a wall particle belongs to; -1 fluid
  std::vector<std::int64_t> parent;    ///< fictitious -> id of its wall particle; -1 otherwise
  std::vector<Vec3> position;          ///< m, relative to the set's local origin
  std::vector<Vec3> velocity;          ///< m/s
  std::vector<Vec3> normal;            ///< unit, into the fluid (walls); zero for fluid
  std::vector<double> density;         ///< kg/m^3
  std::vector<double> pressure;        ///< Pa
  std::vector<double> mass;            ///< kg
  std::vector<double> volume;          ///< m^3 (sampling volume)

  std::size_t size() const { return id.size(); }
  bool empty() const { return id.empty(); }
  /// Number of owned particles; those at indices >= owned are ghosts.
  std::size_t owned() const { return owned_; }
  void set_owned(std::size_t n);

  /// Resizes every field; new particles get neutral values (kind Fluid, parent -1, body -1).
  void resize(std::size_t n);
  void reserve(std::size_t n);
  void clear() { resize(0); }
  /// Appends every particle of `other` (all fields). Ghost bookkeeping: the result is all owned.
  void append(const ParticleSet& other);
  /// Reorders all fields: new index i holds old particle perm[i]. perm may be shorter (a subset).
  /// Allocates nothing once the set's size is stable (a reused gather buffer of one double per
  /// particle), nothing at all when `scratch` holds at least perm.size() doubles (a caller's
  /// spare array: the solver lends one, 8 bytes a particle).
  void permute(std::span<const std::size_t> perm, std::span<double> scratch = {});
  /// Throws Error if some field's length differs from id's (a programming error guard).
  void check_consistent() const;

  /// The field registry, in file order.
  static std::span<const FieldInfo> fields();

  /// Calls f(info, vector&) for every field, in registry order.
  template <class F>
  void for_each_field(F&& f) {
    visit_fields(*this, f);
  }
  template <class F>
  void for_each_field(F&& f) const {
    visit_fields(*this, f);
  }

 private:
  template <class Self, class F>
  static void visit_fields(Self& s, F& f) {
    const auto fi = fields();
    f(fi[0], s.id);
    f(fi[1], s.kind);
    f(fi[2], s.flags);
    f(fi[3], s.body);
    f(fi[4], s.parent);
    f(fi[5], s.position);
    f(fi[6], s.velocity);
    f(fi[7], s.normal);
    f(fi[8], s.density);
    f(fi[9], s.pressure);
    f(fi[10], s.mass);
    f(fi[11], s.volume);
  }
  std::size_t owned_ = 0;
  std::vector<double> permute_buffer_;  // scratch of permute(), not a field
};

}  // namespace sphworks
