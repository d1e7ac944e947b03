#include "rockdem/parallel/mpi/distributed_run.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <tuple>
#include <type_traits>

#include "rockdem/io/checkpoint.hpp"
#include "rockdem/io/state_fields.hpp"
#include "rockdem/driver/driver.hpp"
#include "rockdem/model/contact_search.hpp"
#include "rockdem/parallel/mpi/collectives.hpp"
#include "rockdem/parallel/mpi/halo_exchange.hpp"
#include "rockdem/parallel/part.hpp"

namespace rockdem {

namespace {

using Triple = std::array<double, 3>;
Triple put(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 get(const Triple& t) { return {t[0], t[1], t[2]}; }

// An own element's whole state, as it moves to another process or to the whole on process 0:
// every field of its element and its wall contacts (state.hpp), as bytes
constexpr std::size_t kElementBytes = packed_bytes(kElementFields, kEveryField);
constexpr std::size_t kWallContactBytes = packed_bytes(kWallContactFields, kEveryField);
struct ElementRecord {
  int id;  // its number in the whole
  Triple u_at_search;
  std::array<char, kElementBytes> element;
  std::array<char, kWallContactBytes> wall[2];
};

// A pair's state, known by its elements' numbers in the whole (a contact has no number of its own
// outside the whole: process 0 numbers the contacts when it puts the whole together): every
// field but its elements, as bytes
constexpr std::size_t kPairBytes = packed_bytes(kPairFields, kButEnds);
struct PairRecord {
  int bond;  // the t = 0 bond's index, or -1: a contact
  int i, j;  // its elements' numbers in the whole, i the lower
  char evaluated;  // among the pairs evaluated until the next search
  std::array<char, kPairBytes> fields;
};
// the whole's pair order: the bonds by index, then the contacts by (i, j)
bool in_pair_order(const PairRecord& a, const PairRecord& b) {
  return std::make_tuple(a.bond < 0, a.bond, a.i, a.j) < std::make_tuple(b.bond < 0, b.bond, b.i, b.j);
}
bool same_pair(const PairRecord& a, const PairRecord& b) { return a.bond == b.bond && a.i == b.i && a.j == b.j; }

// What a part keeps of another's element in its halo: what the step reads of it (the halo
// fields, state.hpp), and its place among the owner's elements
constexpr std::size_t kHaloBytes = packed_bytes(kElementFields, kHaloFields);
struct HaloRecord {
  int id, at;
  std::array<char, kHaloBytes> fields;
};

// A break event numbered as in the whole, with its bond's midpoint at the start of the step
struct BreakWire {
  BreakEvent event;
  Triple mid;
};


// A part as bytes, sent by process 0 to the process that steps it: every field of a
// Part but the case (each process has it) and what rebuild_pair_lists() makes; one list
// of fields (part_fields) for both ways.
struct Packer {
  std::vector<char> bytes;
  template <class T>
  void pod(const T& x) {
    static_assert(std::is_trivially_copyable_v<T>, "raw bytes only");
    const char* b = reinterpret_cast<const char*>(&x);
    bytes.insert(bytes.end(), b, b + sizeof x);
  }
  template <class T, class A>
  void vec(const std::vector<T, A>& v) {  // (Vec3, PairForce, pairs of int: plain doubles and ints)
    pod(static_cast<std::uint64_t>(v.size()));
    const char* b = reinterpret_cast<const char*>(v.data());
    bytes.insert(bytes.end(), b, b + sizeof(T) * v.size());
  }
  void set(const std::vector<int>& v) { vec(v); }  // (in the order it has)
};
struct Unpacker {
  const std::vector<char>& bytes;
  std::size_t at = 0;
  template <class T>
  void pod(T& x) {
    std::memcpy(&x, bytes.data() + at, sizeof x);
    at += sizeof x;
  }
  template <class T, class A>
  void vec(std::vector<T, A>& v) {
    std::uint64_t n = 0;
    pod(n);
    v.resize(n);
    std::memcpy(static_cast<void*>(v.data()), bytes.data() + at, sizeof(T) * n);
    at += sizeof(T) * n;
  }
  void set(std::vector<int>& v) { vec(v); }
};
template <class IO, class P>  // P: Part or const Part
void part_fields(IO& io, P& part) {
  auto& s = part.sim;
  state_fields(io, s);  // the checkpoint's, then what a part holds beyond them
  result_fields(io, s);
  io.pod(s.halo_begin);
  io.pod(s.pairs.bonds_initial);
  io.vec(part.element);
  io.vec(part.pair);
  io.vec(part.halo_from);
}

// Bytes from process 0 to `to`, in messages of at most 1 GiB (MPI counts are int)
constexpr int kPartTag = 23;
constexpr std::uint64_t kPiece = 1ULL << 30;
void send_bytes(const std::vector<char>& b, int to, MPI_Comm comm) {
  const std::uint64_t n = b.size();
  MPI_Send(&n, 1, MPI_UINT64_T, to, kPartTag, comm);
  for (std::uint64_t at = 0; at < n; at += kPiece)
    MPI_Send(b.data() + at, static_cast<int>(std::min(kPiece, n - at)), MPI_BYTE, to, kPartTag, comm);
}
std::vector<char> received_bytes(MPI_Comm comm) {
  std::uint64_t n = 0;
  MPI_Recv(&n, 1, MPI_UINT64_T, 0, kPartTag, comm, MPI_STATUS_IGNORE);
  std::vector<char> b(n);
  for (std::uint64_t at = 0; at < n; at += kPiece)
    MPI_Recv(b.data() + at, static_cast<int>(std::min(kPiece, n - at)), MPI_BYTE, 0, kPartTag, comm, MPI_STATUS_IGNORE);
  return b;
}

// Process 0's reference geometry on every process
void share_reference(Reference& ref, MPI_Comm comm) {
  double v[4] = {ref.gap0, ref.layers0, ref.area_envelope, ref.area_centres};
  MPI_Bcast(v, 4, MPI_DOUBLE, 0, comm);
  ref.gap0 = v[0], ref.layers0 = v[1], ref.area_envelope = v[2], ref.area_centres = v[3];
  for (std::vector<int>* layer : {&ref.top_layer, &ref.bottom_layer}) {
    long n = static_cast<long>(layer->size());
    MPI_Bcast(&n, 1, MPI_LONG, 0, comm);
    layer->resize(n);
    MPI_Bcast(layer->data(), static_cast<int>(n), MPI_INT, 0, comm);
  }
}

// The sums of observe() and the tests of a step over the processes of `comm`: the exact sums'
// carried digits and the counts added as integers, the terms in element order summed on
// process 0 and sent to all
class ProcessReducer final : public Reducer {
 public:
  explicit ProcessReducer(MPI_Comm comm) : comm_(comm) {}
  void add_up(StateSums& state, LedgerSums& ledger) const override {
    ExactSum* sums[] = {&state.kinetic_translation, &state.kinetic_rotation, &state.elastic_stored,
                        &ledger.wall_work, &ledger.viscous, &ledger.friction, &ledger.released};
    // the carried digits, the specials counted by kind, and the counts: integer sums, exact
    std::vector<std::int64_t> v;
    for (const ExactSum* x : sums) {
      const ExactSum::Digits d = x->carried();
      v.insert(v.end(), d.begin(), d.end());
      for (std::uint32_t bit : {ExactSum::nan, ExactSum::plus_inf, ExactSum::minus_inf})
        v.push_back((x->specials() & bit) != 0);
    }
    v.push_back(state.intact_bonds);
    v.push_back(state.contacts);
    MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_INT64_T, MPI_SUM, comm_);
    const std::int64_t* at = v.data();
    for (ExactSum* x : sums) {
      ExactSum::Digits d;
      std::copy(at, at + ExactSum::kDigits, d.begin());
      at += ExactSum::kDigits;
      std::uint32_t specials = 0;
      for (std::uint32_t bit : {ExactSum::nan, ExactSum::plus_inf, ExactSum::minus_inf}) specials |= *at++ > 0 ? bit : 0;
      *x = ExactSum::from_carried(d, specials);
    }
    state.intact_bonds = at[0];
    state.contacts = at[1];
    double max_phi2 = 0.0;
    MPI_Allreduce(&state.max_phi2, &max_phi2, 1, MPI_DOUBLE, MPI_MAX, comm_);
    state.max_phi2 = max_phi2;
  }
  OrderedSums in_order(std::vector<OrderedTerm> terms) const override {
    int rank = 0;
    MPI_Comm_rank(comm_, &rank);
    std::vector<OrderedTerm> all = gathered(terms, comm_);
    std::sort(all.begin(), all.end(), [](const OrderedTerm& a, const OrderedTerm& b) { return a.key < b.key; });
    OrderedSums o = rank == 0 ? sum_in_order(all) : OrderedSums{};
    double v[4] = {o.top_z, o.bottom_z, o.force_top, o.force_bottom};
    MPI_Bcast(v, 4, MPI_DOUBLE, 0, comm_);
    return {v[0], v[1], v[2], v[3]};
  }
  long least(long value) const override {
    long first = value;
    MPI_Allreduce(&value, &first, 1, MPI_LONG, MPI_MIN, comm_);
    return first;
  }

 private:
  MPI_Comm comm_;
};

// The case's decomposition over the processes of `comm`; a laboratory's test refused on more
// than one (the membrane and the held layers are the whole's)
Decomposition process_decomposition(const CaseConfig& cfg, MPI_Comm comm) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  if (size > 1 && cfg.loading.test != LabTest::compression)
    throw RunRefused(std::string("loading.test = \"") + to_string(cfg.loading.test) +
                     "\" runs on one process (every process refuses it before the folder is touched)");
  return case_decomposition(cfg, size);
}

class DistributedStepper final : public Stepper {
 public:
  // `whole`: the state, on process 0 (elsewhere unused), dropped once the parts are made, its
  // geometry sent to every process; `bonds`: the t = 0 bonds, on every process
  DistributedStepper(const CaseConfig& cfg, Simulation whole, long bonds, const Decomposition& d, MPI_Comm comm)
      : cfg_(cfg), whole_(std::move(whole)), ref_(whole_.ref), bonds_(bonds), d_(d), comm_(comm), reduce_(comm) {
    share_reference(ref_, comm_);
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
    std::sort(ref_.top_layer.begin(), ref_.top_layer.end());
    std::sort(ref_.bottom_layer.begin(), ref_.bottom_layer.end());
    take_part();
    whole_ = Simulation{};
  }
  bool writes() const override { return rank_ == 0; }
  long step() const override { return part_.sim.step; }
  double nominal_strain() const override { return part_.sim.nominal_strain(); }
  const Reference& reference() const override { return ref_; }

