// Point lists and numeric tables of the case file and the command lines.
#include "sphworks/io/point_list.hpp"

#include "sphworks/core/error.hpp"

#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

namespace sphworks::io {

std::vector<Vec3> parse_points(const std::string& text, const std::string& where,
                               std::size_t min_points) {
  std::vector<Vec3> pts;
  std::stringstream all(text);
  std::string item;
  const std::string form = "\"x,y,z; x,y,z; ...\" in metres";
  while (std::getline(all, item, ';')) {
    if (item.find_first_not_of(" \t") == std::string::npos) continue;  // a trailing ';'
    std::stringstream one(item);
    std::string c;
    std::vector<double> v;
    while (std::getline(one, c, ',')) {
      std::size_t used = 0;
      double x = 0;
      try {
        x = std::stod(c, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || c.find_first_not_of(" \t", used) != std::string::npos || !std::isfinite(x))
        throw InputError(where + ": '" + c + "' in point " + std::to_string(pts.size() + 1) +
                         " is no number; give " + form);
      v.push_back(x);
    }
    if (v.size() != 3)
      throw InputError(where + ": point " + std::to_string(pts.size() + 1) + " has " +
                       std::to_string(v.size()) + " coordinates; give " + form);
    pts.emplace_back(v[0], v[1], v[2]);
  }
  if (pts.size() < min_points)
    throw InputError(where + ": " + std::to_string(pts.size()) + " points; give at least " +
                     std::to_string(min_points) + " as " + form);
  return pts;
}

std::vector<std::vector<double>> read_number_table(const std::filesystem::path& file,
                                                   std::size_t columns) {
  std::ifstream in(file);
  if (!in)
    throw InputError(input_message(file.string(), "", "cannot be opened",
                                   "check the path (relative paths start at the case file)"));
  std::vector<std::vector<double>> rows;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    for (char& c : line)
      if (c == ',' || c == ';' || c == '\t' || c == '\r') c = ' ';
    const auto first = line.find_first_not_of(' ');
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    std::vector<double> row;
    std::string word;
    bool header = false;
    while (s >> word) {
      std::size_t used = 0;
      double x = 0;
      try {
        x = std::stod(word, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != word.size() || !std::isfinite(x)) {
        header = true;
        break;
      }
      row.push_back(x);
    }
    if (header) {
      if (!rows.empty())
        throw InputError(input_message(file.string(), "line " + std::to_string(number),
                                       "'" + word + "' is no number",
                                       "give " + std::to_string(columns) +
                                           " numbers per line after the header"));
      continue;
    }
    if (row.size() != columns)
      throw InputError(input_message(file.string(), "line " + std::to_string(number),
                                     "has " + std::to_string(row.size()) + " numbers",
                                     "give " + std::to_string(columns) + " per line"));
    rows.push_back(std::move(row));
  }
  if (rows.empty())
    throw InputError(input_message(file.string(), "", "holds no row of numbers",
                                   "give " + std::to_string(columns) + " numbers per line"));
  return rows;
}

}  // namespace sphworks::io
