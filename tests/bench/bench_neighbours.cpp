// Benchmark: the neighbour search and the pair loop of sphworks::spatial on a block of pure
// fluid, the "plain symmetric cell-list loop of the paper's two terms" floor of the WCSPH issue.
//
// Block: 100 x 100 x 50 particles on a cubic lattice, dr = 1, each node jittered by up to
// 0.02 dr (no exact ties), in a closed (non-periodic) box. Kernels at the presets' supports:
// quartic h = 1.5 dr (support 3.75 dr, the `seed` preset), cubic h = 1.732 dr (3.46 dr, the
// `dualsphysics` preset), Wendland C2 h = 2 dr (4 dr). For each, on 1 and 2 OpenMP threads:
//   rebuild     wrap + CellGrid::build (counting sort, canonical (cell, id) order) and
//               ParticleSet::permute (all 12 fields), after moving every particle by up to
//               0.05 dr (so some change cell, as in a time step);
//   count       for_each_pair_parallel with a functor that only counts pairs per particle;
//   combined    one pass computing both of the paper's WCSPH terms per pair (continuity
//               dρ/dt and momentum with Tait pressure and the laminar viscosity, design §5),
//               preceded by the Tait equation of state per particle: one step of a one-pass
//               (Verlet-type) scheme;
//   two passes  the momentum pass, then the continuity pass (the symplectic order of §5 needs
//               the density rate from the updated velocity): one step of that scheme.
// particle-steps/s = N / (time of one step); with the rebuild added in the "+ rebuild" column.
// Run: ctest --test-dir build -L bench -R bench_neighbours -V   (Release build)
#include "sphworks/sph/kernels.hpp"
#include "sphworks/spatial/pair_loop.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

namespace {

using sphworks::Vec3;
namespace sp = sphworks::spatial;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr int kNx = 100, kNy = 100, kNz = 50;
constexpr double kDr = 1.0;
constexpr double kRho0 = 1000.0, kC0 = 60.0, kGamma = 7.0, kNu = 1e-6;
constexpr int kReps = 3;  // each figure is the best of kReps runs (the VM is shared)

struct Fields {
  std::vector<double> pressure, drho;
  std::vector<Vec3> acc;
};

// Best-of-kReps wall time of f().
template <class F>
double best_time(F&& f) {
  double best = 1e300;
  for (int r = 0; r < kReps; ++r) {
    const auto t0 = Clock::now();
    f();
    best = std::min(best, since(t0));
  }
  return best;
}

template <class K>
void run(const char* label, const K& kernel, sphworks::ParticleSet& ps, int threads) {
  const double support = kernel.support();
  sp::Box box;
  box.lo = Vec3(-0.5, -0.5, -0.5) * kDr;
  box.hi = Vec3(kNx + 0.5, kNy + 0.5, kNz + 0.5) * kDr;
  sp::CellGrid grid(box, support);
  const std::size_t N = ps.size();
  omp_set_num_threads(threads);

  // Rebuild, after a small random displacement of every particle (not timed).
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-0.05 * kDr, 0.05 * kDr);
  sp::sort_particles(grid, ps, true);
  double t_build = 0, t_permute = 0;
  for (int r = 0; r < kReps; ++r) {
    for (Vec3& x : ps.position) x += Vec3(u(rng), u(rng), u(rng));
    auto t0 = Clock::now();
    sp::wrap_periodic(grid, ps.position);
    grid.build(ps.position, ps.id);
    const double tb = since(t0);
    t0 = Clock::now();
    ps.permute(grid.order());
    const double tp = since(t0);
    if (r == 0 || tb + tp < t_build + t_permute) t_build = tb, t_permute = tp;
  }
  if (ps.size() != N) std::printf("  (warning: %zu particles left the box)\n", N - ps.size());

  // Pair count per particle.
  std::vector<std::uint32_t> count(N);
  const double t_count = best_time([&] {
    std::fill(count.begin(), count.end(), 0u);
    sp::for_each_pair_parallel(
        grid, ps.position, support,
        [&](std::size_t a, std::size_t b, const Vec3&, double) {
          ++count[a];
          ++count[b];
        },
        threads);
  });
  double pairs = 0;
  for (auto c : count) pairs += c;
  pairs *= 0.5;