  // the part's step; then, agreed in one reduction, the search test, a non-finite value, the
  // requests and whether any bond broke; the halo; the search when due
  StepOutcome advance(int request) override {
    if (whole_.el.size() > 0) whole_ = Simulation{};  // the whole last put together: written by now
    Simulation& s = part_.sim;
    Laps lap(timing_);
    const double moved2 = advance_without_search(s);
    lap(&StepTimes::compute);
    long own_breaks = 0;  // each break reported by the owner of its element i
    for (const BreakEvent& b : s.breaks) own_breaks += static_cast<std::size_t>(b.i) < s.halo_begin;
    const double mine[4] = {moved2, s.non_finite.found ? 1.0 : 0.0, static_cast<double>(request),
                            static_cast<double>(own_breaks)};
    double all[4];
    MPI_Allreduce(mine, all, 4, MPI_DOUBLE, MPI_MAX, comm_);  // maxima: the same in any order
    lap(&StepTimes::wait);
    exchange_halo(part_, halo_exchange_);
    lap(&StepTimes::exchange);
    breaks_.clear();
    for (const BreakEvent& b : s.breaks)
      if (static_cast<std::size_t>(b.i) < s.halo_begin) {
        BreakWire w{b, put(0.5 * (s.el.u_prev[b.i] + s.el.u_prev[b.j]))};  // the halo's u_prev is now
        w.event.pair = part_.pair[b.pair];                                 // the owner's
        w.event.i = part_.element[b.i];
        w.event.j = part_.element[b.j];
        breaks_.push_back(w);
      }
    StepOutcome out;
    out.request = static_cast<int>(all[2]);
    if (all[3] > 0.0) MPI_Allreduce(&own_breaks, &out.breaks, 1, MPI_LONG, MPI_SUM, comm_);
    if (all[1] > 0.0) out.non_finite = first_non_finite(s, &part_.element, reduce_);
    else if (search_due(s, all[0])) search();
    lap(&StepTimes::search);
    return out;
  }

