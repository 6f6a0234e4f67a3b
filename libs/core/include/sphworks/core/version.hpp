#pragma once
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sphworks {
/// Semantic version of the toolchain, e.g. "0.1.0".
std::string_view version();
/// Source revision the binaries were built from (git describe), or "unknown".
std::string_view revision();
/// The compiler and the versions of the libraries found when the build was configured (for
/// run manifests).
std::vector<std::pair<std::string, std::string>> dependency_versions();
}  // namespace sphworks
