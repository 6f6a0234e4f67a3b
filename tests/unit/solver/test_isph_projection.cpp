// The ISPH pressure Poisson equation and projection on lattices (issue acceptance, docs/isph.md):
//  - the relative residual of the solver's pressure, recomputed from the assembled matrix by
//    sph::relative_residual (not by hypre), is within the tolerance;
//  - a manufactured u* = sin(2 pi x / L) e_x on a periodic lattice (N^3 particles): the
//    projection leaves ||div u_{n+1}|| / ||div u*|| <= 0.05 at N = 32 with the recommended
//    corrector (corrected difference), falling under refinement; the seed's symmetric value is
//    printed;
//  - the hydrostatic consistency makes still water exact on a block without walls.
#include "sphworks/solver/mpi_session.hpp"
#include "sphworks/solver/ppe_solver.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/sph/free_surface.hpp"
#include "sphworks/sph/isph_terms.hpp"
#include "sphworks/sph/kernel_correction.hpp"
#include "sphworks/sph/kernels.hpp"
#include "sphworks/sph/ppe.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <vector>

using namespace sphworks;

namespace {

class MpiEnvironment : public ::testing::Environment {
 public:
  void SetUp() override { session_ = std::make_unique<solver::MpiSession>(); }
  void TearDown() override { session_.reset(); }

 private:
  std::unique_ptr<solver::MpiSession> session_;
};
const auto* const mpi_env = ::testing::AddGlobalTestEnvironment(new MpiEnvironment);

constexpr double kRho0 = 1000;

// Particles on the lattice (i + 1/2) dr of an n0 x n1 x n2 block, at rest, volume dr^3.
ParticleSet block(int n0, int n1, int n2, double dr) {
  ParticleSet ps;
  ps.resize(static_cast<std::size_t>(n0) * n1 * n2);
  std::size_t k = 0;
  for (int z = 0; z < n2; ++z)
    for (int y = 0; y < n1; ++y)
      for (int x = 0; x < n0; ++x, ++k) {
        ps.id[k] = k;
        ps.kind[k] = Kind::Fluid;
        ps.position[k] = Vec3(x + 0.5, y + 0.5, z + 0.5) * dr;
        ps.volume[k] = dr * dr * dr;
        ps.mass[k] = kRho0 * ps.volume[k];
        ps.density[k] = kRho0;
      }
  return ps;
}

// The system solved to a relative residual of 1e-12 on this rank and scattered to every
// particle (sph::scatter_pressure); converged: whether BiCGSTAB got there.
struct SolvedPressure {
  bool converged = false;
  std::vector<double> p;
};
SolvedPressure solve_to_1e12(const sph::PpeSystem& sys, const sph::PpeParams& pp, std::size_t n) {
  solver::PpeSolverSettings ss;
  ss.tolerance = 1e-12;
  solver::PpeSolver solver(ss, MPI_COMM_SELF);
  std::vector<double> x(sys.b.size(), 0.0);
  SolvedPressure out;
  out.converged = solver.solve(sys.A, sys.b, x).converged;
  out.p.resize(n);
  sph::scatter_pressure(sys, pp, x, out.p);
  return out;
}

struct Lattice {
  std::unique_ptr<spatial::CellGrid> grid;
  ParticleSet ps;
};

Lattice sorted(ParticleSet ps, const Vec3& lo, const Vec3& hi, bool periodic, double support) {
  spatial::Box box;
  box.lo = lo;
  box.hi = hi;
  for (int k = 0; k < 3; ++k) box.periodic[k] = periodic;
  Lattice l{std::make_unique<spatial::CellGrid>(box, support, 2), std::move(ps)};
  spatial::sort_particles(*l.grid, l.ps, true);
  return l;
}

// ||div u_{n+1}|| / ||div u*|| of one projection of u* = sin(2 pi x/L) e_x on the periodic
// N^3 lattice, one particle pinned at p = 0 (the periodic problem's constant); the recommended
// preset's kernel (Wendland, alpha 2) or the seed's (cubic, alpha 1).
template <class Kernel = sph::WendlandKernel>
double projection_ratio(int N, sph::GradientForm form, double alpha = 2.0) {
  const double dr = 1.0 / N, dt = 1e-3, L = 1.0;
  const Kernel kernel(alpha * dr);
  Lattice lat = sorted(block(N, N, N, dr), Vec3::Zero(), Vec3::Constant(L), true, kernel.support());
  ParticleSet& ps = lat.ps;
  const std::size_t n = ps.size();
  std::vector<Vec3> u_star(n);
  for (std::size_t i = 0; i < n; ++i)
    u_star[i] = Vec3(std::sin(2 * std::numbers::pi * ps.position[i].x() / L), 0, 0);
  std::vector<std::uint8_t> pinned(n, 0);
  pinned[0] = 1;
  std::vector<std::int64_t> parent(n, -1);
  sph::PpeParams pp{kRho0, dt, Vec3::Zero(), false};
  sph::PpeSystem sys;
  sph::assemble_ppe(kernel, *lat.grid, ps, pp, u_star, pinned, parent, sys);
  std::vector<double> x(sys.b.size(), 0.0);
  solver::PpeSolverSettings ss;
  ss.tolerance = 1e-10;
  solver::PpeSolver solver(ss, MPI_COMM_SELF);
  const auto rep = solver.solve(sys.A, sys.b, x);
  EXPECT_TRUE(rep.converged) << "N = " << N;
  std::vector<double> p(n);
  sph::scatter_pressure(sys, pp, x, p);
  std::vector<Eigen::Matrix3d> Lc(n, Eigen::Matrix3d::Identity());
  if (form == sph::GradientForm::Corrected) sph::kernel_correction(kernel, *lat.grid, ps, Lc);
  std::vector<Vec3> grad(n), force(n), u_new(n);
  sph::pressure_gradient(kernel, *lat.grid, ps, kRho0, p, form, Lc, grad, force);
  for (std::size_t i = 0; i < n; ++i) u_new[i] = u_star[i] - (dt / kRho0) * grad[i];
  std::vector<double> d0(n), d1(n);
  sph::velocity_divergence(kernel, *lat.grid, ps, kRho0, u_star, d0);
  sph::velocity_divergence(kernel, *lat.grid, ps, kRho0, u_new, d1);
  double s0 = 0, s1 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    s0 += d0[i] * d0[i];
    s1 += d1[i] * d1[i];
  }
  return std::sqrt(s1 / s0);
}

}  // namespace