  // time the steps' parts into `t` from now on
  void time_into(StepTimes* t) { timing_ = t; }
  const Part& part() const { return part_; }

  // The contact search, each process over its part (when a step finds it due; collective), in
  // three phases: the migrants to their new owners, the halo made again, the search over the
  // part's elements (MODEL.md, "Processes")
  void search() {
    moved_ = 0;
    Arrivals own = migrate();
    const std::vector<HaloRecord> halo = make_halo(own);
    part_ = searched_part(own, halo);
    settle_part();
  }
  // bytes the last search brought to this process or sent from it
  std::uint64_t search_bytes() const { return moved_; }

  CurveRow row() override {
    const Observed now = observe(part_.sim, observed_, reduce_);
    return {part_.sim.step, now.o, now.l};
  }

  std::vector<BreakRecord> breaks(Strains& at) override {
    at = strains(part_.sim, observed_, reduce_);
    std::vector<BreakWire> all = gathered(breaks_, comm_);
    std::sort(all.begin(), all.end(), [](const BreakWire& a, const BreakWire& b) { return a.event.pair < b.event.pair; });
    std::vector<BreakRecord> out;
    for (const BreakWire& w : all) out.push_back({w.event, get(w.mid)});
    return out;
  }

  const Simulation& whole() override {
    gather_whole();
    return whole_;
  }

