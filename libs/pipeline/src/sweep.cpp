#include "sphworks/pipeline/sweep.hpp"

#include "sphworks/core/error.hpp"

#include <cctype>
#include <set>

namespace sphworks::pipeline {
namespace {

std::vector<std::string> split_values(const std::string& spec, const std::string& list) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  for (char c : list) {
    if (c == '[') ++depth;
    if (c == ']') --depth;
    if (c == ',' && depth == 0) {
      out.push_back(cur);
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(cur);
  for (const auto& v : out)
    if (v.empty())
      throw InputError("--sweep " + spec + ": an empty value; give KEY=V1,V2,... without "
                       "doubled or trailing commas");
  return out;
}

// A folder name: the key's last segment and the value, characters a shell or ParaView would
// stumble over replaced.
std::string label_of(const std::string& key, const std::string& value) {
  const auto dot = key.rfind('.');
  std::string s = (dot == std::string::npos ? key : key.substr(dot + 1)) + "=" + value;
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' ||
          c == '='))
      c = '_';
  return s;
}

}  // namespace

std::vector<SweepPoint> expand_sweeps(const std::vector<std::string>& specs) {
  std::vector<SweepPoint> points(1);
  std::set<std::string> keys;
  for (const auto& spec : specs) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--sweep " + spec + ": give KEY=V1,V2,..., e.g. "
                       "--sweep geometry.spillway.lip_angle=20,30,40");
    const std::string key = spec.substr(0, eq);
    if (!keys.insert(key).second)
      throw InputError("--sweep " + spec + ": " + key + " is swept twice; give all its values "
                       "in one --sweep");
    const auto values = split_values(spec, spec.substr(eq + 1));
    std::vector<SweepPoint> next;
    for (const auto& p : points)
      for (const auto& v : values) {
        SweepPoint q = p;
        q.label += (q.label.empty() ? "" : "+") + label_of(key, v);
        q.values.emplace_back(key, v);
        q.sets.push_back(key + "=" + v);
        next.push_back(q);
      }
    points = std::move(next);
  }
  return specs.empty() ? std::vector<SweepPoint>{} : points;
}

}  // namespace sphworks::pipeline
