#include "sphworks/pipeline/summary.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/io/atomic_file.hpp"

#include <fstream>

namespace sphworks::pipeline {

void write_sweep_summary(const std::filesystem::path& file, const std::vector<SweepPoint>& points,
                         const std::vector<Result>& results) {
  io::AtomicFile out_file(file);
  {
    std::ofstream out(out_file.temp_path());
    out << "run";
    if (!points.empty())
      for (const auto& [key, value] : points.front().values) out << "," << key;
    out << ",exit code";
    for (const auto& s : stage_names()) out << "," << s << ",seconds " << s;
    out << "\n";
    for (std::size_t i = 0; i < points.size() && i < results.size(); ++i) {
      out << points[i].label;
      for (const auto& [key, value] : points[i].values)
        out << ",\"" << value << "\"";  // vector values hold commas
      out << "," << results[i].exit_code;
      for (const auto& s : stage_names()) {
        std::string action = "not run";
        double seconds = 0;
        for (const auto& st : results[i].stages)
          if (st.name == s) {
            action = st.exit_code ? "failed" : st.action;
            seconds = st.seconds;
          }
        out << "," << action << "," << seconds;
      }
      out << "\n";
    }
    if (!out) throw InputError(file.string() + ": cannot write the sweep summary");
  }
  out_file.commit();
}

}  // namespace sphworks::pipeline