  int agree(int value) override {
    int all = value;
    MPI_Allreduce(&value, &all, 1, MPI_INT, MPI_MAX, comm_);
    return all;
  }

 private:
  // Each process's part of the whole, made by process 0 and sent to it, and the owner of every
  // element on every process
  void take_part() {
    std::vector<int> owners;
    if (rank_ == 0) {
      const std::vector<PartLists> lists = part_lists(whole_, d_);
      for (int r = 1; r < size_; ++r) {
        Part theirs = part_of(whole_, lists[r]);
        Packer p;
        part_fields(p, theirs);
        send_bytes(p.bytes, r, comm_);
      }
      part_ = part_of(whole_, lists[0]);
      owners.assign(whole_.el.size(), 0);
      for (int r = 0; r < size_; ++r)
        for (std::size_t k = 0; k < lists[r].owned; ++k) owners[lists[r].element[k]] = r;
    } else {
      const std::vector<char> bytes = received_bytes(comm_);
      Unpacker u{bytes};
      part_ = Part{};
      part_.sim.cfg = cfg_;  // (state_fields reads the bond moments under their reading)
      part_fields(u, part_);
      blank_fields_not_read(part_.sim, true);
    }
    long n = static_cast<long>(owners.size());
    MPI_Bcast(&n, 1, MPI_LONG, 0, comm_);
    owners.resize(n);
    MPI_Bcast(owners.data(), static_cast<int>(n), MPI_INT, 0, comm_);
    owner_of_ = std::move(owners);
    rebuild_pair_lists(part_.sim);
    settle_part();
  }

  // The own elements' places in the end layers and the halo's messages, for a new part
  void settle_part() {
    observed_ = observed_elements(part_.sim, ref_, &part_.element);
    halo_exchange_ = plan_halo_exchange(part_, comm_);
  }

