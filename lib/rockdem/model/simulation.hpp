// simulation.hpp: the state of a run and the one step loop that advances it.
//
// Order of one step, t -> t + dt (leapfrog form of Stormer-Verlet; MODEL.md), each part a
// named phase of the step kernel (step_kernel.cpp: prepare_increments, then tile by tile
// evaluate_pairs, advance_ready, integrate_elements; merge_results, finish_step; advance() in
// simulation.cpp sorts the break events and searches contacts). Steps 1-4 run tile by tile
// (PairSchedule::tile_first): an element is integrated once every pair it is in has been
// evaluated and its rotation held or released from its bonds' breaks, which is all the order
// below requires of it:
//   0. the rotation increments phi(t) - phi(t - dt) and d' of each pair evaluated;
//   1. every pair but the idle ones (their law gives zero until the next search):
//      pair_law() from u(t), u(t - dt), phi(t), phi(t - dt) -> force, moment, new history;
//      bonds that meet eq. (12) are flagged broken (in parallel, per pair); under
//      model.rotation_constraint = "bond_moment" each intact bond's moment too (bond_moment());
//   2. every element: wall_law() against both walls;
//   3. every element gathers its pairs' forces and moments in ascending pair order (fixed,
//      so results do not depend on the thread count), plus the walls: F_i, M_i (eqs. 18-19),
//      then the bond moments, in the same order;
//   4. v(t + dt/2) = v(t - dt/2) + dt F/m0,  u(t + dt) = u(t) + dt v(t + dt/2)   (eq. 1)
//      omega likewise with M/I0, phi(t + dt) = phi(t) + dt omega(t + dt/2) (leapfrog());
//      an element whose rotation is held (model.rotation_constraint, with the bond states
//      after this step's breaks) keeps omega = 0 and phi(t + dt) = phi(t);
//   5. walls move at constant speed; the break events of the step are recorded, each one's
//      released energy booked on its element i (the energies, Elements);
//   6. if any element moved more than half the skin since the last search, the contact
//      candidates are searched again (cell list) and the pair lists rebuilt.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "rockdem/model/case_config.hpp"
#include "rockdem/model/exact_sum.hpp"
#include "rockdem/model/pair_schedule.hpp"
#include "rockdem/model/state.hpp"

namespace rockdem {

struct StepKernel;  // step_kernel.hpp

struct BreakEvent {
  long step;
  int pair, i, j;
  double fn, fs, cohesion;  // trial forces that met eq. (12), N
  double released;          // the bond's elastic energy lost, J
};

// Energies since t = 0, J: the sums over the elements of what is booked on each (Elements),
// exact and rounded once (exact_sum.hpp), so they do not depend on the order of the elements,
// the threads or the processes
struct Ledger {
  double wall_work = 0.0, viscous = 0.0, friction = 0.0, released = 0.0;
};

struct Reference {  // initial geometry the observables refer to
  double gap0 = 0.0;                  // initial wall gap, m
  double layers0 = 0.0;               // initial distance between end-layer mean centres, m
  double area_envelope = 0.0;         // (Lx + 2 r0)(Ly + 2 r0), m^2
  double area_centres = 0.0;          // Lx Ly between extreme centres, m^2
  std::vector<int> top_layer, bottom_layer;
  // the lateral faces' elements, x-, x+, y-, y+ (a block: extreme centres), and the spans of
  // their centres at t = 0 along x and y, m (the lateral strains; MODEL.md, "The laboratory's tests")
  std::array<std::vector<int>, 4> lateral_faces;
  std::array<double, 2> lateral0{0.0, 0.0};
};

// Where a non-finite value first appeared: the element of least number, and the first of its
// quantities, in the order of Quantity, that is not finite.
struct NonFinite {
  enum class Quantity { force, moment, position };
  bool found = false;
  long step = 0;
  int element = -1;
  Quantity quantity = Quantity::force;
};
const char* to_string(NonFinite::Quantity q);
// "non-finite force of element 12 at step 300"
std::string describe(const NonFinite& f);

struct Simulation {
  CaseConfig cfg;
  Elements el;
  Pairs pairs;
  std::array<Wall, 2> walls;            // [0] bottom, [1] top
  std::array<WallContacts, 2> wall_contacts;
  Reference ref;
  long step = 0;
  std::vector<BreakEvent> breaks;       // events of the last step
  NonFinite non_finite;