TEST(IsphProjection, ResidualRecomputedFromTheMatrixIsWithinTolerance) {
  // A 10 x 10 x 8 block with its outer layer on the free surface and a swirling u*.
  const double dr = 0.02;
  const sph::CubicKernel kernel(1.3 * dr);
  Lattice lat = sorted(block(10, 10, 8, dr), Vec3::Constant(-0.1), Vec3(0.3, 0.3, 0.26), false,
                       kernel.support());
  ParticleSet& ps = lat.ps;
  const std::size_t n = ps.size();
  std::vector<double> div(n);
  std::vector<std::uint8_t> surface(n);
  sph::FreeSurfaceParams fp;
  fp.dr = dr;
  const std::size_t nsurf = sph::free_surface_flags(kernel, *lat.grid, ps, fp, div, surface);
  EXPECT_EQ(nsurf, std::size_t(10 * 10 * 8 - 8 * 8 * 6));
  std::vector<Vec3> u_star(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = ps.position[i];
    u_star[i] = Vec3(std::sin(9 * x.y()), std::cos(7 * x.z()), std::sin(11 * x.x()));
  }
  std::vector<std::int64_t> parent(n, -1);
  sph::PpeSystem sys;
  sph::assemble_ppe(kernel, *lat.grid, ps, sph::PpeParams{kRho0, 1e-3, Vec3(0, 0, -9.81), false},
                    u_star, surface, parent, sys);
  ASSERT_EQ(sys.b.size(), n);
  EXPECT_EQ(sys.dirichlet, nsurf);
  for (const double tol : {1e-8, 1e-12}) {
    solver::PpeSolverSettings ss;
    ss.tolerance = tol;
    solver::PpeSolver solver(ss, MPI_COMM_SELF);
    std::vector<double> x(n, 0.0);
    const auto rep = solver.solve(sys.A, sys.b, x);
    ASSERT_TRUE(rep.converged);
    const double res = sph::relative_residual(sys.A, sys.b, x);
    std::cout << "tolerance " << tol << ": " << rep.iterations << " iterations, hypre's residual "
              << rep.relative_residual << ", recomputed " << res << "\n";
    EXPECT_LE(res, tol);
    // Dirichlet rows hold p = 0 exactly.
    for (std::size_t r = 0; r < n; ++r)
      if (sys.role[sys.particle_of[r]] == sph::PpeRole::Dirichlet) {
        EXPECT_EQ(x[r], 0.0);
      }
  }
}