  // What a process owns after the migration: its elements' records and the pairs they are in,
  // in the whole's order, and the elements' numbers in the whole
  struct Arrivals {
    std::vector<ElementRecord> elements;
    std::vector<PairRecord> pairs;
    std::vector<int> ids;
  };
  // Own elements that left the brick, with every pair of theirs, sent to their new owners (each
  // process's table of owners told); what stays and what arrives, in the whole's order
  Arrivals migrate() {
    const Simulation& s = part_.sim;
    const std::size_t own = s.halo_begin;
    // where each own element goes; what it takes there
    std::vector<int> dest(own);
    std::vector<ElementRecord> mine_e;
    std::vector<std::vector<ElementRecord>> out_e(size_);
    std::vector<std::array<int, 2>> moves;  // (element, its new owner)
    for (std::size_t k = 0; k < own; ++k) {
      dest[k] = d_.owner(s.el.u[k]);
      (dest[k] == rank_ ? mine_e : out_e[dest[k]]).push_back(element_record(k));
      if (dest[k] != rank_) moves.push_back({part_.element[k], dest[k]});
    }
    const std::vector<char> evaluated = evaluated_pairs();
    std::vector<PairRecord> mine_p;
    std::vector<std::vector<PairRecord>> out_p(size_);
    for (std::size_t k = 0; k < s.pairs.size(); ++k) {
      const std::size_t a = s.pairs.i[k], b = s.pairs.j[k];
      const int da = a < own ? dest[a] : -1, db = b < own ? dest[b] : -1;
      const PairRecord r = pair_record(k, evaluated);
      if (da == rank_ || db == rank_) mine_p.push_back(r);
      if (da >= 0 && da != rank_) out_p[da].push_back(r);
      if (db >= 0 && db != rank_ && db != da) out_p[db].push_back(r);
    }
    for (const ElementRecord& r : exchanged(out_e, comm_, moved_)) mine_e.push_back(r);
    for (const PairRecord& r : exchanged(out_p, comm_, moved_)) mine_p.push_back(r);
    std::sort(mine_e.begin(), mine_e.end(), [](const ElementRecord& a, const ElementRecord& b) { return a.id < b.id; });
    std::sort(mine_p.begin(), mine_p.end(), in_pair_order);
    mine_p.erase(std::unique(mine_p.begin(), mine_p.end(), same_pair), mine_p.end());  // (equal copies)
    for (const auto& [e, q] : gathered(moves, comm_, true)) owner_of_[e] = q;
    Arrivals out{std::move(mine_e), std::move(mine_p), {}};
    for (const ElementRecord& r : out.elements) out.ids.push_back(r.id);
    return out;
  }

  // The halo of the elements `own` owns now: the elements near the brick, sent by their owners,
  // and the far ends of own elements' bonds, asked of theirs; in the whole's order
  std::vector<HaloRecord> make_halo(const Arrivals& own) {
    const std::vector<ElementRecord>& mine_e = own.elements;
    const std::vector<int>& mine_ids = own.ids;
    const auto place_of = [&](int e) { return static_cast<int>(std::lower_bound(mine_ids.begin(), mine_ids.end(), e) - mine_ids.begin()); };
    std::vector<std::vector<HaloRecord>> out_h(size_);
    for (std::size_t m = 0; m < mine_e.size(); ++m)
      for (int q : d_.needed_by(position(mine_e[m]))) out_h[q].push_back(halo_record(mine_e[m], static_cast<int>(m)));
    std::vector<HaloRecord> halo = exchanged(out_h, comm_, moved_);  // the elements near the brick
    const auto by_id = [](const HaloRecord& a, const HaloRecord& b) { return a.id < b.id; };
    std::sort(halo.begin(), halo.end(), by_id);
    // ... and the far ends of own elements' bonds, asked of their owners (a contact's other end
    // is near, or it is no candidate any more)
    std::vector<std::vector<int>> ask(size_);
    const auto in_part = [&](int e) {
      if (std::binary_search(mine_ids.begin(), mine_ids.end(), e)) return true;
      const auto at = std::lower_bound(halo.begin(), halo.end(), HaloRecord{e, 0, {}}, by_id);
      return at != halo.end() && at->id == e;
    };
    for (const PairRecord& r : own.pairs)
      for (int e : {r.i, r.j})
        if (r.bond >= 0 && !in_part(e)) ask[owner_of_[e]].push_back(e);
    for (std::vector<int>& a : ask) {
      std::sort(a.begin(), a.end());
      a.erase(std::unique(a.begin(), a.end()), a.end());
    }
    std::vector<int> from;
    const std::vector<int> asked = exchanged(ask, comm_, moved_, &from);
    std::vector<std::vector<HaloRecord>> reply(size_);
    for (int q = 0; q < size_; ++q)
      for (int k = from[q]; k < from[q + 1]; ++k) {
        const int m = place_of(asked[k]);
        reply[q].push_back(halo_record(mine_e[m], m));
      }
    for (const HaloRecord& r : exchanged(reply, comm_, moved_)) halo.push_back(r);
    std::sort(halo.begin(), halo.end(), by_id);
    return halo;
  }