  // per element, from the pair states: its intact and its broken t = 0 bonds, and whether its
  // rotation is held (model.rotation_constraint, rotation_constraint.hpp). Counted from the
  // states by rebuild_pair_lists() (at every search and restore), then updated by each break.
  std::vector<int> bonds_intact_of, bonds_broken_of;
  std::vector<char> rotation_held;
  PairSchedule schedule;  // which pairs are evaluated, in which order (pair_schedule.hpp)
  // Elements from this one on are a halo (part.hpp): their pairs are evaluated, but they
  // are not integrated, walls do not touch them, and their state comes from the process that
  // owns them. Past the last element (the default): every element is integrated.
  std::size_t halo_begin = SIZE_MAX;
  // The laboratory's boundaries (loading.test; MODEL.md, "The laboratory's tests"). Confined:
  // each element's membrane force of this step, N (set by load_membrane() before it); empty
  // otherwise. Tension: per element 1 (bottom) or 2 (top) where its end layer is held by that
  // platen, else 0; empty otherwise.
  std::vector<Vec3> membrane;
  std::vector<char> platen_held;
  // The step kernel that steps it, for which its lists are laid out (chunks of its lanes), if
  // use_kernel() chose one; else the process's (kernel_of(), step_kernel.hpp)
  const StepKernel* kernel = nullptr;
  std::size_t integrated() const { return std::min(halo_begin, el.size()); }
  double time() const { return static_cast<double>(step) * cfg.loading.dt; }
  // the platens' strain: from the end of the confining ramp (loading.ramp_steps), else t = 0
  double nominal_strain() const {
    const long ramp = cfg.loading.ramp_steps();
    return ramp == 0 ? cfg.loading.strain_rate * time()
                     : cfg.loading.strain_rate * static_cast<double>(std::max(0L, step - ramp)) * cfg.loading.dt;
  }
};

// The case's fcc block with its bonds, cohesions and the two walls.
Simulation make_simulation(const CaseConfig& cfg);
// Whether the platens move in this step: from the end of the confining ramp on
inline bool platens_move(const Simulation& s) { return s.step >= s.cfg.loading.ramp_steps(); }
// The confining pressure of a step, Pa: p rising linearly over the ramp, then p
double confining_pressure(const CaseConfig& cfg, long step);
// The membrane's forces of this step (Simulation::membrane): on each of the six faces (the
// lateral faces and the end layers: the cell's fluid acts on the platens too) the pressure times
// the face's area now over its elements, along the face's inward normal. During the ramp the
// platens are first put where they touch the end layers (no force): they follow the sample.
void load_membrane(Simulation& s);
// The lateral strains (compression positive) from the spans of the lateral faces' centres
std::array<double, 2> lateral_strains(const Simulation& s);

// Any arrangement (tests, verification): elements at `positions`, the pairs `bonds` bonded
// with `cohesion` each (zero force at their initial distance), and the walls touching the
// extreme elements when `walls` is true, else far away and still. Velocities start at zero;
// set sim.el.v / omega and sim.el.u_prev = u - dt v to start moving. Then the bonds rest at
// the arrangement of t - dt (their first increment is measured from u_prev): preset their
// force history if they must rest at u (verification/common: bonds_at_rest_at_t).
Simulation make_simulation(const CaseConfig& cfg, const std::vector<Vec3>& positions,
                           const std::vector<std::pair<int, int>>& bonds,
                           const std::vector<double>& cohesion, bool walls);
// Where the steps' time goes (rockdem bench), summed over the calls of advance(sim, &phases):
// per thread, seconds in each phase of the step's parallel region, and the whole step's wall.
struct StepPhases {
  enum Phase { enter, first_loops, pairs, wait_pairs, elements, count };
  // enter: from the call to the thread's start in the region; first_loops: fingerprints of
  // u and u_prev, dphi and d' (with their barrier); pairs: the pair loop (own and taken
  // blocks); wait_pairs: with no pairs left to take, until another thread finishes the tile
  // this one integrates next; elements: walls, gather, eq. (1); each summed over the tiles
  std::vector<std::array<double, count>> thread;
  double step = 0.0;  // wall, from the call to the return (the serial tail and search included)
  long steps = 0;
};
// one step; sets sim.non_finite if anything became NaN/inf; times its phases into `phases`
void advance(Simulation& sim, StepPhases* phases = nullptr);
// advance() up to its contact search (steps 0-5); returns the largest squared displacement of
// an integrated element since the last search (a part of a run over processes: the search is
// due when the largest over all processes exceeds (skin / 2)^2)
double advance_without_search(Simulation& sim, StepPhases* phases = nullptr);
// Whether the contact search is due after a step whose largest squared displacement since the
// last search (over every process) is `moved2`: beyond half the skin (step 6)
bool search_due(const Simulation& sim, double moved2);
// The lists advance() works from, given the pairs and eval_pair (after a restore)
void rebuild_pair_lists(Simulation& sim);
// From now on `sim` is stepped by `kernel` (rockdem bench times each kernel of the build): its
// lists laid out again for that kernel's lanes. The results are the same bits.
void use_kernel(Simulation& sim, const StepKernel& kernel);
// The contact search of advance()'s step 6: the contacts after the bonds replaced by the
// candidates now within 2 r0 + skin (keeping the history of those that persist), then
// schedule_pairs().
void search_contacts(Simulation& sim);
// The pairs to evaluate until the next search chosen from the pairs and u_at_search just after
// a search (the idle ones' zeros written), and the lists rebuilt
void schedule_pairs(Simulation& sim);
// eval_pair, a set of pairs in any order (a restored checkpoint's: ascending), put in the
// schedule's order with the pairs' states now standing for those at the search (the order
// changes no bit; the lists are rebuilt after by the caller)
void reorder_pairs_to_evaluate(Simulation& sim);

// The ledger's exact sums over the integrated elements, and the ledger they round to
struct LedgerSums {
  ExactSum wall_work, viscous, friction, released;
};
LedgerSums ledger_sums(const Simulation& sim);
Ledger ledger(const LedgerSums& sums);
inline Ledger ledger(const Simulation& sim) { return ledger(ledger_sums(sim)); }

// The two strains of an observation (compression positive)
struct Strains {
  double wall_gap, end_layers;
};

// Observables of the current state: forces and strains summed in element order, energies exactly
// (StateSums).
struct Observation {
  double strain_wall_gap, strain_end_layers;
  double force_top, force_bottom;  // compressive force the walls exert, N
  long intact_bonds, contacts;     // contacts: unbonded pairs (and broken bonds) overlapping now
  double kinetic_translation, kinetic_rotation, elastic_stored;  // J
  double max_rotation_deg;
  // the laboratory's tests: the lateral strains along x and y (compression positive) and the
  // confining pressure the membrane applies, Pa (zero for the paper's compression)
  double strain_lateral_x, strain_lateral_y, stress_lateral;
};
Observation observe(const Simulation& sim);
// The part of observe() that does not depend on the order of its terms, over the integrated
// elements and the pairs whose element i is integrated (each pair once over processes)
struct StateSums {
  ExactSum kinetic_translation, kinetic_rotation, elastic_stored;
  long intact_bonds = 0, contacts = 0;
  double max_phi2 = 0.0;  // the largest |phi|^2
  void add(const StateSums& other);
};
StateSums state_sums(const Simulation& sim);

// A term of the sums observe() makes in element order (the end layers' z, the walls' forces):
// key = 4 x the element's number in the whole + its kind
struct OrderedTerm {
  enum Kind { top_z = 0, bottom_z = 1, force_top = 2, force_bottom = 3 };
  long key;
  double value;
};
// The four sums of the terms, each in key order (`sorted` by key); the forces are the
// compressive forces the walls exert, force_top minus its terms (MODEL.md, "Stress")
struct OrderedSums {
  double top_z = 0.0, bottom_z = 0.0, force_top = 0.0, force_bottom = 0.0;
};
OrderedSums sum_in_order(const std::vector<OrderedTerm>& sorted);

// How observe() and a step's tests combine the processes' parts of the state (as CoMD's
// addRealParallel): the identity on one process (one_process()), collectives over the processes
// of a distributed run (distributed_run.cpp). Every process calls each member alike.
class Reducer {
 public:
  virtual ~Reducer() = default;
  // every process's exact sums and counts added (the largest rotation: the largest), on every process
  virtual void add_up(StateSums& state, LedgerSums& ledger) const = 0;
  // every process's terms summed in key order, on every process
  virtual OrderedSums in_order(std::vector<OrderedTerm> terms) const = 0;
  // the least of every process's `value`
  virtual long least(long value) const = 0;
};
const Reducer& one_process();

// The integrated elements of a state or a part as observe() counts them: the whole's reference
// geometry, each element's number in the whole (nullptr: the state is the whole, numbered as
// itself) and, per integrated element, its end layers (bits: 1 top, 2 bottom)
struct ObservedElements {
  const Reference* ref = nullptr;
  const std::vector<int>* numbers = nullptr;
  std::vector<char> layers;
};
ObservedElements observed_elements(const Simulation& part, const Reference& ref, const std::vector<int>* numbers);
// observe() and ledger() of a part of the state (of the whole on one process), its sums made
// over the processes through `reduce`: the same bits on any number of processes
struct Observed {
  Observation o;
  Ledger l;
};
Observed observe(const Simulation& part, const ObservedElements& elements, const Reducer& reduce);
// strains() of a part, summed as observe() sums them
Strains strains(const Simulation& part, const ObservedElements& elements, const Reducer& reduce);
// The integrated element of least number with a non-finite value over the processes
// (NonFinite; not found where every value is finite)
NonFinite first_non_finite(const Simulation& part, const std::vector<int>* numbers, const Reducer& reduce);
// The area that divides a wall force into a stress under either definition, m^2.
inline double stress_area(const Reference& ref, StressArea a) {
  return a == StressArea::envelope ? ref.area_envelope : ref.area_centres;
}
inline double stress_area(const Simulation& sim, StressArea a) { return stress_area(sim.ref, a); }
// Only the two strains of observe() (for the break events of a step)
Strains strains(const Simulation& sim);
// ... from the sums of the end layers' z, each in the layer's (ascending) order
Strains strains(const Reference& ref, const std::array<Wall, 2>& walls, double top_z, double bottom_z);

}  // namespace rockdem
