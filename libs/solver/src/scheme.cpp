// The scheme of a run, from solver.scheme.
#include "sphworks/solver/scheme.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/solver/isph.hpp"
#include "sphworks/solver/wcsph.hpp"

namespace sphworks::solver {

std::unique_ptr<Scheme> make_scheme(const Settings& settings, const SimState& initial,
                                    Distribution* dist) {
  if (settings.scheme == SchemeName::Isph) return std::make_unique<Isph>(settings, initial, dist);
  return std::make_unique<Wcsph>(settings, initial, dist);
}

}  // namespace sphworks::solver
