// Migration, ghosts and refreshes of one rank's particles (halo.hpp).
#include "sphworks/parallel/halo.hpp"

#include "sphworks/core/error.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <string>

namespace sphworks::parallel {

namespace {

using Clock = std::chrono::steady_clock;

// Bytes of one particle: every registry field, then the non-empty extra arrays.
std::size_t particle_bytes(const ParticleSet& ps, std::size_t nd, std::size_t nv) {
  std::size_t b = 0;
  ps.for_each_field([&](const FieldInfo&, const auto& v) {
    b += sizeof(typename std::decay_t<decltype(v)>::value_type);
  });
  return b + nd * sizeof(double) + nv * sizeof(Vec3);
}

// Appends particles idx of ps (and their extra values) to out, field after field.
void pack(const ParticleSet& ps, std::span<const std::size_t> idx,
          std::span<std::vector<double>* const> xd, std::span<std::vector<Vec3>* const> xv,
          std::vector<unsigned char>& out, std::span<const Vec3> shift = {}) {
  auto put = [&](const auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    const std::size_t at = out.size();
    out.resize(at + idx.size() * sizeof(T));
    unsigned char* p = out.data() + at;
    for (std::size_t i : idx) {
      std::memcpy(p, &v[i], sizeof(T));
      p += sizeof(T);
    }
  };
  ps.for_each_field([&](const FieldInfo& info, const auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    if constexpr (std::is_same_v<T, Vec3>) {
      if (!shift.empty() && info.name == "position") {  // a periodic image
        const std::size_t at = out.size();
        out.resize(at + idx.size() * sizeof(Vec3));
        unsigned char* p = out.data() + at;
        for (std::size_t k = 0; k < idx.size(); ++k) {
          const Vec3 x = v[idx[k]] + shift[k];
          std::memcpy(p, &x, sizeof(Vec3));
          p += sizeof(Vec3);
        }
        return;
      }
    }
    put(v);
  });
  for (auto* a : xd) put(*a);
  for (auto* a : xv) put(*a);
}

// Appends `count` particles packed by pack() at `in` to ps (and the extras).
void unpack(const unsigned char* in, std::size_t count, ParticleSet& ps,
            std::span<std::vector<double>* const> xd, std::span<std::vector<Vec3>* const> xv) {
  const std::size_t n0 = ps.size();
  ps.resize(n0 + count);
  auto get = [&](auto& v, std::size_t base) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    v.resize(base + count);
    std::memcpy(static_cast<void*>(v.data() + base), in, count * sizeof(T));
    in += count * sizeof(T);
  };
  ps.for_each_field([&](const FieldInfo&, auto& v) { get(v, n0); });
  for (auto* a : xd) get(*a, a->size());
  for (auto* a : xv) get(*a, a->size());
}

// The extra arrays follow a permute of the particles: a[i] <- a[idx[i]].
template <class T>
void gather_one(std::vector<T>& a, std::span<const std::size_t> idx) {
  std::vector<T> out(idx.size());
  for (std::size_t i = 0; i < idx.size(); ++i) out[i] = a[idx[i]];
  a.swap(out);
}

void gather_extras(std::span<std::vector<double>* const> xd,
                   std::span<std::vector<Vec3>* const> xv, std::span<const std::size_t> idx) {
  for (auto* a : xd) gather_one(*a, idx);
  for (auto* a : xv) gather_one(*a, idx);
}

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw Error(std::string("halo: ") + what + " failed");
}