TEST(IsphProjection, ManufacturedLowestModeIsProjectedOut) {
  const double r16 = projection_ratio(16, sph::GradientForm::Corrected);
  const double r24 = projection_ratio(24, sph::GradientForm::Corrected);
  const double r32 = projection_ratio(32, sph::GradientForm::Corrected);
  const double s32 = projection_ratio<sph::CubicKernel>(32, sph::GradientForm::Symmetric, 1.0);
  std::cout << "||div u_n+1|| / ||div u*||, corrected difference (Wendland, alpha 2): N = 16 "
            << r16 << ", 24 " << r24 << ", 32 " << r32
            << "; seed (symmetric, cubic alpha 1) at N = 32: " << s32 << "\n";
  EXPECT_LE(r32, 0.05);
  EXPECT_LT(r24, r16);
  EXPECT_LT(r32, r24);
}

TEST(IsphProjection, HydrostaticConsistencyMakesStillWaterExact) {
  // A column of still water without walls: its sides and bottom are Dirichlet with their
  // hydrostatic value, its top on the surface (p = rho g dr/2 there); u* = dt g everywhere, so
  // the source is zero and the pressure is the moment correction's alone.
  const double dr = 0.02, g = 9.81, dt = 1e-3;
  const sph::WendlandKernel kernel(2.0 * dr);
  Lattice lat = sorted(block(12, 12, 12, dr), Vec3::Constant(-0.2), Vec3::Constant(0.44), false,
                       kernel.support());
  ParticleSet& ps = lat.ps;
  const std::size_t n = ps.size();
  const double H = 12 * dr;
  const double margin = kernel.support();
  std::vector<std::uint8_t> known(n, 0);
  std::vector<double> value(n, 0.0);
  std::vector<Vec3> u_star(n, Vec3(0, 0, -g * dt));
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = ps.position[i];
    const bool edge = x.x() < margin || x.x() > H - margin || x.y() < margin ||
                      x.y() > H - margin || x.z() < margin || x.z() > H - dr;
    if (!edge) continue;
    known[i] = 1;
    value[i] = kRho0 * g * (H - x.z());
  }
  std::vector<std::int64_t> parent(n, -1);
  sph::PpeSystem sys;
  sph::PpeParams pp{kRho0, dt, Vec3(0, 0, -g), false};
  for (const bool consistent : {false, true}) {
    sph::PpeConsistency lin;
    if (consistent) {
      lin.gradient = Vec3(0, 0, -kRho0 * g);
      lin.dirichlet = value;
    }
    sph::assemble_ppe(kernel, *lat.grid, ps, pp, u_star, known, parent, sys, 0, lin);
    const auto [converged, p] = solve_to_1e12(sys, pp, n);
    ASSERT_TRUE(converged);
    double worst = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (!known[i]) worst = std::max(worst, std::abs(p[i] - kRho0 * g * (H - ps.position[i].z())));
    std::cout << (consistent ? "with" : "without")
              << " the hydrostatic consistency: max |p - rho g (H - z)| inside = "
              << worst / (kRho0 * g * H) << " rho g H\n";
    if (consistent)
      EXPECT_LE(worst, 1e-9 * kRho0 * g * H);
    else
      EXPECT_GT(worst, 0.1 * kRho0 * g * H);  // zero source and no moment term: p is not hydrostatic
  }
}