  // The part of the elements `own` owns and its halo: its bonds, in index order; the
  // candidates with an own element among the part's elements, in (i, j) order, but the bonds, each
  // contact keeping the history it had, as the one-process search does (simulation.cpp); the
  // pairs to evaluate chosen and the lists made
  Part searched_part(const Arrivals& own, const std::vector<HaloRecord>& halo) const {
    const Simulation& s = part_.sim;
    const std::vector<ElementRecord>& mine_e = own.elements;
    const std::vector<PairRecord>& mine_p = own.pairs;
    Part part;
    Simulation& t = part.sim;
    t.cfg = cfg_;
    const std::size_t n_own = mine_e.size(), n = n_own + halo.size();
    t.el.resize(n);
    for (auto& wc : t.wall_contacts) wc.resize(n);
    t.schedule.u_at_search.resize(n);
    for (std::size_t m = 0; m < n_own; ++m) put_element(t, m, mine_e[m]);
    for (std::size_t h = 0; h < halo.size(); ++h) {
      unpack(kElementFields, kHaloFields, t.el, n_own + h, halo[h].fields.data());
      part.halo_from.emplace_back(owner_of_[halo[h].id], halo[h].at);
    }
    part.element = own.ids;
    for (const HaloRecord& r : halo) part.element.push_back(r.id);
    t.walls = s.walls;
    t.step = s.step;
    t.halo_begin = n_own;
    t.schedule.skin = s.schedule.skin;
    t.schedule.searches = s.schedule.searches + 1;
    const auto in_part = [&](int e) { return index_in_part(part.element, n_own, e); };
    const std::size_t nb = static_cast<std::size_t>(
        std::partition_point(mine_p.begin(), mine_p.end(), [](const PairRecord& r) { return r.bond >= 0; }) - mine_p.begin());
    std::vector<std::pair<int, int>> bonds, old, candidates;  // numbered as in the whole
    for (std::size_t k = 0; k < mine_p.size(); ++k) (k < nb ? bonds : old).emplace_back(mine_p[k].i, mine_p[k].j);
    std::sort(bonds.begin(), bonds.end());
    for (const auto& [a, b] : pairs_within_cells(t.el.u, 2.0 * cfg_.material.r0 + s.schedule.skin))
      if (static_cast<std::size_t>(a) < n_own || static_cast<std::size_t>(b) < n_own)
        candidates.push_back(std::minmax(part.element[a], part.element[b]));
    std::sort(candidates.begin(), candidates.end());
    // the bonds, then the old contacts (their elements, which may be in the part no more, unnumbered)
    t.pairs.moments = holds_bond_moments(cfg_.model);
    t.pairs.resize(mine_p.size());
    t.pairs.bonds_initial = nb;
    for (std::size_t k = 0; k < mine_p.size(); ++k)
      put_pair(t.pairs, k, mine_p[k], [&](int e) { return k < nb ? in_part(e) : -1; });
    put_searched_contacts(t.pairs, merge_contacts(candidates, bonds, old), in_part);
    for (std::size_t k = 0; k < nb; ++k) part.pair.push_back(mine_p[k].bond);
    part.pair.resize(t.pairs.size(), -1);
    t.schedule.u_at_search = t.el.u;
    schedule_pairs(t);
    return part;
  }

  ElementRecord element_record(std::size_t k) const {
    const Simulation& s = part_.sim;
    ElementRecord r{part_.element[k], put(s.schedule.u_at_search[k]), {}, {}};
    pack(kElementFields, kEveryField, s.el, k, r.element.data());
    for (int w = 0; w < 2; ++w) pack(kWallContactFields, kEveryField, s.wall_contacts[w], k, r.wall[w].data());
    return r;
  }
  static void put_element(Simulation& s, std::size_t k, const ElementRecord& r) {
    s.schedule.u_at_search[k] = get(r.u_at_search);
    unpack(kElementFields, kEveryField, s.el, k, r.element.data());
    for (int w = 0; w < 2; ++w) unpack(kWallContactFields, kEveryField, s.wall_contacts[w], k, r.wall[w].data());
  }
  static Vec3 position(const ElementRecord& r) {
    return packed_value(kElementFields, kEveryField, r.element.data(), &Elements::u);
  }
  static HaloRecord halo_record(const ElementRecord& r, int at) {
    HaloRecord h{r.id, at, {}};
    pack_subset(kElementFields, kEveryField, kHaloFields, r.element.data(), h.fields.data());
    return h;
  }