// Sends sbuf[soff[r], soff[r] + scount[r]) to each rank r with a nonzero count and receives
// rcount[r] bytes from each rank into rbuf at roff[r].
void exchange_bytes(MPI_Comm comm, const std::vector<int>& peers,
                    const std::vector<unsigned char>& sbuf, const std::vector<std::size_t>& soff,
                    const std::vector<std::size_t>& scount, std::vector<unsigned char>& rbuf,
                    const std::vector<std::size_t>& roff, const std::vector<std::size_t>& rcount,
                    int tag) {
  std::vector<MPI_Request> req;
  req.reserve(2 * peers.size());
  for (std::size_t k = 0; k < peers.size(); ++k) {
    if (rcount[k] == 0) continue;
    if (rcount[k] > static_cast<std::size_t>(INT32_MAX))
      throw Error("halo: a message of more than 2 GiB to one rank; use more ranks");
    req.emplace_back();
    check(MPI_Irecv(rbuf.data() + roff[k], static_cast<int>(rcount[k]), MPI_BYTE, peers[k], tag,
                    comm, &req.back()),
          "MPI_Irecv");
  }
  for (std::size_t k = 0; k < peers.size(); ++k) {
    if (scount[k] == 0) continue;
    if (scount[k] > static_cast<std::size_t>(INT32_MAX))
      throw Error("halo: a message of more than 2 GiB to one rank; use more ranks");
    req.emplace_back();
    check(MPI_Isend(sbuf.data() + soff[k], static_cast<int>(scount[k]), MPI_BYTE, peers[k], tag,
                    comm, &req.back()),
          "MPI_Isend");
  }
  check(MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE),
        "MPI_Waitall");
}

constexpr int kTagMigrate = 7101, kTagGhostCount = 7102, kTagGhost = 7103, kTagRefresh = 7104;

}  // namespace

Halo::Halo(MPI_Comm comm, const spatial::CellGrid& global)
    : comm_(comm), global_(global), window_(global),
      decomposition_({global.cells(0), global.cells(1), global.cells(2)}) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  if (size_ == 1) set_decomposition(decomposition_);
}

void Halo::set_decomposition(const Decomposition& d) {
  if (d.ranks() != size_)
    throw Error("halo: a decomposition into " + std::to_string(d.ranks()) + " boxes for " +
                std::to_string(size_) + " ranks");
  decomposition_ = d;
  const int reach = global_.reach();
  // A rank's window: its box grown by the reach, clipped on non-periodic axes, whole on a
  // periodic axis its box spans whole, and running on into the images on a periodic axis it
  // is cut on.
  auto grown = [&](const CellBox& b, std::array<int, 3>& lo, std::array<int, 3>& hi,
                   std::array<bool, 3>& ext) {
    for (int k = 0; k < 3; ++k) {
      const int n = global_.cells(k);
      ext[k] = false;
      if (global_.box().periodic[k]) {
        if (b.lo[k] == 0 && b.hi[k] == n) {
          lo[k] = 0;
          hi[k] = n;
        } else {
          lo[k] = b.lo[k] - reach;
          hi[k] = b.hi[k] + reach;
          ext[k] = true;
        }
      } else {
        lo[k] = std::max(0, b.lo[k] - reach);
        hi[k] = std::min(n, b.hi[k] + reach);
      }
    }
  };
  std::array<bool, 3> ext{};
  grown(d.box(rank_), win_lo_, win_hi_, ext);
  window_ = global_.window(win_lo_, win_hi_);
  // Targets: the ranks (this one too, for its own images) whose window meets this rank's box
  // shifted by whole periods s (s_k in -1, 0, 1 on the axes that window runs on past the ends;
  // s = 0 for another rank only). The relation is symmetric: r's window meets this box shifted
  // by s exactly when this rank's window meets r's box shifted by -s.
  targets_.clear();
  const CellBox& mine = d.box(rank_);
  for (int r = 0; r < size_; ++r) {
    std::array<int, 3> lo{}, hi{};
    std::array<bool, 3> e{};
    grown(d.box(r), lo, hi, e);
    Target t;
    t.rank = r;
    t.lo = lo;
    t.hi = hi;
    for (int s0 = e[0] ? -1 : 0; s0 <= (e[0] ? 1 : 0); ++s0)
      for (int s1 = e[1] ? -1 : 0; s1 <= (e[1] ? 1 : 0); ++s1)
        for (int s2 = e[2] ? -1 : 0; s2 <= (e[2] ? 1 : 0); ++s2) {
          const std::array<int, 3> sh{s0, s1, s2};
          if (r == rank_ && sh == std::array<int, 3>{0, 0, 0}) continue;
          bool meet = true;
          for (int k = 0; k < 3; ++k) {
            const int o = sh[k] * global_.cells(k);
            meet = meet && lo[k] < mine.hi[k] + o && mine.lo[k] + o < hi[k];
          }
          if (meet) t.shifts.push_back(sh);
        }
    if (!t.shifts.empty()) targets_.push_back(std::move(t));
  }
  neighbours_.clear();
  for (const Target& t : targets_)
    if (t.rank != rank_) neighbours_.push_back(t.rank);
  send_.assign(targets_.size(), {});
  send_shift_.assign(targets_.size(), {});
  recv_.assign(targets_.size(), {});
}

