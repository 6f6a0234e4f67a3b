// Poisson-disk sampling of curved surface regions (spheres, DEMs): seeded oversampling of the
// triangles by area, a seeded shuffle, then greedy elimination (a candidate is kept when no
// kept point lies within r). Deterministic: a fixed generator (splitmix64) and integer-to-
// double conversion of its own, no std::distribution (whose output is library-defined).
#include "wall_internal.hpp"

#include <cmath>
#include <utility>

namespace sphworks::geometry::wall {

namespace {

struct SplitMix64 {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

}  // namespace

std::vector<Sample> sample_curved(const WeldedMesh& m, const std::vector<std::uint32_t>& region,
                                  double r, std::uint64_t seed, const std::vector<Vec3>& existing) {
  SplitMix64 rng{seed};
  // ~15 candidates per final point (a maximal Poisson-disk set has ~0.7/r^2 points per area).
  struct Cand {
    Vec3 p;
    std::uint32_t tri;
  };
  std::vector<Cand> cand;
  double total_area = 0;
  for (auto t : region) {
    total_area += m.areas[t];
    const auto n = static_cast<std::size_t>(std::ceil(20.0 * m.areas[t] / (r * r)));
    const Vec3 &a = m.vertices[m.triangles[t][0]], &b = m.vertices[m.triangles[t][1]],
               &c = m.vertices[m.triangles[t][2]];
    for (std::size_t k = 0; k < n; ++k) {
      const double s = std::sqrt(rng.uniform()), w = rng.uniform();
      cand.push_back({(1 - s) * a + s * (1 - w) * b + s * w * c, t});
    }
  }
  for (std::size_t i = cand.size(); i > 1; --i) std::swap(cand[i - 1], cand[rng.next() % i]);
  PointGrid grid(r, {}, Vec3::Zero(), Vec3::Zero());
  for (std::size_t i = 0; i < existing.size(); ++i) grid.insert(existing[i], i);
  std::vector<Sample> out;
  for (const auto& c : cand) {
    if (grid.any_within(c.p, r)) continue;
    grid.insert(c.p, existing.size() + out.size());
    Sample s;
    s.position = c.p;
    s.normal = m.normals[c.tri];
    out.push_back(s);
  }
  for (auto& s : out) s.area = total_area / static_cast<double>(out.size());
  return out;
}

}  // namespace sphworks::geometry::wall
