// The fluid count check of a run folder (fluid_balance.hpp).
#include "sphworks/post/fluid_balance.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/post/plot.hpp"

#include <algorithm>
#include <cmath>

namespace sphworks::post {

namespace fs = std::filesystem;

std::size_t fluid_without_buffers(const io::ParticleFile& f, const std::string& file,
                                  double buffers) {
  const auto& a = f.absent_fields;
  const bool no_flags = std::find(a.begin(), a.end(), "flags") != a.end();
  if (no_flags && buffers > 0)
    throw InputError(input_message(file, "dataset 'flags'", "absent, and the run has inflow buffers",
                                   "add \"flags\" to output.fields so that the buffers can be "
                                   "told from the fluid"));
  const ParticleSet& p = f.particles;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    n += p.kind[i] == Kind::Fluid && (p.flags[i] & flag::kBuffer) == 0;
  return n;
}

FluidBalance::FluidBalance(const fs::path& run_dir, const fs::path& first)
    : csv_(run_dir / "out" / "mass.csv") {
  if (!fs::exists(csv_)) return;
  const Series s = read_csv_series(csv_, 1);
  const int in = s.column("entered"), out = s.column("left"), buf = s.column("buffer");
  if (in < 0 || out < 0 || buf < 0)
    throw InputError(input_message(csv_.string(), "header", "lacks entered, left or buffer",
                                   "the file is not sph-solve's mass balance"));
  time_ = s.time;
  entered_ = s.values[in];
  left_ = s.values[out];
  buffer_ = s.values[buf];
  const auto f = io::read_particle_file(first);
  first_row_ = row_of(f.meta.time, first.string());
  initial_ = static_cast<std::int64_t>(fluid_without_buffers(f, first.string(), buffer_[first_row_]));
}

std::size_t FluidBalance::row_of(double time, const std::string& file) const {
  const double eps = 1e-9 * std::max(1.0, std::abs(time));
  for (std::size_t r = 0; r < time_.size(); ++r)
    if (std::abs(time_[r] - time) <= eps) return r;
  throw InputError(input_message(csv_.string(), "t = " + std::to_string(time) + " s",
                                 "no row for the snapshot " + file,
                                 "the run folder is incomplete: re-run or restart the solver"));
}

CountCheck FluidBalance::check(const io::ParticleFile& snapshot, const std::string& file) const {
  const std::size_t r = row_of(snapshot.meta.time, file);
  const auto counted = [](double v) { return static_cast<std::uint64_t>(std::llround(v)); };
  return check_fluid_count(static_cast<std::size_t>(initial_),
                           fluid_without_buffers(snapshot, file, buffer_[r]),
                           counted(entered_[r] - entered_[first_row_]),
                           counted(left_[r] - left_[first_row_]));
}

}  // namespace sphworks::post
