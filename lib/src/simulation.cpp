#include "rockdem/kernel/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "rockdem/kernel/contact_search.hpp"
#include "rockdem/kernel/lanes.hpp"
#include "rockdem/laws/leapfrog.hpp"
#include "rockdem/laws/pair_law.hpp"
#include "rockdem/laws/rotation_constraint.hpp"
#include "rockdem/kernel/sample.hpp"
#include "rockdem/laws/wall_law.hpp"

namespace rockdem {

void Elements::resize(std::size_t n) {
  for (auto* a : {&u, &u_prev, &v, &phi, &phi_prev, &omega, &force, &moment})
    a->assign(n, Vec3::Zero());
}
void Pairs::resize(std::size_t n) {
  i.resize(n);
  j.resize(n);
  state.resize(n, PairState::contact);
  cohesion.resize(n, 0.0);
  fn.resize(n, 0.0);
  fs.resize(n, Vec3::Zero());
  force.resize(n);
}
void WallContacts::resize(std::size_t n) {
  fs.assign(n, Vec3::Zero());
  fn.assign(n, 0.0);
  f.assign(n, Vec3::Zero());
  for (auto* a : {&work, &viscous, &friction}) a->assign(n, 0.0);
}

void rebuild_pair_lists(Simulation& s) {
  const Pairs& P = s.pairs;
  const std::size_t n = s.el.size(), np = P.size(), slots = s.schedule.eval_pair.size();
  std::vector<char> idle(np, 1);
  for (int p : s.schedule.eval_pair) idle[p] = 0;
  s.schedule.eval_i.resize(slots);
  s.schedule.eval_j.resize(slots);
  for (std::size_t k = 0; k < slots; ++k) {
    s.schedule.eval_i[k] = P.i[s.schedule.eval_pair[k]];
    s.schedule.eval_j[k] = P.j[s.schedule.eval_pair[k]];
  }
  s.schedule.eval_consecutive.assign(slots / kLanes, 1);
  for (std::size_t k = 0; k < slots - slots % kLanes; ++k)
    if (s.schedule.eval_pair[k] != s.schedule.eval_pair[k - k % kLanes] + static_cast<int>(k % kLanes))
      s.schedule.eval_consecutive[k / kLanes] = 0;

  std::vector<int> start(n + 1, 0);  // entries of element e: start[e] .. start[e + 1]
  for (std::size_t p = 0; p < np; ++p)
    if (!idle[p]) {
      ++start[P.i[p] + 1];
      ++start[P.j[p] + 1];
    }
  for (std::size_t e = 0; e < n; ++e) start[e + 1] += start[e];
  s.schedule.gather_pair.assign(start[n], 0);
  std::vector<char> side(start[n]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t p = 0; p < np; ++p)  // ascending pair order per element
    if (!idle[p]) {
      side[fill[P.i[p]]] = 0;
      s.schedule.gather_pair[fill[P.i[p]]++] = static_cast<int>(p);
      side[fill[P.j[p]]] = 1;
      s.schedule.gather_pair[fill[P.j[p]]++] = static_cast<int>(p);
    }
  s.schedule.gather_run_start.assign(1, 0);
  s.schedule.gather_run_first.clear();
  s.schedule.gather_run_side.clear();
  for (std::size_t e = 0; e < n; ++e) {
    for (int k = start[e]; k < start[e + 1]; ++k)
      if (k == start[e] || side[k] != side[k - 1]) {  // a run starts
        s.schedule.gather_run_first.push_back(k);
        s.schedule.gather_run_side.push_back(side[k]);
      }
    s.schedule.gather_run_start.push_back(static_cast<int>(s.schedule.gather_run_first.size()));
  }
  s.schedule.gather_run_first.push_back(start[n]);
  s.schedule.last_d.clear();  // held by slot: void for new lists

  // each element's intact and broken t = 0 bonds, and whether its rotation is held
  s.bonds_intact_of.assign(n, 0);
  s.bonds_broken_of.assign(n, 0);
  for (std::size_t p = 0; p < P.bonds_initial; ++p)
    for (int e : {P.i[p], P.j[p]})
      ++(P.state[p] == PairState::bonded ? s.bonds_intact_of : s.bonds_broken_of)[e];
  s.rotation_held.resize(n);
  for (std::size_t e = 0; e < n; ++e)
    s.rotation_held[e] =
        rotation_held(s.cfg.model.rotation_constraint, s.bonds_intact_of[e], s.bonds_broken_of[e]);
}

namespace {

// Sums over pairs and elements run in parallel over blocks of a fixed size, then over the
// blocks in order: the rounding is the same whatever the number of threads.
constexpr long kBlock = 1024;
long blocks_of(long n) { return (n + kBlock - 1) / kBlock; }

// The pairs to evaluate until the next search (PairSchedule::eval_pair). Idle: unbonded, no
// force stored, and apart by more than 2 r0 + skin at the search. No element moves more than
// skin / 2 from u_at_search before the next search (advance(), step 6), so the pair stays
// apart and its law gives zero force, history and energy terms: they are set so here.
void choose_pairs_to_evaluate(Simulation& s) {
  Pairs& P = s.pairs;
  const std::size_t np = P.size();
  const double reach = 2.0 * s.cfg.material.r0 + 1.05 * s.schedule.skin;  // 5% to spare for round-off
  const long blocks = blocks_of(static_cast<long>(np));
  // block by block of pairs: its intact bonds, its unbonded pairs in contact at the search, then
  // those apart. Chunks of intact bonds and chunks of pairs all apart take the law's short
  // branches, and the slots stay in the pairs' spatial order (a thread's share of slots writes
  // a range of pairs of its own, near its own elements). Blocks in parallel, joined in order.
  std::vector<std::vector<int>> slots(blocks);
#pragma omp parallel for schedule(static)
  for (long b = 0; b < blocks; ++b) {
    const std::size_t first = b * kBlock, end = std::min(np, first + kBlock);
    std::vector<char> kind(end - first);  // 0, 1, 2 as above; 3 idle
    for (std::size_t p = first; p < end; ++p) {
      const Vec3 d = s.schedule.u_at_search[P.j[p]] - s.schedule.u_at_search[P.i[p]];
      const bool idle = P.state[p] != PairState::bonded && P.fn[p] == 0.0 &&
                        P.fs[p] == Vec3::Zero() && d.squaredNorm() > reach * reach;
      if (idle) {  // +0, as the law writes them: no sum changes by leaving them out
        P.fn[p] = 0.0;
        P.fs[p] = Vec3::Zero();
        P.force[p] = PairForce{};
      }
      kind[p - first] = idle ? 3 : P.state[p] == PairState::bonded ? 0 : P.fn[p] != 0.0 ? 1 : 2;
    }
    for (char k : {0, 1, 2})
      for (std::size_t p = first; p < end; ++p)
        if (kind[p - first] == k) slots[b].push_back(static_cast<int>(p));
  }
  s.schedule.eval_pair.clear();
  for (const auto& v : slots) s.schedule.eval_pair.insert(s.schedule.eval_pair.end(), v.begin(), v.end());
}

// Replace the contacts after the bonds by the candidates now within 2 r0 + skin,
// keeping the history of contacts that persist.
void search_contacts(Simulation& s) {
  Pairs& P = s.pairs;
  const std::size_t nb = P.bonds_initial;
  const auto cand = pairs_within_cells(s.el.u, 2.0 * s.cfg.material.r0 + s.schedule.skin);
  std::size_t keep = 0, old = nb;  // merge the sorted candidates with the old sorted contacts
  std::vector<std::size_t> from;   // old index for each new contact, or SIZE_MAX
  std::vector<std::pair<int, int>> fresh;
  // skip candidates that are bonds; the bond list keeps the order it was given in, which
  // need not be sorted (make_simulation takes any order; the fcc block's is), so walk a sorted copy
  std::vector<std::pair<int, int>> bonds(nb);
  for (std::size_t q = 0; q < nb; ++q) bonds[q] = {P.i[q], P.j[q]};
  if (!std::is_sorted(bonds.begin(), bonds.end())) std::sort(bonds.begin(), bonds.end());
  auto bond = bonds.begin();  // both lists sorted: one walk
  for (const auto& c : cand) {
    while (bond != bonds.end() && *bond < c) ++bond;
    if (bond != bonds.end() && *bond == c) continue;
    while (old < P.size() && std::make_pair(P.i[old], P.j[old]) < c) ++old;
    fresh.push_back(c);
    from.push_back(old < P.size() && P.i[old] == c.first && P.j[old] == c.second ? old
                                                                                 : SIZE_MAX);
    ++keep;
  }
  const std::size_t n = nb + keep;
  P.i.resize(nb);
  P.j.resize(nb);
  std::vector<double> fn(keep, 0.0);
  std::vector<Vec3> fs(keep, Vec3::Zero());
  for (std::size_t k = 0; k < keep; ++k)
    if (from[k] != SIZE_MAX) {
      fn[k] = P.fn[from[k]];
      fs[k] = P.fs[from[k]];
    }
  P.resize(nb);
  P.resize(n);
  for (std::size_t k = 0; k < keep; ++k) {
    P.i[nb + k] = fresh[k].first;
    P.j[nb + k] = fresh[k].second;
    P.state[nb + k] = PairState::contact;
    P.cohesion[nb + k] = 0.0;
    P.fn[nb + k] = fn[k];
    P.fs[nb + k] = fs[k];
  }
  s.schedule.u_at_search = s.el.u;
  ++s.schedule.searches;
  choose_pairs_to_evaluate(s);
  rebuild_pair_lists(s);
}

}  // namespace

Simulation make_simulation(const CaseConfig& cfg) {
  const FccBlock sample = case_sample(cfg);
  Simulation s = make_simulation(cfg, sample.positions, sample.bonds,
                                 bond_cohesions(sample.bonds.size(), cfg.material.c,
                                                cfg.sample.weak_fraction, cfg.sample.weak_seed),
                                 true);
  if (cfg.sample.shape == SampleShape::cylinder) {
    // the stress areas of a cylinder (MODEL.md, "Stress"): circles about its axis, the block's
    // vertical centre line
    const double r0 = cfg.material.r0, site = r0 * std::sqrt(2.0);
    const double cx = 0.5 * (cfg.sample.grid[0] - 1) * site, cy = 0.5 * (cfg.sample.grid[1] - 1) * site;
    double reach = 0.0;  // of the centres from the axis
    for (const Vec3& p : sample.positions) reach = std::max(reach, std::hypot(p.x() - cx, p.y() - cy));
    const double pi = std::acos(-1.0);
    s.ref.area_envelope = pi * (reach + r0) * (reach + r0);
    s.ref.area_centres = pi * reach * reach;
  }
  return s;
}

Simulation make_simulation(const CaseConfig& cfg, const std::vector<Vec3>& positions,
                           const std::vector<std::pair<int, int>>& bonds,
                           const std::vector<double>& cohesion, bool walls) {
  Simulation s;
  s.cfg = cfg;
  const Material& m = cfg.material;
  const std::size_t n = positions.size();
  s.el.resize(n);
  s.el.u.assign(positions.begin(), positions.end());
  s.el.u_prev = s.el.u;

  const std::size_t nb = bonds.size();
  s.pairs.resize(nb);
  s.pairs.bonds_initial = nb;
  for (std::size_t p = 0; p < nb; ++p) {
    s.pairs.i[p] = std::min(bonds[p].first, bonds[p].second);
    s.pairs.j[p] = std::max(bonds[p].first, bonds[p].second);
    s.pairs.state[p] = PairState::bonded;
    s.pairs.cohesion[p] = cohesion[p];
  }

  Vec3 lo = positions[0], hi = positions[0];
  for (const Vec3& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double tol = 1e-9 * m.r0;
  double ztop = 0.0, zbot = 0.0;
  for (std::size_t e = 0; e < n; ++e) {
    if (positions[e].z() > hi.z() - tol) s.ref.top_layer.push_back(static_cast<int>(e));
    if (positions[e].z() < lo.z() + tol) s.ref.bottom_layer.push_back(static_cast<int>(e));
  }
  for (int e : s.ref.top_layer) ztop += positions[e].z();
  for (int e : s.ref.bottom_layer) zbot += positions[e].z();
  s.ref.layers0 = ztop / s.ref.top_layer.size() - zbot / s.ref.bottom_layer.size();
  s.ref.gap0 = hi.z() - lo.z() + 2.0 * m.r0;
  s.ref.area_envelope = (hi.x() - lo.x() + 2.0 * m.r0) * (hi.y() - lo.y() + 2.0 * m.r0);
  s.ref.area_centres = (hi.x() - lo.x()) * (hi.y() - lo.y());

  if (walls) {  // touching the end spheres at t = 0, closing the gap at strain_rate * gap0
    const double speed = 0.5 * cfg.loading.strain_rate * s.ref.gap0;
    s.walls[0] = Wall{lo.z() - m.r0, +speed, -1.0};
    s.walls[1] = Wall{hi.z() + m.r0, -speed, +1.0};
  } else {
    s.walls[0] = Wall{-1e30, 0.0, -1.0};
    s.walls[1] = Wall{+1e30, 0.0, +1.0};
  }
  for (auto& wc : s.wall_contacts) wc.resize(n);

  s.schedule.skin = 0.2 * m.r0;
  search_contacts(s);
  return s;
}

namespace {
struct Partial {
  double wall_work = 0.0, viscous = 0.0, friction = 0.0, released = 0.0;
};

// The blocks 0 .. n of a loop, shared out as OpenMP's static schedule does (each thread a
// contiguous share, so it works mostly on the elements it integrates), except that a thread
// done with its own share goes on with blocks from the back of the others': on a machine whose
// cores run at different speeds the fast one does not wait. Which thread computes a block
// changes no result (a block's sums are kept apart and added in block order).
class Shares {
 public:
  explicit Shares(long blocks) : blocks_(blocks), share_(omp_get_max_threads()) {}
  // called by every thread of the team, then a barrier before any for_each()
  void init(int thread, int threads) {
    const auto cut = [&](int t) { return static_cast<std::uint64_t>(blocks_ * t / threads); };
    share_[thread].range.store(cut(thread) | cut(thread + 1) << 32);
  }
  template <class Body>
  void for_each(int thread, int threads, Body&& body) {
    long b;
    while (take(share_[thread], false, b)) body(b);
    for (int k = 1; k < threads; ++k)
      while (take(share_[(thread + k) % threads], true, b)) body(b);
  }

 private:
  struct alignas(64) Share {  // next block in the low 32 bits, end in the high 32 (one CAS)
    std::atomic<std::uint64_t> range{0};
  };
  static bool take(Share& sh, bool from_back, long& block) {
    std::uint64_t r = sh.range.load(std::memory_order_relaxed), next;
    do {
      const std::uint64_t front = r & 0xffffffffu, back = r >> 32;
      if (front >= back) return false;
      block = static_cast<long>(from_back ? back - 1 : front);
      next = from_back ? (front | (back - 1) << 32) : ((front + 1) | back << 32);
    } while (!sh.range.compare_exchange_weak(r, next, std::memory_order_relaxed));
    return true;
  }
  long blocks_;
  std::vector<Share> share_;
};
constexpr long kElementBlock = 128;  // elements per block of the element loop
constexpr long kPassChunks = 4;      // chunks of pairs per pass of the pair loop
// the factor on a pair's record in the gather where the element is j of the pair: the force
// negated, the moment as it is (the same on both, eq. 19); element i adds the record as it is
constexpr Record kSideJ = {-1, -1, -1, -1, 1, 1, 1, 1};

// Word k of a position array (3 per element) weighted by 2k + 1, to be summed (mod 2^64, so
// in any order) into a fingerprint that changes whenever any one word changes (odd weights
// are invertible).
inline std::uint64_t word_print(const double* words, long k) {
  std::uint64_t b;
  std::memcpy(&b, words + k, sizeof b);
  return b * (2 * static_cast<std::uint64_t>(k) + 1);
}

// Element e on wall w (gap = outward (z_wall - z_e)): the wall law, its state and energy terms
// kept per element; returns its force and moment on the element as a record (lanes.hpp).
Record wall_contact(Simulation& s, long e, int w, double gap, double dzw,
                    const WallConstants& wc, double dt) {
  const Elements& E = s.el;
  const Wall& W = s.walls[w];
  WallContacts& C = s.wall_contacts[w];
  const Vec3 du = E.u[e] - E.u_prev[e];
  const double dgap = W.outward * (dzw - du.z());
  const WallStep r = wall_law(gap, dgap, Vec3(0, 0, W.outward), du, s.schedule.dphi[e], C.fs[e], wc, dt);
  C.fn[e] = r.fn;
  C.fs[e] = r.fs;
  C.f[e] = r.force;
  C.work[e] = r.force.z() * dzw;  // the wall's displacement this step
  C.viscous[e] = r.viscous;
  C.friction[e] = r.friction;
  return Record{r.force.x(),  r.force.y(),  r.force.z(),  0.0,
                r.moment.x(), r.moment.y(), r.moment.z(), 0.0};
}

// The ledger and the break events of a chunk's first `count` slots, in slot order (pairs
// pair[0 ..)). The sums are held in registers (a store to P.state or `mine` could alias
// `sum`). Friction and released energy are +-0 in chunks of intact bonds: adding a zero
// changes no sum (one that starts at +0 is never -0), so those lanes are passed over.
void book(Simulation& s, const int* pair, int count, const PairResult<LaneV>& r, Partial& sum,
          std::vector<BreakEvent>& mine) {
  Pairs& P = s.pairs;
  double viscous = sum.viscous;
  for (int l = 0; l < count; ++l) viscous += r.viscous[l];
  sum.viscous = viscous;
  if (any((r.friction != 0.0) | (r.released != 0.0))) {
    double friction = sum.friction, released = sum.released;
    for (int l = 0; l < count; ++l) {
      friction += r.friction[l];
      released += r.released[l];
    }
    sum.friction = friction;
    sum.released = released;
  }
  if (any(r.broke))
    for (int l = 0; l < count; ++l)
      if (r.broke[l]) {
        const int p = pair[l];
        P.state[p] = PairState::broken;
        mine.push_back({s.step, p, P.i[p], P.j[p], r.break_fn[l],
                        r.break_fs[l], P.cohesion[p]});
      }
}

// The kLanes pairs of slots q .. in lanes: their kinematics (eqs. 2-5), then pair_law<LaneV>
// and the results written back. Flattened: every law is inlined here. d' comes from s.schedule.last_d
// (u_prev_j - u_prev_i, advance()), and the chunk's d goes there for the next step.
[[gnu::flatten]] PairKinematics<LaneV> chunk_kinematics(Simulation& s, long q) {
  const Elements& E = s.el;
  const int *i = &s.schedule.eval_i[q], *j = &s.schedule.eval_j[q];
  const LaneV d = gather_lanes(E.u.data(), j) - gather_lanes(E.u.data(), i);
  const LaneV d_prev = load_components(&s.schedule.last_d[3 * q]);
  store_components(&s.schedule.last_d[3 * q], d);
  return pair_kinematics(d, d_prev);
}

// Lane l of a chunk of consecutive pairs p, p + 1, ... holds pair p + kLaneIndex[l]
constexpr int kLaneIndex[8] = {0, 1, 2, 3, 4, 5, 6, 7};  // the first kLanes are used
static_assert(kLanes <= 8, "kLaneIndex covers every lane");

// The chunk's state is read and written in whole registers where its slots hold consecutive
// pairs (every chunk until bonds break), else pair by pair.
template <RotationSlip reading, bool consecutive>
[[gnu::flatten]] void pair_chunk(Simulation& s, long q, const PairKinematics<LaneV>& k,
                                 const PairConstants& pc, double dt, Partial& sum,
                                 std::vector<BreakEvent>& mine) {
  Pairs& P = s.pairs;
  const int *i = &s.schedule.eval_i[q], *j = &s.schedule.eval_j[q], *pair = &s.schedule.eval_pair[q];
  const long p = consecutive ? pair[0] : 0;  // lane l holds pair p + at[l]
  const int* at = consecutive ? kLaneIndex : pair;
  LaneB bonded;
  for (int l = 0; l < kLanes; ++l) bonded[l] = P.state[p + at[l]] == PairState::bonded ? -1 : 0;
  LaneS cohesion, fn;
  LaneV fs;
  if constexpr (consecutive) {
    cohesion = load_lanes(&P.cohesion[p]);
    fn = load_lanes(&P.fn[p]);
    fs = load_lanes(&P.fs[p]);
  } else {
    cohesion = gather_lanes(P.cohesion.data(), pair);
    fn = gather_lanes(P.fn.data(), pair);
    fs = gather_lanes(P.fs.data(), pair);
  }
  const PairResult<LaneV> r =
      pair_law(k, {gather_lanes(s.schedule.dphi.data(), i), gather_lanes(s.schedule.dphi.data(), j)},
               {bonded, cohesion, fn, fs}, pc, reading, dt);
  if constexpr (consecutive) {
    store_lanes(&P.fn[p], r.fn);
    store_lanes(&P.fs[p], r.fs);
  } else {
    scatter_lanes(P.fn.data(), pair, r.fn);
    scatter_lanes(P.fs.data(), pair, r.fs);
  }
  store_records(&P.force[p], at, r.f_on_i, r.moment);
  book(s, pair, kLanes, r, sum, mine);
}

// The last `count` < kLanes slots from q, lane by lane (the last lanes repeat a pair), with d'
// from u_prev.
template <RotationSlip reading>
void pair_tail(Simulation& s, long q, int count, const PairConstants& pc, double dt,
               Partial& sum, std::vector<BreakEvent>& mine) {
  const Elements& E = s.el;
  Pairs& P = s.pairs;
  LaneV d, d_prev, dphi_i, dphi_j, fs;
  LaneS fn, cohesion;
  LaneB bonded;
  const int* pair = &s.schedule.eval_pair[q];
  for (int l = 0; l < kLanes; ++l) {
    const int p = pair[std::min(l, count - 1)];
    const int i = P.i[p], j = P.j[p];
    set_lane(d, l, E.u[j] - E.u[i]);
    set_lane(d_prev, l, E.u_prev[j] - E.u_prev[i]);
    set_lane(dphi_i, l, s.schedule.dphi[i]);
    set_lane(dphi_j, l, s.schedule.dphi[j]);
    set_lane(fs, l, P.fs[p]);
    fn[l] = P.fn[p];
    cohesion[l] = P.cohesion[p];
    bonded[l] = P.state[p] == PairState::bonded ? -1 : 0;
  }
  const PairResult<LaneV> r =
      pair_law(d, d_prev, {dphi_i, dphi_j}, {bonded, cohesion, fn, fs}, pc, reading, dt);
  for (int l = 0; l < count; ++l) {
    P.fn[pair[l]] = r.fn[l];
    P.fs[pair[l]] = lane(r.fs, l);
    P.force[pair[l]].f_on_i = lane(r.f_on_i, l);
    P.force[pair[l]].m_on_ij = lane(r.moment, l);
  }
  book(s, pair, count, r, sum, mine);
}

// What the threads of one step share: its constants, the kernels of the case's reading, the
// shares of work, the block sums and what the threads report back.
struct Step {
  using Chunk = void (*)(Simulation&, long, const PairKinematics<LaneV>&, const PairConstants&,
                         double, Partial&, std::vector<BreakEvent>&);
  using Tail = void (*)(Simulation&, long, int, const PairConstants&, double, Partial&,
                        std::vector<BreakEvent>&);
  Simulation& s;
  StepPhases* phases;
  double called;  // when advance() was called (for phases)
  PairConstants pc;
  WallConstants wc;
  Chunk chunk[2];  // by chunk of slots not holding / holding consecutive pairs
  Tail tail;
  double dt, dz0, dz1, dt_over_m0, dt_over_I0;
  bool holds;  // some element's rotation may be held (model.rotation_constraint)
  long np, ne, element_blocks;  // slots (pairs evaluated), elements, blocks of elements
  std::vector<Partial> pair_part, elem_part;  // energy terms by block, added in block order
  bool have_last_d;
  std::uint64_t print_prev = 0, print_now = 0;  // fingerprints of u_prev and u
  Shares pair_shares, element_shares;
  std::vector<char> walls_ran;  // whether wall_law ran in the block of elements
  bool bad = false;             // a thread met a non-finite value
  double moved2 = 0.0;          // largest squared displacement since the last contact search

  // the reading is a constant inside the kernel, so its branches fold away
  template <bool consecutive>
  static Chunk chunk_for(RotationSlip r) {
    return r == RotationSlip::contact_point   ? pair_chunk<RotationSlip::contact_point, consecutive>
           : r == RotationSlip::unbonded_only ? pair_chunk<RotationSlip::unbonded_only, consecutive>
                                              : pair_chunk<RotationSlip::relative_rotation, consecutive>;
  }
  static Tail tail_for(RotationSlip r) {
    return r == RotationSlip::contact_point   ? pair_tail<RotationSlip::contact_point>
           : r == RotationSlip::unbonded_only ? pair_tail<RotationSlip::unbonded_only>
                                              : pair_tail<RotationSlip::relative_rotation>;
  }
  Step(Simulation& sim, StepPhases* ph)
      : s(sim), phases(ph), called(ph ? omp_get_wtime() : 0.0), pc(sim.cfg.material),
        wc(sim.cfg.material, sim.cfg.walls),
        chunk{chunk_for<false>(sim.cfg.model.rotation_slip), chunk_for<true>(sim.cfg.model.rotation_slip)},
        tail(tail_for(sim.cfg.model.rotation_slip)), dt(sim.cfg.loading.dt),
        dz0(sim.walls[0].vz * dt), dz1(sim.walls[1].vz * dt), dt_over_m0(dt / sim.cfg.material.m0),
        dt_over_I0(dt / sim.cfg.material.I0()),
        holds(sim.cfg.model.rotation_constraint != RotationConstraint::none),
        np(static_cast<long>(sim.schedule.eval_pair.size())), ne(static_cast<long>(sim.el.size())),
        element_blocks((ne + kElementBlock - 1) / kElementBlock), pair_part(blocks_of(np)),
        elem_part(blocks_of(ne)), pair_shares(blocks_of(np)), element_shares(element_blocks),
        walls_ran(element_blocks, 0) {
    if (phases && phases->thread.size() < static_cast<std::size_t>(omp_get_max_threads()))
      phases->thread.resize(omp_get_max_threads(), {});
    s.breaks.clear();
    s.schedule.dphi.resize(ne);
    // d' from the last step's d where u_prev is still the u that step saw (the print of u is
    // the next step's key), else from u_prev; the full chunks are the first np - np % kLanes slots
    static_assert(kBlock % kLanes == 0, "only the last chunk of pairs may be short");
    const std::size_t last_d_size = 3 * static_cast<std::size_t>(np - np % kLanes);
    have_last_d = s.schedule.last_d.size() == last_d_size;
    if (!have_last_d) s.schedule.last_d.assign(last_d_size, 0.0);
  }
};

// Each thread's time in each part of the step, when asked for (StepPhases), kept by the
// thread and added to the step's record at the end (the threads' entries share cache lines).
struct ThreadLaps {
  const Step& c;
  int thread;
  double start;
  std::array<double, StepPhases::parts> laps{};
  void operator()(StepPhases::Part part) {
    if (!c.phases) return;
    const double now = omp_get_wtime();
    laps[part] = now - start;
    start = now;
  }
  void add() const {
    if (c.phases)
      for (int k = 0; k < StepPhases::parts; ++k) c.phases->thread[thread][k] += laps[k];
  }
};

// The phases of a step run by every thread of the step's parallel region, in this order.

// 0. the fingerprints of u_prev and u (sums mod 2^64: the same in any order), the rotation
// increments dphi, and d' of the pairs where the last step's d cannot be reused
void prepare_increments(Step& c) {
  Simulation& s = c.s;
  const Elements& E = s.el;
  std::uint64_t print_prev = 0, print_now = 0;
#pragma omp for schedule(static) nowait
  for (long k = 0; k < 3 * c.ne; ++k) {
    print_prev += word_print(reinterpret_cast<const double*>(E.u_prev.data()), k);
    print_now += word_print(reinterpret_cast<const double*>(E.u.data()), k);
  }
#pragma omp atomic
  c.print_prev += print_prev;
#pragma omp atomic
  c.print_now += print_now;
#pragma omp for schedule(static)
  for (long e = 0; e < c.ne; ++e) s.schedule.dphi[e] = E.phi[e] - E.phi_prev[e];
  // (after the loop's barrier every thread sees both prints)
  if (!c.have_last_d || c.print_prev != s.schedule.last_d_key) {
    const long full = c.np - c.np % kLanes;
#pragma omp for schedule(static)
    for (long q = 0; q < full; q += kLanes)
      store_components(&s.schedule.last_d[3 * q],
                       gather_lanes(E.u_prev.data(), &s.schedule.eval_j[q]) -
                           gather_lanes(E.u_prev.data(), &s.schedule.eval_i[q]));
  }
}

// 1. pairs, kLanes at a time through pair_law<LaneV> (pair_law.hpp, lanes.hpp); the thread
// keeps its own break events in `mine`
void evaluate_pairs(Step& c, int thread, int threads, std::vector<BreakEvent>& mine) {
  Simulation& s = c.s;
  c.pair_shares.for_each(thread, threads, [&](long blk) {
    Partial sum;
    const long end = std::min(c.np, (blk + 1) * kBlock);
    long q = blk * kBlock;
    // the block's full chunks kPassChunks at a time in two passes, kinematics and then the
    // rest of the law: each pass's body is short enough for the CPU to overlap the long
    // chains of square roots and divisions of consecutive chunks
    const long full = (end - q) / kLanes;
    PairKinematics<LaneV> k[kPassChunks];
    for (long c0 = 0; c0 < full; c0 += kPassChunks) {
      const long n = std::min(kPassChunks, full - c0);
      for (long ch = 0; ch < n; ++ch) k[ch] = chunk_kinematics(s, q + (c0 + ch) * kLanes);
      for (long ch = 0; ch < n; ++ch) {
        const long at = q + (c0 + ch) * kLanes;
        c.chunk[s.schedule.eval_consecutive[at / kLanes] != 0](s, at, k[ch], c.pc, c.dt, sum, mine);
      }
    }
    q += full * kLanes;
    if (q < end) c.tail(s, q, static_cast<int>(end - q), c.pc, c.dt, sum, mine);
    c.pair_part[blk] = sum;
  });
}

// The threads' break events in one list (sorted by pair after the region); then, with every
// thread's pairs done, the bond counts of the broken bonds' elements and whether they are held
void merge_breaks(Step& c, const std::vector<BreakEvent>& mine) {
  Simulation& s = c.s;
  if (!mine.empty()) {
#pragma omp critical
    s.breaks.insert(s.breaks.end(), mine.begin(), mine.end());
  }
#pragma omp barrier
  if (c.holds && !s.breaks.empty()) {
#pragma omp single
    for (const BreakEvent& b : s.breaks)
      for (int e : {b.i, b.j}) {
        --s.bonds_intact_of[e];
        ++s.bonds_broken_of[e];
        s.rotation_held[e] =
            rotation_held(s.cfg.model.rotation_constraint, s.bonds_intact_of[e], s.bonds_broken_of[e]);
      }
  }
}

// 2-4. walls, gather, integrate; each wall contact's energy terms are kept per element and
// summed in fixed blocks after the region
void integrate_elements(Step& c, int thread, int threads) {
  Simulation& s = c.s;
  Elements& E = s.el;
  const Pairs& P = s.pairs;
  LeapfrogCheck check;
  c.element_shares.for_each(thread, threads, [&](long blk) {
    const long end = std::min(c.ne, (blk + 1) * kElementBlock);
    // the loop's arrays and constants in locals: a store in a wall law could alias the
    // Simulation's members, which would be reloaded for every element
    const int* runs = s.schedule.gather_run_start.data();
    const int* run_first = s.schedule.gather_run_first.data();
    const char* run_side = s.schedule.gather_run_side.data();
    const int* entry = s.schedule.gather_pair.data();
    const PairForce* pair_force = P.force.data();
    const Vec3* u = E.u.data();
    Vec3 *force = E.force.data(), *moment = E.moment.data();
    const double* fn_wall[2] = {s.wall_contacts[0].fn.data(), s.wall_contacts[1].fn.data()};
    const Wall walls[2] = {s.walls[0], s.walls[1]};
    const double r0 = c.wc.r0;
    for (long e = blk * kElementBlock; e < end; ++e) {
      // the walls' force and moment, then the pairs': force and moment side by side (Record,
      // lanes.hpp), from +0
      Record sum = {};
      for (int w = 0; w < 2; ++w) {
        const double gap = walls[w].outward * (walls[w].z - u[e].z());
        // apart now and at the last step: the contact's stored state is zero and stays so
        if (gap >= r0 && fn_wall[w][e] == 0.0) continue;
        c.walls_ran[blk] = 1;
        sum += wall_contact(s, e, w, gap, w == 0 ? c.dz0 : c.dz1, c.wc, c.dt);
      }
      // each pair's record added whole, in ascending pair order, run by run of one side
      // (a loop per side: no test per pair); on the j side its force negated: -1 * f is
      // exact, so sum + -f is sum - f, bitwise
      for (int r = runs[e]; r < runs[e + 1]; ++r) {
        const int first = run_first[r], end_run = run_first[r + 1];
        if (run_side[r])
          for (int k = first; k < end_run; ++k) sum += kSideJ * load_record(&pair_force[entry[k]]);
        else
          for (int k = first; k < end_run; ++k) sum += load_record(&pair_force[entry[k]]);
      }
      force[e] = Vec3(sum[0], sum[1], sum[2]);
      moment[e] = Vec3(sum[4], sum[5], sum[6]);
    }
    // eq. (1), kLanes elements at a time (leapfrog.hpp), the block's last few one by one
    long e = blk * kElementBlock;
    for (; e + kLanes <= end; e += kLanes)
      leapfrog<LaneV>(E, s.schedule.u_at_search, e, c.dt_over_m0, c.dt_over_I0, c.dt, check);
    for (; e < end; ++e)
      leapfrog<Vec3>(E, s.schedule.u_at_search, e, c.dt_over_m0, c.dt_over_I0, c.dt, check);
    // held rotations: omega = 0 and phi(t + dt) = phi(t) (rotation_constraint.hpp)
    if (c.holds)
      for (e = blk * kElementBlock; e < end; ++e)
        if (s.rotation_held[e]) {
          E.omega[e] = Vec3::Zero();
          E.phi[e] = E.phi_prev[e];
        }
  });
#pragma omp critical
  {
    c.bad = c.bad || check.non_finite;
    c.moved2 = std::max(c.moved2, check.moved2);
  }
}

// 5-6, after the region: the break events in pair order, the ledger from the block sums in
// order, the walls moved, a non-finite value located, and the contact search when due
void finish_step(Step& c) {
  Simulation& s = c.s;
  const Elements& E = s.el;
  s.schedule.last_d_key = c.print_now;  // leapfrog made u_prev the u of this step
  std::sort(s.breaks.begin(), s.breaks.end(),
            [](const BreakEvent& a, const BreakEvent& b) { return a.pair < b.pair; });
  // The wall terms in element order. Where no wall law ran in a block of elements, the terms
  // are those of a contact apart, +-0, and adding a zero changes no sum (a sum that starts
  // at +0 is never -0): the block is passed over.
  static_assert(kBlock % kElementBlock == 0, "element blocks nest in the blocks of the sums");
  for (long b = 0; b < c.element_blocks; ++b) {
    if (!c.walls_ran[b]) continue;
    Partial& sum = c.elem_part[b * kElementBlock / kBlock];
    for (long e = b * kElementBlock; e < std::min(c.ne, (b + 1) * kElementBlock); ++e)
      for (const WallContacts& C : s.wall_contacts) {
        sum.wall_work += C.work[e];
        sum.viscous += C.viscous[e];
        sum.friction += C.friction[e];
      }
  }
  for (const auto* parts : {&c.pair_part, &c.elem_part})
    for (const Partial& q : *parts) {
      s.ledger.wall_work += q.wall_work;
      s.ledger.viscous += q.viscous;
      s.ledger.friction += q.friction;
      s.ledger.released += q.released;
    }
  s.walls[0].z += c.dz0;
  s.walls[1].z += c.dz1;
  ++s.step;

  if (c.bad && !s.non_finite.found) {
    for (long e = 0; e < c.ne; ++e) {
      const char* what = !E.force[e].allFinite()    ? "force"
                         : !E.moment[e].allFinite() ? "moment"
                         : !E.u[e].allFinite()      ? "position"
                                                    : nullptr;
      if (what) {
        s.non_finite = {true, s.step, static_cast<int>(e), what};
        break;
      }
    }
  }
  // the contact search by the displacement criterion (not on a state that holds NaN/inf)
  if (!s.non_finite.found && std::sqrt(c.moved2) > 0.5 * s.schedule.skin) search_contacts(s);
}

}  // namespace

// One step in the order written at the top of simulation.hpp. One parallel region: each
// thread's shares of the elements and of the pairs are contiguous and in step (pairs are in
// spatial order, ascending i), so the pair blocks a thread gets lie mostly among its own
// elements and little state moves between cores; a thread that finishes its share early
// takes blocks from the others' (Shares).
void advance(Simulation& s, StepPhases* phases) {
  Step c(s, phases);
#pragma omp parallel
  {
    const int thread = omp_get_thread_num(), threads = omp_get_num_threads();
    ThreadLaps lap{c, thread, c.called};
    lap(StepPhases::enter);
    c.pair_shares.init(thread, threads);
    c.element_shares.init(thread, threads);
    prepare_increments(c);  // (its loops' barriers also order the shares' init before use)
    lap(StepPhases::first_loops);
    std::vector<BreakEvent> mine;
    evaluate_pairs(c, thread, threads, mine);
    lap(StepPhases::pairs);
    merge_breaks(c, mine);
    lap(StepPhases::wait_pairs);
    integrate_elements(c, thread, threads);
    lap(StepPhases::elements);
    lap.add();
  }
  finish_step(c);
  if (phases) {
    phases->step += omp_get_wtime() - c.called;
    ++phases->steps;
  }
}

Strains strains(const Simulation& s) {
  const double gap = s.walls[1].z - s.walls[0].z;
  double zt = 0.0, zb = 0.0;
  for (int e : s.ref.top_layer) zt += s.el.u[e].z();
  for (int e : s.ref.bottom_layer) zb += s.el.u[e].z();
  const double layers = zt / s.ref.top_layer.size() - zb / s.ref.bottom_layer.size();
  return {(s.ref.gap0 - gap) / s.ref.gap0, (s.ref.layers0 - layers) / s.ref.layers0};
}

// The sums run in element and pair order. Terms that are exactly zero (a wall contact apart)
// are passed over: adding a zero changes no sum (a sum that starts at +0 is never -0).
Observation observe(const Simulation& s) {
  const Material& m = s.cfg.material;
  const PairConstants k(m);
  const Pairs& P = s.pairs;
  Observation o{};
  const Strains strain = strains(s);
  o.strain_wall_gap = strain.wall_gap;
  o.strain_end_layers = strain.end_layers;
  const double I0 = m.I0(), kw = s.cfg.walls.stiffness_factor;
  double max_phi2 = 0.0;  // the largest |phi|^2: sqrt of the largest is the largest |phi|
  for (std::size_t e = 0; e < s.el.size(); ++e) {
    o.force_top -= s.wall_contacts[1].f[e].z();
    o.force_bottom += s.wall_contacts[0].f[e].z();
    o.kinetic_translation += 0.5 * m.m0 * s.el.v[e].squaredNorm();
    o.kinetic_rotation += 0.5 * I0 * s.el.omega[e].squaredNorm();
    max_phi2 = std::max(max_phi2, s.el.phi[e].squaredNorm());
    for (const auto& C : s.wall_contacts)
      if (C.fn[e] != 0.0 || C.fs[e] != Vec3::Zero())
        o.elastic_stored += 0.5 * C.fn[e] * C.fn[e] / (kw * m.kn) +
                            0.5 * C.fs[e].squaredNorm() / (kw * m.ks);
  }
  o.max_rotation_deg = std::sqrt(max_phi2) * 180.0 / M_PI;
  for (std::size_t p = 0; p < P.size(); ++p) {  // counted without branches: after fracture
    const bool bonded = P.state[p] == PairState::bonded;  // the states are mixed at random
    o.intact_bonds += bonded;
    o.contacts += !bonded && P.fn[p] > 0.0;
  }
  // the pairs' energies kLanes at a time (bitwise each pair's own), added in pair order
  std::size_t p = 0;
  for (; p + kLanes <= P.size(); p += kLanes) {
    const LaneS energy = elastic_energy(load_lanes(&P.fn[p]), load_lanes(&P.fs[p]), k);
    for (int l = 0; l < kLanes; ++l) o.elastic_stored += energy[l];
  }
  for (; p < P.size(); ++p) o.elastic_stored += elastic_energy(P.fn[p], P.fs[p], k);
  return o;
}

}  // namespace rockdem