TEST(IsphProjection, WallRowsExtrapolateTheClampedFluid) {
  // A fluid block on a wall layer (extrapolated wall rows). The fluid's values are set with
  // tension in places and clamped at 0; extrapolate_wall_rows must then give every wet wall
  // particle Sum_f W (p_f + rho0 g.(r_w - r_f)) / Sum_f W of the clamped fluid, recomputed
  // here pair by pair (the walls start from unrelated values).
  const double dr = 0.02, g = 9.81;
  const sph::WendlandKernel kernel(2.0 * dr);
  ParticleSet ps = block(8, 8, 8, dr);
  const std::size_t nf = ps.size();
  ps.resize(nf + 64);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const std::size_t k = nf + static_cast<std::size_t>(8 * y + x);
      ps.id[k] = k;
      ps.kind[k] = Kind::Wall;
      ps.position[k] = Vec3((x + 0.5) * dr, (y + 0.5) * dr, 0.0);
      ps.normal[k] = Vec3(0, 0, 1);
      ps.volume[k] = dr * dr * dr;
      ps.mass[k] = kRho0 * ps.volume[k];
      ps.density[k] = kRho0;
    }
  Lattice lat = sorted(std::move(ps), Vec3::Constant(-0.1), Vec3::Constant(0.3), false,
                       kernel.support());
  const ParticleSet& s = lat.ps;
  const std::size_t n = s.size();
  std::vector<std::uint8_t> surface(n, 0);
  std::vector<Vec3> u_star(n, Vec3(0, 0, -g * 1e-3));
  std::vector<std::int64_t> parent(n, -1);
  sph::PpeSystem sys;
  const sph::PpeParams pp{kRho0, 1e-3, Vec3(0, 0, -g), true};
  sph::assemble_ppe(kernel, *lat.grid, s, pp, u_star, surface, parent, sys);
  std::vector<double> x(sys.b.size());
  std::size_t negative = 0;
  for (std::size_t r = 0; r < x.size(); ++r) {
    const Vec3& p = s.position[sys.particle_of[r]];
    x[r] = s.kind[sys.particle_of[r]] == Kind::Wall
               ? -5e4
               : 3000 * std::sin(40 * p.x()) * std::cos(30 * p.y()) + 200 * (1 - p.z() / 0.16);
    if (s.kind[sys.particle_of[r]] == Kind::Fluid && x[r] < 0) ++negative;
    if (s.kind[sys.particle_of[r]] == Kind::Fluid) x[r] = std::max(x[r], 0.0);
  }
  ASSERT_GT(negative, 50u);
  sph::extrapolate_wall_rows(s, sys, std::span<double>(x),
                             [&](std::int64_t c) { return x[static_cast<std::size_t>(c)]; });
  std::size_t walls = 0;
  double worst = 0;
  for (std::size_t r = 0; r < x.size(); ++r) {
    const std::size_t w = sys.particle_of[r];
    if (s.kind[w] != Kind::Wall) continue;
    ASSERT_EQ(sys.role[w], sph::PpeRole::Unknown);  // every wall particle has fluid above it
    double sw = 0, sp = 0;
    for (std::size_t q = 0; q < x.size(); ++q) {
      const std::size_t f = sys.particle_of[q];
      if (s.kind[f] != Kind::Fluid) continue;
      const double d = (s.position[w] - s.position[f]).norm();
      if (d >= kernel.support()) continue;
      const double wk = kernel.W(d);
      sw += wk;
      sp += wk * (x[q] + kRho0 * pp.gravity.dot(s.position[w] - s.position[f]));
    }
    ++walls;
    worst = std::max(worst, std::abs(x[r] - sp / sw));
  }
  EXPECT_EQ(walls, 64u);
  EXPECT_LE(worst, 1e-9);
}

