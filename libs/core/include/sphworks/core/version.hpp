#pragma once
#include <string_view>

namespace sphworks {
/// Semantic version of the toolchain, e.g. "0.1.0".
std::string_view version();
/// Source revision the binaries were built from (git describe), or "unknown".
std::string_view revision();
}  // namespace sphworks