  // The paper's two terms. Per particle: Tait pressure. Per pair (a, b), with
  // grad_a W_ab = w'(r) r_ab / r:
  //   continuity  drho_a += m_b u_ab . grad_a W_ab, drho_b += m_a u_ab . grad_a W_ab
  //   momentum    acc_a -= m_b (p_a/rho_a^2 + p_b/rho_b^2 + Pi_ab) grad_a W_ab, acc_b += m_a (...)
  //   Pi_ab = -(20 nu / (rho_a + rho_b)) (u_ab . r_ab) / (r^2 + eta^2)   (3-D factor, design §5)
  Fields f{std::vector<double>(N), std::vector<double>(N), std::vector<Vec3>(N)};
  const double B = kRho0 * kC0 * kC0 / kGamma;
  const double eta2 = 0.01 * kernel.h * kernel.h;
  const double visc = 20.0 * kNu;
  // Raw pointers: the functors stay small and the compiler sees plain arrays.
  const Vec3* v = ps.velocity.data();
  const double* rho = ps.density.data();
  const double* m = ps.mass.data();
  double* p_rho2 = f.pressure.data();  // p / rho^2, from the Tait pressure
  double* drho = f.drho.data();
  Vec3* acc = f.acc.data();
  auto eos = [&] {
    const auto n = static_cast<std::ptrdiff_t>(N);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      const double p = B * (std::pow(rho[i] / kRho0, kGamma) - 1.0);
      p_rho2[i] = p / (rho[i] * rho[i]);
      drho[i] = 0;
      acc[i] = Vec3::Zero();
    }
  };
  // grad_a W_ab / r_ab-vector: w'(r) / r (r > 0 for distinct particles).
  auto dw_over_r = [&](double r2) {
    const double dist = std::sqrt(r2);
    return kernel.dW(dist) / dist;
  };
  auto momentum = [&](std::size_t a, std::size_t b, const Vec3& r, double r2) {
    const Vec3 gradW = r * dw_over_r(r2);
    const Vec3 uab = v[a] - v[b];
    const double pi_ab = -(visc / (rho[a] + rho[b])) * uab.dot(r) / (r2 + eta2);
    const double s = p_rho2[a] + p_rho2[b] + pi_ab;
    acc[a] -= (m[b] * s) * gradW;
    acc[b] += (m[a] * s) * gradW;
  };
  auto continuity = [&](std::size_t a, std::size_t b, const Vec3& r, double r2) {
    const double ug = (v[a] - v[b]).dot(r) * dw_over_r(r2);
    drho[a] += m[b] * ug;
    drho[b] += m[a] * ug;
  };
  auto both = [&](std::size_t a, std::size_t b, const Vec3& r, double r2) {
    const double g = dw_over_r(r2);
    const Vec3 gradW = r * g;
    const Vec3 uab = v[a] - v[b];
    const double ur = uab.dot(r);
    const double pi_ab = -(visc / (rho[a] + rho[b])) * ur / (r2 + eta2);
    const double s = p_rho2[a] + p_rho2[b] + pi_ab;
    acc[a] -= (m[b] * s) * gradW;
    acc[b] += (m[a] * s) * gradW;
    drho[a] += m[b] * ur * g;
    drho[b] += m[a] * ur * g;
  };
  const double t_combined = best_time([&] {
    eos();
    sp::for_each_pair_parallel(grid, ps.position, support, both, threads);
  });
  // Momentum balance of the combined pass: sum of m a over all particles vs its scale.
  Vec3 total = Vec3::Zero();
  double scale = 0;
  for (std::size_t i = 0; i < N; ++i) {
    total += m[i] * f.acc[i];
    scale += m[i] * f.acc[i].norm();
  }
  const double t_two = best_time([&] {
    eos();
    sp::for_each_pair_parallel(grid, ps.position, support, momentum, threads);
    sp::for_each_pair_parallel(grid, ps.position, support, continuity, threads);
  });

  const double t_rebuild = t_build + t_permute;
  std::printf("%-26s %d thr | rebuild %6.1f ms (sort %5.1f, permute %5.1f) | %5.1f pairs/part "
              "| count %6.3f s %6.1f Mpair/s | combined %6.3f s %5.2f M p-steps/s (+rebuild %5.2f) "
              "| two passes %6.3f s %5.2f M p-steps/s (+rebuild %5.2f) | sum m a / sum |m a| %.1e\n",
              label, threads, 1e3 * t_rebuild, 1e3 * t_build, 1e3 * t_permute, pairs / N, t_count,
              1e-6 * pairs / t_count, t_combined, 1e-6 * N / t_combined,
              1e-6 * N / (t_combined + t_rebuild), t_two, 1e-6 * N / t_two,
              1e-6 * N / (t_two + t_rebuild), total.norm() / scale);
  std::fflush(stdout);
}

}  // namespace

int main() {
  // The fluid block: lattice nodes (i + 1/2) dr, jittered, with small random velocities and
  // densities (so that every term of the functors is non-trivial), ids in lattice order.
  sphworks::ParticleSet ps;
  ps.resize(static_cast<std::size_t>(kNx) * kNy * kNz);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::size_t i = 0;
  for (int iz = 0; iz < kNz; ++iz)
    for (int iy = 0; iy < kNy; ++iy)
      for (int ix = 0; ix < kNx; ++ix, ++i) {
        ps.id[i] = i;
        ps.position[i] = (Vec3(ix, iy, iz) + Vec3::Constant(0.5) + 0.02 * Vec3(u(rng), u(rng), u(rng))) * kDr;
        ps.velocity[i] = 0.1 * Vec3(u(rng), u(rng), u(rng));
        ps.density[i] = kRho0 * (1 + 1e-3 * u(rng));
        ps.mass[i] = kRho0 * kDr * kDr * kDr;
      }
  std::printf("bench_neighbours: %zu particles (%d x %d x %d, dr = %g), OpenMP max threads %d\n",
              ps.size(), kNx, kNy, kNz, kDr, omp_get_max_threads());
  // Each run starts from the same block (the rebuild moves particles).
  const sphworks::ParticleSet block = ps;
  for (int threads : {1, 2}) {
    ps = block;
    run("quartic h=1.5dr (3.75dr)", sphworks::sph::QuarticKernel(1.5 * kDr), ps, threads);
    ps = block;
    run("cubic h=1.732dr (3.46dr)", sphworks::sph::CubicKernel(1.732 * kDr), ps, threads);
    ps = block;
    run("wendland h=2dr (4dr)", sphworks::sph::WendlandKernel(2.0 * kDr), ps, threads);
  }
  return 0;
}