int Halo::owner_of(const Vec3& x) const {
  std::array<int, 3> c{};
  for (int k = 0; k < 3; ++k) {
    const double t = (x[k] - global_.box().lo[k]) / global_.edge(k);
    c[k] = !(t >= 0) ? 0 : (t >= global_.cells(k) ? global_.cells(k) - 1 : static_cast<int>(t));
  }
  return decomposition_.owner(c);
}

void Halo::exchange(ParticleSet& ps, std::span<std::vector<double>* const> xd,
                    std::span<std::vector<Vec3>* const> xv) {
  const auto t0 = Clock::now();
  ++stats_.exchanges;
  spatial::wrap_periodic(global_, ps.position);
  for (auto* a : xd)
    if (a->size() != ps.size()) throw Error("halo: an extra array of the wrong length");
  for (auto* a : xv)
    if (a->size() != ps.size()) throw Error("halo: an extra array of the wrong length");
  const std::size_t pbytes = particle_bytes(ps, xd.size(), xv.size());

  // 1. Migration: every particle whose cell is another rank's goes there (any rank: after a
  // restart or a rebalance the owner may be far).
  std::vector<int> dest(ps.size());
  std::array<int, 3> c{};
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (!global_.global_cell(ps.position[i], c))
      throw Error("halo: particle " + std::to_string(ps.id[i]) +
                  " lies outside the solver's box (internal error)");
    dest[i] = size_ == 1 ? 0 : decomposition_.owner(c);
  }
  if (size_ > 1) {
    std::vector<std::size_t> order(ps.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return dest[a] < dest[b]; });
    std::vector<int> scount(size_, 0), rcount(size_, 0);
    for (int d : dest) ++scount[d];
    const auto ta = Clock::now();
    check(MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, comm_),
          "MPI_Alltoall");
    stats_.mpi_seconds += std::chrono::duration<double>(Clock::now() - ta).count();
    std::vector<int> peers;
    std::vector<std::size_t> soff, sc, roff, rc;
    sbuf_.clear();
    std::vector<std::size_t> keep;
    std::size_t at = 0, rtotal = 0;
    for (int r = 0; r < size_; ++r) {
      const std::span<const std::size_t> mine(order.data() + at, scount[r]);
      at += scount[r];
      if (r == rank_) {
        keep.assign(mine.begin(), mine.end());
        continue;
      }
      if (scount[r] == 0 && rcount[r] == 0) continue;
      peers.push_back(r);
      soff.push_back(sbuf_.size());
      pack(ps, mine, xd, xv, sbuf_);
      sc.push_back(sbuf_.size() - soff.back());
      roff.push_back(rtotal * pbytes);
      rc.push_back(static_cast<std::size_t>(rcount[r]) * pbytes);
      rtotal += rcount[r];
      stats_.migrated += scount[r];
    }
    rbuf_.resize(rtotal * pbytes);
    const auto tm = Clock::now();
    exchange_bytes(comm_, peers, sbuf_, soff, sc, rbuf_, roff, rc, kTagMigrate);
    stats_.mpi_seconds += std::chrono::duration<double>(Clock::now() - tm).count();
    stats_.bytes_sent += sbuf_.size();
    std::sort(keep.begin(), keep.end());
    ps.permute(keep);
    gather_extras(xd, xv, keep);
    for (std::size_t k = 0; k < peers.size(); ++k)
      if (rc[k] > 0) unpack(rbuf_.data() + roff[k], rc[k] / pbytes, ps, xd, xv);
  }
  owned_ = ps.size();

  // 2. Ghosts: copies of the owned particles inside each target's window (periodic images
  // at shifted positions where a window runs on past the grid's ends; this rank's own images
  // are copied here without a message).
  const std::size_t nt = targets_.size();
  for (std::size_t k = 0; k < nt; ++k) {
    send_[k].clear();
    send_shift_[k].clear();
  }
  for (std::size_t i = 0; i < owned_; ++i) {
    global_.global_cell(ps.position[i], c);
    for (std::size_t k = 0; k < nt; ++k) {
      const Target& t = targets_[k];
      for (const auto& sh : t.shifts) {
        bool in = true;
        for (int a = 0; a < 3 && in; ++a) {
          const int ca = c[a] + sh[a] * global_.cells(a);
          in = ca >= t.lo[a] && ca < t.hi[a];
        }
        if (!in) continue;
        send_[k].push_back(i);
        send_shift_[k].push_back(Vec3(sh[0] * global_.length(0), sh[1] * global_.length(1),
                                      sh[2] * global_.length(2)));
      }
    }
  }
  std::vector<std::size_t> recv_base(nt, 0), recv_count(nt, 0);
  const std::vector<std::vector<double>*> none_d;
  const std::vector<std::vector<Vec3>*> none_v;
  const std::size_t gbytes = particle_bytes(ps, 0, 0);
  if (nt > 0) {
    // Counts: a message per neighbour both ways (the relation is symmetric), none to itself.
    std::vector<std::uint64_t> scnt(nt), rcnt(nt, 0);
    for (std::size_t k = 0; k < nt; ++k) scnt[k] = send_[k].size();
    const auto tc = Clock::now();
    std::vector<MPI_Request> req;
    req.reserve(2 * nt);
    for (std::size_t k = 0; k < nt; ++k) {
      if (targets_[k].rank == rank_) {
        rcnt[k] = scnt[k];
        continue;
      }
      req.emplace_back();
      check(MPI_Irecv(&rcnt[k], 1, MPI_UINT64_T, targets_[k].rank, kTagGhostCount, comm_,
                      &req.back()),
            "MPI_Irecv");
      req.emplace_back();
      check(MPI_Isend(&scnt[k], 1, MPI_UINT64_T, targets_[k].rank, kTagGhostCount, comm_,
                      &req.back()),
            "MPI_Isend");
    }
    check(MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE),
          "MPI_Waitall");
    stats_.mpi_seconds += std::chrono::duration<double>(Clock::now() - tc).count();
    std::vector<int> peers;
    std::vector<std::size_t> soff, sc, roff, rc, self_k;
    sbuf_.clear();
    std::vector<unsigned char> self_buf;
    std::vector<std::size_t> peer_k;
    std::size_t rtotal = 0;
    for (std::size_t k = 0; k < nt; ++k) {
      recv_count[k] = rcnt[k];
      if (targets_[k].rank == rank_) {
        self_k.push_back(k);
        continue;
      }
      peers.push_back(targets_[k].rank);
      peer_k.push_back(k);
      soff.push_back(sbuf_.size());
      pack(ps, send_[k], none_d, none_v, sbuf_, send_shift_[k]);
      sc.push_back(sbuf_.size() - soff.back());
      roff.push_back(rtotal * gbytes);
      rc.push_back(rcnt[k] * gbytes);
      rtotal += rcnt[k];
    }
    rbuf_.resize(rtotal * gbytes);
    const auto tg = Clock::now();
    exchange_bytes(comm_, peers, sbuf_, soff, sc, rbuf_, roff, rc, kTagGhost);
    stats_.mpi_seconds += std::chrono::duration<double>(Clock::now() - tg).count();
    stats_.bytes_sent += sbuf_.size();
    for (std::size_t m = 0; m < peer_k.size(); ++m) {
      const std::size_t k = peer_k[m];
      recv_base[k] = ps.size();
      if (recv_count[k] > 0) unpack(rbuf_.data() + roff[m], recv_count[k], ps, none_d, none_v);
    }
    for (std::size_t k : self_k) {
      self_buf.clear();
      pack(ps, send_[k], none_d, none_v, self_buf, send_shift_[k]);
      recv_base[k] = ps.size();
      if (recv_count[k] > 0) unpack(self_buf.data(), recv_count[k], ps, none_d, none_v);
    }
    for (auto* a : xd) a->resize(ps.size(), 0.0);
    for (auto* a : xv) a->resize(ps.size(), Vec3::Zero());
  }

  // 3. The window's canonical order; the send and receive lists follow the particles. A
  // periodic image whose shifted position rounded into a cell just past the window's edge is
  // left out (it lies a support away from every owned particle); an owned particle outside is
  // an internal error.
  window_.build(ps.position, ps.id);
  for (std::size_t i : window_.outside())
    if (i < owned_)
      throw Error("halo: particle " + std::to_string(ps.id[i]) + " is outside rank " +
                  std::to_string(rank_) + "'s window (internal error)");
  const auto order = window_.order();
  constexpr std::size_t kDropped = static_cast<std::size_t>(-1);
  std::vector<std::size_t> where(ps.size(), kDropped);
  for (std::size_t i = 0; i < order.size(); ++i) where[order[i]] = i;
  ps.permute(order);
  gather_extras(xd, xv, order);
  ghost_.assign(ps.size(), 0);
  stats_.ghosts = ps.size() - owned_;
  stats_.fluid_ghosts = 0;
  for (std::size_t k = 0; k < nt; ++k) {
    for (std::size_t& i : send_[k]) i = where[i];
    recv_[k].resize(recv_count[k]);
    for (std::size_t m = 0; m < recv_count[k]; ++m) {
      const std::size_t i = where[recv_base[k] + m];
      recv_[k][m] = i;
      if (i == kDropped) continue;
      ghost_[i] = 1;
      stats_.fluid_ghosts += ps.kind[i] == Kind::Fluid;
    }
  }
  stats_.max_fluid_ghosts = std::max(stats_.max_fluid_ghosts, stats_.fluid_ghosts);
  stats_.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
}

