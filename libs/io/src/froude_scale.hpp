#pragma once
// case.scale: the whole case at another Froude scale (docs/case-file.md, docs/spillway.md
// "Model and prototype"). With the length ratio lambda (model / the case as written), lengths
// scale by lambda, times and velocities by sqrt(lambda), areas by lambda^2 and discharges by
// lambda^(5/2); gravity, the fluid's density and viscosity stay (the same water, Froude
// similarity), and so do angles, counts, multiples of dr and wall-clock settings.
#include "sphworks/io/parameters.hpp"

#include <string>

namespace sphworks::io::detail {

/// The factor for `key` of unit `unit` at length ratio lambda (1 where the key does not scale).
/// A geometry's own-frame sizes (a box's corners, a spillway's dimensions) do not scale: its
/// transform does (geometry.NAME.scale and translate), and with it everything it places.
double froude_factor(const std::string& key, const std::string& unit, double lambda);

/// v scaled in place by the key's factor; in a text value (a point or a polyline "x,y,z; ...")
/// every number is scaled.
void froude_scale(const std::string& key, const ParamSpec& spec, double lambda, ParamValue& v);

}  // namespace sphworks::io::detail