TEST(IsphProjection, AirClosedSurfaceRowsKeepStillWaterExact) {
  // The block of the test above, its top layer now unknowns closed by air (sph/ppe.hpp) instead
  // of Dirichlet rows; sides and bottom Dirichlet at their hydrostatic value. The completed
  // stencil is Brookshaw's on a full lattice: the hydrostatic pressure is its solution.
  const double dr = 0.02, g = 9.81, dt = 1e-3;
  const sph::WendlandKernel kernel(2.0 * dr);
  Lattice lat = sorted(block(12, 12, 12, dr), Vec3::Constant(-0.2), Vec3::Constant(0.44), false,
                       kernel.support());
  ParticleSet& ps = lat.ps;
  const std::size_t n = ps.size();
  const double H = 12 * dr, margin = kernel.support();
  std::vector<std::uint8_t> known(n, 0), air(n, 0);
  std::vector<double> value(n, 0.0);
  std::vector<Vec3> u_star(n, Vec3(0, 0, -g * dt));
  std::size_t closed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = ps.position[i];
    const bool side = x.x() < margin || x.x() > H - margin || x.y() < margin ||
                      x.y() > H - margin || x.z() < margin;
    value[i] = kRho0 * g * (H - x.z());
    if (side) known[i] = 1;
    else if (x.z() > H - dr) air[i] = 1, ++closed;
  }
  ASSERT_EQ(closed, 16u);  // the 4 x 4 top particles away from the sides
  std::vector<std::int64_t> parent(n, -1);
  sph::PpeSystem sys;
  sph::PpeParams pp{kRho0, dt, Vec3(0, 0, -g), false};
  sph::PpeConsistency lin;
  lin.gradient = Vec3(0, 0, -kRho0 * g);
  lin.dirichlet = value;
  lin.air = air;
  lin.air_c0 = sph::lattice_diagonal(kernel, dr);
  lin.air_dr = dr;
  sph::assemble_ppe(kernel, *lat.grid, ps, pp, u_star, known, parent, sys, 0, lin);
  EXPECT_EQ(sys.dirichlet, n - sys.unknowns);
  const auto [converged, p] = solve_to_1e12(sys, pp, n);
  ASSERT_TRUE(converged);
  double worst = 0, top = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (known[i]) continue;
    const double e = std::abs(p[i] - value[i]);
    worst = std::max(worst, e);
    if (air[i]) top = std::max(top, e);
  }
  std::cout << "air-closed top layer: max |p - rho g (H - z)| = " << worst / (kRho0 * g * H)
            << " rho g H (top layer " << top / (kRho0 * g * H) << ")\n";
  EXPECT_LE(worst, 1e-9 * kRho0 * g * H);
}

TEST(IsphProjection, AirClosedSheetCarriesPressureWhereDirichletCannot) {
  // One layer of particles, every one a surface particle, converging in x (u* = -k x e_x, no
  // gravity). As Dirichlet rows they are all at p = 0 whatever the flow; closed by air they
  // take the pressure that resists the convergence: positive, largest in the middle.
  const double dr = 0.02, dt = 1e-3, k = 5.0;
  const sph::WendlandKernel kernel(2.0 * dr);
  Lattice lat = sorted(block(16, 16, 1, dr), Vec3::Constant(-0.2), Vec3::Constant(0.52), false,
                       kernel.support());
  ParticleSet& ps = lat.ps;
  const std::size_t n = ps.size();
  const double mid = 8 * dr;
  std::vector<Vec3> u_star(n);
  for (std::size_t i = 0; i < n; ++i) u_star[i] = Vec3(-k * (ps.position[i].x() - mid), 0, 0);
  std::vector<std::uint8_t> surface(n, 1), none(n, 0);
  std::vector<std::int64_t> parent(n, -1);
  sph::PpeParams pp{kRho0, dt, Vec3::Zero(), false};
  for (const bool with_air : {false, true}) {
    sph::PpeSystem sys;
    sph::PpeConsistency lin;
    if (with_air) {
      lin.air = surface;
      lin.air_c0 = sph::lattice_diagonal(kernel, dr);
      lin.air_dr = dr;
    }
    sph::assemble_ppe(kernel, *lat.grid, ps, pp, u_star, with_air ? none : surface, parent, sys,
                      0, lin);
    const auto [converged, p] = solve_to_1e12(sys, pp, n);
    ASSERT_TRUE(converged);
    double centre = 0, edge = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& r = ps.position[i];
      if (std::abs(r.y() - mid) > dr) continue;
      if (std::abs(r.x() - mid) < dr) centre = std::max(centre, p[i]);
      if (r.x() < dr) edge = std::max(edge, p[i]);
    }
    std::cout << (with_air ? "air-closed" : "Dirichlet") << " sheet: p at the centre " << centre
              << " Pa, at the edge " << edge << " Pa\n";
    if (with_air) {
      EXPECT_GT(centre, 10.0);  // kRho0 k dr^2-ish: tens of Pa at these numbers
      EXPECT_GT(centre, 2 * edge);
    } else {
      EXPECT_EQ(centre, 0.0);
    }
  }
}
