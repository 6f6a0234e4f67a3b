// The fluid fraction's particles and grid geometry (free_surface.hpp): the fluid particles
// sorted into the project's cell list, the gathering of a block's candidates, and the layout of
// the sampling grid. The sums themselves are in free_surface.cpp (one code path for every node).
#include "sphworks/post/free_surface.hpp"

#include "sphworks/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace sphworks::post {
namespace {

// Candidates are gathered from a box grown by slightly more than s, so that round-off in the
// box test can only add particles (which r^2 < s^2 then drops), never lose one.
constexpr double kGrow = 1 + 1e-9;

}  // namespace

FluidFraction::~FluidFraction() = default;

FluidFraction::FluidFraction(const ParticleSet& ps, sph::KernelName kernel, double h,
                             bool with_velocity)
    : kernel_(kernel), h_(h), with_velocity_(with_velocity) {
  if (!(h > 0) || !std::isfinite(h))
    throw Error("FluidFraction: h " + std::to_string(h) + " must be positive and finite");
  ps.check_consistent();
  support_ = sph::with_kernel(kernel, h, [](const auto& k) { return k.support(); });
  std::vector<Vec3> pos;
  std::vector<std::uint64_t> ids;
  std::vector<std::size_t> from;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind[i] != Kind::Fluid) continue;
    const double V = ps.mass[i] / ps.density[i];
    if (!ps.position[i].allFinite() || !(V > 0) || !std::isfinite(V) ||
        (with_velocity && !ps.velocity[i].allFinite())) {
      ++skipped_;
      continue;
    }
    pos.push_back(ps.position[i]);
    ids.push_back(ps.id[i]);
    from.push_back(i);
  }
  if (pos.empty()) return;
  lo_ = hi_ = pos.front();
  for (const Vec3& x : pos) {
    lo_ = lo_.cwiseMin(x);
    hi_ = hi_.cwiseMax(x);
  }
  spatial::Box box;
  box.lo = lo_ - Vec3::Constant(support_);
  box.hi = hi_ + Vec3::Constant(support_);
  // Cells of half the support: a block's candidates are gathered from about half the volume
  // that cells of one support would cover; coarser when the fluid is sparse in a large box,
  // so the grid keeps at most ~2 cells per particle.
  const Vec3 ext = box.hi - box.lo;
  const double sparse = std::cbrt(ext.x() * ext.y() * ext.z() / (2.0 * static_cast<double>(pos.size())));
  grid_ = std::make_unique<spatial::CellGrid>(box, std::max(support_ / 2, sparse));
  grid_->build(pos, ids);
  const auto order = grid_->order();
  const std::size_t n = order.size();
  x_.resize(n), y_.resize(n), z_.resize(n), v_.resize(n);
  if (with_velocity) ux_.resize(n), uy_.resize(n), uz_.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t i = from[order[j]];
    x_[j] = ps.position[i].x();
    y_[j] = ps.position[i].y();
    z_[j] = ps.position[i].z();
    v_[j] = ps.mass[i] / ps.density[i];
    if (with_velocity) {
      ux_[j] = ps.velocity[i].x();
      uy_[j] = ps.velocity[i].y();
      uz_[j] = ps.velocity[i].z();
    }
  }
}

// Grid coordinates of the cells holding [a - s, b + s] (clamped to the grid), from the grid's
// own cell_of so that the range and the particles' cells agree to the last bit; lo > hi on some
// axis when the box misses the grid.
void FluidFraction::cell_range(const Vec3& a, const Vec3& b, int lo[3], int hi[3]) const {
  const spatial::CellGrid& g = *grid_;
  const double r = support_ * kGrow;
  Vec3 qa = a - Vec3::Constant(r), qb = b + Vec3::Constant(r);
  for (int k = 0; k < 3; ++k)
    if (qb[k] < g.box().lo[k] || qa[k] > g.box().hi[k]) {
      for (int d = 0; d < 3; ++d) lo[d] = 1, hi[d] = 0;
      return;
    }
  qa = qa.cwiseMax(g.box().lo).cwiseMin(g.box().hi);
  qb = qb.cwiseMax(g.box().lo).cwiseMin(g.box().hi);
  const std::size_t ca = g.cell_of(qa), cb = g.cell_of(qb);
  const std::size_t n0 = static_cast<std::size_t>(g.n(0)), n1 = static_cast<std::size_t>(g.n(1));
  lo[0] = static_cast<int>(ca % n0), lo[1] = static_cast<int>((ca / n0) % n1),
  lo[2] = static_cast<int>(ca / (n0 * n1));
  hi[0] = static_cast<int>(cb % n0), hi[1] = static_cast<int>((cb / n0) % n1),
  hi[2] = static_cast<int>(cb / (n0 * n1));
}

