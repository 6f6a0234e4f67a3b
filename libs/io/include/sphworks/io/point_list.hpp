#pragma once
// Small text inputs of the case file and the command lines: point lists ("x,y,z; x,y,z; ...",
// a section polygon, an inlet, a jet lip) and numeric tables (an inflow's time series).
#include "sphworks/core/particle_set.hpp"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace sphworks::io {

/// Parses "x,y,z; x,y,z; ..." (spaces allowed; at least `min_points` points). `where` names
/// the source for messages ("--polygon", "case.toml:12 post.section.weir.polygon"). InputError.
std::vector<Vec3> parse_points(const std::string& text, const std::string& where,
                               std::size_t min_points = 3);

/// A table of numbers: one row per line, columns separated by spaces, tabs, commas or
/// semicolons; lines that are empty, start with '#', or hold a word (a header) are skipped.
/// Every kept row has `columns` numbers, else InputError naming the file and the line.
std::vector<std::vector<double>> read_number_table(const std::filesystem::path& file,
                                                   std::size_t columns);

}  // namespace sphworks::io
