#include "rockdem/model/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <climits>
#include <cmath>

#include "rockdem/model/contact_search.hpp"
#include "rockdem/kernel/step_kernel.hpp"
#include "rockdem/laws/rotation_constraint.hpp"
#include "rockdem/model/sample.hpp"

namespace rockdem {

// Every field of the element zero: a new element at rest at the origin
void Elements::resize(std::size_t n) {
  element_fields([&](auto f) { (this->*f.member).assign(n, blank_value(f)); });
}
// The pairs kept keep their fields; new pairs are blank, unbonded contacts
void Pairs::resize(std::size_t n) {
  pair_fields([&](auto f) { (this->*f.member).resize(holds(f) ? n : 0, blank_value(f)); });
}
void WallContacts::resize(std::size_t n) {
  wall_contact_fields([&](auto field) { (this->*field.member).assign(n, blank_value(field)); });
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
  s.schedule.lanes = 0;  // the lists by chunks of slots, void for new slots: laid out by the next step
  s.schedule.eval_consecutive.clear();
  s.schedule.last_d.clear();

  // the tiles: each integrated element block after the tile of its elements' last slot
  std::vector<long> last_slot(n, 0);
  for (std::size_t k = 0; k < slots; ++k)
    last_slot[s.schedule.eval_i[k]] = last_slot[s.schedule.eval_j[k]] = static_cast<long>(k);
  const long tile_slots = s.schedule.tile_blocks * kBlock, tiles = std::max(1L, (static_cast<long>(slots) + tile_slots - 1) / tile_slots);
  const long integrated = static_cast<long>(s.integrated()), element_blocks = (integrated + kElementBlock - 1) / kElementBlock;
  std::vector<int> tile_of(element_blocks, 0);
  for (long e = 0; e < integrated; ++e)
    tile_of[e / kElementBlock] = std::max(tile_of[e / kElementBlock], static_cast<int>(last_slot[e] / tile_slots));
  s.schedule.tile_first.assign(tiles + 1, 0);
  for (int t : tile_of) ++s.schedule.tile_first[t + 1];
  for (long t = 0; t < tiles; ++t) s.schedule.tile_first[t + 1] += s.schedule.tile_first[t];
  s.schedule.tile_block.resize(element_blocks);
  std::vector<int> tile_fill(s.schedule.tile_first.begin(), s.schedule.tile_first.end() - 1);
  for (long b = 0; b < element_blocks; ++b) s.schedule.tile_block[tile_fill[tile_of[b]]++] = static_cast<int>(b);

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

void use_kernel(Simulation& s, const StepKernel& kernel) {
  s.kernel = &kernel;
  rebuild_pair_lists(s);
}

namespace {

// An evaluated pair's kind in the schedule's order: 0 intact bond, 1 unbonded in contact, 2 apart
char evaluated_kind(const Pairs& P, long p) { return P.state[p] == PairState::bonded ? 0 : P.fn[p] != 0.0 ? 1 : 2; }

// The evaluated pairs, group by group: a block of bonds and the contacts (sorted by i) whose i
// is at least its first bond's, below the next block's: its intact bonds (kind 0), its unbonded
// pairs in contact at the search (1), then those apart (2), each in pair order; idle pairs (3)
// are left out. Chunks of intact bonds and chunks of pairs all apart take the law's short
// branches, and the slots follow the elements (ascending i in the fcc block's bond order): a
// thread's share writes pairs near its own elements, and a tile's elements find their last
// pairs in it (PairSchedule::tile_first). Groups in parallel, joined in order.
void order_pairs_to_evaluate(Simulation& s, const std::vector<char>& kind) {
  const Pairs& P = s.pairs;
  const long np = static_cast<long>(P.size()), nb = static_cast<long>(P.bonds_initial);
  const long groups = std::max(1L, blocks_of(nb));
  std::vector<long> contacts_from(groups + 1, nb);  // group g's contacts: from[g] .. from[g + 1]
  for (long g = 1; g < groups; ++g) {
    const int first_i = P.i[g * kBlock];
    contacts_from[g] = std::max(contacts_from[g - 1],
                                std::partition_point(P.i.begin() + nb, P.i.end(),
                                                     [&](int i) { return i < first_i; }) - P.i.begin());
  }
  contacts_from[groups] = np;
  std::vector<std::vector<int>> slots(groups);
#pragma omp parallel for schedule(static)
  for (long g = 0; g < groups; ++g) {
    const long bonds_from = g * kBlock, bonds_end = std::min(nb, bonds_from + kBlock);
    for (char k : {0, 1, 2})
      for (const auto& [from, end] : {std::pair{bonds_from, bonds_end}, std::pair{contacts_from[g], contacts_from[g + 1]}})
        for (long p = from; p < end; ++p)
          if (kind[p] == k) slots[g].push_back(static_cast<int>(p));
  }
  std::size_t slots_total = 0;
  for (const auto& v : slots) slots_total += v.size();
  s.schedule.eval_pair.clear();
  s.schedule.eval_pair.reserve(slots_total);  // no room beyond the slots (22 MB at 1M elements)
  for (const auto& v : slots) s.schedule.eval_pair.insert(s.schedule.eval_pair.end(), v.begin(), v.end());
}

}  // namespace

// The pairs to evaluate until the next search (PairSchedule::eval_pair). Idle: unbonded, no
// force stored, and apart by more than 2 r0 + skin at the search. No element moves more than
// skin / 2 from u_at_search before the next search (advance(), step 6), so the pair stays
// apart and its law gives zero force, history and energy terms: they are set so here.
void schedule_pairs(Simulation& s) {
  Pairs& P = s.pairs;
  const long np = static_cast<long>(P.size());
  const double reach = evaluation_reach(s.cfg.material.r0, s.schedule.skin);
  std::vector<char> kind(np);  // 0 intact bond, 1 unbonded in contact, 2 apart, 3 idle
#pragma omp parallel for schedule(static)
  for (long p = 0; p < np; ++p) {
    const Vec3 d = s.schedule.u_at_search[P.j[p]] - s.schedule.u_at_search[P.i[p]];
    const bool idle = P.state[p] != PairState::bonded && P.fn[p] == 0.0 &&
                      P.fs[p] == Vec3::Zero() && d.squaredNorm() > reach * reach;
    if (idle) {  // +0, as the law writes them: no sum changes by leaving them out
      P.fn[p] = 0.0;
      P.fs[p] = Vec3::Zero();
      P.force[p] = PairForce{};
    }
    kind[p] = idle ? 3 : evaluated_kind(P, p);
  }
  order_pairs_to_evaluate(s, kind);
  rebuild_pair_lists(s);
}

void reorder_pairs_to_evaluate(Simulation& s) {
  const Pairs& P = s.pairs;
  std::vector<char> kind(P.size(), 3);
  for (int p : s.schedule.eval_pair) kind[p] = evaluated_kind(P, p);
  order_pairs_to_evaluate(s, kind);
}

// The contacts after the bonds: the candidates merged with the old contacts (merge_contacts);
// the bond list keeps the order it was given in, which need not be sorted (make_simulation
// takes any order; the fcc block's is), so the merge walks the bonds in place where they are
// sorted, else a sorted copy.
void search_contacts(Simulation& s) {
  Pairs& P = s.pairs;
  const std::size_t nb = P.bonds_initial;
  const PairsView bonds{P, nb};
  bool sorted = true;
  for (std::size_t q = 1; q < nb && sorted; ++q) sorted = !(bonds[q] < bonds[q - 1]);
  std::vector<std::pair<int, int>> old;
  for (std::size_t q = nb; q < P.size(); ++q) old.emplace_back(P.i[q], P.j[q]);
  const auto merged = [&] {  // the candidates freed before the pairs are scheduled
    const auto candidates = pairs_within_cells(s.el.u, 2.0 * s.cfg.material.r0 + s.schedule.skin);
    if (sorted) return merge_contacts(candidates, bonds, old);
    std::vector<std::pair<int, int>> copy(nb);
    for (std::size_t q = 0; q < nb; ++q) copy[q] = bonds[q];
    std::sort(copy.begin(), copy.end());
    return merge_contacts(candidates, copy, old);
  };
  put_searched_contacts(P, merged(), [](int e) { return e; });
  s.schedule.u_at_search = s.el.u;
  ++s.schedule.searches;
  schedule_pairs(s);
}

// The laboratory's boundaries (MODEL.md, "The laboratory's tests"): a block's lateral faces
// (extreme centres along x and y) for its lateral strains and the membrane; in tension the
// end layers held by the platens, which move apart.
namespace {
void set_up_laboratory(Simulation& s) {
  const CaseConfig& cfg = s.cfg;
  const std::size_t n = s.el.size();
  if (cfg.sample.shape == SampleShape::block) {
    Vec3 lo = s.el.u[0], hi = s.el.u[0];
    for (std::size_t e = 0; e < n; ++e) {
      lo = lo.cwiseMin(s.el.u[e]);
      hi = hi.cwiseMax(s.el.u[e]);
    }
    const double tol = 1e-9 * cfg.material.r0;
    for (std::size_t e = 0; e < n; ++e)
      for (int a = 0; a < 2; ++a) {
        if (s.el.u[e][a] < lo[a] + tol) s.ref.lateral_faces[2 * a].push_back(static_cast<int>(e));
        if (s.el.u[e][a] > hi[a] - tol) s.ref.lateral_faces[2 * a + 1].push_back(static_cast<int>(e));
      }
    s.ref.lateral0 = {hi.x() - lo.x(), hi.y() - lo.y()};
  }
  if (cfg.loading.test == LabTest::confined) s.membrane.assign(n, Vec3::Zero());
  if (cfg.loading.test == LabTest::tension) {
    s.platen_held.assign(n, 0);
    for (int e : s.ref.bottom_layer) s.platen_held[e] = 1;
    for (int e : s.ref.top_layer) s.platen_held[e] = 2;
    for (Wall& w : s.walls) w.vz = -w.vz;  // apart
  }
}
}  // namespace

double confining_pressure(const CaseConfig& cfg, long step) {
  const long ramp = cfg.loading.ramp_steps();
  const double p = cfg.loading.confining_pressure;
  return step >= ramp ? p : p * static_cast<double>(step) / static_cast<double>(ramp);
}

namespace {
// The mean centre coordinate `axis` of face f's elements, summed in their (ascending) order
double face_mean(const Simulation& s, int f, int axis) {
  double sum = 0.0;
  for (int e : s.ref.lateral_faces[f]) sum += s.el.u[e][axis];
  return sum / static_cast<double>(s.ref.lateral_faces[f].size());
}
}  // namespace

std::array<double, 2> lateral_strains(const Simulation& s) {
  if (s.ref.lateral_faces[0].empty()) return {0.0, 0.0};
  std::array<double, 2> e{};
  for (int a = 0; a < 2; ++a)
    e[a] = (s.ref.lateral0[a] - (face_mean(s, 2 * a + 1, a) - face_mean(s, 2 * a, a))) / s.ref.lateral0[a];
  return e;
}

void load_membrane(Simulation& s) {
  const double p = confining_pressure(s.cfg, s.step), r0 = s.cfg.material.r0;
  if (!platens_move(s)) {  // the ramp: the platens follow the end layers, touching, no force
    double top = -1e300, bottom = 1e300;
    for (int e : s.ref.top_layer) top = std::max(top, s.el.u[e].z());
    for (int e : s.ref.bottom_layer) bottom = std::min(bottom, s.el.u[e].z());
    s.walls[1].z = top + r0;
    s.walls[0].z = bottom - r0;
  }
  const double height = s.walls[1].z - s.walls[0].z;  // the envelope's height: the wall gap
  const double span[2] = {face_mean(s, 1, 0) - face_mean(s, 0, 0), face_mean(s, 3, 1) - face_mean(s, 2, 1)};
  const std::vector<int>* faces[6] = {&s.ref.lateral_faces[0], &s.ref.lateral_faces[1], &s.ref.lateral_faces[2],
                                      &s.ref.lateral_faces[3], &s.ref.bottom_layer, &s.ref.top_layer};
  for (const auto* face : faces)
    for (int e : *face) s.membrane[e] = Vec3::Zero();
  for (int f = 0; f < 6; ++f) {  // an edge element on two faces takes both, in face order
    const int a = f / 2;  // the face's normal axis
    const double area = a == 2 ? (span[0] + 2.0 * r0) * (span[1] + 2.0 * r0) : (span[1 - a] + 2.0 * r0) * height;
    const double per_element = p * area / static_cast<double>(faces[f]->size());
    Vec3 inward = Vec3::Zero();
    inward[a] = f % 2 == 0 ? per_element : -per_element;
    for (int e : *faces[f]) s.membrane[e] += inward;
  }
}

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
  if (cfg.sample.shape == SampleShape::disc) {
    // the stress areas of a disc: its diametral section, diameter times thickness (the
    // Brazilian strength is 2 / pi times the envelope's stress at the peak; MODEL.md)
    const double r0 = cfg.material.r0, site = r0 * std::sqrt(2.0);
    const double cx = 0.5 * (cfg.sample.grid[0] - 1) * site, cz = 0.5 * (cfg.sample.grid[2] - 1) * site;
    double reach = 0.0;  // of the centres from the axis
    for (const Vec3& p : sample.positions) reach = std::max(reach, std::hypot(p.x() - cx, p.z() - cz));
    const double span_y = (cfg.sample.grid[1] - 1) * site;
    s.ref.area_envelope = 2.0 * (reach + r0) * (span_y + 2.0 * r0);
    s.ref.area_centres = 2.0 * reach * span_y;
  }
  set_up_laboratory(s);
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
  s.pairs.moments = holds_bond_moments(cfg.model);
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

  s.schedule.skin = search_skin(m.r0);
  search_contacts(s);
  return s;
}


namespace {

// The step's break events in pair order, each one's released energy booked on its element i
// where i is integrated
void book_breaks(Simulation& s) {
  std::sort(s.breaks.begin(), s.breaks.end(),
            [](const BreakEvent& a, const BreakEvent& b) { return a.pair < b.pair; });
  for (const BreakEvent& b : s.breaks)
    if (static_cast<std::size_t>(b.i) < s.integrated()) s.el.released[b.i] += b.released;
}

}  // namespace

// The step kernel's step (step_kernel.cpp), then its tail on one thread: the break events
// booked, a non-finite value located.
double advance_without_search(Simulation& s, StepPhases* phases) {
  if (!s.membrane.empty()) load_membrane(s);
  const StepEnd end = kernel_of(s).step(s, phases);
  book_breaks(s);
  if (end.non_finite && !s.non_finite.found) s.non_finite = first_non_finite(s, nullptr, one_process());
  return end.moved2;
}

// ... then the contact search when due (not on a state that holds NaN/inf)
void advance(Simulation& s, StepPhases* phases) {
  const double called = phases ? omp_get_wtime() : 0.0;
  const double moved2 = advance_without_search(s, phases);
  if (!s.non_finite.found && search_due(s, moved2)) search_contacts(s);
  if (phases) {
    phases->step += omp_get_wtime() - called;
    ++phases->steps;
  }
}

bool search_due(const Simulation& s, double moved2) { return std::sqrt(moved2) > 0.5 * s.schedule.skin; }

Strains strains(const Simulation& s) { return strains(s, observed_elements(s, s.ref, nullptr), one_process()); }

Strains strains(const Reference& ref, const std::array<Wall, 2>& walls, double zt, double zb) {
  const double gap = walls[1].z - walls[0].z;
  const double layers = zt / ref.top_layer.size() - zb / ref.bottom_layer.size();
  return {(ref.gap0 - gap) / ref.gap0, (ref.layers0 - layers) / ref.layers0};
}

LedgerSums ledger_sums(const Simulation& s) {
  LedgerSums L;
  const Elements& E = s.el;
  for (std::size_t e = 0; e < s.integrated(); ++e) {
    L.wall_work.add(E.wall_work[e]);
    L.viscous.add(E.viscous[e]);
    L.friction.add(E.friction[e]);
    L.released.add(E.released[e]);
  }
  return L;
}

Ledger ledger(const LedgerSums& L) {
  return {L.wall_work.value(), L.viscous.value(), L.friction.value(), L.released.value()};
}

void StateSums::add(const StateSums& o) {
  kinetic_translation.add(o.kinetic_translation);
  kinetic_rotation.add(o.kinetic_rotation);
  elastic_stored.add(o.elastic_stored);
  intact_bonds += o.intact_bonds;
  contacts += o.contacts;
  max_phi2 = std::max(max_phi2, o.max_phi2);
}

// In parallel: each thread's exact sums of its share, added exactly.
StateSums state_sums(const Simulation& s) {
  const Material& m = s.cfg.material;
  const PairConstants k(m);
  const Pairs& P = s.pairs;
  const std::size_t n = s.integrated(), np = P.size();
  const double I0 = m.I0(), kw = s.cfg.walls.stiffness_factor;
  const StepKernel& kernel = kernel_of(s);
  const bool moments = holds_bond_moments(s.cfg.model);
  StateSums all;
#pragma omp parallel
  {
    StateSums mine;
#pragma omp for schedule(static) nowait
    for (std::size_t e = 0; e < n; ++e) {
      mine.kinetic_translation.add(0.5 * m.m0 * s.el.v[e].squaredNorm());
      mine.kinetic_rotation.add(0.5 * I0 * s.el.omega[e].squaredNorm());
      mine.max_phi2 = std::max(mine.max_phi2, s.el.phi[e].squaredNorm());
      for (const auto& C : s.wall_contacts)
        if (C.fn[e] != 0.0 || C.fs[e] != Vec3::Zero())
          mine.elastic_stored.add(0.5 * C.fn[e] * C.fn[e] / (kw * m.kn) +
                                  0.5 * C.fs[e].squaredNorm() / (kw * m.ks));
    }
    // the pairs in blocks of kBlock, a multiple of every kernel's lanes: each pair takes the
    // path it would in chunks of the lanes (and every path gives the same bits, step_kernel.hpp)
    const long blocks = blocks_of(static_cast<long>(np));
#pragma omp for schedule(static) nowait
    for (long b = 0; b < blocks; ++b) {
      const std::size_t first = static_cast<std::size_t>(b * kBlock), end = std::min(np, first + kBlock);
      for (std::size_t p = first; p < end; ++p)
        if (static_cast<std::size_t>(P.i[p]) < n) {
          const bool bonded = P.state[p] == PairState::bonded;
          mine.intact_bonds += bonded;
          mine.contacts += !bonded && P.fn[p] > 0.0;
        }
      kernel.add_pair_energies(P, k, moments, n, first, end, mine.elastic_stored);
    }
#pragma omp critical
    all.add(mine);
  }
  return all;
}

const char* to_string(NonFinite::Quantity q) {
  switch (q) {
    case NonFinite::Quantity::force: return "force";
    case NonFinite::Quantity::moment: return "moment";
    case NonFinite::Quantity::position: return "position";
  }
  return "?";
}

std::string describe(const NonFinite& f) {
  return std::string("non-finite ") + to_string(f.quantity) + " of element " + std::to_string(f.element) +
         " at step " + std::to_string(f.step);
}

// Each process's first element as a key, 3 x its number in the whole + the quantity: the least key
// over the processes is the element of least number and its first quantity.
NonFinite first_non_finite(const Simulation& s, const std::vector<int>* numbers, const Reducer& reduce) {
  using Q = NonFinite::Quantity;
  long key = LONG_MAX;
  for (std::size_t e = 0; e < s.integrated() && key == LONG_MAX; ++e) {
    const long id = numbers ? (*numbers)[e] : static_cast<long>(e);
    if (!s.el.force[e].allFinite()) key = 3 * id + static_cast<long>(Q::force);
    else if (!s.el.moment[e].allFinite()) key = 3 * id + static_cast<long>(Q::moment);
    else if (!s.el.u[e].allFinite()) key = 3 * id + static_cast<long>(Q::position);
  }
  const long first = reduce.least(key);
  if (first == LONG_MAX) return {};
  return {true, s.step, static_cast<int>(first / 3), static_cast<Q>(first % 3)};
}

namespace {

class OneProcess final : public Reducer {
 public:
  void add_up(StateSums&, LedgerSums&) const override {}
  OrderedSums in_order(std::vector<OrderedTerm> terms) const override {
    std::sort(terms.begin(), terms.end(), [](const OrderedTerm& a, const OrderedTerm& b) { return a.key < b.key; });
    return sum_in_order(terms);
  }
  long least(long value) const override { return value; }
};

// The terms of the sums in element order that the integrated elements of `s` hold. Terms that
// are exactly zero (a wall contact apart) are left out: a sum that starts at +0 is never -0,
// so they change no sum. In tension the platens' forces hold the end layers against their
// pairs' (negative in tension): the terms are the layers' forces negated.
std::vector<OrderedTerm> ordered_terms(const Simulation& s, const ObservedElements& el) {
  std::vector<OrderedTerm> terms;
  const auto add = [&](long id, OrderedTerm::Kind kind, double value) {
    if (value != 0.0 || kind < OrderedTerm::force_top) terms.push_back({4 * id + kind, value});
  };
  for (std::size_t e = 0; e < s.integrated(); ++e) {
    const long id = el.numbers ? (*el.numbers)[e] : static_cast<long>(e);
    if (el.layers[e] & 1) add(id, OrderedTerm::top_z, s.el.u[e].z());
    if (el.layers[e] & 2) add(id, OrderedTerm::bottom_z, s.el.u[e].z());
    if (s.platen_held.empty()) {
      add(id, OrderedTerm::force_top, s.wall_contacts[1].f[e].z());
      add(id, OrderedTerm::force_bottom, s.wall_contacts[0].f[e].z());
    } else {
      if (s.platen_held[e] == 2) add(id, OrderedTerm::force_top, -s.el.force[e].z());
      if (s.platen_held[e] == 1) add(id, OrderedTerm::force_bottom, -s.el.force[e].z());
    }
  }
  return terms;
}

}  // namespace

const Reducer& one_process() {
  static const OneProcess identity;
  return identity;
}

OrderedSums sum_in_order(const std::vector<OrderedTerm>& sorted) {
  OrderedSums o;
  for (const OrderedTerm& t : sorted) switch (t.key % 4) {
      case OrderedTerm::top_z: o.top_z += t.value; break;
      case OrderedTerm::bottom_z: o.bottom_z += t.value; break;
      case OrderedTerm::force_top: o.force_top -= t.value; break;
      default: o.force_bottom += t.value;
    }
  return o;
}

ObservedElements observed_elements(const Simulation& s, const Reference& ref, const std::vector<int>* numbers) {
  ObservedElements el{&ref, numbers, std::vector<char>(s.integrated(), 0)};
  std::vector<int> top = ref.top_layer, bottom = ref.bottom_layer;
  std::sort(top.begin(), top.end());
  std::sort(bottom.begin(), bottom.end());
  const auto in = [](const std::vector<int>& layer, int id) { return std::binary_search(layer.begin(), layer.end(), id); };
  for (std::size_t e = 0; e < el.layers.size(); ++e) {
    const int id = numbers ? (*numbers)[e] : static_cast<int>(e);
    el.layers[e] = static_cast<char>((in(top, id) ? 1 : 0) | (in(bottom, id) ? 2 : 0));
  }
  return el;
}

Strains strains(const Simulation& s, const ObservedElements& el, const Reducer& reduce) {
  const OrderedSums sums = reduce.in_order(ordered_terms(s, el));
  return strains(*el.ref, s.walls, sums.top_z, sums.bottom_z);
}

// The forces and strains in element order, the energies and counts exactly, over the processes
Observed observe(const Simulation& s, const ObservedElements& el, const Reducer& reduce) {
  StateSums sums = state_sums(s);
  LedgerSums ledger_sum = ledger_sums(s);
  reduce.add_up(sums, ledger_sum);
  const OrderedSums ordered = reduce.in_order(ordered_terms(s, el));
  Observed out{};
  Observation& o = out.o;
  const Strains strain = strains(*el.ref, s.walls, ordered.top_z, ordered.bottom_z);
  o.strain_wall_gap = strain.wall_gap;
  o.strain_end_layers = strain.end_layers;
  o.force_top = ordered.force_top;
  o.force_bottom = ordered.force_bottom;
  if (s.cfg.loading.test != LabTest::compression) {  // zero in the paper's compression (its rows' bits)
    const std::array<double, 2> lateral = lateral_strains(s);
    o.strain_lateral_x = lateral[0];
    o.strain_lateral_y = lateral[1];
  }
  o.stress_lateral = s.membrane.empty() ? 0.0 : confining_pressure(s.cfg, std::max(0L, s.step - 1));  // of the last step
  o.intact_bonds = sums.intact_bonds;
  o.contacts = sums.contacts;
  o.kinetic_translation = sums.kinetic_translation.value();
  o.kinetic_rotation = sums.kinetic_rotation.value();
  o.elastic_stored = sums.elastic_stored.value();
  o.max_rotation_deg = std::sqrt(sums.max_phi2) * 180.0 / M_PI;
  out.l = ledger(ledger_sum);
  return out;
}

Observation observe(const Simulation& s) { return observe(s, observed_elements(s, s.ref, nullptr), one_process()).o; }

}  // namespace rockdem
