#include "rockdem/io/distributed_run.hpp"

#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "rockdem/io/checkpoint.hpp"
#include "rockdem/io/state_fields.hpp"
#include "rockdem/io/stepper.hpp"
#include "rockdem/kernel/halo_exchange.hpp"
#include "rockdem/kernel/local_state.hpp"

namespace rockdem {

namespace {

using Triple = std::array<double, 3>;
Triple put(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 get(const Triple& t) { return {t[0], t[1], t[2]}; }

// An own element's whole state, as the gathers carry it
struct ElementRecord {
  int id;  // global number
  Triple u, u_prev, v, phi, phi_prev, omega, force, moment;
  double wall_work, viscous, friction, released;
  Triple wall_fs[2], wall_f[2];
  double wall_fn[2];
};

// A pair's state, sent by the process that owns its element i
struct PairRecord {
  int id;  // global number
  PairState state;
  double cohesion, fn;
  Triple fs;
  double force[8];  // the PairForce record
};

// A break event in global numbering, with its bond's midpoint at the start of the step
struct BreakWire {
  BreakEvent event;
  Triple mid;
};

// A term of the sums made in element order on process 0: key = 4 id + kind
struct OrderedTerm {
  long key;
  double value;
};
enum TermKind { top_z = 0, bottom_z = 1, force_top = 2, force_bottom = 3 };

// The pieces `mine` of every process of `comm`, concatenated in process order, on process 0
// (elsewhere empty).
template <class T>
std::vector<T> gathered(const std::vector<T>& mine, MPI_Comm comm) {
  static_assert(std::is_trivially_copyable_v<T>, "sent as bytes");
  int size = 1, rank = 0;
  MPI_Comm_size(comm, &size);
  MPI_Comm_rank(comm, &rank);
  MPI_Datatype type;
  MPI_Type_contiguous(static_cast<int>(sizeof(T)), MPI_BYTE, &type);
  MPI_Type_commit(&type);
  const int n = static_cast<int>(mine.size());
  std::vector<int> counts(size), at(size + 1, 0);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  for (int q = 0; q < size; ++q) at[q + 1] = at[q] + counts[q];
  std::vector<T> all(rank == 0 ? at[size] : 0);
  MPI_Gatherv(mine.data(), n, type, all.data(), counts.data(), at.data(), type, 0, comm);
  MPI_Type_free(&type);
  return all;
}

// A part as bytes, sent by process 0 to the process that steps it: every field of a
// LocalState but the case (each process has it) and what rebuild_pair_lists() makes; one list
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
};
template <class IO, class Part>
void part_fields(IO& io, Part& part) {
  auto& s = part.sim;
  state_fields(io, s);  // the checkpoint's, then what a part holds beyond them
  io.pod(s.halo_begin);
  io.vec(s.el.force);
  io.vec(s.el.moment);
  io.pod(s.pairs.bonds_initial);
  io.vec(s.pairs.force);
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

class DistributedStepper final : public Stepper {
 public:
  // `whole`: the state, on process 0 (elsewhere unused); `ref`: its geometry, on every process
  DistributedStepper(const CaseConfig& cfg, Simulation whole, Reference ref, const Decomposition& d, MPI_Comm comm)
      : cfg_(cfg), whole_(std::move(whole)), ref_(std::move(ref)), d_(d), comm_(comm) {
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
    std::sort(ref_.top_layer.begin(), ref_.top_layer.end());
    std::sort(ref_.bottom_layer.begin(), ref_.bottom_layer.end());
    take_part();
  }
  bool writes() const override { return rank_ == 0; }
  long step() const override { return part_.sim.step; }
  double nominal_strain() const override { return part_.sim.nominal_strain(); }
  const Reference& reference() const override { return ref_; }

  // the part's step; then, agreed in one reduction, the search test, a non-finite value, the
  // requests and whether any bond broke; the halo; the search when due
  StepOutcome advance(int request) override {
    Simulation& s = part_.sim;
    Laps lap(timing_);
    const double moved2 = advance_without_search(s);
    lap(&ProcessTiming::compute);
    long own_breaks = 0;  // each break reported by the owner of its element i
    for (const BreakEvent& b : s.breaks) own_breaks += static_cast<std::size_t>(b.i) < s.halo_begin;
    const double mine[4] = {moved2, s.non_finite.found ? 1.0 : 0.0, static_cast<double>(request),
                            static_cast<double>(own_breaks)};
    double all[4];
    MPI_Allreduce(mine, all, 4, MPI_DOUBLE, MPI_MAX, comm_);  // maxima: the same in any order
    lap(&ProcessTiming::wait);
    exchange_halo(part_, x_);
    lap(&ProcessTiming::exchange);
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
    if (all[1] > 0.0) out.non_finite = first_non_finite();
    else if (std::sqrt(all[0]) > 0.5 * s.schedule.skin) search();
    lap(&ProcessTiming::search);
    return out;
  }

  // time the steps' parts into `t` from now on
  void time_into(ProcessTiming* t) { timing_ = t; }
  const LocalState& part() const { return part_; }

  // The contact search as one process makes it, on the whole gathered on process 0, and the
  // parts taken again from it (when a step finds it due; collective)
  void search() {
    moved_ = 0;
    gather_whole();
    if (rank_ == 0) search_contacts(whole_);
    take_part();
  }
  // bytes the last search brought to this process or sent from it (the whole gathered, the parts)
  std::uint64_t search_bytes() const { return moved_; }

  CurveRow row() override {
    const Simulation& s = part_.sim;
    StateSums state = state_sums(s);
    LedgerSums ledger = ledger_sums(s);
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
    double max_phi2 = 0.0;
    MPI_Allreduce(&state.max_phi2, &max_phi2, 1, MPI_DOUBLE, MPI_MAX, comm_);
    CurveRow r{};
    r.step = s.step;
    r.l = rockdem::ledger(ledger);
    r.o.intact_bonds = at[0];
    r.o.contacts = at[1];
    r.o.kinetic_translation = state.kinetic_translation.value();
    r.o.kinetic_rotation = state.kinetic_rotation.value();
    r.o.elastic_stored = state.elastic_stored.value();
    r.o.max_rotation_deg = std::sqrt(max_phi2) * 180.0 / M_PI;
    // the forces and strains, made on process 0 and sent to all
    std::array<double, 4> ordered = ordered_sums();
    MPI_Bcast(ordered.data(), 4, MPI_DOUBLE, 0, comm_);
    r.o.strain_wall_gap = ordered[0];
    r.o.strain_end_layers = ordered[1];
    r.o.force_top = ordered[2];
    r.o.force_bottom = ordered[3];
    return r;
  }

  std::vector<BreakRecord> breaks(Strains& at) override {
    const std::array<double, 4> ordered = ordered_sums();
    at = {ordered[0], ordered[1]};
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
  // Each process's part of the whole, made by process 0 and sent to it; the own elements' places
  // in the end layers; the halo's messages
  void take_part() {
    if (rank_ == 0) {
      const std::vector<PartLists> lists = part_lists(whole_, d_);
      for (int r = 1; r < size_; ++r) {
        LocalState theirs = local_state(whole_, lists[r]);
        Packer p;
        part_fields(p, theirs);
        send_bytes(p.bytes, r, comm_);
        moved_ += p.bytes.size();
      }
      part_ = local_state(whole_, lists[0]);
      rebuild_pair_lists(part_.sim);
    } else {
      const std::vector<char> bytes = received_bytes(comm_);
      moved_ += bytes.size();
      Unpacker u{bytes};
      part_ = LocalState{};
      part_fields(u, part_);
      part_.sim.cfg = cfg_;
      rebuild_pair_lists(part_.sim);
    }
    const auto in = [](const std::vector<int>& layer, int id) { return std::binary_search(layer.begin(), layer.end(), id); };
    layer_.assign(part_.sim.halo_begin, -1);
    for (std::size_t k = 0; k < layer_.size(); ++k)
      layer_[k] = in(ref_.top_layer, part_.element[k]) ? top_z : in(ref_.bottom_layer, part_.element[k]) ? bottom_z : -1;
    x_ = plan_halo_exchange(part_, comm_);
  }

  // every own element's and every pair's state (a pair from the owner of its element i) into
  // the whole on process 0
  void gather_whole() {
    const Simulation& s = part_.sim;
    std::vector<ElementRecord> els;
    for (std::size_t k = 0; k < s.halo_begin; ++k) {
      const Elements& E = s.el;
      ElementRecord r{part_.element[k], put(E.u[k]), put(E.u_prev[k]), put(E.v[k]), put(E.phi[k]),
                      put(E.phi_prev[k]), put(E.omega[k]), put(E.force[k]), put(E.moment[k]),
                      E.wall_work[k], E.viscous[k], E.friction[k], E.released[k], {}, {}, {}};
      for (int w = 0; w < 2; ++w) {
        r.wall_fs[w] = put(s.wall_contacts[w].fs[k]);
        r.wall_f[w] = put(s.wall_contacts[w].f[k]);
        r.wall_fn[w] = s.wall_contacts[w].fn[k];
      }
      els.push_back(r);
    }
    std::vector<PairRecord> prs;
    for (std::size_t k = 0; k < s.pairs.size(); ++k) {
      if (static_cast<std::size_t>(s.pairs.i[k]) >= s.halo_begin) continue;
      PairRecord r{part_.pair[k], s.pairs.state[k], s.pairs.cohesion[k], s.pairs.fn[k], put(s.pairs.fs[k]), {}};
      const PairForce& f = s.pairs.force[k];
      const double record[8] = {f.f_on_i.x(), f.f_on_i.y(), f.f_on_i.z(), f.viscous,
                                f.m_on_ij.x(), f.m_on_ij.y(), f.m_on_ij.z(), f.friction};
      std::copy(record, record + 8, r.force);
      prs.push_back(r);
    }
    const std::vector<ElementRecord> all_e = gathered(els, comm_);
    const std::vector<PairRecord> all_p = gathered(prs, comm_);
    if (rank_ != 0) return;
    moved_ += all_e.size() * sizeof(ElementRecord) + all_p.size() * sizeof(PairRecord);
    Elements& E = whole_.el;
    for (const ElementRecord& r : all_e) {
      const int e = r.id;
      E.u[e] = get(r.u);
      E.u_prev[e] = get(r.u_prev);
      E.v[e] = get(r.v);
      E.phi[e] = get(r.phi);
      E.phi_prev[e] = get(r.phi_prev);
      E.omega[e] = get(r.omega);
      E.force[e] = get(r.force);
      E.moment[e] = get(r.moment);
      E.wall_work[e] = r.wall_work;
      E.viscous[e] = r.viscous;
      E.friction[e] = r.friction;
      E.released[e] = r.released;
      for (int w = 0; w < 2; ++w) {
        whole_.wall_contacts[w].fs[e] = get(r.wall_fs[w]);
        whole_.wall_contacts[w].f[e] = get(r.wall_f[w]);
        whole_.wall_contacts[w].fn[e] = r.wall_fn[w];
      }
    }
    Pairs& P = whole_.pairs;
    for (const PairRecord& r : all_p) {
      P.state[r.id] = r.state;
      P.cohesion[r.id] = r.cohesion;
      P.fn[r.id] = r.fn;
      P.fs[r.id] = get(r.fs);
      P.force[r.id] = {Vec3(r.force[0], r.force[1], r.force[2]), r.force[3],
                       Vec3(r.force[4], r.force[5], r.force[6]), r.force[7]};
    }
    whole_.walls = s.walls;
    whole_.step = s.step;
  }

  // the element of least global number with a non-finite value, and which value
  NonFinite first_non_finite() {
    static const char* const quantities[] = {"force", "moment", "position"};
    const Simulation& s = part_.sim;
    long key = LONG_MAX;  // 3 id + the quantity's place in `quantities`
    if (s.non_finite.found)
      for (long q = 0; q < 3; ++q)
        if (s.non_finite.quantity == quantities[q]) key = 3L * part_.element[s.non_finite.element] + q;
    long first = key;
    MPI_Allreduce(&key, &first, 1, MPI_LONG, MPI_MIN, comm_);
    return {true, s.step, static_cast<int>(first / 3), quantities[first % 3]};
  }

  // The strains and the walls' forces, on process 0 (elsewhere unspecified): the sums of
  // observe() and strains() in element order, from the terms of every process's own elements.
  // Terms that are exactly zero (a wall apart) are left out: they change no sum.
  std::array<double, 4> ordered_sums() {
    const Simulation& s = part_.sim;
    std::vector<OrderedTerm> mine;
    for (std::size_t k = 0; k < s.halo_begin; ++k) {
      const long id = part_.element[k];
      if (layer_[k] >= 0) mine.push_back({4 * id + layer_[k], s.el.u[k].z()});
      if (s.wall_contacts[1].f[k].z() != 0.0) mine.push_back({4 * id + force_top, s.wall_contacts[1].f[k].z()});
      if (s.wall_contacts[0].f[k].z() != 0.0) mine.push_back({4 * id + force_bottom, s.wall_contacts[0].f[k].z()});
    }
    std::vector<OrderedTerm> all = gathered(mine, comm_);
    std::sort(all.begin(), all.end(), [](const OrderedTerm& a, const OrderedTerm& b) { return a.key < b.key; });
    double zt = 0.0, zb = 0.0, top = 0.0, bottom = 0.0;
    for (const OrderedTerm& t : all) switch (t.key % 4) {
        case top_z: zt += t.value; break;
        case bottom_z: zb += t.value; break;
        case force_top: top -= t.value; break;
        default: bottom += t.value;
      }
    const Strains e = strains(ref_, s.walls, zt, zb);
    return {e.wall_gap, e.end_layers, top, bottom};
  }

  CaseConfig cfg_;
  Simulation whole_;  // on process 0: the state at the last search, gathered into on demand
  Reference ref_;     // end layers sorted
  Decomposition d_;
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  std::vector<int> layer_;  // per own element: top_z, bottom_z, or -1
  LocalState part_;
  HaloExchange x_;
  std::vector<BreakWire> breaks_;  // the last step's, of the pairs whose element i is own
  std::uint64_t moved_ = 0;       // bytes moved by the parts of a search, counted from its start
  ProcessTiming* timing_ = nullptr;

  // Seconds since the last lap added to a part of `t` (when timing)
  struct Laps {
    ProcessTiming* t;
    double last;
    explicit Laps(ProcessTiming* timing) : t(timing), last(timing ? MPI_Wtime() : 0.0) {}
    void operator()(double ProcessTiming::*part) {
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
  int size = 1, rank = 0;
  MPI_Comm_size(comm, &size);
  MPI_Comm_rank(comm, &rank);
  const Decomposition d = case_decomposition(cfg, size);
  Simulation s;
  DriverState dr;
  long counts[5] = {0, 0, 0, 0, 0};  // bonds, broken, first_break, next_snap, next_broken_snap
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
  }
  MPI_Bcast(&restore, 1, MPI_INT, 0, comm);
  if (why) std::rethrow_exception(why);
  if (restore == refused) throw CheckpointError("the checkpoint was refused by process 0");
  if (restore == unreadable) throw std::runtime_error("process 0 could not read the checkpoint");
  MPI_Bcast(counts, 5, MPI_LONG, 0, comm);
  if (rank != 0) {
    dr.break_step.assign(counts[0], -1);  // (its length, the bonds, is what the others use)
    dr.broken = counts[1];
    dr.first_break = counts[2];
    dr.next_snap = static_cast<std::uint64_t>(counts[3]);
    dr.next_broken_snap = static_cast<std::uint64_t>(counts[4]);
  }
  Reference ref = s.ref;
  share_reference(ref, comm);
  DistributedStepper stepper(cfg, std::move(s), std::move(ref), d, comm);
  return drive_run(cfg, opt, stepper, dr);
}

std::vector<ProcessTiming> time_processes(const CaseConfig& cfg, long steps, int threads, MPI_Comm comm,
                                          long& pairs_evaluated) {
  omp_set_num_threads(std::max(1, threads));
  int size = 1, rank = 0;
  MPI_Comm_size(comm, &size);
  MPI_Comm_rank(comm, &rank);
  const Decomposition d = case_decomposition(cfg, size);
  Simulation s;
  if (rank == 0) s = make_simulation(cfg);
  pairs_evaluated = static_cast<long>(s.schedule.eval_pair.size());
  MPI_Bcast(&pairs_evaluated, 1, MPI_LONG, 0, comm);
  Reference ref = s.ref;
  share_reference(ref, comm);
  DistributedStepper stepper(cfg, std::move(s), std::move(ref), d, comm);
  ProcessTiming t;
  const Simulation& part = stepper.part().sim;
  t.elements = static_cast<long>(part.halo_begin);
  t.halo = static_cast<long>(part.el.size() - part.halo_begin);
  t.pairs = static_cast<long>(part.schedule.eval_pair.size());
  stepper.advance(StepOutcome::none);  // untimed: the first step sizes the scratch
  MPI_Barrier(comm);
  const double start = MPI_Wtime();
  stepper.time_into(&t);
  for (long k = 0; k < steps; ++k) stepper.advance(StepOutcome::none);
  stepper.time_into(nullptr);
  MPI_Barrier(comm);
  t.wall = MPI_Wtime() - start;
  const double search_start = MPI_Wtime();
  stepper.search();
  t.one_search = MPI_Wtime() - search_start;
  t.search_bytes = static_cast<double>(stepper.search_bytes());
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  t.peak_rss_mb = static_cast<double>(u.ru_maxrss) / 1024.0;  // kB on Linux
  return gathered(std::vector<ProcessTiming>{t}, comm);
}

}  // namespace rockdem
