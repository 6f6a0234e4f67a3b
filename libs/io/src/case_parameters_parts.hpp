#pragma once
// Parts of the parameter table kept in their own file (case_parameters_parts.cpp) so that
// case_parameters.cpp stays readable; build() there calls them in the table's order.
#include "sphworks/io/parameters.hpp"

namespace sphworks::io::detail {

/// The `spillway` shape's keys, geometry.*.reservoir_length ... base (docs/spillway.md).
void spillway_keys(ParameterTable& t);
/// The [post.summary] keys of sph-post summary (docs/post.md "summary").
void post_summary_section(ParameterTable& t);

}  // namespace sphworks::io::detail