void Halo::refresh_bytes(unsigned char* data, std::size_t elem, std::size_t count) {
  if (targets_.empty()) return;
  const auto t0 = Clock::now();
  ++stats_.refreshes;
  if (count != ghost_.size())
    throw Error("halo: refresh of an array of " + std::to_string(count) +
                " entries, the rank holds " + std::to_string(ghost_.size()) + " particles");
  constexpr std::size_t kDropped = static_cast<std::size_t>(-1);
  const std::size_t nt = targets_.size();
  std::vector<int> peers;
  std::vector<std::size_t> soff, sc, roff, rc, peer_k;
  std::size_t stotal = 0, rtotal = 0;
  for (std::size_t k = 0; k < nt; ++k) {
    if (targets_[k].rank == rank_) {  // own images: a copy
      for (std::size_t m = 0; m < recv_[k].size(); ++m)
        if (recv_[k][m] != kDropped)
          std::memcpy(data + recv_[k][m] * elem, data + send_[k][m] * elem, elem);
      continue;
    }
    peers.push_back(targets_[k].rank);
    peer_k.push_back(k);
    soff.push_back(stotal * elem);
    sc.push_back(send_[k].size() * elem);
    stotal += send_[k].size();
    roff.push_back(rtotal * elem);
    rc.push_back(recv_[k].size() * elem);
    rtotal += recv_[k].size();
  }
  sbuf_.resize(stotal * elem);
  rbuf_.resize(rtotal * elem);
  unsigned char* p = sbuf_.data();
  for (std::size_t k : peer_k)
    for (std::size_t i : send_[k]) {
      std::memcpy(p, data + i * elem, elem);
      p += elem;
    }
  const auto tr = Clock::now();
  exchange_bytes(comm_, peers, sbuf_, soff, sc, rbuf_, roff, rc, kTagRefresh);
  stats_.mpi_seconds += std::chrono::duration<double>(Clock::now() - tr).count();
  stats_.bytes_sent += sbuf_.size();
  const unsigned char* q = rbuf_.data();
  for (std::size_t k : peer_k)
    for (std::size_t i : recv_[k]) {
      if (i != kDropped) std::memcpy(data + i * elem, q, elem);
      q += elem;
    }
  stats_.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace sphworks::parallel