void FluidFraction::collect(const Vec3& a, const Vec3& b, FractionCandidates& out) const {
  out.n = 0;
  if (empty()) return;
  int lo[3], hi[3];
  cell_range(a, b, lo, hi);
  const auto cs = grid_->cell_start();
  std::size_t most = 0;
  for (int c2 = lo[2]; c2 <= hi[2]; ++c2)
    for (int c1 = lo[1]; c1 <= hi[1]; ++c1)
      most += cs[grid_->linear(hi[0], c1, c2) + 1] - cs[grid_->linear(lo[0], c1, c2)];
  if (out.x.size() < most) {
    const std::size_t m = std::max(most, 2 * out.x.size());
    for (auto* v : {&out.x, &out.y, &out.z, &out.v}) v->resize(m);
    if (with_velocity_)
      for (auto* v : {&out.ux, &out.uy, &out.uz}) v->resize(m);
  }
  // Keep the particles closer than r to the box [a, b] (the distance to a box; a third fewer
  // than the grown box would keep). Written branch-free: every particle is stored, the count
  // advances only for those kept.
  const double r = support_ * kGrow, R2 = r * r;
  double* ox = out.x.data();
  double* oy = out.y.data();
  double* oz = out.z.data();
  double* ov = out.v.data();
  std::size_t k = 0;
  for (int c2 = lo[2]; c2 <= hi[2]; ++c2)
    for (int c1 = lo[1]; c1 <= hi[1]; ++c1) {
      // Cells along grid axis 0 are contiguous in storage: one run per row.
      const std::size_t j0 = cs[grid_->linear(lo[0], c1, c2)];
      const std::size_t j1 = cs[grid_->linear(hi[0], c1, c2) + 1];
      for (std::size_t j = j0; j < j1; ++j) {
        const double dx = std::max({a.x() - x_[j], x_[j] - b.x(), 0.0});
        const double dy = std::max({a.y() - y_[j], y_[j] - b.y(), 0.0});
        const double dz = std::max({a.z() - z_[j], z_[j] - b.z(), 0.0});
        ox[k] = x_[j];
        oy[k] = y_[j];
        oz[k] = z_[j];
        ov[k] = v_[j];
        if (with_velocity_) {
          out.ux[k] = ux_[j];
          out.uy[k] = uy_[j];
          out.uz[k] = uz_[j];
        }
        k += (dx * dx + dy * dy + dz * dz < R2) ? 1 : 0;
      }
    }
  out.n = k;
}

bool FluidFraction::any_near(const Vec3& a, const Vec3& b) const {
  if (empty()) return false;
  int lo[3], hi[3];
  cell_range(a, b, lo, hi);
  const auto cs = grid_->cell_start();
  for (int c2 = lo[2]; c2 <= hi[2]; ++c2)
    for (int c1 = lo[1]; c1 <= hi[1]; ++c1)
      if (cs[grid_->linear(hi[0], c1, c2) + 1] > cs[grid_->linear(lo[0], c1, c2)]) return true;
  return false;
}

GridLayout grid_layout(const FluidFraction& f, const GridOptions& o) {
  if (!(o.spacing > 0) || !std::isfinite(o.spacing))
    throw Error("free surface: the grid spacing must be positive and finite");
  if (!(o.level > 0 && o.level < 1))
    throw Error("free surface: the level must lie strictly between 0 and 1");
  if (!(o.coarse >= 0) || !std::isfinite(o.coarse))
    throw Error("free surface: the coarse step must be >= 0 and finite");
  if (o.tile_cells < 1) throw Error("free surface: tiles need at least one cell");
  GridLayout L;
  L.spacing = o.spacing;
  const double ratio = o.coarse > 0 ? std::floor(o.coarse / o.spacing * (1 + 1e-9)) : 1.0;
  L.step = static_cast<int>(std::clamp(ratio, 1.0, 64.0));
  L.tile_cells = std::max(L.step, (o.tile_cells + L.step / 2) / L.step * L.step);
  if (f.empty()) return L;
  const double pad = f.support() + o.spacing;
  L.origin = f.lo() - Vec3::Constant(pad);
  for (int a = 0; a < 3; ++a) {
    if (o.periodic.axes[a]) L.origin[a] = o.periodic.lo[a];
    const double span =
        o.periodic.axes[a] ? o.periodic.hi[a] - o.periodic.lo[a] : (f.hi()[a] + pad) - L.origin[a];
    const double cells = std::ceil(span / o.spacing / L.step) * L.step;
    if (!(cells < 2e9))
      throw Error("free surface: the grid would have " + std::to_string(cells) +
                  " cells along one axis; use a coarser spacing");
    L.cells[a] = static_cast<std::int64_t>(cells);
    L.tiles[a] = (L.cells[a] + L.tile_cells - 1) / L.tile_cells;
  }
  return L;
}

}  // namespace sphworks::post
