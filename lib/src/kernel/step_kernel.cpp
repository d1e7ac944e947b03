// step_kernel.cpp: the step loop (simulation.hpp, "One step"), compiled once per CPU target
// (CMake: x86-64, x86-64-v3, x86-64-v4, or this machine's), each in the namespace
// ROCKDEM_KERNEL_NS with its own lane width (lanes.hpp); step_kernel.hpp picks one at run
// time. Every target does the same floating-point operations in the same order (no FMA
// contraction; sums in fixed blocks), so each gives the same bits. Nothing here is
// instantiated from the standard library or Eigen outside inlined code but what the kernel
// calls through step_kernel.hpp: a shared copy compiled for a wider target could otherwise be
// the one the linker keeps; and no global is initialised at start-up, which would run this
// target's instructions on every CPU (CMake checks the kernels' objects for both).
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "rockdem/kernel/lanes.hpp"
#include "rockdem/model/simulation.hpp"
#include "rockdem/kernel/step_kernel.hpp"
#include "rockdem/laws/bond_moment_law.hpp"
#include "rockdem/laws/leapfrog.hpp"
#include "rockdem/laws/pair_law.hpp"
#include "rockdem/laws/rotation_constraint.hpp"
#include "rockdem/laws/wall_law.hpp"

namespace rockdem {
inline namespace ROCKDEM_KERNEL_NS {
namespace {

// The blocks first .. end of a loop, shared out as OpenMP's static schedule does (each thread a
// contiguous share, so it works mostly on the elements it integrates), except that a thread
// done with its own share goes on with blocks from the back of the others': on a machine whose
// cores run at different speeds the fast one does not wait. Which thread computes a block
// changes no result.
class Shares {
 public:
  Shares(long first, long end) : first_(first), blocks_(end - first), share_(omp_get_max_threads()) {}
  // called by every thread of the team, then a barrier before any for_each()
  void init(int thread, int threads) {
    const auto cut = [&](int t) { return static_cast<std::uint64_t>(first_ + blocks_ * t / threads); };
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
  long first_, blocks_;
  std::vector<Share> share_;
};
constexpr long kPassChunks = 4;      // chunks of pairs per pass of the pair loop

// Word k of a position array (3 per element) weighted by 2k + 1, to be summed (mod 2^64, so
// in any order) into a fingerprint that changes whenever any one word changes (odd weights
// are invertible).
inline std::uint64_t word_print(const double* words, long k) {
  std::uint64_t b;
  std::memcpy(&b, words + k, sizeof b);
  return b * (2 * static_cast<std::uint64_t>(k) + 1);
}

// Element e on wall w (gap = outward (z_wall - z_e)): the wall law and its state; the wall's
// work booked on the element; returns its force, moment and dissipation as a record (lanes.hpp).
Record wall_contact(Simulation& s, long e, int w, double gap, double dzw,
                    const WallConstants& wc, double dt) {
  Elements& E = s.el;
  const Wall& W = s.walls[w];
  WallContacts& C = s.wall_contacts[w];
  const Vec3 du = E.u[e] - E.u_prev[e];
  const double dgap = W.outward * (dzw - du.z());
  const WallStep r = wall_law(gap, dgap, Vec3(0, 0, W.outward), du, s.schedule.dphi[e], C.fs[e], wc, dt);
  C.fn[e] = r.fn;
  C.fs[e] = r.fs;
  C.f[e] = r.force;
  E.wall_work[e] += r.force.z() * dzw;  // times the wall's displacement this step
  return record({r.force.x(), r.force.y(), r.force.z(), r.viscous, r.moment.x(), r.moment.y(),
                 r.moment.z(), r.friction});
}

// The break events of a chunk's first `count` slots (pairs pair[0 ..)), with the energy each
// released (booked on its element i after the step, advance())
void book_breaks(Simulation& s, const int* pair, int count, const PairResult<LaneV>& r,
                 std::vector<BreakEvent>& mine) {
  Pairs& P = s.pairs;
  if (any(r.broke))
    for (int l = 0; l < count; ++l)
      if (r.broke[l]) {
        const int p = pair[l];
        P.state[p] = PairState::broken;
        append_break(mine, {s.step, p, P.i[p], P.j[p], r.break_fn[l], r.break_fs[l],
                            P.cohesion[p], r.released[l]});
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

// The bond moments of a chunk's pairs (bond_moment_law.hpp): their dampers' work and the
// energy of those that broke added to the pair law's, the moments stored (bend, twist,
// bond_moment) at pairs p + at[l] (as in pair_chunk; the tail's last lanes repeat its last
// pair). Only where a lane held an intact bond at t - dt: the others' moments are zero and stay so.
inline void chunk_bond_moments(Pairs& P, long p, const int* at, const PairKinematics<LaneV>& k,
                               const PairSpins<LaneV>& spins, const LaneB& bonded,
                               PairResult<LaneV>& r, const PairConstants& pc, double dt,
                               int count) {
  if (!any(bonded)) return;
  LaneV bend;
  LaneS twist;
  for (int l = 0; l < kLanes; ++l) {
    const long q = p + at[std::min(l, count - 1)];
    set_lane(bend, l, P.bend[q]);
    twist[l] = P.twist[q];
  }
  const BondMoment<LaneV> m =
      bond_moment(k, spins.dphi_i, spins.dphi_j, bend, twist, bonded && !r.broke, r.broke, pc, dt);
  r.viscous = r.viscous + m.viscous;
  r.released = r.released + m.released;
  for (int l = 0; l < count; ++l) {
    const long q = p + at[l];
    P.bend[q] = lane(m.bend, l);
    P.twist[q] = m.twist[l];
    P.bond_moment[q] = lane(m.on_i, l);
  }
}

// The chunk's state is read and written in whole registers where its slots hold consecutive
// pairs (every chunk until bonds break), else pair by pair.
template <RotationSlip reading, bool consecutive, bool moments>
[[gnu::flatten]] void pair_chunk(Simulation& s, long q, const PairKinematics<LaneV>& k,
                                 const PairConstants& pc, double dt, std::vector<BreakEvent>& mine) {
  Pairs& P = s.pairs;
  const int *i = &s.schedule.eval_i[q], *j = &s.schedule.eval_j[q], *pair = &s.schedule.eval_pair[q];
  const long p = consecutive ? pair[0] : 0;  // lane l holds pair p + at[l]
  const int* at = consecutive ? kLaneIndex : pair;
  const LaneB bonded = mask_of([&](int l) { return P.state[p + at[l]] == PairState::bonded; });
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
  const PairSpins<LaneV> spins{gather_lanes(s.schedule.dphi.data(), i),
                               gather_lanes(s.schedule.dphi.data(), j)};
  PairResult<LaneV> r = pair_law(k, spins, {bonded, cohesion, fn, fs}, pc, reading, dt);
  if constexpr (moments) chunk_bond_moments(P, p, at, k, spins, bonded, r, pc, dt, kLanes);
  if constexpr (consecutive) {
    store_lanes(&P.fn[p], r.fn);
    store_lanes(&P.fs[p], r.fs);
  } else {
    scatter_lanes(P.fn.data(), pair, r.fn);
    scatter_lanes(P.fs.data(), pair, r.fs);
  }
  store_records(&P.force[p], at, r.f_on_i, r.viscous, r.moment, r.friction);
  book_breaks(s, pair, kLanes, r, mine);
}

// The last `count` < kLanes slots from q, lane by lane (the last lanes repeat a pair), with d'
// from u_prev.
template <RotationSlip reading, bool moments>
void pair_tail(Simulation& s, long q, int count, const PairConstants& pc, double dt,
               std::vector<BreakEvent>& mine) {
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
  const PairKinematics<LaneV> k = pair_kinematics(d, d_prev);
  PairResult<LaneV> r = pair_law(k, {dphi_i, dphi_j}, {bonded, cohesion, fn, fs}, pc, reading, dt);
  if constexpr (moments) chunk_bond_moments(P, 0, pair, k, {dphi_i, dphi_j}, bonded, r, pc, dt, count);
  for (int l = 0; l < count; ++l) {
    P.fn[pair[l]] = r.fn[l];
    P.fs[pair[l]] = lane(r.fs, l);
    P.force[pair[l]] = {lane(r.f_on_i, l), r.viscous[l], lane(r.moment, l), r.friction[l]};
  }
  book_breaks(s, pair, count, r, mine);
}

// What the threads of one step share: its constants, the kernels of the case's reading, the
// shares of work and what the threads report back.
struct Step {
  using Chunk = void (*)(Simulation&, long, const PairKinematics<LaneV>&, const PairConstants&,
                         double, std::vector<BreakEvent>&);
  using Tail = void (*)(Simulation&, long, int, const PairConstants&, double, std::vector<BreakEvent>&);
  Simulation& s;
  StepPhases* phases;
  double called;  // when advance() was called (for phases)
  PairConstants pc;
  WallConstants wc;
  bool moments;    // intact bonds carry a moment (model.rotation_constraint = "bond_moment")
  Chunk chunk[2];  // by chunk of slots not holding / holding consecutive pairs
  Tail tail;
  double dt, dz0, dz1, dt_over_m0, dt_over_I0;
  bool holds;  // some element's rotation may be held (model.rotation_constraint)
  // the laboratory's boundaries (MODEL.md, "The laboratory's tests"): the membrane's forces
  // (Simulation::membrane) added to the elements', or the end layers held by the platens
  // (Simulation::platen_held) and no wall contact
  bool membrane, platens_hold;
  long np, ne, integrated, tiles;  // slots (pairs evaluated), elements, those integrated (the
                                   // rest a halo), tiles (PairSchedule::tile_first)
  bool have_last_d;
  std::uint64_t print_prev = 0, print_now = 0;  // fingerprints of u_prev and u
  std::vector<Shares> pair_shares, element_shares;  // per tile: its blocks of slots, its element
                                                    // blocks (indices into tile_block)
  // per tile: its pair blocks not yet done, and per thread the break events it found in them
  // ([tile * threads + thread], written by that thread only, read once the tile's pairs are done)
  std::vector<std::atomic<long>> pairs_left;
  std::vector<std::vector<BreakEvent>> breaks;
  // the tiles before `ready.tiles` have all their pairs done and their breaks' rotations held
  // or released: their elements may be integrated (advanced in tile order, under `ready_lock`)
  ReadyTiles ready;
  omp_lock_t ready_lock;
  bool bad = false;             // a thread met a non-finite value
  double moved2 = 0.0;          // largest squared displacement since the last contact search

  // the readings are constants inside the kernel, so their branches fold away
  template <bool consecutive, bool m>
  static Chunk chunk_for(RotationSlip r) {
    return r == RotationSlip::contact_point   ? pair_chunk<RotationSlip::contact_point, consecutive, m>
           : r == RotationSlip::unbonded_only ? pair_chunk<RotationSlip::unbonded_only, consecutive, m>
                                              : pair_chunk<RotationSlip::relative_rotation, consecutive, m>;
  }
  template <bool consecutive>
  static Chunk chunk_for(RotationSlip r, bool m) {
    return m ? chunk_for<consecutive, true>(r) : chunk_for<consecutive, false>(r);
  }
  template <bool m>
  static Tail tail_for(RotationSlip r) {
    return r == RotationSlip::contact_point   ? pair_tail<RotationSlip::contact_point, m>
           : r == RotationSlip::unbonded_only ? pair_tail<RotationSlip::unbonded_only, m>
                                              : pair_tail<RotationSlip::relative_rotation, m>;
  }
  static Tail tail_for(RotationSlip r, bool m) { return m ? tail_for<true>(r) : tail_for<false>(r); }
  Step(Simulation& sim, StepPhases* ph)
      : s(sim), phases(ph), called(ph ? omp_get_wtime() : 0.0), pc(sim.cfg.material),
        wc(sim.cfg.material, sim.cfg.walls),
        moments(holds_bond_moments(sim.cfg.model)),
        chunk{chunk_for<false>(sim.cfg.model.rotation_slip, moments),
              chunk_for<true>(sim.cfg.model.rotation_slip, moments)},
        tail(tail_for(sim.cfg.model.rotation_slip, moments)), dt(sim.cfg.loading.dt),
        dz0(platens_move(sim) ? sim.walls[0].vz * dt : 0.0), dz1(platens_move(sim) ? sim.walls[1].vz * dt : 0.0),
        dt_over_m0(dt / sim.cfg.material.m0), dt_over_I0(dt / sim.cfg.material.I0()),
        holds(sim.cfg.model.rotation_constraint != RotationConstraint::none && !moments),
        membrane(!sim.membrane.empty()), platens_hold(!sim.platen_held.empty()),
        np(static_cast<long>(sim.schedule.eval_pair.size())), ne(static_cast<long>(sim.el.size())),
        integrated(static_cast<long>(sim.integrated())),
        tiles(static_cast<long>(sim.schedule.tile_first.size()) - 1), pairs_left(tiles),
        breaks(tiles * omp_get_max_threads()) {
    if (moments && !sim.pairs.moments)  // the reading changed after the pairs were made
      throw std::logic_error("the pairs hold no bond moments: model.rotation_constraint = "
                             "\"bond_moment\" was set after the simulation was made");
    const long blocks = blocks_of(np), per_tile = sim.schedule.tile_blocks;
    pair_shares.reserve(tiles);
    element_shares.reserve(tiles);
    for (long t = 0; t < tiles; ++t) {
      const long first = std::min(blocks, t * per_tile), end = std::min(blocks, (t + 1) * per_tile);
      pair_shares.emplace_back(first, end);
      element_shares.emplace_back(sim.schedule.tile_first[t], sim.schedule.tile_first[t + 1]);
      pairs_left[t].store(end - first);
    }
    omp_init_lock(&ready_lock);
    long none = 0;  // leading tiles without pairs (a step without pairs has one)
    while (none < tiles && pairs_left[none].load() == 0) ++none;
    ready.tiles.store(none);
    // d' from the last step's d where u_prev is still the u that step saw (the print of u is
    // the next step's key), else from u_prev; the full chunks are the first np - np % kLanes slots
    static_assert(kBlock % kLanes == 0, "only the last chunk of pairs may be short");
    have_last_d = prepare_step_scratch(s, phases, kLanes);
  }
  ~Step() { omp_destroy_lock(&ready_lock); }
  Step(const Step&) = delete;
  Step& operator=(const Step&) = delete;
};

// Each thread's time in each part of the step, when asked for (StepPhases), kept by the
// thread and added to the step's record at the end (the threads' entries share cache lines).
struct ThreadLaps {
  const Step& shared;
  int thread;
  double start;
  std::array<double, StepPhases::count> laps{};
  void operator()(StepPhases::Phase phase) {
    if (!shared.phases) return;
    const double now = omp_get_wtime();
    laps[phase] += now - start;
    start = now;
  }
  void add() const {
    if (shared.phases)
      for (int k = 0; k < StepPhases::count; ++k) shared.phases->thread[thread][k] += laps[k];
  }
};

// The phases of a step run by every thread of the step's parallel region, in this order.

// 0. the fingerprints of u_prev and u (sums mod 2^64: the same in any order), the rotation
// increments dphi, and d' of the pairs where the last step's d cannot be reused
void prepare_increments(Step& shared) {
  Simulation& s = shared.s;
  const Elements& E = s.el;
  std::uint64_t print_prev = 0, print_now = 0;
#pragma omp for schedule(static) nowait
  for (long k = 0; k < 3 * shared.ne; ++k) {
    print_prev += word_print(reinterpret_cast<const double*>(E.u_prev.data()), k);
    print_now += word_print(reinterpret_cast<const double*>(E.u.data()), k);
  }
#pragma omp atomic
  shared.print_prev += print_prev;
#pragma omp atomic
  shared.print_now += print_now;
#pragma omp for schedule(static)
  for (long e = 0; e < shared.ne; ++e) s.schedule.dphi[e] = E.phi[e] - E.phi_prev[e];
  // (after the loop's barrier every thread sees both prints)
  if (!shared.have_last_d || shared.print_prev != s.schedule.last_d_key) {
    const long full = shared.np - shared.np % kLanes;
#pragma omp for schedule(static)
    for (long q = 0; q < full; q += kLanes)
      store_components(&s.schedule.last_d[3 * q],
                       gather_lanes(E.u_prev.data(), &s.schedule.eval_j[q]) -
                           gather_lanes(E.u_prev.data(), &s.schedule.eval_i[q]));
  }
}

// The tiles whose pairs are all done, in order from `ready`: the bond counts of the elements
// of the bonds that broke in them, and whether their rotations are held (those elements are
// integrated in that tile or a later one); then their elements may move.
void advance_ready(Step& shared, int threads) {
  omp_set_lock(&shared.ready_lock);
  Simulation& s = shared.s;
  long t = shared.ready.tiles.load();
  for (; t < shared.tiles && shared.pairs_left[t].load() == 0; ++t)
    if (shared.holds)
      for (int th = 0; th < threads; ++th)
        for (const BreakEvent& b : shared.breaks[t * threads + th])
          for (int e : {b.i, b.j}) {
            --s.bonds_intact_of[e];
            ++s.bonds_broken_of[e];
            s.rotation_held[e] =
                rotation_held(s.cfg.model.rotation_constraint, s.bonds_intact_of[e], s.bonds_broken_of[e]);
          }
  publish_ready(shared.ready, t);
  omp_unset_lock(&shared.ready_lock);
}

// Until tile t is ready: a spin of some tens of microseconds (another thread is finishing its
// last pair block), then asleep until advance_ready() wakes it (that thread has been stopped by
// the system), as OpenMP's barriers wait
void wait_ready(Step& shared, long t) {
  for (int spin = 0; spin < (1 << 14); ++spin) {
    if (shared.ready.tiles.load() > t) return;
#if defined(__x86_64__)
    __builtin_ia32_pause();
#elif defined(__aarch64__)
    __asm__ volatile("yield");
#endif
  }
  wait_for_tile(shared.ready, t);
}

// 1. tile t's pairs, kLanes at a time through pair_law<LaneV> (pair_law.hpp, lanes.hpp): the
// blocks this thread takes, each counted done; the thread that finishes the tile's last one
// makes the tiles that are now done ready
void evaluate_pairs(Step& shared, long t, int thread, int threads) {
  Simulation& s = shared.s;
  std::vector<BreakEvent>& mine = shared.breaks[t * threads + thread];
  shared.pair_shares[t].for_each(thread, threads, [&](long blk) {
    const long end = std::min(shared.np, (blk + 1) * kBlock);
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
        shared.chunk[s.schedule.eval_consecutive[at / kLanes] != 0](s, at, k[ch], shared.pc, shared.dt, mine);
      }
    }
    q += full * kLanes;
    if (q < end) shared.tail(s, q, static_cast<int>(end - q), shared.pc, shared.dt, mine);
    if (shared.pairs_left[t].fetch_sub(1) == 1) advance_ready(shared, threads);
  });
}

// 2-4. tile t's element blocks: walls, gather, integrate; the energy terms of the element's
// walls and of the pairs it is i of booked on it
void integrate_elements(Step& shared, long t, int thread, int threads, LeapfrogCheck& check) {
  Simulation& s = shared.s;
  Elements& E = s.el;
  const Pairs& P = s.pairs;
  shared.element_shares[t].for_each(thread, threads, [&](long at) {
    const long blk = s.schedule.tile_block[at];
    const long end = std::min(shared.integrated, (blk + 1) * kElementBlock);
    // the loop's arrays and constants in locals: a store in a wall law could alias the
    // Simulation's members, which would be reloaded for every element
    const int* runs = s.schedule.gather_run_start.data();
    const int* run_first = s.schedule.gather_run_first.data();
    const char* run_side = s.schedule.gather_run_side.data();
    const int* entry = s.schedule.gather_pair.data();
    const PairForce* pair_force = P.force.data();
    const Vec3* u = E.u.data();
    Vec3 *force = E.force.data(), *moment = E.moment.data();
    double *viscous = E.viscous.data(), *friction = E.friction.data();
    const double* fn_wall[2] = {s.wall_contacts[0].fn.data(), s.wall_contacts[1].fn.data()};
    const Wall walls[2] = {s.walls[0], s.walls[1]};
    const double r0 = shared.wc.r0;
    // the factor on a pair's record in the gather where the element is j of the pair: the force
    // negated, the moment as it is (the same on both, eq. 19), the energy terms to zero (they
    // are booked on i); element i adds the record as it is. A local, not a global: a global's
    // initialiser would run at start-up on every CPU, with this kernel's instructions.
    const Record side_j = record({-1, -1, -1, 0, 1, 1, 1, 0});
    for (long e = blk * kElementBlock; e < end; ++e) {
      // the walls' force and moment, then the pairs': force and moment side by side (Record,
      // lanes.hpp), from +0
      Record sum{};
      for (int w = 0; w < (shared.platens_hold ? 0 : 2); ++w) {
        const double gap = walls[w].outward * (walls[w].z - u[e].z());
        // apart now and at the last step: the contact's stored state is zero and stays so
        if (gap >= r0 && fn_wall[w][e] == 0.0) continue;
        sum += wall_contact(s, e, w, gap, w == 0 ? shared.dz0 : shared.dz1, shared.wc, shared.dt);
      }
      // each pair's record added whole, in ascending pair order, run by run of one side
      // (a loop per side: no test per pair); on the j side its force negated: -1 * f is
      // exact, so sum + -f is sum - f, bitwise, and its energy terms +-0, which change no sum
      // (a sum that starts at +0 is never -0)
      for (int r = runs[e]; r < runs[e + 1]; ++r) {
        const int first = run_first[r], end_run = run_first[r + 1];
        if (run_side[r])
          for (int k = first; k < end_run; ++k) sum += side_j * load_record(&pair_force[entry[k]]);
        else
          for (int k = first; k < end_run; ++k) sum += load_record(&pair_force[entry[k]]);
      }
      force[e] = Vec3(sum[0], sum[1], sum[2]);
      if (shared.membrane) force[e] += s.membrane[e];
      moment[e] = Vec3(sum[4], sum[5], sum[6]);
      if (shared.moments)  // the bond moments, in the same order: +on_i on the i side, minus on j
        for (int r = runs[e]; r < runs[e + 1]; ++r)
          for (int k = run_first[r]; k < run_first[r + 1]; ++k)
            moment[e] += run_side[r] ? Vec3(-P.bond_moment[entry[k]]) : P.bond_moment[entry[k]];
      viscous[e] += sum[3];
      friction[e] += sum[7];
    }
    // eq. (1), kLanes elements at a time (leapfrog.hpp), the block's last few one by one
    long e = blk * kElementBlock;
    for (; e + kLanes <= end; e += kLanes)
      leapfrog<LaneV>(E, s.schedule.u_at_search, e, shared.dt_over_m0, shared.dt_over_I0, shared.dt, check);
    for (; e < end; ++e)
      leapfrog<Vec3>(E, s.schedule.u_at_search, e, shared.dt_over_m0, shared.dt_over_I0, shared.dt, check);
    // held rotations: omega = 0 and phi(t + dt) = phi(t) (rotation_constraint.hpp)
    if (shared.holds)
      for (e = blk * kElementBlock; e < end; ++e)
        if (s.rotation_held[e]) {
          E.omega[e] = Vec3::Zero();
          E.phi[e] = E.phi_prev[e];
        }
    // the membrane's work over the step, booked as the walls' (its force at t times du)
    if (shared.membrane)
      for (e = blk * kElementBlock; e < end; ++e) E.wall_work[e] += s.membrane[e].dot(E.u[e] - E.u_prev[e]);
    // an end layer held by its platen moves with it, without turning; the platen's force is
    // the one that keeps it so, -F of its pairs (the layer does not accelerate), and its work
    if (shared.platens_hold)
      for (e = blk * kElementBlock; e < end; ++e)
        if (s.platen_held[e]) {
          const int w = s.platen_held[e] - 1;
          const double dz = w == 0 ? shared.dz0 : shared.dz1;
          E.u[e] = E.u_prev[e] + Vec3(0.0, 0.0, dz);
          E.v[e] = Vec3(0.0, 0.0, dz / shared.dt);
          E.omega[e] = Vec3::Zero();
          E.phi[e] = E.phi_prev[e];
          E.wall_work[e] -= E.force[e].z() * dz;
        }
  });
}

// The thread's break events into the step's list (sorted by pair after the region) and what
// its leapfrog checks found
void merge_results(Step& shared, int thread, int threads, const LeapfrogCheck& check) {
#pragma omp critical
  {
    for (long t = 0; t < shared.tiles; ++t) append_breaks(shared.s.breaks, shared.breaks[t * threads + thread]);
    shared.bad = shared.bad || check.non_finite;
    shared.moved2 = std::max(shared.moved2, check.moved2);
  }
}

// 5, after the region: the walls moved (advance() puts the break events in pair order, books
// their released energy, locates a non-finite value and searches contacts)
void finish_step(Step& shared) {
  Simulation& s = shared.s;
  s.schedule.last_d_key = shared.print_now;  // leapfrog made u_prev the u of this step
  s.walls[0].z += shared.dz0;
  s.walls[1].z += shared.dz1;
  ++s.step;
}

// One step in the order written at the top of simulation.hpp, tile by tile. One parallel
// region: each thread's shares of a tile's pairs and elements are contiguous and in step (slots
// follow the elements), so the pair blocks a thread gets lie mostly among its own elements and
// little state moves between cores; a thread that finishes its share early takes blocks from
// the others' (Shares). No barrier between tiles: a thread integrates the next tile's elements
// as soon as that tile's pairs are all done, and until then evaluates the pairs of the tiles
// after it (which touch none of its elements), so a thread that the system stops for a while
// holds up the others only once it holds the last pairs of the tile they integrate next.
StepEnd step(Simulation& s, StepPhases* phases) {
  Step shared(s, phases);
#pragma omp parallel
  {
    const int thread = omp_get_thread_num(), threads = omp_get_num_threads();
    ThreadLaps lap{shared, thread, shared.called};
    lap(StepPhases::enter);
    for (long t = 0; t < shared.tiles; ++t) {
      shared.pair_shares[t].init(thread, threads);
      shared.element_shares[t].init(thread, threads);
    }
    prepare_increments(shared);  // (its loops' barriers also order the shares' init before use)
    lap(StepPhases::first_loops);
    LeapfrogCheck check;
    long pairs_at = 0, elements_at = 0;  // the next tile this thread takes pairs, elements from
    while (elements_at < shared.tiles) {
      if (shared.ready.tiles.load() > elements_at) {
        integrate_elements(shared, elements_at++, thread, threads, check);
        lap(StepPhases::elements);
      } else if (pairs_at < shared.tiles) {
        evaluate_pairs(shared, pairs_at++, thread, threads);
        lap(StepPhases::pairs);
      } else {
        wait_ready(shared, elements_at);
        lap(StepPhases::wait_pairs);
      }
    }
    merge_results(shared, thread, threads, check);
    lap.add();
  }
  finish_step(shared);
  return {shared.bad, shared.moved2};
}

// the elastic energies of pairs first .. end whose element i is below `integrated`, kLanes at
// a time (bitwise each pair's own); zeros (pairs apart) change no sum and are passed over
void add_pair_energies(const Pairs& P, const PairConstants& pc, bool moments, std::size_t integrated,
                       std::size_t first, std::size_t end, ExactSum& sum) {
  const auto add = [&](std::size_t p, double energy) {
    if (energy != 0.0 && static_cast<std::size_t>(P.i[p]) < integrated) sum.add(energy);
  };
  std::size_t p = first;
  for (; p + kLanes <= end; p += kLanes) {
    const LaneS energy = elastic_energy(load_lanes(&P.fn[p]), load_lanes(&P.fs[p]), pc);
    for (int l = 0; l < kLanes; ++l) add(p + l, energy[l]);
  }
  for (; p < end; ++p) add(p, elastic_energy(P.fn[p], P.fs[p], pc));
  if (moments)  // the bond moments' energy (bond_moment_law.hpp), a term of its own per pair
    for (p = first; p < end; ++p) add(p, moment_energy(P.bend[p], P.twist[p], pc));
}

bool runs_here() { return ROCKDEM_KERNEL_RUNS_HERE; }

}  // namespace

LaneRates lane_rates(double seconds);  // lane_rates.cpp
double triad_rate(double* a, const double* b, const double* c, long n, double seconds);
}  // inline namespace ROCKDEM_KERNEL_NS

extern const StepKernel ROCKDEM_KERNEL_SYMBOL;
const StepKernel ROCKDEM_KERNEL_SYMBOL{ROCKDEM_KERNEL_TARGET, kLanes, runs_here, step, add_pair_energies,
                                       lane_rates, triad_rate};

}  // namespace rockdem