  // per pair of the part: whether it is evaluated until the next search
  std::vector<char> evaluated_pairs() const {
    std::vector<char> e(part_.sim.pairs.size(), 0);
    for (int p : part_.sim.schedule.eval_pair) e[p] = 1;
    return e;
  }
  PairRecord pair_record(std::size_t k, const std::vector<char>& evaluated) const {
    const Pairs& P = part_.sim.pairs;
    const int p = part_.pair[k];
    PairRecord r{p >= 0 && p < bonds_ ? p : -1, part_.element[P.i[k]], part_.element[P.j[k]], evaluated[k], {}};
    pack(kPairFields, kButEnds, P, k, r.fields.data());
    return r;
  }
  template <class InPart>
  static void put_pair(Pairs& P, std::size_t k, const PairRecord& r, InPart&& in_part) {
    P.i[k] = in_part(r.i);
    P.j[k] = in_part(r.j);
    unpack(kPairFields, kButEnds, P, k, r.fields.data());
  }

  // The whole on process 0, put together from every own element and every pair (from the owner
  // of its element i): the bonds in index order, then the contacts numbered in (i, j) order,
  // as the one-process run keeps them; the evaluated pairs as a set (in ascending order). It is for
  // writing only: the step's lists are not made for it.
  void gather_whole() {
    const Simulation& s = part_.sim;
    std::vector<ElementRecord> els;
    for (std::size_t k = 0; k < s.halo_begin; ++k) els.push_back(element_record(k));
    const std::vector<char> evaluated = evaluated_pairs();
    std::vector<PairRecord> prs;
    for (std::size_t k = 0; k < s.pairs.size(); ++k)
      if (static_cast<std::size_t>(s.pairs.i[k]) < s.halo_begin) prs.push_back(pair_record(k, evaluated));
    const std::vector<ElementRecord> all_e = gathered(els, comm_);
    std::vector<PairRecord> all_p = gathered(prs, comm_);
    if (rank_ != 0) return;
    std::sort(all_p.begin(), all_p.end(), in_pair_order);
    Simulation& w = whole_;
    w = Simulation{};
    w.cfg = cfg_;
    w.ref = ref_;
    const std::size_t n = all_e.size();
    w.el.resize(n);
    for (auto& wc : w.wall_contacts) wc.resize(n);
    w.schedule.u_at_search.resize(n);
    for (const ElementRecord& r : all_e) put_element(w, r.id, r);
    w.pairs.moments = holds_bond_moments(cfg_.model);
    w.pairs.resize(all_p.size());
    w.pairs.bonds_initial = static_cast<std::size_t>(bonds_);
    for (std::size_t k = 0; k < all_p.size(); ++k) {
      put_pair(w.pairs, k, all_p[k], [](int e) { return e; });
      if (all_p[k].evaluated) w.schedule.eval_pair.push_back(static_cast<int>(k));
    }
    w.walls = s.walls;
    w.step = s.step;
    w.schedule.skin = s.schedule.skin;
    w.schedule.searches = s.schedule.searches;
  }

  CaseConfig cfg_;
  Simulation whole_;  // on process 0: the whole put together for a snapshot or a checkpoint, until the next step
  Reference ref_;     // end layers sorted
  long bonds_ = 0;    // t = 0 bonds
  Decomposition d_;
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  ProcessReducer reduce_;
  ObservedElements observed_;  // the own elements' numbers in the whole and end layers
  Part part_;
  std::vector<int> owner_of_;  // each element's process, from the last search
  HaloExchange halo_exchange_;
  std::vector<BreakWire> breaks_;  // the last step's, of the pairs whose element i is own
  std::uint64_t moved_ = 0;       // bytes moved by the parts of a search, counted from its start
  StepTimes* timing_ = nullptr;

