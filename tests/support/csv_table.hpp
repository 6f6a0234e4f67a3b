#pragma once
// A CSV series of the solver (probes.csv, forces.csv, ppe.csv): a header row, then numbers.
// Rows whose field count differs from the header's are skipped (a row being written).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace sphworks::test {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  /// Index of a column by its name, -1 when there is none.
  int column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
};

inline CsvTable read_csv_table(const std::filesystem::path& p) {
  CsvTable s;
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) s.header.push_back(c);
  while (std::getline(f, line)) {
    std::vector<double> r;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) r.push_back(std::stod(c));
    if (r.size() == s.header.size()) s.rows.push_back(r);
  }
  return s;
}

}  // namespace sphworks::test