  // Seconds since the last lap added to a part of `t` (when timing)
  struct Laps {
    StepTimes* t;
    double last;
    explicit Laps(StepTimes* timing) : t(timing), last(timing ? MPI_Wtime() : 0.0) {}
    void operator()(double StepTimes::*part) {
      if (!t) return;
      const double now = MPI_Wtime();
      t->*part += now - last;
      last = now;
    }
  };
};

}  // namespace

// The whole made (and restored from the checkpoint) on process 0 alone; the driver's counters
// and the reference geometry sent to the others. A checkpoint process 0 cannot use stops every
// process alike.
RunResult run_case_distributed(const CaseConfig& cfg, const RunOptions& opt, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const Decomposition d = process_decomposition(cfg, comm);  // refused before the state is made
  Simulation s;
  DriverState dr;
  long counts[6] = {0, 0, 0, 0, 0, 0};  // bonds, broken, first_break, next_snap, next_broken_snap, next_drop_snap
  enum Restored { restored = 0, refused = 1, unreadable = 2 };
  int restore = restored;
  std::exception_ptr why;
  if (rank == 0) {
    s = make_simulation(cfg);
    dr.break_step.assign(s.pairs.bonds_initial, -1);
    if (opt.resume) try {
        read_checkpoint(opt.out_dir + "/checkpoint.bin", s, dr);
      } catch (const CheckpointError&) {
        why = std::current_exception(), restore = refused;
      } catch (...) {
        why = std::current_exception(), restore = unreadable;
      }
    counts[0] = static_cast<long>(s.pairs.bonds_initial);
    counts[1] = dr.broken;
    counts[2] = dr.first_break;
    counts[3] = static_cast<long>(dr.next_snap);
    counts[4] = static_cast<long>(dr.next_broken_snap);
    counts[5] = static_cast<long>(dr.next_drop_snap);
  }
  MPI_Bcast(&restore, 1, MPI_INT, 0, comm);
  if (why) std::rethrow_exception(why);
  if (restore == refused) throw CheckpointError("the checkpoint was refused by process 0");
  if (restore == unreadable) throw std::runtime_error("process 0 could not read the checkpoint");
  MPI_Bcast(counts, 6, MPI_LONG, 0, comm);
  MPI_Bcast(&dr.peak_stress, 1, MPI_DOUBLE, 0, comm);
  if (rank != 0) {
    dr.break_step.assign(counts[0], -1);  // (its length, the bonds, is what the others use)
    dr.broken = counts[1];
    dr.first_break = counts[2];
    dr.next_snap = static_cast<std::uint64_t>(counts[3]);
    dr.next_broken_snap = static_cast<std::uint64_t>(counts[4]);
    dr.next_drop_snap = static_cast<std::uint64_t>(counts[5]);
  }
  DistributedStepper stepper(cfg, std::move(s), counts[0], d, comm);
  return drive_run(cfg, opt, stepper, dr);
}

namespace {
// The stepper without the driver, for rockdem bench (bench.cpp times it)
class BenchedStepper final : public ProcessSteps {
 public:
  BenchedStepper(const CaseConfig& cfg, Simulation whole, long bonds, const Decomposition& d, MPI_Comm comm)
      : stepper_(cfg, std::move(whole), bonds, d, comm) {}
  const Simulation& part() const override { return stepper_.part().sim; }
  void step() override { stepper_.advance(StepOutcome::none); }
  void time_into(StepTimes* t) override { stepper_.time_into(t); }
  std::uint64_t search() override {
    stepper_.search();
    return stepper_.search_bytes();
  }

 private:
  DistributedStepper stepper_;
};
}  // namespace

std::unique_ptr<ProcessSteps> process_steps(const CaseConfig& cfg, MPI_Comm comm, long& pairs_evaluated) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const Decomposition d = process_decomposition(cfg, comm);  // refused before the state is made
  Simulation s;
  if (rank == 0) s = make_simulation(cfg);
  long counts[2] = {static_cast<long>(s.schedule.eval_pair.size()), static_cast<long>(s.pairs.bonds_initial)};
  MPI_Bcast(counts, 2, MPI_LONG, 0, comm);
  pairs_evaluated = counts[0];
  return std::make_unique<BenchedStepper>(cfg, std::move(s), counts[1], d, comm);
}

}  // namespace rockdem
